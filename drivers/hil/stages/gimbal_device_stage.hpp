#pragma once
// hil.gimbal: the simulated pan/tilt unit as a MAVLink gimbal device, for a
// vehicle graph's gimbal.mavlink at the other end.

#include "endpoint.hpp"

#include <gimbal/gimbal_attitude.hpp>

#include <landing/messages.hpp>

#include <alight/alight.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <optional>
#include <string>

namespace hil {

/// Plays a gimbal device of MAVLink's gimbal protocol v2 (docs/ptu.md) over the
/// simulated unit sim.ptu: each run its newest state as
/// GIMBAL_DEVICE_ATTITUDE_STATUS (yaw = pan and pitch = −tilt in the vehicle
/// frame, the rates as angular velocity), a HEARTBEAT at heartbeat_hz; each
/// GIMBAL_DEVICE_SET_ATTITUDE addressed to it becomes a command for the unit.
/// Inputs:  state (PtuState, latest: sim.ptu's).
/// Outputs: command (PtuCommand: to sim.ptu.command).
/// Graph:   <stage name="gimbal" type="hil.gimbal" rate_hz="50">
///            <param name="bind" value="127.0.0.1:14551"/><param name="remote"
///            value="127.0.0.1:14600"/>
///          </stage>
class GimbalDeviceStage final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    state_ = spec.input<landing::PtuState>("state").doc("the unit's measured angles and rates");
    command_ = spec.output<landing::PtuCommand>("command").doc(
        "where the vehicle's gimbal manager points it");
    endpoint_.declare(spec, "127.0.0.1:14551", "the vehicle's gimbal.mavlink",
                      mavlink::kComponentGimbal);
    spec.param("heartbeat_hz", &heartbeat_hz_).range(0.1, 50).unit("Hz").doc("HEARTBEAT rate");
    spec.param("boot_age_s", &boot_age_)
        .range(0, 1e6)
        .unit("s")
        .doc("how long the gimbal has been up at the graph's time 0 (its time_boot_ms)");
  }

  alight::Status start(alight::Context& ctx) override {
    name_ = ctx.stage_name();
    return endpoint_.open(ctx);
  }

  alight::Status process(alight::Context& ctx) override {
    if (alight::Status s =
            endpoint_.read(ctx, [&](const mavlink::Frame& f, int64_t) { handle(ctx, f); });
        !s.is_ok())
      return s;
    const alight::Time now = ctx.now();
    if (!last_heartbeat_ || alight::seconds(now - *last_heartbeat_) >= 1.0 / heartbeat_hz_) {
      mavlink::Heartbeat h;
      h.type = kTypeGimbal;
      h.autopilot = mavlink::kAutopilotInvalid;
      h.system_status = mavlink::kStateActive;
      endpoint_.send(ctx, h);
      last_heartbeat_ = now;
    }
    if (state_.fresh()) send_status(ctx, *state_.latest());
    return alight::Status::ok();
  }

  void report(alight::Report& r) const override {
    const mavlink::Parser::Counts& c = endpoint_.counts();
    r.add_json(name_, nlohmann::json{{"frames", c.frames},
                                     {"crc_errors", c.crc_errors},
                                     {"sent", endpoint_.sent()},
                                     {"unsent", endpoint_.unsent()},
                                     {"statuses_sent", statuses_},
                                     {"commands", commands_},
                                     {"bad_commands", bad_commands_}}
                          .dump());
  }

 private:
  static constexpr uint8_t kTypeGimbal = 26;  // MAV_TYPE_GIMBAL

  void handle(alight::Context& ctx, const mavlink::Frame& f) {
    if (f.id != mavlink::GimbalDeviceSetAttitude::kDefinition.id) return;
    const auto m = mavlink::GimbalDeviceSetAttitude::unpack(std::span<const uint8_t>(f.payload));
    if (m.target_system != 0 && m.target_system != endpoint_.system()) return;
    // The set attitude reads as a status would: the same frames, the same flags.
    mavlink::GimbalDeviceAttitudeStatus as_status;
    as_status.q = m.q;
    as_status.flags = m.flags;
    as_status.delta_yaw = NAN;
    const std::optional<gimbal::PanTilt> angles = gimbal::pan_tilt_of(as_status);
    if (!angles) {
      if (bad_commands_++ == 0)
        ctx.warn("a GIMBAL_DEVICE_SET_ATTITUDE without a usable attitude: not taken (told once)");
      return;
    }
    landing::PtuCommand c;
    c.pan_rad = angles->pan;
    c.tilt_rad = angles->tilt;
    command_.send(std::move(c));
    ++commands_;
  }

  /// ω = ψ̇ e_z + θ̇ R_z(ψ) e_y with ψ = pan, θ = −tilt (gimbal::pan_tilt_of's inverse).
  void send_status(alight::Context& ctx, const landing::PtuState& s) {
    const Eigen::Quaterniond q = gimbal::gimbal_attitude(s.pan_rad, s.tilt_rad);
    const double pitch_rate = -s.tilt_rate_rad_s;
    mavlink::GimbalDeviceAttitudeStatus m;
    m.time_boot_ms = boot_ms(s.header.stamp, boot_age_);
    m.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
           static_cast<float>(q.z())};
    m.angular_velocity_x = static_cast<float>(-std::sin(s.pan_rad) * pitch_rate);
    m.angular_velocity_y = static_cast<float>(std::cos(s.pan_rad) * pitch_rate);
    m.angular_velocity_z = static_cast<float>(s.pan_rate_rad_s);
    m.flags = mavlink::kGimbalYawInVehicleFrame;
    m.delta_yaw = NAN;
    m.delta_yaw_velocity = NAN;
    if (endpoint_.send(ctx, m)) ++statuses_;
  }

  alight::Input<landing::PtuState> state_;
  alight::Output<landing::PtuCommand> command_;
  Endpoint endpoint_;
  double heartbeat_hz_ = 1;
  double boot_age_ = 600;
  std::string name_;
  std::optional<alight::Time> last_heartbeat_;
  uint64_t statuses_ = 0, commands_ = 0, bad_commands_ = 0;
};

}  // namespace hil
