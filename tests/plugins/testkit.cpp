// Stages for the framework's tests and benchmarks: counters, relays, sinks, and
// a workload that sleeps, overruns, fails, throws or crashes on cue.

#include "testkit_messages.hpp"

#include <alight/alight.hpp>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <stdexcept>
#include <thread>

namespace testkit {

/// Periodic source of increasing counts.
class Counter final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    out_ = spec.output<Count>("out").doc("n = 0, 1, 2, ...");
    stop_after_ = spec.param<int>("stop_after", 0).at_least(0).doc("finish after this many (0: never)");
    stamp_now_ = spec.param<bool>("stamp_now", false).doc("stamp with the clock at send, not the release time");
  }
  alight::Status process(alight::Context& ctx) override {
    Count c;
    if (*stamp_now_) c.header.stamp = ctx.now();
    c.n = n_++;
    c.payload[0] = static_cast<double>(ctx.rng()() >> 11);
    out_.send(std::move(c));
    if (*stop_after_ > 0 && n_ >= static_cast<uint64_t>(*stop_after_)) return alight::Status::finished("counted");
    return alight::Status::ok();
  }

 private:
  alight::Output<Count> out_;
  alight::Param<int> stop_after_;
  alight::Param<bool> stamp_now_;
  uint64_t n_ = 0;
};

/// Passes each count on, n + 1.
class Relay final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    in_ = spec.input<Count>("in");
    out_ = spec.output<Count>("out");
  }
  alight::Status process(alight::Context&) override {
    while (alight::Ref<Count> c = in_.pop()) {
      Count next = *c;
      next.n += 1;
      out_.send(std::move(next));
    }
    return alight::Status::ok();
  }

 private:
  alight::Input<Count> in_;
  alight::Output<Count> out_;
};

/// Sleeps, overruns, fails, throws or crashes when told to.
class Workload final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    in_ = spec.input<Count>("in").optional();
    out_ = spec.output<Count>("out");
    sleep_ms_ = spec.param<double>("sleep_ms", 0.0).at_least(0).unit("ms").doc("sleep in every run");
    overrun_every_ = spec.param<int>("overrun_every", 0).at_least(0).doc("runs k with (k+1) % N == 0 sleep overrun_ms");
    overrun_ms_ = spec.param<double>("overrun_ms", 0.0).at_least(0).unit("ms").doc("sleep of those runs");
    error_at_ = spec.param<int>("error_at", -1).doc("return an error on this run");
    throw_at_ = spec.param<int>("throw_at", -1).doc("throw on this run");
    crash_at_ = spec.param<int>("crash_at", -1).doc("raise SIGSEGV on this run");
    fail_start_ = spec.param<bool>("fail_start", false).doc("start() fails");
  }
  alight::Status start(alight::Context&) override {
    if (*fail_start_) return alight::Status::error("told to fail");
    return alight::Status::ok();
  }
  alight::Status process(alight::Context& ctx) override {
    const int64_t k = static_cast<int64_t>(ctx.run_index());
    while (in_.pop()) {
    }
    double ms = *sleep_ms_;
    if (*overrun_every_ > 0 && (k + 1) % *overrun_every_ == 0) ms = *overrun_ms_;
    if (ms > 0) std::this_thread::sleep_for(std::chrono::microseconds(static_cast<int64_t>(ms * 1000)));
    if (k == *crash_at_) std::raise(SIGSEGV);
    if (k == *throw_at_) throw std::runtime_error("thrown on purpose at run " + std::to_string(k));
    Count c;
    c.n = static_cast<uint64_t>(k);
    out_.send(std::move(c));
    if (k == *error_at_) return alight::Status::error("error on purpose at run " + std::to_string(k));
    return alight::Status::ok();
  }

 private:
  alight::Input<Count> in_;
  alight::Output<Count> out_;
  alight::Param<double> sleep_ms_, overrun_ms_;
  alight::Param<int> overrun_every_, error_at_, throw_at_, crash_at_;
  alight::Param<bool> fail_start_;
};

/// Counts what arrives and checks that counts increase.
class Sink final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    in_ = spec.input<Count>("in");
    stop_after_ = spec.param<int>("stop_after", 0).at_least(0).doc("finish after this many (0: never)");
  }
  alight::Status start(alight::Context& ctx) override {
    name_ = ctx.stage_name();
    return alight::Status::ok();
  }
  alight::Status process(alight::Context&) override {
    while (alight::Ref<Count> c = in_.pop()) {
      if (received_ && c->n <= last_) ++out_of_order_;
      last_ = c->n;
      ++received_;
    }
    if (*stop_after_ > 0 && received_ >= static_cast<uint64_t>(*stop_after_)) return alight::Status::finished();
    return alight::Status::ok();
  }
  void report(alight::Report& r) const override {
    char json[160];
    std::snprintf(json, sizeof json, R"({"received":%llu,"last":%llu,"out_of_order":%llu})",
                  static_cast<unsigned long long>(received_), static_cast<unsigned long long>(last_),
                  static_cast<unsigned long long>(out_of_order_));
    r.add_json(name_, json);
  }

 private:
  alight::Input<Count> in_;
  alight::Param<int> stop_after_;
  std::string name_;
  uint64_t received_ = 0, last_ = 0, out_of_order_ = 0;
};

