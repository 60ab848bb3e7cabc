#include <hil/guided_autopilot.hpp>

#include <landing/angles.hpp>
#include <landing/frames.hpp>

#include <algorithm>
#include <cmath>

namespace hil {
namespace {

/// How far from unit length a target's quaternion may be (float rounding, a
/// sender's normalisation).
constexpr double kUnitTolerance = 1e-3;

}  // namespace

bool GuidedAutopilot::take_target(const Eigen::Quaterniond& q_n_b, double thrust, double t_s) {
  if (!q_n_b.coeffs().allFinite() || std::abs(q_n_b.norm() - 1) > kUnitTolerance) return false;
  if (!(thrust >= 0 && thrust <= 1) || !std::isfinite(t_s)) return false;
  target_q_ = q_n_b.normalized();
  target_thrust_ = thrust;
  target_t_s_ = t_s;
  has_target_ = true;
  return true;
}

std::optional<landing::ControlCommand> GuidedAutopilot::command(
    const landing::VehicleTruth& truth) {
  const double t = truth.header.stamp.seconds();
  landing::ControlCommand c;
  c.header.stamp = truth.header.stamp;
  const bool climbing = has_target_ && target_thrust_ > 0.5;
  const bool landed = truth.on_ground && !climbing && truth.v_n.norm() < options_.land_speed_max;
  if (!landed)
    landed_since_s_.reset();
  else if (!landed_since_s_)
    landed_since_s_ = t;
  if (armed_ && landed_since_s_ && t - *landed_since_s_ >= options_.land_detect_s) armed_ = false;
  if (!armed_) {
    c.throttle = 0;
    c.engine_on = false;
    return c;
  }
  if (!has_target_ || t - target_t_s_ > options_.target_timeout_s) return std::nullopt;

  const landing::Euler target = landing::euler_from_q(target_q_);
  const double heading = landing::euler_from_q(truth.q_n_b).yaw;
  c.roll_rad = target.roll;
  c.pitch_rad = target.pitch;
  c.yaw_rate_rad_s = std::clamp(options_.yaw_gain * landing::wrap_angle(target.yaw - heading),
                                -options_.yaw_rate_max, options_.yaw_rate_max);
  // Thrust 0.5 holds the height; NED's vz is positive down.
  const double climb = target_thrust_ >= 0.5
                           ? (target_thrust_ - 0.5) / 0.5 * options_.climb_rate_max
                           : (target_thrust_ - 0.5) / 0.5 * options_.descent_rate_max;
  c.vz_mps = -climb;
  return c;
}

}  // namespace hil
