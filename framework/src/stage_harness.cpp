// alight::testing::StageHarness: one stage in an engine of its own, fed and
// read by the test through connections like a graph's.

#include <alight/testing/stage_harness.hpp>

#include "engine.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <stdexcept>

namespace alight::testing::detail {

using alight::detail::Connection;
using alight::detail::EnvelopeBase;
using alight::detail::InputPortImpl;
using alight::detail::OutputPortImpl;
using alight::detail::QueuePolicy;
using alight::detail::StageRuntime;
using alight::detail::TypeInfo;

namespace {

/// Messages a connection of the harness holds before the oldest is dropped.
constexpr size_t kQueueDepth = 4096;

/// Time stands where the test puts it; messages arrive at once.
class HarnessScheduler final : public alight::detail::Scheduler {
 public:
  explicit HarnessScheduler(alight::detail::Engine& engine) : engine_(engine) {}
  Time now() const override { return now_; }
  void deliver(OutputPortImpl& out, EnvelopeBase* e) override {
    engine_.push_to_connections(out, e, now_, [](StageRuntime&, const Connection&) {});
  }
  ClockKind kind() const override { return ClockKind::kSim; }
  Time now_;

 private:
  alight::detail::Engine& engine_;
};

class Collector final : public Report {
 public:
  void add_json(std::string_view key, std::string_view json) override {
    sections[std::string(key)] = nlohmann::json::parse(json);
  }
  void add_text(std::string_view text) override { text_ += std::string(text) + "\n"; }
  nlohmann::json sections = nlohmann::json::object();
  std::string text_;
};

bool same_type(const TypeInfo& a, const TypeInfo& b) {
  return a.name == b.name && a.size == b.size;
}

std::string type_problem(const std::string& what, const TypeInfo& declared, const TypeInfo& given) {
  return what + " carries " + std::string(declared.name) + " (" + std::to_string(declared.size) +
         " bytes), not " + std::string(given.name) + " (" + std::to_string(given.size) + " bytes)";
}

}  // namespace

struct HarnessCore::Impl {
  alight::detail::Engine engine;
  HarnessScheduler scheduler{engine};
  StageRuntime* stage = nullptr;   // the stage under test
  StageRuntime* tester = nullptr;  // owns the ports that feed and read it
  std::vector<std::string> open_inputs;
  bool started = false, stopped = false;

