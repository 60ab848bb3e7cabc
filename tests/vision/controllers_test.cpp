// The exposure and PTU control algorithms alone.

#include <exposure/exposure_controller.hpp>
#include <ptu/ptu_controller.hpp>

#include <landing/frames.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

/// The PTU tests' camera: 384 × 288, 45° across, no distortion.
landing::CameraModel test_camera() {
  return landing::CameraModel::pinhole(384, 288, 463.5, 463.5, 191.5, 143.5);
}

/// A camera that sees the pad's white at 200 × E / 4 ms, clipped at 255.
double seen(const exposure::ExposureSettings& s, double light) {
  return std::min(255.0, 200 * light * s.exposure() / 0.004);
}

TEST(ExposureController, ConvergesFromDarkAndFromSaturated) {
  exposure::ExposureController c;
  for (double light : {0.05, 0.3, 3.0, 40.0}) {
    exposure::ExposureSettings s{0.004, 1};
    int frames = 0;
    while (frames < 20 && !(seen(s, light) >= 165 && seen(s, light) <= 215)) {
      s = c.update(seen(s, light), s);
      ++frames;
    }
    EXPECT_LT(frames, 8) << light;
    EXPECT_GE(seen(s, light), 165) << light;
    EXPECT_LE(seen(s, light), 215) << light;
    // And then it holds still.
    const auto held = c.update(seen(s, light), s);
    EXPECT_EQ(held.shutter_s, s.shutter_s);
    EXPECT_EQ(held.gain, s.gain);
  }
}

TEST(ExposureController, SaturatedReadingsHalveTheExposure) {
  exposure::ExposureController c;
  const exposure::ExposureSettings s{0.004, 2};
  EXPECT_NEAR(c.update(255, s).exposure(), 0.5 * s.exposure(), 1e-12);
  // Nothing measured: no change.
  EXPECT_EQ(c.update(std::nan(""), s).exposure(), s.exposure());
  EXPECT_EQ(c.update(0, s).exposure(), s.exposure());
}

TEST(ExposureController, UsesShutterFirstThenGain) {
  exposure::ExposureController c;
  const auto& o = c.options();
  auto s = c.split(0.5 * o.max_shutter_s);
  EXPECT_NEAR(s.shutter_s, 0.5 * o.max_shutter_s, 1e-15);
  EXPECT_EQ(s.gain, 1);
  s = c.split(3 * o.max_shutter_s);
  EXPECT_EQ(s.shutter_s, o.max_shutter_s);
  EXPECT_NEAR(s.gain, 3, 1e-12);
  s = c.split(1e9);
  EXPECT_EQ(s.gain, o.max_gain);
  EXPECT_FALSE(o.validate());
  exposure::ExposureOptions bad;
  bad.low = 200;
  EXPECT_TRUE(bad.validate());
}

TEST(PtuController, CentringAnglesPutTheOpticalAxisOnThePixel) {
  const auto cam = landing::CameraModel::pinhole(384, 288, 463.5, 463.5, 191.5, 143.5,
                                                 {-0.08, 0.015, 0.0005, -0.0003, 0});
  ptu::PtuController c(cam);
  const ptu::PanTilt at{0.3, 0.7};
  const Eigen::Vector3d target_b(4.0, 3.5, 6.0);  // a point in the body frame
  const Eigen::Vector3d in_cam = landing::R_b_c(at.pan, at.tilt).transpose() * target_b;
  const auto px = cam.project(in_cam);
  ASSERT_TRUE(px);
  const ptu::PanTilt want = c.centring(*px, at);
  const Eigen::Vector3d axis = landing::R_b_c(want.pan, want.tilt) * Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::acos(std::clamp(axis.dot(target_b.normalized()), -1.0, 1.0)), 1e-7);
  // The image centre needs no move.
  const ptu::PanTilt same = c.centring({191.5, 143.5}, at);
  EXPECT_NEAR(same.pan, at.pan, 1e-12);
  EXPECT_NEAR(same.tilt, at.tilt, 1e-12);
}

TEST(PtuController, MovesPartWayWithinItsLimits) {
  const landing::CameraModel cam = test_camera();
  ptu::PtuOptions o;
  o.gain = 0.5;
  ptu::PtuController c(cam, o);
  const ptu::PanTilt at{0.0, 0.5};
  const ptu::PanTilt want = c.centring({291.5, 143.5}, at);
  const ptu::PanTilt cmd = c.found(0.0, {291.5, 143.5}, at);
  EXPECT_NEAR(cmd.pan, 0.5 * want.pan, 1e-12);
  EXPECT_GT(cmd.pan, 0);  // the pad right of centre: pan right
  // Beyond the tilt limit: clipped.
  const ptu::PanTilt low = c.found(0.0, {191.5, 0}, {0.0, o.min_tilt});
  EXPECT_EQ(low.tilt, o.min_tilt);
}

