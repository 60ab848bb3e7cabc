// The exposure model: grey levels from light, shutter and gain; saturation;
// shot and read noise; determinism.

#include "test_scenes.hpp"

#include <sim_camera/exposure_model.hpp>
#include <sim_camera/pad_renderer.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>

namespace {

using sim_camera::CameraPose;
using sim_camera::expose;
using sim_camera::Exposure;
using sim_camera::PadRenderer;
using sim_camera::Scene;
using sim_camera::SensorModel;

struct Moments {
  double mean = 0, variance = 0;
};

Moments moments(const std::vector<uint8_t>& v) {
  Moments m;
  for (uint8_t x : v) m.mean += x;
  m.mean /= static_cast<double>(v.size());
  for (uint8_t x : v) m.variance += (x - m.mean) * (x - m.mean);
  m.variance /= static_cast<double>(v.size() - 1);
  return m;
}

TEST(Exposure, RadiometricConstantGivesTheDocumentedGreyLevels) {
  const SensorModel sensor;
  const Scene scene;
  const double E = scene.lighting.ground_irradiance();
  EXPECT_NEAR(E, 1000 * std::sin(std::numbers::pi / 4) + 100, 1e-9);
  // docs/camera.md and exposure_model.hpp: the default white at 45° sun, 4 ms, gain 1 → 129 DN.
  EXPECT_NEAR(sensor.mean_dn(0.8 * E, {0.004, 1}), 129.1, 0.1);
  const double t = sensor.shutter_for(190, 0.8 * E);
  EXPECT_NEAR(t, 0.00588, 1e-5);
  EXPECT_NEAR(sensor.mean_dn(0.8 * E, {t, 1}), 190, 1e-9);
}

TEST(Exposure, RenderedWhiteAndBlackFollowShutterAndGain) {
  // Close above the pad, noise off: the white square and a solid black disc.
  const landing::CameraModel camera = camtest::pinhole_camera();
  const PadRenderer renderer(camera, camtest::default_pad(), Scene{});
  const double E = renderer.scene().lighting.ground_irradiance();
  SensorModel sensor;
  sensor.noise = false;
  // Camera 0.5 m above the white at (0.9, 0.1); disc 4.1 (solid) seen in a second frame.
  const CameraPose on_white =
      CameraPose::from_rvec_tvec({std::numbers::pi, 0, 0}, {-0.9, 0.1, 0.5});
  const CameraPose on_black =
      CameraPose::from_rvec_tvec({std::numbers::pi, 0, 0}, {0.64, -0.37, 0.5});
  const std::vector<float> white = renderer.render(on_white), black = renderer.render(on_black);
  for (double shutter : {0.001, 0.002, 0.004}) {
    for (double gain : {0.5, 1.0, 2.0}) {
      std::vector<uint8_t> w(white.size()), b(black.size());
      expose(white, sensor, {shutter, gain}, 1, w);
      expose(black, sensor, {shutter, gain}, 1, b);
      const double expect_w = std::min(255.0, std::round(50 * 0.8 * E * shutter * gain));
      const double expect_b = std::min(255.0, std::round(50 * 0.05 * E * shutter * gain));
      EXPECT_EQ(w[144 * 384 + 192], expect_w) << shutter << " s, gain " << gain;
      EXPECT_EQ(b[144 * 384 + 192], expect_b) << shutter << " s, gain " << gain;
    }
  }
  // Saturation: 20 ms at gain 2 puts the white far beyond full scale, the black not.
  std::vector<uint8_t> w(white.size()), b(black.size());
  expose(white, sensor, {0.02, 2}, 1, w);
  expose(black, sensor, {0.02, 2}, 1, b);
  EXPECT_EQ(w[144 * 384 + 192], 255);
  EXPECT_EQ(b[144 * 384 + 192], std::round(50 * 0.05 * E * 0.04));
}

TEST(Exposure, SunElevationScalesTheLight) {
  const landing::CameraModel camera = camtest::pinhole_camera();
  const CameraPose on_white =
      CameraPose::from_rvec_tvec({std::numbers::pi, 0, 0}, {-0.9, 0.1, 0.5});
  for (double elevation_deg : {10.0, 30.0, 60.0, 90.0}) {
    Scene scene;
    scene.lighting.sun_elevation = elevation_deg * std::numbers::pi / 180;
    const PadRenderer renderer(camera, camtest::default_pad(), scene);
    const std::vector<float> L = renderer.render(on_white);
    EXPECT_NEAR(L[144 * 384 + 192], 0.8 * (1000 * std::sin(scene.lighting.sun_elevation) + 100),
                1e-3);
  }
}

TEST(Exposure, NoiseVarianceFollowsTheSignal) {
  SensorModel sensor;  // 10000 e⁻ full well (39.2 e⁻/DN), 15 e⁻ read noise
  const double e = sensor.electrons_per_dn();
  for (double level : {10.0, 40.0, 100.0, 200.0}) {
    const std::vector<float> flat(
        200000, static_cast<float>(level / (50 * 0.004)));  // E·ρ giving `level` at 4 ms
    std::vector<uint8_t> out(flat.size());
    expose(flat, sensor, {0.004, 1}, 7, out);
    const Moments m = moments(out);
    const double expected =
        level / e + (15 / e) * (15 / e) + 1.0 / 12;  // shot + read + quantisation
    EXPECT_NEAR(m.mean, level, 0.02) << level;
    EXPECT_NEAR(m.variance, expected, 0.04 * expected) << level;
    EXPECT_NEAR(sensor.variance_dn(level) + 1.0 / 12, expected, 1e-12);
  }
  // Without shot noise (a huge well) only the read noise remains; without noise, nothing.
  sensor.full_well_e = 1e9;
  sensor.read_noise_e = 2 * sensor.electrons_per_dn();  // 2 DN
  const std::vector<float> flat(200000, static_cast<float>(100 / (50 * 0.004)));
  std::vector<uint8_t> out(flat.size());
  expose(flat, sensor, {0.004, 1}, 3, out);
  EXPECT_NEAR(moments(out).variance, 4 + 1.0 / 12, 0.2);
  sensor.noise = false;
  expose(flat, sensor, {0.004, 1}, 3, out);
  EXPECT_EQ(moments(out).variance, 0);
}

TEST(Exposure, SaturatesAtFullScaleAndClipsAtZero) {
  const SensorModel sensor;
  const std::vector<float> bright(10000, 1e6f), dark(10000, 0.0f);
  std::vector<uint8_t> out(10000);
  expose(bright, sensor, {0.004, 1}, 1, out);
  for (uint8_t x : out) ASSERT_EQ(x, 255);
  expose(dark, sensor, {0.004, 1}, 1, out);
  const Moments m = moments(out);
  EXPECT_LT(m.mean, 0.5);  // read noise about zero, clipped
  EXPECT_GE(*std::min_element(out.begin(), out.end()), 0);
}

TEST(Exposure, SameSeedSameFrameOtherSeedOther) {
  const PadRenderer renderer(camtest::default_camera(), camtest::default_pad(), Scene{});
  const std::vector<float> L = renderer.render(CameraPose::looking_at({0.5, -3, 4}, {0, 0, 0}));
  std::vector<uint8_t> a(L.size()), b(L.size()), c(L.size());
  expose(L, SensorModel{}, {0.004, 1}, 42, a);
  expose(L, SensorModel{}, {0.004, 1}, 42, b);
  expose(L, SensorModel{}, {0.004, 1}, 43, c);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  // The noise is not correlated between seeds.
  double sab = 0, saa = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double x = a[i] - double(b[i]), y = a[i] - double(c[i]);
    sab += x * x;
    saa += y * y;
  }
  EXPECT_EQ(sab, 0);
  EXPECT_GT(saa, 0.5 * a.size());
}

TEST(Exposure, SensorChecksItsParameters) {
  SensorModel s;
  EXPECT_FALSE(s.check());
  s.full_well_e = 100;
  EXPECT_TRUE(s.check());
  s = SensorModel{};
  s.response = 0;
  EXPECT_TRUE(s.check());
  s = SensorModel{};
  s.read_noise_e = NAN;
  EXPECT_TRUE(s.check());
}

}  // namespace
