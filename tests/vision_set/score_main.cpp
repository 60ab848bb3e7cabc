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
    } else {
      std::fprintf(stderr, "usage: vision_set_score [--set DIR] [--mode paper|full] [--failures]\n");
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
