#pragma once
// sim.ptu: the pan/tilt unit the camera sits on.

#include <landing/messages.hpp>
#include <sim/ptu_model.hpp>

#include <alight/alight.hpp>

#include <cmath>
#include <optional>
#include <string>

namespace sim {

/// The pan/tilt unit (PtuModel): a command takes effect latency_ms after the
/// run that first sees it (so up to one period more), each axis then moves
/// under its rate and acceleration limits to the nearest whole step inside the
/// mechanical range. Angles as landing::R_b_c: pan 0 forward, positive right;
/// tilt 0 forward, +90° down. The mount offset under the body belongs to the
/// camera stage.
/// Inputs:  command (landing::PtuCommand, latest, optional: without it the unit
///          holds its initial angles).
/// Outputs: state (landing::PtuState: measured angles, whole steps, and rates,
///          stamped with the release time they hold for).
/// Graph:   <stage name="ptu" type="sim.ptu" rate_hz="100"/>
class PtuStage final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    command_ = spec.input<landing::PtuCommand>("command").optional().doc("where to point");
    state_ = spec.output<landing::PtuState>("state").doc("measured angles and rates");
    spec.param("pan_min_deg", &pan_min_).range(-360, 360).unit("deg").doc("pan mechanical limit");
    spec.param("pan_max_deg", &pan_max_).range(-360, 360).unit("deg").doc("pan mechanical limit");
    spec.param("tilt_min_deg", &tilt_min_)
        .range(-180, 180)
        .unit("deg")
        .doc("tilt mechanical limit (up)");
    spec.param("tilt_max_deg", &tilt_max_)
        .range(-180, 180)
        .unit("deg")
        .doc("tilt mechanical limit (down)");
    spec.param("max_rate_deg_s", &max_rate_).range(0.1, 1e4).unit("deg/s").doc("axis rate limit");
    spec.param("max_accel_deg_s2", &max_accel_)
        .range(1, 1e6)
        .unit("deg/s²")
        .doc("axis acceleration limit");
    spec.param("resolution_deg", &resolution_).range(1e-6, 10).unit("deg").doc("one motor step");
    spec.param("latency_ms", &latency_).range(0, 1000).unit("ms").doc("command to start of motion");
    spec.param("initial_pan_deg", &initial_pan_).range(-360, 360).unit("deg").doc("pan at start");
    spec.param("initial_tilt_deg", &initial_tilt_)
        .range(-180, 180)
        .unit("deg")
        .doc("tilt at start");
    spec.param("substep_ms", &substep_)
        .range(0.01, 100)
        .unit("ms")
        .doc("integration step of the motion");
  }

  alight::Status start(alight::Context&) override {
    PtuParams p;
    p.pan_min = deg_to_rad(pan_min_);
    p.pan_max = deg_to_rad(pan_max_);
    p.tilt_min = deg_to_rad(tilt_min_);
    p.tilt_max = deg_to_rad(tilt_max_);
    p.max_rate = deg_to_rad(max_rate_);
    p.max_accel = deg_to_rad(max_accel_);
    p.resolution = deg_to_rad(resolution_);
    p.latency = latency_ * 1e-3;
    p.substep = substep_ * 1e-3;
    try {
      ptu_.emplace(p, deg_to_rad(initial_pan_), deg_to_rad(initial_tilt_));
    } catch (const std::exception& e) {
      return alight::Status::error(e.what());
    }
    return alight::Status::ok();
  }

  alight::Status process(alight::Context& ctx) override {
    const double t = ctx.release_time().seconds();
    alight::Status status = alight::Status::ok();
    if (command_.connected() && command_.fresh()) {
      const landing::PtuCommand& c = *command_.latest();
      if (std::isfinite(c.pan_rad) && std::isfinite(c.tilt_rad))
        ptu_->command(t, c.pan_rad, c.tilt_rad);
      else
        status = alight::Status::error("command: pan or tilt is not finite (seq " +
                                       std::to_string(c.header.seq) + "); ignored");
    }
    ptu_->advance(t);
    landing::PtuState s;
    s.header.stamp = ctx.release_time();
    s.pan_rad = ptu_->measured_pan();
    s.tilt_rad = ptu_->measured_tilt();
    s.pan_rate_rad_s = ptu_->pan_rate();
    s.tilt_rate_rad_s = ptu_->tilt_rate();
    state_.send(std::move(s));
    return status;
  }

 private:
  static inline const PtuParams kDefaults{};
  alight::Input<landing::PtuCommand> command_;
  alight::Output<landing::PtuState> state_;
  double pan_min_ = rad_to_deg(kDefaults.pan_min);
  double pan_max_ = rad_to_deg(kDefaults.pan_max);
  double tilt_min_ = rad_to_deg(kDefaults.tilt_min);
  double tilt_max_ = rad_to_deg(kDefaults.tilt_max);
  double max_rate_ = rad_to_deg(kDefaults.max_rate);
  double max_accel_ = rad_to_deg(kDefaults.max_accel);
  double resolution_ = rad_to_deg(kDefaults.resolution);
  double latency_ = kDefaults.latency * 1e3;
  double initial_pan_ = 0.0;
  double initial_tilt_ = 30.0;
  double substep_ = kDefaults.substep * 1e3;
  std::optional<PtuModel> ptu_;
};

}  // namespace sim
