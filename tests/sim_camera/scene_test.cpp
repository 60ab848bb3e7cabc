// The scene around the pad: ground textures, the helicopter's shadow, motion
// blur, and the camera pose from the vehicle and its pan/tilt unit.

#include "test_scenes.hpp"

#include <sim_camera/camera_pose.hpp>
#include <sim_camera/ground_texture.hpp>
#include <sim_camera/helicopter_shadow.hpp>
#include <sim_camera/huge_pages.hpp>
#include <sim_camera/motion_blur.hpp>
#include <sim_camera/pad_renderer.hpp>
#include <sim_camera/ray_table.hpp>

#include <landing/frames.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

using namespace sim_camera;

double mean_of(const std::vector<float>& v, size_t from, size_t to) {
  double s = 0;
  for (size_t i = from; i < to; ++i) s += v[i];
  return s / static_cast<double>(to - from);
}

double variance_of(const std::vector<float>& v, size_t from, size_t to) {
  const double m = mean_of(v, from, to);
  double s = 0;
  for (size_t i = from; i < to; ++i) s += (v[i] - m) * (v[i] - m);
  return s / static_cast<double>(to - from);
}

TEST(GroundTexture, EachGroundHasItsBrightnessAndTexture) {
  const GroundTexture grass(Ground::kGrass, 1), snow(Ground::kSnow, 1),
      concrete(Ground::kConcrete, 1);
  EXPECT_LT(grass.mean(), 0.2);
  EXPECT_GT(concrete.mean(), 0.25);
  EXPECT_LT(concrete.mean(), 0.5);
  EXPECT_GT(snow.mean(), 0.75);
  for (const GroundTexture* t : {&grass, &snow, &concrete}) {
    double lo = 1, hi = 0;
    for (int i = 0; i < 2000; ++i) {
      const float r = t->reflectance(0.0137f * i, 0.0071f * i, 0.0f, 0.5f);
      lo = std::min<double>(lo, r);
      hi = std::max<double>(hi, r);
    }
    EXPECT_GT(hi - lo, 0.02) << ground_name(t->kind());  // textured
    EXPECT_GE(lo, 0.0);
    EXPECT_LE(hi, 1.0);
    // A footprint beyond the tile: the mean.
    EXPECT_NEAR(t->reflectance(3.3f, -7.1f, 100.0f, 0.5f), t->mean(), 1e-6);
  }
  EXPECT_EQ(parse_ground("snow"), Ground::kSnow);
  EXPECT_FALSE(parse_ground("mud"));
}

TEST(HugePages, LargeBlocksAlignedForHugePagesSmallOnesOrdinary) {
  std::vector<float, HugePageAllocator<float>> large(1 << 20, 0.5f), small(100, 0.25f);  // 4 MiB, 400 B
  EXPECT_EQ(reinterpret_cast<uintptr_t>(large.data()) % (size_t{2} << 20), 0u);
  EXPECT_EQ(large.back(), 0.5f);
  EXPECT_EQ(small.back(), 0.25f);
  large.resize(3 << 20, 1.0f);  // reallocates through the allocator, keeping the values
  EXPECT_EQ(large[(1 << 20) - 1], 0.5f);
  EXPECT_EQ(large.back(), 1.0f);
}

TEST(GroundTexture, SeededAndPeriodic) {
  const GroundTexture a(Ground::kConcrete, 5), b(Ground::kConcrete, 5), c(Ground::kConcrete, 6);
  int differ = 0;
  for (int i = 0; i < 500; ++i) {
    const float x = 0.031f * i, y = -0.017f * i;
    EXPECT_EQ(a.reflectance(x, y, 0.02f, 0.3f), b.reflectance(x, y, 0.02f, 0.3f));
    differ += a.reflectance(x, y, 0.02f, 0.3f) != c.reflectance(x, y, 0.02f, 0.3f);
    // One tile is 15.36 m: no seam where it repeats.
    EXPECT_NEAR(a.reflectance(x, y, 0.0f, 0.5f), a.reflectance(x + 15.36f, y - 15.36f, 0.0f, 0.5f),
                1e-4);
  }
  EXPECT_GT(differ, 450);
}

