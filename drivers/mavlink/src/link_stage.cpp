// The plugin `mavlink`: the stage mavlink.link, alight's end of a MAVLink
// link to an autopilot (ArduPilot, PX4) over UDP or a serial line.

#include <mavlink/clock_map.hpp>
#include <mavlink/codec.hpp>
#include <mavlink/stage_support.hpp>
#include <mavlink/messages.hpp>
#include <mavlink/signing.hpp>
#include <mavlink/transport.hpp>
#include <mavlink/vehicle_track.hpp>

#include <landing/angles.hpp>
#include <landing/frames.hpp>
#include <landing/messages.hpp>

#include <alight/alight.hpp>
#include <alight/checks.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

namespace mavlink {
namespace {

/// The pad seen from the vehicle as LANDING_TARGET: its centre in the body
/// frame (FRD) from the vision pose (vehicle in the pad-centred NED frame),
/// position_valid; the angles as a camera looking straight down (image x to
/// the right, image y aft) would see it. Nullopt if that is not finite.
std::optional<LandingTarget> landing_target(const landing::VisionPose& pose) {
  const Eigen::Vector3d r_b = pose.q_n_b.normalized().conjugate() * (-pose.p_n);
  const double distance = r_b.norm();
  if (!r_b.allFinite() || !(distance > 0)) return std::nullopt;
  LandingTarget t;
  t.time_usec = static_cast<uint64_t>(std::max<int64_t>(pose.header.stamp.ns / 1000, 0));
  t.frame = kFrameBodyFrd;
  t.x = static_cast<float>(r_b.x());
  t.y = static_cast<float>(r_b.y());
  t.z = static_cast<float>(r_b.z());
  t.distance = static_cast<float>(distance);
  t.angle_x = static_cast<float>(std::atan2(r_b.y(), r_b.z()));
  t.angle_y = static_cast<float>(std::atan2(-r_b.x(), r_b.z()));
  t.type = kTargetVisionFiducial;
  t.position_valid = 1;
  return t;
}

}  // namespace

/// alight's end of a MAVLink link to an autopilot, over UDP or a serial line: sends the pad as
/// LANDING_TARGET for each vision pose (the precision-landing input of
/// ArduPilot's PLND_TYPE = 1; for PX4 in the autopilot's local frame, where
/// its ATTITUDE and LOCAL_POSITION_NED put the vehicle at the frame's
/// exposure), a HEARTBEAT as an onboard computer, turns the autopilot's
/// HIGHRES_IMU into IMU samples for the navigation filter, passes the
/// landing controller's commands on as SET_ATTITUDE_TARGET, and answers the
/// autopilot's TIMESYNC requests with the graph's clock.
/// Inputs:  target (VisionPose, each; optional), command (ControlCommand, each; optional).
/// Outputs: imu (ImuSample): one per HIGHRES_IMU received, stamped with its
///          measurement time (the autopilot's clock mapped to the graph's).
/// Graph:   <stage name="autopilot" type="mavlink.link" rate_hz="200"/>
class LinkStage final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    target_ = spec.input<landing::VisionPose>("target").optional().doc(
        "vision pose: the pad is sent as LANDING_TARGET (target_frame)");
    command_ = spec.input<landing::ControlCommand>("command").optional().doc(
        "the controller's attitude, yaw rate and vertical speed: sent as SET_ATTITUDE_TARGET");
    imu_ = spec.output<landing::ImuSample>("imu").doc(
        "the autopilot's HIGHRES_IMU, body FRD, stamped with its measurement time");
    link_params_.declare(spec, "127.0.0.1:14540", "the autopilot");
    spec.param("system_id", &system_)
        .range(1, 255)
        .doc("our MAVLink system id (the vehicle's, as the autopilot's)");
    spec.param("component_id", &component_).range(1, 255).doc("our MAVLink component id");
    spec.param("autopilot_system", &autopilot_)
        .range(0, 255)
        .doc("read messages of this system only; 0: any");
    spec.param("imu", &imu_index_)
        .range(-1, 255)
        .doc("which of the autopilot's IMUs (HIGHRES_IMU id); -1: any");
    spec.param("target_frame", &target_frame_)
        .one_of({"body_frd", "local_ned"})
        .doc(
            "LANDING_TARGET's frame: body_frd (ArduPilot) or local_ned (PX4: "
            "the autopilot's own frame, from its ATTITUDE and LOCAL_POSITION_NED)");
    spec.param("climb_rate_max_mps", &climb_max_)
        .range(0.01, 50)
        .unit("m/s")
        .doc("the climb rate of thrust 1 (ArduPilot: WPNAV_SPEED_UP)");
    spec.param("descent_rate_max_mps", &descent_max_)
        .range(0.01, 50)
        .unit("m/s")
        .doc("the descent rate of thrust 0 (ArduPilot: WPNAV_SPEED_DN)");
    spec.param("yaw_lead_max_deg", &yaw_lead_)
        .range(0, 180)
        .unit("deg")
        .doc("how far the commanded heading may run ahead of the autopilot's");
    spec.param("stamps", &stamps_)
        .one_of({"autopilot", "arrival"})
        .doc(
            "the autopilot's samples stamped with its own times mapped to the graph's clock "
            "(by the least delayed message), or with their arrival");
    spec.param("signing_key_file", &signing_key_file_)
        .doc(
            "a file with the link's 32-byte secret key in hex: every frame sent is signed, every "
            "frame received must be; empty: no signing");
    spec.param("signing_passphrase_file", &signing_passphrase_file_)
        .doc(
            "instead of signing_key_file: a file with the passphrase a ground station set the key "
            "with (the key is its SHA-256, as MAVProxy and QGroundControl make it)");
    spec.param("accept_unsigned", &accept_unsigned_)
        .doc("with a signing key, read unsigned frames too");
    spec.param("heartbeat_hz", &heartbeat_hz_)
        .range(0, 50)
        .unit("Hz")
        .doc("our HEARTBEAT's rate; 0: none");
  }

  alight::Status start(alight::Context& ctx) override {
    name_ = ctx.stage_name();
    if (alight::Status s = start_signing(ctx); !s.is_ok()) return s;
    local_ned_ = target_frame_ == "local_ned";
    autopilot_stamps_ = stamps_ == "autopilot";
    std::string error;
    link_ = open_link(link_params_.options(ctx), error);
    if (!link_) return alight::Status::error(error);
    // A datagram is whole: a frame it cuts short never continues into the next.
    parser_ = Parser(registry_, link_->framing());
    return alight::Status::ok();
  }

  alight::Status process(alight::Context& ctx) override {
    // Everything waiting, a bounded number of reads a run, each read's frames with its arrival.
    std::string error;
    if (!read_frames(ctx, *link_, parser_, frame_, datagram_, kMaxReads, error,
                     [&](int64_t arrival) { handle(ctx, arrival); }))
      return alight::Status::error(error);

    const alight::Time now = ctx.now();
    if (signer_ && alight::seconds(now - last_timestamp_save_) >= kTimestampSaveIntervalS) {
      save_timestamp(ctx);
      last_timestamp_save_ = now;
    }
    if (heartbeat_hz_ > 0 &&
        (heartbeats_ == 0 || alight::seconds(now - last_heartbeat_) >= 1.0 / heartbeat_hz_)) {
      Heartbeat h;
      h.type = kTypeOnboardController;
      h.autopilot = kAutopilotInvalid;
      h.system_status = kStateActive;
      if (send(ctx, h)) {
        ++heartbeats_;
        last_heartbeat_ = now;
      }
    }
    if (command_.connected())
      while (alight::Ref<landing::ControlCommand> c = command_.pop()) {
        const std::optional<SetAttitudeTarget> m = attitude_target(*c);
        if (m && send(ctx, *m))
          ++commands_;
        else
          ++commands_unsent_;
      }
    if (target_.connected())
      while (alight::Ref<landing::VisionPose> pose = target_.pop()) {
        if (!pose->valid) continue;
        std::optional<LandingTarget> t = landing_target(*pose);
        if (!t) {
          ++bad_poses_;
          continue;
        }
        if (local_ned_ && !to_local_ned(*t, pose->header.stamp)) {
          ++targets_unlocated_;
          continue;
        }
        if (send(ctx, *t))
          ++targets_;
        else
          ++targets_unsent_;
      }
    return alight::Status::ok();
  }

  void stop(alight::Context& ctx) override {
    if (signer_) save_timestamp(ctx);
  }

  void report(alight::Report& r) const override {
    const Parser::Counts& c = parser_.counts();
    r.add_json(name_, counts_json({
        {"frames", c.frames},
        {"crc_errors", c.crc_errors},
        {"unknown", c.unknown},
        {"skipped_bytes", c.skipped_bytes},
        {"lost", c.lost},
        {"truncated", c.truncated},
        {"imu", imu_samples_},
        {"rejected", rejected_},
        {"autopilot_heartbeats", autopilot_heartbeats_},
        {"autopilot_poses", autopilot_poses_},
        {"targets_sent", targets_},
        {"targets_unsent", targets_unsent_},
        {"targets_unlocated", targets_unlocated_},
        {"bad_poses", bad_poses_},
        {"commands_sent", commands_},
        {"commands_unsent", commands_unsent_},
        {"heartbeats_sent", heartbeats_},
        {"send_errors", send_errors_},
        {"unsigned_dropped", unsigned_dropped_},
        {"bad_signatures", bad_signatures_},
        {"replayed", replayed_},
        {"timestamp_save_errors", timestamp_save_errors_},
        {"timesyncs_answered", timesyncs_answered_}}));
  }

 private:
  static constexpr int kMaxReads = 64;
  static constexpr size_t kMaxKeyFileBytes = 4096;  // a key is 64 hex digits and a newline
  // Our signing timestamp is saved this often, and at stop; a restart starts
  // this much past the saved one (the most signed since the last save).
  static constexpr double kTimestampSaveIntervalS = 5;
  static constexpr uint64_t kTimestampSaveInterval = 500'000;  // [10 µs]

  /// The key (signing_key_file, or signing_passphrase_file's SHA-256) and our
  /// timestamp kept next to it: the later of the clock's and the saved one
  /// (a missing or unreadable file is told and the clock used); the file is
  /// written at once, so that a place it cannot be kept is a start error.
  alight::Status start_signing(alight::Context& ctx) {
    const bool by_key = !signing_key_file_.empty(),
               by_passphrase = !signing_passphrase_file_.empty();
    if (!by_key && !by_passphrase) return alight::Status::ok();
    if (by_key && by_passphrase)
      return alight::Status::error("signing_key_file and signing_passphrase_file: give one of them");
    const std::string option = by_key ? "signing_key_file" : "signing_passphrase_file";
    const std::string path =
        ctx.resolve_path(by_key ? signing_key_file_ : signing_passphrase_file_);
    std::string reason;
    const std::optional<std::string> text = alight::read_file(path, kMaxKeyFileBytes, reason);
    if (!text) return alight::Status::error(option + " '" + path + "': " + reason);
    std::optional<SigningKey> key;
    if (by_key) {
      key = parse_signing_key(*text);
      if (!key) return alight::Status::error(option + " '" + path + "': not a key (64 hexadecimal digits)");
    } else {
      const std::optional<std::string> passphrase = passphrase_of_file_text(*text);
      if (!passphrase) return alight::Status::error(option + " '" + path + "': empty");
      key = key_from_passphrase(*passphrase);
    }
    timestamp_path_ = path + ".timestamp";
    uint64_t floor = 0;
    if (const std::optional<uint64_t> saved = load_signing_timestamp(timestamp_path_, reason))
      floor = *saved + kTimestampSaveInterval;
    else
      ctx.warn("signing timestamp '" + timestamp_path_ + "': " + reason +
               "; starting from the clock's (an autopilot that saw later timestamps from us "
               "refuses our frames until the clock passes them)");
    signer_.emplace(*key, 0, floor);
    verifier_.emplace(*key);
    if (!save_signing_timestamp(timestamp_path_, std::max(floor, signing_timestamp(realtime_ns())), reason))
      return alight::Status::error("signing timestamp '" + timestamp_path_ + "': cannot be kept: " + reason);
    return alight::Status::ok();
  }

  /// Our last signing timestamp into its file (a failure told once, counted).
  void save_timestamp(alight::Context& ctx) {
    std::string reason;
    const uint64_t timestamp = std::max(signer_->last(), signing_timestamp(realtime_ns()));
    if (!save_signing_timestamp(timestamp_path_, timestamp, reason) && timestamp_save_errors_++ == 0)
      ctx.warn("signing timestamp '" + timestamp_path_ + "': not saved: " + reason + " (told once)");
  }

  /// The frame just parsed (frame_), arrived at `arrival` on the graph's clock [ns].
  void handle(alight::Context& ctx, int64_t arrival) {
    if (autopilot_ != 0 && frame_.system != autopilot_) return;
    if (frame_.system == system_ && frame_.component == component_) return;  // our own echo
    if (verifier_) {
      if (!frame_.signed_frame) {
        if (!accept_unsigned_) return void(++unsigned_dropped_);
      } else {
        switch (verifier_->check(frame_, realtime_ns(), signer_->last())) {
          case Verifier::Verdict::kGood:
            signer_->take_up(timestamp_of(frame_));  // ours never behind the other end's
            break;
          case Verifier::Verdict::kBadSignature: return void(++bad_signatures_);
          case Verifier::Verdict::kReplayed: return void(++replayed_);
        }
      }
    }
    const std::span<const uint8_t> payload(frame_.payload);
    if (frame_.id == Heartbeat::kDefinition.id) {
      if (Heartbeat::unpack(payload).autopilot != kAutopilotInvalid) ++autopilot_heartbeats_;
    } else if (frame_.id == Attitude::kDefinition.id) {
      const Attitude m = Attitude::unpack(payload);
      const Eigen::Quaterniond q = landing::q_from_euler({m.roll, m.pitch, m.yaw});
      if (!q.coeffs().allFinite()) return reject(ctx, "ATTITUDE");
      track_.add_attitude(stamp(boot_clock_, boot_ns(m.time_boot_ms), arrival), q);
      autopilot_yaw_ = m.yaw;
      ++autopilot_poses_;
      autopilot_id_ = frame_.system;
    } else if (frame_.id == LocalPositionNed::kDefinition.id) {
      const LocalPositionNed m = LocalPositionNed::unpack(payload);
      const Eigen::Vector3d p(m.x, m.y, m.z);
      if (!p.allFinite()) return reject(ctx, "LOCAL_POSITION_NED");
      track_.add_position(stamp(boot_clock_, boot_ns(m.time_boot_ms), arrival), p);
    } else if (frame_.id == HighresImu::kDefinition.id) {
      const HighresImu m = HighresImu::unpack(payload);
      if (imu_index_ >= 0 && m.imu != imu_index_) return;
      landing::ImuSample s;
      s.header.stamp.ns = stamp(imu_clock_, usec_ns(m.time_usec), arrival);
      s.has_accel = (m.fields_updated & HighresImu::kAccel) == HighresImu::kAccel;
      s.has_gyro = (m.fields_updated & HighresImu::kGyro) == HighresImu::kGyro;
      s.accel_b = Eigen::Vector3d(m.acc[0], m.acc[1], m.acc[2]);
      s.gyro_b = Eigen::Vector3d(m.gyro[0], m.gyro[1], m.gyro[2]);
      // A sample with a non-finite value it claims is not passed on.
      if ((!s.has_accel && !s.has_gyro) || (s.has_accel && !s.accel_b.allFinite()) ||
          (s.has_gyro && !s.gyro_b.allFinite()))
        return reject(ctx, "HIGHRES_IMU");
      imu_.send(std::move(s));
      ++imu_samples_;
    } else if (frame_.id == Timesync::kDefinition.id) {
      answer_timesync(ctx, Timesync::unpack(payload));
    }
  }

  /// A TIMESYNC request answered at once with our clock (the graph's real-time
  /// clock, on which LANDING_TARGET's time_usec is): the autopilot learns the
  /// offset between its clock and ours from the round trip.
  void answer_timesync(alight::Context& ctx, const Timesync& request) {
    if (request.tc1 != 0) return;  // an answer, to someone's request
    if (request.target_system != 0 && request.target_system != system_) return;
    Timesync answer;
    answer.tc1 = monotonic_ns();
    answer.ts1 = request.ts1;
    answer.target_system = frame_.system;
    answer.target_component = frame_.component;
    if (send(ctx, answer)) ++timesyncs_answered_;
  }

  /// time_boot_ms [ns]; time_usec [ns], 0 (not stamped) beyond what 64 bits
  /// of nanoseconds hold (580 years: not a clock).
  static int64_t boot_ns(uint32_t time_boot_ms) { return int64_t{time_boot_ms} * 1'000'000; }
  static int64_t usec_ns(uint64_t time_usec) {
    constexpr uint64_t kMostUsec = static_cast<uint64_t>(INT64_MAX / 1000);
    return time_usec <= kMostUsec ? static_cast<int64_t>(time_usec) * 1000 : 0;
  }

  /// An autopilot message with a value that is not finite: counted, not used,
  /// told once.
  void reject(alight::Context& ctx, const char* message) {
    if (rejected_++ == 0)
      ctx.warn(std::string(message) + " with a value that is not finite: not used (told once)");
  }

  /// A sample's time on the graph's clock [ns]: its own (`remote_ns`, the
  /// autopilot's clock) mapped through `clock`, or its `arrival`.
  int64_t stamp(ClockMap& clock, int64_t remote_ns, int64_t arrival) const {
    return autopilot_stamps_ && remote_ns > 0 ? clock.map(remote_ns, arrival) : arrival;
  }

  /// `t` (body frame) into the autopilot's local NED frame, where the vehicle
  /// was at `stamp`; false when the track does not know.
  bool to_local_ned(LandingTarget& t, alight::Time stamp) const {
    const std::optional<VehicleTrack::Pose> vehicle = track_.at(stamp.ns);
    if (!vehicle) return false;
    const Eigen::Vector3d r = vehicle->p + vehicle->q * Eigen::Vector3d(t.x, t.y, t.z);
    t.frame = kFrameLocalNed;
    t.x = static_cast<float>(r.x());
    t.y = static_cast<float>(r.y());
    t.z = static_cast<float>(r.z());
    return true;
  }

  /// The controller's command as SET_ATTITUDE_TARGET, as ArduPilot's Guided
  /// modes read it: roll and pitch, and a heading (the yaw rate integrated from
  /// the autopilot's heading at the first command, never more than
  /// yaw_lead_max_deg ahead of it), in the quaternion; the vertical speed as
  /// the thrust's climb rate (0.5: none). Nullopt until the autopilot's
  /// attitude is known, or for a command that is not finite.
  std::optional<SetAttitudeTarget> attitude_target(const landing::ControlCommand& c) {
    if (!autopilot_yaw_ || !(std::isfinite(c.roll_rad) && std::isfinite(c.pitch_rad) &&
                             std::isfinite(c.yaw_rate_rad_s) && std::isfinite(c.vz_mps)))
      return std::nullopt;
    const double t = c.header.stamp.seconds();
    if (!heading_) {
      heading_ = *autopilot_yaw_;
    } else {
      *heading_ += c.yaw_rate_rad_s * std::clamp(t - last_command_s_, 0.0, 1.0);
      const double lead = landing::wrap_angle(*heading_ - *autopilot_yaw_);
      const double most = yaw_lead_ * landing::kDeg;
      *heading_ = *autopilot_yaw_ + std::clamp(lead, -most, most);
    }
    last_command_s_ = t;
    SetAttitudeTarget m;
    m.time_boot_ms = static_cast<uint32_t>(std::max<int64_t>(c.header.stamp.ns / 1'000'000, 0));
    const Eigen::Quaterniond q = landing::q_from_euler({c.roll_rad, c.pitch_rad, *heading_});
    m.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
           static_cast<float>(q.z())};
    // vz is positive down: descending below 0.5, climbing above.
    const double climb = -c.vz_mps;
    m.thrust = static_cast<float>(
        std::clamp(0.5 + 0.5 * climb / (climb > 0 ? climb_max_ : descent_max_), 0.0, 1.0));
    m.type_mask = SetAttitudeTarget::kIgnoreBodyRates;
    m.target_system = static_cast<uint8_t>(autopilot_ != 0 ? autopilot_ : autopilot_id_);
    m.target_component = 1;  // MAV_COMP_ID_AUTOPILOT1
    return m;
  }

  /// Frames and sends `m`; false when there is no remote yet or the send
  /// failed (counted and told once: a link that drops a frame must not stop
  /// the graph that flies).
  template <typename Message>
  bool send(alight::Context& ctx, const Message& m) {
    std::array<uint8_t, kMaxFrame> bytes;
    size_t n =
        encode(m, seq_, static_cast<uint8_t>(system_), static_cast<uint8_t>(component_), bytes);
    if (signer_) n = signer_->sign(bytes, n, Message::kDefinition, realtime_ns());
    std::string error;
    if (!link_->send(std::span<const uint8_t>(bytes.data(), n), error)) {
      if (!error.empty() && send_errors_++ == 0) ctx.warn(error);
      return false;
    }
    ++seq_;
    return true;
  }

  alight::Input<landing::VisionPose> target_;
  alight::Input<landing::ControlCommand> command_;
  alight::Output<landing::ImuSample> imu_;
  LinkParams link_params_;
  std::string target_frame_ = "body_frd";
  std::string stamps_ = "autopilot";
  std::string signing_key_file_;
  std::string signing_passphrase_file_;
  int system_ = 1;
  int component_ = kComponentOnboardComputer;
  int autopilot_ = 0;
  int imu_index_ = 0;
  bool accept_unsigned_ = false;
  double heartbeat_hz_ = 1.0;
  double climb_max_ = 2.5;
  double descent_max_ = 1.5;
  double yaw_lead_ = 20.0;

  std::string name_;
  std::unique_ptr<Transport> link_;
  Registry registry_ = common_messages();
  Parser parser_{registry_};
  Frame frame_;
  VehicleTrack track_;
  std::optional<Signer> signer_;
  std::optional<Verifier> verifier_;
  std::string timestamp_path_;  // our signing timestamp, next to the key
  alight::Time last_timestamp_save_{};
  // The autopilot's clocks: HIGHRES_IMU's time_usec, and time_boot_ms of the others.
  ClockMap imu_clock_, boot_clock_{10.0, 1.0, kBootMsWrapNs};
  std::optional<double> autopilot_yaw_, heading_;  // [rad]
  double last_command_s_ = 0;
  uint8_t autopilot_id_ = 1;
  bool local_ned_ = false, autopilot_stamps_ = true;  // target_frame, stamps
  std::array<uint8_t, 65536> datagram_{};
  uint8_t seq_ = 0;
  alight::Time last_heartbeat_{};
  uint64_t heartbeats_ = 0, imu_samples_ = 0, rejected_ = 0, autopilot_heartbeats_ = 0,
           targets_ = 0, targets_unsent_ = 0, bad_poses_ = 0, send_errors_ = 0,
           targets_unlocated_ = 0, autopilot_poses_ = 0, commands_ = 0, commands_unsent_ = 0,
           unsigned_dropped_ = 0, bad_signatures_ = 0, replayed_ = 0, timesyncs_answered_ = 0,
           timestamp_save_errors_ = 0;
};

}  // namespace mavlink

ALIGHT_PLUGIN("mavlink", "1.0",
              ALIGHT_STAGE(mavlink::LinkStage, "mavlink.link",
                           "MAVLink to an autopilot (UDP, serial): LANDING_TARGET and attitude targets out, IMU in"))
