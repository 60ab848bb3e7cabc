#pragma once
// A known smooth trajectory and the IMU and vision streams an ideal-but-noisy
// sensor set would produce flying it: the estimator tests' sensor simulator.

#include <nav/ins.hpp>

#include <landing/frames.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <numbers>
#include <random>

namespace navtest {

/// Position, velocity, acceleration and attitude of a helicopter-like path:
/// slow horizontal sweeps, a gentle climb and descent around 5 m, yaw swings,
/// and the roll/pitch a helicopter needs to accelerate that way.
struct Trajectory {
  double amplitude = 1.0;  // scales the manoeuvres

  Eigen::Vector3d p(double t) const {
    return {amplitude * 4 * std::sin(0.31 * t), amplitude * 3 * std::sin(0.23 * t + 1), -5 + amplitude * std::sin(0.17 * t)};
  }
  Eigen::Vector3d v(double t) const {
    return {amplitude * 4 * 0.31 * std::cos(0.31 * t), amplitude * 3 * 0.23 * std::cos(0.23 * t + 1),
            amplitude * 0.17 * std::cos(0.17 * t)};
  }
  Eigen::Vector3d a(double t) const {
    return {-amplitude * 4 * 0.31 * 0.31 * std::sin(0.31 * t), -amplitude * 3 * 0.23 * 0.23 * std::sin(0.23 * t + 1),
            -amplitude * 0.17 * 0.17 * std::sin(0.17 * t)};
  }
  Eigen::Quaterniond q(double t) const {
    const Eigen::Vector3d acc = a(t);
    const double yaw = 0.6 * std::sin(0.11 * t) + 0.3;
    // Tilt toward the acceleration, as thrust must: pitch nose down to accelerate forward.
    const double forward = std::cos(yaw) * acc.x() + std::sin(yaw) * acc.y();
    const double right = -std::sin(yaw) * acc.x() + std::cos(yaw) * acc.y();
    return landing::q_from_euler({std::atan2(right, 9.81), -std::atan2(forward, 9.81), yaw});
  }
  /// Body rates from the attitude's derivative: [ω]× = Cᵀ Ċ.
  Eigen::Vector3d omega_b(double t) const {
    const double h = 1e-5;
    const Eigen::Matrix3d C = q(t).toRotationMatrix();
    const Eigen::Matrix3d dC = (q(t + h).toRotationMatrix() - q(t - h).toRotationMatrix()) / (2 * h);
    const Eigen::Matrix3d W = C.transpose() * dC;
    return {0.5 * (W(2, 1) - W(1, 2)), 0.5 * (W(0, 2) - W(2, 0)), 0.5 * (W(1, 0) - W(0, 1))};
  }
  Eigen::Vector3d specific_force_b(double t, const Eigen::Vector3d& g_n) const {
    return q(t).conjugate() * (a(t) - g_n);
  }
};

/// Tactical-grade MEMS errors (white noise densities, constant biases).
struct ImuErrors {
  double gyro_noise = 0.005 * std::numbers::pi / 180;  // [rad/s/√Hz] (0.3 deg/√h)
  double accel_noise = 0.002;                // [m/s²/√Hz]
  Eigen::Vector3d gyro_bias =
      Eigen::Vector3d(3, -2, 4) * (std::numbers::pi / 180 / 3600) * 3;                // ~10 deg/h
  Eigen::Vector3d accel_bias = Eigen::Vector3d(0.04, -0.03, 0.06);                    // [m/s²]
};

class SensorSim {
 public:
  SensorSim(Trajectory traj, ImuErrors errors, uint64_t seed, double gravity)
      : traj_(traj), errors_(errors), rng_(seed), g_n_(0, 0, gravity) {}

  Eigen::Vector3d gyro(double t, double rate_hz) {
    return traj_.omega_b(t) + errors_.gyro_bias + noise(errors_.gyro_noise * std::sqrt(rate_hz));
  }
  Eigen::Vector3d accel(double t, double rate_hz) {
    return traj_.specific_force_b(t, g_n_) + errors_.accel_bias + noise(errors_.accel_noise * std::sqrt(rate_hz));
  }
  Eigen::Vector3d vision_p(double t, double sigma) { return traj_.p(t) + noise(sigma); }
  Eigen::Quaterniond vision_q(double t, double sigma) {
    return nav::rotation_vector_to_quaternion(noise(sigma)) * traj_.q(t);
  }
  const Trajectory& trajectory() const { return traj_; }

 private:
  Eigen::Vector3d noise(double sigma) { return Eigen::Vector3d(n_(rng_), n_(rng_), n_(rng_)) * sigma; }
  Trajectory traj_;
  ImuErrors errors_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> n_{0, 1};
  Eigen::Vector3d g_n_;
};

}  // namespace navtest
