// A corpus that must give no false detection: no pad, random circles, partial
// pads, the helicopter's shadow over the pad. Where part of the real pad is
// still there, a detection must be right (the pose within 5 % / 3°).

#include "synthetic_image.hpp"

#include <vision/pad_detector.hpp>

#include <gtest/gtest.h>

#include <numbers>
#include <random>

namespace {

using namespace landing::vision;
using synth::default_pad;

constexpr double kDeg = std::numbers::pi / 180;

struct Tally {
  int frames = 0, found = 0, wrong = 0;
};

void run(Tally& t, const landing::CameraModel& cam, const PadPose& truth,
         const synth::Scene& scene) {
  PadDetector det(cam, default_pad());
  const cv::Mat img = synth::render(cam, default_pad(), truth, scene);
  // Two frames: the second at the threshold the first one learnt.
  for (int i = 0; i < 2; ++i) {
    const auto r = det.detect(synth::view(img));
    ++t.frames;
    if (!r.found) continue;
    ++t.found;
    const double pos =
        (r.pose.pose.camera_position() - truth.camera_position()).norm() / truth.t.norm();
    if (!scene.draw_pad || pos > 0.05 ||
        synth::rotation_error(r.pose.pose.R(), truth.R()) > 3 * kDeg)
      ++t.wrong;
  }
}

TEST(FalsePositives, NoPadNoDetection) {
  const auto cam = synth::scaled_camera(384, 288);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-3, 3);
  Tally t;
  for (int i = 0; i < 12; ++i) {
    synth::Scene scene;
    scene.draw_pad = false;
    scene.seed = 50 + i;
    // Bright patches (the brightest surface is no pad) and dark blobs.
    for (int k = 0; k < 6; ++k)
      scene.shadows.push_back(
          {{{u(rng), u(rng)}, {u(rng), u(rng)}, {u(rng), u(rng)}}, k % 2 ? 2.1 : 0.3});
    run(t, cam, synth::look_at(4 + i, (30 + 5 * i) * kDeg, i), scene);
  }
  EXPECT_EQ(t.found, 0);
}

TEST(FalsePositives, RandomCirclesNoDetection) {
  const auto cam = synth::scaled_camera(384, 288);
  std::mt19937 rng(2);
  Tally t;
  for (int i = 0; i < 30; ++i) {
    synth::Scene scene;
    scene.draw_pad = false;
    scene.seed = 100 + i;
    const double range = 2 + i % 8;
    std::uniform_real_distribution<double> pos(-0.35 * range, 0.35 * range),
        radius(0.01 * range, 0.05 * range), ratio(0.15, 0.75), level(0, 1);
    for (int k = 0; k < 30; ++k) {
      synth::GroundDisc d;
      d.center = {pos(rng), pos(rng)};
      d.radius = radius(rng);
      d.level = 10 + 40 * level(rng);
      // Holes, many of them at the pad's own ratios.
      const double r = level(rng);
      d.inner_radius = r < 0.3    ? 0
                       : r < 0.55 ? 0.30 * d.radius
                       : r < 0.8  ? 0.55 * d.radius
                                  : ratio(rng) * d.radius;
      d.inner_level = 170 + 40 * level(rng);
      scene.discs.push_back(d);
    }
    // The ground itself as light as a pad's white.
    scene.ground = 200;
    run(t, cam, synth::look_at(range, (35 + 2 * i) * kDeg, 0.3 * i), scene);
  }
  EXPECT_EQ(t.found, 0);
}

TEST(FalsePositives, PartialPadsAreRightOrNotFound) {
  const auto cam = synth::scaled_camera(384, 288);
  Tally t;
  int seed = 200;
  for (double d : {3.0, 7.0, 14.0})
    for (double az : {30.0, 150.0, 270.0})
      for (int variant = 0; variant < 4; ++variant) {
        synth::Scene scene;
        scene.seed = seed++;
        const auto& pad = default_pad();
        switch (variant) {
          case 0:  // one disc of the biggest triplet painted over
            scene.discs.push_back({pad.triplets()[4].discs[1].center, 0.33, scene.white});
            break;
          case 1:  // only the two largest triplets printed
            scene.draw_triplet = {false, false, false, true, true};
            break;
          case 2:  // a disc code painted out: triplet 4's disc 0 made solid
            scene.discs.push_back({pad.triplets()[4].discs[0].center, 0.32, scene.black});
            break;
          case 3:  // half the pad under a white sheet
            scene.shadows.push_back({{{-1.2, -1.2}, {1.2, -1.2}, {1.2, 0.1}, {-1.2, 0.1}}, 0.0});
            scene.discs.push_back({{0, -0.6}, 0.01, scene.white});
            break;
        }
        if (variant == 3) {
          // A white sheet, not a shadow: paint it with the pad's white.
          scene.shadows.clear();
          for (double x = -1.1; x < 1.1; x += 0.1)
            scene.discs.push_back({{x, -0.55}, 0.62, scene.white});
        }
        run(t, cam, synth::look_at(d, 55 * kDeg, az * kDeg), scene);
      }
  EXPECT_EQ(t.wrong, 0) << t.found << " found in " << t.frames;
}

TEST(FalsePositives, TheHelicoptersShadowOverThePadGivesNoWrongPose) {
  const auto cam = synth::scaled_camera(384, 288);
  Tally t;
  int seed = 400;
  for (double d : {1.5, 3.0, 6.0})
    for (double az : {0.0, 120.0, 240.0})
      for (double shift : {-0.6, -0.2, 0.3}) {
        synth::Scene scene;
        scene.seed = seed++;
        // A fuselage-and-rotor shadow: a long blob and a disc of shade.
        scene.shadows.push_back(
            {{{shift - 0.9, -0.2}, {shift + 0.9, -0.1}, {shift + 0.9, 0.25}, {shift - 0.9, 0.2}},
             0.4});
        std::vector<Eigen::Vector2d> rotor;
        for (int i = 0; i < 24; ++i)
          rotor.emplace_back(shift + 0.7 * std::cos(i * std::numbers::pi / 12),
                             0.1 + 0.7 * std::sin(i * std::numbers::pi / 12));
        scene.shadows.push_back({rotor, 0.75});
        run(t, cam, synth::look_at(d, 70 * kDeg, az * kDeg), scene);
      }
  EXPECT_EQ(t.wrong, 0) << t.found << " found in " << t.frames;
  EXPECT_GT(t.found, 0);  // some triplet usually stays clear of the shadow
}

}  // namespace
