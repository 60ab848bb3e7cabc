#include <vision/pose_estimator.hpp>

#include "synthetic_image.hpp"

#include <landing/pad.hpp>

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <numbers>
#include <random>

namespace {

using namespace landing::vision;

const landing::Pad& pad() {
  static const landing::Pad p = [] {
    std::string error;
    auto loaded = landing::Pad::load(landing::Pad::default_path(), error);
    if (!loaded) throw std::runtime_error(error);
    return *loaded;
  }();
  return p;
}

/// Exact observations of triplet k's discs (and, with `inner`, of its inner discs).
std::vector<CircleObservation> exact(const Eigen::Matrix3d& K, const PadPose& pose, int k,
                                     bool inner = false) {
  std::vector<CircleObservation> obs;
  for (const landing::PadDisc& d : pad().triplets()[k].discs) {
    CircleObservation o;
    o.center_p = d.center;
    o.radius = d.radius;
    o.measured = *predict_ellipse(K, pose, d.center, d.radius);
    o.sigma_center = o.sigma_axis = 0.02;
    obs.push_back(o);
    if (inner && d.inner_radius > 0) {
      o.radius = d.inner_radius;
      o.measured = *predict_ellipse(K, pose, d.center, d.inner_radius);
      obs.push_back(o);
    }
  }
  return obs;
}

int largest_fitting_triplet(double distance) {
  return distance < 1.8 ? 2 : distance < 3.5 ? 3 : 4;
}

TEST(PoseEstimator, CoarsePoseAloneIsCloseOverTheEnvelope) {
  const Eigen::Matrix3d K = synth::scaled_camera(384, 288, false).K();
  for (double d : {1.0, 3.0, 8.0, 20.0})
    for (double el : {25.0, 45.0, 70.0, 90.0})
      for (double az : {0.0, 130.0, 250.0}) {
        const PadPose truth =
            synth::look_at(d, el * std::numbers::pi / 180, az * std::numbers::pi / 180, 0.2);
        const auto obs = exact(K, truth, largest_fitting_triplet(d));
        const auto coarse = coarse_pose(K, obs);
        ASSERT_TRUE(coarse);
        EXPECT_LT((coarse->camera_position() - truth.camera_position()).norm() / d, 0.15)
            << d << " " << el;
        EXPECT_LT(synth::rotation_error(coarse->R(), truth.R()), 12 * std::numbers::pi / 180)
            << d << " " << el << " " << az;
      }
}

TEST(PoseEstimator, RefinesExactEllipsesToTheTruthInBothModes) {
  const Eigen::Matrix3d K = synth::scaled_camera(384, 288, false).K();
  for (PoseResiduals mode : {PoseResiduals::kPaper, PoseResiduals::kShape})
    for (double d : {1.0, 3.0, 8.0, 20.0})
      for (double el : {25.0, 50.0, 90.0}) {
        const PadPose truth = synth::look_at(d, el * std::numbers::pi / 180, 1.0, -0.4);
        const auto obs = exact(K, truth, largest_fitting_triplet(d), mode == PoseResiduals::kShape);
        const auto coarse = coarse_pose(K, obs);
        ASSERT_TRUE(coarse);
        PoseOptions o;
        o.residuals = mode;
        std::optional<PoseResult> best;
        for (const PadPose& init : {*coarse, mirrored_tilt(*coarse)}) {
          auto r = refine_pose(K, obs, init, o);
          if (r && (!best || r->cost < best->cost)) best = r;
        }
        ASSERT_TRUE(best);
        EXPECT_LT((best->pose.camera_position() - truth.camera_position()).norm(), 1e-6 * d)
            << d << " " << el;
        EXPECT_LT(synth::rotation_error(best->pose.R(), truth.R()), 1e-6) << d << " " << el;
        EXPECT_LT(best->rms_px, 1e-6);
      }
}

TEST(PoseEstimator, PaperModeIsThreeEllipsesTwelveResiduals) {
  const Eigen::Matrix3d K = synth::scaled_camera(384, 288, false).K();
  const PadPose truth = synth::look_at(6, 0.9, 0.3);
  const auto obs = exact(K, truth, 4);
  ASSERT_EQ(obs.size(), 3u);
  PoseOptions o;
  o.residuals = PoseResiduals::kPaper;
  const auto r = refine_pose(K, obs, *coarse_pose(K, obs), o);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->residuals, 12);
  o.residuals = PoseResiduals::kShape;
  EXPECT_EQ(refine_pose(K, obs, *coarse_pose(K, obs), o)->residuals, 15);
  // Fewer than six residuals determine no pose.
  EXPECT_FALSE(refine_pose(K, std::span(obs).first(1), truth, o));
}

// The covariance is (JᵀJ)⁻¹ of the σ-weighted residuals: with features
// perturbed by exactly σ, the pose errors' normalised squared error (NEES)
// averages the 6 degrees of freedom.
TEST(PoseEstimator, CovarianceMatchesTheScatterOfNoisySolutions) {
  const Eigen::Matrix3d K = synth::scaled_camera(384, 288, false).K();
  std::mt19937 rng(9);
  std::normal_distribution<double> g(0, 1);
  for (double d : {3.0, 10.0}) {
    const PadPose truth = synth::look_at(d, 0.9, 0.5);
    const auto clean = exact(K, truth, 4);
    double nees = 0;
    const int trials = 150;
    for (int i = 0; i < trials; ++i) {
      auto obs = clean;
      for (auto& o : obs) {
        o.sigma_center = 0.03;
        o.sigma_axis = 0.05;
        o.measured.center += o.sigma_center * Eigen::Vector2d(g(rng), g(rng));
        o.measured.a += o.sigma_axis * g(rng);
        o.measured.b += o.sigma_axis * g(rng);
      }
      PoseOptions po;
      po.residuals = PoseResiduals::kPaper;
      const auto r = refine_pose(K, obs, truth, po);
      ASSERT_TRUE(r);
      Eigen::Matrix<double, 6, 1> e;
      e << r->pose.rvec - truth.rvec, r->pose.t - truth.t;
      nees += e.dot(r->covariance.ldlt().solve(e)) / trials;
    }
    EXPECT_GT(nees, 4.5) << d;
    EXPECT_LT(nees, 7.8) << d;
  }
}

TEST(PoseEstimator, HuberLossResistsOneBadEllipse) {
  const Eigen::Matrix3d K = synth::scaled_camera(384, 288, false).K();
  const PadPose truth = synth::look_at(4, 1.0, 2.0);
  auto obs = exact(K, truth, 4, true);
  auto more = exact(K, truth, 3, true);
  obs.insert(obs.end(), more.begin(), more.end());
  obs[1].measured.center += Eigen::Vector2d(3, -2);  // an outlier of 100 σ
  PoseOptions plain, robust;
  robust.huber = 3;
  const auto a = refine_pose(K, obs, truth, plain);
  const auto b = refine_pose(K, obs, truth, robust);
  ASSERT_TRUE(a && b);
  const double ea = (a->pose.camera_position() - truth.camera_position()).norm();
  const double eb = (b->pose.camera_position() - truth.camera_position()).norm();
  EXPECT_LT(eb, 0.3 * ea);
}

}  // namespace
