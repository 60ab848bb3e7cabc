#pragma once
/// The pad's pose from the ellipses of its circles.
///
/// Model (the paper's equations 1–3). A circle of the pad plane (z = 0) with
/// centre (x₀, y₀) and radius r is the conic C_p = [[1, 0, −x₀], [0, 1, −y₀],
/// [−x₀, −y₀, x₀² + y₀² − r²]]. With the pose x_c = R x_p + t and the intrinsics
/// K, the plane maps to the ideal (undistorted) image by H = K [r₁ r₂ t], and
/// the circle to the ellipse C_i = H⁻ᵀ C_p H⁻¹ (equation 2). The features of
/// C_i (its centre, semi-axes or shape matrix) are compared with those fitted
/// to the undistorted contour points; Levenberg–Marquardt minimises the
/// σ-weighted squared differences (equation 3) over (rvec, t), with Ceres'
/// automatic derivatives (jets).
///
/// The coarse pose: each circle's distance from the camera is f r / l_a (the
/// semi-major axis is not foreshortened), along the ray through its ellipse's
/// centre; the rigid motion that best maps the pad-frame centres onto those
/// camera-frame points (Kabsch/Horn) initialises the refinement.

#include <vision/conic.hpp>

#include <Eigen/Core>

#include <optional>
#include <span>

namespace landing::vision {

/// One pad circle matched to one measured ellipse.
struct CircleObservation {
  Eigen::Vector2d center_p{0, 0};  ///< circle centre in the pad plane [m]
  double radius = 0;               ///< [m]
  Ellipse measured;                ///< in ideal pixels
  double sigma_center = 0.05;      ///< σ_c of the measured centre [px]
  double sigma_axis = 0.05;        ///< σ_l of the measured semi-axes / shape [px]
};

/// Pad → camera: x_c = R x_p + t.
struct PadPose {
  Eigen::Vector3d rvec = Eigen::Vector3d::Zero();  ///< Rodrigues [rad]
  Eigen::Vector3d t = Eigen::Vector3d::Zero();     ///< pad origin in the camera frame [m]

  Eigen::Matrix3d R() const;
  static PadPose from(const Eigen::Matrix3d& R, const Eigen::Vector3d& t);
  /// The camera centre in the pad frame, −Rᵀt [m].
  Eigen::Vector3d camera_position() const { return -R().transpose() * t; }
};

/// What each circle contributes to equation 3.
enum class PoseResiduals {
  kPaper,  ///< (u_e, v_e, l_a, l_b): the paper's four, σ = (σ_c, σ_c, σ_l, σ_l)
  kShape,  ///< (u_e, v_e, S₁₁, √2 S₁₂, S₂₂): centre and the full shape, smooth at circles
};

struct PoseOptions {
  PoseResiduals residuals = PoseResiduals::kShape;
  /// Huber loss scale in σ units (residuals beyond it count linearly); 0: plain least squares.
  double huber = 0;
  int max_iterations = 30;
};

struct PoseResult {
  PadPose pose;
  /// Covariance of (rvec, t) [rad², m²], (JᵀJ)⁻¹ of the σ-weighted residuals at the solution.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  double rms_px = 0;        ///< RMS of the residuals in pixels
  double rms_whitened = 0;  ///< RMS of the σ-weighted residuals (≈ 1 when σ is right)
  double cost = 0;          ///< the final cost, ½ Σ ρ(r²) over the circles' whitened residuals
  int residuals = 0;
  int iterations = 0;
};

/// H = K [r₁ r₂ t], the pad plane → ideal image homography.
Eigen::Matrix3d plane_homography(const Eigen::Matrix3d& K, const PadPose& pose);
/// The ideal-image ellipse of a pad circle, or nothing when the circle is not
/// entirely in front of the camera.
std::optional<Ellipse> predict_ellipse(const Eigen::Matrix3d& K, const PadPose& pose,
                                       const Eigen::Vector2d& center_p, double radius);
/// The coarse pose from at least three non-collinear observations.
std::optional<PadPose> coarse_pose(const Eigen::Matrix3d& K,
                                   std::span<const CircleObservation> observations);
/// The other solution of a distant planar target: the plane normal mirrored
/// about the line of sight to the pad origin (the two poses that weak
/// perspective cannot tell apart).
PadPose mirrored_tilt(const PadPose& pose);
/// Levenberg–Marquardt from `initial`. Nothing when the problem is degenerate
/// (fewer than 6 residuals) or the solver fails.
std::optional<PoseResult> refine_pose(const Eigen::Matrix3d& K,
                                      std::span<const CircleObservation> observations,
                                      const PadPose& initial, const PoseOptions& options);

}  // namespace landing::vision
