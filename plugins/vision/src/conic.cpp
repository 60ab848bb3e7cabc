#include <vision/conic.hpp>

#include <Eigen/Dense>

#include <numbers>

namespace landing::vision {

Eigen::Matrix2d Ellipse::shape() const {
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  return R * Eigen::Vector2d(a, b).asDiagonal() * R.transpose();
}

std::optional<Ellipse> ellipse_from_conic(const Eigen::Matrix3d& C_in) {
  if (!C_in.allFinite()) return std::nullopt;
  // Scale so that the quadratic part is positive definite (ellipses only).
  Eigen::Matrix3d C = C_in / C_in.norm();
  if (C(0, 0) + C(1, 1) < 0) C = -C;
  Eigen::Matrix<double, 9, 1> flat;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) flat[3 * i + j] = C(i, j);
  ConicFeatures<double> f;
  if (!conic_features(flat.data(), f, 0.0)) return std::nullopt;
  if (!(f.lb > 0) || !std::isfinite(f.la)) return std::nullopt;
  Ellipse e;
  e.center = {f.u, f.v};
  e.a = f.la;
  e.b = f.lb;
  // Major axis: eigenvector of Σ ∝ M⁻¹ with the larger eigenvalue, i.e. of M with the smaller.
  const double A = C(0, 0), B = C(0, 1), Cc = C(1, 1);
  e.angle = 0.5 * std::atan2(-2 * B, Cc - A);
  if (e.angle <= -std::numbers::pi / 2) e.angle += std::numbers::pi;
  if (e.angle > std::numbers::pi / 2) e.angle -= std::numbers::pi;
  return e;
}

Eigen::Matrix3d conic_from_ellipse(const Ellipse& e) {
  const double c = std::cos(e.angle), s = std::sin(e.angle);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  const Eigen::Matrix2d M =
      R * Eigen::Vector2d(1 / (e.a * e.a), 1 / (e.b * e.b)).asDiagonal() * R.transpose();
  const Eigen::Vector2d m = -M * e.center;
  Eigen::Matrix3d C;
  C.topLeftCorner<2, 2>() = M;
  C.topRightCorner<2, 1>() = m;
  C.bottomLeftCorner<1, 2>() = m.transpose();
  C(2, 2) = e.center.dot(M * e.center) - 1;
  return C;
}

Eigen::Matrix3d circle_conic(const Eigen::Vector2d& c, double r) {
  Eigen::Matrix3d C;
  C << 1, 0, -c.x(), 0, 1, -c.y(), -c.x(), -c.y(), c.squaredNorm() - r * r;
  return C;
}

Eigen::Matrix3d map_conic(const Eigen::Matrix3d& C, const Eigen::Matrix3d& H) {
  const Eigen::Matrix3d Hi = H.inverse();
  Eigen::Matrix3d out = Hi.transpose() * C * Hi;
  out = 0.5 * (out + out.transpose());
  return out / out.norm();
}

}  // namespace landing::vision
