// `alight campaign`: Monte Carlo landings over the 20 m hemisphere, in winds to
// 30 km/h with gusts to 45 km/h, with random sun and sensor seeds, run as
// parallel processes that do what `alight run` does, forked from this one.
// Writes runs.csv, summary.json, timing.csv/json, campaign.json and plots;
// `--shard I/N` flies a block of the runs, which `alight campaign merge`
// (campaign_merge.cpp) joins with the others (docs/campaigns.md).

#include <alight/cli_checks.hpp>
#include <alight/plugin.hpp>
#include <alight/runtime.hpp>

#include "campaign.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace control {
namespace {

namespace fs = std::filesystem;
using landing::kDeg;

// What the options may ask for [runs, m, km/h].
constexpr int kMaxRuns = 1'000'000;
constexpr int kJobsPerCore = 4;
constexpr double kMaxRange = 1000, kMaxWind = 200;

/// The --set overrides that put a scenario into graphs/sim_landing.xml: the
/// world's start and wind, the camera's sun, and what the ground station tells
/// the controller (wind and sun).
std::vector<std::string> scenario_sets(const Scenario& s) {
  // The landing mode is engaged where the pad is visible (the paper's first
  // requirement): the pan/tilt unit starts pointed at it, from the camera's
  // approximate place under the body.
  const double to_pad = std::atan2(-s.e(), -s.n()) / kDeg;
  const double pan = std::remainder(to_pad - s.heading_deg, 360.0);
  const double tilt = std::atan2(s.h() + 0.5, std::hypot(s.n(), s.e())) / kDeg;
  return {
      "ptu.initial_pan_deg=" + num(pan),
      "ptu.initial_tilt_deg=" + num(tilt),
      "world.position_n=" + num(s.n()) + "," + num(s.e()) + "," + num(-s.h()),
      "world.heading_deg=" + num(s.heading_deg),
      "world.wind_mean_kmh=" + num(s.wind_kmh),
      "world.wind_from_deg=" + num(s.wind_from_deg),
      "world.gust_kmh=" + num(s.gust_kmh),
      "world.turbulence_kmh=" + num(s.turbulence_kmh),
      "camera.sun_azimuth_deg=" + num(s.sun_azimuth_deg),
      "camera.sun_elevation_deg=" + num(s.sun_elevation_deg),
      "control.wind_kmh=" + num(s.wind_kmh),
      "control.wind_from_deg=" + num(s.wind_from_deg),
      "control.sun_azimuth_deg=" + num(s.sun_azimuth_deg),
      "control.sun_elevation_deg=" + num(s.sun_elevation_deg),
  };
}

std::vector<std::string> imaging_sets(const Scenario::Imaging& i) {
  return {"camera.noise=" + std::string(i.noise ? "true" : "false"),
          "camera.gamma=" + num(i.gamma),
          "camera.jpeg_quality=" + std::to_string(i.jpeg_quality),
          "camera.vignetting=" + num(i.vignetting),
          "camera.defocus_px=" + num(i.defocus_px)};
}

/// The faults a run may be given (--faults): the kinds, and for run `index`
/// one of them with its time, length and strength drawn from a generator of
/// its own (docs/faults.md). Each is `alight run` --fault and --set options.
const std::vector<std::string> kFaultKinds = {"camera_drop", "camera_freeze", "detector_latency",
                                              "imu_spike",   "imu_nan",       "imu_dropout",
                                              "ptu_stall",   "stage_throw",   "clock_step"};

struct DrawnFault {
  std::string kind;
  std::vector<std::string> faults, sets;
  std::string text() const {
    std::string t;
    for (const std::string& x : faults) t += (t.empty() ? "" : " ") + x;
    for (const std::string& x : sets) t += (t.empty() ? "" : " ") + x;
    return t;
  }
};

DrawnFault draw_fault(uint64_t campaign_seed, int index, const std::vector<std::string>& kinds) {
  std::mt19937_64 rng(mix(campaign_seed * 1000003 + static_cast<uint64_t>(index)) ^ 0x6661756c7473ull);
  std::uniform_real_distribution<double> u(0, 1);
  auto in = [&](double lo, double hi) { return num(lo + (hi - lo) * u(rng)); };
  DrawnFault f;
  f.kind = kinds[static_cast<size_t>(index) % kinds.size()];
  // Most landings are in the air from 0 to 60-90 s: faults strike in its first 50 s.
  const std::string at = in(5, 50);
  const std::string imu = u(rng) < 0.5 ? "gyro" : "accel";
  if (f.kind == "camera_drop") {
    f.faults = {"drop:camera.image@" + at + "+" + in(1, 10) + ",p=" + in(0.3, 1)};
  } else if (f.kind == "camera_freeze") {
    f.sets = {"camera.freeze_s=" + at + "," + in(0.5, 5)};
  } else if (f.kind == "detector_latency") {
    f.faults = {"delay:detector@" + at + "+" + in(1, 10) + ",ms=" + in(100, 1000) + ",p=" + in(0.2, 1)};
  } else if (f.kind == "imu_spike") {
    f.sets = {imu + ".spike_probability=" + in(0.001, 0.02),
              imu + ".spike_size=" + (imu == "gyro" ? in(10, 200) : in(5, 50))};
  } else if (f.kind == "imu_nan") {
    f.sets = {imu + ".nan_probability=" + in(0.001, 0.02)};
  } else if (f.kind == "imu_dropout") {
    f.faults = {"drop:" + imu + ".imu@" + at + "+" + in(0.1, 3)};
  } else if (f.kind == "ptu_stall") {
    f.faults = {"stall:ptu@" + at + "+" + in(1, 10)};
  } else if (f.kind == "stage_throw") {
    static const char* stages[] = {"detector", "to_body", "exposure", "ptu_control", "gate", "nav", "control"};
    f.faults = {std::string("throw:") + stages[rng() % 7] + "@" + at};
  } else if (f.kind == "clock_step") {
    // The landing system's threads stop (a stalled companion computer); the world flies on.
    f.faults = {"freeze:vision+nav@" + at + ",ms=" + in(100, 2000)};
  }
  return f;
}

struct Job {
  std::string name;
  Scenario scenario;
  std::optional<DrawnFault> fault;
  std::vector<std::string> sets;  // the run's --set overrides
  std::vector<std::string> args;  // the same run as `alight` arguments
  std::string report, log;
  pid_t pid = -1;
  std::chrono::steady_clock::time_point started;
  bool done = false, timed_out = false;
  int exit_code = -1;
  double cpu_s = 0, wall_s = 0;
  nlohmann::json result;
};

/// User plus system time [s].
double cpu_seconds(const rusage& ru) {
  return ru.ru_utime.tv_sec + ru.ru_utime.tv_usec * 1e-6 + ru.ru_stime.tv_sec + ru.ru_stime.tv_usec * 1e-6;
}

/// Whether this process has one thread: then a run may fork from it without exec.
bool single_threaded() {
  std::error_code ec;
  size_t threads = 0;
  for (fs::directory_iterator it("/proc/self/task", ec), end; !ec && it != end; it.increment(ec)) ++threads;
  return !ec && threads == 1;
}

/// The run `j` of `graph` in a child process forked from this one, which has
/// its plugins loaded already: what `alight run` with j.args does, without
/// starting a new program (no exec, no dynamic linking, no plugin loading).
/// Its output goes to j.log.
pid_t fork_run(const std::string& graph, const Job& j) {
  std::fflush(nullptr);  // nothing buffered here is written twice
  const pid_t pid = fork();
  if (pid != 0) return pid;
  const int log = open(j.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log < 0 || dup2(log, STDOUT_FILENO) < 0 || dup2(log, STDERR_FILENO) < 0) _exit(alight::kExitInvalid);
  close(log);
  alight::LoadOptions load;
  load.sets = j.sets;
  alight::RunOptions options;
  options.seed = j.scenario.seed;
  options.report_file = j.report;
  options.print_summary = false;
  if (j.fault) options.faults = j.fault->faults;
  const int code = alight::run_file(graph, load, options);
  std::fflush(nullptr);
  _exit(code);  // not exit(): the parent's atexit handlers and static objects are its own
}

pid_t spawn(const std::string& exe, const std::vector<std::string>& args, const std::string& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> argv;
  std::vector<std::string> storage = args;
  storage.insert(storage.begin(), exe);
  for (std::string& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  int err = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return err == 0 ? pid : -1;
}

std::string host_name() {
  char name[256] = {};
  return gethostname(name, sizeof name - 1) == 0 ? name : "";
}

std::string mmss(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%d:%02d", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  return b;
}

int campaign_main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "merge") return merge_main(argc - 1, argv + 1);
  CLI::App app{
      "Monte Carlo landings across the 20 m hemisphere, in wind, with random sun and sensor "
      "noise.\n"
      "Each run is `alight run GRAPH` with the scenario's --set overrides, in its own process.\n"
      "`alight campaign merge DIR... --out DIR` joins the outputs of its --shard I/N slices."};
  Campaign c;
  std::string out, shard_text = "1/1";
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool plots = true;
  using alight::Bounds;
  using alight::within;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  app.add_option("--graph", c.graph, "Landing graph (graphs/sim_landing.xml)")->required();
  app.add_option("--runs", c.runs, "Number of landings")
      ->check(within(Bounds::closed(1, kMaxRuns)));
  app.add_option("--seed", c.seed, "Campaign seed: the same seed draws the same scenarios");
  app.add_option("--shard", shard_text,
                 "Fly only the I-th of N blocks of consecutive runs (1-based; `alight campaign "
                 "merge` joins them)");
  app.add_option("--jobs", jobs, "Runs in parallel (default: the number of cores; at most 4 a core)")
      ->check(within(Bounds::closed(1, kJobsPerCore * cores)));
  app.add_option("--out", out,
                 "Output folder (runs.csv, summary.json, timing.json, campaign.json, plots, runs/)")
      ->required();
  app.add_option("--set", c.sets, "Extra override for every run: stage.param=value (repeatable)");
  app.add_option("--timeout-s", c.timeout_s, "Wall-clock limit of one run [s]")
      ->check(within(Bounds::above(0, alight::kMaxSeconds)));
  Envelope& env = c.env;
  app.add_option("--max-range", env.max_range, "Largest start distance from the pad [m]")
      ->check(within(Bounds::above(0, kMaxRange)));
  app.add_option("--min-range", env.min_range, "Smallest start distance [m]")->check(within(Bounds::closed(0, kMaxRange)));
  app.add_option("--max-wind", env.max_wind, "Largest mean wind [km/h]")->check(within(Bounds::closed(0, kMaxWind)));
  app.add_option("--max-gust", env.max_gust, "Largest gust [km/h]")->check(within(Bounds::closed(0, kMaxWind)));
  app.add_option(
         "--imaging", c.imaging,
         "clean: the simulated camera as it is; degraded: each run's camera drawn as ordinary "
         "ones are (noise or none, gamma 2.2, JPEG 50-90, vignetting, defocus to 1.5 px)")
      ->check(CLI::IsMember({"clean", "degraded"}));
  app.add_option("--faults", c.fault_kinds,
                 "Give each run one fault, the kinds in turn, each drawn from the run's seed: all, "
                 "or some of "
                 "camera_drop camera_freeze detector_latency imu_spike imu_nan imu_dropout "
                 "ptu_stall stage_throw "
                 "clock_step (docs/faults.md)")
      ->delimiter(',')
      ->check(CLI::IsMember([] {
        std::vector<std::string> v = kFaultKinds;
        v.push_back("all");
        return v;
      }()));
  app.add_flag("!--no-plots", plots, "Do not draw the plots");
  app.add_flag("!--no-extra", c.extra, "Skip the two extra flights recorded for the figures");
  if (auto code = alight::parse_arguments(app, argc, argv)) return *code;
  std::vector<std::string>& fault_kinds = c.fault_kinds;
  if (std::find(fault_kinds.begin(), fault_kinds.end(), "all") != fault_kinds.end()) fault_kinds = kFaultKinds;
  Shard shard;
  if (auto problem = parse_shard(shard_text, c.runs, shard)) {
    std::fprintf(stderr, "alight campaign: --shard: %s\n", problem->c_str());
    return 2;
  }
  if (env.min_range > env.max_range) {
    std::fprintf(stderr, "alight campaign: --min-range %s is more than --max-range %s\n",
                 alight::short_number(env.min_range).c_str(), alight::short_number(env.max_range).c_str());
    return 2;
  }
  std::error_code ec;
  const std::string& graph = c.graph;
  if (auto problem = alight::regular_file_problem(graph)) {
    std::fprintf(stderr, "alight campaign: cannot read graph '%s': %s\n", graph.c_str(), problem->c_str());
    return 1;
  }
  fs::create_directories(fs::path(out) / "runs", ec);
  if (ec) {
    std::fprintf(stderr, "alight campaign: cannot create '%s': %s\n", out.c_str(), ec.message().c_str());
    return 1;
  }
  // Load the graph once: it must be valid, and scenario overrides go only to the
  // stages and parameters it has (a graph without a camera takes no sun for it).
  std::vector<alight::Problem> problems;
  alight::LoadOptions load;
  load.sets = c.sets;
  auto probe = alight::Graph::load(graph, load, problems);
  if (!probe) {
    alight::print_problems(problems);
    return 1;
  }
  for (const char* needed : {"world.position_n", "judge.touchdown_ne_m"}) {
    std::string n = needed;
    if (!probe->has_param(n.substr(0, n.find('.')), n.substr(n.find('.') + 1))) {
      std::fprintf(stderr, "alight campaign: the graph needs a stage '%s' with parameter '%s'\n", n.substr(0, n.find('.')).c_str(),
                   n.substr(n.find('.') + 1).c_str());
      return 1;
    }
  }
  // What the runs will fly, before they do: the graph's bytes, and the binaries
  // with the graph's plugins loaded.
  c.graph_sha256 = file_sha256(graph);
  c.build = build_identity();
  auto applicable = [&](const std::vector<std::string>& overrides) {
    std::vector<std::string> out;
    for (const std::string& o : overrides) {
      const size_t dot = o.find('.'), eq = o.find('=');
      if (probe->has_param(o.substr(0, dot), o.substr(dot + 1, eq - dot - 1))) out.push_back(o);
    }
    return out;
  };
  const std::string exe = fs::read_symlink("/proc/self/exe", ec).string();
  const std::string abs_out = fs::absolute(out).string();
  const std::string abs_graph = fs::absolute(graph).string();  // each run's .cmd works from anywhere

