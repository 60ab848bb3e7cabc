#pragma once
/// The errors of one inertial sensor triad (three gyros or three accelerometers):
///
///   y = sat(quant( (I + S + M)·x + b₀ + b(t) + n ))
///
/// x the true input (body FRD), S = diag(s) scale-factor errors, M the
/// off-diagonal misalignment (cross-axis) terms, b₀ the turn-on bias, b(t) a
/// random-walk bias (bias instability), n white noise of density N, quant a
/// rounding to the output resolution, sat the measuring range. S, M and b₀ are
/// drawn once, at construction, from the seed. Everything in SI units: the
/// sensor's unit is rad/s (gyro) or m/s² (accelerometer). docs/sim.md has the
/// Allan-variance signature of each term and the defaults' sources.
///
///     sim::ImuSensorModel gyro(sim::tactical_gyro(), seed);
///     Eigen::Vector3d w = gyro.sample(truth.omega_b, 0.005);

#include <Eigen/Core>

#include <cstdint>
#include <random>

namespace sim {

struct ImuErrorParams {
  /// White-noise density N [unit/√Hz]: a sample over dt has σ = N/√dt
  /// (Allan deviation N/√τ). Angle/velocity random walk.
  double noise_density = 0;
  /// Turn-on bias, 1σ per axis [unit].
  double bias_sigma = 0;
  /// Bias random walk K [unit/√s]: bias increments have variance K²·dt
  /// (Allan deviation K·√(τ/3)). Models bias instability.
  double bias_random_walk = 0;
  double scale_factor_sigma = 0;  ///< 1σ per axis [1]
  double misalignment_sigma = 0;  ///< 1σ of each off-diagonal term [rad]
  double resolution = 0;          ///< output step (LSB) [unit]; 0: not quantised
  double range = 0;               ///< saturation |y_i| ≤ range [unit]; 0: unlimited
};

/// A tactical-grade MEMS unit like the Yamaha attitude sensor, in the units of a
/// data sheet (docs/sim.md says where the numbers come from).
namespace tactical {
inline constexpr double kGyroArw = 0.3;           ///< angle random walk [deg/√h]
inline constexpr double kGyroBias = 10.0;         ///< turn-on bias, 1σ [deg/h]
inline constexpr double kGyroBiasRw = 3.0;        ///< bias random walk [deg/h/√h]
inline constexpr double kGyroScale = 300.0;       ///< scale factor, 1σ [ppm]
inline constexpr double kGyroMisalign = 0.5;      ///< misalignment, 1σ [mrad]
inline constexpr double kGyroResolution = 0.01;   ///< LSB [deg/s]
inline constexpr double kGyroRange = 300.0;       ///< [deg/s]
inline constexpr double kAccelVrw = 0.05;         ///< velocity random walk [m/s/√h]
inline constexpr double kAccelBias = 2.0;         ///< turn-on bias, 1σ [mg]
inline constexpr double kAccelBiasRw = 0.3;       ///< bias random walk [mg/√h]
inline constexpr double kAccelScale = 500.0;      ///< scale factor, 1σ [ppm]
inline constexpr double kAccelMisalign = 0.5;     ///< misalignment, 1σ [mrad]
inline constexpr double kAccelResolution = 0.25;  ///< LSB [mg]
inline constexpr double kAccelRange = 10.0;       ///< [g]
}  // namespace tactical

/// Gyro errors from data-sheet units: ARW [deg/√h], bias [deg/h], bias random
/// walk [deg/h/√h], scale [ppm], misalignment [mrad], LSB and range [deg/s].
ImuErrorParams gyro_errors(double arw, double bias, double bias_rw, double scale_ppm,
                           double misalign_mrad, double resolution, double range);
/// Accelerometer errors from data-sheet units: VRW [m/s/√h], bias [mg], bias
/// random walk [mg/√h], scale [ppm], misalignment [mrad], LSB [mg], range [g].
ImuErrorParams accel_errors(double vrw, double bias, double bias_rw, double scale_ppm,
                            double misalign_mrad, double resolution, double range);
/// The tactical:: defaults.
ImuErrorParams tactical_gyro();
ImuErrorParams tactical_accel();

class ImuSensorModel {
 public:
  /// Precondition: every parameter ≥ 0.
  ImuSensorModel(const ImuErrorParams& params, uint64_t seed);

  /// One measurement of the triad for the true input `truth` [unit], `dt` [s]
  /// after the previous one (sets the noise σ and how far the bias walks).
  /// Precondition: dt > 0.
  Eigen::Vector3d sample(const Eigen::Vector3d& truth, double dt);

  /// The bias now, b₀ + b(t) [unit].
  Eigen::Vector3d bias() const { return turn_on_bias_ + walk_; }
  const Eigen::Vector3d& turn_on_bias() const { return turn_on_bias_; }
  /// I + S + M: what multiplies the true input.
  const Eigen::Matrix3d& error_matrix() const { return error_matrix_; }
  const ImuErrorParams& params() const { return params_; }

 private:
  ImuErrorParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Matrix3d error_matrix_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d turn_on_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d walk_ = Eigen::Vector3d::Zero();
};

/// Overlapping Allan variance of the rate samples `y` at cluster time τ = m·dt
/// (dt the sample spacing), for 1 ≤ m < size/2 [unit²].
double allan_variance(const double* y, size_t size, size_t m);

}  // namespace sim
