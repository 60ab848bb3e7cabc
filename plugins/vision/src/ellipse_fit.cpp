#include <vision/ellipse_fit.hpp>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

namespace landing::vision {

// Halíř and Flusser's M is C₁⁻¹ times a positive definite matrix: its
// eigenvalues are real, the cubic's roots in Viète's trigonometric form.
std::optional<Eigen::Vector3d> elliptic_eigenvector(const Eigen::Matrix3d& M) {
  const auto best_of = [](const auto& candidates) -> std::optional<Eigen::Vector3d> {
    std::optional<Eigen::Vector3d> best;
    double best_cond = 0;
    for (const Eigen::Vector3d& v : candidates) {
      const double cond = 4 * v[0] * v[2] - v[1] * v[1];
      if (cond > best_cond) {
        best_cond = cond;
        best = v;
      }
    }
    return best;
  };
  // det(λI − M) = λ³ − a λ² + b λ − c; λ = t + a/3 gives t³ + p t + q = 0.
  const double a = M.trace();
  const double b = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0) + M(0, 0) * M(2, 2) -
                   M(0, 2) * M(2, 0) + M(1, 1) * M(2, 2) - M(1, 2) * M(2, 1);
  const double c = M.determinant();
  const double p = b - a * a / 3, q = -2 * a * a * a / 27 + a * b / 3 - c;
  const double scale = M.cwiseAbs().maxCoeff();
  if (p < -1e-6 * scale * scale) {
    const double r = std::sqrt(-p / 3);
    const double phi = std::acos(std::clamp(q / (-2 * r * r * r), -1.0, 1.0)) / 3;
    std::array<Eigen::Vector3d, 3> vectors;
    bool ok = true;
    for (int k = 0; k < 3 && ok; ++k) {
      const double lambda = a / 3 + 2 * r * std::cos(phi - 2 * std::numbers::pi * k / 3);
      const Eigen::Matrix3d A = M - lambda * Eigen::Matrix3d::Identity();
      const Eigen::Vector3d c0 = A.row(0).cross(A.row(1)), c1 = A.row(0).cross(A.row(2)),
                            c2 = A.row(1).cross(A.row(2));
      const double n0 = c0.squaredNorm(), n1 = c1.squaredNorm(), n2 = c2.squaredNorm();
      const Eigen::Vector3d& v = n0 >= n1 && n0 >= n2 ? c0 : (n1 >= n2 ? c1 : c2);
      const double n = std::max({n0, n1, n2});
      // A rank-2 M − λI has a cross product of the order of its entries'
      // square; far less means a repeated root (or λ off): QR instead.
      const double m = A.cwiseAbs().maxCoeff();
      ok = n > 1e-12 * (m * m) * (m * m);
      vectors[k] = v / std::sqrt(n);
      // And it is an eigenpair (not so where roundoff, or points that leave
      // the matrix short of definite, gave a complex pair).
      ok = ok && (M * vectors[k] - lambda * vectors[k]).norm() <= 1e-6 * scale;
    }
    if (ok) return best_of(vectors);
  }
  const Eigen::EigenSolver<Eigen::Matrix3d> es(M);
  if (es.info() != Eigen::Success) return std::nullopt;
  std::vector<Eigen::Vector3d> real;
  for (int k = 0; k < 3; ++k)
    if (std::abs(es.eigenvalues()[k].imag()) <= 1e-9 * (1 + std::abs(es.eigenvalues()[k].real())))
      real.push_back(es.eigenvectors().col(k).real());
  return best_of(real);
}

