#include <sim/hover_controller.hpp>

#include <algorithm>
#include <cmath>

namespace sim {

HoverController::HoverController(const HoverParams& params) : params_(params) {}

void HoverController::set_target(const Eigen::Vector3d& target_n, double heading) {
  params_.target_n = target_n;
  params_.target_heading = heading;
}

VehicleCommand HoverController::update(double dt, const Eigen::Vector3d& p_n,
                                       const Eigen::Vector3d& v_n,
                                       const Eigen::Quaterniond& q_n_b) {
  const HoverParams& P = params_;
  const double yaw = euler_from_rotation(q_n_b.toRotationMatrix()).z();
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector3d e_n = P.target_n - p_n;
  // Heading frame: x forward, y right.
  const Eigen::Vector2d e(c * e_n.x() + s * e_n.y(), -s * e_n.x() + c * e_n.y());
  const Eigen::Vector2d v(c * v_n.x() + s * v_n.y(), -s * v_n.x() + c * v_n.y());

  Eigen::Vector2d accel = P.kp * e - P.kd * v + P.ki * integral_;
  const double norm = accel.norm();
  const bool saturated = norm > P.max_accel;
  if (saturated) accel *= P.max_accel / norm;
  if (!saturated && dt > 0 && P.ki > 0) {
    const double limit = P.max_integral_accel / P.ki;
    integral_ = (integral_ + e * dt).cwiseMax(-limit).cwiseMin(limit);
  }

  VehicleCommand cmd;
  cmd.pitch = std::clamp(-std::atan(accel.x() / P.gravity), -P.max_tilt, P.max_tilt);
  cmd.roll = std::clamp(std::atan(accel.y() / P.gravity), -P.max_tilt, P.max_tilt);

  const double vz = P.kz * e_n.z() + P.kiz * integral_z_;
  cmd.vz = std::clamp(vz, -P.max_climb, P.max_sink);
  if (cmd.vz == vz && dt > 0 && P.kiz > 0) {
    const double limit = P.max_integral_vz / P.kiz;
    integral_z_ = std::clamp(integral_z_ + e_n.z() * dt, -limit, limit);
  }

  cmd.yaw_rate =
      std::clamp(P.k_heading * wrap_angle(P.target_heading - yaw), -P.max_yaw_rate, P.max_yaw_rate);
  cmd.throttle = 1;
  cmd.engine_on = true;
  return cmd;
}

void point_at(const Eigen::Vector3d& p_n, const Eigen::Quaterniond& q_n_b,
              const Eigen::Vector3d& target_n, double& pan, double& tilt) {
  const Eigen::Vector3d d_b = q_n_b.conjugate() * (target_n - p_n);
  pan = std::atan2(d_b.y(), d_b.x());
  tilt = std::atan2(d_b.z(), std::hypot(d_b.x(), d_b.y()));
}

}  // namespace sim
