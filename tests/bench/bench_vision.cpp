// Speed of the whole vision pipeline, image → pad pose, on synthetic frames:
// BM_Alight/<W>x<H>. One core; the detector keeps its state between frames as
// in flight (the pattern's threshold carries over).
//
//   build/release/bin/bench_vision --benchmark_min_time=0.5

#include "synthetic_image.hpp"

#include <vision/pad_detector.hpp>

#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace {

struct Frames {
  landing::CameraModel camera;
  std::vector<cv::Mat> images;
};

Frames make_frames(const landing::Pad& pad, int width, int height) {
  Frames f{synth::scaled_camera(width, height), {}};
  const double deg = M_PI / 180;
  int seed = 1;
  for (double d : {3.0, 6.0, 10.0, 16.0})
    for (double el : {40.0, 65.0, 85.0}) {
      synth::Scene scene;
      scene.seed = seed++;
      f.images.push_back(
          synth::render(f.camera, pad, synth::look_at(d, el * deg, (17 + 40 * seed) * deg), scene));
    }
  return f;
}

void run(benchmark::State& state, const landing::Pad* pad, int width, int height) {
  const Frames frames = make_frames(*pad, width, height);
  landing::vision::PadDetector detector(frames.camera, *pad);
  size_t i = 0, found = 0, n = 0;
  for (auto _ : state) {
    const cv::Mat& img = frames.images[i++ % frames.images.size()];
    auto r = detector.detect({img.data, img.cols, img.rows, static_cast<ptrdiff_t>(img.step)});
    benchmark::DoNotOptimize(r);
    found += r.found;
    ++n;
  }
  state.counters["found"] = n ? static_cast<double>(found) / n : 0;
  state.counters["px"] = static_cast<double>(width) * height;
}

}  // namespace

int main(int argc, char** argv) {
  std::string error;
  static auto pad = landing::Pad::load(landing::Pad::default_path(), error);
  if (!pad) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 1;
  }
  for (auto [w, h] : {std::pair{384, 288}, {640, 480}, {1280, 720}, {1920, 1080}}) {
    const std::string name = "BM_Alight/" + std::to_string(w) + "x" + std::to_string(h);
    benchmark::RegisterBenchmark(name.c_str(), run, &*pad, w, h)->Unit(benchmark::kMillisecond);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
