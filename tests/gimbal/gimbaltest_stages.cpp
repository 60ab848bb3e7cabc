// Stages for the gimbal tests: a pan/tilt command source and a PtuState sink
// that reports what it received.

#include <landing/messages.hpp>

#include <alight/alight.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

namespace gimbaltest {

/// Commands pan_deg, tilt_deg; from run nan_at on (if ≥ 0) one with a NaN pan.
class PtuCommandSource final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    out_ = spec.output<landing::PtuCommand>("command");
    pan_ = spec.param<double>("pan_deg", 0.0).unit("deg");
    tilt_ = spec.param<double>("tilt_deg", 0.0).unit("deg");
    nan_at_ = spec.param<int>("nan_at", -1).doc("the run whose command has a NaN pan (-1: none)");
  }
  alight::Status process(alight::Context& ctx) override {
    landing::PtuCommand c;
    c.header.stamp = ctx.release_time();
    c.pan_rad = *pan_ * std::numbers::pi / 180;
    c.tilt_rad = *tilt_ * std::numbers::pi / 180;
    if (*nan_at_ >= 0 && ctx.run_index() == static_cast<uint64_t>(*nan_at_)) c.pan_rad = NAN;
    out_.send(std::move(c));
    return alight::Status::ok();
  }

 private:
  alight::Output<landing::PtuCommand> out_;
  alight::Param<double> pan_, tilt_;
  alight::Param<int> nan_at_;
};

/// Reports the count of states, the last one [deg, deg/s], and how many were
/// not later than the one before.
class PtuStateSink final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override { in_ = spec.input<landing::PtuState>("state"); }
  alight::Status start(alight::Context& ctx) override {
    name_ = ctx.stage_name();
    return alight::Status::ok();
  }
  alight::Status process(alight::Context&) override {
    while (alight::Ref<landing::PtuState> s = in_.pop()) {
      if (count_ > 0 && s->header.stamp.ns <= last_.header.stamp.ns) ++not_rising_;
      last_ = *s;
      ++count_;
    }
    return alight::Status::ok();
  }
  void report(alight::Report& r) const override {
    constexpr double kDeg = 180 / std::numbers::pi;
    char json[256];
    std::snprintf(json, sizeof json,
                  R"({"count":%d,"not_rising":%d,"pan_deg":%.9g,"tilt_deg":%.9g,"pan_rate_deg_s":%.9g,"tilt_rate_deg_s":%.9g})",
                  count_, not_rising_, last_.pan_rad * kDeg, last_.tilt_rad * kDeg, last_.pan_rate_rad_s * kDeg,
                  last_.tilt_rate_rad_s * kDeg);
    r.add_json(name_, json);
  }

 private:
  alight::Input<landing::PtuState> in_;
  std::string name_;
  landing::PtuState last_;
  int count_ = 0, not_rising_ = 0;
};

}  // namespace gimbaltest

ALIGHT_PLUGIN("gimbaltest", "1.0",
              ALIGHT_STAGE(gimbaltest::PtuCommandSource, "gimbaltest.command", "a fixed pan/tilt command"),
              ALIGHT_STAGE(gimbaltest::PtuStateSink, "gimbaltest.sink", "reports pan/tilt states"))
