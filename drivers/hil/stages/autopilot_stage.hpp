#pragma once
// hil.autopilot: the simulated vehicle's autopilot on a MAVLink link, for a
// vehicle graph's mavlink.link at the other end.

#include "endpoint.hpp"

#include <hil/guided_autopilot.hpp>

#include <landing/frames.hpp>
#include <landing/messages.hpp>

#include <alight/alight.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

namespace hil {

/// Plays the autopilot (ArduPilot Copter in Guided_NoGPS, GuidedAutopilot) of the
/// simulated helicopter to a vehicle graph over MAVLink: its IMU as HIGHRES_IMU,
/// its attitude and position as ATTITUDE and LOCAL_POSITION_NED (in a local
/// frame from where it started, north up), HEARTBEATs as an armed helicopter,
/// TIMESYNC requests (their round trips measure the link); it flies the
/// SET_ATTITUDE_TARGETs it receives and counts the LANDING_TARGETs.
/// Inputs:  truth (VehicleTruth, latest), gyro, accel (ImuSample, each: connect with queues).
/// Outputs: command (ControlCommand: to sim.world.command), status (LandingStatus:
///          touched_down once disarmed, for control.landing_report; mode READY).
/// Graph:   <stage name="autopilot" type="hil.autopilot" rate_hz="200">
///            <param name="bind" value="127.0.0.1:14550"/><param name="remote"
///            value="127.0.0.1:14540"/>
///          </stage>
class AutopilotStage final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    truth_ = spec.input<landing::VehicleTruth>("truth").doc("the simulated vehicle");
    gyro_ = spec.input<landing::ImuSample>("gyro").doc("gyro samples: one HIGHRES_IMU each");
    accel_ = spec.input<landing::ImuSample>("accel").doc(
        "accelerometer samples, sent with the next gyro sample");
    command_ = spec.output<landing::ControlCommand>("command").doc(
        "the attitude targets flown, for sim.world");
    status_ = spec.output<landing::LandingStatus>("status").doc("touched_down once disarmed");
    endpoint_.declare(spec, "127.0.0.1:14550", "the vehicle's mavlink.link", 1);
    spec.param("pose_hz", &pose_hz_)
        .range(1, 1000)
        .unit("Hz")
        .doc("ATTITUDE and LOCAL_POSITION_NED rate");
    spec.param("heartbeat_hz", &heartbeat_hz_).range(0.1, 50).unit("Hz").doc("HEARTBEAT rate");
    spec.param("timesync_hz", &timesync_hz_)
        .range(0, 100)
        .unit("Hz")
        .doc("TIMESYNC request rate; 0: none");
    spec.param("boot_age_s", &boot_age_)
        .range(0, 1e6)
        .unit("s")
        .doc("how long the autopilot has been up at the graph's time 0 (its time_boot_ms)");
    spec.param("climb_rate_max_mps", &options_.climb_rate_max)
        .range(0.01, 50)
        .unit("m/s")
        .doc("climb rate of thrust 1 (WPNAV_SPEED_UP)");
    spec.param("descent_rate_max_mps", &options_.descent_rate_max)
        .range(0.01, 50)
        .unit("m/s")
        .doc("descent rate of thrust 0 (WPNAV_SPEED_DN)");
    spec.param("yaw_gain", &options_.yaw_gain)
        .range(0.01, 100)
        .unit("1/s")
        .doc("heading error to yaw rate");
    spec.param("target_timeout_s", &options_.target_timeout_s)
        .range(0.01, 60)
        .unit("s")
        .doc("an attitude target older than this is not flown (GUID_TIMEOUT)");
  }

  alight::Status start(alight::Context& ctx) override {
    name_ = ctx.stage_name();
    autopilot_.emplace(options_);
    return endpoint_.open(ctx);
  }

  alight::Status process(alight::Context& ctx) override {
    if (alight::Status s = endpoint_.read(
            ctx, [&](const mavlink::Frame& f, int64_t arrival) { handle(ctx, f, arrival); });
        !s.is_ok())
      return s;
    send_imu(ctx);
    const landing::VehicleTruth* truth = truth_.latest();
    if (!truth) return alight::Status::ok();
    if (!origin_) origin_ = truth->p_n;
    const alight::Time now = ctx.now();
    if (due(now, last_pose_, pose_hz_)) send_pose(ctx, *truth);
    if (due(now, last_heartbeat_, heartbeat_hz_)) send_heartbeat(ctx);
    if (timesync_hz_ > 0 && due(now, last_timesync_, timesync_hz_)) {
      mavlink::Timesync request;
      request.ts1 = now.ns;
      endpoint_.send(ctx, request);
    }
    if (std::optional<landing::ControlCommand> c = autopilot_->command(*truth))
      command_.send(std::move(*c));
    if (!status_sent_ || was_armed_ != autopilot_->armed()) {
      landing::LandingStatus s;
      s.touched_down = !autopilot_->armed();
      status_.send(std::move(s));
      status_sent_ = true;
      was_armed_ = autopilot_->armed();
    }
    return alight::Status::ok();
  }

  void report(alight::Report& r) const override {
    std::vector<double> rtt = round_trips_ms_;
    std::sort(rtt.begin(), rtt.end());
    const auto at = [&](double q) {
      return rtt.empty() ? 0.0 : rtt[static_cast<size_t>(q * (rtt.size() - 1))];
    };
    const mavlink::Parser::Counts& c = endpoint_.counts();
    r.add_json(name_,
               nlohmann::json{
                   {"frames", c.frames},
                   {"crc_errors", c.crc_errors},
                   {"lost", c.lost},
                   {"sent", endpoint_.sent()},
                   {"unsent", endpoint_.unsent()},
                   {"imu_sent", imu_sent_},
                   {"attitude_targets", targets_},
                   {"bad_attitude_targets", bad_targets_},
                   {"landing_targets", landing_targets_},
                   {"vehicle_heartbeats", vehicle_heartbeats_},
                   {"armed", autopilot_ && autopilot_->armed()},
                   {"timesync_round_trip_ms",
                    {{"count", rtt.size()}, {"p50", at(0.5)}, {"p90", at(0.9)}, {"max", at(1.0)}}}}
                   .dump());
  }

 private:
  static constexpr uint8_t kTypeHelicopter = 4;                // MAV_TYPE_HELICOPTER
  static constexpr uint8_t kAutopilotArdupilot = 3;            // MAV_AUTOPILOT_ARDUPILOTMEGA
  static constexpr uint8_t kModeCustom = 1, kModeArmed = 128;  // MAV_MODE_FLAG_*
  static constexpr uint32_t kGuidedNoGps = 20;                 // Copter's mode number
  static constexpr uint8_t kStateStandby = 3;                  // MAV_STATE_STANDBY
  static constexpr size_t kMaxRoundTrips = 100'000;

  static bool due(alight::Time now, std::optional<alight::Time>& last, double hz) {
    if (last && alight::seconds(now - *last) < 1.0 / hz) return false;
    last = now;
    return true;
  }

  void handle(alight::Context& ctx, const mavlink::Frame& f, int64_t arrival) {
    const std::span<const uint8_t> payload(f.payload);
    if (f.id == mavlink::SetAttitudeTarget::kDefinition.id) {
      const auto m = mavlink::SetAttitudeTarget::unpack(payload);
      if (m.target_system != 0 && m.target_system != endpoint_.system()) return;
      const Eigen::Quaterniond q(m.q[0], m.q[1], m.q[2], m.q[3]);
      const bool flies = (m.type_mask & mavlink::SetAttitudeTarget::kIgnoreAttitude) == 0 &&
                         autopilot_->take_target(q, m.thrust, alight::Time{arrival}.seconds());
      if (flies)
        ++targets_;
      else if (bad_targets_++ == 0)
        ctx.warn("a SET_ATTITUDE_TARGET that cannot be flown: not taken (told once)");
    } else if (f.id == mavlink::LandingTarget::kDefinition.id) {
      ++landing_targets_;
    } else if (f.id == mavlink::Heartbeat::kDefinition.id) {
      ++vehicle_heartbeats_;
    } else if (f.id == mavlink::Timesync::kDefinition.id) {
      const auto m = mavlink::Timesync::unpack(payload);
      if (m.tc1 != 0 && round_trips_ms_.size() < kMaxRoundTrips)
        round_trips_ms_.push_back(static_cast<double>(arrival - m.ts1) * 1e-6);
    }
  }

  /// One HIGHRES_IMU a gyro sample, with the newest accelerometer sample not yet sent.
  void send_imu(alight::Context& ctx) {
    while (alight::Ref<landing::ImuSample> a = accel_.pop()) accel_b_ = a->accel_b;
    while (alight::Ref<landing::ImuSample> g = gyro_.pop()) {
      mavlink::HighresImu m;
      m.time_usec = static_cast<uint64_t>(
          (g->header.stamp.ns + static_cast<int64_t>(boot_age_ * 1e9)) / 1000);
      m.gyro = {static_cast<float>(g->gyro_b.x()), static_cast<float>(g->gyro_b.y()),
                static_cast<float>(g->gyro_b.z())};
      m.fields_updated = mavlink::HighresImu::kGyro;
      if (accel_b_) {
        m.acc = {static_cast<float>(accel_b_->x()), static_cast<float>(accel_b_->y()),
                 static_cast<float>(accel_b_->z())};
        m.fields_updated |= mavlink::HighresImu::kAccel;
        accel_b_.reset();
      }
      if (endpoint_.send(ctx, m)) ++imu_sent_;
    }
  }

  void send_pose(alight::Context& ctx, const landing::VehicleTruth& t) {
    const uint32_t ms = boot_ms(t.header.stamp, boot_age_);
    const landing::Euler e = landing::euler_from_q(t.q_n_b);
    const Eigen::Vector3d w = t.omega_b, p = t.p_n - *origin_;
    mavlink::Attitude a;
    a.time_boot_ms = ms;
    a.roll = static_cast<float>(e.roll);
    a.pitch = static_cast<float>(e.pitch);
    a.yaw = static_cast<float>(e.yaw);
    a.rollspeed = static_cast<float>(w.x());
    a.pitchspeed = static_cast<float>(w.y());
    a.yawspeed = static_cast<float>(w.z());
    endpoint_.send(ctx, a);
    mavlink::LocalPositionNed l;
    l.time_boot_ms = ms;
    l.x = static_cast<float>(p.x());
    l.y = static_cast<float>(p.y());
    l.z = static_cast<float>(p.z());
    l.vx = static_cast<float>(t.v_n.x());
    l.vy = static_cast<float>(t.v_n.y());
    l.vz = static_cast<float>(t.v_n.z());
    endpoint_.send(ctx, l);
  }

  void send_heartbeat(alight::Context& ctx) {
    mavlink::Heartbeat h;
    h.type = kTypeHelicopter;
    h.autopilot = kAutopilotArdupilot;
    h.custom_mode = kGuidedNoGps;
    h.base_mode = kModeCustom | (autopilot_->armed() ? kModeArmed : 0);
    h.system_status = autopilot_->armed() ? mavlink::kStateActive : kStateStandby;
    endpoint_.send(ctx, h);
  }

  alight::Input<landing::VehicleTruth> truth_;
  alight::Input<landing::ImuSample> gyro_, accel_;
  alight::Output<landing::ControlCommand> command_;
  alight::Output<landing::LandingStatus> status_;
  Endpoint endpoint_;
  GuidedOptions options_;
  double pose_hz_ = 50, heartbeat_hz_ = 1, timesync_hz_ = 10;
  double boot_age_ = 3600;

  std::string name_;
  std::optional<GuidedAutopilot> autopilot_;
  std::optional<Eigen::Vector3d> origin_, accel_b_;
  std::optional<alight::Time> last_pose_, last_heartbeat_, last_timesync_;
  std::vector<double> round_trips_ms_;
  bool status_sent_ = false, was_armed_ = true;
  uint64_t imu_sent_ = 0, targets_ = 0, bad_targets_ = 0, landing_targets_ = 0,
           vehicle_heartbeats_ = 0;
};

}  // namespace hil
