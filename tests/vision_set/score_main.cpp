// Scores the pad detector on the independent image set (docs/vision.md,
// "Images alight did not make"):
//
//   build/release/bin/vision_set_score [--set DIR] [--mode paper|full] [--failures]
//
// prints a Markdown table per class of image; --failures lists every image
// missed in scope, falsely detected or grossly wrong, with the reason or errors
// (see them with `alight detect --debug-out`).

#include "scorer.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
  std::string folder = VISION_SET_DIR;
  landing::vision::DetectorOptions options;
  bool failures = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--set" && i + 1 < argc) {
      folder = argv[++i];
    } else if (a == "--mode" && i + 1 < argc) {
      options.mode = std::string(argv[++i]) == "paper" ? landing::vision::DetectorMode::kPaper
                                                       : landing::vision::DetectorMode::kFull;
    } else if (a == "--failures") {
      failures = true;
    } else if (a == "--option" && i + 1 < argc) {
      // A detector option for a study: NAME=VALUE.
      const std::string kv = argv[++i];
      const size_t eq = kv.find('=');
      const std::string name = kv.substr(0, eq);
      const double v = std::atof(kv.substr(eq + 1).c_str());
      if (name == "denoise_snr") options.denoise_snr = v;
      else if (name == "verify") options.verify = v != 0;
      else if (name == "tilt_decisive") options.tilt_decisive = v;
      else if (name == "tilt_separation_px") options.tilt_separation_px = v;
      else if (name == "min_edge_strength") options.contours.min_edge_strength = v;
      else if (name == "max_rms_px") options.identify.max_rms_px = v;
      else if (name == "max_rms_whitened") options.identify.max_rms_whitened = v;
      else if (name == "edge_offset") options.edge_offset = v != 0;
      else if (name == "contour_levels") options.contour_levels = v != 0;
      else if (name == "verify_share") options.verify_share = v;
      else if (name == "max_residual") options.fit.max_residual = v;
      else if (name == "max_position_sigma") options.max_position_sigma = v;
      else {
        std::fprintf(stderr, "vision_set_score: no option %s\n", name.c_str());
        return 2;
      }
    } else {
      std::fprintf(stderr, "usage: vision_set_score [--set DIR] [--mode paper|full] [--failures] [--option NAME=VALUE]...\n");
      return 2;
    }
  }
  std::string error;
  const auto entries = vision_set::read_manifest(folder, error);
  if (!entries) {
    std::fprintf(stderr, "vision_set_score: %s\n", error.c_str());
    return 1;
  }
  const auto outcomes = vision_set::score(folder, *entries, options, error);
  if (!error.empty()) {
    std::fprintf(stderr, "vision_set_score: %s\n", error.c_str());
    return 1;
  }
  std::printf("%s", vision_set::table(outcomes).c_str());
  if (failures)
    for (const auto& o : outcomes) {
      const bool missed = o.entry.in_scope && !o.found, false_detection = !o.entry.positive && o.found;
      if (!missed && !false_detection && !o.gross) continue;
      std::printf("%s %s %s", o.entry.file.c_str(), o.entry.camera.c_str(),
                  missed ? "MISSED" : false_detection ? "FALSE" : "GROSS");
      if (o.found)
        std::printf(" triplet %d position %.2f %% attitude %.2f deg", o.triplet,
                    100 * o.position_error, o.attitude_error);
      else
        std::printf(" (%s)", o.reason.c_str());
      std::printf(" range %.1f m [", o.entry.range_m);
      for (const auto& c : o.entry.classes) std::printf(" %s", c.c_str());
      std::printf(" ]\n");
    }
  return 0;
}
