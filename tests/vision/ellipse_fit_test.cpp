#include <vision/ellipse_fit.hpp>

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <numbers>
#include <random>

namespace {

using namespace landing::vision;

std::vector<Eigen::Vector2d> ellipse_points(const Ellipse& e, int n, double noise,
                                            std::mt19937& rng, double arc = 2 * std::numbers::pi) {
  std::normal_distribution<double> g(0, noise);
  std::vector<Eigen::Vector2d> pts;
  const double c = std::cos(e.angle), s = std::sin(e.angle);
  for (int i = 0; i < n; ++i) {
    const double t = arc * i / n;
    const Eigen::Vector2d local(e.a * std::cos(t), e.b * std::sin(t));
    // Noise along the normal.
    Eigen::Vector2d normal(e.b * std::cos(t), e.a * std::sin(t));
    normal.normalize();
    const Eigen::Vector2d q = local + g(rng) * normal;
    pts.emplace_back(e.center.x() + c * q.x() - s * q.y(), e.center.y() + s * q.x() + c * q.y());
  }
  return pts;
}

TEST(EllipseFit, RecoversTiltedCirclesUnderNoise) {
  std::mt19937 rng(3);
  const double noise = 0.05;
  for (double ratio : {1.0, 0.98, 0.7, 0.42, 0.2})
    for (double angle : {0.0, 0.5, -1.1})
      for (double a : {6.0, 15.0, 120.0}) {
        const Ellipse truth{{210.3, 155.7}, a, a * ratio, angle};
        const int n = std::max(24, static_cast<int>(6 * a));
        double sum_c = 0, sum_a = 0;
        const int trials = 20;
        for (int k = 0; k < trials; ++k) {
          const auto pts = ellipse_points(truth, n, noise, rng);
          EllipseFitOptions o;
          FitRejection why;
          const auto fit = fit_ellipse(pts, o, true, &why);
          ASSERT_TRUE(fit) << "a " << a << " ratio " << ratio << " why " << static_cast<int>(why);
          sum_c += (fit->ellipse.center - truth.center).squaredNorm();
          sum_a += std::pow(fit->ellipse.a - truth.a, 2) + std::pow(fit->ellipse.b - truth.b, 2);
          EXPECT_NEAR(fit->rms_residual, noise, 0.5 * noise);
        }
        // First order: σ_c ≈ √2 σ/√n per axis, σ_l ≈ √2 σ/√n; allow 2×.
        const double expected = 2 * noise / std::sqrt(n);
        EXPECT_LT(std::sqrt(sum_c / trials / 2), 2 * expected) << "a " << a << " ratio " << ratio;
        EXPECT_LT(std::sqrt(sum_a / trials / 2), 2 * expected) << "a " << a << " ratio " << ratio;
      }
}

TEST(EllipseFit, StaysExactOnNearCirclesFarFromTheOrigin) {
  // The case where unnormalised algebraic fits lose precision.
  std::mt19937 rng(1);
  for (double r : {3.0, 50.0, 900.0}) {
    const Ellipse truth{{1.5e4, -2.2e4}, r, r * (1 - 1e-7), 0.3};
    const auto pts = ellipse_points(truth, 64, 0.0, rng);
    const auto fit = fit_ellipse(pts, EllipseFitOptions{});
    ASSERT_TRUE(fit) << r;
    EXPECT_NEAR((fit->ellipse.center - truth.center).norm(), 0, 1e-6 * r);
    EXPECT_NEAR(fit->ellipse.a, r, 1e-6 * r);
    EXPECT_NEAR(fit->ellipse.b, r, 1e-6 * r);
    const Eigen::Matrix3d& C = fit->conic;
    EXPECT_GT(4 * C(0, 0) * C(1, 1) - 4 * C(0, 1) * C(0, 1), 0);
  }
}

TEST(EllipseFit, RejectsWhatIsNotAnEllipse) {
  std::mt19937 rng(2);
  EllipseFitOptions o;
  FitRejection why;
  // A square outline.
  std::vector<Eigen::Vector2d> square;
  for (int i = 0; i < 40; ++i) square.emplace_back(10 + i * 0.5, 10);
  for (int i = 0; i < 40; ++i) square.emplace_back(30, 10 + i * 0.5);
  for (int i = 0; i < 40; ++i) square.emplace_back(30 - i * 0.5, 30);
  for (int i = 0; i < 40; ++i) square.emplace_back(10, 30 - i * 0.5);
  EXPECT_FALSE(fit_ellipse(square, o, true, &why));
  EXPECT_EQ(why, FitRejection::kResidual);
  // Points on a line.
  std::vector<Eigen::Vector2d> line;
  for (int i = 0; i < 30; ++i) line.emplace_back(i, 2 * i + 1);
  EXPECT_FALSE(fit_ellipse(line, o, false, &why));
  // A hyperbola branch: x² − y² = 25.
  std::vector<Eigen::Vector2d> hyperbola;
  for (int i = -20; i <= 20; ++i) hyperbola.emplace_back(std::sqrt(25.0 + i * i), i);
  EXPECT_FALSE(fit_ellipse(hyperbola, o, false, &why));
  // Too flat, too small, too few points.
  EXPECT_FALSE(fit_ellipse(ellipse_points({{50, 50}, 40, 2, 0.2}, 200, 0.01, rng), o, true, &why));
  EXPECT_EQ(why, FitRejection::kTooFlat);
  EXPECT_FALSE(fit_ellipse(ellipse_points({{50, 50}, 0.8, 0.7, 0.2}, 20, 0.0, rng), o, true, &why));
  EXPECT_EQ(why, FitRejection::kTooSmall);
  EXPECT_FALSE(fit_ellipse(ellipse_points({{50, 50}, 8, 7, 0.2}, 6, 0.0, rng), o, true, &why));
  EXPECT_EQ(why, FitRejection::kTooFewPoints);
  // Two touching circles (a figure eight traced as one contour): area mismatch or residual.
  std::vector<Eigen::Vector2d> eight = ellipse_points({{40, 40}, 10, 10, 0}, 60, 0.0, rng);
  auto second = ellipse_points({{60, 40}, 10, 10, 0}, 60, 0.0, rng);
  std::rotate(second.begin(), second.begin() + 30, second.end());
  eight.insert(eight.begin() + 30, second.begin(), second.end());
  EXPECT_FALSE(fit_ellipse(eight, o, true, &why));
  // A C shape: three quarters of a ring.
  auto arc = ellipse_points({{40, 40}, 20, 20, 0}, 90, 0.0, rng, 1.5 * std::numbers::pi);
  auto inner = ellipse_points({{40, 40}, 14, 14, 0}, 60, 0.0, rng, 1.5 * std::numbers::pi);
  arc.insert(arc.end(), inner.rbegin(), inner.rend());
  EXPECT_FALSE(fit_ellipse(arc, o, true, &why));
}

TEST(EllipseFit, FindsTheEllipticEigenvectorInClosedFormAndWithRepeatedRoots) {
  // M = V diag(λ) V⁻¹ with one elliptic column of V (4 a₀ a₂ − a₁² > 0).
  Eigen::Matrix3d V;
  V.col(0) = Eigen::Vector3d(1, 0.3, 2).normalized();   // elliptic: 8 − 0.09 > 0
  V.col(1) = Eigen::Vector3d(1, 3, -1).normalized();    // not: −4 − 9
  V.col(2) = Eigen::Vector3d(-0.5, 2, 1).normalized();  // not: −2 − 4
  const auto expect_column = [&](const Eigen::Vector3d& lambda) {
    const Eigen::Matrix3d M = V * lambda.asDiagonal() * V.inverse();
    const auto a = elliptic_eigenvector(M);
    ASSERT_TRUE(a) << lambda.transpose();
    EXPECT_NEAR(std::abs(a->dot(V.col(0))), 1.0, 1e-9) << lambda.transpose();
  };
  expect_column({2.5, -1.0, -3.0});    // distinct roots: closed form
  expect_column({0.01, -1.0, -1.0});   // a double root: QR iteration
  expect_column({0.5, -2.0, -2.0 + 1e-9});  // nearly so
  // A complex pair −1.5 ± 0.1i beside the real root 3 (the cubic's closed form
  // then offers a near-double real root that is none): the real one's vector.
  {
    Eigen::Matrix3d B;
    B << 3, 0, 0, 0, -1.5, -0.1, 0, 0.1, -1.5;
    const auto a = elliptic_eigenvector(V * B * V.inverse());
    ASSERT_TRUE(a);
    EXPECT_NEAR(std::abs(a->dot(V.col(0))), 1.0, 1e-9);
  }
  // No elliptic eigenvector at all.
  Eigen::Matrix3d W = V;
  W.col(0) = Eigen::Vector3d(1, 3, 0.5).normalized();  // 2 − 9 < 0
  EXPECT_FALSE(elliptic_eigenvector(W * Eigen::Vector3d(1, 2, 3).asDiagonal() * W.inverse()));
}

}  // namespace