class ValueSource final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override { out_ = spec.output<Value>("out"); }
  alight::Status process(alight::Context&) override {
    out_.send(Value{});
    return alight::Status::ok();
  }

 private:
  alight::Output<Value> out_;
};

class ValueSink final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override { in_ = spec.input<Value>("in"); }
  alight::Status process(alight::Context&) override { return alight::Status::ok(); }

 private:
  alight::Input<Value> in_;
};

/// One parameter of each kind, for parameter tests.
class Params final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    out_ = spec.output<Count>("out");
    b_ = spec.param<bool>("flag", false).doc("a bool");
    i_ = spec.param<int>("count", 3).range(1, 10).doc("an int in [1, 10]");
    l_ = spec.param<int64_t>("big", 0).doc("an int64");
    d_ = spec.param<double>("gain", 0.5).range(0, 1).unit("1").doc("a double in [0, 1]");
    s_ = spec.param<std::string>("mode", "fast").one_of({"fast", "slow"}).doc("fast or slow");
    v_ = spec.param<std::vector<double>>("offset_m", std::vector<double>{0, 0, 0}).size(3).unit("m").doc("three numbers");
  }
  alight::Status process(alight::Context&) override {
    Count c;
    c.n = static_cast<uint64_t>(*i_);
    c.payload[0] = *d_;
    c.payload[1] = *b_ ? 1 : 0;
    c.payload[2] = (*v_)[0] + (*v_)[1] + (*v_)[2];
    c.payload[3] = (*s_ == "slow") ? 1 : 0;
    out_.send(std::move(c));
    return alight::Status::ok();
  }

 private:
  alight::Output<Count> out_;
  alight::Param<bool> b_;
  alight::Param<int> i_;
  alight::Param<int64_t> l_;
  alight::Param<double> d_;
  alight::Param<std::string> s_;
  alight::Param<std::vector<double>> v_;
};

/// Parameters bound to the members they set, with a check between them.
class Window final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    out_ = spec.output<Count>("out");
    spec.param("lo", &options_.lo).range(-100, 100).doc("lower bound");
    spec.param("hi", &options_.hi).range(-100, 100).doc("upper bound, above lo");
    spec.param("label", &options_.label).doc("a name");
  }
  alight::Status validate() const override {
    if (options_.lo >= options_.hi) return alight::Status::error("lo must be below hi");
    return alight::Status::ok();
  }
  alight::Status process(alight::Context&) override {
    Count c;
    c.payload[0] = options_.lo;
    c.payload[1] = options_.hi;
    c.payload[2] = static_cast<double>(options_.label.size());
    out_.send(std::move(c));
    return alight::Status::ok();
  }
  alight::Status start(alight::Context& ctx) override {
    name_ = ctx.stage_name();
    return alight::Status::ok();
  }
  void report(alight::Report& r) const override {
    char json[160];
    std::snprintf(json, sizeof json, R"({"lo":%g,"hi":%g,"label_size":%zu})", options_.lo,
                  options_.hi, options_.label.size());
    r.add_json(name_, json);
  }

 private:
  std::string name_;
  struct Options {
    double lo = -1;
    double hi = 1;
    std::string label = "window";
  } options_;
  alight::Output<Count> out_;
};

/// Declares badly: two ports of one name, a default outside its range.
class BadDeclare final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    a_ = spec.output<Count>("x");
    b_ = spec.output<Count>("x");
    p_ = spec.param<double>("gain", 5.0).range(0, 1);
  }
  alight::Status process(alight::Context&) override { return alight::Status::ok(); }

 private:
  alight::Output<Count> a_, b_;
  alight::Param<double> p_;
};

}  // namespace testkit

ALIGHT_PLUGIN("testkit", "1.0",
              ALIGHT_STAGE(testkit::Counter, "testkit.counter", "periodic source of counts"),
              ALIGHT_STAGE(testkit::Relay, "testkit.relay", "passes counts on"),
              ALIGHT_STAGE(testkit::Workload, "testkit.workload", "misbehaves on cue"),
              ALIGHT_STAGE(testkit::Sink, "testkit.sink", "counts what arrives"),
              ALIGHT_STAGE(testkit::ValueSource, "testkit.value_source", "source of another type"),
              ALIGHT_STAGE(testkit::ValueSink, "testkit.value_sink", "sink of another type"),
              ALIGHT_STAGE(testkit::Params, "testkit.params", "one parameter of each type"),
              ALIGHT_STAGE(testkit::Window, "testkit.window", "bound parameters, checked together"),
              ALIGHT_STAGE(testkit::BadDeclare, "testkit.bad_declare", "declares badly"))