TEST(GroundTexture, DistantGroundAveragesInsteadOfAliasing) {
  // Grass seen at 45° from 3 m and from 60 m: far away each pixel covers many
  // texels, so the frame keeps the texture's mean and loses its fine variance
  // (a point-sampled texture would keep both variance and moiré).
  const landing::CameraModel camera = camtest::pinhole_camera();
  const landing::Pad pad = camtest::default_pad();
  const PadRenderer renderer(camera, pad, Scene{});
  const double E = renderer.scene().lighting.ground_irradiance(),
               mean = renderer.ground().mean() * E;
  // Look away from the pad so that only ground is in view.
  const std::vector<float> near = renderer.render(CameraPose::looking_at({30, 30, 3}, {33, 33, 0}));
  const std::vector<float> far = renderer.render(CameraPose::looking_at({30, 30, 60}, {90, 90, 0}));
  const size_t n = near.size();
  EXPECT_NEAR(mean_of(far, n / 2, n), mean, 0.05 * mean);  // the lower half: ground only
  EXPECT_LT(variance_of(far, n / 2, n), 0.3 * variance_of(near, 0, n));
}

TEST(GroundTexture, RendersDifferOnlyWhereTheGroundIs) {
  // The same pose over grass and over snow: the pad's pixels are identical.
  const landing::CameraModel camera = camtest::default_camera();
  Scene grass, snow;
  snow.ground = Ground::kSnow;
  const CameraPose pose = CameraPose::looking_at({0, -2, 3}, {0, 0.2, 0});
  const std::vector<float> a = PadRenderer(camera, camtest::default_pad(), grass).render(pose);
  const std::vector<float> b = PadRenderer(camera, camtest::default_pad(), snow).render(pose);
  int same = 0, differ = 0;
  for (int v = 0; v < camera.height(); v += 3)
    for (int u = 0; u < camera.width(); u += 3) {
      const auto g = camtest::ground_point(camera, pose, u, v);
      if (!g) continue;
      const size_t i = static_cast<size_t>(v) * camera.width() + u;
      const double reach = std::max(std::abs(g->x()), std::abs(g->y()));
      if (reach < 1.05) {
        EXPECT_EQ(a[i], b[i]) << u << "," << v;
        ++same;
      } else if (reach > 1.15) {
        differ += b[i] > 2 * a[i];
      }
    }
  EXPECT_GT(same, 1000);
  EXPECT_GT(differ, 1000);
}

TEST(Shadow, FallsAlongTheSunAndDimsToSkylight) {
  Scene scene;
  scene.lighting.sun_azimuth = std::numbers::pi;        // the sun in the south …
  scene.lighting.sun_elevation = std::numbers::pi / 3;  // … 60° up: the shadow falls to the north
  const Eigen::Vector3d to_sun = scene.lighting.to_sun_p();
  EXPECT_NEAR(to_sun.y(), -0.5, 1e-12);  // pad y is north
  EXPECT_NEAR(to_sun.z(), std::sin(std::numbers::pi / 3), 1e-12);
  // Hovering 3 m up, nose north (body x = north = pad y, body y = east = pad x, body z down).
  Eigen::Matrix3d R_p_b;
  R_p_b << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  const Eigen::Vector3d body(0.9, -1.83, 3.0);
  const ShadowCaster caster(Silhouette::helicopter(), R_p_b, body, to_sun);
  // The fuselage centre's shadow: body − (z / s_z) s, at (0.9, 0.0): white pad.
  const Eigen::Vector3d centre = body + R_p_b * Eigen::Vector3d(0.1, 0, 0);
  const Eigen::Vector3d g = centre - centre.z() / to_sun.z() * to_sun;
  EXPECT_NEAR(g.y(), 0.0, 0.1);
  EXPECT_FLOAT_EQ(caster.fraction(g.x(), g.y(), 0.01f), 1.0f);
  EXPECT_FLOAT_EQ(caster.fraction(g.x() + 2.0f, g.y(), 0.01f), 0.0f);  // 2 m east of it: lit
  // Beside the point straight below (which the tail boom's shadow crosses): lit, the sun is not
  // overhead.
  EXPECT_FLOAT_EQ(caster.fraction(body.x() + 0.3f, body.y(), 0.01f), 0.0f);
  EXPECT_FALSE(caster.may_shadow(-5, -5));
  // A skid's thin shadow: 0.7 m below the body, 0.38 m to either side.
  const Eigen::Vector3d skid = body + R_p_b * Eigen::Vector3d(0, 0.38, 0.7);
  const Eigen::Vector3d gs = skid - skid.z() / to_sun.z() * to_sun;
  EXPECT_GT(caster.fraction(gs.x(), gs.y(), 0.005f), 0.9f);

  // Rendered: the white pad in the shadow has only the skylight.
  const landing::CameraModel camera = camtest::pinhole_camera();
  const PadRenderer renderer(camera, camtest::default_pad(), scene);
  const CameraPose pose = CameraPose::looking_at({g.x(), g.y() - 0.5, 2.0}, {g.x(), g.y(), 0});
  std::vector<float> lit(camera.width() * camera.height()), shaded(lit.size());
  renderer.render(std::span<const CameraPose>(&pose, 1), nullptr, lit);
  renderer.render(std::span<const CameraPose>(&pose, 1), &caster, shaded);
  const auto px = camera.project(pose.R_c_p * g + pose.t_c_p);
  ASSERT_TRUE(px);
  const size_t i =
      static_cast<size_t>(std::lround(px->y())) * camera.width() + std::lround(px->x());
  EXPECT_NEAR(lit[i], 0.8 * scene.lighting.ground_irradiance(), 1e-2);
  EXPECT_NEAR(shaded[i], 0.8 * scene.lighting.shadow_irradiance(), 1e-2);
  // The sun in the west instead: the shadow moves east, off that point.
  Scene west = scene;
  west.lighting.sun_azimuth = 1.5 * std::numbers::pi;
  const ShadowCaster moved(Silhouette::helicopter(), R_p_b, body, west.lighting.to_sun_p());
  EXPECT_LT(moved.fraction(g.x(), g.y(), 0.01f), 1.0f);
}

