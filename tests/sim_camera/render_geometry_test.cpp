// The renderer's geometry: discs land where the calibrated camera projects
// them, with the true perspective centroid of their area, through the lens
// distortion.

#include "test_scenes.hpp"

#include <sim_camera/pad_renderer.hpp>

#include <opencv2/calib3d.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace {

using sim_camera::CameraPose;
using sim_camera::PadRenderer;
using sim_camera::Scene;

constexpr double kCentroidTolerancePx = 0.2;
constexpr double kMinRadiusPx = 5.0;

struct CentroidStats {
  int discs = 0;             // discs measured
  double worst_error = 0;    // rendered vs exact area centroid [px]
  double largest_shift = 0;  // exact area centroid vs projected centre [px]
  int shift_cases = 0;       // discs whose shift exceeds twice the tolerance
};

/// Measures every disc over kMinRadiusPx in the frame: the intensity-weighted
/// dark-area centroid of its pixels against the exact centroid of its projected
/// area (a ring when it has a white inner disc).
CentroidStats check_centroids(const landing::CameraModel& camera, const CameraPose& pose,
                              const std::string& what) {
  const landing::Pad pad = camtest::default_pad();
  const Scene scene;
  const PadRenderer renderer(camera, pad, scene);
  const std::vector<float> L = renderer.render(pose);
  const double E = scene.lighting.ground_irradiance();
  const double white = scene.white_reflectance * E, black = scene.black_reflectance * E;
  const std::vector<landing::PadDisc> discs = pad.discs();
  CentroidStats stats;
  for (const landing::PadDisc& d : discs) {
    const auto outer = camtest::projected_disc(camera, pose, d.center, d.radius);
    if (!outer || std::sqrt(outer->area / std::numbers::pi) <= kMinRadiusPx) continue;
    if ((outer->lo.array() < 3).any() || outer->hi.x() > camera.width() - 4 ||
        outer->hi.y() > camera.height() - 4)
      continue;  // not wholly in the frame
    // Exact: the dark area is the disc minus its inner disc.
    double area = outer->area;
    Eigen::Vector2d moment = outer->area * outer->centroid;
    if (d.inner_radius > 0) {
      const auto inner = camtest::projected_disc(camera, pose, d.center, d.inner_radius);
      if (!inner) throw std::logic_error("inner disc behind the camera");
      area -= inner->area;
      moment -= inner->area * inner->centroid;
    }
    const Eigen::Vector2d exact = moment / area;

    // Measured: pixels whose ground point is within the disc plus a margin of
    // half the gap to its nearest neighbour (and inside the pad square).
    double gap = INFINITY;
    for (const landing::PadDisc& o : discs)
      if (&o != &d) gap = std::min(gap, (o.center - d.center).norm() - o.radius - d.radius);
    const double edge =
        pad.size() / 2 - std::max(std::abs(d.center.x()), std::abs(d.center.y())) - d.radius;
    const double margin = std::min(0.5 * gap, edge);
    double sum = 0;
    Eigen::Vector2d weighted = Eigen::Vector2d::Zero();
    double footprint = 0;  // largest pixel footprint at the margin [m]
    const int v0 = std::max(0, static_cast<int>(outer->lo.y()) - 4),
              v1 = std::min(camera.height() - 1, static_cast<int>(outer->hi.y()) + 4);
    const int u0 = std::max(0, static_cast<int>(outer->lo.x()) - 4),
              u1 = std::min(camera.width() - 1, static_cast<int>(outer->hi.x()) + 4);
    for (int v = v0; v <= v1; ++v)
      for (int u = u0; u <= u1; ++u) {
        const auto g = camtest::ground_point(camera, pose, u, v);
        if (!g) throw std::logic_error("a disc pixel sees no ground");
        const double r = (*g - d.center).norm();
        if (r > d.radius + margin) continue;
        if (r > d.radius) {
          const auto g1 = camtest::ground_point(camera, pose, u + 1, v),
                     g2 = camtest::ground_point(camera, pose, u, v + 1);
          footprint = std::max({footprint, (*g1 - *g).norm(), (*g2 - *g).norm()});
        }
        const double w = (white - L[static_cast<size_t>(v) * camera.width() + u]) / (white - black);
        sum += w;
        weighted += w * Eigen::Vector2d(u, v);
      }
    if (margin < 1.5 * footprint) continue;  // neighbours too close to tell apart at this scale
    const Eigen::Vector2d measured = weighted / sum;

    // The projected centre, for comparison: not the centroid of the area.
    std::vector<cv::Point3d> object{{d.center.x(), d.center.y(), 0}};
    std::vector<cv::Point2d> image;
    const Eigen::Vector3d rvec = pose.rvec();
    const auto& k = camera.distortion();
    cv::projectPoints(
        object, cv::Vec3d(rvec.x(), rvec.y(), rvec.z()),
        cv::Vec3d(pose.t_c_p.x(), pose.t_c_p.y(), pose.t_c_p.z()),
        cv::Matx33d(camera.fx(), 0, camera.cx(), 0, camera.fy(), camera.cy(), 0, 0, 1),
        std::vector<double>(k.begin(), k.end()), image);
    const Eigen::Vector2d projected(image[0].x, image[0].y);

    const double error = (measured - exact).norm(), shift = (projected - exact).norm();
    EXPECT_LT(error, kCentroidTolerancePx)
        << what << ": disc " << d.triplet << "." << d.index << " radius "
        << std::sqrt(outer->area / std::numbers::pi) << " px, measured " << measured.transpose()
        << ", exact " << exact.transpose();
    // The dark area matches too (area sampling conserves it).
    EXPECT_NEAR(sum, area, 0.01 * area + 0.5) << what << ": disc " << d.triplet << "." << d.index;
    ++stats.discs;
    stats.worst_error = std::max(stats.worst_error, error);
    stats.largest_shift = std::max(stats.largest_shift, shift);
    if (shift > 2 * kCentroidTolerancePx && error < kCentroidTolerancePx) ++stats.shift_cases;
  }
  std::printf("%s: %d discs, worst centroid error %.3f px, largest perspective shift %.3f px\n",
              what.c_str(), stats.discs, stats.worst_error, stats.largest_shift);
  return stats;
}

