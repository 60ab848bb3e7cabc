#include <nav/ins.hpp>

#include <landing/angles.hpp>

#include <cmath>

namespace nav {

namespace {
constexpr double kEarthRate = 7.2921150e-5;  // [rad/s]
constexpr double kEarthRadius = 6378137.0;   // [m]
}  // namespace

double normal_gravity(double latitude_deg) {
  const double s2 = std::pow(std::sin(latitude_deg * landing::kDeg), 2);
  return 9.7803253359 * (1 + 0.00193185265241 * s2) / std::sqrt(1 - 0.00669437999013 * s2);
}

Eigen::Quaterniond rotation_vector_to_quaternion(const Eigen::Vector3d& theta) {
  const double angle = theta.norm();
  if (angle < 1e-12) return Eigen::Quaterniond(1, 0.5 * theta.x(), 0.5 * theta.y(), 0.5 * theta.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, theta / angle));
}

Ins::Ins(const InsOptions& options) : options_(options) {
  const double g = options.gravity_mps2 > 0 ? options.gravity_mps2 : normal_gravity(options.latitude_deg);
  g_n_ = Eigen::Vector3d(0, 0, g);
  const double lat = options.latitude_deg * landing::kDeg;
  w_ie_n_ = options.earth_rate ? Eigen::Vector3d(kEarthRate * std::cos(lat), 0, -kEarthRate * std::sin(lat))
                               : Eigen::Vector3d::Zero();
}

Eigen::Vector3d Ins::specific_force_n(const InsState& x, const Eigen::Vector3d& accel_b) const {
  return x.q * (accel_b - x.accel_bias);
}

void Ins::propagate(InsState& x, const Eigen::Vector3d& gyro_b, const Eigen::Vector3d& accel_b, double dt) const {
  if (dt <= 0) return;
  Eigen::Vector3d w_in_n = w_ie_n_;
  if (options_.earth_rate) {
    const double lat = options_.latitude_deg * landing::kDeg, R = kEarthRadius - x.r.z();
    w_in_n += Eigen::Vector3d(x.v.y() / R, -x.v.x() / R, -x.v.y() * std::tan(lat) / R);  // + transport rate
  }
  const Eigen::Quaterniond q0 = x.q;
  // Cᵇⁿ ← exp(−[ω_in dt]×) · Cᵇⁿ · exp([ω_ib dt]×)
  Eigen::Quaterniond q1 = rotation_vector_to_quaternion(-w_in_n * dt) * q0 * rotation_vector_to_quaternion(gyro_b * dt);
  q1.normalize();
  const Eigen::Quaterniond q_mid = q0.slerp(0.5, q1);
  const Eigen::Vector3d f_n = q_mid * (accel_b - x.accel_bias);
  const Eigen::Vector3d coriolis = (2 * w_ie_n_ + (w_in_n - w_ie_n_)).cross(x.v);
  const Eigen::Vector3d a_n = f_n - coriolis + g_n_;
  const Eigen::Vector3d v0 = x.v;
  x.v = v0 + a_n * dt;
  x.r += 0.5 * (v0 + x.v) * dt;
  x.q = q1;
}

}  // namespace nav