  auto make_job = [&](const std::string& name, const Scenario& s, std::vector<std::string> more) {
    Job j;
    j.name = name;
    j.scenario = s;
    j.report = abs_out + "/runs/" + name + ".json";
    j.log = abs_out + "/runs/" + name + ".log";
    j.sets = applicable(scenario_sets(s));
    if (s.imaging)
      for (const std::string& x : applicable(imaging_sets(*s.imaging))) j.sets.push_back(x);
    for (const std::string& x : applicable(more)) j.sets.push_back(x);
    if (!fault_kinds.empty() && s.index >= 0) {
      j.fault = draw_fault(c.seed, s.index, fault_kinds);
      j.fault->sets = applicable(j.fault->sets);
      // A fault on a stage the graph does not have is not given (a step has no stage).
      std::erase_if(j.fault->faults, [&](const std::string& f) {
        const size_t colon = f.find(':');
        if (colon == std::string::npos) return false;
        const std::string target = f.substr(colon + 1, f.find_first_of(".@,", colon + 1) - colon - 1);
        return !probe->has_stage(target);
      });
      for (const std::string& x : j.fault->sets) j.sets.push_back(x);
    }
    j.sets.insert(j.sets.end(), c.sets.begin(), c.sets.end());
    j.args = {"run", abs_graph, "--seed", std::to_string(s.seed), "--report", j.report, "--quiet"};
    for (const std::string& x : j.sets) j.args.insert(j.args.end(), {"--set", x});
    if (j.fault)
      for (const std::string& x : j.fault->faults) j.args.insert(j.args.end(), {"--fault", x});
    return j;
  };
  std::vector<Job> all;
  for (int i = shard.first(c.runs); i < shard.end(c.runs); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "run_%04d", i);
    const Scenario s = c.scenario(i);
    all.push_back(make_job(name, s, i == 0 ? std::vector<std::string>{"recorder.file=" + abs_out + "/history.csv"}
                                           : std::vector<std::string>{}));
  }
  if (c.extra && shard.flies_extra()) {
    // Figure 8: a calm landing from the default start with 5 s without vision during the descent.
    Scenario b;
    b.index = -1;
    b.seed = c.seed;
    b.range_m = 17;
    b.elevation_deg = 28;
    b.azimuth_deg = 180;
    b.sun_azimuth_deg = 135;
    b.sun_elevation_deg = 45;
    all.push_back(make_job("blackout", b,
                           {"gate.mode=DESCEND", "gate.after_s=3", "gate.blackout_s=5",
                            "recorder.file=" + abs_out + "/blackout.csv"}));
  }

  // Runs fork from this process, whose plugins the probe loaded, unless a
  // thread runs here (a forked child would have only the forking one).
  const bool in_process = single_threaded();
  const auto t0 = std::chrono::steady_clock::now();
  size_t next = 0, finished = 0, failures = 0, running = 0;
  const bool tty = isatty(STDERR_FILENO);
  auto progress = [&](bool final) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double left = finished ? elapsed / finished * (all.size() - finished) : 0;
    std::fprintf(stderr, "%s[%4zu/%zu] %zu failed, %s elapsed, ~%s left%s", tty ? "\r" : "", finished, all.size(),
                 failures, mmss(elapsed).c_str(), mmss(left).c_str(), tty && !final ? "   " : "\n");
    std::fflush(stderr);
  };
  std::map<pid_t, Job*> by_pid;
  while (finished < all.size()) {
    while (running < static_cast<size_t>(jobs) && next < all.size()) {
      Job& j = all[next++];
      j.started = std::chrono::steady_clock::now();
      j.pid = in_process ? fork_run(graph, j) : spawn(exe, j.args, j.log);
      if (j.pid < 0) {
        j.done = true;
        ++finished, ++failures;
        continue;
      }
      by_pid[j.pid] = &j;
      ++running;
      // How to fly this run again by hand (e.g. with a recorder or a log).
      std::ofstream cmd(abs_out + "/runs/" + j.name + ".cmd");
      cmd << "alight";
      for (const std::string& a : j.args) cmd << " '" << a << "'";
      cmd << "\n";
    }
    int status = 0;
    rusage ru{};
    pid_t pid = wait4(-1, &status, WNOHANG, &ru);
    if (pid > 0 && by_pid.count(pid)) {
      Job& j = *by_pid[pid];
      by_pid.erase(pid);
      --running;
      j.done = true;
      j.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      j.cpu_s = cpu_seconds(ru);
      j.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - j.started).count();
      std::ifstream in(j.report);
      if (in) j.result = report_outcome(nlohmann::json::parse(in, nullptr, false));
      const bool ok = j.result.is_object() && j.result.contains("landing") && j.result["landing"].value("success", false);
      ++finished;
      if (!ok && j.scenario.index >= 0) ++failures;
      if (tty || finished % std::max<size_t>(1, all.size() / 20) == 0 || finished == all.size()) progress(false);
      continue;
    }
    const auto now = std::chrono::steady_clock::now();
    for (auto& [p, j] : by_pid)
      if (!j->timed_out && std::chrono::duration<double>(now - j->started).count() > c.timeout_s) {
        kill(p, SIGKILL);
        j->timed_out = true;
      }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  progress(true);

  std::vector<RunRecord> records;
  for (const Job& j : all)
    if (j.scenario.index >= 0)  // the extra flights are not statistics
      records.push_back({.scenario = j.scenario,
                         .fault_kind = j.fault ? j.fault->kind : "",
                         .fault_text = j.fault ? j.fault->text() : "",
                         .exit_code = j.exit_code,
                         .cpu_s = j.cpu_s,
                         .wall_s = j.wall_s,
                         .result = j.result});
  write_results(abs_out, c, records);
  rusage self{};
  getrusage(RUSAGE_SELF, &self);
  Timing timing;
  timing.campaign_cpu_s = cpu_seconds(self);
  timing.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  timing.shards.push_back({{"shard", shard_text},
                           {"host", host_name()},
                           {"wall_s", timing.wall_s},
                           {"cpu_s", timing.campaign_cpu_s}});
  write_timing(abs_out, records, timing);
  write_manifest(abs_out, c, shard, records, timing);
  if (plots) draw_plots(abs_out);
  return failures == 0 ? 0 : 3;
}

}  // namespace
}  // namespace control

ALIGHT_PLUGIN("campaign", "1.0")
ALIGHT_PLUGIN_COMMANDS(ALIGHT_COMMAND("campaign", "Monte Carlo landings across the 20 m hemisphere in wind",
                                      &control::campaign_main))
