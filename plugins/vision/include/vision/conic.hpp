#pragma once
/// Conics and ellipses in the image plane.
///
/// A conic is a symmetric 3×3 matrix C with ũᵀ C ũ = 0 for the points ũ = (u, v, 1)
/// on it, defined up to scale. An ellipse is (centre u_e, semi-major axis l_a,
/// semi-minor axis l_b, angle θ_e of the major axis from +u). A homography H
/// (ũ' ∝ H ũ) maps the conic C to C' = H⁻ᵀ C H⁻¹ (the paper's equation 2).
///
/// The feature functions are templates so that Ceres can differentiate them.

#include <Eigen/Core>

#include <cmath>
#include <numbers>
#include <optional>

namespace landing::vision {

struct Ellipse {
  Eigen::Vector2d center{0, 0};  ///< [px]
  double a = 0;                  ///< semi-major axis [px]
  double b = 0;                  ///< semi-minor axis [px], 0 < b ≤ a
  double angle = 0;              ///< of the major axis from +u towards +v [rad], in (−π/2, π/2]

  /// S = R(θ) diag(a, b) R(θ)ᵀ: the symmetric square root of the ellipse's
  /// second-moment shape; x = c + S q maps the unit circle onto the ellipse.
  Eigen::Matrix2d shape() const;
  double area() const { return std::numbers::pi * a * b; }
};

/// The ellipse of a conic, or nothing when C is not a real, non-degenerate ellipse.
std::optional<Ellipse> ellipse_from_conic(const Eigen::Matrix3d& C);
/// The conic of an ellipse, normalised so that C(2,2) = cᵀMc − 1 with M of eigenvalues 1/a², 1/b².
Eigen::Matrix3d conic_from_ellipse(const Ellipse& e);
/// The circle of centre c and radius r in a plane: (x − c)ᵀ(x − c) − r² = 0.
Eigen::Matrix3d circle_conic(const Eigen::Vector2d& c, double r);
/// C' = H⁻ᵀ C H⁻¹: the image of conic C under ũ' ∝ H ũ; scaled to unit Frobenius norm.
Eigen::Matrix3d map_conic(const Eigen::Matrix3d& C, const Eigen::Matrix3d& H);

/// What the pose estimator compares: the centre, the semi-axes and the shape
/// matrix S (see Ellipse::shape) of a conic.
template <class T>
struct ConicFeatures {
  T u, v;           ///< centre [px]
  T la, lb;         ///< semi-axes [px]
  T s11, s12, s22;  ///< S [px]
};

/// The features of the ellipse C (row-major 3×3, symmetric, any scale).
/// `eps` (px²) smooths √ at perfect circles, where l_a and l_b are not
/// differentiable. Returns false when C is not an ellipse.
///
/// With M the upper-left 2×2 block and m = (C13, C23): centre c = −M⁻¹ m,
/// k = −(C33 + mᵀc), Σ = k M⁻¹ (eigenvalues l_a², l_b²), S = Σ^½ =
/// (Σ + √det Σ · I) / √(tr Σ + 2 √det Σ).
/// With `axes` false, l_a and l_b are left unset (a shape-only caller saves
/// their square roots).
template <class T>
bool conic_features(const T* C, ConicFeatures<T>& f, double eps = 1e-12, bool axes = true) {
  using std::sqrt;
  const T A = C[0], B = C[1], Cc = C[4], D = C[2], E = C[5], F = C[8];
  const T det = A * Cc - B * B;
  if (!(det > T(0))) return false;
  f.u = (B * E - Cc * D) / det;
  f.v = (B * D - A * E) / det;
  const T k = -(F + D * f.u + E * f.v);
  // Σ = k M⁻¹ = k / det [[C, −B], [−B, A]]
  const T q = k / det;
  const T S11 = q * Cc, S12 = -q * B, S22 = q * A;
  const T tr = S11 + S22;
  const T dt = S11 * S22 - S12 * S12;
  if (!(tr > T(0)) || !(dt > T(0))) return false;
  if (axes) {
    const T disc = sqrt((S11 - S22) * (S11 - S22) + T(4) * S12 * S12 + T(eps));
    f.la = sqrt((tr + disc) / T(2));
    const T lb2 = (tr - disc) / T(2);
    f.lb = lb2 > T(0) ? sqrt(lb2) : T(0);
  }
  const T sd = sqrt(dt);
  const T n = sqrt(tr + T(2) * sd);
  f.s11 = (S11 + sd) / n;
  f.s12 = S12 / n;
  f.s22 = (S22 + sd) / n;
  return true;
}

/// adj(H) = det(H) H⁻¹ of a homography H (both row-major 3×3): what
/// project_circle_adjugate() needs of H, the same for every circle.
template <class T>
void adjugate(const T* H, T* J) {
  J[0] = H[4] * H[8] - H[5] * H[7];
  J[1] = H[2] * H[7] - H[1] * H[8];
  J[2] = H[1] * H[5] - H[2] * H[4];
  J[3] = H[5] * H[6] - H[3] * H[8];
  J[4] = H[0] * H[8] - H[2] * H[6];
  J[5] = H[2] * H[3] - H[0] * H[5];
  J[6] = H[3] * H[7] - H[4] * H[6];
  J[7] = H[1] * H[6] - H[0] * H[7];
  J[8] = H[0] * H[4] - H[1] * H[3];
}

/// project_circle() given J = adj(H) (adjugate()).
template <class T>
void project_circle_adjugate(const T* J, double x0, double y0, double r, T* C) {
  // C_p = [[1, 0, −x0], [0, 1, −y0], [−x0, −y0, x0² + y0² − r²]]; P = C_p J.
  const double c22 = x0 * x0 + y0 * y0 - r * r;
  T P[9];
  for (int j = 0; j < 3; ++j) {
    P[0 + j] = J[0 + j] - x0 * J[6 + j];
    P[3 + j] = J[3 + j] - y0 * J[6 + j];
    P[6 + j] = -x0 * J[0 + j] - y0 * J[3 + j] + c22 * J[6 + j];
  }
  // C = Jᵀ P
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) {
      T s = J[0 + i] * P[0 + j] + J[3 + i] * P[3 + j] + J[6 + i] * P[6 + j];
      C[3 * i + j] = s;
      C[3 * j + i] = s;
    }
}

/// The image conic of the circle (centre (x0, y0), radius r) of the plane z = 0
/// under the homography H (row-major 3×3), as adj(H)ᵀ C_p adj(H) (∝ H⁻ᵀ C_p H⁻¹).
template <class T>
void project_circle(const T* H, double x0, double y0, double r, T* C) {
  T J[9];
  adjugate(H, J);
  project_circle_adjugate(J, x0, y0, r, C);
}

}  // namespace landing::vision