struct ViewCase {
  const char* name;
  Eigen::Vector3d from, to;
};

const ViewCase kViews[] = {
    {"near, steep", {0.3, -0.4, 3.0}, {0.1, 0.05, 0}},
    {"45 deg", {0, -4, 4}, {0, 0, 0}},
    {"oblique, off axis", {2.0, 1.5, 3.0}, {0.35, -0.25, 0}},
    {"low, 65 deg", {-1.0, -5.5, 2.5}, {0, 0, 0}},
    {"far", {0.5, 0.5, 9.0}, {0.3, 0.2, 0}},
    {"close, corner of the frame", {-0.6, -1.0, 1.6}, {-0.1, -0.5, 0}},
};

TEST(RenderGeometry, DiscCentroidsMatchTheExactProjectedAreaWithDistortion) {
  const landing::CameraModel camera = camtest::default_camera();
  ASSERT_TRUE(camera.has_distortion());
  int discs = 0, shifts = 0;
  for (const ViewCase& c : kViews) {
    const CentroidStats s = check_centroids(camera, CameraPose::looking_at(c.from, c.to), c.name);
    discs += s.discs;
    shifts += s.shift_cases;
  }
  EXPECT_GE(discs, 30);
  // Perspective moves the area centroid away from the projected centre by more
  // than the tolerance, and the renderer follows the area, not the centre.
  EXPECT_GE(shifts, 3);
}

