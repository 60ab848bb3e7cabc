// Speed of the simulated camera: one frame rendered and exposed, at several
// image sizes (docs/camera.md, docs/performance.md).
//
//   build/release/bin/bench_render --benchmark_min_time=0.05

#include <sim_camera/camera_pose.hpp>
#include <sim_camera/exposure_model.hpp>
#include <sim_camera/helicopter_shadow.hpp>
#include <sim_camera/motion_blur.hpp>
#include <sim_camera/pad_renderer.hpp>

#include <landing/camera_model.hpp>
#include <landing/pad.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

namespace {

using namespace sim_camera;

/// A camera of the default one's kind (45° horizontal field of view, the default
/// lens distortion) at another resolution.
landing::CameraModel camera_of_size(int width, int height) {
  const double f = (width / 2.0) / std::tan(22.5 * std::numbers::pi / 180);
  return landing::CameraModel::pinhole(width, height, f, f, (width - 1) / 2.0, (height - 1) / 2.0,
                                       {-0.08, 0.015, 0.0005, -0.0003, 0});
}

landing::Pad default_pad() {
  std::string error;
  auto pad = landing::Pad::load(ALIGHT_SOURCE_DIR "/pads/witas5.xml", error);
  if (!pad) {
    std::fprintf(stderr, "%s\n", error.c_str());
    std::exit(1);
  }
  return *pad;
}

/// The common case: 6 m from the pad centre, 30° off the vertical, the pad
/// filling a good part of the frame over grass; noise on, no blur, no shadow.
void BM_Render(benchmark::State& state, int width, int height) {
  const PadRenderer renderer(camera_of_size(width, height), default_pad(), Scene{});
  const CameraPose pose = CameraPose::looking_at({0, -3.0, 5.2}, {0, 0, 0});
  std::vector<float> radiance(static_cast<size_t>(width) * height);
  std::vector<uint8_t> image(radiance.size());
  const SensorModel sensor;
  uint64_t frame = 0;
  for (auto _ : state) {
    renderer.render(std::span<const CameraPose>(&pose, 1), nullptr, radiance);
    expose(radiance, sensor, Exposure{}, ++frame, image);
    benchmark::DoNotOptimize(image.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(radiance.size()));
}

/// Low over the pad (2.5 m), the helicopter's shadow falling across it.
void BM_RenderShadow(benchmark::State& state) {
  const PadRenderer renderer(camera_of_size(384, 288), default_pad(), Scene{});
  const Eigen::Vector3d body_p(0.3, -0.5, 3.0);
  const CameraPose pose =
      CameraPose::looking_at(body_p - Eigen::Vector3d(0, 0, 0.5), {0.3, 0.2, 0});
  Eigen::Matrix3d R_p_b;  // nose north, FRD: x north, y east, z down
  R_p_b << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  const ShadowCaster shadow(Silhouette::helicopter(), R_p_b, body_p,
                            renderer.scene().lighting.to_sun_p());
  std::vector<float> radiance(384 * 288);
  std::vector<uint8_t> image(radiance.size());
  uint64_t frame = 0;
  for (auto _ : state) {
    renderer.render(std::span<const CameraPose>(&pose, 1), &shadow, radiance);
    expose(radiance, SensorModel{}, Exposure{}, ++frame, image);
    benchmark::DoNotOptimize(image.data());
  }
}

/// Motion blur with eight sub-exposures.
void BM_RenderBlur8(benchmark::State& state) {
  const PadRenderer renderer(camera_of_size(384, 288), default_pad(), Scene{});
  std::vector<CameraPose> poses;
  for (int i = 0; i < 8; ++i)
    poses.push_back(CameraPose::looking_at({0.01 * i, -3.0, 5.2}, {0, 0, 0}));
  std::vector<float> radiance(384 * 288);
  std::vector<uint8_t> image(radiance.size());
  uint64_t frame = 0;
  for (auto _ : state) {
    renderer.render(poses, nullptr, radiance);
    expose(radiance, SensorModel{}, Exposure{}, ++frame, image);
    benchmark::DoNotOptimize(image.data());
  }
}

/// What the camera stage does for one frame: render, smear along the plan's
/// streaks, expose.
struct StreakedFrame {
  std::vector<float> radiance = std::vector<float>(384 * 288), scratch;
  std::vector<uint8_t> image = std::vector<uint8_t>(384 * 288);
  uint64_t frame = 0;
  void operator()(const PadRenderer& renderer, const CameraPose& pose, const ShadowCaster* shadow,
                  const ExposurePlan& plan) {
    renderer.render(std::span<const CameraPose>(&pose, 1), shadow, radiance);
    blur_streaks(radiance, 384, 288, plan, scratch);
    expose(radiance, SensorModel{}, Exposure{}, ++frame, image);
    benchmark::DoNotOptimize(image.data());
  }
};

/// The same motion (7 cm across the exposure, 6.2 px) as one frame smeared
/// along it: what the camera stage does when the image moves alike.
void BM_RenderStreak(benchmark::State& state) {
  const PadRenderer renderer(camera_of_size(384, 288), default_pad(), Scene{});
  const CameraPose mid = CameraPose::looking_at({0.035, -3.0, 5.2}, {0, 0, 0});
  ExposurePlan plan;
  plan.poses = {mid};
  plan.tiles = 1;
  plan.streaks = {Eigen::Vector2d(6.2, 0.0)};
  StreakedFrame frame;
  for (auto _ : state) frame(renderer, mid, nullptr, plan);
}

/// The smear alone, as in wind (the vehicle rocking): a rendered frame
/// streaked over 32 × 32 tiles by a motion that turns about the image centre
/// and grows from 2 to 6 px across it.
void BM_Streaks(benchmark::State& state) {
  const PadRenderer renderer(camera_of_size(384, 288), default_pad(), Scene{});
  const std::vector<float> still = renderer.render(CameraPose::looking_at({0, -3.0, 5.2}, {0, 0, 0}));
  ExposurePlan plan;
  plan.tiles = 32;
  for (int j = 0; j < plan.tiles; ++j)
    for (int i = 0; i < plan.tiles; ++i) {
      const double x = (i + 0.5) / plan.tiles - 0.5, y = (j + 0.5) / plan.tiles - 0.5;
      plan.streaks.emplace_back(2 + 8 * std::abs(y), 1 - 8 * x);
    }
  std::vector<float> image, scratch;
  for (auto _ : state) {
    image = still;
    blur_streaks(image, 384, 288, plan, scratch);
    benchmark::DoNotOptimize(image.data());
    benchmark::ClobberMemory();
  }
}

/// A landing's frames in the main job's proportions: the camera (0.5 m under
/// the body) from 15 m out and 8 m up straight in to 5 m over the pad (half of
/// the frames), then down to 0.8 m (the other half), looking at the pad
/// centre, the helicopter's shadow cast by a 45° sun, a streak of 3 px and the
/// noise on every frame. One iteration is the 40 frames (items: frames).
void BM_RenderLanding(benchmark::State& state) {
  const PadRenderer renderer(camera_of_size(384, 288), default_pad(), Scene{});
  Eigen::Matrix3d R_p_b;  // nose north, FRD: x north, y east, z down
  R_p_b << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  std::vector<CameraPose> poses;
  std::vector<ShadowCaster> shadows;
  constexpr int kFrames = 40;
  for (int i = 0; i < kFrames; ++i) {
    const int half = kFrames / 2;
    const double f = (i % half) / (half - 1.0);  // 0 … 1 on the way in, then on the way down
    const Eigen::Vector3d camera = i < half ? Eigen::Vector3d(0, -15 * (1 - f), 8 - 3 * f)
                                            : Eigen::Vector3d(0, 0, 5 - 4.2 * f);
    poses.push_back(CameraPose::looking_at(camera, {0, 0.01, 0}));
    shadows.emplace_back(Silhouette::helicopter(), R_p_b, camera + Eigen::Vector3d(0, 0, 0.5),
                         renderer.scene().lighting.to_sun_p());
  }
  ExposurePlan plan;
  plan.tiles = 1;
  plan.streaks = {Eigen::Vector2d(2.4, 1.8)};
  StreakedFrame frame;
  for (auto _ : state)
    for (int i = 0; i < kFrames; ++i) frame(renderer, poses[i], &shadows[i], plan);
  state.SetItemsProcessed(state.iterations() * kFrames);  // frames per second
}

}  // namespace

int main(int argc, char** argv) {
  for (auto [w, h] : {std::pair{384, 288}, {640, 480}, {1280, 720}, {1920, 1080}})
    benchmark::RegisterBenchmark(
        ("BM_Render/" + std::to_string(w) + "x" + std::to_string(h)).c_str(),
        [w = w, h = h](benchmark::State& s) { BM_Render(s, w, h); })
        ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_RenderShadow/384x288", BM_RenderShadow)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_RenderBlur8/384x288", BM_RenderBlur8)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_RenderStreak/384x288", BM_RenderStreak)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_Streaks/384x288", BM_Streaks)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_RenderLanding/384x288", BM_RenderLanding)
      ->Unit(benchmark::kMillisecond);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
