#pragma once
// sim.hover: a position-hold command source that reads the truth.

#include <landing/messages.hpp>
#include <sim/hover_controller.hpp>

#include <alight/alight.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

namespace sim {

/// Holds a target position and heading (HoverController) and points the camera
/// at a fixed point. It CHEATS: it reads the vehicle's true state, which no real
/// controller has. For demos and tests of the simulated world only; the landing
/// controller replaces it. Reports the hold error after settle_s.
/// Inputs:  truth (landing::VehicleTruth, latest).
/// Outputs: command (landing::ControlCommand),
///          ptu_command (landing::PtuCommand: pan/tilt towards point_at_n, from
///          the body origin; may be left unconnected).
/// Graph:   <stage name="hover" type="sim.hover" rate_hz="50"/>
///          <connect from="world.truth" to="hover.truth"/>
///          <connect from="hover.command" to="world.command" delay="true"/>
class HoverStage final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    truth_ = spec.input<landing::VehicleTruth>("truth").doc("the true state (this stage cheats)");
    command_ = spec.output<landing::ControlCommand>("command").doc(
        "inner-loop command holding the target");
    ptu_command_ =
        spec.output<landing::PtuCommand>("ptu_command").doc("pan/tilt towards point_at_n");
    spec.param("target_n", &target_)
        .size(3)
        .range(-1e5, 1e5)
        .unit("m")
        .doc("position to hold, NED from the pad centre");
    spec.param("heading_deg", &heading_).range(-360, 360).unit("deg").doc("heading to hold");
    spec.param("kp", &kp_).range(0, 100).unit("1/s²").doc("horizontal position gain");
    spec.param("kd", &kd_).range(0, 100).unit("1/s").doc("horizontal velocity gain");
    spec.param("ki", &ki_).range(0, 100).unit("1/s³").doc("horizontal integral gain");
    spec.param("kz", &kz_).range(0, 100).unit("1/s").doc("vertical position gain");
    spec.param("kiz", &kiz_).range(0, 100).unit("1/s²").doc("vertical integral gain");
    spec.param("k_heading", &k_heading_).range(0, 100).unit("1/s").doc("heading gain");
    spec.param("max_tilt_deg", &max_tilt_)
        .range(0.5, 45)
        .unit("deg")
        .doc("pitch and roll command limit");
    spec.param("point_at_n", &point_at_)
        .size(3)
        .range(-1e5, 1e5)
        .unit("m")
        .doc("where ptu_command points the camera, NED");
    spec.param("settle_s", &settle_)
        .range(0, 1e6)
        .unit("s")
        .doc("hold errors are counted after this time");
  }

  alight::Status start(alight::Context& ctx) override {
    name_ = std::string(ctx.stage_name());
    HoverParams p;
    p.target_n = Eigen::Vector3d(target_[0], target_[1], target_[2]);
    p.target_heading = deg_to_rad(heading_);
    p.kp = kp_;
    p.kd = kd_;
    p.ki = ki_;
    p.kz = kz_;
    p.kiz = kiz_;
    p.k_heading = k_heading_;
    p.max_tilt = deg_to_rad(max_tilt_);
    controller_.emplace(p);
    return alight::Status::ok();
  }

  alight::Status process(alight::Context& ctx) override {
    const landing::VehicleTruth* truth = truth_.latest();
    if (!truth) return alight::Status::ok();
    if (!truth->p_n.allFinite() || !truth->v_n.allFinite() || !truth->q_n_b.coeffs().allFinite())
      return alight::Status::error("truth: state is not finite");
    const alight::Time now = ctx.release_time();
    const double dt = last_ ? alight::seconds(now - *last_) : 0.0;
    last_ = now;

    const VehicleCommand c = controller_->update(dt, truth->p_n, truth->v_n, truth->q_n_b);
    landing::ControlCommand m;
    m.pitch_rad = c.pitch;
    m.roll_rad = c.roll;
    m.yaw_rate_rad_s = c.yaw_rate;
    m.vz_mps = c.vz;
    m.throttle = c.throttle;
    m.engine_on = c.engine_on;
    command_.send(std::move(m));

    if (ptu_command_.connected()) {
      landing::PtuCommand pc;
      point_at(truth->p_n, truth->q_n_b, Eigen::Vector3d(point_at_[0], point_at_[1], point_at_[2]),
               pc.pan_rad, pc.tilt_rad);
      ptu_command_.send(std::move(pc));
    }

    if (now.seconds() >= settle_) {
      const Eigen::Vector3d e = truth->p_n - controller_->params().target_n;
      const double h = e.head<2>().norm(), v = std::abs(e.z());
      sum_h_ += h * h;
      sum_v_ += v * v;
      max_h_ = std::max(max_h_, h);
      max_v_ = std::max(max_v_, v);
      ++samples_;
    }
    return alight::Status::ok();
  }

  void report(alight::Report& r) const override {
    const double n = samples_ ? static_cast<double>(samples_) : 1.0;
    const double rms_h = std::sqrt(sum_h_ / n), rms_v = std::sqrt(sum_v_ / n);
    const nlohmann::ordered_json json{{"samples", samples_},
                                      {"rms_horizontal_m", rms_h},
                                      {"max_horizontal_m", max_h_},
                                      {"rms_vertical_m", rms_v},
                                      {"max_vertical_m", max_v_}};
    r.add_json(name_, json.dump());
    char text[256];
    std::snprintf(text, sizeof text,
                  "%s (uses truth): hold error after %.0f s: horizontal RMS %.3f m (max %.3f), "
                  "vertical RMS %.3f m (max %.3f)",
                  name_.c_str(), settle_, rms_h, max_h_, rms_v, max_v_);
    r.add_text(text);
  }

 private:
  static inline const HoverParams kDefaults{};
  alight::Input<landing::VehicleTruth> truth_;
  alight::Output<landing::ControlCommand> command_;
  alight::Output<landing::PtuCommand> ptu_command_;
  std::vector<double> target_{kDefaults.target_n.x(), kDefaults.target_n.y(),
                              kDefaults.target_n.z()};
  std::vector<double> point_at_ = {0.0, 0.0, 0.0};
  double heading_ = 0.0;
  double kp_ = kDefaults.kp;
  double kd_ = kDefaults.kd;
  double ki_ = kDefaults.ki;
  double kz_ = kDefaults.kz;
  double kiz_ = kDefaults.kiz;
  double k_heading_ = kDefaults.k_heading;
  double max_tilt_ = rad_to_deg(kDefaults.max_tilt);
  double settle_ = 5.0;

  std::string name_;
  std::optional<HoverController> controller_;
  std::optional<alight::Time> last_;
  double sum_h_ = 0, sum_v_ = 0, max_h_ = 0, max_v_ = 0;
  uint64_t samples_ = 0;
};

}  // namespace sim
