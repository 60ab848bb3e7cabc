#pragma once
// Faults injected into a run (`alight run --fault SPEC`, docs/faults.md): what
// goes wrong on a vehicle, made to happen at a chosen time, seeded, so that a
// graph's answer to it can be flown and judged. The framework injects what is
// the same for every stage: lost messages, a stalled stage, a stage that
// throws, a slow run, the graph frozen (its clock steps forward). What belongs
// to one kind of sensor (an IMU's spikes, a camera's frozen frame) is a
// parameter of the simulated sensor.

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace alight::detail {

class Engine;

enum class FaultKind {
  kDrop,   // drop:STAGE.PORT — each message the port sends is lost (never reaches a reader or a tap)
  kStall,  // stall:STAGE — the stage's runs do not happen (a hung driver); its inputs queue and drop
  kThrow,  // throw:STAGE — the run throws, and the stage's on_fault policy answers
  kDelay,  // delay:STAGE,ms=M — the run's outputs arrive M ms late (sim); the run takes M ms longer (realtime)
  kFreeze, // freeze[:THREAD+THREAD],ms=M — those threads (all: the graph) freeze for M ms: to their stages the
           // clock steps forward, and every one finds itself late
};

/// One fault as written: KIND[:TARGET][@START[+DURATION]][,p=P][,ms=M]. START
/// and DURATION are seconds of the run's clock from its start; without a
/// DURATION the fault lasts to the end, except `throw`, which then hits one
/// run, and `freeze`, which lasts its `ms`. P is the probability per run (per
/// message for `drop`) inside the window.
struct FaultSpec {
  FaultKind kind{};
  std::string text;  // as given, for messages and the report
  std::string stage, port;
  std::vector<std::string> threads;  // freeze: the threads frozen (none named: all)
  double start_s = 0;
  std::optional<double> duration_s;
  double probability = 1;
  double ms = 0;
};

/// Parses one spec, or says what is wrong with it (the spec is not named: the caller does).
std::optional<FaultSpec> parse_fault(std::string_view text, std::string& error);

/// A fault armed in a running graph: its window on the graph's clock and its
/// own random numbers (drawn from the run's seed, so a sim run repeats).
/// Touched only by the thread that runs its stage.
struct ArmedFault {
  FaultSpec spec;
  int64_t start_ns = 0, end_ns = 0;  // [start, end) relative to the run's start
  std::mt19937_64 rng;
  uint64_t hits = 0;
  std::vector<bool> frozen_threads;  // freeze: by the engine's thread index

  /// Whether a freeze holds the stages of thread `thread` at this time.
  bool freezes(int thread, int64_t since_start_ns) const {
    return in_window(since_start_ns) && frozen_threads[static_cast<size_t>(thread)];
  }

  bool in_window(int64_t since_start_ns) const { return since_start_ns >= start_ns && since_start_ns < end_ns; }
  /// Whether it strikes now: inside its window, with its probability.
  bool strikes(int64_t since_start_ns);
};

/// Arms `specs` in `engine` (stages and ports by name); on a problem returns
/// its message naming the spec, and arms nothing.
std::optional<std::string> arm_faults(Engine& engine, const std::vector<std::string>& specs);

}  // namespace alight::detail
