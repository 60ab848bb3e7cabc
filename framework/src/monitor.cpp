// The deadline log writer, the summary table and the JSON report.

#include "monitor_output.hpp"

#include <alight/version.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cstring>
#include <filesystem>
#include <thread>

namespace alight::detail {

int64_t Histogram::quantile(double q) const {
  uint64_t n = count();
  if (n == 0) return 0;
  uint64_t rank = static_cast<uint64_t>(std::ceil(q * static_cast<double>(n)));
  rank = std::clamp<uint64_t>(rank, 1, n);
  uint64_t seen = 0;
  for (int i = 0; i < kBuckets; ++i) {
    seen += counts_[i].load(std::memory_order_relaxed);
    if (seen >= rank) {
      auto [lo, hi] = bounds(i);
      int64_t mid = i < kExact ? lo : lo + (hi - lo) / 2;
      return std::clamp(mid, min(), max());
    }
  }
  return max();
}

const char* event_kind_name(EventKind k) {
  switch (k) {
    case EventKind::kDeadlineMiss: return "deadline_miss";
    case EventKind::kOverrun: return "overrun";
    case EventKind::kDrop: return "drop";
    case EventKind::kError: return "error";
    case EventKind::kFault: return "fault";
    case EventKind::kBudgetMiss: return "budget_miss";
    case EventKind::kDisabled: return "disabled";
  }
  return "?";
}

// ---- Deadline log ---------------------------------------------------------------------

namespace {

std::string json_string(std::string_view s) { return nlohmann::json(std::string(s)).dump(); }

std::string seconds_text(int64_t ns) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9f", static_cast<double>(ns) * 1e-9);
  return buf;
}

std::string ms_text(int64_t ns) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", static_cast<double>(ns) * 1e-6);
  return buf;
}

}  // namespace

int64_t event_time(const Event& e) {
  switch (e.kind) {
    case EventKind::kError:
    case EventKind::kFault: return e.start_ns;
    default: return e.end_ns ? e.end_ns : e.start_ns;
  }
}

LogWriter::LogWriter(Engine& engine, const std::string& dir) : engine_(engine) {
  lost_reported_.assign(engine.stages.size(), 0);
  written_.assign(engine.stages.size(), {});
  suppressed_.assign(engine.stages.size(), {});
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  path_ = (std::filesystem::path(dir) / "deadline.jsonl").string();
  file_ = std::fopen(path_.c_str(), "w");
  if (!file_) error_ = "cannot write the deadline log '" + path_ + "': " + std::strerror(errno);
}

LogWriter::~LogWriter() {
  stop_thread();
  if (file_) std::fclose(file_);
}

void LogWriter::line(const std::string& text) {
  if (!file_) return;
  std::fwrite(text.data(), 1, text.size(), file_);
  std::fputc('\n', file_);
}

std::string LogWriter::relative(int64_t ns) const { return seconds_text(ns - engine_.start_time.ns); }

void LogWriter::write_start(const std::string& clock) {
  line(R"({"t":0.000000000,"event":"start","graph":)" + json_string(engine_.name) + R"(,"clock":")" + clock +
       R"(","seed":)" + std::to_string(engine_.seed) + "}");
  if (file_) std::fflush(file_);
}

void LogWriter::write_stop(int64_t now_ns, const std::string& reason) {
  drain();
  for (auto& s : engine_.stages)
    for (size_t k = 0; k < kKinds; ++k)
      if (uint64_t n = suppressed_[s->index][k])
        line(R"({"event":"suppressed","stage":)" + json_string(s->name) + R"(,"kind":")" +
             event_kind_name(static_cast<EventKind>(k)) + R"(","count":)" + std::to_string(n) + "}");
  line(R"({"t":)" + relative(now_ns) + R"(,"event":"stop","reason":)" + json_string(reason) + "}");
  if (file_) std::fflush(file_);
}

