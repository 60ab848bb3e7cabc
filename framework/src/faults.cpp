#include "faults.hpp"

#include "engine.hpp"

#include <alight/checks.hpp>

#include <cmath>
#include <limits>

namespace alight::detail {
namespace {

constexpr double kMaxFaultMs = 600'000;  // a delay or a freeze: ten minutes (a window's start and length: kMaxSeconds)

struct KindName {
  FaultKind kind;
  const char* name;
  bool port;  // the target is STAGE.PORT
};
constexpr KindName kKinds[] = {{FaultKind::kDrop, "drop", true},
                               {FaultKind::kStall, "stall", false},
                               {FaultKind::kThrow, "throw", false},
                               {FaultKind::kDelay, "delay", false},
                               {FaultKind::kFreeze, "freeze", false}};

std::optional<double> number(std::string_view text, const Bounds& bounds, const char* what, std::string& error) {
  if (auto problem = check_number_text(text, bounds)) {
    error = std::string(what) + ": " + *problem;
    return std::nullopt;
  }
  return parse_number(text);
}

}  // namespace

std::optional<FaultSpec> parse_fault(std::string_view text, std::string& error) {
  FaultSpec f;
  f.text = std::string(text);
  // KIND[:TARGET][@START[+DURATION]][,key=value]...
  std::string_view head = text.substr(0, text.find(','));
  std::string_view options = head.size() < text.size() ? text.substr(head.size() + 1) : std::string_view{};
  std::string_view when;
  if (size_t at = head.find('@'); at != std::string_view::npos) when = head.substr(at + 1), head = head.substr(0, at);
  std::string_view target;
  if (size_t colon = head.find(':'); colon != std::string_view::npos)
    target = head.substr(colon + 1), head = head.substr(0, colon);

  const KindName* kind = nullptr;
  for (const KindName& k : kKinds)
    if (head == k.name) kind = &k;
  if (!kind) {
    error = "unknown kind '" + std::string(head) + "' (drop, stall, throw, delay, freeze)";
    return std::nullopt;
  }
  f.kind = kind->kind;
  if (f.kind == FaultKind::kFreeze) {
    // freeze[:THREAD+THREAD...]: the threads named, or the whole graph.
    while (!target.empty()) {
      std::string_view t = target.substr(0, target.find('+'));
      target = t.size() < target.size() ? target.substr(t.size() + 1) : std::string_view{};
      if (t.empty()) {
        error = "freeze:THREAD+THREAD... names threads, none of them empty";
        return std::nullopt;
      }
      f.threads.emplace_back(t);
    }
  } else if (target.empty()) {
    error = std::string(kind->name) + " needs a target: " + kind->name + (kind->port ? ":STAGE.PORT" : ":STAGE");
    return std::nullopt;
  } else if (kind->port) {
    const size_t dot = target.find('.');
    if (dot == std::string_view::npos || dot == 0 || dot + 1 == target.size()) {
      error = "drop needs a port: drop:STAGE.PORT";
      return std::nullopt;
    }
    f.stage = std::string(target.substr(0, dot));
    f.port = std::string(target.substr(dot + 1));
  } else {
    f.stage = std::string(target);
  }

  if (!when.empty()) {
    std::string_view start = when.substr(0, when.find('+'));
    auto s = number(start, Bounds::closed(0, kMaxSeconds), "start [s]", error);
    if (!s) return std::nullopt;
    f.start_s = *s;
    if (start.size() < when.size()) {
      auto d = number(when.substr(start.size() + 1), Bounds::above(0, kMaxSeconds), "duration [s]", error);
      if (!d) return std::nullopt;
      f.duration_s = *d;
    }
  }

  bool has_ms = false;
  while (!options.empty()) {
    std::string_view item = options.substr(0, options.find(','));
    options = item.size() < options.size() ? options.substr(item.size() + 1) : std::string_view{};
    const size_t eq = item.find('=');
    std::string_view key = item.substr(0, eq), value = eq == std::string_view::npos ? "" : item.substr(eq + 1);
    if (key == "p") {
      auto p = number(value, Bounds::above(0, 1), "p", error);
      if (!p) return std::nullopt;
      f.probability = *p;
    } else if (key == "ms") {
      auto ms = number(value, Bounds::above(0, kMaxFaultMs), "ms", error);
      if (!ms) return std::nullopt;
      f.ms = *ms;
      has_ms = true;
    } else {
      error = "unknown option '" + std::string(item) + "' (p=PROBABILITY, ms=MILLISECONDS)";
      return std::nullopt;
    }
  }
  const bool needs_ms = f.kind == FaultKind::kDelay || f.kind == FaultKind::kFreeze;
  if (needs_ms != has_ms) {
    error = needs_ms ? std::string(kind->name) + " needs ms=MILLISECONDS" : std::string(kind->name) + " takes no ms";
    return std::nullopt;
  }
  if (f.kind == FaultKind::kFreeze && (f.duration_s || f.probability != 1)) {
    error = "freeze happens once, at its start, for its ms: it takes no +DURATION and no p";
    return std::nullopt;
  }
  return f;
}

