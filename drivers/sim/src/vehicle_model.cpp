#include <sim/vehicle_model.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sim {

namespace {

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("vehicle parameters: ") + what);
}

/// x + h·k, the state an RK4 stage is evaluated at.
VehicleState advanced(const VehicleState& x, double h, const Eigen::Vector3d& p_dot,
                      const Eigen::Vector3d& v_dot, const Eigen::Vector4d& q_dot,
                      const Eigen::Vector3d& omega_dot) {
  VehicleState y;
  y.p_n = x.p_n + h * p_dot;
  y.v_n = x.v_n + h * v_dot;
  Eigen::Vector4d q(x.q_n_b.w(), x.q_n_b.x(), x.q_n_b.y(), x.q_n_b.z());
  q += h * q_dot;
  q.normalize();
  y.q_n_b = Eigen::Quaterniond(q(0), q(1), q(2), q(3));
  y.omega_b = x.omega_b + h * omega_dot;
  return y;
}

}  // namespace

Eigen::Vector3d euler_from_rotation(const Eigen::Matrix3d& R) {
  return {std::atan2(R(2, 1), R(2, 2)), std::asin(std::clamp(-R(2, 0), -1.0, 1.0)),
          std::atan2(R(1, 0), R(0, 0))};
}

Eigen::Quaterniond quaternion_from_euler(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

VehicleModel::VehicleModel(const VehicleParams& p) : params_(p) {
  require(p.mass > 0, "mass must be positive");
  require((p.inertia.array() > 0).all(), "inertia must be positive");
  require(p.max_thrust_ratio >= 0, "max_thrust_ratio must not be negative");
  require(p.max_substep > 0 && p.contact_substep > 0, "substeps must be positive");
  require(p.inner.attitude_natural_frequency > 0 && p.inner.attitude_damping > 0,
          "attitude natural frequency and damping must be positive");
  require(p.inner.yaw_rate_time_constant > 0 && p.inner.vertical_speed_time_constant > 0,
          "time constants must be positive");
  require(p.skids.gear_stiffness > 0 && p.skids.gear_damping > 0 && p.skids.ground_stiffness > 0 &&
              p.skids.tangential_stiffness > 0,
          "skid stiffness and damping must be positive");
  inertia_inv_ = p.inertia.cwiseInverse();
  series_stiffness_ = 1.0 / (1.0 / p.skids.gear_stiffness + 1.0 / p.skids.ground_stiffness);
  const SkidParams& k = p.skids;
  // Left skid front, rear; right skid front, rear.
  points_b_ = {Eigen::Vector3d(k.half_length, -k.half_track, k.height),
               Eigen::Vector3d(-k.half_length, -k.half_track, k.height),
               Eigen::Vector3d(k.half_length, k.half_track, k.height),
               Eigen::Vector3d(-k.half_length, k.half_track, k.height)};
  reset_airborne(Eigen::Vector3d(0, 0, -10), 0);
}

void VehicleModel::reset(const VehicleState& s) {
  state_ = s;
  state_.q_n_b.normalize();
  const Eigen::Matrix3d R = state_.q_n_b.toRotationMatrix();
  for (int i = 0; i < kContactPoints; ++i) anchors_[i] = (state_.p_n + R * points_b_[i]).head<2>();
  counters_ = {};
  derivative(state_, VehicleCommand{}, Eigen::Vector3d::Zero(), &out_);
}

void VehicleModel::reset_airborne(const Eigen::Vector3d& p_n, double heading) {
  VehicleState s;
  s.p_n = p_n;
  s.q_n_b = quaternion_from_euler(0, 0, heading);
  reset(s);
}

void VehicleModel::reset_on_ground(double north, double east, double heading) {
  const SkidParams& k = params_.skids;
  const double load = params_.mass * params_.gravity / kContactPoints;  // per point [N]
  VehicleState s;
  s.q_n_b = quaternion_from_euler(0, 0, heading);
  // Each skid point is `load / k` below the surface: its gear deflected by
  // load / k_s, its foot pressed load / k_g into the ground.
  s.p_n = Eigen::Vector3d(north, east, -k.height + load / series_stiffness_);
  reset(s);
}

double VehicleModel::mechanical_energy() const {
  const VehicleState& s = state_;
  return 0.5 * params_.mass * s.v_n.squaredNorm() +
         0.5 * s.omega_b.dot(params_.inertia.cwiseProduct(s.omega_b)) -
         params_.mass * params_.gravity * s.p_n.z();
}

VehicleModel::Deriv VehicleModel::derivative(const VehicleState& s, const VehicleCommand& c,
                                             const Eigen::Vector3d& wind_n,
                                             VehicleOutputs* out) const {
  const VehicleParams& P = params_;
  const InnerLoopParams& L = P.inner;
  const SkidParams& K = P.skids;
  const Eigen::Matrix3d R = s.q_n_b.toRotationMatrix();

  // Euler angles and their rates from R and ω_b (Z-Y-X; singular only at θ = ±90°).
  const double c_theta = std::max(std::hypot(R(2, 1), R(2, 2)), 1e-6);
  const double s_theta = -R(2, 0);
  const double s_phi = R(2, 1) / c_theta, c_phi = R(2, 2) / c_theta;
  const double phi = std::atan2(s_phi, c_phi), theta = std::atan2(s_theta, c_theta);
  const double p = s.omega_b.x(), q = s.omega_b.y(), r = s.omega_b.z();
  const double qr = q * s_phi + r * c_phi;
  const double phi_dot = p + qr * s_theta / c_theta;
  const double theta_dot = q * c_phi - r * s_phi;
  const double psi_dot = qr / c_theta;

  // Inner loop: the Euler-angle accelerations the identified responses ask for.
  const double authority = c.engine_on ? std::clamp(c.throttle, 0.0, 1.0) : 0.0;
  const double wn = L.attitude_natural_frequency, zeta = L.attitude_damping;
  auto tilt_accel = [&](double command, double angle, double rate) {
    const double target = std::clamp(command, -L.max_tilt_command, L.max_tilt_command);
    // Unsaturated this is ω_n²(target − angle) − 2ζω_n·rate; the clamp limits the rate.
    const double rate_demand =
        std::clamp(wn / (2 * zeta) * (target - angle), -L.max_tilt_rate, L.max_tilt_rate);
    return 2 * zeta * wn * (rate_demand - rate);
  };
  const double phi_dd = tilt_accel(c.roll, phi, phi_dot);
  const double theta_dd = tilt_accel(c.pitch, theta, theta_dot);
  const double psi_dd = (std::clamp(c.yaw_rate, -L.max_yaw_rate, L.max_yaw_rate) - psi_dot) /
                        L.yaw_rate_time_constant;
  // ω̇ = d/dt W(φ,θ)·(φ̇, θ̇, ψ̇): the body angular acceleration giving those.
  const Eigen::Vector3d omega_dot_demand(
      phi_dd - psi_dd * s_theta - psi_dot * theta_dot * c_theta,
      theta_dd * c_phi - theta_dot * phi_dot * s_phi + psi_dd * s_phi * c_theta +
          psi_dot * phi_dot * c_phi * c_theta - psi_dot * theta_dot * s_phi * s_theta,
      -theta_dd * s_phi - theta_dot * phi_dot * c_phi + psi_dd * c_phi * c_theta -
          psi_dot * phi_dot * s_phi * c_theta - psi_dot * theta_dot * c_phi * s_theta);
  const Eigen::Vector3d J_omega = P.inertia.cwiseProduct(s.omega_b);
  const Eigen::Vector3d gyroscopic = s.omega_b.cross(J_omega);
  Eigen::Vector3d torque = P.inertia.cwiseProduct(omega_dot_demand) + gyroscopic;
  const Eigen::Vector3d torque_limit = authority * L.max_torque;
  torque = torque.cwiseMax(-torque_limit).cwiseMin(torque_limit);

  // Vertical-speed loop → thrust along −z_b, tilted with the body.
  const double vz_command = std::clamp(c.vz, -L.max_climb_speed, L.max_sink_speed);
  const double az_demand = (vz_command - s.v_n.z()) / L.vertical_speed_time_constant;
  const double tilt_cos = std::max(R(2, 2), 0.5);
  const double thrust_max = authority * P.max_thrust_ratio * P.mass * P.gravity;
  const double thrust = std::clamp(P.mass * (P.gravity - az_demand) / tilt_cos, 0.0, thrust_max);

  Eigen::Vector3d force_n = -thrust * R.col(2);
  force_n.z() += P.mass * P.gravity;

  // Drag relative to the air.
  const Eigen::Vector3d air_b = R.transpose() * (s.v_n - wind_n);
  const double air_speed = air_b.norm();
  const Eigen::Vector3d drag_b =
      -(0.5 * P.air_density * air_speed * P.drag_area + P.mass * P.linear_damping)
           .cwiseProduct(air_b);
  force_n += R * drag_b;

  // Skids: gear spring-damper on the ground spring, friction springs.
  Deriv d;
  Eigen::Vector3d contact_torque_b = Eigen::Vector3d::Zero();
  double contact_total = 0;
  const Eigen::Vector3d omega_n = R * s.omega_b;
  for (int i = 0; i < kContactPoints; ++i) {
    const Eigen::Vector3d arm_n = R * points_b_[i];
    const Eigen::Vector3d pos = s.p_n + arm_n;
    const double approach = pos.z();  // of the undeformed skid point below z = 0
    double normal = 0;
    Eigen::Vector3d vel;
    if (approach > 0) {
      vel = s.v_n + omega_n.cross(arm_n);
      normal = std::max(0.0, series_stiffness_ * approach + K.gear_damping * vel.z());
    }
    if (out) {
      out->point_force[i] = normal;
      out->penetration[i] = normal / K.ground_stiffness;
    }
    if (normal <= 0) continue;
    Eigen::Vector2d tangential = -K.tangential_stiffness * (pos.head<2>() - anchors_[i]) -
                                 K.tangential_damping * vel.head<2>();
    const double cap = K.friction_coefficient * normal;
    const double magnitude = tangential.norm();
    if (magnitude > cap) tangential *= cap / magnitude;
    const Eigen::Vector3d f(tangential.x(), tangential.y(), -normal);
    force_n += f;
    contact_torque_b += points_b_[i].cross(R.transpose() * f);
    contact_total += normal;
  }

  d.p_dot = s.v_n;
  d.v_dot = force_n / P.mass;
  d.omega_dot = inertia_inv_.cwiseProduct(torque + contact_torque_b - gyroscopic);
  // q̇ = ½ q ⊗ (0, ω)
  const Eigen::Quaterniond& Q = s.q_n_b;
  const double wx = s.omega_b.x(), wy = s.omega_b.y(), wz = s.omega_b.z();
  d.q_dot = 0.5 * Eigen::Vector4d(
                      -Q.x() * wx - Q.y() * wy - Q.z() * wz, Q.w() * wx + Q.y() * wz - Q.z() * wy,
                      Q.w() * wy - Q.x() * wz + Q.z() * wx, Q.w() * wz + Q.x() * wy - Q.y() * wx);
  if (out) {
    out->accel_n = d.v_dot;
    out->specific_force_b = R.transpose() * (d.v_dot - Eigen::Vector3d(0, 0, P.gravity));
    out->angular_accel_b = d.omega_dot;
    out->air_velocity_b = air_b;
    out->thrust = thrust;
    out->control_torque_b = torque;
    out->contact_force = contact_total;
    out->on_ground = contact_total > 0;
  }
  return d;
}

void VehicleModel::rk4(double h, const VehicleCommand& c, const Eigen::Vector3d& w) {
  const VehicleState& x = state_;
  const Deriv k1 = derivative(x, c, w, nullptr);
  const Deriv k2 =
      derivative(advanced(x, h / 2, k1.p_dot, k1.v_dot, k1.q_dot, k1.omega_dot), c, w, nullptr);
  const Deriv k3 =
      derivative(advanced(x, h / 2, k2.p_dot, k2.v_dot, k2.q_dot, k2.omega_dot), c, w, nullptr);
  const Deriv k4 =
      derivative(advanced(x, h, k3.p_dot, k3.v_dot, k3.q_dot, k3.omega_dot), c, w, nullptr);
  state_ = advanced(x, h, (k1.p_dot + 2 * k2.p_dot + 2 * k3.p_dot + k4.p_dot) / 6,
                    (k1.v_dot + 2 * k2.v_dot + 2 * k3.v_dot + k4.v_dot) / 6,
                    (k1.q_dot + 2 * k2.q_dot + 2 * k3.q_dot + k4.q_dot) / 6,
                    (k1.omega_dot + 2 * k2.omega_dot + 2 * k3.omega_dot + k4.omega_dot) / 6);
}

void VehicleModel::update_friction_anchors() {
  // Stick–slip: a foot in contact sticks to its anchor until the spring force
  // would exceed μN; then the anchor slides so that the force stays at μN.
  const SkidParams& K = params_.skids;
  const Eigen::Matrix3d R = state_.q_n_b.toRotationMatrix();
  const Eigen::Vector3d omega_n = R * state_.omega_b;
  for (int i = 0; i < kContactPoints; ++i) {
    const Eigen::Vector3d arm_n = R * points_b_[i];
    const Eigen::Vector3d pos = state_.p_n + arm_n;
    const Eigen::Vector3d vel3 = state_.v_n + omega_n.cross(arm_n);
    const double normal =
        pos.z() > 0 ? std::max(0.0, series_stiffness_ * pos.z() + K.gear_damping * vel3.z()) : 0.0;
    if (normal <= 0) {
      anchors_[i] = pos.head<2>();
      continue;
    }
    const Eigen::Vector2d vel = vel3.head<2>();
    const Eigen::Vector2d trial =
        -K.tangential_stiffness * (pos.head<2>() - anchors_[i]) - K.tangential_damping * vel;
    const double cap = K.friction_coefficient * normal;
    const double magnitude = trial.norm();
    if (magnitude > cap) {
      const Eigen::Vector2d capped = trial * (cap / magnitude);
      anchors_[i] = pos.head<2>() + (capped + K.tangential_damping * vel) / K.tangential_stiffness;
    }
  }
}

bool VehicleModel::near_ground(double dt) const {
  const Eigen::Matrix3d R = state_.q_n_b.toRotationMatrix();
  // Reach: what the lowest point can travel down in this step, plus a margin.
  const double reach = 0.05 + 2.0 * std::max(state_.v_n.z(), 0.0) * dt + params_.gravity * dt * dt;
  for (const Eigen::Vector3d& r : points_b_)
    if (state_.p_n.z() + R.row(2).dot(r) > -reach) return true;
  return false;
}

void VehicleModel::evaluate(const VehicleCommand& c, const Eigen::Vector3d& wind_n) {
  derivative(state_, c, wind_n, &out_);
}

void VehicleModel::step(double dt, const VehicleCommand& c, const Eigen::Vector3d& wind_n) {
  if (!(dt > 0)) return;
  const bool contact = near_ground(dt);
  const double h_max = contact ? params_.contact_substep : params_.max_substep;
  const int n = std::max(1, static_cast<int>(std::ceil(dt / h_max - 1e-9)));
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    rk4(h, c, wind_n);
    update_friction_anchors();
  }
  ++counters_.steps;
  counters_.substeps += n;
  if (contact) counters_.contact_substeps += n;
  derivative(state_, c, wind_n, &out_);
}

}  // namespace sim