TEST(RenderGeometry, DiscCentroidsMatchTheExactProjectedAreaWithoutDistortion) {
  const landing::CameraModel camera = camtest::pinhole_camera();
  ASSERT_FALSE(camera.has_distortion());
  int discs = 0;
  for (const ViewCase& c : kViews)
    discs += check_centroids(camera, CameraPose::looking_at(c.from, c.to), c.name).discs;
  EXPECT_GE(discs, 30);
}

TEST(RenderGeometry, DistortionMovesDiscsAsTheLensModelSays) {
  // The same pose through two lenses: the discs follow each lens. Over (0.4,
  // 0.3) at 2.5 m, the big discs lie towards the corners of the frame.
  const CameraPose pose = CameraPose::from_rvec_tvec({std::numbers::pi, 0, 0}, {-0.4, 0.3, 2.5});
  const landing::CameraModel distorted = camtest::default_camera(),
                             pinhole = camtest::pinhole_camera();
  const landing::Pad pad = camtest::default_pad();
  double moved = 0;
  for (const landing::PadDisc& d : pad.discs()) {
    const auto a = camtest::projected_disc(distorted, pose, d.center, d.radius);
    const auto b = camtest::projected_disc(pinhole, pose, d.center, d.radius);
    ASSERT_TRUE(a && b);
    moved = std::max(moved, (a->centroid - b->centroid).norm());
  }
  EXPECT_GT(moved, 2.0);  // the lens matters: the centroid tests above would notice a wrong lens
}

TEST(RenderGeometry, CameraBelowTheGroundSeesBlackAndTheSkyIsBright) {
  const PadRenderer renderer(camtest::default_camera(), camtest::default_pad(), Scene{});
  // rvec 0: camera z along pad z, camera 5 m below the pad.
  const std::vector<float> under =
      renderer.render(CameraPose::from_rvec_tvec({0, 0, 0}, {0, 0, 5}));
  for (float x : under) ASSERT_EQ(x, 0.0f);
  // Looking at the horizon from 2 m: the top half is sky, the bottom ground.
  const std::vector<float> horizon =
      renderer.render(CameraPose::looking_at({0, -20, 2}, {0, 1000, 2}));
  const double E = renderer.scene().lighting.ground_irradiance();
  EXPECT_FLOAT_EQ(horizon[10 * 384 + 100], static_cast<float>(renderer.scene().sky_factor * E));
  EXPECT_LT(horizon[280 * 384 + 100], 0.5 * E);
}

TEST(RenderGeometry, PoseConventionIsPadInCamera) {
  // x_cam = R x_pad + t: rvec (π, 0, 0) looks straight down from tvec z metres
  // above; the pad's +y (disc 0 of triplet 4) appears at the top of the frame.
  const CameraPose pose = CameraPose::from_rvec_tvec({std::numbers::pi, 0, 0}, {0, 0, 4});
  EXPECT_NEAR((pose.center_p() - Eigen::Vector3d(0, 0, 4)).norm(), 0, 1e-12);
  const landing::CameraModel camera = camtest::pinhole_camera();
  const PadRenderer renderer(camera, camtest::default_pad(), Scene{});
  const std::vector<float> L = renderer.render(pose);
  const landing::PadDisc top = camtest::default_pad().triplets()[4].discs[1];  // solid, at 210°
  const auto px =
      camera.project(pose.R_c_p * Eigen::Vector3d(top.center.x(), top.center.y(), 0) + pose.t_c_p);
  ASSERT_TRUE(px);
  EXPECT_LT(px->x(), camera.cx());  // 210°: left (−x) …
  EXPECT_GT(px->y(), camera.cy());  // … and down (−y) on the pad is left and down in the image
  const double E = renderer.scene().lighting.ground_irradiance();
  EXPECT_NEAR(L[static_cast<size_t>(std::lround(px->y())) * 384 + std::lround(px->x())], 0.05 * E,
              1e-3 * E);
}

}  // namespace