std::string LogWriter::format(const Event& e) const {
  const StageRuntime& s = *engine_.stages[e.stage];
  std::string out = R"({"t":)" + relative(event_time(e)) + R"(,"event":")" + event_kind_name(e.kind) +
                    R"(","stage":)" + json_string(s.name);
  switch (e.kind) {
    case EventKind::kDeadlineMiss:
      out += R"(,"run":)" + std::to_string(e.run) + R"(,"release":)" + relative(e.release_ns) + R"(,"start":)" +
             relative(e.start_ns) + R"(,"end":)" + relative(e.end_ns) + R"(,"response_ms":)" +
             ms_text(e.end_ns - e.release_ns) + R"(,"deadline_ms":)" + ms_text(e.limit) + R"(,"late_ms":)" +
             ms_text(e.value);
      break;
    case EventKind::kOverrun:
      out += R"(,"run":)" + std::to_string(e.run) + R"(,"release":)" + relative(e.release_ns) + R"(,"end":)" +
             relative(e.end_ns) + R"(,"period_ms":)" + ms_text(e.limit) + R"(,"skipped":)" + std::to_string(e.value);
      break;
    case EventKind::kDrop: {
      const InputPortImpl& in = *s.spec.inputs[e.aux];
      const Connection& c = *in.connection;
      out += R"(,"port":)" + json_string(in.name) + R"(,"from":)" + json_string(c.from->stage->name + "." + c.from->name) +
             R"(,"seq":)" + std::to_string(e.value) + R"(,"policy":")" + queue_policy_name(c.policy) +
             R"(","depth":)" + std::to_string(e.limit);
      break;
    }
    case EventKind::kError:
    case EventKind::kFault:
      out += R"(,"run":)" + std::to_string(e.run) + R"(,"release":)" + relative(e.release_ns) + R"(,"message":)" +
             json_string(e.text);
      break;
    case EventKind::kDisabled:
      out += R"(,"run":)" + std::to_string(e.run) + R"(,"reason":)" + json_string(e.text);
      break;
    case EventKind::kBudgetMiss:
      out += R"(,"path":)" + json_string(engine_.paths[e.aux]->name) + R"(,"run":)" + std::to_string(e.run) +
             R"(,"origin":)" + relative(e.release_ns) + R"(,"latency_ms":)" + ms_text(e.value) + R"(,"budget_ms":)" +
             ms_text(e.limit);
      break;
  }
  return out + "}";
}

size_t LogWriter::drain() {
  std::lock_guard<std::mutex> lock(drain_mutex_);
  batch_.clear();
  Event e;
  for (auto& s : engine_.stages)
    while (s->events.pop(e)) batch_.push_back(e);
  std::stable_sort(batch_.begin(), batch_.end(),
                   [](const Event& a, const Event& b) { return event_time(a) < event_time(b); });
  for (const Event& ev : batch_) {
    std::string text = format(ev);
    if (on_event) on_event(ev, text);
    const size_t kind = static_cast<size_t>(ev.kind);
    uint64_t& written = written_[ev.stage][kind];
    if (written < kLinesPerKind) {
      line(text);
      if (++written == kLinesPerKind)
        line(R"({"t":)" + relative(event_time(ev)) + R"(,"event":"limit","stage":)" +
             json_string(engine_.stages[ev.stage]->name) + R"(,"kind":")" + event_kind_name(ev.kind) +
             R"(","written":)" + std::to_string(kLinesPerKind) + R"(,"note":"further events of this kind are counted, not written"})");
    } else {
      ++suppressed_[ev.stage][kind];
    }
  }
  for (auto& s : engine_.stages) {
    uint64_t lost = s->stats.events_lost.load(std::memory_order_relaxed);
    if (lost != lost_reported_[s->index]) {
      line(R"({"event":"lost","stage":)" + json_string(s->name) + R"(,"count":)" +
           std::to_string(lost - lost_reported_[s->index]) + "}");
      lost_reported_[s->index] = lost;
    }
  }
  if (file_ && !batch_.empty()) std::fflush(file_);
  return batch_.size();
}

uint64_t LogWriter::suppressed() const {
  uint64_t n = 0;
  for (const auto& kinds : suppressed_)
    for (uint64_t k : kinds) n += k;
  return n;
}

void LogWriter::start_thread(Duration interval) {
  stop_.store(false);
  thread_ = std::thread([this, interval] {
    while (!stop_.load(std::memory_order_acquire)) {
      drain();
      std::this_thread::sleep_for(interval);
    }
  });
}

