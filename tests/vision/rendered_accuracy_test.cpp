// The accuracy targets (issue 4, item 9) on frames rendered by the simulated
// camera (drivers/sim_camera): area-sampled edges, grass, shot and read noise,
// the renderer and the detector sharing the calibration (no distortion error).
// Median camera-position error ≤ 0.5 % of the range and 95th percentile ≤ 2 %
// over 1–20 m and elevations 25–90°, median attitude error ≤ 0.5°, detection
// ≥ 95 % where a whole triplet is in view, no wrong pose, and no pad claimed
// in frames of the ground alone.

#include <envelope/envelope.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <string>

namespace {

using namespace landing::envelope;

constexpr double kDeg = std::numbers::pi / 180;
constexpr double kMedianPosition = 0.005, kP95Position = 0.02;  // of the range
constexpr double kMedianAttitude = 0.5 * kDeg;
constexpr double kDetection = 0.95;

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 1e9 : v[static_cast<size_t>(q * (v.size() - 1) + 0.5)];
}

landing::CameraModel camera(const std::string& file) {
  std::string error;
  auto c = landing::CameraModel::load(ALIGHT_SOURCE_DIR "/cameras/" + file, error);
  EXPECT_TRUE(c) << error;
  return *c;
}

landing::Pad pad() {
  std::string error;
  auto p = landing::Pad::load(ALIGHT_SOURCE_DIR "/pads/witas5.xml", error);
  EXPECT_TRUE(p) << error;
  return *p;
}

class RenderedAccuracy : public testing::TestWithParam<const char*> {};

TEST_P(RenderedAccuracy, MeetsTheTargetsOverTheEnvelope) {
  const landing::CameraModel cam = camera(GetParam());
  RenderedEvaluator evaluator(cam, pad());
  const Grid grid{{1, 2, 3, 5, 7, 10, 14, 20}, {25, 35, 45, 65, 90}, {7, 67, 127, 187, 247, 307}};
  std::vector<double> position, attitude;
  int in_view = 0, detected = 0, wrong = 0;
  uint64_t seed = 100;
  for (const GridPoint& p : grid.points()) {
    const PositionResult r = evaluator.evaluate(p, 3, seed += 3);
    position.insert(position.end(), r.position_errors.begin(), r.position_errors.end());
    attitude.insert(attitude.end(), r.attitude_errors.begin(), r.attitude_errors.end());
    if (r.triplet_in_view) in_view += r.n, detected += r.detected;
    wrong += r.wrong;
  }
  ASSERT_GT(in_view, 0);
  EXPECT_GE(static_cast<double>(detected) / in_view, kDetection) << detected << " of " << in_view;
  EXPECT_EQ(wrong, 0);
  EXPECT_LE(quantile(position, 0.5), kMedianPosition);
  EXPECT_LE(quantile(position, 0.95), kP95Position);
  EXPECT_LE(quantile(attitude, 0.5), kMedianAttitude);
  RecordProperty("median_position_percent", std::to_string(100 * quantile(position, 0.5)));
  RecordProperty("p95_position_percent", std::to_string(100 * quantile(position, 0.95)));
}

TEST_P(RenderedAccuracy, ClaimsNoPadInFramesOfTheGroundAlone) {
  const landing::CameraModel cam = camera(GetParam());
  int claimed = 0, frames = 0;
  for (auto ground : {sim_camera::Ground::kGrass, sim_camera::Ground::kSnow,
                      sim_camera::Ground::kConcrete}) {
    sim_camera::Scene scene;
    scene.ground = ground;
    RenderedEvaluator evaluator(cam, pad(), scene);
    for (const GridPoint& p : Grid{{2, 5, 10, 20}, {25, 60, 90}, {7, 97, 187, 277}}.points())
      claimed += evaluator.detects_without_pad(p, ++frames);
  }
  EXPECT_EQ(claimed, 0) << "of " << frames << " frames";
}

INSTANTIATE_TEST_SUITE_P(Cameras, RenderedAccuracy,
                         testing::Values("pinhole_384x288.yaml", "default_384x288.yaml"),
                         [](const auto& info) {
                           return std::string(info.param).find("pinhole") == 0 ? "Pinhole"
                                                                               : "DefaultLens";
                         });

}  // namespace
