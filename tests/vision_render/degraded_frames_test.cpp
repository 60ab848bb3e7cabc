// The detector on frames as ordinary cameras make them, and on patterns that
// are not the pad: each failure class the independent image set showed
// (tests/vision_set), made small with the simulated camera and its image
// effects (sim_camera/image_effects.hpp).

#include <sim_camera/camera_pose.hpp>
#include <sim_camera/exposure_model.hpp>
#include <sim_camera/image_effects.hpp>
#include <sim_camera/pad_renderer.hpp>
#include <vision/pad_detector.hpp>

#include <landing/camera_model.hpp>
#include <landing/pad.hpp>
#include <landing/png.hpp>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace sim_camera;
constexpr double kDeg = std::numbers::pi / 180;

struct Fixture {
  landing::CameraModel camera;
  landing::Pad pad;
};

Fixture defaults() {
  std::string error;
  auto camera = landing::CameraModel::load(landing::CameraModel::default_path(), error);
  auto pad = landing::Pad::load(landing::Pad::default_path(), error);
  EXPECT_TRUE(camera && pad) << error;
  return {*camera, *pad};
}

/// How a frame is made: the white's grey level, noise, image effects, and a
/// 3×3 binomial smoothing of the 8-bit frame (as an ISP's denoiser does).
struct Look {
  double white_dn = 185;
  bool noise = true;
  ImageEffects effects;
  bool smoothed = false;
};

/// A frame of `pad` seen by a camera at `center` looking at the pad centre.
std::vector<uint8_t> frame(const Fixture& f, const landing::Pad& seen, const Eigen::Vector3d& center,
                           const Look& look, uint64_t seed) {
  const PadRenderer renderer(f.camera, seen, Scene{});
  const CameraPose pose = CameraPose::looking_at(center, Eigen::Vector3d::Zero());
  std::vector<float> light = renderer.render(pose);
  std::vector<float> scratch;
  apply_optics(look.effects, f.camera.width(), f.camera.height(), f.camera.cx(), f.camera.cy(),
               light, scratch);
  SensorModel sensor;
  sensor.noise = look.noise;
  const double lit = renderer.scene().white_reflectance * renderer.scene().lighting.ground_irradiance();
  std::vector<uint8_t> pixels(light.size());
  expose(light, sensor, Exposure{sensor.shutter_for(look.white_dn, lit), 1}, seed, pixels);
  EXPECT_FALSE(apply_encoding(look.effects, f.camera.width(), f.camera.height(), pixels));
  if (look.smoothed) {
    const int w = f.camera.width(), h = f.camera.height();
    std::vector<uint8_t> out(pixels.size());
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        int sum = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int weight = (dx ? 1 : 2) * (dy ? 1 : 2);
            sum += weight * pixels[std::clamp(y + dy, 0, h - 1) * w + std::clamp(x + dx, 0, w - 1)];
          }
        out[y * w + x] = static_cast<uint8_t>((sum + 8) / 16);
      }
    pixels = out;
  }
  return pixels;
}

landing::vision::DetectionResult detect(const Fixture& f, const std::vector<uint8_t>& pixels) {
  landing::vision::PadDetector detector(f.camera, f.pad);
  return detector.detect({pixels.data(), f.camera.width(), f.camera.height(), f.camera.width()});
}

/// With ALIGHT_TEST_FRAMES=DIR, `pixels` written as DIR/frame<n>.png, to be seen
/// with `alight detect --debug-out`; what the message adds.
std::string dump(const Fixture& f, const std::vector<uint8_t>& pixels, int n) {
  const char* dir = std::getenv("ALIGHT_TEST_FRAMES");
  if (!dir) return "";
  const std::string path = std::string(dir) + "/frame" + std::to_string(n) + ".png";
  landing::write_grey_png(path, f.camera.width(), f.camera.height(), pixels.data());
  return ": " + path;
}

/// Camera centres around the pad: ranges 3–12 m, elevations 40–80°, four
/// azimuths. (Not 12 m at 80°: looking almost straight down from afar the
/// tilt is barely seen, and a blurred frame's pose is refused as uncertain —
/// Verification.NeverTheOtherTiltOfADistantPad holds those to "right or nothing".)
std::vector<Eigen::Vector3d> views() {
  std::vector<Eigen::Vector3d> v;
  for (const double range : {3.0, 6.0, 12.0})
    for (const double elevation : {40.0, 80.0})
      for (const double azimuth : {10.0, 100.0, 190.0, 280.0}) {
        if (range > 10 && elevation > 60) continue;
        const double e = elevation * kDeg, a = azimuth * kDeg;
        v.emplace_back(range * std::cos(e) * std::cos(a), range * std::cos(e) * std::sin(a),
                       range * std::sin(e));
      }
  return v;
}

/// Every view of `look` found, each within 1 % of its range.
void expect_every_view_found(const Look& look) {
  const Fixture f = defaults();
  int found = 0, n = 0;
  for (const Eigen::Vector3d& c : views()) {
    const std::vector<uint8_t> pixels = frame(f, f.pad, c, look, ++n);
    const auto r = detect(f, pixels);
    if (!r.found) {
      ADD_FAILURE() << "not found from " << c.transpose() << " (" << c.norm() << " m)"
                    << dump(f, pixels, n);
      continue;
    }
    ++found;
    EXPECT_LT((r.pose.pose.camera_position() - c).norm(), 0.01 * c.norm()) << c.transpose();
  }
  EXPECT_EQ(found, n);
}

