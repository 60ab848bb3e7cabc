#pragma once
/// A Yamaha RMAX-class helicopter as the landing controller sees it: a 6-DOF
/// rigid body in the local NED frame `n` (origin at the pad centre, flat ground
/// at z = 0), flown through the inner loop of the Yamaha Attitude Control System
/// (YACS), which takes pitch angle, roll angle, yaw rate and vertical speed
/// commands (the paper's equation 6 outputs). docs/sim.md derives every equation.
///
/// State x = (p_n, v_n, q_n_b, ω_b): body-origin (= centre of mass) position and
/// velocity in `n` [m, m/s], attitude body FRD → NED, body angular rate [rad/s].
/// Integrated with classical 4th-order Runge–Kutta in fixed substeps; the skid
/// friction anchors (stick–slip state) are updated between substeps.
///
///     sim::VehicleModel heli(sim::VehicleParams{});
///     heli.reset_airborne({-15, 0, -8}, 0.0);
///     heli.step(0.005, sim::VehicleCommand{}, wind_n);   // hover trim for 5 ms
///     heli.state().p_n, heli.outputs().specific_force_b ...

#include <sim/units.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>

namespace sim {

/// The identified inner loop (YACS) as low-order linear responses with limits.
/// In free flight, with no torque saturation, the closed loop follows exactly:
///   φ̈ = ω_n²(φ_C − φ) − 2ζω_n φ̇        (likewise θ), with |φ̇| ≤ max_tilt_rate
///   ψ̈ = (ω_C − ψ̇) / τ_ψ
///   v̇_z = (V_ZC − v_z) / τ_z + (aerodynamic vertical force) / m
struct InnerLoopParams {
  double attitude_natural_frequency = 3.5;     ///< ω_n of pitch and roll [rad/s]
  double attitude_damping = 0.75;              ///< ζ of pitch and roll [1]
  double max_tilt_command = deg_to_rad(20.0);  ///< limit of |θ_C| and |φ_C| [rad]
  double max_tilt_rate = deg_to_rad(60.0);  ///< limit of |φ̇| and |θ̇| the loop commands [rad/s]
  double yaw_rate_time_constant = 0.25;     ///< τ_ψ [s]
  double max_yaw_rate = deg_to_rad(60.0);   ///< limit of |ω_C| [rad/s]
  double vertical_speed_time_constant = 0.6;  ///< τ_z [s]
  double max_climb_speed = 3.0;               ///< limit of −V_ZC (upwards) [m/s]
  double max_sink_speed = 2.0;                ///< limit of V_ZC (downwards) [m/s]
  /// Control torque the rotor can give about body x, y, z at full throttle [N m].
  Eigen::Vector3d max_torque{400.0, 600.0, 250.0};
};

/// Two skids, each touching the ground at a front and a rear point. Each point
/// is the skid's gear spring (k_s) in series with a stiff ground spring (k_g),
/// with the gear's damper (c_s) across both: for an approach d > 0 of the
/// undeformed point below the surface, N = max(0, k d + c_s ḋ) with
/// k = k_s k_g / (k_s + k_g); the foot sinks N / k_g into the ground (its own
/// dynamics, time constant c_s / k_g < 1 ms, are taken as instantaneous). The
/// tangential force is a stick–slip friction spring (k_t, c_t) capped at μ N.
struct SkidParams {
  double half_length = 0.55;            ///< contact points at body x = ±this [m]
  double half_track = 0.38;             ///< skids at body y = ±this [m]
  double height = 0.70;                 ///< skid bottom below the centre of mass (body z) [m]
  double gear_stiffness = 3.0e4;        ///< k_s per point [N/m] (5.7 Hz on four points)
  double gear_damping = 500.0;          ///< c_s per point [N s/m] (damping ratio 0.3)
  double ground_stiffness = 1.0e6;      ///< k_g per point [N/m]
  double friction_coefficient = 0.5;    ///< μ, skid on grass [1]
  double tangential_stiffness = 1.0e5;  ///< k_t per point [N/m]
  double tangential_damping = 2.0e3;    ///< c_t per point [N s/m]
};

struct VehicleParams {
  double mass = 95.0;                         ///< take-off mass [kg]
  Eigen::Vector3d inertia{12.0, 38.0, 32.0};  ///< principal moments about body x, y, z [kg m²]
  double rotor_diameter = 3.1;  ///< main rotor [m] (documentation; not in the equations)
  /// Maximum rotor thrust at full throttle over the weight, T_max / (m g) [1].
  double max_thrust_ratio = 1.4;
  /// Quadratic drag areas C_D·A along body x, y, z [m²]: F_i = −½ρ C_D A_i |v_a| v_a,i.
  Eigen::Vector3d drag_area{0.6, 1.8, 2.0};
  /// Linear rotor damping per unit mass along body x, y, z [1/s]: F_i = −m d_i v_a,i.
  Eigen::Vector3d linear_damping{0.05, 0.05, 0.3};
  double air_density = kAirDensity;  ///< [kg/m³]
  double gravity = kGravity;         ///< [m/s²]
  InnerLoopParams inner;
  SkidParams skids;
  /// Longest integration substep in the air, and near or on the ground [s].
  double max_substep = 0.005;
  double contact_substep = 0.001;
};

/// The inner-loop command, as landing::ControlCommand carries it (SI units).
struct VehicleCommand {
  double pitch = 0;     ///< θ_C, nose up positive [rad]
  double roll = 0;      ///< φ_C, right side down positive [rad]
  double yaw_rate = 0;  ///< ω_C = ψ̇_C, clockwise seen from above positive [rad/s]
  double vz = 0;        ///< V_ZC, NED: positive down [m/s]
  double throttle = 1;  ///< scales the available thrust and torque [0..1]
  bool engine_on = true;
};

inline constexpr int kContactPoints = 4;

struct VehicleState {
  Eigen::Vector3d p_n = Eigen::Vector3d::Zero();              ///< centre of mass, NED [m]
  Eigen::Vector3d v_n = Eigen::Vector3d::Zero();              ///< [m/s]
  Eigen::Quaterniond q_n_b = Eigen::Quaterniond::Identity();  ///< body → NED
  Eigen::Vector3d omega_b = Eigen::Vector3d::Zero();          ///< body rate [rad/s]
};

/// What the last step ended with (evaluated at the final state).
struct VehicleOutputs {
  Eigen::Vector3d accel_n = Eigen::Vector3d::Zero();           ///< dv/dt, NED [m/s²]
  Eigen::Vector3d specific_force_b = Eigen::Vector3d::Zero();  ///< R_n_bᵀ(a − g), body [m/s²]
  Eigen::Vector3d angular_accel_b = Eigen::Vector3d::Zero();   ///< dω/dt [rad/s²]
  Eigen::Vector3d air_velocity_b =
      Eigen::Vector3d::Zero();  ///< vehicle relative to the air, body [m/s]
  double thrust = 0;            ///< rotor thrust along −z_b [N]
  Eigen::Vector3d control_torque_b = Eigen::Vector3d::Zero();  ///< inner-loop torque [N m]
  double contact_force = 0;                                    ///< total ground normal force [N]
  std::array<double, kContactPoints> point_force{};            ///< normal force of each point [N]
  std::array<double, kContactPoints>
      penetration{};       ///< skid foot pressed into the ground, N / k_g [m]
  bool on_ground = false;  ///< any skid point carries load
};

/// Counters of the integrator, for tests and reports.
struct VehicleCounters {
  uint64_t steps = 0, substeps = 0, contact_substeps = 0;
};

class VehicleModel {
 public:
  /// Precondition: mass, inertia, substeps and time constants positive.
  explicit VehicleModel(const VehicleParams& params);

