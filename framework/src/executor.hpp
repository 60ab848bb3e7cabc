#pragma once
// Running one stage once, and accounting for it: what both schedulers share.

#include "engine.hpp"

namespace alight::detail {

/// The stage running on this thread, for the crash handler (nullptr between runs).
extern thread_local const StageRuntime* tls_running_stage;

class Executor {
 public:
  explicit Executor(Engine& engine) : engine_(engine) {}

  /// Calls process() with release time `release`, started at clock time
  /// `start`. Counts the run, records its wall-clock run time and release
  /// jitter, and applies the stage's policies to an error or an exception.
  void run(StageRuntime& s, Time release, Time start);
  /// Called when the run completes at clock time `end` (in `sim`, its virtual
  /// completion): checks the deadline and records path latencies.
  void complete(StageRuntime& s, Time release, Time start, Time end);
  /// A periodic run ended after its next release; `skipped` releases are lost.
  void overrun(StageRuntime& s, Time release, Time end, uint64_t skipped);

 private:
  void apply(StageRuntime& s, ErrorPolicy policy, const char* what, const std::string& message);
  Engine& engine_;
};

}  // namespace alight::detail
