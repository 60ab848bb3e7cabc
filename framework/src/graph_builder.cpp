// Builds an Engine from a parsed graph file and checks everything that can be
// checked before the first tick. Every problem is collected, none stops the
// search for the next one, so a user sees all of them at once.

#include "graph_builder.hpp"

#include "plugin_registry.hpp"

#include <alight/checks.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <set>

namespace fs = std::filesystem;

namespace alight::detail {
namespace {

size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

/// " (did you mean 'x'?)" when one candidate is close, else " (known: a, b, c)".
std::string suggest(std::string_view name, const std::vector<std::string>& candidates, std::string_view what) {
  const std::string* best = nullptr;
  size_t best_d = SIZE_MAX;
  for (const std::string& c : candidates) {
    size_t d = edit_distance(name, c);
    if (d < best_d) best_d = d, best = &c;
  }
  for (const std::string& c : candidates)  // "input" for "in", "output" for "out"
    if (!c.empty() && (name.rfind(c, 0) == 0 || std::string_view(c).rfind(name, 0) == 0)) best = &c, best_d = 0;
  if (best && best_d <= std::max<size_t>(2, name.size() / 4)) return " (did you mean '" + *best + "'?)";
  if (candidates.empty()) return " (there are no " + std::string(what) + ")";
  std::string s = " (" + std::string(what) + ": ";
  for (size_t i = 0; i < candidates.size() && i < 12; ++i) s += (i ? ", " : "") + candidates[i];
  if (candidates.size() > 12) s += ", ...";
  return s + ")";
}

bool valid_name(std::string_view n) {
  if (n.empty()) return false;
  for (char c : n)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

// What times and rates may be: within kMaxSeconds, so that every sum of them
// the schedulers make fits alight's int64 nanoseconds.
constexpr Bounds kSeconds = Bounds::above(0, kMaxSeconds);
constexpr Bounds kPositiveMs = Bounds::above(0, kMaxSeconds * 1e3);
constexpr Bounds kMs = Bounds::closed(0, kMaxSeconds * 1e3);
constexpr Bounds kRateHz = Bounds::closed(1 / kMaxSeconds, 1e9);  // periods from 1 ns to kMaxSeconds

Duration ms_to_duration(double ms) { return Duration{static_cast<int64_t>(std::llround(ms * 1e6))}; }

std::string format_ms(Duration d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g ms", static_cast<double>(d.count()) * 1e-6);
  return buf;
}

class Builder {
 public:
  Builder(const GraphDoc& doc, const LoadOptions& options, std::vector<Problem>& problems)
      : doc_(doc), options_(options), problems_(problems), engine_(std::make_unique<Engine>()) {}

  std::unique_ptr<Engine> build() {
    size_t problems_before = problems_.size();
    engine_->file = doc_.root.file;
    graph_attributes();
    plugin_dirs();
    threads();
    plugins();
    for (const XmlElement& e : doc_.elements)
      if (e.tag == "stage") stage(e);
    command_line_sets();
    validate_stages();
    for (const XmlElement& e : doc_.elements)
      if (e.tag == "connect") connection(e);
    check_inputs();
    check_cycles();
    for (const XmlElement& e : doc_.elements)
      if (e.tag == "path") path(e);
    for (const XmlElement& e : doc_.elements)
      if (e.tag == "tap") tap(e);
    record();
    if (problems_.size() != problems_before) return nullptr;
    rank_stages();
    return std::move(engine_);
  }

 private:
  // ---- helpers ------------------------------------------------------------------

  void problem(const XmlElement& at, std::string message) {
    problems_.push_back(Problem{at.file, at.line, std::move(message)});
  }

  template <class T>
  std::optional<T> number(const XmlElement& e, std::string_view attr, std::string_view context) {
    const std::string* v = e.attr(attr);
    if (!v) return std::nullopt;
    T out{};
    if (auto err = parse_value(*v, out)) {
      problem(e, std::string(context) + "attribute " + std::string(attr) + ": " + *err);
      return std::nullopt;
    }
    return out;
  }

  /// A number attribute, which must lie within `bounds`.
  std::optional<double> bounded(const XmlElement& e, std::string_view attr, std::string_view context,
                                const Bounds& bounds) {
    auto v = number<double>(e, attr, context);
    if (!v) return v;
    if (auto err = bounds.check(*v)) {
      problem(e, std::string(context) + "attribute " + std::string(attr) + ": " + *err);
      return std::nullopt;
    }
    return v;
  }

  template <class E>
  std::optional<E> choice(const XmlElement& e, std::string_view attr, std::string_view context,
                          const std::vector<std::pair<std::string_view, E>>& options) {
    const std::string* v = e.attr(attr);
    if (!v) return std::nullopt;
    std::string allowed;
    for (const auto& [name, value] : options) {
      if (*v == name) return value;
      allowed += (allowed.empty() ? "" : "|") + std::string(name);
    }
    problem(e, std::string(context) + "attribute " + std::string(attr) + ": '" + *v + "' is not one of " + allowed);
    return std::nullopt;
  }

  std::string stage_context(const XmlElement& e) {
    const std::string* n = e.attr("name");
    return "stage '" + (n ? *n : std::string("?")) + "': ";
  }

  std::vector<std::string> stage_names() const {
    std::vector<std::string> v;
    for (auto& s : engine_->stages) v.push_back(s->name);
    return v;
  }

  // ---- graph-level ------------------------------------------------------------------

  void graph_attributes() {
    const XmlElement& root = doc_.root;
    if (root.tag.empty()) return;  // unreadable file, already reported
    const std::string* name = root.attr("name");
    engine_->name = name ? *name : fs::path(root.file).stem().string();
    if (auto c = choice<ClockKind>(root, "clock", "graph: ",
                                   {{"sim", ClockKind::kSim}, {"realtime", ClockKind::kRealtime}}))
      engine_->clock = *c;
    if (auto d = bounded(root, "duration_s", "graph: ", kSeconds)) engine_->duration_s = *d;
    if (auto s = number<int64_t>(root, "seed", "graph: ")) {
      if (*s < 0) problem(root, "graph: attribute seed: must not be negative");
      else engine_->seed = static_cast<uint64_t>(*s);
    }
    if (auto b = number<bool>(root, "lock_memory", "graph: ")) engine_->lock_memory = *b;
    if (auto m = choice<std::string_view>(root, "dds", "graph: ", {{"auto", "auto"}, {"on", "on"}, {"off", "off"}}))
      engine_->dds.mode = *m;
    if (auto d = number<int64_t>(root, "dds_domain", "graph: ")) {
      if (*d < 0 || *d > 232) problem(root, "graph: attribute dds_domain: " + std::to_string(*d) + " is out of range [0, 232]");
      else engine_->dds.domain = static_cast<int>(*d);
    }
    if (const std::string* p = root.attr("dds_profile")) {
      if (*p == "loopback" || p->empty()) {
        engine_->dds.profile = *p;
      } else {
        fs::path f = *p;
        if (f.is_relative()) f = fs::path(root.dir) / f;
        engine_->dds.profile = f.lexically_normal().string();
      }
    }
    if (auto r = bounded(root, "dds_timing_hz", "graph: ", kRateHz)) engine_->dds.timing_hz = *r;
  }

  void plugin_dirs() {
    for (const XmlElement& e : doc_.elements) {
      if (e.tag != "plugin_dir") continue;
      fs::path p = *e.attr("path");
      if (p.is_relative()) p = fs::path(e.dir) / p;
      std::error_code ec;
      if (!fs::is_directory(p, ec)) problem(e, "plugin_dir '" + *e.attr("path") + "' is not a folder (" + p.string() + ")");
      dirs_.push_back(p.lexically_normal().string());
    }
    for (const std::string& d : options_.plugin_dirs) dirs_.push_back(d);
    if (options_.default_plugin_dirs)
      for (const std::string& d : PluginRegistry::default_dirs()) dirs_.push_back(d);
  }

  void plugins() {
    PluginRegistry& registry = PluginRegistry::instance();
    for (const XmlElement& e : doc_.elements) {
      if (e.tag != "plugin") continue;
      std::optional<std::string> err;
      if (const std::string* path = e.attr("path")) {
        fs::path p = *path;
        if (p.is_relative()) p = fs::path(e.dir) / p;
        err = registry.load_file(p.lexically_normal().string());
      } else {
        err = registry.load_named(*e.attr("name"), dirs_);
      }
      if (err) problem(e, *err);
    }
  }

  void threads() {
    engine_->threads.push_back(ThreadConfig{"main", 0, -1, 0, {doc_.root.file, doc_.root.line}});
    for (const XmlElement& e : doc_.elements) {
      if (e.tag != "thread") continue;
      const std::string& name = *e.attr("name");
      std::string ctx = "thread '" + name + "': ";
      if (!valid_name(name)) problem(e, ctx + "name must be [A-Za-z0-9_]+");
      ThreadConfig* t = nullptr;
      for (ThreadConfig& existing : engine_->threads)
        if (existing.name == name) t = &existing;
      if (t && name != "main") {
        problem(e, ctx + "declared twice (first at line " + std::to_string(t->where.line) + ")");
        continue;
      }
      if (!t) {
        engine_->threads.push_back(ThreadConfig{name, 0, -1, 0, {}});
        t = &engine_->threads.back();
      }
      t->where = {e.file, e.line};
      if (auto p = number<int64_t>(e, "priority", ctx)) {
        if (*p < 0 || *p > 99) problem(e, ctx + "attribute priority: " + std::to_string(*p) + " is out of range [0, 99]");
        else t->priority = static_cast<int>(*p);
      }
      if (auto sp = number<int64_t>(e, "spin_us", ctx)) {
        if (*sp < 0 || *sp > 10000) problem(e, ctx + "attribute spin_us: " + std::to_string(*sp) + " is out of range [0, 10000]");
        else t->spin_us = static_cast<int>(*sp);
      }
      if (t->spin_us > 0 && t->priority > 0)
        problem(e, ctx + "spin_us needs normal scheduling: a spinning SCHED_FIFO thread could starve the others");
      if (auto c = number<int64_t>(e, "cpu", ctx)) {
        if (*c < 0 || *c > 1023) problem(e, ctx + "attribute cpu: " + std::to_string(*c) + " is out of range [0, 1023]");
        else t->cpu = static_cast<int>(*c);
      }
    }
  }

  // ---- stages ---------------------------------------------------------------------------

  std::optional<StageTypeEntry> find_type(const std::string& type) {
    PluginRegistry& registry = PluginRegistry::instance();
    if (auto t = registry.find(type)) return t;
    // Types are named "plugin.stage" by convention: try that plugin, then
    // "plugin_stage" (a plugin of one stage family, as sim_camera for
    // sim.camera), before opening every plugin on the path.
    if (size_t dot = type.find('.'); dot != std::string::npos && dot > 0) {
      const std::string plugin = type.substr(0, dot);
      for (const std::string& name : {plugin, plugin + "_" + type.substr(dot + 1)})
        if (!registry.load_named(name, dirs_))
          if (auto t = registry.find(type)) return t;
    }
    if (!scanned_) {
      scanned_ = true;
      registry.load_all(dirs_, scan_errors_);
    }
    return registry.find(type);
  }

  /// What `find` finds in the loaded plugins, else after loading every plugin on the path once.
  template <class Find>
  auto find_loading_all(Find&& find) {
    if (auto c = find(PluginRegistry::instance())) return c;
    if (!scanned_) {
      scanned_ = true;
      PluginRegistry::instance().load_all(dirs_, scan_errors_);
    }
    return find(PluginRegistry::instance());
  }

  std::optional<TapCodecEntry> find_codec(const std::string& type) {
    return find_loading_all([&](PluginRegistry& r) { return r.find_codec(type); });
  }

  void stage(const XmlElement& e) {
    const std::string& name = *e.attr("name");
    const std::string& type = *e.attr("type");
    std::string ctx = "stage '" + name + "': ";
    if (!valid_name(name)) {
      problem(e, ctx + "name must be [A-Za-z0-9_]+ (it is used as stage.port)");
      return;
    }
    if (StageRuntime* existing = engine_->find_stage(name)) {
      problem(e, ctx + "declared twice (first at " + existing->where.file + ":" + std::to_string(existing->where.line) + ")");
      return;
    }
    if (replayed_stage(e, name, type)) return;
    auto entry = find_type(type);
    if (!entry) {
      std::vector<std::string> known;
      for (const StageTypeEntry& t : PluginRegistry::instance().types()) known.push_back(t.type->type_name);
      std::string msg = ctx + "unknown stage type '" + type + "'" + suggest(type, known, "known types");
      for (const std::string& err : scan_errors_) msg += "; also: " + err;
      problem(e, msg);
      failed_stages_.insert(name);
      return;
    }
    auto s = std::make_unique<StageRuntime>(engine_.get(), static_cast<int>(engine_->stages.size()), name);
    StageRuntime& st = *s;
    st.type = type;
    st.where = {e.file, e.line};
    st.base_dir = e.dir;
    st.type_entry = entry->type;
    char error[256] = {};
    st.stage = entry->type->create(error, sizeof error);
    if (!st.stage) {
      problem(e, ctx + "type '" + type + "' failed to construct: " + error);
      failed_stages_.insert(name);
      return;
    }
    try {
      StageSpec spec(&st.spec);
      st.stage->declare(spec);
    } catch (const std::exception& ex) {
      st.spec.problems.push_back(std::string("declare() threw: ") + ex.what());
    }
    for (auto& p : st.spec.params)  // after declare(): ranges are set after the default
      if (auto err = p->check_default()) st.spec.problems.push_back("parameter '" + p->name + "': default " + *err);
    for (const std::string& p : st.spec.problems)
      problem(e, ctx + "type '" + type + "' (plugin " + entry->plugin->name + ") declares badly: " + p);
    params(e, st, ctx);
    timing(e, st, ctx);
    engine_->stages.push_back(std::move(s));
  }

  /// A stage whose outputs a replay supplies: not created, its outputs as the recording
  /// has them, its inputs, parameters and timing gone with it.
  bool replayed_stage(const XmlElement& e, const std::string& name, const std::string& type) {
    std::vector<std::pair<std::string, std::string>> outputs;  // port name, message type
    for (const auto& [port, message_type] : options_.replayed_ports)
      if (port.size() > name.size() && port.compare(0, name.size(), name) == 0 &&
          port[name.size()] == '.')
        outputs.emplace_back(port.substr(name.size() + 1), message_type);
    if (outputs.empty()) return false;
    auto s = std::make_unique<StageRuntime>(engine_.get(), static_cast<int>(engine_->stages.size()),
                                            name);
    s->type = type;
    s->where = {e.file, e.line};
    s->base_dir = e.dir;
    s->replayed = true;
    for (const auto& [port, message_type] : outputs) {
      auto codec = find_record_codec(message_type);
      if (!codec) {
        problem(e, "stage '" + name + "': the recording's port '" + name + "." + port +
                       "' carries '" + message_type +
                       "', which no loaded plugin has a record codec for");
        continue;
      }
      const alight_record_codec& c = *codec->codec;
      TypeInfo info{c.message_type, c.message_size, c.message_align, c.envelope_size,
                    c.envelope_align};
      s->spec.add_output_impl(port, info)->replayed = true;
    }
    engine_->stages.push_back(std::move(s));
    return true;
  }

  std::optional<RecordCodecEntry> find_record_codec(const std::string& type) {
    return find_loading_all([&](PluginRegistry& r) { return r.find_record_codec(type); });
  }

  void params(const XmlElement& e, StageRuntime& st, const std::string& ctx) {
    std::map<std::string, int> seen;
    for (const XmlElement& p : e.children) {
      const std::string& pname = *p.attr("name");
      if (auto it = seen.find(pname); it != seen.end()) {
        problem(p, ctx + "parameter '" + pname + "' given twice (first at line " + std::to_string(it->second) + ")");
        continue;
      }
      seen[pname] = p.line;
      set_param(st, pname, *p.attr("value"), [&](std::string m) { problem(p, ctx + m); });
    }
  }

  void set_param(StageRuntime& st, const std::string& pname, const std::string& value,
                 const std::function<void(std::string)>& report) {
    ParamBase* param = st.spec.find_param(pname);
    if (!param) {
      std::vector<std::string> names;
      for (auto& q : st.spec.params) names.push_back(q->name);
      report("unknown parameter '" + pname + "' for type '" + st.type + "'" + suggest(pname, names, "parameters"));
      return;
    }
    if (auto err = param->set(value))
      report("parameter '" + pname + "' (" + std::string(param->type_name()) + (param->unit.empty() ? "" : ", " + param->unit) + "): " + *err);
  }

  void timing(const XmlElement& e, StageRuntime& st, const std::string& ctx) {
    auto rate = bounded(e, "rate_hz", ctx, kRateHz);
    const std::string* trigger = e.attr("trigger");
    if (e.attr("rate_hz") && trigger) {
      problem(e, ctx + "give rate_hz or trigger, not both");
    } else if (!e.attr("rate_hz") && !trigger) {
      problem(e, ctx + "give rate_hz (run periodically) or trigger=\"<input>\" (run when that input receives a message)");
    }
    if (rate) {
      st.rate_hz = *rate;
      st.period = Duration{static_cast<int64_t>(std::llround(1e9 / *rate))};
    }
    if (trigger) {
      st.trigger = st.spec.find_input(*trigger);
      if (!st.trigger) {
        std::vector<std::string> names;
        for (auto& in : st.spec.inputs) names.push_back(in->name);
        problem(e, ctx + "trigger '" + *trigger + "' is not an input of type '" + st.type + "'" + suggest(*trigger, names, "inputs"));
      }
    }
    if (auto off = bounded(e, "offset_ms", ctx, kMs)) {
      st.offset = ms_to_duration(*off);
      if (!rate) problem(e, ctx + "offset_ms applies to periodic stages (rate_hz) only");
      else if (st.offset >= st.period) problem(e, ctx + "offset_ms " + format_ms(st.offset) + " is not shorter than the period " + format_ms(st.period));
    }
    if (auto d = bounded(e, "deadline_ms", ctx, kPositiveMs)) {
      st.deadline = ms_to_duration(*d);
      if (rate && *st.deadline > st.period)
        problem(e, ctx + "deadline " + format_ms(*st.deadline) + " is longer than the period " + format_ms(st.period) +
                       " (rate_hz " + format_value(*rate) + ")");
    }
    if (auto m = choice<MissPolicy>(e, "on_miss", ctx,
                                    {{"log", MissPolicy::kLog}, {"disable", MissPolicy::kDisable}, {"stop", MissPolicy::kStop}}))
      st.on_miss = *m;
    if (e.attr("on_miss") && !e.attr("deadline_ms")) problem(e, ctx + "on_miss needs a deadline_ms");
    if (auto p = choice<ErrorPolicy>(e, "on_error", ctx,
                                     {{"continue", ErrorPolicy::kContinue}, {"disable", ErrorPolicy::kDisable}, {"stop", ErrorPolicy::kStop}}))
      st.on_error = *p;
    if (auto p = choice<ErrorPolicy>(e, "on_fault", ctx, {{"disable", ErrorPolicy::kDisable}, {"stop", ErrorPolicy::kStop}}))
      st.on_fault = *p;
    if (auto x = bounded(e, "sim_exec_ms", ctx, kMs)) st.sim_exec = ms_to_duration(*x);
    if (auto x = bounded(e, "sim_latency_ms", ctx, kMs)) st.sim_latency = ms_to_duration(*x);
    if (const std::string* th = e.attr("thread")) {
      int found = -1;
      for (size_t i = 0; i < engine_->threads.size(); ++i)
        if (engine_->threads[i].name == *th) found = static_cast<int>(i);
      if (found < 0) {
        std::vector<std::string> names;
        for (auto& t : engine_->threads) names.push_back(t.name);
        problem(e, ctx + "thread '" + *th + "' is not declared (declare it with <thread name=\"" + *th + "\"/>)");
      } else {
        st.thread = found;
      }
    }
  }

  void command_line_sets() {
    for (const std::string& s : options_.sets) {
      auto report = [&](std::string m) { problems_.push_back(Problem{"", 0, "--set " + s + ": " + m}); };
      size_t eq = s.find('=');
      size_t dot = s.find('.');
      if (eq == std::string::npos || dot == std::string::npos || dot > eq) {
        report("expected stage.param=value");
        continue;
      }
      std::string sname = s.substr(0, dot), pname = s.substr(dot + 1, eq - dot - 1), value = s.substr(eq + 1);
      StageRuntime* st = engine_->find_stage(sname);
      if (!st) {
        if (!failed_stages_.count(sname)) report("no stage '" + sname + "'" + suggest(sname, stage_names(), "stages"));
        continue;
      }
      if (!st->replayed)
        set_param(*st, pname, value, report);  // a replayed stage has no parameters
    }
  }

  /// Each stage's own check of its parameters against each other, once all are set.
  void validate_stages() {
    for (const auto& st : engine_->stages) {
      if (st->replayed) continue;  // no stage object: a replay stands in for it
      const std::string ctx = "stage '" + st->name + "': ";
      std::string message;
      try {
        const Status s = st->stage->validate();
        if (!s.is_ok()) message = s.message();
      } catch (const std::exception& ex) {
        message = std::string("validate() threw: ") + ex.what();
      }
      if (!message.empty())
        problems_.push_back(Problem{st->where.file, st->where.line, ctx + message});
    }
  }

  // ---- connections ------------------------------------------------------------------------

  struct Endpoint {
    StageRuntime* stage = nullptr;
    std::string port;
  };

  std::optional<Endpoint> endpoint(const XmlElement& e, const std::string& text, const std::string& ctx) {
    size_t dot = text.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == text.size()) {
      problem(e, ctx + "'" + text + "' is not stage.port");
      return std::nullopt;
    }
    std::string sname = text.substr(0, dot);
    StageRuntime* st = engine_->find_stage(sname);
    if (!st) {
      if (!failed_stages_.count(sname)) problem(e, ctx + "no stage '" + sname + "'" + suggest(sname, stage_names(), "stages"));
      return std::nullopt;
    }
    return Endpoint{st, text.substr(dot + 1)};
  }

  static std::vector<std::string> port_names(const StageRuntime& st, bool outputs) {
    std::vector<std::string> v;
    if (outputs)
      for (auto& p : st.spec.outputs) v.push_back(p->name);
    else
      for (auto& p : st.spec.inputs) v.push_back(p->name);
    return v;
  }

  OutputPortImpl* output_port(const XmlElement& e, const Endpoint& ep, const std::string& ctx) {
    if (OutputPortImpl* out = ep.stage->spec.find_output(ep.port)) return out;
    if (ep.stage->replayed) {
      problem(e, ctx + "stage '" + ep.stage->name + "' is replayed, and the recording has no '" +
                     ep.stage->name + "." + ep.port +
                     "' (record it too, or leave the stage out of the replay)");
      return nullptr;
    }
    if (ep.stage->spec.find_input(ep.port))
      problem(e, ctx + "'" + ep.stage->name + "." + ep.port + "' is an input; this end must name an output");
    else
      problem(e, ctx + "stage '" + ep.stage->name + "' (type " + ep.stage->type + ") has no output '" + ep.port + "'" +
                     suggest(ep.port, port_names(*ep.stage, true), "outputs"));
    return nullptr;
  }

  void connection(const XmlElement& e) {
    const std::string& from = *e.attr("from");
    const std::string& to = *e.attr("to");
    std::string ctx = "connect " + from + " -> " + to + ": ";
    auto a = endpoint(e, from, ctx);
    auto b = endpoint(e, to, ctx);
    QueuePolicy policy = QueuePolicy::kLatest;
    size_t depth = 1;
    if (const std::string* q = e.attr("queue"); q && *q != "latest") {
      int64_t n = 0;
      if (parse_value(*q, n) || n < 1 || n > 65536) {
        problem(e, ctx + "attribute queue: '" + *q + "' is not 'latest' or a depth from 1 to 65536");
      } else {
        policy = QueuePolicy::kDropOldest;
        depth = static_cast<size_t>(n);
      }
    }
    if (auto f = choice<QueuePolicy>(e, "full", ctx, {{"drop_oldest", QueuePolicy::kDropOldest}, {"drop_newest", QueuePolicy::kDropNewest}})) {
      if (policy == QueuePolicy::kLatest) problem(e, ctx + "attribute full applies to a bounded queue (queue=\"N\")");
      else policy = *f;
    }
    bool delayed = number<bool>(e, "delay", ctx).value_or(false);
    if (!a || !b) return;
    if (b->stage->replayed) return;  // the replayed stage's inputs went with it
    OutputPortImpl* out = output_port(e, *a, ctx);
    InputPortImpl* in = b->stage->spec.find_input(b->port);
    if (!in) {
      if (b->stage->spec.find_output(b->port))
        problem(e, ctx + "'" + to + "' is an output; 'to' must name an input");
      else
        problem(e, ctx + "stage '" + b->stage->name + "' (type " + b->stage->type + ") has no input '" + b->port + "'" +
                       suggest(b->port, port_names(*b->stage, false), "inputs"));
    }
    if (in) attempted_.insert(in);  // a failed connection is reported once, not also as "not connected"
    if (!out || !in) return;
    if (out->type.name != in->type.name || out->type.size != in->type.size) {
      std::string detail = out->type.name == in->type.name
                               ? " (same name, different layout: " + std::to_string(out->type.size) + " vs " +
                                     std::to_string(in->type.size) + " bytes; rebuild the plugins)"
                               : "";
      problem(e, ctx + "type mismatch: '" + from + "' sends " + out->type_name + ", '" + to + "' takes " +
                     in->type_name + detail);
      return;
    }
    if (in->connection) {
      const Connection& c = *in->connection;
      if (c.from == out)
        problem(e, ctx + "connected twice (first at line " + std::to_string(c.where.line) + ")");
      else
        problem(e, ctx + "input '" + to + "' is already connected to '" + c.from->stage->name + "." + c.from->name +
                       "' (line " + std::to_string(c.where.line) + "); an input takes one connection");
      return;
    }
    auto c = std::make_unique<Connection>(out, in, policy, depth, delayed, Location{e.file, e.line});
    out->connections.push_back(c.get());
    in->connection = c.get();
    engine_->connections.push_back(std::move(c));
  }

  void check_inputs() {
    for (auto& st : engine_->stages) {
      XmlElement at;
      at.file = st->where.file;
      at.line = st->where.line;
      for (auto& in : st->spec.inputs) {
        if (in->connection || attempted_.count(in.get())) continue;
        if (st->trigger == in.get())
          problem(at, "stage '" + st->name + "': trigger input '" + in->name + "' is not connected");
        else if (!in->optional)
          problem(at, "stage '" + st->name + "': required input '" + in->name + "' (" + in->type_name + ") is not connected");
      }
    }
  }

  // Strongly connected components (Tarjan), over the connections `use` accepts.
  std::vector<std::vector<int>> cycles(const std::function<bool(const Connection&)>& use) {
    int n = static_cast<int>(engine_->stages.size());
    std::vector<std::vector<int>> adj(n);
    std::vector<bool> self(n, false);
    for (auto& c : engine_->connections) {
      if (!use(*c)) continue;
      int a = c->from->stage->index, b = c->to->stage->index;
      adj[a].push_back(b);
      if (a == b) self[a] = true;
    }
    std::vector<int> index(n, -1), low(n, 0), stack;
    std::vector<bool> on(n, false);
    std::vector<std::vector<int>> out;
    int counter = 0;
    std::function<void(int)> visit = [&](int v) {
      index[v] = low[v] = counter++;
      stack.push_back(v);
      on[v] = true;
      for (int w : adj[v]) {
        if (index[w] < 0) {
          visit(w);
          low[v] = std::min(low[v], low[w]);
        } else if (on[w]) {
          low[v] = std::min(low[v], index[w]);
        }
      }
      if (low[v] == index[v]) {
        std::vector<int> comp;
        int w;
        do {
          w = stack.back();
          stack.pop_back();
          on[w] = false;
          comp.push_back(w);
        } while (w != v);
        if (comp.size() > 1 || self[v]) {
          std::sort(comp.begin(), comp.end());
          out.push_back(comp);
        }
      }
    };
    for (int v = 0; v < n; ++v)
      if (index[v] < 0) visit(v);
    return out;
  }

  void report_cycle(const std::vector<int>& comp, const std::function<bool(const Connection&)>& use,
                    const std::string& what) {
    // Walk one cycle inside the component, for the message.
    std::set<int> in(comp.begin(), comp.end());
    std::vector<int> order{comp.front()};
    const Connection* first = nullptr;
    std::set<int> visited{comp.front()};
    int v = comp.front();
    for (size_t guard = 0; guard <= comp.size(); ++guard) {
      const Connection* next = nullptr;
      for (auto& c : engine_->connections)
        if (use(*c) && c->from->stage->index == v && in.count(c->to->stage->index)) {
          next = c.get();
          if (!visited.count(c->to->stage->index) || c->to->stage->index == comp.front()) break;
        }
      if (!next) break;
      if (!first) first = next;
      v = next->to->stage->index;
      order.push_back(v);
      if (visited.count(v)) break;
      visited.insert(v);
    }
    std::string chain;
    for (size_t i = 0; i < order.size(); ++i) chain += (i ? " -> " : "") + engine_->stages[order[i]]->name;
    XmlElement at;
    at.file = first ? first->where.file : engine_->stages[comp.front()]->where.file;
    at.line = first ? first->where.line : engine_->stages[comp.front()]->where.line;
    problem(at, what + chain);
  }

  void check_cycles() {
    auto undelayed = [](const Connection& c) { return !c.delayed; };
    for (const auto& comp : cycles(undelayed))
      report_cycle(comp, undelayed, "cycle without a delay (mark one of its connections delay=\"true\"): ");
    // A loop of stages that only trigger each other would run forever in one instant.
    auto triggering = [](const Connection& c) { return c.to->stage->trigger == c.to; };
    for (const auto& comp : cycles(triggering)) {
      bool all_triggered = true;
      for (int v : comp) all_triggered = all_triggered && engine_->stages[v]->trigger;
      if (all_triggered)
        report_cycle(comp, triggering, "stages trigger each other in a loop with no periodic stage, it would never rest: ");
    }
  }

  void rank_stages() {
    // Kahn's algorithm over undelayed connections; ties in declaration order,
    // so that the sim order is a function of the graph file alone.
    int n = static_cast<int>(engine_->stages.size());
    std::vector<int> indegree(n, 0);
    for (auto& c : engine_->connections)
      if (!c->delayed) ++indegree[c->to->stage->index];
    std::set<int> ready;
    for (int v = 0; v < n; ++v)
      if (indegree[v] == 0) ready.insert(v);
    int next = 0;
    while (!ready.empty()) {
      int v = *ready.begin();
      ready.erase(ready.begin());
      engine_->stages[v]->rank = next++;
      for (auto& out : engine_->stages[v]->spec.outputs)
        for (Connection* c : out->connections)
          if (!c->delayed && --indegree[c->to->stage->index] == 0) ready.insert(c->to->stage->index);
    }
  }

  // ---- paths and taps -----------------------------------------------------------------------

  bool reachable(const StageRuntime* from, const StageRuntime* to) {
    std::vector<bool> seen(engine_->stages.size(), false);
    std::deque<const StageRuntime*> todo{from};
    seen[from->index] = true;
    while (!todo.empty()) {
      const StageRuntime* s = todo.front();
      todo.pop_front();
      for (auto& out : s->spec.outputs)
        for (Connection* c : out->connections) {
          const StageRuntime* r = c->to->stage;
          if (r == to) return true;
          if (!seen[r->index]) {
            seen[r->index] = true;
            todo.push_back(r);
          }
        }
    }
    return false;
  }

  void path(const XmlElement& e) {
    const std::string& name = *e.attr("name");
    std::string ctx = "path '" + name + "': ";
    for (auto& p : engine_->paths)
      if (p->name == name) {
        problem(e, ctx + "declared twice (first at line " + std::to_string(p->where.line) + ")");
        return;
      }
    auto budget = bounded(e, "budget_ms", ctx, kPositiveMs);
    StageRuntime* from = engine_->find_stage(*e.attr("from"));
    StageRuntime* to = engine_->find_stage(*e.attr("to"));
    for (auto [st, attr] : {std::pair{from, "from"}, std::pair{to, "to"}})
      if (!st && !failed_stages_.count(*e.attr(attr)))
        problem(e, ctx + "no stage '" + *e.attr(attr) + "'" + suggest(*e.attr(attr), stage_names(), "stages"));
    if (!from || !to) return;
    if (from == to) {
      problem(e, ctx + "from and to are the same stage");
      return;
    }
    if (!reachable(from, to)) {
      problem(e, ctx + "no connections lead from '" + from->name + "' to '" + to->name + "'");
      return;
    }
    auto p = std::make_unique<PathRuntime>();
    p->name = name;
    p->index = static_cast<int>(engine_->paths.size());
    p->from = from;
    p->to = to;
    if (budget) p->budget = ms_to_duration(*budget);
    p->where = {e.file, e.line};
    if (!from->origin_id) from->origin_id = ++origins_;
    to->paths_ending_here.push_back(p.get());
    engine_->paths.push_back(std::move(p));
  }

  void tap(const XmlElement& e) {
    const std::string& port = *e.attr("port");
    const std::string& topic = *e.attr("topic");
    std::string ctx = "tap " + port + ": ";
    TapConfig t;
    t.port = port;
    t.topic = topic;
    t.where = {e.file, e.line};
    bool topic_ok = !topic.empty() && topic.front() != '/' && topic.back() != '/';
    for (char c : topic) topic_ok = topic_ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/');
    if (!topic_ok) problem(e, ctx + "topic '" + topic + "' must be [A-Za-z0-9_/]+ without leading or trailing '/'");
    for (auto& other : engine_->taps)
      if (other.topic == topic) problem(e, ctx + "topic '" + topic + "' is already tapped at line " + std::to_string(other.where.line));
    if (topic == "rt/alight/schema" || topic == "rt/alight/timing" || topic == "rt/alight/events")
      problem(e, ctx + "topic '" + topic + "' is the timing monitor's own");
    t.qos = "telemetry";
    if (auto q = choice<std::string_view>(e, "qos", ctx, {{"telemetry", "telemetry"}, {"events", "events"}})) t.qos = *q;
    t.rate_hz = bounded(e, "rate_hz", ctx, kRateHz);
    t.deadline_ms = bounded(e, "deadline_ms", ctx, kPositiveMs);
    if (auto q = number<int64_t>(e, "queue", ctx)) {
      if (*q < 1 || *q > 65536) problem(e, ctx + "attribute queue: " + std::to_string(*q) + " is out of range [1, 65536]");
      else t.queue = static_cast<size_t>(*q);
    }
    auto ep = endpoint(e, port, ctx);
    if (!ep) return;
    t.output = output_port(e, *ep, ctx);
    if (!t.output) return;
    auto codec = find_codec(t.output->type_name);
    if (!codec) {
      problem(e, ctx + "no tap codec for message type '" + t.output->type_name + "' (the type of '" + port +
                     "'): a plugin must provide one (ALIGHT_PLUGIN_TAP_CODECS, alight/tap.hpp)");
      return;
    }
    if (codec->codec->message_size != t.output->type.size) {
      problem(e, ctx + "the tap codec for '" + t.output->type_name + "' (plugin " + codec->plugin->name + ") is for a " +
                     std::to_string(codec->codec->message_size) + "-byte type, the port's is " +
                     std::to_string(t.output->type.size) + " bytes: rebuild the plugins");
      return;
    }
    t.codec = codec->codec;
    t.codec_plugin = codec->plugin->name;
    t.output->tapped = true;
    engine_->taps.push_back(std::move(t));
  }

  // ---- recording ------------------------------------------------------------------------

  void record() {
    const XmlElement* element = nullptr;
    for (const XmlElement& e : doc_.elements) {
      if (e.tag != "record") continue;
      if (element)
        problem(e, "record: the graph has a <record> already (line " +
                       std::to_string(element->line) + ")");
      else
        element = &e;
    }
    if (!element && options_.record_file.empty()) {
      if (!options_.record_ports.empty())
        problems_.push_back(Problem{
            "", 0, "--record-ports: give the file with --record FILE (the graph has no <record>)"});
      return;
    }
    XmlElement at;
    at.file = element ? element->file : "";
    at.line = element ? element->line : 0;
    RecordConfig& r = engine_->record;
    r.where = {at.file, at.line};
    std::vector<std::string> ports = options_.record_ports;
    bool sources = true;
    if (element) record_attributes(*element, ports, sources);
    if (!options_.record_file.empty()) r.path = options_.record_file;
    if (r.path.empty())
      problem(at, "record: give the file (path=\"...\" or alight run --record FILE)");
    if (sources)
      for (auto& st : engine_->stages)
        if (is_source(*st))
          for (auto& out : st->spec.outputs) ports.push_back(st->name + "." + out->name);
    for (const std::string& port : ports) record_port(at, port);
    if (r.ports.empty())
      problem(at,
              "record: nothing to record (the graph has no source stages; name ports with "
              "ports=\"stage.port ...\")");
  }

  void record_attributes(const XmlElement& e, std::vector<std::string>& ports, bool& sources) {
    RecordConfig& r = engine_->record;
    const std::string ctx = "record: ";
    if (const std::string* p = e.attr("path")) {
      fs::path f = *p;
      if (f.is_relative()) f = fs::path(e.dir) / f;
      r.path = f.lexically_normal().string();
    }
    if (const std::string* list = e.attr("ports")) {
      std::string word;
      for (char c : *list + " ")
        if (c == ' ' || c == ',' || c == '\t' || c == '\n') {
          if (!word.empty()) ports.push_back(word), word.clear();
        } else {
          word += c;
        }
    }
    if (auto b = number<bool>(e, "sources", ctx)) sources = *b;
    if (auto b = number<bool>(e, "views", ctx)) r.views = *b;
    if (auto n = number<int64_t>(e, "nice", ctx)) {
      if (*n < 0 || *n > 19)
        problem(e, ctx + "attribute nice: " + std::to_string(*n) + " is out of range [0, 19]");
      else
        r.nice = static_cast<int>(*n);
    }
    if (auto c = choice<std::string_view>(e, "compression", ctx, {{"zstd", "zstd"}, {"none", ""}}))
      r.compression = *c;
    if (auto v = bounded(e, "max_mb", ctx, Bounds::above(0, 1e6))) r.max_mb = *v;
    if (auto v = bounded(e, "max_s", ctx, kSeconds)) r.max_s = *v;
    if (auto v = bounded(e, "flush_s", ctx, Bounds::closed(0.01, 3600))) r.flush_s = *v;
    if (auto q = number<int64_t>(e, "queue", ctx)) {
      if (*q < 1 || *q > 65536)
        problem(e, ctx + "attribute queue: " + std::to_string(*q) + " is out of range [1, 65536]");
      else
        r.queue = static_cast<size_t>(*q);
    }
  }

  /// A source: every input unconnected or fed back through a delayed connection (a
  /// driver takes commands, never a measurement of the same instant).
  static bool is_source(const StageRuntime& st) {
    for (auto& in : st.spec.inputs)
      if (in->connection && !in->connection->delayed) return false;
    return !st.spec.outputs.empty();
  }

  void record_port(const XmlElement& at, const std::string& port) {
    RecordConfig& r = engine_->record;
    const std::string ctx = "record " + port + ": ";
    for (const RecordPort& p : r.ports)
      if (p.port == port) return;  // named and a source's: recorded once
    auto ep = endpoint(at, port, ctx);
    if (!ep) return;
    OutputPortImpl* out = output_port(at, *ep, ctx);
    if (!out) return;
    auto codec = find_record_codec(out->type_name);
    if (!codec) {
      problem(at,
              ctx + "no record codec for message type '" + out->type_name +
                  "': a plugin must provide one (ALIGHT_PLUGIN_RECORD_CODECS, alight/record.hpp)");
      return;
    }
    if (codec->codec->message_size != out->type.size) {
      problem(at, ctx + "the record codec for '" + out->type_name + "' (plugin " +
                      codec->plugin->name + ") is for a " +
                      std::to_string(codec->codec->message_size) + "-byte type, the port's is " +
                      std::to_string(out->type.size) + " bytes: rebuild the plugins");
      return;
    }
    RecordPort p{port, out, codec->codec, codec->plugin->name, is_source(*out->stage)};
    if (r.views)
      if (auto view = find_codec(out->type_name);
          view && view->codec->message_size == out->type.size)
        p.view = view->codec;
    r.ports.push_back(std::move(p));
  }

  const GraphDoc& doc_;
  const LoadOptions& options_;
  std::vector<Problem>& problems_;
  std::unique_ptr<Engine> engine_;
  std::vector<std::string> dirs_;
  bool scanned_ = false;
  std::vector<std::string> scan_errors_;
  std::set<std::string> failed_stages_;
  std::set<const InputPortImpl*> attempted_;  // declared but not created: no follow-up errors about them
  uint32_t origins_ = 0;
};

}  // namespace

std::unique_ptr<Engine> build_engine(const GraphDoc& doc, const LoadOptions& options, std::vector<Problem>& problems) {
  return Builder(doc, options, problems).build();
}

}  // namespace alight::detail
