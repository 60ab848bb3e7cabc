// Area-sampled edges: no aliasing. A moving edge's intensity changes linearly
// with its sub-pixel position; a disc smaller than a pixel keeps its area.

#include "test_scenes.hpp"

#include <sim_camera/pad_renderer.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

using sim_camera::CameraPose;
using sim_camera::PadRenderer;
using sim_camera::Scene;

/// Looking straight down from `height` over pad point (x, y), image up = pad +y.
CameraPose down_at(double x, double y, double height) {
  return CameraPose::from_rvec_tvec({std::numbers::pi, 0, 0}, {-x, y, height});
}

TEST(Antialiasing, MovingEdgeChangesIntensityLinearlyWithSubPixelPosition) {
  // The left edge of the 32 cm disc 4.1, 1 m below a pinhole camera: 1 px =
  // 2.16 mm, the edge nearly straight (radius 148 px).
  const landing::CameraModel camera = camtest::pinhole_camera();
  const landing::Pad pad = camtest::default_pad();
  const PadRenderer renderer(camera, pad, Scene{});
  const Eigen::Vector2d left = pad.triplets()[4].discs[1].center - Eigen::Vector2d(0.32, 0);
  const double E = renderer.scene().lighting.ground_irradiance();
  const double white = 0.8 * E, black = 0.05 * E;
  const double px_m = 1.0 / camera.fx();  // metres a pixel on the pad
  const int v = 144, u0 = 186,
            u1 = 198;  // a window across the edge, in the row through the disc centre
  std::vector<double> shift_px, dark_px, centre_pixel;
  for (int i = 0; i <= 40; ++i) {
    const double shift = 0.05 * i;  // the camera moves right by `shift` px: the edge moves left
    const std::vector<float> L =
        renderer.render(down_at(left.x() + shift * px_m, left.y() + 0.5 * px_m, 1.0));
    double dark = 0;
    for (int u = u0; u < u1; ++u)
      dark += (white - L[static_cast<size_t>(v) * camera.width() + u]) / (white - black);
    shift_px.push_back(shift);
    dark_px.push_back(dark);
    centre_pixel.push_back((white - L[static_cast<size_t>(v) * camera.width() + 191]) /
                           (white - black));
  }
  // The dark amount in the window grows by exactly the shift.
  for (size_t i = 0; i < shift_px.size(); ++i)
    EXPECT_NEAR(dark_px[i] - dark_px[0], shift_px[i], 0.01) << "shift " << shift_px[i] << " px";
  // One pixel: covered linearly as the edge crosses it (a ramp, not a step).
  int ramp = 0;
  for (size_t i = 1; i < shift_px.size(); ++i) {
    const double step = centre_pixel[i] - centre_pixel[i - 1];
    EXPECT_GE(step, -1e-6);
    EXPECT_LE(step, 0.05 + 0.01);  // never a jump
    if (step > 0.04) ++ramp;
  }
  EXPECT_GE(ramp, 15);  // about 20 of the 40 steps lie on the ramp
}

/// The exact dark area [px²] of pixel (u, v) when the image is the pad seen
/// straight down with `at` on the principal point and `px_m` metres a pixel: the
/// pixel square sampled 200 × 200 times against every disc (and inner disc).
double exact_dark(const landing::Pad& pad, const landing::CameraModel& camera,
                  const Eigen::Vector2d& at, double px_m, int u, int v) {
  constexpr int kSamples = 200;
  int dark = 0;
  for (int i = 0; i < kSamples; ++i)
    for (int j = 0; j < kSamples; ++j) {
      const double pu = u + (i + 0.5) / kSamples - 0.5, pv = v + (j + 0.5) / kSamples - 0.5;
      const Eigen::Vector2d p(at.x() + (pu - camera.cx()) * px_m,
                              at.y() - (pv - camera.cy()) * px_m);
      for (const landing::PadDisc& d : pad.discs()) {
        const double r = (p - d.center).norm();
        if (r < d.radius && r >= d.inner_radius) ++dark;
      }
    }
  return static_cast<double>(dark) / (kSamples * kSamples);
}

