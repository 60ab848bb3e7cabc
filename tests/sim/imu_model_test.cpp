// The IMU error model: noise density and bias random walk by Allan variance,
// turn-on errors, quantisation and range.

#include <sim/imu_model.hpp>
#include <sim/units.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using sim::ImuErrorParams;
using sim::ImuSensorModel;

/// Only the stochastic terms of `p`: no turn-on errors, quantisation or range.
ImuErrorParams noise_only(const ImuErrorParams& p) {
  ImuErrorParams q;
  q.noise_density = p.noise_density;
  q.bias_random_walk = p.bias_random_walk;
  return q;
}

struct AllanFit {
  double noise_density = 0, bias_random_walk = 0;
};

/// Fits σ²(τ) = N²/τ + K²τ/3 to the overlapping Allan variance of each axis of
/// `samples` (spacing dt) at octave-spaced τ, weighting each point by the
/// inverse variance of its estimate (≈ σ⁴ τ / T).
AllanFit fit_allan(const std::vector<std::vector<double>>& samples, double dt) {
  const size_t n = samples[0].size();
  double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
  for (size_t m = 1; 2 * m < n / 50; m *= 2) {  // at least 50 clusters
    const double tau = static_cast<double>(m) * dt;
    for (const auto& axis : samples) {
      const double avar = sim::allan_variance(axis.data(), n, m);
      const double weight = 1.0 / (avar * avar * tau);
      const double x1 = 1 / tau, x2 = tau / 3;
      a11 += weight * x1 * x1;
      a12 += weight * x1 * x2;
      a22 += weight * x2 * x2;
      b1 += weight * x1 * avar;
      b2 += weight * x2 * avar;
    }
  }
  const double det = a11 * a22 - a12 * a12;
  const double n2 = (a22 * b1 - a12 * b2) / det, k2 = (a11 * b2 - a12 * b1) / det;
  return {std::sqrt(std::max(n2, 0.0)), std::sqrt(std::max(k2, 0.0))};
}

std::vector<std::vector<double>> record(ImuSensorModel& sensor, size_t n, double dt) {
  std::vector<std::vector<double>> axes(3, std::vector<double>(n));
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d y = sensor.sample(Eigen::Vector3d::Zero(), dt);
    for (int i = 0; i < 3; ++i) axes[i][k] = y(i);
  }
  return axes;
}

constexpr double kStatTolerance = 0.10;  // relative, as the settings are given

TEST(ImuModel, AllanVarianceOfTheGyroRecoversItsNoiseDensityAndBiasRandomWalk) {
  // The default gyro: ARW 0.3 deg/√h, bias random walk 3 deg/h/√h; they cross
  // over at τ ≈ 600 s, so sample slowly (the model is rate-independent) and long.
  const ImuErrorParams p = noise_only(sim::tactical_gyro());
  ImuSensorModel gyro(p, 11);
  const double dt = 1.0;
  const AllanFit fit = fit_allan(record(gyro, 2'000'000, dt), dt);
  EXPECT_NEAR(fit.noise_density, p.noise_density, kStatTolerance * p.noise_density);
  EXPECT_NEAR(fit.bias_random_walk, p.bias_random_walk, kStatTolerance * p.bias_random_walk);
}

TEST(ImuModel, AllanVarianceOfTheAccelerometerRecoversItsNoiseDensityAndBiasRandomWalk) {
  const ImuErrorParams p = noise_only(sim::tactical_accel());
  ImuSensorModel accel(p, 12);
  const double dt = 1.0 / 66;
  const AllanFit fit = fit_allan(record(accel, 1'000'000, dt), dt);
  EXPECT_NEAR(fit.noise_density, p.noise_density, kStatTolerance * p.noise_density);
  EXPECT_NEAR(fit.bias_random_walk, p.bias_random_walk, kStatTolerance * p.bias_random_walk);
}

TEST(ImuModel, NoiseAtTheGyroRateHasTheDensityOfItsSetting) {
  // At 200 Hz a sample's σ is N/√dt: 0.3 deg/√h → 0.0707 deg/s.
  constexpr double kTolerance = 0.02;  // relative; 3 × 100 000 samples
  ImuErrorParams p;
  p.noise_density = sim::deg_per_root_hour_to_si(0.3);
  ImuSensorModel gyro(p, 5);
  const double dt = 0.005;
  double sum2 = 0;
  const int n = 100000;
  for (int k = 0; k < n; ++k) sum2 += gyro.sample(Eigen::Vector3d::Zero(), dt).squaredNorm();
  const double sigma = std::sqrt(sum2 / (3.0 * n));
  EXPECT_NEAR(sigma, sim::deg_to_rad(0.3 / 60) / std::sqrt(dt), kTolerance * sigma);
  EXPECT_NEAR(sim::rad_to_deg(sigma), 0.0707, 0.002);
}

