// The `alight` command line: run, validate, plugins, and the subcommands that
// loaded modules provide (the tools/ folder: campaign, render, detect, ...).

#include <alight/cli_checks.hpp>
#include <alight/plugin.hpp>
#include <alight/runtime.hpp>
#include <alight/version.hpp>

#include "plugin_registry.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

namespace alight::app {
int plugins_command(const std::vector<std::string>& dirs, bool json, const std::vector<std::string>& types);
int diff_command(const std::string& file_a, const std::string& file_b,
                 const std::string& json_file);
int recover_command(const std::string& in, const std::string& out);
}

namespace {

using alight::detail::PluginRegistry;

const char* kExitCodes =
    "Exit codes:\n"
    "  0  success: ran to its duration, stopped by SIGINT/SIGTERM, or a stage finished the run\n"
    "  1  invalid: the graph, a parameter, a plugin or a stage's start() has problems (listed on stderr)\n"
    "  2  usage: the command line is wrong\n"
    "  3  failed: a stage's error, fault or deadline-miss policy stopped the graph\n";

std::vector<std::string> all_dirs(const std::vector<std::string>& extra) {
  std::vector<std::string> dirs = extra;
  for (const std::string& d : PluginRegistry::default_dirs()) dirs.push_back(d);
  return dirs;
}

std::string plugin_commands_help() {
  std::vector<std::string> errors;
  PluginRegistry::instance().load_all(PluginRegistry::default_dirs(), errors);
  std::string s;
  for (const auto& c : PluginRegistry::instance().commands()) {
    char line[256];
    std::snprintf(line, sizeof line, "  %-12s %s (plugin %s)\n", c.command->name, c.command->doc, c.plugin->name.c_str());
    s += line;
  }
  return s.empty() ? s : "Commands from plugins (alight COMMAND --help):\n" + s;
}

}  // namespace