  InputPortImpl& input(std::string_view name) const {
    if (InputPortImpl* in = stage->spec.find_input(name)) return *in;
    throw std::invalid_argument("stage '" + stage->name + "' has no input '" + std::string(name) +
                                "'");
  }
  OutputPortImpl& output(std::string_view name) const {
    if (OutputPortImpl* out = stage->spec.find_output(name)) return *out;
    throw std::invalid_argument("stage '" + stage->name + "' has no output '" + std::string(name) +
                                "'");
  }
  void connect(OutputPortImpl& from, InputPortImpl& to) {
    engine.connections.push_back(std::make_unique<Connection>(
        &from, &to, QueuePolicy::kDropOldest, kQueueDepth, false, alight::detail::Location{}));
    from.connections.push_back(engine.connections.back().get());
    to.connection = engine.connections.back().get();
  }
  /// A feeder output for every connected input, a reader input for every output.
  void wire() {
    for (auto& in : stage->spec.inputs) {
      if (std::find(open_inputs.begin(), open_inputs.end(), in->name) != open_inputs.end())
        continue;
      OutputPortImpl* feeder = tester->spec.add_output_impl(in->name, in->type);
      connect(*feeder, *in);
    }
    for (auto& out : stage->spec.outputs) {
      InputPortImpl* reader = tester->spec.add_input_impl(out->name, out->type);
      connect(*out, *reader);
    }
  }
};

HarnessCore::HarnessCore(const alight_stage_type& type, std::string_view name, uint64_t seed)
    : impl_(std::make_unique<Impl>()) {
  alight::detail::Engine& engine = impl_->engine;
  engine.seed = seed;
  engine.scheduler = &impl_->scheduler;
  engine.stages.push_back(std::make_unique<StageRuntime>(&engine, 0, std::string(name)));
  engine.stages.push_back(std::make_unique<StageRuntime>(&engine, 1, "harness"));
  impl_->stage = engine.stages[0].get();
  impl_->tester = engine.stages[1].get();
  StageRuntime& st = *impl_->stage;
  st.type_entry = &type;
  char error[256] = {};
  st.stage = type.create(error, sizeof error);
  if (!st.stage)
    throw std::invalid_argument("stage '" + st.name + "' failed to construct: " + error);
  StageSpec spec(&st.spec);
  st.stage->declare(spec);
  for (auto& p : st.spec.params)
    if (auto err = p->check_default())
      st.spec.problems.push_back("parameter '" + p->name + "': default " + *err);
  if (!st.spec.problems.empty())
    throw std::invalid_argument("stage '" + st.name + "' declares badly: " + st.spec.problems[0]);
  engine.seed_stages();
}

HarnessCore::~HarnessCore() {
  if (impl_->started && !impl_->stopped) stop();
}

Stage& HarnessCore::stage() {
  return *impl_->stage->stage;
}

void HarnessCore::set(std::string_view param, std::string_view value) {
  StageRuntime& st = *impl_->stage;
  if (impl_->started)
    throw std::invalid_argument("parameter '" + std::string(param) + "': set before start()");
  alight::detail::ParamBase* p = st.spec.find_param(param);
  if (!p)
    throw std::invalid_argument("stage '" + st.name + "' has no parameter '" + std::string(param) +
                                "'");
  if (auto err = p->set(value))
    throw std::invalid_argument("parameter '" + std::string(param) + "': " + *err);
}

void HarnessCore::leave_open(std::string_view input) {
  InputPortImpl& in = impl_->input(input);
  if (!in.optional)
    throw std::invalid_argument("input '" + in.name + "' is required: it cannot be left open");
  impl_->open_inputs.push_back(in.name);
}

void HarnessCore::set_base_dir(std::string_view dir) {
  impl_->stage->base_dir = dir;
}

Status HarnessCore::start() {
  if (impl_->started) throw std::invalid_argument("start() called twice");
  StageRuntime& st = *impl_->stage;
  if (Status s = st.stage->validate(); !s.is_ok()) return s;
  impl_->wire();
  impl_->started = true;
  st.started = true;
  return st.stage->start(st.ctx);
}

Status HarnessCore::process(Time release) {
  StageRuntime& st = *impl_->stage;
  if (!impl_->started || impl_->stopped)
    throw std::invalid_argument("process() needs start() first, and no stop()");
  impl_->scheduler.now_ = release;
  st.release = release;
  st.run_origins = {};
  Status s = st.stage->process(st.ctx);
  ++st.runs;
  return s;
}

void HarnessCore::stop() {
  StageRuntime& st = *impl_->stage;
  if (!impl_->started || impl_->stopped) return;
  impl_->stopped = true;
  st.stage->stop(st.ctx);
}

alight::detail::OutputPort& HarnessCore::feeder(std::string_view input, const TypeInfo& type,
                                                Time at) {
  InputPortImpl& in = impl_->input(input);
  if (!same_type(in.type, type))
    throw std::invalid_argument(type_problem("input '" + in.name + "'", in.type, type));
  if (!impl_->started) throw std::invalid_argument("input '" + in.name + "': push after start()");
  if (!in.connection) throw std::invalid_argument("input '" + in.name + "' was left open");
  impl_->scheduler.now_ = at;
  impl_->tester->release = at;
  return *in.connection->from;
}

EnvelopeBase* HarnessCore::next(std::string_view output, const TypeInfo& type) {
  OutputPortImpl& out = impl_->output(output);
  if (!same_type(out.type, type))
    throw std::invalid_argument(type_problem("output '" + out.name + "'", out.type, type));
  if (out.connections.empty()) return nullptr;  // before start(): nothing sent
  return out.connections.front()->take();
}

std::string HarnessCore::report_json() {
  stop();
  Collector c;
  impl_->stage->stage->report(c);
  return c.sections.dump();
}

std::string HarnessCore::report_text() {
  stop();
  Collector c;
  impl_->stage->stage->report(c);
  return c.text_;
}

}  // namespace alight::testing::detail
