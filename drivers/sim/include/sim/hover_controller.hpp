#pragma once
/// A position-hold outer loop for watching and testing the simulated world
/// before the landing controller exists. It CHEATS: it reads the true state of
/// the vehicle, not an estimate. Demos and tests only.
///
/// In the heading frame h (x forward, y right, level), with e = target − p:
///   a_h = K_p e_h − K_d v_h + K_i ∫e_h dt           (limited to max_accel)
///   θ_C = −atan(a_x / g),  φ_C = atan(a_y / g)       (limited to max_tilt)
///   V_ZC = limit(K_z e_z + K_iz ∫e_z dt, −max_climb, max_sink)
///   ω_C = limit(K_ψ·wrap(ψ_target − ψ), ±max_yaw_rate)  (the paper's ±26 °/s)
/// with the integrals frozen while their output saturates and their terms
/// limited (anti-windup).

#include <sim/units.hpp>
#include <sim/vehicle_model.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sim {

struct HoverParams {
  Eigen::Vector3d target_n{-15.0, 0.0, -8.0};  ///< position to hold, NED [m]
  double target_heading = 0;                   ///< [rad]
  double kp = 0.8;                             ///< horizontal position gain [1/s²]
  double kd = 1.5;                             ///< horizontal velocity gain [1/s]
  double ki = 0.1;                             ///< horizontal integral gain [1/s³]
  double kz = 0.75;                        ///< vertical position gain [1/s] (the paper's 0.75 δZ)
  double kiz = 0.05;                       ///< vertical integral gain [1/s²]
  double k_heading = 1.0;                  ///< heading gain [1/s]
  double max_accel = 3.0;                  ///< horizontal acceleration demand limit [m/s²]
  double max_tilt = deg_to_rad(15);        ///< [rad]
  double max_climb = 2.0, max_sink = 1.5;  ///< vertical speed limits [m/s]
  double max_yaw_rate = deg_to_rad(26);    ///< [rad/s]
  double max_integral_accel = 2.0;  ///< limit of the horizontal integral term K_i ∫e [m/s²]
  double max_integral_vz = 0.5;     ///< limit of the vertical integral term K_iz ∫e_z [m/s]
  double gravity = kGravity;
};

class HoverController {
 public:
  explicit HoverController(const HoverParams& params);

  /// The command for the true state (p_n, v_n, q_n_b), `dt` [s] after the last call.
  VehicleCommand update(double dt, const Eigen::Vector3d& p_n, const Eigen::Vector3d& v_n,
                        const Eigen::Quaterniond& q_n_b);
  void set_target(const Eigen::Vector3d& target_n, double heading);
  const HoverParams& params() const { return params_; }

 private:
  HoverParams params_;
  Eigen::Vector2d integral_ = Eigen::Vector2d::Zero();  // heading frame [m s]
  double integral_z_ = 0;
};

/// Pan and tilt [rad] (landing::R_b_c convention) that point a camera at the
/// body origin towards `target_n`: pan = atan2(y_b, x_b), tilt = atan2(z_b, √(x_b² + y_b²)).
void point_at(const Eigen::Vector3d& p_n, const Eigen::Quaterniond& q_n_b,
              const Eigen::Vector3d& target_n, double& pan, double& tilt);

}  // namespace sim