  /// Places the vehicle at `p_n`, level, with heading `heading` [rad], at rest.
  void reset_airborne(const Eigen::Vector3d& p_n, double heading);
  /// Places the vehicle level at rest on the ground at north, east [m] with its
  /// skids statically loaded by its weight.
  void reset_on_ground(double north, double east, double heading);
  /// Any state (friction anchors are put under the skid points).
  void reset(const VehicleState& state);

  /// Advances by `dt` [s] with command and wind (air velocity, NED [m/s]) held.
  /// Splits dt into equal substeps no longer than max_substep, or
  /// contact_substep when a skid is within reach of the ground.
  void step(double dt, const VehicleCommand& command, const Eigen::Vector3d& wind_n);
  /// Recomputes outputs() at the current state for this command and wind
  /// (after a reset, before the first step).
  void evaluate(const VehicleCommand& command, const Eigen::Vector3d& wind_n);

  const VehicleState& state() const { return state_; }
  const VehicleOutputs& outputs() const { return out_; }
  const VehicleCounters& counters() const { return counters_; }
  const VehicleParams& params() const { return params_; }

  /// Translational kinetic + rotational kinetic + potential energy (height −p_z) [J].
  double mechanical_energy() const;
  /// The skid contact points in body coordinates [m].
  const std::array<Eigen::Vector3d, kContactPoints>& contact_points_b() const { return points_b_; }

 private:
  struct Deriv {
    Eigen::Vector3d p_dot, v_dot;
    Eigen::Vector4d q_dot;  // (w, x, y, z)
    Eigen::Vector3d omega_dot;
  };
  Deriv derivative(const VehicleState& s, const VehicleCommand& c, const Eigen::Vector3d& wind_n,
                   VehicleOutputs* out) const;
  void rk4(double h, const VehicleCommand& c, const Eigen::Vector3d& wind_n);
  void update_friction_anchors();
  bool near_ground(double dt) const;

  VehicleParams params_;
  Eigen::Vector3d inertia_inv_;
  double series_stiffness_ = 0;  // k_s k_g / (k_s + k_g) [N/m]
  std::array<Eigen::Vector3d, kContactPoints> points_b_;
  VehicleState state_;
  std::array<Eigen::Vector2d, kContactPoints>
      anchors_{};  // stick points of the friction springs, n x-y [m]
  VehicleOutputs out_;
  VehicleCounters counters_;
};

/// Euler angles roll φ, pitch θ, yaw ψ (Z-Y-X) of a rotation matrix body → NED [rad].
Eigen::Vector3d euler_from_rotation(const Eigen::Matrix3d& R_n_b);
/// The rotation body → NED of Euler angles roll φ, pitch θ, yaw ψ [rad].
Eigen::Quaterniond quaternion_from_euler(double roll, double pitch, double yaw);

}  // namespace sim