void LogWriter::stop_thread() {
  if (!thread_.joinable()) return;
  stop_.store(true, std::memory_order_release);
  thread_.join();
}

// ---- Summary and report --------------------------------------------------------------------

namespace {

nlohmann::ordered_json percentiles(const Histogram& h, double scale) {
  auto v = [&](double ns) { return std::round(ns * scale * 1000.0) / 1000.0; };
  return {{"p50", v(h.quantile(0.50))}, {"p90", v(h.quantile(0.90))}, {"p99", v(h.quantile(0.99))},
          {"p999", v(h.quantile(0.999))}, {"max", v(h.max())}, {"mean", v(h.mean())}};
}

std::string trigger_text(const StageRuntime& s) {
  if (s.trigger) return "on " + s.trigger->name;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g Hz", s.rate_hz);
  return buf;
}

uint64_t dropped_inputs(const StageRuntime& s) {
  uint64_t n = 0;
  for (auto& in : s.spec.inputs)
    if (in->connection) n += in->connection->dropped.load() + in->connection->stale.load();
  return n;
}

uint64_t superseded_inputs(const StageRuntime& s) {
  uint64_t n = 0;
  for (auto& in : s.spec.inputs)
    if (in->connection) n += in->connection->superseded.load();
  return n;
}

}  // namespace

std::string build_report(const Engine& engine, const RunFacts& facts) {
  nlohmann::ordered_json r;
  r["version"] = ALIGHT_VERSION;  // of the alight that wrote the report
  r["graph"] = engine.name;
  r["file"] = engine.file;
  r["clock"] = facts.clock;
  r["seed"] = engine.seed;
  r["duration_s"] = facts.duration_s;
  r["stop_reason"] = facts.stop_reason;
  r["exit_code"] = facts.exit_code;
  nlohmann::ordered_json stages = nlohmann::ordered_json::array();
  for (auto& sp : engine.stages) {
    const StageRuntime& s = *sp;
    uint64_t runs = s.stats.runs.load();
    nlohmann::ordered_json j;
    j["name"] = s.name;
    j["type"] = s.type;
    j["thread"] = engine.threads[s.thread].name;
    j["trigger"] = trigger_text(s);
    j["runs"] = runs;
    j["rate_hz"] = facts.duration_s > 0 ? std::round(runs / facts.duration_s * 1000.0) / 1000.0 : 0.0;
    j["exec_us"] = percentiles(s.stats.exec, 1e-3);
    j["jitter_us"] = percentiles(s.stats.jitter, 1e-3);
    j["deadline_ms"] = s.deadline ? nlohmann::ordered_json(s.deadline->count() * 1e-6) : nlohmann::ordered_json();
    j["deadline_misses"] = s.stats.deadline_misses.load();
    j["overruns"] = s.stats.overruns.load();
    j["dropped_inputs"] = dropped_inputs(s);
    j["superseded_inputs"] = superseded_inputs(s);
    j["errors"] = s.stats.errors.load();
    j["faults"] = s.stats.faults.load();
    j["events_lost"] = s.stats.events_lost.load();
    j["state"] = s.enabled.load() ? "enabled" : "disabled";
    stages.push_back(j);
  }
  r["stages"] = stages;
  nlohmann::ordered_json paths = nlohmann::ordered_json::array();
  for (auto& p : engine.paths) {
    nlohmann::ordered_json j;
    j["name"] = p->name;
    j["from"] = p->from->name;
    j["to"] = p->to->name;
    j["count"] = p->stats.latency.count();
    j["latency_ms"] = percentiles(p->stats.latency, 1e-6);
    j["budget_ms"] = p->budget ? nlohmann::ordered_json(p->budget->count() * 1e-6) : nlohmann::ordered_json();
    j["budget_misses"] = p->stats.budget_misses.load();
    paths.push_back(j);
  }
  r["paths"] = paths;
  nlohmann::ordered_json conns = nlohmann::ordered_json::array();
  for (auto& c : engine.connections) {
    conns.push_back({{"from", c->from->stage->name + "." + c->from->name},
                     {"to", c->to->stage->name + "." + c->to->name},
                     {"queue", c->policy == QueuePolicy::kLatest ? std::string("latest") : std::to_string(c->depth)},
                     {"policy", queue_policy_name(c->policy)},
                     {"dropped", c->dropped.load() + c->stale.load()},
                     {"superseded", c->superseded.load()}});
  }
  r["connections"] = conns;
  if (!engine.faults.empty()) {
    // What was injected, and how often it struck (a freeze: whether the run reached it).
    nlohmann::ordered_json faults = nlohmann::ordered_json::array();
    for (const auto& f : engine.faults) {
      const bool step = f->spec.kind == FaultKind::kFreeze;
      faults.push_back({{"fault", f->spec.text},
                        {"hits", step ? uint64_t{facts.duration_s * 1e9 > static_cast<double>(f->start_ns)} : f->hits}});
    }
    r["faults"] = faults;
  }
  for (const auto& [key, text] : facts.sections) {
    auto parsed = nlohmann::ordered_json::parse(text, nullptr, false);
    r[key] = parsed.is_discarded() ? nlohmann::ordered_json(text) : parsed;
  }
  return r.dump(2);
}

