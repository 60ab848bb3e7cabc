// The simulated world's costs (drivers/sim models, no framework):
//   build/release/bin/sim_bench --benchmark_min_time=0.2
// A world step must stay well under 10 µs so that the closed loop runs at
// ≥ 50× real time (docs/sim.md, "Speed").

#include <sim/hover_controller.hpp>
#include <sim/imu_model.hpp>
#include <sim/ptu_model.hpp>
#include <sim/vehicle_model.hpp>
#include <sim/wind_model.hpp>

#include <benchmark/benchmark.h>

namespace {

constexpr double kDt = 0.005;  // the world's period in graphs/sim_world.xml

sim::WindParams strong_wind() {
  return sim::WindParams{.mean_speed = sim::kmh_to_mps(30),
                         .from_direction = sim::deg_to_rad(200),
                         .turbulence_w20 = sim::kmh_to_mps(30),
                         .gust_peak_speed = sim::kmh_to_mps(45)};
}

/// One world step in the air: the vehicle (one RK4 substep) and the wind.
void BM_WorldStepAirborne(benchmark::State& state) {
  sim::VehicleModel heli{sim::VehicleParams{}};
  heli.reset_airborne(Eigen::Vector3d(-15, 0, -8), 0);
  sim::WindModel wind(strong_wind(), 1);
  sim::VehicleCommand c;
  c.pitch = 0.02;
  c.roll = -0.01;
  for (auto _ : state) {
    heli.step(kDt, c, wind.wind_n());
    wind.step(kDt, 8.0, heli.state().v_n);
    if (heli.state().p_n.norm() > 1e4) heli.reset_airborne(Eigen::Vector3d(-15, 0, -8), 0);
    benchmark::DoNotOptimize(heli.state().p_n);
  }
}
BENCHMARK(BM_WorldStepAirborne);

/// One world step on the skids (1 ms contact substeps: five RK4 substeps).
void BM_WorldStepOnGround(benchmark::State& state) {
  sim::VehicleModel heli{sim::VehicleParams{}};
  heli.reset_on_ground(0, 0, 0);
  sim::WindModel wind(strong_wind(), 1);
  sim::VehicleCommand c;
  c.throttle = 0.3;
  for (auto _ : state) {
    heli.step(kDt, c, wind.wind_n());
    wind.step(kDt, 0.7, heli.state().v_n);
    benchmark::DoNotOptimize(heli.state().p_n);
  }
}
BENCHMARK(BM_WorldStepOnGround);

void BM_WindStep(benchmark::State& state) {
  sim::WindModel wind(strong_wind(), 1);
  for (auto _ : state) benchmark::DoNotOptimize(wind.step(kDt, 8.0, Eigen::Vector3d::Zero()));
}
BENCHMARK(BM_WindStep);

void BM_GyroSample(benchmark::State& state) {
  sim::ImuSensorModel gyro(sim::tactical_gyro(), 1);
  const Eigen::Vector3d w(0.01, -0.02, 0.03);
  for (auto _ : state) benchmark::DoNotOptimize(gyro.sample(w, kDt));
}
BENCHMARK(BM_GyroSample);

/// One PTU stage period (10 ms) while slewing.
void BM_PtuAdvance10ms(benchmark::State& state) {
  sim::PtuModel ptu(sim::PtuParams{}, 0, 0);
  double t = 0;
  int k = 0;
  for (auto _ : state) {
    if (k++ % 50 == 0) ptu.command(t, (k / 50) % 2 ? 1.0 : -1.0, 0.5);
    t += 0.01;
    ptu.advance(t);
    benchmark::DoNotOptimize(ptu.pan().position);
  }
}
BENCHMARK(BM_PtuAdvance10ms);

/// One simulated second of the closed loop's models: world 200 Hz, gyro
/// 200 Hz, accelerometer 66 Hz, PTU 100 Hz, hover 50 Hz.
void BM_ClosedLoopSimulatedSecond(benchmark::State& state) {
  sim::VehicleModel heli{sim::VehicleParams{}};
  heli.reset_airborne(Eigen::Vector3d(-15, 0, -8), 0);
  sim::WindModel wind(strong_wind(), 1);
  sim::HoverController hover{sim::HoverParams{}};
  sim::ImuSensorModel gyro(sim::tactical_gyro(), 2), accel(sim::tactical_accel(), 3);
  sim::PtuModel ptu(sim::PtuParams{}, 0, 0.5);
  sim::VehicleCommand c;
  double t = 0;
  for (auto _ : state) {
    for (int k = 0; k < 200; ++k) {
      const sim::VehicleState& s = heli.state();
      if (k % 4 == 0) c = hover.update(4 * kDt, s.p_n, s.v_n, s.q_n_b);
      heli.step(kDt, c, wind.wind_n());
      wind.step(kDt, -heli.state().p_n.z(), heli.state().v_n);
      benchmark::DoNotOptimize(gyro.sample(heli.state().omega_b, kDt));
      if (k % 3 == 0)
        benchmark::DoNotOptimize(accel.sample(heli.outputs().specific_force_b, 1.0 / 66));
      t += kDt;
      if (k % 2 == 0) ptu.advance(t);
    }
  }
  state.counters["realtime_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ClosedLoopSimulatedSecond)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