TEST(Tiles, GroundAndOneColourTilesAsPixelByPixel) {
  // Far and oblique (mostly ground, the horizon in view), mid range, close
  // over the pattern (mostly one colour, long edges), and over the square's
  // edge and corner (the border tiles), with the shadow: the tile shortcuts
  // give the frame of the long way, to rounding.
  Scene scene;
  scene.lighting.sun_elevation = 1.2;
  Eigen::Matrix3d R_p_b;
  R_p_b << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  const landing::CameraModel camera = camtest::default_camera();
  PadRenderer fast(camera, camtest::default_pad(), scene);
  PadRenderer slow(camera, camtest::default_pad(), scene);
  slow.set_tile_shortcuts(false);
  const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> views = {
      {{0, -18, 3}, {0, 0, 0}},        {{2, -4, 4}, {0, 0, 0}},
      {{0.1, -0.2, 1.0}, {0.2, 0, 0}}, {{-0.6, -0.4, 0.6}, {-0.64, -0.37, 0}},
      {{1.6, -2.0, 2.0}, {1.1, -0.8, 0}}, {{1.3, 1.4, 1.2}, {1.1, 1.1, 0}}};
  for (const auto& [centre, target] : views) {
    const CameraPose pose = CameraPose::looking_at(centre, target);
    const ShadowCaster caster(Silhouette::helicopter(), R_p_b, centre + Eigen::Vector3d(0, 0, 0.5),
                              scene.lighting.to_sun_p());
    std::vector<float> a(camera.width() * camera.height()), b(a.size());
    fast.render(std::span<const CameraPose>(&pose, 1), &caster, a);
    slow.render(std::span<const CameraPose>(&pose, 1), &caster, b);
    int differ = 0;
    for (size_t i = 0; i < a.size(); ++i) differ += std::abs(a[i] - b[i]) > 1e-5f * (1 + b[i]);
    EXPECT_EQ(differ, 0) << "view from " << centre.transpose();
  }
}

