#pragma once
/// Camera poses for the renderer, in the convention of PAD.md: a point x_p of
/// the pad frame (x east, y north, z up, origin at the pad centre) is seen at
/// x_c = R_c_p x_p + t_c_p in the camera frame (OpenCV: x right, y down, z forward).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sim_camera {

struct CameraPose {
  Eigen::Matrix3d R_c_p = Eigen::Matrix3d::Identity();  ///< pad → camera rotation
  Eigen::Vector3d t_c_p = Eigen::Vector3d::Zero();      ///< pad origin in the camera frame [m]

  /// The camera centre in the pad frame, −R_c_pᵀ t_c_p [m].
  Eigen::Vector3d center_p() const { return -R_c_p.transpose() * t_c_p; }

  /// From OpenCV's rvec (Rodrigues vector of R_c_p [rad]) and tvec [m].
  static CameraPose from_rvec_tvec(const Eigen::Vector3d& rvec, const Eigen::Vector3d& tvec);
  /// The Rodrigues vector of R_c_p [rad].
  Eigen::Vector3d rvec() const;

  /// A camera at `center_p` whose optical axis points at `target_p` (both pad
  /// frame [m]), with image "up" towards pad +z (or towards pad +y when looking
  /// straight down or up). Precondition: center_p ≠ target_p.
  static CameraPose looking_at(const Eigen::Vector3d& center_p, const Eigen::Vector3d& target_p);
};

/// The camera pose from the vehicle's pose and the pan/tilt angles (DESIGN.md frames):
/// R_n_c = R_n_b · R_b_c(pan, tilt), camera centre p_n + R_n_b · mount_b, and the
/// pad frame in NED by landing::R_n_p().
/// \param p_n      body origin, NED from the pad centre [m]
/// \param q_n_b    attitude, body → NED
/// \param pan, tilt  PTU angles [rad] (landing::R_b_c)
/// \param mount_b  camera centre in the body frame (FRD) [m]
CameraPose camera_pose_from_vehicle(const Eigen::Vector3d& p_n, const Eigen::Quaterniond& q_n_b,
                                    double pan, double tilt, const Eigen::Vector3d& mount_b);

}  // namespace sim_camera
