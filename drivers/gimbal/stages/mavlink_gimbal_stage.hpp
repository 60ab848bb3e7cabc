#pragma once
// gimbal.mavlink: a gimbal that speaks MAVLink's gimbal protocol v2.

#include "pan_tilt_ports.hpp"

#include <gimbal/gimbal_attitude.hpp>

#include <mavlink/clock_map.hpp>
#include <mavlink/codec.hpp>
#include <mavlink/stage_support.hpp>
#include <mavlink/messages.hpp>
#include <mavlink/transport.hpp>

#include <landing/messages.hpp>

#include <alight/alight.hpp>
#include <alight/checks.hpp>

#include <array>
#include <cmath>
#include <memory>
#include <string>

namespace gimbal {

/// A gimbal device of MAVLink's gimbal protocol v2 (mavlink.io/en/services/gimbal_v2.html)
/// in the place of the simulated pan/tilt unit (sim.ptu, the same ports): the
/// commands as GIMBAL_DEVICE_SET_ATTITUDE in the vehicle frame (yaw = pan,
/// pitch = −tilt, roll 0; GIMBAL_DEVICE_FLAGS_YAW_IN_VEHICLE_FRAME, roll and
/// pitch not locked to the horizon: the angles are the body's, as ptu.control
/// and the camera model take them), and its GIMBAL_DEVICE_ATTITUDE_STATUS as
/// the measured angles, stamped with its own time_boot_ms mapped to the
/// graph's clock. The stage is the gimbal's manager (our system and
/// component); the device is `gimbal_system`, `gimbal_component`.
/// A gimbal silent for `timeout_s` is a stage error (again each timeout_s
/// it stays silent): the graph's on_error policy decides what follows.
/// Inputs:  command (landing::PtuCommand, latest, optional).
/// Outputs: state (landing::PtuState: one per status received).
/// Graph:   <stage name="ptu" type="gimbal.mavlink" rate_hz="100">
///            <param name="bind" value="0.0.0.0:14600"/></stage>
class MavlinkGimbalStage final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    ports_.declare(spec, "the gimbal's angles and rates as it reports them");
    link_.declare(spec, "127.0.0.1:14600", "the gimbal");
    spec.param("system_id", &system_).range(1, 255).doc("our MAVLink system id (the vehicle's)");
    spec.param("component_id", &component_)
        .range(1, 255)
        .doc("our MAVLink component id (the gimbal's manager)");
    spec.param("gimbal_system", &gimbal_system_).range(1, 255).doc("the gimbal device's system id");
    spec.param("gimbal_component", &gimbal_component_)
        .range(1, 255)
        .doc("the gimbal device's component id (MAV_COMP_ID_GIMBAL: 154)");
    spec.param("timeout_s", &timeout_)
        .range(0.05, 60)
        .unit("s")
        .doc("a gimbal silent this long is a stage error");
    spec.param("heartbeat_hz", &heartbeat_hz_)
        .range(0, 50)
        .unit("Hz")
        .doc("our HEARTBEAT's rate; 0: none");
  }

  alight::Status validate() const override {
    if (const auto problem = ports_.problem()) return alight::Status::error(*problem);
    return alight::Status::ok();
  }

  alight::Status start(alight::Context& ctx) override {
    name_ = ctx.stage_name();
    std::string error;
    link_open_ = mavlink::open_link(link_.options(ctx), error);
    if (!link_open_) return alight::Status::error(error);
    parser_ = mavlink::Parser(registry_, link_open_->framing());
    heard_at_ = ctx.now();
    return alight::Status::ok();
  }

  alight::Status process(alight::Context& ctx) override {
    std::string error;
    if (!mavlink::read_frames(ctx, *link_open_, parser_, frame_, datagram_, kMaxReads, error,
                              [&](int64_t arrival) { handle(ctx, arrival); }))
      return alight::Status::error(error);
    const alight::Time now = ctx.now();
    alight::Status status = alight::Status::ok();
    if (const auto c = ports_.next_command(status)) send_command(ctx, *c);
    if (heartbeat_hz_ > 0 &&
        (heartbeats_ == 0 || alight::seconds(now - last_heartbeat_) >= 1.0 / heartbeat_hz_)) {
      mavlink::Heartbeat h;
      h.type = mavlink::kTypeOnboardController;
      h.autopilot = mavlink::kAutopilotInvalid;
      h.system_status = mavlink::kStateActive;
      if (send(ctx, h)) {
        ++heartbeats_;
        last_heartbeat_ = now;
      }
    }
    if (alight::seconds(now - heard_at_) >= timeout_) {
      heard_at_ = now;  // said again after another timeout_s of silence
      ++timeouts_;
      return alight::Status::error(
          "no GIMBAL_DEVICE_ATTITUDE_STATUS from system " + std::to_string(gimbal_system_) +
          " component " + std::to_string(gimbal_component_) + " for " +
          alight::short_number(timeout_) + " s (is the gimbal on the link, its MAVLink on?)");
    }
    return status;
  }

  void report(alight::Report& r) const override {
    const mavlink::Parser::Counts& c = parser_.counts();
    r.add_json(name_, mavlink::counts_json({
        {"frames", c.frames},          {"crc_errors", c.crc_errors},   {"lost", c.lost},
        {"statuses", statuses_},       {"bad_statuses", bad_statuses_}, {"gimbal_heartbeats", gimbal_heartbeats_},
        {"commands_sent", commands_},  {"commands_unsent", commands_unsent_},
        {"commands_clamped", ports_.clamped}, {"bad_commands", ports_.bad_commands}, {"heartbeats_sent", heartbeats_},
        {"send_errors", send_errors_}, {"timeouts", timeouts_},         {"horizon_locked", horizon_locked_}}));
  }

 private:
  static constexpr int kMaxReads = 64;

  void handle(alight::Context& ctx, int64_t arrival) {
    if (frame_.system != gimbal_system_ || frame_.component != gimbal_component_) return;
    if (frame_.id == mavlink::Heartbeat::kDefinition.id) {
      ++gimbal_heartbeats_;
    } else if (frame_.id == mavlink::GimbalDeviceAttitudeStatus::kDefinition.id) {
      const auto status = mavlink::GimbalDeviceAttitudeStatus::unpack(frame_.payload);
      const std::optional<PanTilt> angles = pan_tilt_of(status);
      if (!angles) {
        if (bad_statuses_++ == 0) ctx.warn("a GIMBAL_DEVICE_ATTITUDE_STATUS without a usable attitude: not used (told once)");
        return;
      }
      if (angles->horizon_locked && horizon_locked_++ == 0)
        ctx.warn("the gimbal says its roll or pitch is locked to the horizon: its angles are not the body's (told once)");
      landing::PtuState s;
      s.header.stamp.ns = clock_.map(int64_t{status.time_boot_ms} * 1'000'000, arrival);
      s.pan_rad = angles->pan;
      s.tilt_rad = angles->tilt;
      s.pan_rate_rad_s = angles->pan_rate;
      s.tilt_rate_rad_s = angles->tilt_rate;
      ports_.state.send(std::move(s));
      ++statuses_;
      heard_at_ = ctx.now();
    }
  }

  void send_command(alight::Context& ctx, PanTiltPorts::PanTilt c) {
    ports_.clamped += c.clamped;
    const Eigen::Quaterniond q = gimbal_attitude(c.pan, c.tilt);
    mavlink::GimbalDeviceSetAttitude m;
    m.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
    m.angular_velocity_x = m.angular_velocity_y = m.angular_velocity_z = NAN;  // the gimbal's own rates
    m.flags = mavlink::kGimbalYawInVehicleFrame;
    m.target_system = static_cast<uint8_t>(gimbal_system_);
    m.target_component = static_cast<uint8_t>(gimbal_component_);
    if (send(ctx, m))
      ++commands_;
    else
      ++commands_unsent_;
  }

  template <typename Message>
  bool send(alight::Context& ctx, const Message& m) {
    return mavlink::send_message(ctx, *link_open_, m, static_cast<uint8_t>(system_),
                                 static_cast<uint8_t>(component_), seq_, send_errors_);
  }

  PanTiltPorts ports_;
  mavlink::LinkParams link_;
  int system_ = 1;
  int component_ = mavlink::kComponentOnboardComputer;
  int gimbal_system_ = 1;
  int gimbal_component_ = mavlink::kComponentGimbal;
  double timeout_ = 1.0;
  double heartbeat_hz_ = 1.0;

  std::string name_;
  std::unique_ptr<mavlink::Transport> link_open_;
  mavlink::Registry registry_ = mavlink::common_messages();
  mavlink::Parser parser_{registry_};
  mavlink::Frame frame_;
  mavlink::ClockMap clock_{10.0, 1.0, mavlink::kBootMsWrapNs};
  std::array<uint8_t, 65536> datagram_{};
  uint8_t seq_ = 0;
  alight::Time heard_at_{}, last_heartbeat_{};
  uint64_t statuses_ = 0, bad_statuses_ = 0, gimbal_heartbeats_ = 0, commands_ = 0, commands_unsent_ = 0,
           heartbeats_ = 0, send_errors_ = 0, timeouts_ = 0, horizon_locked_ = 0;
};

}  // namespace gimbal
