// The vision library on rendered frames where the synthetic ones fall short.
//
// The helicopter's own shadow across the pattern, low over the pad with a high
// sun: the case of the paper's footnote 1. The shadow darkens the pad's white
// below the pattern's threshold, so that black discs and shadow merge; the
// detector's shadow pass must still find the pad, and find it right.

#include <sim_camera/camera_pose.hpp>
#include <sim_camera/exposure_model.hpp>
#include <sim_camera/helicopter_shadow.hpp>
#include <sim_camera/pad_renderer.hpp>
#include <vision/pad_detector.hpp>

#include <landing/camera_model.hpp>
#include <landing/frames.hpp>
#include <landing/pad.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

namespace {

using namespace sim_camera;
constexpr double kDeg = std::numbers::pi / 180;

struct Shot {
  CameraPose camera;
  std::optional<ShadowCaster> shadow;
};

/// The vehicle over the pad (NED position, yaw), its camera on the pan/tilt
/// unit pointed at the pad centre, the sun at (azimuth, elevation).
Shot shot(const Eigen::Vector3d& p_n, double yaw, const Scene& scene) {
  const Eigen::Quaterniond q_n_b = landing::q_from_euler({0.8 * kDeg, -3.5 * kDeg, yaw});
  const Eigen::Vector3d mount_b(0.3, 0.0, 0.5);
  const Eigen::Vector3d d_b = q_n_b.conjugate() * (-(p_n + q_n_b * mount_b));
  const double pan = std::atan2(d_b.y(), d_b.x());
  const double tilt = std::atan2(d_b.z(), std::hypot(d_b.x(), d_b.y()));
  const Eigen::Matrix3d R_p_n = landing::R_n_p().transpose();
  Shot s{camera_pose_from_vehicle(p_n, q_n_b, pan, tilt, mount_b), std::nullopt};
  s.shadow.emplace(Silhouette::helicopter(), R_p_n * q_n_b.toRotationMatrix(), R_p_n * p_n,
                   scene.lighting.to_sun_p());
  return s;
}

std::vector<uint8_t> frame(const PadRenderer& renderer, const Shot& s, bool shadow,
                           uint64_t seed) {
  std::vector<float> radiance(static_cast<size_t>(renderer.width()) * renderer.height());
  renderer.render(std::span<const CameraPose>(&s.camera, 1), shadow ? &*s.shadow : nullptr,
                  radiance);
  const SensorModel sensor;
  // The shutter that puts the lit white at 185 grey levels, as the exposure
  // control does.
  const double lit = renderer.scene().white_reflectance * renderer.scene().lighting.ground_irradiance();
  std::vector<uint8_t> pixels(radiance.size());
  expose(radiance, sensor, Exposure{sensor.shutter_for(185, lit), 1}, seed, pixels);
  return pixels;
}

landing::vision::GreyView view(const std::vector<uint8_t>& p, const landing::CameraModel& c) {
  return {p.data(), c.width(), c.height(), c.width()};
}

TEST(Shadow, TheSkidsShadowAcrossTheCentreStillGivesTheRightPose) {
  std::string error;
  const auto camera = landing::CameraModel::load(landing::CameraModel::default_path(), error);
  const auto pad = landing::Pad::load(landing::Pad::default_path(), error);
  ASSERT_TRUE(camera && pad) << error;
  Scene scene;
  scene.lighting.sun_azimuth = 133.8 * kDeg;
  scene.lighting.sun_elevation = 69 * kDeg;
  const PadRenderer renderer(*camera, *pad, scene);

  int shadowed = 0, found = 0, found_without_pass = 0;
  double worst_cm = 0;
  // Descending through the last metre above h_D2 (skids 1.3 … 0.8 m above the
  // ground), sun from the side: the sun-side skid's shadow sweeps the centre.
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d p_n(0.01 * i, -0.04, -2.0 + 0.1 * i);
    const Shot s = shot(p_n, -113 * kDeg, scene);
    landing::vision::PadDetector with(*camera, *pad), without(*camera, *pad, [] {
      landing::vision::DetectorOptions o;
      o.shadow_threshold = 0;
      return o;
    }());
    // The frame before the shadow came (the levels in full light), then the shadow.
    const auto lit = frame(renderer, s, false, 2 * i);
    ASSERT_TRUE(with.detect(view(lit, *camera)).found) << i;
    ASSERT_TRUE(without.detect(view(lit, *camera)).found) << i;
    const auto dark = frame(renderer, s, true, 2 * i + 1);
    const auto r = with.detect(view(dark, *camera));
    found_without_pass += without.detect(view(dark, *camera)).found;
    shadowed += r.shadow_pass;
    if (!r.found) continue;
    ++found;
    const Eigen::Vector3d truth = s.camera.center_p();
    const Eigen::Vector3d measured = -r.pose.pose.R().transpose() * r.pose.pose.t;
    worst_cm = std::max(worst_cm, 100 * (measured - truth).norm());
  }
  // Without the shadow pass half of these frames are lost (measured: 3 of 6
  // found); with it all are (6 of 6), within 2 cm (measured: 0.06 cm).
  EXPECT_LE(found_without_pass, 3);
  EXPECT_GE(shadowed, 3);
  EXPECT_GE(found, 5);
  EXPECT_LT(worst_cm, 2.0);
}

}  // namespace

namespace {

TEST(Search, TheSkyBrighterThanThePadDoesNotHideIt) {
  // 5 m from the pad, 15° above it: the top of the frame is sky, brighter than
  // the pad's white, and the brightest surface's threshold is too high for the
  // discs' edges. Edge points at each contour's own mid-level find the pad
  // without the search's lower thresholds (before they did: 0 of 6), and
  // with them.
  std::string error;
  const auto camera = landing::CameraModel::load(landing::CameraModel::default_path(), error);
  const auto pad = landing::Pad::load(landing::Pad::default_path(), error);
  ASSERT_TRUE(camera && pad) << error;
  const PadRenderer renderer(*camera, *pad, Scene{});
  for (const bool lower_thresholds : {true, false}) {
    SCOPED_TRACE(lower_thresholds ? "with the lower thresholds" : "without them");
    int found = 0, frames = 0;
    for (double azimuth : {0.0, 1.0, 2.0, 3.0, 4.0, 5.0}) {
      const double el = 15 * kDeg;
      const Eigen::Vector3d c(5 * std::cos(el) * std::cos(azimuth),
                              5 * std::cos(el) * std::sin(azimuth), 5 * std::sin(el));
      const Shot s{CameraPose::looking_at(c, Eigen::Vector3d::Zero()), std::nullopt};
      const auto pixels = frame(renderer, s, false, 100 + frames);
      landing::vision::DetectorOptions o;
      if (!lower_thresholds) o.search_threshold_factors.clear();
      landing::vision::PadDetector detector(*camera, *pad, o);
      const auto r = detector.detect(view(pixels, *camera));
      ++frames;
      if (!r.found) continue;
      ++found;
      const Eigen::Vector3d measured = -r.pose.pose.R().transpose() * r.pose.pose.t;
      EXPECT_LT((measured - c).norm(), 0.05) << azimuth;
    }
    // Measured: 6 of 6 either way.
    EXPECT_GE(found, 5);
  }
}

}  // namespace
