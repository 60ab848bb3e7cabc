#include <sim/imu_model.hpp>
#include <sim/units.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace sim {

ImuErrorParams gyro_errors(double arw, double bias, double bias_rw, double scale_ppm,
                           double misalign_mrad, double resolution, double range) {
  ImuErrorParams p;
  p.noise_density = deg_per_root_hour_to_si(arw);
  p.bias_sigma = deg_per_hour_to_si(bias);
  p.bias_random_walk = deg_per_hour_root_hour_to_si(bias_rw);
  p.scale_factor_sigma = scale_ppm * 1e-6;
  p.misalignment_sigma = misalign_mrad * 1e-3;
  p.resolution = deg_to_rad(resolution);
  p.range = deg_to_rad(range);
  return p;
}

ImuErrorParams accel_errors(double vrw, double bias, double bias_rw, double scale_ppm,
                            double misalign_mrad, double resolution, double range) {
  ImuErrorParams p;
  p.noise_density = mps_per_root_hour_to_si(vrw);
  p.bias_sigma = milli_g_to_si(bias);
  p.bias_random_walk = milli_g_per_root_hour_to_si(bias_rw);
  p.scale_factor_sigma = scale_ppm * 1e-6;
  p.misalignment_sigma = misalign_mrad * 1e-3;
  p.resolution = milli_g_to_si(resolution);
  p.range = range * kGravity;
  return p;
}

ImuErrorParams tactical_gyro() {
  using namespace tactical;
  return gyro_errors(kGyroArw, kGyroBias, kGyroBiasRw, kGyroScale, kGyroMisalign, kGyroResolution,
                     kGyroRange);
}

ImuErrorParams tactical_accel() {
  using namespace tactical;
  return accel_errors(kAccelVrw, kAccelBias, kAccelBiasRw, kAccelScale, kAccelMisalign,
                      kAccelResolution, kAccelRange);
}

ImuSensorModel::ImuSensorModel(const ImuErrorParams& p, uint64_t seed) : params_(p), rng_(seed) {
  if (p.noise_density < 0 || p.bias_sigma < 0 || p.bias_random_walk < 0 ||
      p.scale_factor_sigma < 0 || p.misalignment_sigma < 0 || p.resolution < 0 || p.range < 0)
    throw std::invalid_argument("IMU error parameters must not be negative");
  // Turn-on errors, always drawn in the same order so that one seed gives the
  // same sensor whichever terms are switched on.
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double n = normal_(rng_);
      error_matrix_(i, j) += i == j ? p.scale_factor_sigma * n : p.misalignment_sigma * n;
    }
  for (int i = 0; i < 3; ++i) turn_on_bias_(i) = p.bias_sigma * normal_(rng_);
}

Eigen::Vector3d ImuSensorModel::sample(const Eigen::Vector3d& truth, double dt) {
  const double white = params_.noise_density / std::sqrt(dt);
  const double walk = params_.bias_random_walk * std::sqrt(dt);
  Eigen::Vector3d y = error_matrix_ * truth + turn_on_bias_ + walk_;
  for (int i = 0; i < 3; ++i) {
    y(i) += white * normal_(rng_);
    walk_(i) += walk * normal_(rng_);
    if (params_.resolution > 0)
      y(i) = params_.resolution * std::nearbyint(y(i) / params_.resolution);
    if (params_.range > 0) y(i) = std::clamp(y(i), -params_.range, params_.range);
  }
  return y;
}

double allan_variance(const double* y, size_t n, size_t m) {
  if (m == 0 || 2 * m >= n) throw std::invalid_argument("allan_variance: need 1 ≤ m < size/2");
  // Cluster averages from a prefix sum; overlapping estimator
  //   σ²(τ) = 1/(2(n−2m+1)) Σ_k (ȳ_{k+m} − ȳ_k)², ȳ_k the mean of y[k..k+m).
  std::vector<double> sum(n + 1, 0.0);
  for (size_t i = 0; i < n; ++i) sum[i + 1] = sum[i] + y[i];
  const double inv_m = 1.0 / static_cast<double>(m);
  double acc = 0;
  const size_t count = n - 2 * m + 1;
  for (size_t k = 0; k < count; ++k) {
    const double a = (sum[k + m] - sum[k]) * inv_m;
    const double b = (sum[k + 2 * m] - sum[k + m]) * inv_m;
    acc += (b - a) * (b - a);
  }
  return acc / (2.0 * static_cast<double>(count));
}

}  // namespace sim