std::optional<Eigen::Matrix3d> fit_conic(std::span<const Eigen::Vector2d> points) {
  const size_t n = points.size();
  if (n < 5) return std::nullopt;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(n);
  double sq = 0;
  for (const auto& p : points) sq += (p - mean).squaredNorm();
  if (!(sq > 0)) return std::nullopt;
  const double s = std::sqrt(2.0 * static_cast<double>(n) / sq);

  // Scatter matrices from the monomials of the normalised points.
  double m[5][5] = {};  // m[i][j] = Σ xⁱ yʲ, i + j ≤ 4
  for (const auto& p : points) {
    const double x = s * (p.x() - mean.x()), y = s * (p.y() - mean.y());
    const double x2 = x * x, y2 = y * y, xy = x * y;
    m[0][0] += 1;
    m[1][0] += x;
    m[0][1] += y;
    m[2][0] += x2;
    m[1][1] += xy;
    m[0][2] += y2;
    m[3][0] += x2 * x;
    m[2][1] += x2 * y;
    m[1][2] += x * y2;
    m[0][3] += y2 * y;
    m[4][0] += x2 * x2;
    m[3][1] += x2 * xy;
    m[2][2] += x2 * y2;
    m[1][3] += xy * y2;
    m[0][4] += y2 * y2;
  }
  // Exponents of D₁ = [x² xy y²] and D₂ = [x y 1].
  static constexpr int e1[3][2] = {{2, 0}, {1, 1}, {0, 2}};
  static constexpr int e2[3][2] = {{1, 0}, {0, 1}, {0, 0}};
  Eigen::Matrix3d S1, S2, S3;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      S1(i, j) = m[e1[i][0] + e1[j][0]][e1[i][1] + e1[j][1]];
      S2(i, j) = m[e1[i][0] + e2[j][0]][e1[i][1] + e2[j][1]];
      S3(i, j) = m[e2[i][0] + e2[j][0]][e2[i][1] + e2[j][1]];
    }
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(S3);
  if (!lu.isInvertible()) return std::nullopt;
  const Eigen::Matrix3d T = -lu.solve(S2.transpose());
  const Eigen::Matrix3d M = S1 + S2 * T;
  Eigen::Matrix3d Mc;  // C₁⁻¹ M with C₁ = [[0, 0, 2], [0, −1, 0], [2, 0, 0]]
  Mc.row(0) = M.row(2) / 2;
  Mc.row(1) = -M.row(1);
  Mc.row(2) = M.row(0) / 2;
  std::optional<Eigen::Vector3d> found = elliptic_eigenvector(Mc);
  if (!found) return std::nullopt;
  const Eigen::Vector3d a1 = *found;
  const Eigen::Vector3d a2 = T * a1;
  Eigen::Matrix3d Cn;
  Cn << a1[0], a1[1] / 2, a2[0] / 2, a1[1] / 2, a1[2], a2[1] / 2, a2[0] / 2, a2[1] / 2, a2[2];
  // Back to pixels: x̃ₙ = N x̃, C = Nᵀ Cₙ N.
  Eigen::Matrix3d N;
  N << s, 0, -s * mean.x(), 0, s, -s * mean.y(), 0, 0, 1;
  Eigen::Matrix3d C = N.transpose() * Cn * N;
  C /= C.norm();
  if (C(0, 0) + C(1, 1) < 0) C = -C;
  if (!C.allFinite() || C(0, 0) * C(1, 1) - C(0, 1) * C(0, 1) <= 0) return std::nullopt;
  return C;
}

double rms_sampson_distance(std::span<const Eigen::Vector2d> points, const Eigen::Matrix3d& C) {
  if (points.empty()) return 0;
  double sum = 0;
  for (const auto& p : points) {
    const Eigen::Vector3d x(p.x(), p.y(), 1);
    const Eigen::Vector3d g = C * x;
    const double q = x.dot(g);
    const double grad2 = 4 * (g[0] * g[0] + g[1] * g[1]);
    sum += grad2 > 0 ? q * q / grad2 : 0;
  }
  return std::sqrt(sum / static_cast<double>(points.size()));
}

