#pragma once
/// What a stage sees of the runtime while it runs.

#include <alight/time.hpp>

#include <cstdint>
#include <random>
#include <string>
#include <string_view>

namespace alight {

enum class ClockKind { kSim, kRealtime };

/// The runtime, as one stage sees it. Passed to start(), process() and stop();
/// valid only during that call.
class Context {
 public:
  /// The current time of the run's clock. In `sim` this is the virtual time of
  /// the run (equal to release_time()); in `realtime` it reads the clock.
  virtual Time now() const = 0;
  /// When this run was released: its period tick, or the arrival of the message
  /// that triggered it. Deadlines are measured from here.
  virtual Time release_time() const = 0;
  /// Runs of this stage before this one (0 on the first run).
  virtual uint64_t run_index() const = 0;
  virtual std::string_view stage_name() const = 0;
  virtual ClockKind clock() const = 0;

  /// This stage's random generator, seeded from the run's seed and the stage's
  /// name: the same seed gives the same numbers, whatever else the graph holds.
  /// Stages must use this (or `seed()`), never an unseeded source.
  virtual std::mt19937_64& rng() = 0;
  /// The seed that rng() was seeded with, for stages that seed their own engines.
  virtual uint64_t seed() const = 0;

  /// A path named in the graph file (a data file, a calibration), resolved
  /// relative to the file that named the stage. Absolute paths are returned as is.
  virtual std::string resolve_path(std::string_view path) const = 0;

  /// Asks the graph to stop cleanly after this run; `reason` is reported.
  virtual void request_stop(std::string_view reason) = 0;

  /// Messages to the operator (stderr, prefixed with time and stage). Not for the
  /// hot path of a fast stage: each call formats a string.
  virtual void info(std::string_view message) = 0;
  virtual void warn(std::string_view message) = 0;

 protected:
  ~Context() = default;
};

/// Where a stage adds its own results to the run's report, after it stopped.
class Report {
 public:
  /// Adds `json` (one JSON value, e.g. an object) under `key` at the top level of
  /// the JSON report written by `--report`.
  virtual void add_json(std::string_view key, std::string_view json) = 0;
  /// Adds text printed on stdout after the timing summary.
  virtual void add_text(std::string_view text) = 0;

 protected:
  ~Report() = default;
};

}  // namespace alight
