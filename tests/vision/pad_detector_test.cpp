// The whole pipeline on synthetic frames against ground truth.

#include "pose_grid.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <numbers>

namespace {

using namespace landing::vision;
using synth::default_pad;

constexpr double kDeg = std::numbers::pi / 180;

std::vector<synth::Viewpoint> envelope() {
  // 1–20 m, 25–90° elevation, azimuths all round (a subset of the bench tool's grid).
  return synth::grid({1, 2, 3.5, 6, 10, 15, 20}, {25 * kDeg, 45 * kDeg, 70 * kDeg, 90 * kDeg},
                     {15 * kDeg, 105 * kDeg, 200 * kDeg, 290 * kDeg});
}

void expect_targets(const synth::Summary& s) {
  EXPECT_EQ(s.in_view, s.cases);
  EXPECT_GE(s.detection_rate(), 0.95);
  EXPECT_EQ(s.wrong, 0);
  EXPECT_LE(s.median_position, 0.005);
  EXPECT_LE(s.p95_position, 0.02);
  EXPECT_LE(s.median_attitude, 0.5 * kDeg);
}

TEST(PadDetector, MeetsTheAccuracyTargetsOverTheEnvelopeInFullMode) {
  DetectorOptions o;
  const auto s =
      synth::evaluate(synth::scaled_camera(384, 288), default_pad(), envelope(), o, synth::Scene{});
  expect_targets(s);
  RecordProperty("median_position_percent", std::to_string(100 * s.median_position));
}

TEST(PadDetector, MeetsTheAccuracyTargetsOverTheEnvelopeInPaperMode) {
  DetectorOptions o;
  o.mode = DetectorMode::kPaper;
  const auto s =
      synth::evaluate(synth::scaled_camera(384, 288), default_pad(), envelope(), o, synth::Scene{});
  expect_targets(s);
}

TEST(PadDetector, FullModeUsesMoreConicsAndPaperModeThree) {
  const auto cam = synth::scaled_camera(384, 288);
  const cv::Mat img =
      synth::render(cam, default_pad(), synth::look_at(5, 60 * kDeg, 0.3), synth::Scene{});
  DetectorOptions paper;
  paper.mode = DetectorMode::kPaper;
  PadDetector a(cam, default_pad(), paper), b(cam, default_pad());
  const auto ra = a.detect(synth::view(img));
  const auto rb = b.detect(synth::view(img));
  ASSERT_TRUE(ra.found && rb.found);
  EXPECT_EQ(ra.ellipses_used, 3);
  EXPECT_EQ(ra.pose.residuals, 12);
  EXPECT_GT(rb.ellipses_used, 10);
  // The full pose is the more certain one.
  EXPECT_LT(rb.pose.covariance.trace(), ra.pose.covariance.trace());
}

TEST(PadDetector, ThresholdComesFromTheBrightestSurfaceThenFromThePattern) {
  const auto cam = synth::scaled_camera(384, 288);
  for (double gain : {1.0, 0.45}) {
    synth::Scene scene;
    scene.white = 210 * gain;
    scene.black = 20 * gain;
    scene.ground = 95 * gain;
    const cv::Mat img = synth::render(cam, default_pad(), synth::look_at(7, 50 * kDeg, 1.2), scene);
    PadDetector det(cam, default_pad());
    const auto first = det.detect(synth::view(img));
    ASSERT_TRUE(first.found) << gain;
    // Before: 0.56 of the brightest large surface (the pad's white).
    EXPECT_NEAR(first.background, scene.white, 3) << gain;
    EXPECT_NEAR(first.black, scene.black, 3) << gain;
    // After: midway between the pattern's levels, kept for the next frame.
    const auto second = det.detect(synth::view(img));
    ASSERT_TRUE(second.found);
    EXPECT_NEAR(second.threshold, 0.5 * (scene.white + scene.black), 3) << gain;
    EXPECT_NEAR((first.pose.pose.t - second.pose.pose.t).norm(), 0, 1e-3 * 7);
  }
}

TEST(PadDetector, ReportsThePadCentreInPixelsAndAConsistentCovariance) {
  const auto cam = synth::scaled_camera(640, 480);
  const PadPose truth = synth::look_at(8, 40 * kDeg, 2.0, 0, Eigen::Vector3d(0.5, -0.3, 0));
  const cv::Mat img = synth::render(cam, default_pad(), truth, synth::Scene{});
  PadDetector det(cam, default_pad());
  const auto r = det.detect(synth::view(img));
  ASSERT_TRUE(r.found);
  EXPECT_LT((r.center_px - *cam.project(truth.t)).norm(), 0.2);
  // The error is plausible for the covariance (a loose 4σ check per axis).
  const Eigen::Vector3d dt = r.pose.pose.t - truth.t;
  for (int i = 0; i < 3; ++i)
    EXPECT_LT(std::abs(dt[i]), 4 * std::sqrt(r.pose.covariance(3 + i, 3 + i)) + 1e-3);
  EXPECT_GT(r.pose.covariance.determinant(), 0);
}

TEST(PadDetector, WorksAtEveryBenchmarkResolution) {
  for (auto [w, h] : {std::pair{640, 480}, {1280, 720}, {1920, 1080}}) {
    const auto cam = synth::scaled_camera(w, h);
    const auto s =
        synth::evaluate(cam, default_pad(), synth::grid({2, 8, 20}, {35 * kDeg, 80 * kDeg}, {0.5}),
                        DetectorOptions{}, synth::Scene{});
    EXPECT_EQ(s.found_in_view, s.in_view) << w;
    EXPECT_EQ(s.wrong, 0) << w;
    EXPECT_LE(s.median_position, 0.003) << w;
  }
}

TEST(PadDetector, SearchesAroundTheLastPadFirstAndTheWholeFrameWhenItMoved) {
  const auto cam = synth::scaled_camera(384, 288);
  // Far enough that the window leaves out most of the frame.
  const PadPose here = synth::look_at(14, 50 * kDeg, 0.7);
  const cv::Mat img = synth::render(cam, default_pad(), here, synth::Scene{});
  PadDetector det(cam, default_pad());
  const auto first = det.detect(synth::view(img));
  ASSERT_TRUE(first.found);
  EXPECT_FALSE(first.windowed);  // nothing to go by yet
  const auto second = det.detect(synth::view(img));
  ASSERT_TRUE(second.found);
  EXPECT_TRUE(second.windowed);
  {  // reset() forgets the window with the levels
    PadDetector fresh(cam, default_pad());
    fresh.detect(synth::view(img));
    fresh.reset();
    EXPECT_FALSE(fresh.detect(synth::view(img)).windowed);
  }
  EXPECT_LT(second.contours, first.contours + 1);
  // The same pose as from the whole frame (same threshold: a third frame).
  PadDetector whole(cam, default_pad(), [] {
    DetectorOptions o;
    o.window_margin = 0;
    return o;
  }());
  whole.detect(synth::view(img));
  const auto reference = whole.detect(synth::view(img));
  ASSERT_TRUE(reference.found);
  EXPECT_FALSE(reference.windowed);
  EXPECT_LT((second.pose.pose.t - reference.pose.pose.t).norm(), 1e-9);

  // The pad elsewhere in the next frame: not in the window, found in the frame.
  const PadPose there =
      synth::look_at(14, 50 * kDeg, 0.7, 0, Eigen::Vector3d(3.0, 1.5, 0));
  const cv::Mat moved = synth::render(cam, default_pad(), there, synth::Scene{});
  const auto third = det.detect(synth::view(moved));
  ASSERT_TRUE(third.found);
  EXPECT_FALSE(third.windowed);
  EXPECT_LT((third.pose.pose.t - there.t).norm(), 0.01 * 14);

  // The pad half out of the window: what the window holds is a part of it,
  // never taken for the whole (the pose from the whole frame, or the window's
  // only when the pad lies inside it).
  int windowed = 0;
  for (double shift : {0.4, 0.6, 0.8, 1.0, 1.2, 1.4}) {
    for (const Eigen::Vector3d& towards : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, -1, 0)}) {
      PadDetector tracker(cam, default_pad());
      ASSERT_TRUE(tracker.detect(synth::view(img)).found);
      const PadPose shifted = synth::look_at(14, 50 * kDeg, 0.7, 0, shift * towards);
      const auto r =
          tracker.detect(synth::view(synth::render(cam, default_pad(), shifted, synth::Scene{})));
      ASSERT_TRUE(r.found) << shift;
      windowed += r.windowed;
      EXPECT_LT((r.pose.pose.t - shifted.t).norm(), 0.01 * 14) << shift;
      EXPECT_LT(synth::rotation_error(r.pose.pose.R(), shifted.R()), 2 * kDeg) << shift;
    }
  }
  EXPECT_GT(windowed, 0);  // the small shifts stay in the window
  EXPECT_LT(windowed, 12);  // the large ones do not
}

TEST(PadDetector, FitsLongContoursOnAtMostMaxFitPoints) {
  const auto cam = synth::scaled_camera(384, 288);
  const PadPose truth = synth::look_at(1.5, 70 * kDeg, 0.4);
  const cv::Mat img = synth::render(cam, default_pad(), truth, synth::Scene{});
  std::optional<DetectionResult> results[2];
  int most_points[2] = {0, 0};
  for (int i = 0; i < 2; ++i) {
    DetectorOptions o;
    o.max_fit_points = i == 0 ? 0 : 64;
    PadDetector det(cam, default_pad(), o);
    results[i] = det.detect(synth::view(img));
    ASSERT_TRUE(results[i]->found) << i;
    for (const auto& e : det.ellipses()) most_points[i] = std::max(most_points[i], e.fit.points);
  }
  EXPECT_GT(most_points[0], 200);  // close up, some contours are long
  EXPECT_LE(most_points[1], 64);
  // Still within a fraction of a millimetre.
  for (const auto& r : results) EXPECT_LT((r->pose.pose.t - truth.t).norm(), 1e-3);
}

}  // namespace