std::optional<FittedEllipse> fit_ellipse(std::span<const Eigen::Vector2d> points,
                                         const EllipseFitOptions& o, bool ordered,
                                         FitRejection* why) {
  auto reject = [why](FitRejection r) -> std::optional<FittedEllipse> {
    if (why) *why = r;
    return std::nullopt;
  };
  if (why) *why = FitRejection::kNone;
  if (static_cast<int>(points.size()) < std::max(o.min_points, 5))
    return reject(FitRejection::kTooFewPoints);
  const auto C = fit_conic(points);
  if (!C) return reject(FitRejection::kNotAnEllipse);
  const auto e = ellipse_from_conic(*C);
  if (!e) return reject(FitRejection::kNotAnEllipse);
  if (e->b < o.min_semi_minor) return reject(FitRejection::kTooSmall);
  if (e->a > o.max_semi_major) return reject(FitRejection::kTooLarge);
  if (e->b < o.min_axis_ratio * e->a) return reject(FitRejection::kTooFlat);
  const double rms = rms_sampson_distance(points, *C);
  if (!(rms <= o.max_residual + o.max_relative_residual * e->b))
    return reject(FitRejection::kResidual);
  if (ordered) {
    double twice = 0;
    for (size_t i = 0, j = points.size() - 1; i < points.size(); j = i++)
      twice += points[j].x() * points[i].y() - points[i].x() * points[j].y();
    const double ratio = 0.5 * std::abs(twice) / e->area();
    if (!(std::abs(ratio - 1) <= o.max_area_error)) return reject(FitRejection::kArea);
  }
  FittedEllipse f;
  f.conic = *C;
  f.ellipse = *e;
  f.rms_residual = rms;
  f.points = static_cast<int>(points.size());
  return f;
}

namespace {

double sampson_distance(const Eigen::Vector2d& p, const Eigen::Matrix3d& C) {
  const Eigen::Vector3d x(p.x(), p.y(), 1);
  const Eigen::Vector3d g = C * x;
  const double grad = 2 * std::hypot(g[0], g[1]);
  return grad > 0 ? std::abs(x.dot(g)) / grad : INFINITY;
}

}  // namespace

std::optional<FittedEllipse> fit_ellipse_robust(std::span<const Eigen::Vector2d> points,
                                                const EllipseFitOptions& o,
                                                const RobustFitOptions& robust, uint64_t seed,
                                                std::vector<Eigen::Vector2d>& inliers) {
  const size_t n = points.size();
  if (static_cast<int>(n) < std::max(2 * o.min_points, 12)) return std::nullopt;
  uint64_t state = seed * 0x9e3779b97f4a7c15ull + 1;
  const auto draw = [&](size_t below) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<size_t>((state >> 33) % below);
  };
  std::optional<Eigen::Matrix3d> best;
  size_t best_count = 0;
  std::array<Eigen::Vector2d, 6> six;
  for (int s = 0; s < robust.samples; ++s) {
    // Six points spread along the outline: one from each sixth, at random.
    for (size_t k = 0; k < 6; ++k) six[k] = points[(k * n) / 6 + draw(std::max<size_t>(n / 6, 1))];
    const auto C = fit_conic(six);
    if (!C) continue;
    size_t count = 0;
    for (const Eigen::Vector2d& p : points) count += sampson_distance(p, *C) <= robust.inlier_px;
    if (count > best_count) {
      best_count = count;
      best = C;
    }
  }
  if (!best || best_count < robust.least_share * n) return std::nullopt;
  inliers.clear();
  for (const Eigen::Vector2d& p : points)
    if (sampson_distance(p, *best) <= robust.inlier_px) inliers.push_back(p);
  auto fit = fit_ellipse(inliers, o, false);
  if (!fit) return std::nullopt;
  // How far round the ellipse the inliers go: the largest gap in their
  // angles about its centre, in its own frame, taken from a full turn.
  const Ellipse& e = fit->ellipse;
  const double c = std::cos(e.angle), s = std::sin(e.angle);
  std::vector<double> angles;
  angles.reserve(inliers.size());
  for (const Eigen::Vector2d& p : inliers) {
    const Eigen::Vector2d d = p - e.center;
    angles.push_back(std::atan2((-s * d.x() + c * d.y()) / e.b, (c * d.x() + s * d.y()) / e.a));
  }
  std::sort(angles.begin(), angles.end());
  double gap = angles.front() + 2 * std::numbers::pi - angles.back();
  for (size_t i = 1; i < angles.size(); ++i) gap = std::max(gap, angles[i] - angles[i - 1]);
  if (2 * std::numbers::pi - gap < robust.least_turn) return std::nullopt;
  return fit;
}

}  // namespace landing::vision
