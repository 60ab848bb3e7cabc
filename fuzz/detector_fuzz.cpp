// Images into the vision pipeline (plugins/vision): PadDetector::detect on
// 96 x 72 frames of a small camera with lens distortion, the project's pad.
// Input: the frame's grey levels, row by row (a shorter input repeats to fill
// the frame). Each frame is detected twice: the second time in the tracking
// window the first one left, when it found the pad.

#include <vision/pad_detector.hpp>

#include <cstdlib>
#include <vector>

namespace {

constexpr int kWidth = 96, kHeight = 72;

landing::vision::PadDetector& detector() {
  static landing::vision::PadDetector d = [] {
    std::string error;
    const auto pad = landing::Pad::load(ALIGHT_SOURCE_DIR "/pads/witas5.xml", error);
    if (!pad) std::abort();
    const auto camera =
        landing::CameraModel::pinhole(kWidth, kHeight, 90, 90, 47.5, 35.5, {-0.12, 0.03, 0.001, -0.001, 0});
    return landing::vision::PadDetector(camera, *pad);
  }();
  return d;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static std::vector<uint8_t> pixels(kWidth * kHeight);
  for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = data[i % size];
  landing::vision::GreyView view{pixels.data(), kWidth, kHeight, kWidth};
  landing::vision::PadDetector& d = detector();
  d.reset();
  d.detect(view);
  d.detect(view);
  return 0;
}
