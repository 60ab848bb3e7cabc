// Graph::load and Graph::run: start the stages, run the chosen clock's
// scheduler, stop, write the log, the summary and the report.

#include <alight/runtime.hpp>

#include "dds_taps.hpp"
#include "graph_builder.hpp"
#include "monitor_output.hpp"
#include "recorder.hpp"
#include "replay.hpp"
#include "schedulers.hpp"

#include <nlohmann/json.hpp>

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstring>
#include <fstream>

namespace alight {

std::string Problem::str() const {
  if (file.empty()) return message;
  if (line <= 0) return file + ": " + message;
  return file + ":" + std::to_string(line) + ": " + message;
}

void print_problems(const std::vector<Problem>& problems, FILE* out) {
  for (const Problem& p : problems) std::fprintf(out, "%s\n", p.str().c_str());
  std::fprintf(out, "%zu problem%s found\n", problems.size(), problems.size() == 1 ? "" : "s");
}

int run_file(const std::string& path, const LoadOptions& load, const RunOptions& options) {
  std::vector<Problem> problems;
  auto graph = Graph::load(path, load, problems);
  if (!graph) {
    print_problems(problems);
    return kExitInvalid;
  }
  const RunResult result = graph->run(options);
  if (result.exit_code != kExitOk) std::fprintf(stderr, "alight: %s\n", result.stop_reason.c_str());
  return result.exit_code;
}

Graph::Graph(std::unique_ptr<detail::Engine> engine) : engine_(std::move(engine)) {}
Graph::~Graph() = default;

bool Graph::has_stage(std::string_view stage) const { return engine_->find_stage(stage) != nullptr; }

bool Graph::has_param(std::string_view stage, std::string_view param) const {
  const detail::StageRuntime* s = engine_->find_stage(stage);
  return s && s->spec.find_param(param);
}

std::unique_ptr<Graph> Graph::load(const std::string& path, const LoadOptions& options,
                                   std::vector<Problem>& problems) {
  size_t before = problems.size();
  detail::GraphDoc doc = detail::parse_graph_file(path, problems);
  if (problems.size() != before && doc.root.tag.empty()) return nullptr;
  auto engine = detail::build_engine(doc, options, problems);
  if (!engine || problems.size() != before) return nullptr;
  return std::unique_ptr<Graph>(new Graph(std::move(engine)));
}

std::unique_ptr<Graph> Graph::load_string(std::string_view xml, const std::string& path, const LoadOptions& options,
                                          std::vector<Problem>& problems) {
  size_t before = problems.size();
  detail::GraphDoc doc = detail::parse_graph_text(xml, path, problems);
  if (problems.size() != before && doc.root.tag.empty()) return nullptr;
  auto engine = detail::build_engine(doc, options, problems);
  if (!engine || problems.size() != before) return nullptr;
  return std::unique_ptr<Graph>(new Graph(std::move(engine)));
}

namespace {

using detail::Engine;
using detail::LogWriter;
using detail::StageRuntime;

// ---- Signals -------------------------------------------------------------------------------

extern "C" void on_stop_signal(int) { detail::g_signal_stop.store(true); }

LogWriter* g_crash_log = nullptr;

void write_all(const char* s) {
  size_t n = std::strlen(s);
  while (n > 0) {
    ssize_t w = ::write(STDERR_FILENO, s, n);
    if (w <= 0) return;
    s += w;
    n -= static_cast<size_t>(w);
  }
}

// A stage that crashes the process: say which, save what the log holds, then
// die of the same signal. Best effort (the log writer is not async-signal-safe),
// but it runs only once the process is lost anyway.
extern "C" void on_fatal_signal(int sig) {
  write_all("\nalight: fatal signal ");
  write_all(strsignal(sig));
  if (const StageRuntime* s = detail::tls_running_stage) {
    write_all(" in stage '");
    write_all(s->name.c_str());
    write_all("' (type ");
    write_all(s->type.c_str());
    write_all(")");
  }
  write_all("\n");
  if (LogWriter* log = g_crash_log) {
    g_crash_log = nullptr;
    log->drain();
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

class SignalGuard {
 public:
  explicit SignalGuard(bool stop_signals) : stop_signals_(stop_signals) {
    detail::g_signal_stop.store(false);
    struct sigaction sa {};
    if (stop_signals_) {
      sa.sa_handler = on_stop_signal;
      sigemptyset(&sa.sa_mask);
      sigaction(SIGINT, &sa, &old_int_);
      sigaction(SIGTERM, &sa, &old_term_);
    }
    sa.sa_handler = on_fatal_signal;
    sa.sa_flags = SA_RESETHAND;
    for (size_t i = 0; i < kFatal.size(); ++i) sigaction(kFatal[i], &sa, &old_fatal_[i]);
  }
  ~SignalGuard() {
    if (stop_signals_) {
      sigaction(SIGINT, &old_int_, nullptr);
      sigaction(SIGTERM, &old_term_, nullptr);
    }
    for (size_t i = 0; i < kFatal.size(); ++i) sigaction(kFatal[i], &old_fatal_[i], nullptr);
  }

 private:
  static constexpr std::array<int, 5> kFatal = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};
  bool stop_signals_;
  struct sigaction old_int_ {}, old_term_ {};
  std::array<struct sigaction, 5> old_fatal_{};
};

class ReportCollector final : public Report {
 public:
  void add_json(std::string_view key, std::string_view json) override {
    sections.emplace_back(std::string(key), std::string(json));
  }
  void add_text(std::string_view text) override { texts.emplace_back(text); }
  std::vector<std::pair<std::string, std::string>> sections;
  std::vector<std::string> texts;
};

std::string clock_name(ClockKind k) { return k == ClockKind::kSim ? "sim" : "realtime"; }

}  // namespace

RunResult Graph::run(const RunOptions& options) {
  Engine& e = *engine_;
  RunResult result;
  const ClockKind clock = options.clock.value_or(e.clock);
  e.clock = clock;
  if (options.seed) e.seed = *options.seed;
  std::optional<double> duration_s = options.duration_s ? options.duration_s : e.duration_s;
  std::optional<Duration> duration;
  if (duration_s) duration = from_seconds(*duration_s);
  e.seed_stages();
  if (auto problem = detail::arm_faults(e, options.faults)) {
    result.exit_code = kExitInvalid;
    result.stop_reason = *problem;
    return result;
  }

  // What the run will write must be writable before it starts, not found
  // unwritable after a flight.
  LogWriter log(e, options.log_dir);
  if (!log.error().empty()) {
    result.exit_code = kExitInvalid;
    result.stop_reason = log.error();
    return result;
  }
  std::ofstream report_out;
  if (!options.report_file.empty()) {
    report_out.open(options.report_file);
    if (!report_out) {
      result.exit_code = kExitInvalid;
      result.stop_reason = "cannot write the report '" + options.report_file + "': " + std::strerror(errno);
      return result;
    }
  }

  std::unique_ptr<detail::ReplayFeed> replay;
  const bool has_replayed =
      std::any_of(e.stages.begin(), e.stages.end(), [](auto& s) { return s->replayed; });
  if (has_replayed != static_cast<bool>(options.replay)) {
    result.exit_code = kExitInvalid;
    result.stop_reason =
        "a graph loaded to replay runs with its recording (RunOptions::replay), and only then";
    return result;
  }
  if (options.replay) {
    if (clock != ClockKind::kSim) {
      result.exit_code = kExitInvalid;
      result.stop_reason = "a replay runs under the sim clock";
      return result;
    }
    replay = detail::make_replay_feed(e, *options.replay, result.stop_reason);
    if (!replay) {
      result.exit_code = kExitInvalid;
      return result;
    }
  }
  e.replay = replay.get();

  std::unique_ptr<detail::SimScheduler> sim;
  std::unique_ptr<detail::RealtimeScheduler> rt;
  if (clock == ClockKind::kSim) {
    sim = std::make_unique<detail::SimScheduler>(e);
    e.scheduler = sim.get();
  } else {
    rt = std::make_unique<detail::RealtimeScheduler>(e, options.realtime_priorities);
    e.scheduler = rt.get();
    e.start_time = rt->now();
    if (e.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
      std::fprintf(stderr, "alight: warning: cannot lock memory (mlockall: %s); page faults may add latency\n",
                   std::strerror(errno));
  }

  std::unique_ptr<detail::Recorder> recorder;
  if (!e.record.path.empty()) {
    recorder = std::make_unique<detail::Recorder>(e, clock);
    if (!recorder->error().empty()) {
      e.scheduler = nullptr;
      result.exit_code = kExitInvalid;
      result.stop_reason = recorder->error();
      return result;
    }
  }

  // Start every stage; report every one that fails, then run nothing.
  std::vector<std::string> start_errors;
  for (auto& s : e.stages) {
    if (s->replayed) continue;  // a replay stands in for it
    std::string where = s->where.file + ":" + std::to_string(s->where.line) + ": stage '" + s->name + "': ";
    try {
      Status st = s->stage->start(s->ctx);
      if (st.code() == Status::Code::kError) start_errors.push_back(where + "start failed: " + st.message());
      else s->started = true;
    } catch (const std::exception& ex) {
      start_errors.push_back(where + "start threw: " + ex.what());
    }
  }
  auto stop_all = [&] {
    for (auto& s : e.stages) {
      if (!s->started) continue;
      s->started = false;
      try {
        s->stage->stop(s->ctx);
      } catch (const std::exception& ex) {
        std::fprintf(stderr, "alight: stage '%s': stop threw: %s\n", s->name.c_str(), ex.what());
      }
    }
  };
  if (!start_errors.empty()) {
    for (const std::string& m : start_errors) std::fprintf(stderr, "%s\n", m.c_str());
    stop_all();
    e.scheduler = nullptr;
    result.exit_code = kExitInvalid;
    result.stop_reason = "stages failed to start";
    return result;
  }

  // DDS taps: publish from here on; a failure to start is one warning, and the graph flies on.
  std::unique_ptr<detail::DdsTaps> taps;
  const bool dds_on = options.dds ? *options.dds : (e.dds.mode == "on" || (e.dds.mode == "auto" && !e.taps.empty()));
  if (dds_on) {
    detail::DdsSettings ds;
    ds.domain = options.dds_domain.value_or(e.dds.domain);
    ds.profile = options.dds_profile.empty() ? e.dds.profile : options.dds_profile;
    ds.timing_hz = e.dds.timing_hz;
    ds.clock = clock;
    taps = std::make_unique<detail::DdsTaps>(e, ds);
    if (!taps->active()) {
      std::fprintf(stderr, "alight: warning: DDS taps off: %s; the graph runs without them\n", taps->warning().c_str());
    } else {
      taps->start();
    }
  }
  if (recorder) recorder->start();
  if (taps || recorder)
    log.on_event = [t = taps.get(), r = recorder.get()](const detail::Event& ev,
                                                        const std::string& line) {
      if (t) t->event(ev, line);
      if (r) r->event(ev, line);
    };

  log.write_start(clock_name(clock));
  Time started, ended;
  {
    SignalGuard signals(options.handle_signals);
    g_crash_log = &log;
    if (sim) {
      sim->run(duration, log);
      started = Time{0};
      ended = sim->now();
    } else {
      log.start_thread(Duration{10'000'000});
      rt->start();
      started = e.start_time;
      rt->wait_and_stop(duration);
      ended = detail::monotonic_now();
      log.stop_thread();
    }
    g_crash_log = nullptr;
  }

  std::string reason;
  if (e.control.stop_requested()) {
    reason = e.control.reason();
    result.exit_code = e.control.exit_code();
  } else if (detail::g_signal_stop.load()) {
    reason = "stopped by signal";
  } else if (duration) {
    reason = "duration reached";
  } else {
    reason = "nothing left to run";
  }
  stop_all();
  log.write_stop(ended.ns, reason);
  if (log.suppressed() > 0 && !log.path().empty())
    std::fprintf(stderr,
                 "alight: the deadline log %s holds the first %llu events of each kind a stage; %llu more were "
                 "counted, not written (its \"suppressed\" lines; the report has every count)\n",
                 log.path().c_str(), static_cast<unsigned long long>(LogWriter::kLinesPerKind),
                 static_cast<unsigned long long>(log.suppressed()));
  if (taps) taps->stop();
  if (recorder) recorder->stop(started, ended);
  log.on_event = nullptr;

  ReportCollector collector;
  if (taps) {
    collector.add_json("dds", taps->report_json());
    collector.add_text(taps->summary_text());
  }
  if (recorder) {
    collector.add_json("recording", recorder->report_json());
    collector.add_text(recorder->summary_text());
  }
  for (auto& s : e.stages) {
    if (!s->stage) continue;
    try {
      s->stage->report(collector);
    } catch (const std::exception& ex) {
      std::fprintf(stderr, "alight: stage '%s': report threw: %s\n", s->name.c_str(), ex.what());
    }
  }
  detail::RunFacts facts;
  facts.clock = clock_name(clock);
  facts.duration_s = std::max(0.0, (ended - started).count() * 1e-9);
  facts.stop_reason = reason;
  facts.exit_code = result.exit_code;
  facts.sections = std::move(collector.sections);
  facts.texts = std::move(collector.texts);
  result.stop_reason = reason;
  result.report_json = detail::build_report(e, facts);
  if (options.print_summary) detail::print_summary(options.summary_out, e, facts);
  if (report_out.is_open()) {
    report_out << result.report_json << "\n";
    report_out.close();
    if (!report_out) {
      std::fprintf(stderr, "alight: cannot write the report '%s': %s\n", options.report_file.c_str(),
                   std::strerror(errno));
      if (result.exit_code == kExitOk) result.exit_code = kExitInvalid;
    }
  }
  e.scheduler = nullptr;
  e.replay = nullptr;
  return result;
}

}  // namespace alight