TEST(ImuModel, TurnOnErrorsAreFixedPerSeedAndHaveTheirSpread) {
  const ImuErrorParams p = sim::tactical_accel();
  ImuSensorModel a(p, 9), b(p, 9), c(p, 10);
  EXPECT_EQ(a.turn_on_bias(), b.turn_on_bias());
  EXPECT_EQ(a.error_matrix(), b.error_matrix());
  EXPECT_NE(a.turn_on_bias(), c.turn_on_bias());
  // Across many units: σ of the bias, the scale factors and the misalignments.
  double bias2 = 0, scale2 = 0, misalign2 = 0;
  const int units = 2000;
  for (int s = 0; s < units; ++s) {
    ImuSensorModel u(p, 1000 + s);
    bias2 += u.turn_on_bias().squaredNorm();
    const Eigen::Matrix3d E = u.error_matrix() - Eigen::Matrix3d::Identity();
    scale2 += E.diagonal().squaredNorm();
    misalign2 += E.squaredNorm() - E.diagonal().squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(bias2 / (3 * units)), p.bias_sigma, kStatTolerance * p.bias_sigma);
  EXPECT_NEAR(std::sqrt(scale2 / (3 * units)), p.scale_factor_sigma,
              kStatTolerance * p.scale_factor_sigma);
  EXPECT_NEAR(std::sqrt(misalign2 / (6 * units)), p.misalignment_sigma,
              kStatTolerance * p.misalignment_sigma);
}

TEST(ImuModel, AStaticInputReadsScaledMisalignedAndBiased) {
  ImuErrorParams p = sim::tactical_accel();
  p.noise_density = 0;
  p.bias_random_walk = 0;
  p.resolution = 0;
  ImuSensorModel accel(p, 21);
  const Eigen::Vector3d f(0.3, -0.2, -sim::kGravity);
  const Eigen::Vector3d y = accel.sample(f, 0.015);
  EXPECT_LT((y - (accel.error_matrix() * f + accel.turn_on_bias())).norm(), 1e-12);
  EXPECT_GT((y - f).norm(), 1e-4);  // the errors are there
}

TEST(ImuModel, OutputIsQuantisedToWholeStepsAndClampedToItsRange) {
  const ImuErrorParams p = sim::tactical_gyro();
  ImuSensorModel gyro(p, 2);
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector3d y = gyro.sample(Eigen::Vector3d(0.1 * k / 1000.0, -0.3, 1.0), 0.005);
    for (int i = 0; i < 3; ++i) {
      const double steps = y(i) / p.resolution;
      ASSERT_NEAR(steps, std::round(steps), 1e-6) << y(i);
    }
  }
  const Eigen::Vector3d big = gyro.sample(Eigen::Vector3d(10, -10, 0), 0.005);  // beyond ±300 deg/s
  EXPECT_EQ(big.x(), p.range);
  EXPECT_EQ(big.y(), -p.range);
}

TEST(ImuModel, UnitConversionsMatchTheDataSheetDefinitions) {
  // 1 deg/√h: after one hour the angle error has σ = 1 deg.
  EXPECT_NEAR(sim::deg_per_root_hour_to_si(1.0) * std::sqrt(3600.0), sim::deg_to_rad(1.0), 1e-15);
  // 1 m/s/√h: after one hour the velocity error has σ = 1 m/s.
  EXPECT_NEAR(sim::mps_per_root_hour_to_si(1.0) * std::sqrt(3600.0), 1.0, 1e-15);
  // 1 deg/h/√h: after one hour the bias has walked σ = 1 deg/h.
  EXPECT_NEAR(sim::deg_per_hour_root_hour_to_si(1.0) * std::sqrt(3600.0),
              sim::deg_per_hour_to_si(1.0), 1e-18);
  EXPECT_NEAR(sim::milli_g_per_root_hour_to_si(1.0) * std::sqrt(3600.0), sim::milli_g_to_si(1.0),
              1e-15);
}

TEST(ImuModel, RejectsNegativeParameters) {
  ImuErrorParams p;
  p.noise_density = -1;
  EXPECT_THROW(ImuSensorModel(p, 1), std::invalid_argument);
}

}  // namespace