void print_summary(FILE* out, const Engine& engine, const RunFacts& facts) {
  std::fprintf(out, "\nalight: graph '%s' ran %.3f s (%s clock, seed %" PRIu64 "): %s\n", engine.name.c_str(),
               facts.duration_s, facts.clock.c_str(), engine.seed, facts.stop_reason.c_str());
  size_t w = 5;
  for (auto& s : engine.stages) w = std::max(w, s->name.size());
  std::fprintf(out, "\n%-*s %-10s %9s %9s | %9s %9s %9s %9s %9s | %8s | %5s %5s %5s %5s\n", static_cast<int>(w), "stage",
               "trigger", "runs", "rate/Hz", "exec p50", "p90", "p99", "p99.9", "max/us", "jit p99", "miss", "ovr",
               "drop", "err");
  for (auto& sp : engine.stages) {
    const StageRuntime& s = *sp;
    uint64_t runs = s.stats.runs.load();
    const Histogram& h = s.stats.exec;
    std::fprintf(out, "%-*s %-10s %9" PRIu64 " %9.2f | %9.1f %9.1f %9.1f %9.1f %9.1f | %8.1f | %5" PRIu64 " %5" PRIu64
                 " %5" PRIu64 " %5" PRIu64 "%s\n",
                 static_cast<int>(w), s.name.c_str(), trigger_text(s).c_str(), runs,
                 facts.duration_s > 0 ? runs / facts.duration_s : 0.0, h.quantile(0.5) * 1e-3, h.quantile(0.9) * 1e-3,
                 h.quantile(0.99) * 1e-3, h.quantile(0.999) * 1e-3, h.max() * 1e-3,
                 s.stats.jitter.quantile(0.99) * 1e-3, s.stats.deadline_misses.load(), s.stats.overruns.load(),
                 dropped_inputs(s), s.stats.errors.load() + s.stats.faults.load(),
                 s.enabled.load() ? "" : "  (disabled)");
  }
  if (!engine.paths.empty()) {
    size_t pw = 4;
    for (auto& p : engine.paths) pw = std::max(pw, p->name.size());
    std::fprintf(out, "\n%-*s %9s | %9s %9s %9s %9s %9s | %9s %6s\n", static_cast<int>(pw), "path", "count",
                 "lat p50", "p90", "p99", "p99.9", "max/ms", "budget", "misses");
    for (auto& p : engine.paths) {
      const Histogram& h = p->stats.latency;
      char budget[32] = "-";
      if (p->budget) std::snprintf(budget, sizeof budget, "%.3f", p->budget->count() * 1e-6);
      std::fprintf(out, "%-*s %9" PRIu64 " | %9.3f %9.3f %9.3f %9.3f %9.3f | %9s %6" PRIu64 "\n",
                   static_cast<int>(pw), p->name.c_str(), h.count(), h.quantile(0.5) * 1e-6, h.quantile(0.9) * 1e-6,
                   h.quantile(0.99) * 1e-6, h.quantile(0.999) * 1e-6, h.max() * 1e-6, budget,
                   p->stats.budget_misses.load());
    }
  }
  for (const std::string& t : facts.texts) std::fprintf(out, "\n%s\n", t.c_str());
  std::fflush(out);
}

}  // namespace alight::detail
