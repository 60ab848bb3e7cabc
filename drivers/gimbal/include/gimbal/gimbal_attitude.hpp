#pragma once
/// A pan/tilt unit's angles (landing::PtuState's: pan about body z, positive
/// to the right; tilt positive down, +π/2 straight down) as the attitude of a
/// MAVLink gimbal device in the vehicle frame (gimbal protocol v2,
/// GIMBAL_DEVICE_FLAGS_YAW_IN_VEHICLE_FRAME, roll and pitch not locked to the
/// horizon): yaw = pan, pitch = −tilt (MAVLink's pitch is positive up),
/// roll = 0; q = R_z(yaw) R_y(pitch), as landing::R_b_c turns the camera.

#include <mavlink/messages.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <optional>

namespace gimbal {

inline Eigen::Quaterniond gimbal_attitude(double pan, double tilt) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(pan, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitY()));
}

/// The angles and their rates [rad, rad/s] a gimbal device reports.
struct PanTilt {
  double pan = 0, tilt = 0, pan_rate = 0, tilt_rate = 0;
  bool horizon_locked = false;  ///< it says its roll or pitch is from the horizon, not the vehicle
};

/// GIMBAL_DEVICE_ATTITUDE_STATUS as pan and tilt in the vehicle frame: a yaw
/// from north (YAW_IN_EARTH_FRAME) taken back by delta_yaw; the rates from
/// the angular velocity (ω = ψ̇ e_z + θ̇ R_z(ψ) e_y), 0 where it is NaN.
/// Nullopt when the attitude is not a finite, non-zero quaternion, or is
/// from north without the delta_yaw to take it back.
inline std::optional<PanTilt> pan_tilt_of(const mavlink::GimbalDeviceAttitudeStatus& s) {
  Eigen::Quaterniond q(s.q[0], s.q[1], s.q[2], s.q[3]);
  if (!q.coeffs().allFinite() || !(q.norm() > 0.5)) return std::nullopt;
  q.normalize();
  const Eigen::Matrix3d R = q.toRotationMatrix();
  PanTilt out;
  const double frame_yaw = std::atan2(R(1, 0), R(0, 0));  // in the frame the flags say
  double yaw = frame_yaw;
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const bool earth = (s.flags & mavlink::kGimbalYawInEarthFrame) != 0;
  if (earth) {
    if (!std::isfinite(s.delta_yaw)) return std::nullopt;
    yaw = std::remainder(yaw - s.delta_yaw, 2 * std::numbers::pi);
  }
  out.pan = yaw;
  out.tilt = -pitch;
  const double wx = s.angular_velocity_x, wy = s.angular_velocity_y;
  double wz = s.angular_velocity_z;
  if (earth) wz = std::isfinite(s.delta_yaw_velocity) ? wz - s.delta_yaw_velocity : NAN;
  out.pan_rate = std::isfinite(wz) ? wz : 0;
  const double pitch_rate = -std::sin(frame_yaw) * wx + std::cos(frame_yaw) * wy;
  out.tilt_rate = std::isfinite(pitch_rate) ? -pitch_rate : 0;
  out.horizon_locked = (s.flags & (mavlink::kGimbalRollLock | mavlink::kGimbalPitchLock)) != 0;
  return out;
}

}  // namespace gimbal
