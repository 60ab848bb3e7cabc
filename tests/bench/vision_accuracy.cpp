// Accuracy of the vision pipeline on synthetic frames over the landing
// envelope (1–20 m, elevations 25–90°, all azimuths), for docs/vision.md.
//
//   build/release/bin/vision_accuracy [--mode paper|full] [--size WxH] [--verbose] [--random N]
//                                     [--noise SIGMA] [--blur SIGMA_PX]
//
// --random N: N random viewpoints instead (range log-uniform in 1–20 m,
// elevation 25–90°, any azimuth and roll, the pad anywhere in the image).

#include "pose_grid.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <random>
#include <string>

int main(int argc, char** argv) {
  landing::vision::DetectorOptions options;
  int width = 384, height = 288;
  bool verbose = false;
  int random = 0;
  double noise = 2.0, blur = 0.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--mode" && i + 1 < argc) {
      const std::string m = argv[++i];
      options.mode = m == "paper" ? landing::vision::DetectorMode::kPaper
                                  : landing::vision::DetectorMode::kFull;
    } else if (a == "--size" && i + 1 < argc) {
      if (std::sscanf(argv[++i], "%dx%d", &width, &height) != 2) return 2;
    } else if (a == "--noise" && i + 1 < argc) {
      noise = std::atof(argv[++i]);
    } else if (a == "--blur" && i + 1 < argc) {
      blur = std::atof(argv[++i]);
    } else if (a == "--random" && i + 1 < argc) {
      random = std::atoi(argv[++i]);
    } else if (a == "--no-verify") {
      options.verify = false;
    } else if (a == "--no-contour-levels") {
      options.contour_levels = false;
    } else if (a == "--verbose") {
      verbose = true;
    } else {
      std::fprintf(stderr, "usage: vision_accuracy [--mode paper|full] [--size WxH] [--verbose] [--random N] [--noise S] [--blur S]\n");
      return 2;
    }
  }
  std::string error;
  auto pad = landing::Pad::load(landing::Pad::default_path(), error);
  if (!pad) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  const auto camera = synth::scaled_camera(width, height);
  const double deg = std::numbers::pi / 180;
  std::vector<double> azimuths;
  for (int a = 0; a < 360; a += 30) azimuths.push_back((a + 7) * deg);
  const std::vector<double> distances{1, 1.5, 2, 3, 4, 5, 7, 10, 14, 20};
  const std::vector<double> elevations{25 * deg, 35 * deg, 45 * deg, 60 * deg, 75 * deg, 90 * deg};
  synth::Scene scene;
  scene.noise = noise;
  scene.blur_sigma = blur;
  if (random > 0) {
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<synth::Viewpoint> views;
    std::vector<Eigen::Vector3d> targets;
    int found = 0, in_view = 0, wrong = 0;
    std::vector<double> pos, att;
    landing::vision::PadDetector detector(camera, *pad, options);
    for (int i = 0; i < random; ++i) {
      const double d = std::exp(std::log(1.0) + u(rng) * (std::log(20.0) - std::log(1.0)));
      const double el = (25 + 65 * u(rng)) * deg, az = 2 * std::numbers::pi * u(rng),
                   roll = 2 * std::numbers::pi * u(rng);
      // Aim somewhere within ±35 % of the field of view of the pad centre.
      const double half = 0.5 * camera.width() / camera.fx();
      const Eigen::Vector3d target((2 * u(rng) - 1) * 0.35 * half * d,
                                   (2 * u(rng) - 1) * 0.35 * half * d, 0);
      const auto truth = synth::look_at(d, el, az, roll, target);
      synth::Scene s = scene;
      s.seed = 1000 + i;
      const cv::Mat img = synth::render(camera, *pad, truth, s);
      bool whole = false;
      for (int k = 0; k < 5; ++k) whole = whole || synth::triplet_in_view(camera, *pad, truth, k);
      detector.reset();
      const auto r = detector.detect(synth::view(img));
      in_view += whole;
      if (!r.found) {
        if (whole && verbose)
          std::printf("   missed d %.2f el %.0f az %.0f roll %.0f\n", d, el / deg, az / deg,
                      roll / deg);
        continue;
      }
      found += whole;
      const double p = (r.pose.pose.camera_position() - truth.camera_position()).norm() / d;
      const double a = synth::rotation_error(r.pose.pose.R(), truth.R());
      if (p > 0.1 || a > 5 * deg) {
        ++wrong;
        if (verbose)
          std::printf("   WRONG d %.2f el %.0f az %.0f roll %.0f\n", d, el / deg, az / deg,
                      roll / deg);
      }
      pos.push_back(p);
      att.push_back(a);
    }
    std::printf(
        "random: %d views, %d with a whole triplet, detected %.1f %%, %d wrong, position error "
        "median %.3f %% "
        "p95 %.3f %%, attitude median %.3f° p95 %.3f°\n",
        random, in_view, 100.0 * found / std::max(in_view, 1), wrong,
        100 * synth::quantile(pos, 0.5), 100 * synth::quantile(pos, 0.95),
        synth::quantile(att, 0.5) / deg, synth::quantile(att, 0.95) / deg);
    return 0;
  }
  std::printf("%-8s %-6s %6s %6s %8s %10s %10s %9s %9s\n", "dist_m", "cases", "inview", "found",
              "wrong", "med_pos_%", "p95_pos_%", "med_att", "p95_att");
  std::vector<synth::Outcome> all;
  for (double d : distances) {
    std::vector<synth::Outcome> out;
    const auto s =
        synth::evaluate(camera, *pad, synth::grid({d}, elevations, azimuths), options, scene, &out);
    std::printf("%-8.1f %-6d %6d %6d %8d %10.3f %10.3f %9.3f %9.3f", d, s.cases, s.in_view,
                s.found_in_view, s.wrong, 100 * s.median_position, 100 * s.p95_position,
                s.median_attitude / deg, s.p95_attitude / deg);
    for (const auto& [reason, n] : s.refused) std::printf("  refused (%s): %d", reason.c_str(), n);
    std::printf("\n");
    if (verbose)
      for (const auto& o : out)
        std::printf(
            "   d %.1f el %.0f az %.0f view %d found %d k %d pos %.3f%% att %.3f rms %.3f%s\n",
            o.view.distance, o.view.elevation / deg, o.view.azimuth / deg, o.triplet_in_view,
            o.found, o.triplet, 100 * o.position_error, o.attitude_error / deg, o.rms_px,
            o.wrong ? " WRONG" : "");
    all.insert(all.end(), out.begin(), out.end());
  }
  std::vector<double> pos, att;
  int in_view = 0, found = 0, wrong = 0;
  for (const auto& o : all) {
    in_view += o.triplet_in_view;
    found += o.found && o.triplet_in_view;
    wrong += o.wrong;
    if (o.found) {
      pos.push_back(o.position_error);
      att.push_back(o.attitude_error);
    }
  }
  std::printf(
      "all: %zu cases, detection %.1f %% of %d in view, %d wrong, position error median %.3f %% "
      "p95 %.3f %%, "
      "attitude median %.3f° p95 %.3f°\n",
      all.size(), 100.0 * found / std::max(in_view, 1), in_view, wrong,
      100 * synth::quantile(pos, 0.5), 100 * synth::quantile(pos, 0.95),
      synth::quantile(att, 0.5) / deg, synth::quantile(att, 0.95) / deg);
  return 0;
}
