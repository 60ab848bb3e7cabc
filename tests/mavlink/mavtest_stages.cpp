// Stages for the mavlink tests: a vision pose source and an IMU sample sink
// that reports what it received.

#include <landing/frames.hpp>
#include <landing/messages.hpp>

#include <alight/alight.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

namespace mavtest {

/// A fixed vision pose: the vehicle at position_n_m with attitude euler_deg.
class PoseSource final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    out_ = spec.output<landing::VisionPose>("pose");
    position_ = spec.param<std::vector<double>>("position_n_m", std::vector<double>{1, -2, -6})
                    .size(3)
                    .unit("m");
    euler_ = spec.param<std::vector<double>>("euler_deg", std::vector<double>{0, 0, 0})
                 .size(3)
                 .unit("deg")
                 .doc("roll, pitch, yaw");
    nan_every_ = spec.param<int>("nan_every", 0).doc("every n-th pose has a NaN position (0: none)");
    latency_ms_ = spec.param<double>("latency_ms", 0.0).unit("ms").doc(
        "stamped this much before its release, as vision's poses are");
  }
  alight::Status process(alight::Context& ctx) override {
    landing::VisionPose p;
    p.header.stamp = ctx.release_time() - alight::from_seconds(*latency_ms_ * 1e-3);
    p.valid = true;
    p.p_n = Eigen::Vector3d((*position_)[0], (*position_)[1], (*position_)[2]);
    const auto& e = *euler_;
    p.q_n_b = landing::q_from_euler({e[0] * std::numbers::pi / 180, e[1] * std::numbers::pi / 180,
                                     e[2] * std::numbers::pi / 180});
    if (*nan_every_ > 0 && ctx.run_index() % static_cast<uint64_t>(*nan_every_) == 0)
      p.p_n.x() = NAN;
    out_.send(std::move(p));
    return alight::Status::ok();
  }

 private:
  alight::Output<landing::VisionPose> out_;
  alight::Param<std::vector<double>> position_, euler_;
  alight::Param<int> nan_every_;
  alight::Param<double> latency_ms_;
};

/// A fixed landing controller command.
class CommandSource final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    out_ = spec.output<landing::ControlCommand>("command");
    values_ = spec.param<std::vector<double>>("roll_pitch_yawrate_vz", std::vector<double>{0, 0, 0, 0})
                  .size(4)
                  .doc("roll, pitch [rad], yaw rate [rad/s], vertical speed (down) [m/s]");
  }
  alight::Status process(alight::Context& ctx) override {
    landing::ControlCommand c;
    c.header.stamp = ctx.release_time();
    c.roll_rad = (*values_)[0];
    c.pitch_rad = (*values_)[1];
    c.yaw_rate_rad_s = (*values_)[2];
    c.vz_mps = (*values_)[3];
    out_.send(std::move(c));
    return alight::Status::ok();
  }

 private:
  alight::Output<landing::ControlCommand> out_;
  alight::Param<std::vector<double>> values_;
};

/// Reports the count of IMU samples, the last one, and the first thousand's stamps.
class ImuSink final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override { in_ = spec.input<landing::ImuSample>("imu"); }
  alight::Status start(alight::Context& ctx) override {
    name_ = ctx.stage_name();
    return alight::Status::ok();
  }
  alight::Status process(alight::Context&) override {
    while (alight::Ref<landing::ImuSample> s = in_.pop()) {
      ++count_;
      last_ = *s;
      if (stamps_.size() < 1000) stamps_.push_back(s->header.stamp.ns);
    }
    return alight::Status::ok();
  }
  void report(alight::Report& r) const override {
    char json[320];
    std::snprintf(json, sizeof json,
                  R"({"count":%d,"has_accel":%s,"has_gyro":%s,"accel":[%.9g,%.9g,%.9g],)"
                  R"("gyro":[%.9g,%.9g,%.9g]})",
                  count_, last_.has_accel ? "true" : "false", last_.has_gyro ? "true" : "false",
                  last_.accel_b.x(), last_.accel_b.y(), last_.accel_b.z(), last_.gyro_b.x(),
                  last_.gyro_b.y(), last_.gyro_b.z());
    std::string text(json);
    text.pop_back();  // the closing brace
    text += ",\"stamps_ns\":[";
    for (size_t i = 0; i < stamps_.size(); ++i)
      text += (i ? "," : "") + std::to_string(stamps_[i]);
    r.add_json(name_, text + "]}");
  }

 private:
  alight::Input<landing::ImuSample> in_;
  std::vector<int64_t> stamps_;
  std::string name_;
  landing::ImuSample last_;
  int count_ = 0;
};

}  // namespace mavtest

ALIGHT_PLUGIN("mavtest", "1.0",
              ALIGHT_STAGE(mavtest::PoseSource, "mavtest.pose", "a fixed vision pose"),
              ALIGHT_STAGE(mavtest::CommandSource, "mavtest.command", "a fixed controller command"),
              ALIGHT_STAGE(mavtest::ImuSink, "mavtest.imu_sink", "reports IMU samples"))
