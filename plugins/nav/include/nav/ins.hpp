#pragma once
/// Inertial navigation in the pad-centred local NED frame: the paper's equation 4,
///
///   ṙⁿ = vⁿ
///   v̇ⁿ = Cᵇⁿ fᵇ − (2 ω_ieⁿ + ω_enⁿ) × vⁿ + gⁿ
///   Ċᵇⁿ = Cᵇⁿ (Ω_ibᵇ − Ω_inᵇ)
///
/// with fᵇ the bias-corrected specific force and Ω_ibᵇ the gyro rates. The
/// Earth-rate terms (ω_ie, and so ω_in = ω_ie + ω_en) are selectable; the
/// transport rate ω_en = (v_E/(R+h), −v_N/(R+h), −v_E tan φ/(R+h)) is negligible
/// for a landing (below 1e-6 rad/s at 10 m/s) and included when Earth rate is on.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace nav {

struct InsOptions {
  bool earth_rate = false;       ///< include ω_ie and ω_en
  double latitude_deg = 58.4;    ///< for Earth rate and normal gravity [deg]
  double gravity_mps2 = 0;       ///< magnitude of gⁿ; 0: normal gravity at latitude_deg
};

struct InsState {
  Eigen::Vector3d r = Eigen::Vector3d::Zero();  ///< position, NED [m]
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  ///< velocity, NED [m/s]
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  ///< body → NED
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();   ///< estimated accelerometer bias, body [m/s²]
};

class Ins {
 public:
  explicit Ins(const InsOptions& options = {});

  /// Advances `x` by `dt` seconds with gyro rates `gyro_b` [rad/s] and measured
  /// specific force `accel_b` [m/s²] (before bias correction) held over the step.
  /// Attitude by the exact rotation of the step's mean rate; velocity with the
  /// mid-step attitude; position by the trapezoid rule.
  void propagate(InsState& x, const Eigen::Vector3d& gyro_b, const Eigen::Vector3d& accel_b, double dt) const;

  /// Specific force in NED for a state and a measured specific force (bias removed).
  Eigen::Vector3d specific_force_n(const InsState& x, const Eigen::Vector3d& accel_b) const;
  const Eigen::Vector3d& gravity() const { return g_n_; }
  /// Earth rate in NED [rad/s] (zero when disabled).
  const Eigen::Vector3d& earth_rate() const { return w_ie_n_; }

 private:
  InsOptions options_;
  Eigen::Vector3d g_n_;
  Eigen::Vector3d w_ie_n_;
};

/// Normal gravity (WGS-84 Somigliana formula) at sea level [m/s²].
double normal_gravity(double latitude_deg);

/// The rotation exp([θ]×) as a quaternion.
Eigen::Quaterniond rotation_vector_to_quaternion(const Eigen::Vector3d& theta);

}  // namespace nav
