#pragma once
/// Loading and running graphs from C++: what the `alight` command does, for
/// tests, benchmarks and programs that embed the runtime.
///
///     std::vector<alight::Problem> problems;
///     auto graph = alight::Graph::load("graphs/tutorial.xml", {}, problems);
///     if (!graph) { for (auto& p : problems) std::cerr << p.str() << "\n"; return 1; }
///     alight::RunResult r = graph->run({.duration_s = 5.0});

#include <alight/context.hpp>

#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace alight {

namespace detail {
class Engine;
}

/// One problem found in a graph: where, and what is wrong.
struct Problem {
  std::string file;  // empty for command-line problems
  int line = 0;
  std::string message;
  /// "file:line: message"
  std::string str() const;
};

/// Each problem on a line of `out`, then how many there are.
void print_problems(const std::vector<Problem>& problems, FILE* out = stderr);

struct LoadOptions {
  /// "stage.param=value" overrides, applied after the graph file's values.
  std::vector<std::string> sets;
  /// Plugin folders searched before ALIGHT_PLUGIN_PATH and the built-in folder.
  std::vector<std::string> plugin_dirs;
  /// Whether ALIGHT_PLUGIN_PATH and the built-in folder are searched too.
  bool default_plugin_dirs = true;
  /// Onboard recording (docs/recording.md): the file (overrides the graph's <record path>),
  /// and ports recorded besides the graph's ("stage.port").
  std::string record_file;
  std::vector<std::string> record_ports;
  /// Replay: output ports ("stage.port") whose messages come from a recording, with
  /// their message types. Their stages are not created; a replay source stands in.
  std::vector<std::pair<std::string, std::string>> replayed_ports;
};

/// A flight recording opened for replay (alight replay; docs/recording.md): the
/// recorded ports' messages, which stand in for their stages in a sim run.
class Recording {
 public:
  /// Reads `files`: one recording, in order when it rolled over into several. Returns
  /// nullptr with the problem (naming the file) in `error`.
  static std::shared_ptr<const Recording> open(const std::vector<std::string>& files,
                                               std::string& error);
  ~Recording();
  /// The recorded ports ("stage.port") of `stages`, with their message types, in
  /// recording order: LoadOptions::replayed_ports of a graph that replays them. No
  /// stages: those that were sources of the recorded graph (drivers).
  std::vector<std::pair<std::string, std::string>> ports(
      const std::vector<std::string>& stages = {}) const;
  /// Notes on the files (one cut short by a killed run, read up to its last chunk).
  const std::vector<std::string>& warnings() const;
  /// How long the recorded run ran [s of its clock]; up to its last message when the
  /// file does not say (a killed run).
  double duration_s() const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  Recording();
  std::unique_ptr<Impl> impl_;
};

struct RunOptions {
  std::optional<ClockKind> clock;   // default: the graph's `clock`, else sim
  std::optional<double> duration_s;  // default: the graph's `duration_s`, else until stopped
  std::optional<uint64_t> seed;      // default: the graph's `seed`, else 1
  std::string report_file;           // JSON report, when not empty
  std::string log_dir;               // deadline log (deadline.jsonl), when not empty
  bool print_summary = true;         // timing summary table on `summary_out`
  FILE* summary_out = stdout;
  bool realtime_priorities = true;   // apply the graph's thread priorities (realtime clock)
  bool handle_signals = true;        // stop cleanly on SIGINT/SIGTERM
  std::vector<std::string> faults;   // faults to inject, KIND[:TARGET][@START[+DURATION]][,p=P][,ms=M] (docs/faults.md)
  // DDS taps (docs/ground.md); each overrides the graph's attribute of the same name.
  std::optional<bool> dds;            // publish taps and timing: default the graph's `dds` (auto: when it has taps)
  std::optional<int> dds_domain;      // DDS domain id, 0..232 (default: the graph's, else 0)
  std::string dds_profile;            // "loopback" or a Fast DDS XML profiles file (default: the graph's, else
                                      // FASTRTPS_DEFAULT_PROFILES_FILE when set, else loopback)
  /// Replay (sim clock only): the recording whose ports the graph was loaded to replay
  /// (LoadOptions::replayed_ports); their messages arrive when they did in flight.
  std::shared_ptr<const Recording> replay;
};

/// Exit codes of a run, as `alight run` returns them.
enum ExitCode : int {
  kExitOk = 0,          // ran to its duration, or stopped cleanly (signal, a stage finished)
  kExitInvalid = 1,     // the graph (or a stage's start) has problems; nothing ran
  kExitUsage = 2,       // bad command line
  kExitStageFailed = 3, // a stage error, fault or deadline miss stopped the graph by its policy
};

struct RunResult {
  int exit_code = kExitOk;
  std::string stop_reason;
  std::string report_json;  // the report, also when no report file was asked for
};

/// A loaded and validated graph, ready to run (once).
class Graph {
 public:
  /// Loads and validates `path`; on failure returns nullptr with every problem found.
  static std::unique_ptr<Graph> load(const std::string& path, const LoadOptions& options,
                                     std::vector<Problem>& problems);
  /// The same from XML text; `path` names it in messages and anchors relative paths.
  static std::unique_ptr<Graph> load_string(std::string_view xml, const std::string& path,
                                            const LoadOptions& options, std::vector<Problem>& problems);
  ~Graph();

  RunResult run(const RunOptions& options);

  /// Whether the graph has a stage `stage` with a parameter `param` (tools that
  /// build --set overrides for several graphs ask first).
  bool has_param(std::string_view stage, std::string_view param) const;
  bool has_stage(std::string_view stage) const;

 private:
  explicit Graph(std::unique_ptr<detail::Engine> engine);
  std::unique_ptr<detail::Engine> engine_;
};

/// What `alight run FILE` does: loads and runs the graph file; prints its
/// problems, or the stop reason of a failed run, on stderr. Returns the exit code.
int run_file(const std::string& path, const LoadOptions& load, const RunOptions& options);

}  // namespace alight