int main(int argc, char** argv) {
  // Subcommands that plugins provide are dispatched before CLI11 sees them.
  if (argc >= 2 && argv[1][0] != '-') {
    std::string cmd = argv[1];
    if (cmd != "run" && cmd != "validate" && cmd != "plugins" && cmd != "replay" && cmd != "diff" &&
        cmd != "recover") {
      std::vector<std::string> errors;
      PluginRegistry::instance().load_all(PluginRegistry::default_dirs(), errors);
      if (auto c = PluginRegistry::instance().find_command(cmd)) {
        std::string name = "alight " + cmd;
        std::vector<char*> args{name.data()};
        for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
        args.push_back(nullptr);
        return c->command->main(static_cast<int>(args.size()) - 1, args.data());
      }
      std::fprintf(stderr, "alight: unknown command '%s' (try alight --help)\n", cmd.c_str());
      for (const std::string& e : errors) std::fprintf(stderr, "alight: note: %s\n", e.c_str());
      return alight::kExitUsage;
    }
  }

  CLI::App app{"alight: a real-time data-flow runtime. Stages come from plugins; graph files wire them."};
  app.set_version_flag("--version", "alight " ALIGHT_VERSION " (plugin ABI " + std::to_string(ALIGHT_ABI_VERSION) + ")");
  app.require_subcommand(1);
  app.footer(std::string("\n") + kExitCodes + "\n" + (argc <= 2 ? plugin_commands_help() : ""));

  // alight run
  auto* run = app.add_subcommand("run", "Run a graph");
  std::string graph_file;
  std::string clock;
  std::optional<double> duration;
  std::optional<uint64_t> seed;
  std::vector<std::string> sets, plugin_dirs;
  std::string report, log_dir;
  bool no_rt = false, quiet = false;
  run->add_option("graph", graph_file, "Graph file (XML)")->required();
  run->add_option("--clock", clock, "sim (virtual time, as fast as possible) or realtime (default: the graph's)")
      ->check(CLI::IsMember({"sim", "realtime"}));
  run->add_option("--duration", duration, "Seconds of clock time to run (default: the graph's, else until stopped)")
      ->check(alight::within(alight::Bounds::above(0, alight::kMaxSeconds)));
  run->add_option("--seed", seed, "Seed for every stage's random numbers (default: the graph's, else 1)");
  run->add_option("--set", sets, "Override a parameter: stage.param=value (repeatable)");
  run->add_option("--report", report, "Write the JSON report to FILE");
  run->add_option("--log-dir", log_dir, "Write the deadline log (deadline.jsonl) into DIR");
  run->add_option("--plugin-dir", plugin_dirs, "Also look for plugins in DIR (repeatable)");
  run->add_flag("--no-rt-priorities", no_rt, "Ignore the graph's SCHED_FIFO thread priorities");
  run->add_flag("-q,--quiet", quiet, "No summary table on stdout");
  std::vector<std::string> faults;
  run->add_option("--fault", faults,
                  "Inject a fault: KIND[:TARGET][@START[+DURATION]][,p=P][,ms=M], KIND one of drop:STAGE.PORT, "
                  "stall:STAGE, throw:STAGE, delay:STAGE (ms), freeze[:THREAD+THREAD] (ms) (repeatable; docs/faults.md)");
  std::string dds, dds_profile;
  std::optional<int> dds_domain;
  run->add_option("--dds", dds, "Publish the taps and the timing monitor on DDS: on or off (default: the graph's "
                                "`dds`, auto: when it has taps)")
      ->check(CLI::IsMember({"on", "off"}));
  run->add_option("--dds-domain", dds_domain, "DDS domain id (default: the graph's dds_domain, else 0)")
      ->check(CLI::Range(0, 232));
  run->add_option("--dds-profile", dds_profile,
                  "loopback, or a Fast DDS XML profiles file (default: the graph's dds_profile, else "
                  "FASTRTPS_DEFAULT_PROFILES_FILE, else loopback)");
  std::string record_file;
  std::vector<std::string> record_ports;
  run->add_option("--record", record_file,
                  "Record the sources' outputs (and the graph's <record> ports) into FILE, MCAP "
                  "(docs/recording.md)");
  run->add_option("--record-ports", record_ports,
                  "Record these output ports too: stage.port (repeatable)");
  run->footer(kExitCodes);

  // alight replay
  auto* replay = app.add_subcommand("replay",
                                    "Run a graph on a flight recording: the recorded ports stand "
                                    "in for their stages (sim clock)");
  std::vector<std::string> replay_files;
  replay
      ->add_option("files", replay_files,
                   "FLIGHT.mcap (and the files it rolled over to, in order), then GRAPH.xml")
      ->required()
      ->expected(2, -1);
  replay->add_option("--set", sets, "Override a parameter: stage.param=value (repeatable)");
  replay->add_option("--report", report, "Write the JSON report to FILE");
  replay
      ->add_option("--duration", duration, "Seconds to run (default: as long as the recorded run)")
      ->check(alight::within(alight::Bounds::above(0, alight::kMaxSeconds)));
  replay->add_option("--seed", seed,
                     "Seed for every stage's random numbers (default: the graph's, else 1)");
  replay->add_option("--plugin-dir", plugin_dirs, "Also look for plugins in DIR (repeatable)");
  replay->add_option("--record", record_file,
                     "Record the replay into FILE (its source stages, the replaced ones among "
                     "them, and --record-ports)");
  replay->add_option("--record-ports", record_ports,
                     "Record these output ports too: stage.port (repeatable)");
  replay->add_flag("-q,--quiet", quiet, "No summary table on stdout");
  std::vector<std::string> replace;
  replay->add_option("--replace", replace,
                     "A stage the recording stands in for (repeatable; default: the recorded "
                     "graph's source stages)");
  replay->footer(kExitCodes);

  // alight diff
  auto* diff = app.add_subcommand(
      "diff", "Compare two flight recordings topic by topic; exit 0 when identical, 1 when not");
  std::string diff_a, diff_b, diff_json;
  diff->add_option("a", diff_a, "A.mcap")->required();
  diff->add_option("b", diff_b, "B.mcap")->required();
  diff->add_option("--json", diff_json, "Also write the comparison as JSON to FILE");

  // alight recover
  auto* recover = app.add_subcommand(
      "recover", "Rewrite a recording cut short (a killed run) as a whole MCAP file");
  std::string recover_in, recover_out;
  recover->add_option("in", recover_in, "the cut file")->required();
  recover->add_option("out", recover_out, "the whole file to write")->required();

  // alight validate
  auto* validate = app.add_subcommand("validate", "Check graph files; exit 0 when all are valid, 1 otherwise");
  std::vector<std::string> graph_files;
  validate->add_option("graphs", graph_files, "Graph files")->required();
  validate->add_option("--set", sets, "Check with a parameter override: stage.param=value (repeatable)");
  validate->add_option("--plugin-dir", plugin_dirs, "Also look for plugins in DIR (repeatable)");

  // alight plugins
  auto* plugins = app.add_subcommand("plugins", "List every stage type of the plugin search path with its ports and parameters");
  bool json = false;
  std::vector<std::string> types;
  plugins->add_option("types", types, "Only these stage types");
  plugins->add_option("--plugin-dir", plugin_dirs, "Also look in DIR (repeatable)");
  plugins->add_flag("--json", json, "As JSON");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : alight::kExitUsage;
  }

  alight::LoadOptions load;
  load.sets = sets;
  load.plugin_dirs = plugin_dirs;
  load.record_file = record_file;
  load.record_ports = record_ports;

  if (*run) {
    alight::RunOptions options;
    if (!clock.empty()) options.clock = clock == "sim" ? alight::ClockKind::kSim : alight::ClockKind::kRealtime;
    options.duration_s = duration;
    options.seed = seed;
    options.report_file = report;
    options.faults = faults;
    options.log_dir = log_dir;
    options.print_summary = !quiet;
    options.realtime_priorities = !no_rt;
    if (dds == "on") options.dds = true;
    else if (dds == "off") options.dds = false;
    options.dds_domain = dds_domain;
    options.dds_profile = dds_profile;
    return alight::run_file(graph_file, load, options);
  }
  if (*validate) {
    int status = alight::kExitOk;
    for (const std::string& f : graph_files) {
      std::vector<alight::Problem> problems;
      auto graph = alight::Graph::load(f, load, problems);
      if (graph) {
        std::printf("%s: valid\n", f.c_str());
      } else {
        alight::print_problems(problems);
        status = alight::kExitInvalid;
      }
    }
    return status;
  }
  if (*plugins) return alight::app::plugins_command(all_dirs(plugin_dirs), json, types);
  if (*diff) return alight::app::diff_command(diff_a, diff_b, diff_json);
  if (*recover) return alight::app::recover_command(recover_in, recover_out);
  if (*replay) {
    const std::string graph = replay_files.back();
    replay_files.pop_back();
    std::string error;
    auto recording = alight::Recording::open(replay_files, error);
    if (!recording) {
      std::fprintf(stderr, "alight replay: %s\n", error.c_str());
      return alight::kExitInvalid;
    }
    for (const std::string& w : recording->warnings())
      std::fprintf(stderr, "alight replay: note: %s\n", w.c_str());
    load.replayed_ports = recording->ports(replace);
    for (const std::string& stage : replace)
      if (recording->ports({stage}).empty()) {
        std::fprintf(stderr,
                     "alight replay: --replace %s: the recording has no port of stage '%s'\n",
                     stage.c_str(), stage.c_str());
        return alight::kExitUsage;
      }
    if (load.replayed_ports.empty()) {
      std::fprintf(
          stderr,
          "alight replay: the recording has no source stage's ports; name the stages it stands in "
          "for with --replace STAGE\n");
      return alight::kExitUsage;
    }
    alight::RunOptions options;
    options.clock = alight::ClockKind::kSim;
    options.duration_s = duration ? *duration : recording->duration_s();
    options.seed = seed;
    options.report_file = report;
    options.print_summary = !quiet;
    options.replay = recording;
    options.dds = false;  // a replay on the bench publishes nothing
    return alight::run_file(graph, load, options);
  }
  return alight::kExitUsage;
}