TEST(Antialiasing, DiagonalEdgeCoverageIsTheBoxFilteredArea) {
  // The disc edge at 45° in the image: each pixel's coverage is the area of the
  // pixel square inside the disc (quadratic near the corners, not a linear
  // ramp), as brute-force sampling finds it, wherever the edge falls.
  const landing::CameraModel camera = camtest::pinhole_camera();
  const landing::Pad pad = camtest::default_pad();
  const PadRenderer renderer(camera, pad, Scene{});
  const double E = renderer.scene().lighting.ground_irradiance();
  const double white = 0.8 * E, black = 0.05 * E;
  const double px_m = 1.0 / camera.fx();
  // Disc 4.1 (solid, r 0.32): its point at 135° (upper left).
  const landing::PadDisc& disc = pad.triplets()[4].discs[1];
  ASSERT_EQ(disc.inner_radius, 0);
  const Eigen::Vector2d edge =
      disc.center + disc.radius * Eigen::Vector2d(-std::sqrt(0.5), std::sqrt(0.5));
  int partial = 0;
  for (int i = 0; i <= 10; ++i) {
    const double shift = 0.15 * i;  // the camera moves inwards along the edge normal [px]
    const Eigen::Vector2d at =
        edge + shift * px_m * Eigen::Vector2d(std::sqrt(0.5), -std::sqrt(0.5));
    const std::vector<float> L = renderer.render(down_at(at.x(), at.y(), 1.0));
    for (int v = 141; v < 145; ++v)
      for (int u = 189; u < 193; ++u) {
        const double rendered =
            (white - L[static_cast<size_t>(v) * camera.width() + u]) / (white - black);
        EXPECT_NEAR(rendered, exact_dark(pad, camera, at, px_m, u, v), 0.005)
            << "shift " << shift << ", pixel " << u << "," << v;
        partial += rendered > 0.02 && rendered < 0.98;
      }
  }
  EXPECT_GT(partial, 30);  // the edge was in the block
}

TEST(Antialiasing, WholePatternKeepsItsAreaAndCentroidAtTwentyMetres) {
  // From 20 m the discs are 0.46 to 7.4 px in radius: the pattern's dark area
  // stays its projected area at any sub-pixel position, and its centroid
  // follows the motion. (A pad with a wider square, so that the window sees no ground.)
  std::string error;
  const auto pad = landing::Pad::parse(R"(<pad name="wide" size_m="3.2" inner_ratios="0 0.30 0.55">
    <triplet disc_radius_m="0.02" side_m="0.08" rotation_deg="0"  codes="1 0 0"/>
    <triplet disc_radius_m="0.04" side_m="0.16" rotation_deg="60" codes="1 1 0"/>
    <triplet disc_radius_m="0.08" side_m="0.32" rotation_deg="0"  codes="2 1 0"/>
    <triplet disc_radius_m="0.16" side_m="0.64" rotation_deg="60" codes="2 2 0"/>
    <triplet disc_radius_m="0.32" side_m="1.28" rotation_deg="0"  codes="2 0 0"/></pad>)",
                                       "wide.xml", error);
  ASSERT_TRUE(pad) << error;
  const landing::CameraModel camera = camtest::pinhole_camera();
  const PadRenderer renderer(camera, *pad, Scene{});
  const double E = renderer.scene().lighting.ground_irradiance();
  const double white = 0.8 * E, black = 0.05 * E;
  const double height = 20, px_m = height / camera.fx();
  // Exact dark area of the whole pattern [px²] (nadir view: a uniform scale).
  double exact = 0;
  for (const landing::PadDisc& d : pad->discs())
    exact +=
        std::numbers::pi * (d.radius * d.radius - d.inner_radius * d.inner_radius) / (px_m * px_m);
  double first_x = 0;
  for (int i = 0; i <= 10; ++i) {
    const double shift = 0.1 * i;
    const std::vector<float> L = renderer.render(down_at(0.003 + shift * px_m, 0.002, height));
    double dark = 0, moment = 0;
    for (int v = 111; v < 177; ++v)  // ±33 px: inside the 3.2 m square (±37 px)
      for (int u = 159; u < 225; ++u) {
        const double w = (white - L[static_cast<size_t>(v) * camera.width() + u]) / (white - black);
        dark += w;
        moment += w * u;
      }
    EXPECT_NEAR(dark, exact, 0.005 * exact) << "shift " << shift << " px";
    const double x = moment / dark;
    if (i == 0) first_x = x;
    EXPECT_NEAR(x - first_x, -shift, 0.01)
        << "shift " << shift << " px";  // the camera moves right: the image left
  }
}

