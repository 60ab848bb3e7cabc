#pragma once
/// A stand-in for ArduPilot Copter in Guided_NoGPS, as far as the landing
/// needs it: SET_ATTITUDE_TARGET's attitude and thrust in, the simulated
/// vehicle's inner-loop command out (sim.world's ControlCommand), and a land
/// detector that disarms on the ground. It plays the autopilot of the
/// hardware-in-the-loop rehearsal (docs/vehicle.md); nothing of ArduPilot's
/// code, only its documented reading of the message
/// (ardupilot.org/dev/docs/copter-commands-in-guided-mode.html):
///
/// - roll and pitch from the target's quaternion, flown as they come;
/// - the heading from the quaternion, flown by a yaw rate proportional to the
///   heading error, ω = k_ψ wrap(ψ_target − ψ), at most yaw_rate_max;
/// - thrust as a climb rate (GUID_OPTIONS = 0): 0.5 holds the height, 0 descends
///   at descent_rate_max, 1 climbs at climb_rate_max;
/// - a target older than target_timeout_s (GUID_TIMEOUT) is not flown;
/// - landed (skids on the ground, not commanded to climb, slower than
///   land_speed_max) for land_detect_s: disarmed, the engine off for good.

#include <landing/messages.hpp>

#include <Eigen/Geometry>

#include <optional>

namespace hil {

struct GuidedOptions {
  double climb_rate_max = 2.5;    ///< climb rate of thrust 1 (WPNAV_SPEED_UP) [m/s]
  double descent_rate_max = 1.5;  ///< descent rate of thrust 0 (WPNAV_SPEED_DN) [m/s]
  double yaw_gain = 2.0;          ///< k_ψ [1/s]
  double yaw_rate_max = 0.8;      ///< [rad/s]
  double target_timeout_s = 3.0;  ///< GUID_TIMEOUT [s]
  double land_detect_s = 1.0;     ///< landed this long disarms [s]
  double land_speed_max = 0.3;    ///< landed: slower than this [m/s]
};

class GuidedAutopilot {
 public:
  explicit GuidedAutopilot(const GuidedOptions& options = {}) : options_(options) {}

  /// A SET_ATTITUDE_TARGET received at `t_s`: attitude body → local NED (w x y z)
  /// and thrust. False (not taken) when either is not finite, the quaternion is
  /// not near unit length, or the thrust is outside [0, 1].
  bool take_target(const Eigen::Quaterniond& q_n_b, double thrust, double t_s);

  /// The inner-loop command for the vehicle as it truly is at `truth.header.stamp`;
  /// nullopt while there is no target younger than target_timeout_s (the vehicle's
  /// own hold then flies: sim.world's command_timeout_s). Disarmed, the engine off.
  std::optional<landing::ControlCommand> command(const landing::VehicleTruth& truth);

  bool armed() const { return armed_; }

 private:
  GuidedOptions options_;
  Eigen::Quaterniond target_q_ = Eigen::Quaterniond::Identity();
  double target_thrust_ = 0.5, target_t_s_ = 0;
  bool has_target_ = false, armed_ = true;
  std::optional<double> landed_since_s_;
};

}  // namespace hil
