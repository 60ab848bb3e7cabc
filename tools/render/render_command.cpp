// `alight render`: one frame of the pad rendered from a pose, as the simulated
// camera sees it.

#include <sim_camera/camera_pose.hpp>
#include <sim_camera/exposure_model.hpp>
#include <sim_camera/image_effects.hpp>
#include <sim_camera/pad_renderer.hpp>

#include <landing/angles.hpp>
#include <landing/camera_model.hpp>
#include <landing/pad.hpp>
#include <landing/png.hpp>

#include <alight/cli_checks.hpp>
#include <alight/plugin.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

namespace sim_camera {
namespace {

using alight::kExitOk;
using alight::kExitUsage;
constexpr int kExitBadInput = 1;

/// "a,b,c" → three finite numbers.
std::optional<Eigen::Vector3d> three_numbers(const std::string& text) {
  Eigen::Vector3d v;
  std::stringstream in(text);
  std::string part;
  int n = 0;
  while (std::getline(in, part, ',')) {
    if (n == 3) return std::nullopt;
    char* end = nullptr;
    const double x = std::strtod(part.c_str(), &end);
    if (part.empty() || end == part.c_str() || *end != '\0' || !std::isfinite(x))
      return std::nullopt;
    v[n++] = x;
  }
  if (n != 3 || text.empty() || text.back() == ',') return std::nullopt;
  return v;
}

}  // namespace

int render_main(int argc, char** argv) try {
  CLI::App app{
      "Render one frame of the landing pad as the simulated camera sees it from a pose, and write "
      "it as a grey PNG image.",
      "alight render"};
  std::string camera_file, pad_file = landing::Pad::default_path(), rvec_text, tvec_text, out_file;
  std::string ground = "grass";
  double shutter_ms = 4, gain = 1, sun_azimuth = 135, sun_elevation = 45;
  uint64_t seed = 1;
  bool no_noise = false;
  ImageEffects effects;
  app.add_option("--camera", camera_file, "Camera calibration, OpenCV FileStorage YAML")
      ->required();
  app.add_option("--pad", pad_file, "Pad file (default: the project's default pad)");
  app.add_option("--rvec", rvec_text,
                 "Pad → camera rotation, Rodrigues vector RX,RY,RZ [rad] (x_cam = R x_pad + t)")
      ->required();
  app.add_option("--tvec", tvec_text, "Pad origin in the camera frame TX,TY,TZ [m]")->required();
  app.add_option("--shutter-ms", shutter_ms, "Shutter time [ms] (default 4)")
      ->check(alight::within(alight::Bounds::above(0, 1e4)));
  app.add_option("--gain", gain, "Iris/gain factor (default 1)")
      ->check(alight::within(alight::Bounds::above(0, 1e4)));
  app.add_option("--ground", ground, "Ground texture: grass, snow or concrete (default grass)")
      ->check(CLI::IsMember({"grass", "snow", "concrete"}));
  app.add_option("--sun-azimuth-deg", sun_azimuth,
                 "Towards the sun, clockwise from north [deg] (default 135)")
      ->check(alight::within(alight::Bounds::closed(-360, 360)));
  app.add_option("--sun-elevation-deg", sun_elevation, "Sun above the horizon [deg] (default 45)")
      ->check(alight::within(alight::Bounds::closed(0, 90)));
  app.add_option("--seed", seed, "Seed of the ground texture and the noise (default 1)");
  app.add_flag("--no-noise", no_noise, "Without shot and read noise");
  app.add_option("--defocus-px", effects.defocus_px,
                 "Defocus: σ of a Gaussian blur of the scene light [px] (default 0: sharp)");
  app.add_option("--vignetting", effects.vignetting,
                 "Light lost at the farthest image corner, 0-0.9 (default 0)");
  app.add_option("--gamma", effects.gamma, "Output gamma, e.g. 2.2 (default 1: linear)");
  app.add_option("--jpeg-quality", effects.jpeg_quality,
                 "Compress the frame as JPEG at this quality 1-100 (default 0: not)");
  app.add_option("--out", out_file, "PNG file to write, e.g. frame.png")->required();
  app.footer(
      "Exit codes: 0 written, 1 bad input (unreadable or invalid file, cannot write), 2 usage.");
  if (auto code = alight::parse_arguments(app, argc, argv)) return *code;

  if (std::filesystem::path(out_file).extension() != ".png") {
    std::fprintf(stderr, "alight render: --out %s: the frame is written as PNG: name it *.png\n",
                 out_file.c_str());
    return kExitUsage;
  }
  if (auto problem = effects.check()) {
    // The stage's parameter name as the option's: defocus_px → --defocus-px.
    std::replace(problem->begin(), problem->begin() + problem->find(' '), '_', '-');
    std::fprintf(stderr, "alight render: --%s\n", problem->c_str());
    return kExitUsage;
  }
  const auto rvec = three_numbers(rvec_text), tvec = three_numbers(tvec_text);
  if (!rvec || !tvec) {
    std::fprintf(
        stderr,
        "alight render: %s must be three numbers separated by commas, e.g. 0,0,0 (got '%s')\n",
        rvec ? "--tvec" : "--rvec", (rvec ? tvec_text : rvec_text).c_str());
    return kExitUsage;
  }
  std::string error;
  const auto camera = landing::CameraModel::load(camera_file, error);
  if (!camera) {
    std::fprintf(stderr, "alight render: %s\n", error.c_str());
    return kExitBadInput;
  }
  const auto pad = landing::Pad::load(pad_file, error);
  if (!pad) {
    std::fprintf(stderr, "alight render: %s\n", error.c_str());
    return kExitBadInput;
  }
  Scene scene;
  scene.ground = *parse_ground(ground);
  scene.ground_seed = seed;
  scene.lighting.sun_azimuth = sun_azimuth * landing::kDeg;
  scene.lighting.sun_elevation = sun_elevation * landing::kDeg;
  const PadRenderer renderer(*camera, *pad, scene);
  std::vector<float> radiance = renderer.render(CameraPose::from_rvec_tvec(*rvec, *tvec));
  std::vector<float> scratch;
  apply_optics(effects, camera->width(), camera->height(), camera->cx(), camera->cy(), radiance,
               scratch);
  SensorModel sensor;
  sensor.noise = !no_noise;
  std::vector<uint8_t> image(static_cast<size_t>(camera->width()) * camera->height());
  expose(radiance, sensor, Exposure{shutter_ms * 1e-3, gain}, seed, image);
  if (auto problem = apply_encoding(effects, camera->width(), camera->height(), image)) {
    std::fprintf(stderr, "alight render: %s\n", problem->c_str());
    return kExitBadInput;
  }
  if (auto problem = landing::write_grey_png(out_file, camera->width(), camera->height(), image.data())) {
    std::fprintf(stderr, "alight render: %s\n", problem->c_str());
    return kExitBadInput;
  }
  return kExitOk;
} catch (const std::exception& e) {
  std::fprintf(stderr, "alight render: %s\n", e.what());
  return kExitBadInput;
}

}  // namespace sim_camera

ALIGHT_PLUGIN("render", "1.0")
ALIGHT_PLUGIN_COMMANDS(ALIGHT_COMMAND("render",
                                      "render one camera frame of the pad from a pose (PNG)",
                                      &sim_camera::render_main))