bool ArmedFault::strikes(int64_t since_start_ns) {
  if (!in_window(since_start_ns)) return false;
  if (spec.probability < 1 && std::uniform_real_distribution<double>(0, 1)(rng) >= spec.probability) return false;
  ++hits;
  return true;
}

std::optional<std::string> arm_faults(Engine& engine, const std::vector<std::string>& specs) {
  // Every spec is checked before any is attached: a problem arms nothing.
  struct Target {
    std::unique_ptr<ArmedFault> fault;
    StageRuntime* stage = nullptr;
    OutputPortImpl* port = nullptr;
  };
  std::vector<Target> armed;
  bool freeze_armed = engine.freeze != nullptr;
  for (size_t i = 0; i < specs.size(); ++i) {
    std::string error;
    auto spec = parse_fault(specs[i], error);
    auto problem = [&](const std::string& why) { return "fault '" + specs[i] + "': " + why; };
    if (!spec) return problem(error);
    Target t;
    t.fault = std::make_unique<ArmedFault>();
    ArmedFault& a = *t.fault;
    a.spec = *spec;
    a.start_ns = static_cast<int64_t>(std::llround(spec->start_s * 1e9));
    if (spec->kind == FaultKind::kFreeze) a.end_ns = a.start_ns + static_cast<int64_t>(std::llround(spec->ms * 1e6));
    else if (spec->duration_s) a.end_ns = a.start_ns + static_cast<int64_t>(std::llround(*spec->duration_s * 1e9));
    else a.end_ns = std::numeric_limits<int64_t>::max();  // to the end (a throw: its first strike ends it)
    a.rng.seed(mix64(engine.seed ^ hash_name(spec->text) ^ (0x6661756c74ull + i)));
    if (spec->kind == FaultKind::kFreeze) {
      if (freeze_armed) return problem("one freeze a run");
      freeze_armed = true;
      a.frozen_threads.assign(engine.threads.size(), spec->threads.empty());
      for (const std::string& name : spec->threads) {
        size_t t = 0;
        while (t < engine.threads.size() && engine.threads[t].name != name) ++t;
        if (t == engine.threads.size()) return problem("no thread '" + name + "' in the graph");
        a.frozen_threads[t] = true;
      }
    } else {
      t.stage = engine.find_stage(spec->stage);
      if (!t.stage) return problem("no stage '" + spec->stage + "' in the graph");
      if (spec->kind == FaultKind::kDrop) {
        for (auto& o : t.stage->spec.outputs)
          if (o->name == spec->port) t.port = o.get();
        if (!t.port) return problem("stage '" + spec->stage + "' has no output '" + spec->port + "'");
      }
    }
    armed.push_back(std::move(t));
  }
  for (Target& t : armed) {
    ArmedFault* a = t.fault.get();
    if (t.port) t.port->drop_faults.push_back(a);
    else if (t.stage) t.stage->run_faults.push_back(a);
    else engine.freeze = a;
    engine.faults.push_back(std::move(t.fault));
  }
  return std::nullopt;
}

}  // namespace alight::detail
