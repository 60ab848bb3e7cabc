#pragma once
/// From the pad's pose in the camera to the vehicle's pose in the navigation
/// frame, through the pan/tilt unit and the camera mount.
///
/// With R_c_p, t (x_c = R_c_p x_p + t), the PTU angles at the image's exposure,
/// R_b_c = landing::R_b_c(pan, tilt), the camera's position p_b_cam in the body
/// frame and R_n_p = landing::R_n_p():
///   camera in the pad frame   p_p_cam = −R_c_pᵀ t
///   attitude                  R_n_b   = R_n_p R_c_pᵀ R_b_cᵀ
///   body origin               p_n     = R_n_p p_p_cam − R_n_b p_b_cam
/// Covariances follow to first order (numerical Jacobian) from the 6×6 of
/// (rvec, t) and the PTU angle noise; the attitude's is that of the small
/// rotation δθ in `n` with R_n_b,true = exp([δθ]×) R_n_b.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>
#include <span>

namespace landing::vision {

/// One pan/tilt measurement.
struct PtuSample {
  double stamp_s = 0;                  ///< [s]
  double pan = 0, tilt = 0;            ///< [rad]
  double pan_rate = 0, tilt_rate = 0;  ///< [rad/s]
};

struct PtuAngles {
  double pan = 0, tilt = 0;  ///< [rad]
};

/// The PTU angles at `stamp_s`: linear between the two samples around it
/// (samples in time order), or from the newest sample and its rates up to
/// `max_extrapolation_s` beyond it. Nothing when the stamp is older than every
/// sample or too far beyond the newest.
std::optional<PtuAngles> ptu_angles_at(std::span<const PtuSample> samples, double stamp_s,
                                       double max_extrapolation_s);

struct VehiclePose {
  Eigen::Vector3d p_n = Eigen::Vector3d::Zero();              ///< body origin, NED [m]
  Eigen::Quaterniond q_n_b = Eigen::Quaterniond::Identity();  ///< body → NED
  Eigen::Matrix3d cov_p = Eigen::Matrix3d::Zero();            ///< [m²]
  Eigen::Matrix3d cov_att = Eigen::Matrix3d::Zero();          ///< [rad²], small angles in n
};

/// The vehicle pose for a pad pose (rvec, t with covariance `cov`), PTU angles
/// with independent noise σ `ptu_sigma` [rad] each, and the camera at
/// `p_b_cam` [m] in the body frame.
VehiclePose vehicle_pose(const Eigen::Vector3d& rvec, const Eigen::Vector3d& t,
                         const Eigen::Matrix<double, 6, 6>& cov, const PtuAngles& ptu,
                         double ptu_sigma, const Eigen::Vector3d& p_b_cam);

}  // namespace landing::vision
