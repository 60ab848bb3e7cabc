#pragma once
/// Direct least-squares ellipse fit (Fitzgibbon, Pilu, Fisher 1999, in the
/// numerically stable form of Halíř and Flusser 1998), on points normalised to
/// centroid 0 and RMS distance √2 (Hartley's normalisation), with the ellipse
/// constraint 4ac − b² > 0 enforced; and the checks that reject non-ellipses.
///
/// With the conic a x² + b xy + c y² + d x + e y + f = 0 split as a₁ = (a, b, c),
/// a₂ = (d, e, f), and the design matrices D₁ = [x² xy y²], D₂ = [x y 1]:
///   S₁ = D₁ᵀD₁, S₂ = D₁ᵀD₂, S₃ = D₂ᵀD₂, T = −S₃⁻¹S₂ᵀ, M = C₁⁻¹(S₁ + S₂T),
/// a₁ is the eigenvector of M with 4ac − b² > 0, and a₂ = T a₁.

#include <vision/conic.hpp>

#include <Eigen/Core>

#include <optional>
#include <span>
#include <vector>

namespace landing::vision {

/// The algebraic fit alone: the conic (unit Frobenius norm, positive definite
/// quadratic part) or nothing when the points determine no ellipse.
/// Precondition: at least 5 points.
std::optional<Eigen::Matrix3d> fit_conic(std::span<const Eigen::Vector2d> points);

/// The step of fit_conic() that solves Halíř and Flusser's 3 × 3 eigenproblem:
/// of the real eigenvectors a of M, the one with the largest 4 a₀ a₂ − a₁² > 0
/// (unit length, either sign), or nothing. In closed form (the characteristic
/// cubic's roots, each vector a cross product of two rows of M − λI); by QR
/// iteration where roots come too close for that.
std::optional<Eigen::Vector3d> elliptic_eigenvector(const Eigen::Matrix3d& M);

/// Why fit_ellipse() rejected a contour.
enum class FitRejection {
  kNone,
  kTooFewPoints,
  kNotAnEllipse,
  kTooSmall,
  kTooLarge,
  kTooFlat,
  kResidual,
  kArea
};

struct EllipseFitOptions {
  int min_points = 10;                  ///< fewer points: not fitted
  double min_semi_minor = 1.0;          ///< [px]
  double max_semi_major = 5000;         ///< [px]
  double min_axis_ratio = 0.12;         ///< l_b / l_a; 0.12 ≈ a circle seen 7° above its plane
  double max_residual = 0.25;           ///< RMS Sampson distance of the points allowed … [px]
  double max_relative_residual = 0.02;  ///< … plus this fraction of l_b
  double max_area_error = 0.12;  ///< |polygon area / π l_a l_b − 1| allowed (ordered points only)
};

struct FittedEllipse {
  Eigen::Matrix3d conic;  ///< unit Frobenius norm, positive definite quadratic part
  Ellipse ellipse;
  double rms_residual = 0;  ///< RMS Sampson (first-order geometric) distance [px]
  int points = 0;
};

/// Fits and checks. When `ordered` the points follow the contour, and the area
/// of their polygon must match the ellipse's (a non-elliptic shape can have a
/// small algebraic residual, never a matching area). `why`, when given, says
/// what rejected the points.
std::optional<FittedEllipse> fit_ellipse(std::span<const Eigen::Vector2d> points,
                                         const EllipseFitOptions& options, bool ordered = true,
                                         FitRejection* why = nullptr);

/// For an outline that is mostly an ellipse and partly something else (a
/// disc merged with a shadow's bar, a skid across its edge): the ellipse that
/// most points fit, by sampling (RANSAC). Consensus sets are drawn as sixes
/// of points, each fitted directly; a point is in one when within `inlier_px`
/// of its conic (Sampson distance). The largest set is refitted (and checked
/// as fit_ellipse does, its area left out) when it holds at least
/// `least_share` of the points and they go round at least `least_turn` of the
/// ellipse [rad], as a disc partly hidden still shows most of its outline.
/// Deterministic: the draws come from `seed`.
struct RobustFitOptions {
  int samples = 48;
  double inlier_px = 0.6;
  double least_share = 0.55;
  double least_turn = 4.0;  ///< ≈ 230°
};
std::optional<FittedEllipse> fit_ellipse_robust(std::span<const Eigen::Vector2d> points,
                                                const EllipseFitOptions& options,
                                                const RobustFitOptions& robust, uint64_t seed,
                                                std::vector<Eigen::Vector2d>& scratch);

/// RMS Sampson distance |ũᵀCũ| / ‖∇(ũᵀCũ)‖ of the points to conic C [px].
double rms_sampson_distance(std::span<const Eigen::Vector2d> points, const Eigen::Matrix3d& C);

}  // namespace landing::vision