TEST(PtuController, HoldsThenSearchesWhenThePadIsLost) {
  const landing::CameraModel cam = test_camera();
  ptu::PtuOptions o;
  o.hold_s = 1.0;
  ptu::PtuController c(cam, o);
  const ptu::PanTilt cmd = c.found(10.0, {200, 150}, {0.2, 0.8});
  const ptu::PanTilt held = c.lost(10.5, {0.1, 0.1});
  EXPECT_EQ(held.pan, cmd.pan);
  EXPECT_EQ(held.tilt, cmd.tilt);
  EXPECT_FALSE(c.searching());
  double min_pan = 1e9, max_pan = -1e9;
  int at_last = 0, at_search = 0;
  for (double t = 11.1; t < 30; t += 0.1) {
    const ptu::PanTilt s = c.lost(t, held);
    // Half sweeps at the tilt the pad was last seen at and at the search tilt.
    if (s.tilt == cmd.tilt) ++at_last;
    else if (s.tilt == o.search_tilt) ++at_search;
    else ADD_FAILURE() << "tilt " << s.tilt;
    if (t < 11.1 + 0.5 * std::numbers::pi * o.search_amplitude / o.search_rate) {
      EXPECT_EQ(s.tilt, cmd.tilt);
    }
    min_pan = std::min(min_pan, s.pan);
    max_pan = std::max(max_pan, s.pan);
  }
  EXPECT_GT(at_last, 40);
  EXPECT_GT(at_search, 40);
  EXPECT_TRUE(c.searching());
  EXPECT_NEAR(max_pan - min_pan, 2 * o.search_amplitude, 0.05);
  // Found again: tracking resumes.
  c.found(31.0, {191.5, 143.5}, {0.0, 0.5});
  EXPECT_FALSE(c.searching());
}

TEST(PtuController, NearTheNadirThePanHoldsAndTheTiltFollows) {
  const landing::CameraModel cam = test_camera();
  ptu::PtuOptions o;
  o.gain = 1.0;
  ptu::PtuController c(cam, o);
  // Looking straight down, the pad a little "behind": without the nadir zone,
  // centring it would swing the pan by 180°.
  const ptu::PanTilt at{0.5, std::numbers::pi / 2};
  const ptu::PanTilt want = c.centring({191.5, 190.0}, at);
  EXPECT_GT(std::abs(std::remainder(want.pan - at.pan, 2 * std::numbers::pi)), 1.0);
  const ptu::PanTilt cmd = c.found(1.0, {191.5, 190.0}, at);
  EXPECT_NEAR(cmd.pan, at.pan, 1e-9);
  EXPECT_LE(cmd.tilt, o.max_tilt);
  // The pad ahead, near the nadir: the tilt alone brings it to the centre.
  const ptu::PanTilt ahead = c.found(2.0, {191.5, 100.0}, {0.5, 80 * std::numbers::pi / 180});
  EXPECT_NEAR(ahead.pan, 0.5, 1e-9);
  EXPECT_NEAR(ahead.tilt, c.centring({191.5, 100.0}, {0.5, 80 * std::numbers::pi / 180}).tilt,
              1e-6);
  // Far from the nadir, pan and tilt as before.
  const ptu::PanTilt far = c.found(3.0, {300, 100}, {0.5, 0.5});
  const ptu::PanTilt far_want = c.centring({300, 100}, {0.5, 0.5});
  EXPECT_NEAR(far.pan, far_want.pan, 1e-9);
  EXPECT_NEAR(far.tilt, far_want.tilt, 1e-9);
}

TEST(PtuController, HoldsItsFirstPointingBeforeThePadIsSeen) {
  const landing::CameraModel cam = test_camera();
  ptu::PtuOptions o;
  o.hold_s = 1.0;
  ptu::PtuController c(cam, o);
  // The first frames, before the first detection arrives: stay put.
  for (double t = 0; t <= 1.0; t += 0.05) {
    const ptu::PanTilt held = c.lost(t, {0.3, 0.4});
    EXPECT_EQ(held.pan, 0.3);
    EXPECT_EQ(held.tilt, 0.4);
    EXPECT_FALSE(c.searching());
  }
  // Still nothing: search, first at the tilt it points at.
  EXPECT_EQ(c.lost(1.1, {0.3, 0.4}).tilt, 0.4);
  EXPECT_TRUE(c.searching());
}

}  // namespace
