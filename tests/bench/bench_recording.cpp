// What the onboard recorder costs and how fast a replay runs (docs/recording.md), side by
// side in one run: the landing graph in realtime without a recording, then the same run
// recording its 20 Hz images and every IMU and pan/tilt sample (the recorder thread's CPU
// time, the disk rate, the deadline misses of both); then the recording replayed under the
// sim clock (recorded seconds per second of wall time). docs/performance.md quotes them.
//
//   build/release/bin/bench_recording

#include <alight/runtime.hpp>

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

constexpr double kFlightSeconds = 15.0;
constexpr const char* kLanding = ALIGHT_SOURCE_DIR "/graphs/sim_landing.xml";
const std::vector<std::string> kSensors = {"camera.image", "gyro.imu", "accel.imu", "ptu.state"};

std::string recording_file() {
  return (std::filesystem::temp_directory_path() / "bench_recording.mcap").string();
}

alight::LoadOptions options() {
  alight::LoadOptions o;
  o.plugin_dirs = {ALIGHT_PLUGIN_DIR};
  o.default_plugin_dirs = false;
  return o;
}

nlohmann::json run(const alight::LoadOptions& load, alight::RunOptions run) {
  std::vector<alight::Problem> problems;
  auto g = alight::Graph::load(kLanding, load, problems);
  if (!g) {
    alight::print_problems(problems);
    std::abort();
  }
  run.print_summary = false;
  run.handle_signals = false;
  return nlohmann::json::parse(g->run(run).report_json);
}

uint64_t deadline_misses(const nlohmann::json& report) {
  uint64_t n = 0;
  for (const auto& s : report["stages"]) n += s["deadline_misses"].get<uint64_t>();
  return n;
}

void BM_LandingRealtime(benchmark::State& state) {
  const bool record = state.range(0) != 0;
  alight::LoadOptions load = options();
  if (record) load.record_file = recording_file(), load.record_ports = kSensors;
  nlohmann::json report;
  for (auto _ : state)
    report = run(load, {.clock = alight::ClockKind::kRealtime,
                        .duration_s = kFlightSeconds,
                        .realtime_priorities = false,
                        .dds = false});
  state.counters["deadline_misses"] = static_cast<double>(deadline_misses(report));
  if (!record) return;
  const auto& r = report["recording"];
  uint64_t dropped = 0;
  for (const auto& p : r["ports"]) dropped += p["dropped"].get<uint64_t>();
  state.counters["recorder_cpu_pct_of_core"] = 100.0 * r["cpu_s"].get<double>() / kFlightSeconds;
  state.counters["disk_MB_per_s"] = r["bytes"].get<double>() * 1e-6 / kFlightSeconds;
  state.counters["messages"] = r["messages"].get<double>();
  state.counters["dropped"] = static_cast<double>(dropped);
}
BENCHMARK(BM_LandingRealtime)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);

void BM_LandingReplay(benchmark::State& state) {
  std::string error;
  auto recording = alight::Recording::open({recording_file()}, error);
  if (!recording) {
    state.SkipWithError(error.c_str());
    return;
  }
  alight::LoadOptions load = options();
  load.replayed_ports = recording->ports({"camera", "gyro", "accel", "ptu"});
  double wall_s = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    run(load, {.clock = alight::ClockKind::kSim,
               .duration_s = recording->duration_s(),
               .dds = false,
               .replay = recording});
    wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  state.counters["times_real_time"] = recording->duration_s() / wall_s;
}
BENCHMARK(BM_LandingReplay)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