TEST(Shadow, TileByTileTheSameShadowAsPointByPoint) {
  // Low over the pad with a high sun, the whole helicopter's shadow in view:
  // the renderer's tiles (culled parts, wholly hidden tiles) against the
  // caster asked at every pixel's ground point.
  Scene scene;
  scene.lighting.sun_azimuth = 2.3;
  scene.lighting.sun_elevation = 1.2;
  Eigen::Matrix3d R_p_b;
  R_p_b << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  const Eigen::Vector3d body(0.2, -0.3, 2.2);
  const ShadowCaster caster(Silhouette::helicopter(), R_p_b, body, scene.lighting.to_sun_p());
  const landing::CameraModel camera = camtest::pinhole_camera();
  const PadRenderer renderer(camera, camtest::default_pad(), scene);
  const CameraPose pose = CameraPose::looking_at({0.0, -1.5, 4.0}, {0.3, 0.0, 0});
  std::vector<float> lit(camera.width() * camera.height()), shaded(lit.size());
  renderer.render(std::span<const CameraPose>(&pose, 1), nullptr, lit);
  renderer.render(std::span<const CameraPose>(&pose, 1), &caster, shaded);
  const double E = scene.lighting.ground_irradiance(), sun = E - scene.lighting.shadow_irradiance();
  const Eigen::Vector3d C = pose.center_p();
  int compared = 0, hidden = 0, differ = 0;
  for (int v = 0; v < camera.height(); ++v)
    for (int u = 0; u < camera.width(); ++u) {
      const size_t i = static_cast<size_t>(v) * camera.width() + u;
      if (!(lit[i] > 1)) continue;
      const Eigen::Vector2d n = camera.unproject({u, v});
      const Eigen::Vector3d d = pose.R_c_p.transpose() * Eigen::Vector3d(n.x(), n.y(), 1);
      if (d.z() >= 0) continue;
      const Eigen::Vector3d g = C - C.z() / d.z() * d;
      const double want = caster.fraction(g.x(), g.y(), 0.002f);
      const double got = (1 - shaded[i] / lit[i]) * E / sun;
      ++compared;
      hidden += want > 0.5;
      differ += std::abs(got - want) > 0.5;
    }
  EXPECT_GT(compared, 100000);
  EXPECT_GT(hidden, 5000);       // the shadow is in view …
  EXPECT_LT(differ, 0.01 * hidden);  // … and the same, but for its edge pixels
}

TEST(Shadow, EdgeIsSoftOverThePenumbra) {
  // A ball of 0.5 m radius 3 m up, the sun overhead: across its shadow's edge
  // the hidden fraction ramps smoothly over about the penumbra (3 m × 0.00465)
  // plus half a footprint, not in one step.
  Silhouette ball;
  ball.ellipsoids = {{{0, 0, 0}, {0.5, 0.5, 0.5}}};
  const ShadowCaster caster(ball, Eigen::Matrix3d::Identity(), {0, 0, 3}, {0, 0, 1});
  int ramp = 0;
  float last = 1;
  for (int i = 0; i <= 100; ++i) {
    const float x = 0.45f + 0.001f * i;
    const float f = caster.fraction(x, 0.0f, 0.01f);
    EXPECT_LE(f, last + 1e-6f);
    if (f > 0.02f && f < 0.98f) ++ramp;
    last = f;
  }
  EXPECT_GE(ramp, 20);  // 2 × (0.014 + 0.005) m = 38 samples
  EXPECT_LE(ramp, 50);
  EXPECT_FLOAT_EQ(caster.fraction(0.4f, 0.0f, 0.01f), 1.0f);
  EXPECT_FLOAT_EQ(caster.fraction(0.6f, 0.0f, 0.01f), 0.0f);
  EXPECT_NEAR(caster.fraction(0.5f, 0.0f, 0.01f), 0.5f, 0.05f);
}