// Frames with flat regions and no noise: edges and thresholds must not need
// noise to be there (found before: yes; smoothed: no).
TEST(Degraded, NoiseFreeFrames) { expect_every_view_found(Look{.noise = false}); }
TEST(Degraded, NoiseFreeFramesSmoothedAsByACamerasDenoiser) {
  expect_every_view_found(Look{.noise = false, .smoothed = true});
}
// A defocused lens: edges spread over several pixels (σ = 1.5 px: the
// threshold's offset from the mid-level dilates every shape by a pixel;
// the edge's blur is measured and κ grows with it).
TEST(Degraded, ADefocusedLens) {
  Look look;
  look.effects.defocus_px = 1.5;
  expect_every_view_found(look);
}
TEST(Degraded, AVideoGammaCurve) {
  Look look;
  look.effects.gamma = 2.2;
  expect_every_view_found(look);
}
TEST(Degraded, StrongVignetting) {
  Look look;
  look.effects.vignetting = 0.5;
  expect_every_view_found(look);
}
TEST(Degraded, JpegAtQuality50) {
  Look look;
  look.effects.jpeg_quality = 50;
  expect_every_view_found(look);
}
TEST(Degraded, UnderExposed) { expect_every_view_found(Look{.white_dn = 45}); }
TEST(Degraded, OverExposedWhiteClipped) { expect_every_view_found(Look{.white_dn = 320}); }

/// The default pad with other codes (the geometry unchanged).
landing::Pad recoded(const Fixture& f, const std::vector<std::string>& codes) {
  std::string xml = "<pad name=\"other\" size_m=\"2.2\" inner_ratios=\"0 0.30 0.55\">\n";
  for (size_t k = 0; k < f.pad.triplets().size(); ++k) {
    const landing::PadTriplet& t = f.pad.triplets()[k];
    xml += "<triplet disc_radius_m=\"" + std::to_string(t.disc_radius) + "\" side_m=\"" +
           std::to_string(t.side) + "\" rotation_deg=\"" + std::to_string(t.rotation / kDeg) +
           "\" codes=\"" + codes[k] + "\"/>\n";
  }
  std::string error;
  auto pad = landing::Pad::parse(xml + "</pad>\n", "recoded.xml", error);
  if (!pad) ADD_FAILURE() << error;
  return pad ? *pad : f.pad;
}

/// How many of the views of `seen` the detector, looking for the default pad,
/// takes for it (close enough for every code to show: 3–6 m).
int taken_for_the_pad(const landing::Pad& seen) {
  const Fixture f = defaults();
  int taken = 0, n = 0;
  for (const Eigen::Vector3d& c : views())
    if (c.norm() < 7) taken += detect(f, frame(f, seen, c, Look{}, ++n)).found;
  return taken;
}

TEST(Verification, AMirroredPadIsNotThePad) {
  // Seen in a mirror (x → −x) the discs keep their places and the codes of
  // discs 1 and 2 change places (even triplets; discs 0 and 2 in odd ones):
  // triplets 0 and 4 look the same, triplet 1 reads as itself turned by 120°.
  EXPECT_EQ(taken_for_the_pad(recoded(defaults(), {"1 0 0", "0 1 1", "2 0 1", "0 2 2", "2 0 0"})), 0);
}

TEST(Verification, APadWithOtherCodesIsNotThePad) {
  // The largest triplet's code moved to triplet 2 and back: each alone reads
  // as a triplet of the pad, at the wrong size for the rest.
  EXPECT_EQ(taken_for_the_pad(recoded(defaults(), {"1 0 0", "1 1 0", "2 0 0", "2 2 0", "2 1 0"})), 0);
}

TEST(Verification, NeverTheOtherTiltOfADistantPad) {
  // Far off, the two tilts of a planar pose draw nearly the same ellipses:
  // the detector takes the one the circles prefer decisively, or says nothing.
  const Fixture f = defaults();
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> range(14, 24), elevation(20, 70), azimuth(0, 360);
  int found = 0, wrong = 0;
  for (int i = 0; i < 40; ++i) {
    const double d = range(rng), e = elevation(rng) * kDeg, a = azimuth(rng) * kDeg;
    const Eigen::Vector3d c(d * std::cos(e) * std::cos(a), d * std::cos(e) * std::sin(a), d * std::sin(e));
    const auto r = detect(f, frame(f, f.pad, c, Look{}, 500 + i));
    if (!r.found) continue;
    ++found;
    const Eigen::AngleAxisd turn(r.pose.pose.R() * sim_camera::CameraPose::looking_at(c, Eigen::Vector3d::Zero()).R_c_p.transpose());
    wrong += (r.pose.pose.camera_position() - c).norm() > 0.1 * d || std::abs(turn.angle()) > 10 * kDeg;
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GE(found, 30);  // measured: see the test's output
}

}  // namespace
