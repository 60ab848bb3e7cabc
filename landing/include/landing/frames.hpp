#pragma once
/// Frames and rotations of the landing system (DESIGN.md): `n` NED at the pad
/// centre, `b` body FRD, `c` camera (OpenCV), `p` pad (z up).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace landing {

/// Roll φ, pitch θ, yaw ψ (aerospace Z-Y-X order) of a body → NED rotation.
struct Euler {
  double roll = 0, pitch = 0, yaw = 0;  ///< [rad]
};

inline Eigen::Quaterniond q_from_euler(const Euler& e) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(e.yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(e.pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(e.roll, Eigen::Vector3d::UnitX()));
}

inline Euler euler_from_q(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  Euler e;
  e.pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  e.roll = std::atan2(R(2, 1), R(2, 2));
  e.yaw = std::atan2(R(1, 0), R(0, 0));
  return e;
}

/// The pad frame in the navigation frame: pad x = east, pad y = north, pad z =
/// up; the origins coincide. So p_n = R_n_p p_p.
inline Eigen::Matrix3d R_n_p() {
  Eigen::Matrix3d R;
  R << 0, 1, 0,   // north = pad y
      1, 0, 0,    // east  = pad x
      0, 0, -1;   // down  = −pad z
  return R;
}

/// Camera → body rotation for pan/tilt angles. At pan = tilt = 0 the optical
/// axis (camera z) points along body x (forward), camera x along body y (right),
/// camera y along body z (down). Pan turns about body z (positive: to the right,
/// seen from above clockwise); tilt then turns the optical axis down (positive:
/// towards body z, +π/2 is straight down).
inline Eigen::Matrix3d R_b_c(double pan, double tilt) {
  Eigen::Matrix3d R0;
  R0 << 0, 0, 1,  //
      1, 0, 0,    //
      0, 1, 0;
  return (Eigen::AngleAxisd(pan, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(-tilt, Eigen::Vector3d::UnitY()))
             .toRotationMatrix() *
         R0;
}

}  // namespace landing