TEST(MotionBlur, SubExposuresFollowTheImageMotion) {
  const landing::CameraModel camera = camtest::pinhole_camera();
  // 5 m above the pad, moving 0.1 m east during the exposure: 463.5 × 0.1 / 5 = 9.3 px.
  auto pose_at = [](double f) {
    return CameraPose::from_rvec_tvec({std::numbers::pi, 0, 0}, {-(-0.05 + 0.1 * f), 0, 5});
  };
  EXPECT_NEAR(image_motion_px(camera, pose_at(0), pose_at(1)), camera.fx() * 0.1 / 5, 1e-6);
  // Sub-exposures (streaks off).
  auto poses_of = [&](int samples, double px, double streak = 0) {
    return plan_exposure(pose_at, camera, BlurOptions{samples, px, streak}).poses;
  };
  const std::vector<CameraPose> poses = poses_of(16, 1.0);
  ASSERT_EQ(poses.size(), 10u);
  EXPECT_NEAR(poses.front().center_p().x(), -0.05 + 0.1 * 0.05, 1e-12);
  EXPECT_NEAR(poses.back().center_p().x(), -0.05 + 0.1 * 0.95, 1e-12);
  EXPECT_EQ(poses_of(4, 1.0).size(), 4u);
  EXPECT_EQ(poses_of(1, 1.0).size(), 1u);
  EXPECT_EQ(poses_of(16, 20.0).size(), 1u);  // below the threshold: one frame
  // A turn is motion too: 1° about the optical axis is 4 px at the corners.
  auto turning = [](double f) {
    CameraPose p = CameraPose::from_rvec_tvec({std::numbers::pi, 0, 0}, {0, 0, 5});
    p.R_c_p =
        Eigen::AngleAxisd(f * std::numbers::pi / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
        p.R_c_p;
    p.t_c_p = -p.R_c_p * Eigen::Vector3d(0, 0, 5);
    return p;
  };
  EXPECT_GT(image_motion_px(camera, turning(0), turning(1)), 3.0);
  // With streaks: the translation over flat ground moves every pixel alike (a
  // streak of the mean motion from the mid-exposure pose); the turn does not.
  const ExposurePlan streak = plan_exposure(pose_at, camera, BlurOptions{16, 1.0, 0.5});
  ASSERT_EQ(streak.poses.size(), 1u);
  EXPECT_NEAR(streak.poses[0].center_p().x(), 0.0, 1e-12);
  ASSERT_EQ(streak.streaks.size(), 1u);
  EXPECT_NEAR(std::abs(streak.streaks[0].x()), camera.fx() * 0.1 / 5, 1e-6);  // the scene moves west
  EXPECT_NEAR(streak.streaks[0].y(), 0.0, 1e-6);
  // The turn about the optical axis moves opposite corners 8 px apart, but the
  // corners of each of 8 × 8 tiles alike within 1 px (0.84 px apart at most);
  // within 0.05 px, not even the tiles.
  const ExposurePlan turn = plan_exposure(turning, camera, BlurOptions{16, 1.0, 1.0});
  EXPECT_EQ(turn.poses.size(), 1u);
  EXPECT_EQ(turn.streaks.size(), 64u);
  EXPECT_GT(plan_exposure(turning, camera, BlurOptions{16, 1.0, 0.05}).poses.size(), 1u);
  // Where 8 × 8 tiles move apart by more than the tolerance, finer ones may not.
  const ExposurePlan finer = plan_exposure(turning, camera, BlurOptions{16, 1.0, 0.3});
  EXPECT_EQ(finer.poses.size(), 1u);
  EXPECT_EQ(finer.streaks.size(), 256u);
  EXPECT_EQ(plan_exposure(turning, camera, BlurOptions{16, 1.0, 0.15}).streaks.size(), 1024u);

  // The blurred frame is the mean of the sub-exposures; an edge across the
  // motion spreads over about the motion.
  const PadRenderer renderer(camera, camtest::default_pad(), Scene{});
  std::vector<float> blurred(camera.width() * camera.height());
  renderer.render(poses, nullptr, blurred);
  std::vector<float> mean(blurred.size(), 0.0f);
  for (const CameraPose& p : poses) {
    const std::vector<float> one = renderer.render(p);
    for (size_t i = 0; i < mean.size(); ++i) mean[i] += one[i] / poses.size();
  }
  for (size_t i = 0; i < mean.size(); ++i) ASSERT_NEAR(blurred[i], mean[i], 1e-3f);
  const std::vector<float> still = renderer.render(pose_at(0.5));
  // Row through disc 4.1's centre (−0.64, −0.37), on the pad (u ≥ 95): count
  // pixels between 10 % and 90 % of the edge step.
  const int v = static_cast<int>(std::lround(camera.cy() + 0.3695 * camera.fy() / 5));
  const double E = renderer.scene().lighting.ground_irradiance(), white = 0.8 * E, black = 0.05 * E;
  auto transition = [&](const std::vector<float>& img) {
    int n = 0;
    for (int u = 95; u < 170; ++u) {
      const double w = (white - img[static_cast<size_t>(v) * camera.width() + u]) / (white - black);
      n += w > 0.1 && w < 0.9;
    }
    return n;
  };
  EXPECT_LE(transition(still), 4);
  EXPECT_GE(transition(blurred), 12);  // both edges of the disc, ~7.4 px each

  // The streaked still frame is the sub-exposures' mean, to the sampling of
  // both (ten sub-exposures a pixel apart against a continuous segment).
  std::vector<float> streaked = still, scratch;
  blur_streaks(streaked, camera.width(), camera.height(), streak, scratch);
  double worst = 0, sum = 0;
  for (size_t i = 0; i < mean.size(); ++i) {
    const double e = std::abs(streaked[i] - mean[i]) / (white - black);
    worst = std::max(worst, e);
    sum += e;
  }
  EXPECT_LT(sum / mean.size(), 0.005);  // of the pad's contrast
  EXPECT_LT(worst, 0.08);
  EXPECT_GE(transition(streaked), 12);
  // So is the turn's, tile by tile on 16 × 16 tiles.
  {
    const ExposurePlan sub = plan_exposure(turning, camera, BlurOptions{16, 0.5, 0});
    ASSERT_GT(sub.poses.size(), 4u);
    std::vector<float> turned(mean.size());
    renderer.render(sub.poses, nullptr, turned);
    std::vector<float> smeared = renderer.render(finer.poses[0]);
    blur_streaks(smeared, camera.width(), camera.height(), finer, scratch);
    double total = 0;
    for (size_t i = 0; i < turned.size(); ++i) total += std::abs(smeared[i] - turned[i]) / (white - black);
    EXPECT_LT(total / turned.size(), 0.005);
  }
  // No motion, no change.
  std::vector<float> same = still;
  ExposurePlan slight;
  slight.tiles = 1;
  slight.streaks = {Eigen::Vector2d(0.05, 0)};
  blur_streaks(same, camera.width(), camera.height(), slight, scratch);
  EXPECT_EQ(same, still);
}

TEST(CameraPose, FromVehicleAndPanTilt) {
  const Eigen::Vector3d mount(0.3, 0, 0.5);
  // Hover 5.5 m above the pad, nose north, camera straight down: the camera 5 m
  // up, 0.3 m north; image right = east, image down = south.
  CameraPose p = camera_pose_from_vehicle({0, 0, -5.5}, Eigen::Quaterniond::Identity(), 0,
                                          std::numbers::pi / 2, mount);
  EXPECT_NEAR((p.center_p() - Eigen::Vector3d(0, 0.3, 5.0)).norm(), 0, 1e-12);
  Eigen::Matrix3d expected;
  expected << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // rows: camera x, y, z in pad coordinates
  EXPECT_NEAR((p.R_c_p - expected).norm(), 0, 1e-12);
  // Yawed to the east: image right = south.
  p = camera_pose_from_vehicle({0, 0, -5.5}, landing::q_from_euler({0, 0, std::numbers::pi / 2}), 0,
                               std::numbers::pi / 2, mount);
  EXPECT_NEAR((p.center_p() - Eigen::Vector3d(0.3, 0, 5.0)).norm(), 0, 1e-12);
  EXPECT_NEAR((p.R_c_p.row(0).transpose() - Eigen::Vector3d(0, -1, 0)).norm(), 0, 1e-12);
  // 8 m south, 4 m up, pointing the PTU at the pad centre: it projects to the principal point.
  const Eigen::Vector3d p_n(-8, 0, -4);
  const double tilt = std::atan2(4 - 0.5, 8 - 0.3);
  p = camera_pose_from_vehicle(p_n, Eigen::Quaterniond::Identity(), 0, tilt, mount);
  const Eigen::Vector3d x_c = p.t_c_p;  // the pad origin in the camera
  EXPECT_NEAR(x_c.x(), 0, 1e-12);
  EXPECT_NEAR(x_c.y(), 0, 1e-12);
  EXPECT_NEAR(x_c.z(), std::hypot(3.5, 7.7), 1e-12);
  // Panning right by 10° moves the pad to the left of the frame.
  p = camera_pose_from_vehicle(p_n, Eigen::Quaterniond::Identity(), 10 * std::numbers::pi / 180,
                               tilt, mount);
  EXPECT_LT(p.t_c_p.x(), -0.5);
  // rvec/tvec round trip.
  const CameraPose q = CameraPose::from_rvec_tvec(p.rvec(), p.t_c_p);
  EXPECT_NEAR((q.R_c_p - p.R_c_p).norm(), 0, 1e-12);
}

TEST(RayTable, SharedPerCalibrationAndExactThroughTheLens) {
  const landing::CameraModel camera = camtest::default_camera();
  const auto a = RayTable::for_camera(camera), b = RayTable::for_camera(camera);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_NE(a.get(), RayTable::for_camera(camtest::pinhole_camera()).get());
  EXPECT_EQ(a->invalid_pixels(), 0);
  EXPECT_GT(a->max_magnification(), 1.0);
  for (int v : {-1, 0, 77, 287, 288})
    for (int u : {-1, 0, 100, 383, 384}) {
      const double x = a->x_row(v)[u], y = a->y_row(v)[u];
      const auto px = camera.project({x, y, 1});
      ASSERT_TRUE(px);
      EXPECT_NEAR(px->x(), u, 1e-4);
      EXPECT_NEAR(px->y(), v, 1e-4);
      EXPECT_NEAR(a->length_row(v)[u], std::sqrt(x * x + y * y + 1), 1e-6);
    }
}

}  // namespace