TEST(Antialiasing, DiscsSmallerThanAPixelGiveEachPixelItsExactShare) {
  // One triplet of 2 cm discs on a 1 m square, 20 m below: discs of 0.46 px
  // radius (inner discs of 0.14 and 0.26 px), less than two pixels apart. Each
  // pixel gets the area of it that the discs cover, wherever the pixel grid
  // falls, and the total dark area stays the discs' area. (Their coverage-
  // weighted centroid is not linear in the shift: that is pixel locking, a
  // property of area sampling itself.)
  std::string error;
  const auto pad = landing::Pad::parse(R"(<pad name="tiny" size_m="1.0" inner_ratios="0 0.30 0.55">
    <triplet disc_radius_m="0.02" side_m="0.08" rotation_deg="0" codes="0 1 2"/></pad>)",
                                       "tiny.xml", error);
  ASSERT_TRUE(pad) << error;
  const landing::CameraModel camera = camtest::pinhole_camera();
  const PadRenderer renderer(camera, *pad, Scene{});
  const double E = renderer.scene().lighting.ground_irradiance();
  const double white = 0.8 * E, black = 0.05 * E;
  const double height = 20, px_m = height / camera.fx();
  double exact = 0;
  for (const landing::PadDisc& d : pad->discs())
    exact +=
        std::numbers::pi * (d.radius * d.radius - d.inner_radius * d.inner_radius) / (px_m * px_m);
  ASSERT_LT(0.02 / px_m, 0.5);
  for (int i = 0; i <= 6; ++i) {
    const Eigen::Vector2d at(0.17 * i * px_m, 0.11 * i * px_m);
    const std::vector<float> L = renderer.render(down_at(at.x(), at.y(), height));
    double dark = 0, worst = 0;
    for (int v = 140; v < 148; ++v)  // the 1 m square is ±11.6 px about the centre
      for (int u = 188; u < 196; ++u) {
        const double w = (white - L[static_cast<size_t>(v) * camera.width() + u]) / (white - black);
        dark += w;
        worst = std::max(worst, std::abs(w - exact_dark(*pad, camera, at, px_m, u, v)));
      }
    EXPECT_NEAR(dark, exact, 0.01 * exact) << "shift " << i;
    EXPECT_LT(worst, 0.001) << "shift " << i;  // the reference's own sampling error: ~2e-4
  }
}

TEST(Antialiasing, DiscsFarBelowAPixelKeepTheirArea) {
  // From 60 m the 2 cm discs are 0.15 px in radius. The dark area stays the
  // discs' area and each pixel gets the share of it that falls in the pixel.
  std::string error;
  const auto pad = landing::Pad::parse(R"(<pad name="tiny" size_m="2.0" inner_ratios="0 0.30 0.55">
    <triplet disc_radius_m="0.02" side_m="0.08" rotation_deg="0" codes="0 1 2"/></pad>)",
                                       "tiny.xml", error);
  ASSERT_TRUE(pad) << error;
  const landing::CameraModel camera = camtest::pinhole_camera();
  const PadRenderer renderer(camera, *pad, Scene{});
  const double E = renderer.scene().lighting.ground_irradiance();
  const double white = 0.8 * E, black = 0.05 * E;
  const double height = 60, px_m = height / camera.fx();
  ASSERT_LT(0.02 / px_m, 0.25);
  double exact = 0;
  for (const landing::PadDisc& d : pad->discs())
    exact +=
        std::numbers::pi * (d.radius * d.radius - d.inner_radius * d.inner_radius) / (px_m * px_m);
  for (int i = 0; i <= 6; ++i) {
    const Eigen::Vector2d at(0.13 * i * px_m, 0.07 * i * px_m);
    const std::vector<float> L = renderer.render(down_at(at.x(), at.y(), height));
    double dark = 0, worst = 0;
    for (int v = 140; v < 148; ++v)  // the 2 m square is ±7.7 px about the centre
      for (int u = 188; u < 196; ++u) {
        const double w = (white - L[static_cast<size_t>(v) * camera.width() + u]) / (white - black);
        dark += w;
        worst = std::max(worst, std::abs(w - exact_dark(*pad, camera, at, px_m, u, v)));
      }
    EXPECT_NEAR(dark, exact, 0.01 * exact) << i;
    EXPECT_LT(worst, 0.001) << i;  // a sixtieth of one disc's area
  }
}

}  // namespace
