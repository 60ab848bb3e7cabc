#include <vision/conic.hpp>
#include <vision/ellipse_fit.hpp>
#include <vision/pose_estimator.hpp>

#include "synthetic_image.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <numbers>

namespace {

using namespace landing::vision;

constexpr double kTight = 1e-9;

TEST(Conic, EllipseAndConicRoundTrip) {
  for (double angle : {-1.2, -0.3, 0.0, 0.4, 1.5}) {
    Ellipse e{{120.5, -33.25}, 40, 12.5, angle};
    const auto back = ellipse_from_conic(conic_from_ellipse(e) * -3.7);  // any scale, any sign
    ASSERT_TRUE(back);
    EXPECT_NEAR((back->center - e.center).norm(), 0, kTight);
    EXPECT_NEAR(back->a, e.a, kTight);
    EXPECT_NEAR(back->b, e.b, kTight);
    EXPECT_NEAR(std::remainder(back->angle - e.angle, std::numbers::pi), 0, 1e-9);
    // S maps the unit circle onto the ellipse: its eigenvalues are the semi-axes.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(e.shape());
    EXPECT_NEAR(es.eigenvalues()[0], e.b, kTight);
    EXPECT_NEAR(es.eigenvalues()[1], e.a, kTight);
  }
  EXPECT_FALSE(
      ellipse_from_conic(Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix()));  // hyperbola
  EXPECT_FALSE(
      ellipse_from_conic(Eigen::Vector3d(1, 1, 1).asDiagonal().toDenseMatrix()));  // imaginary
}

TEST(Conic, ProjectedConicHoldsEveryProjectedPointOfTheCircle) {
  const Eigen::Matrix3d K = synth::scaled_camera(640, 480, false).K();
  for (double elevation : {0.45, 0.8, 1.2, std::numbers::pi / 2}) {
    const PadPose pose = synth::look_at(2.5, elevation, 0.7, 0.3, Eigen::Vector3d(0.2, -0.1, 0));
    const Eigen::Matrix3d H = plane_homography(K, pose);
    const Eigen::Vector2d c(0.4, 0.25);
    const double r = 0.16;
    const Eigen::Matrix3d C = map_conic(circle_conic(c, r), H);
    std::vector<Eigen::Vector2d> pts;
    for (int i = 0; i < 36; ++i) {
      const double a = i * std::numbers::pi / 18;
      const Eigen::Vector3d u =
          H * Eigen::Vector3d(c.x() + r * std::cos(a), c.y() + r * std::sin(a), 1);
      pts.push_back(u.hnormalized());
    }
    EXPECT_LT(rms_sampson_distance(pts, C), 1e-9);
    // The templated projection used by the solver agrees with H⁻ᵀ C H⁻¹.
    double h[9], Ct[9];
    for (int i = 0; i < 9; ++i) h[i] = H(i / 3, i % 3);
    project_circle(h, c.x(), c.y(), r, Ct);
    Eigen::Matrix3d Cm;
    for (int i = 0; i < 9; ++i) Cm(i / 3, i % 3) = Ct[i];
    Cm /= Cm.norm();
    if (Cm(0, 0) < 0) Cm = -Cm;
    EXPECT_LT((Cm - C).norm(), 1e-9);
    // Features: centre and axes as ellipse_from_conic gives them.
    ConicFeatures<double> f;
    ASSERT_TRUE(conic_features(Ct, f, 0.0));
    const auto e = ellipse_from_conic(C);
    ASSERT_TRUE(e);
    EXPECT_NEAR(f.u, e->center.x(), 1e-7);
    EXPECT_NEAR(f.la, e->a, 1e-7);
    EXPECT_NEAR(f.lb, e->b, 1e-7);
    const Eigen::Matrix2d S = e->shape();
    EXPECT_NEAR(f.s11, S(0, 0), 1e-7);
    EXPECT_NEAR(f.s12, S(0, 1), 1e-7);
    EXPECT_NEAR(f.s22, S(1, 1), 1e-7);
  }
}

TEST(Conic, EllipseCentreIsNotTheProjectedCircleCentre) {
  // NOTES.md: f ≈ 412 px, the 32 cm disc, 2 m, 60° elevation, 20° off axis: 6.7 px.
  const Eigen::Matrix3d K = landing::CameraModel::pinhole(384, 288, 412, 412, 191.5, 143.5).K();
  const double off = 20 * std::numbers::pi / 180;
  // Look 20° beside the disc: the target is displaced along the ground.
  const PadPose pose = synth::look_at(2.0, 60 * std::numbers::pi / 180, 0, 0,
                                      Eigen::Vector3d(0, 2.0 * std::tan(off), 0));
  const Eigen::Matrix3d H = plane_homography(K, pose);
  const auto e = ellipse_from_conic(map_conic(circle_conic({0, 0}, 0.32), H));
  ASSERT_TRUE(e);
  const Eigen::Vector2d projected = (H * Eigen::Vector3d(0, 0, 1)).hnormalized();
  const double bias = (e->center - projected).norm();
  EXPECT_GT(bias, 4.0);
  EXPECT_LT(bias, 10.0);
  // Far away the bias vanishes: 0.05 px at 20 m.
  const PadPose far = synth::look_at(20.0, 60 * std::numbers::pi / 180, 0);
  const Eigen::Matrix3d Hf = plane_homography(K, far);
  const auto ef = ellipse_from_conic(map_conic(circle_conic({0, 0}, 0.32), Hf));
  EXPECT_LT((ef->center - (Hf * Eigen::Vector3d(0, 0, 1)).hnormalized()).norm(), 0.1);
  // A fit to the projected boundary finds the conic's centre, not the projected one.
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < 200; ++i) {
    const double a = i * std::numbers::pi / 100;
    pts.push_back((H * Eigen::Vector3d(0.32 * std::cos(a), 0.32 * std::sin(a), 1)).hnormalized());
  }
  const auto fit = fit_ellipse(pts, EllipseFitOptions{});
  ASSERT_TRUE(fit);
  EXPECT_LT((fit->ellipse.center - e->center).norm(), 1e-6);
}

}  // namespace
