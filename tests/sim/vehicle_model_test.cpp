// The helicopter model: rigid-body mechanics, the inner loop's responses and
// limits, thrust, drag, and the skids on the ground.

#include <sim/vehicle_model.hpp>
#include <sim/wind_model.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace {

using sim::VehicleCommand;
using sim::VehicleModel;
using sim::VehicleParams;

constexpr double kDt = 0.005;  // the world stage's period in graphs/sim_world.xml [s]
const Eigen::Vector3d kNoWind = Eigen::Vector3d::Zero();

VehicleParams no_drag() {
  VehicleParams p;
  p.drag_area.setZero();
  p.linear_damping.setZero();
  return p;
}

VehicleCommand engine_off() {
  VehicleCommand c;
  c.engine_on = false;
  return c;
}

double yaw_of(const VehicleModel& m) {
  return sim::euler_from_rotation(m.state().q_n_b.toRotationMatrix()).z();
}
double pitch_of(const VehicleModel& m) {
  return sim::euler_from_rotation(m.state().q_n_b.toRotationMatrix()).y();
}

TEST(VehicleModel, FreeFallWithEngineOffFollowsTheBallisticPath) {
  constexpr double kTolerance = 1e-6;  // [m]; RK4 integrates a quadratic exactly
  VehicleModel m(no_drag());
  sim::VehicleState s;
  s.p_n = Eigen::Vector3d(1, 2, -300);
  s.v_n = Eigen::Vector3d(3, -2, -5);
  m.reset(s);
  const double g = m.params().gravity;
  for (int k = 1; k <= 800; ++k) {
    m.step(kDt, engine_off(), kNoWind);
    const double t = k * kDt;
    const Eigen::Vector3d expected = s.p_n + s.v_n * t + Eigen::Vector3d(0, 0, 0.5 * g * t * t);
    ASSERT_LT((m.state().p_n - expected).norm(), kTolerance) << "t = " << t;
  }
  // An accelerometer in free fall reads nothing.
  EXPECT_LT(m.outputs().specific_force_b.norm(), 1e-9);
  EXPECT_NEAR(m.outputs().accel_n.z(), g, 1e-9);
  EXPECT_EQ(m.outputs().thrust, 0.0);
}

TEST(VehicleModel, EnergyAndAngularMomentumAreConservedWithoutDragOrThrust) {
  constexpr double kEnergyTolerance = 1e-7;    // relative
  constexpr double kMomentumTolerance = 1e-7;  // relative
  VehicleModel m(no_drag());
  sim::VehicleState s;
  s.p_n = Eigen::Vector3d(0, 0, -1000);
  s.v_n = Eigen::Vector3d(5, 0, -10);
  s.omega_b = Eigen::Vector3d(1.0, -0.5, 2.0);  // tumbling about all three axes
  m.reset(s);
  const Eigen::Vector3d J = m.params().inertia;
  auto momentum_n = [&] {
    return Eigen::Vector3d(m.state().q_n_b * J.cwiseProduct(m.state().omega_b));
  };
  const double e0 = m.mechanical_energy();
  const Eigen::Vector3d h0 = momentum_n();
  const double rotational = 0.5 * s.omega_b.dot(J.cwiseProduct(s.omega_b));
  for (int k = 0; k < 1000; ++k) m.step(kDt, engine_off(), kNoWind);
  EXPECT_NEAR(m.mechanical_energy(), e0, kEnergyTolerance * std::abs(e0));
  EXPECT_LT((momentum_n() - h0).norm(), kMomentumTolerance * h0.norm());
  // The body did tumble: the rates changed (intermediate-axis motion), the energy in rotation did
  // not.
  EXPECT_GT((m.state().omega_b - s.omega_b).norm(), 0.1);
  EXPECT_NEAR(0.5 * m.state().omega_b.dot(J.cwiseProduct(m.state().omega_b)), rotational,
              1e-6 * rotational);
}

TEST(VehicleModel, HoverTrimHoldsPositionAndAttitude) {
  constexpr double kTolerance = 1e-6;  // [m]
  VehicleModel m{VehicleParams{}};
  m.reset_airborne(Eigen::Vector3d(-15, 0, -8), sim::deg_to_rad(30));
  const Eigen::Vector3d p0 = m.state().p_n;
  for (int k = 0; k < 60 * 200; ++k) m.step(kDt, VehicleCommand{}, kNoWind);
  EXPECT_LT((m.state().p_n - p0).norm(), kTolerance);
  EXPECT_NEAR(yaw_of(m), sim::deg_to_rad(30), 1e-9);
  EXPECT_NEAR(m.outputs().thrust, m.params().mass * m.params().gravity, 1e-6);
  EXPECT_LT((m.outputs().specific_force_b - Eigen::Vector3d(0, 0, -m.params().gravity)).norm(),
            1e-9);
  EXPECT_FALSE(m.outputs().on_ground);
}

TEST(VehicleModel, YawRateStepFollowsTheFirstOrderTimeConstant) {
  constexpr double kTolerance = 1e-3;  // of the step [1]
  VehicleModel m{VehicleParams{}};
  m.reset_airborne(Eigen::Vector3d(0, 0, -10), 0);
  const double tau = m.params().inner.yaw_rate_time_constant;
  const double step = sim::deg_to_rad(20);
  VehicleCommand c;
  c.yaw_rate = step;
  double at_tau = 0;
  for (int k = 1; k <= 400; ++k) {
    m.step(kDt, c, kNoWind);
    const double t = k * kDt;
    const double expected = step * (1 - std::exp(-t / tau));
    ASSERT_NEAR(m.state().omega_b.z(), expected, kTolerance * step) << "t = " << t;
    if (std::abs(t - tau) < kDt / 2) at_tau = m.state().omega_b.z();
    // The heading is the integral: ω(t − τ(1 − e^{−t/τ})).
    ASSERT_NEAR(yaw_of(m), sim::wrap_angle(step * (t - tau * (1 - std::exp(-t / tau)))),
                kTolerance * step * t + 1e-9);
  }
  EXPECT_NEAR(at_tau / step, 1 - std::exp(-1.0), kTolerance);
}

TEST(VehicleModel, PitchStepFollowsTheSecondOrderResponse) {
  constexpr double kTolerance = 1e-4;  // [rad]
  VehicleModel m(no_drag());
  m.reset_airborne(Eigen::Vector3d(0, 0, -50), 0);
  const double wn = m.params().inner.attitude_natural_frequency,
               zeta = m.params().inner.attitude_damping;
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  VehicleCommand c;
  c.pitch = sim::deg_to_rad(-5);
  double peak = 0;
  for (int k = 1; k <= 600; ++k) {
    m.step(kDt, c, kNoWind);
    const double t = k * kDt;
    const double expected =
        c.pitch *
        (1 - std::exp(-zeta * wn * t) *
                 (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t)));
    ASSERT_NEAR(pitch_of(m), expected, kTolerance) << "t = " << t;
    peak = std::min(peak, pitch_of(m));
  }
  // Overshoot of a second-order system: exp(−ζπ/√(1−ζ²)).
  EXPECT_NEAR(peak / c.pitch - 1, std::exp(-zeta * sim::kPi / std::sqrt(1 - zeta * zeta)), 1e-3);
}

TEST(VehicleModel, TiltedThrustAcceleratesAlongTheHeading) {
  constexpr double kTolerance = 1e-3;  // relative
  VehicleModel m(no_drag());
  m.reset_airborne(Eigen::Vector3d(0, 0, -50), sim::deg_to_rad(90));  // facing east
  VehicleCommand c;
  c.pitch = sim::deg_to_rad(-5);  // nose down
  c.roll = sim::deg_to_rad(3);    // right (south) side down
  for (int k = 0; k < 1000; ++k) m.step(kDt, c, kNoWind);
  const Eigen::Vector3d a = m.outputs().accel_n;
  const double g = m.params().gravity;
  // Thrust m g / (cos φ cos θ) along −z_b: forward g tanθ / ... east, and towards the south.
  const Eigen::Matrix3d R = m.state().q_n_b.toRotationMatrix();
  const Eigen::Vector3d expected = -g / R(2, 2) * R.col(2) + Eigen::Vector3d(0, 0, g);
  EXPECT_LT((a - expected).norm(), kTolerance * g);
  EXPECT_GT(a.y(), 0.08 * g);   // east: forward
  EXPECT_LT(a.x(), -0.04 * g);  // south: to the right of an east heading
  EXPECT_NEAR(a.z(), 0.0, 1e-6);
}

TEST(VehicleModel, CommandsAreLimited) {
  constexpr double kTolerance = 1e-3;
  VehicleModel m(no_drag());
  m.reset_airborne(Eigen::Vector3d(0, 0, -200), 0);
  const sim::InnerLoopParams& L = m.params().inner;
  VehicleCommand c;
  c.pitch = sim::deg_to_rad(45);
  c.yaw_rate = sim::deg_to_rad(200);
  c.vz = 10;
  double max_pitch_rate = 0;
  for (int k = 0; k < 2000; ++k) {
    m.step(kDt, c, kNoWind);
    max_pitch_rate = std::max(max_pitch_rate, std::abs(m.state().omega_b.y()));
  }
  EXPECT_NEAR(pitch_of(m), L.max_tilt_command, kTolerance);
  EXPECT_LE(max_pitch_rate,
            L.max_tilt_rate * (1 + kTolerance) + 0.05);  // ω_y ≈ θ̇ plus the yaw coupling
  EXPECT_NEAR(m.state().v_n.z(), L.max_sink_speed, kTolerance);
  // ψ̇ = (q sinφ + r cosφ)/cosθ is what is limited.
  const Eigen::Vector3d e = sim::euler_from_rotation(m.state().q_n_b.toRotationMatrix());
  const Eigen::Vector3d w = m.state().omega_b;
  EXPECT_NEAR((w.y() * std::sin(e.x()) + w.z() * std::cos(e.x())) / std::cos(e.y()), L.max_yaw_rate,
              kTolerance);
}

TEST(VehicleModel, ThrottleScalesAndEngineOffRemovesThrust) {
  VehicleModel m(no_drag());
  m.reset_airborne(Eigen::Vector3d(0, 0, -100), 0);
  const double weight = m.params().mass * m.params().gravity;
  VehicleCommand c;
  c.throttle = 0.5;
  m.evaluate(c, kNoWind);
  const double available = 0.5 * m.params().max_thrust_ratio * weight;
  EXPECT_NEAR(m.outputs().thrust, available, 1e-9);
  EXPECT_NEAR(m.outputs().accel_n.z(), (weight - available) / m.params().mass, 1e-9);  // sinks
  c.throttle = 1;
  c.vz = -3;  // climb at full throttle: thrust capped at T_max
  m.evaluate(c, kNoWind);
  EXPECT_NEAR(m.outputs().thrust, m.params().max_thrust_ratio * weight, 1e-9);
  c.engine_on = false;
  m.evaluate(c, kNoWind);
  EXPECT_EQ(m.outputs().thrust, 0.0);
  EXPECT_EQ(m.outputs().control_torque_b.norm(), 0.0);
}

TEST(VehicleModel, DragActsRelativeToTheAirSoTheVehicleDriftsWithTheWind) {
  constexpr double kTolerance = 0.01;  // relative
  VehicleModel m{VehicleParams{}};
  m.reset_airborne(Eigen::Vector3d(0, 0, -50), 0);
  sim::WindModel wind(sim::WindParams{.mean_speed = 10, .from_direction = sim::deg_to_rad(270)}, 1);
  const Eigen::Vector3d w = wind.mean_n();  // from the west: blowing east
  ASSERT_NEAR(w.y(), 10, 1e-9);
  ASSERT_NEAR(w.x(), 0, 1e-9);
  m.step(kDt, VehicleCommand{}, w);
  EXPECT_GT(m.outputs().accel_n.y(), 0.05);  // pushed east at once
  for (int k = 0; k < 200 * 200; ++k) m.step(kDt, VehicleCommand{}, w);
  EXPECT_LT((m.state().v_n - w).norm(), kTolerance * w.norm());
  EXPECT_LT(m.outputs().air_velocity_b.norm(), kTolerance * w.norm());
}

// ---- Skids on the ground -------------------------------------------------------------

TEST(VehicleModel, DropFromHalfAMetreComesToRestWithoutSinking) {
  constexpr double kMaxPenetration = 0.005;  // "a few millimetres" [m]
  constexpr double kRest = 1e-3;             // [m/s], [rad/s]
  VehicleModel m{VehicleParams{}};
  const double skid = m.params().skids.height;
  m.reset_airborne(Eigen::Vector3d(0, 0, -(0.5 + skid)), 0);
  VehicleModel resting{VehicleParams{}};
  resting.reset_on_ground(0, 0, 0);
  const double weight = m.params().mass * m.params().gravity;
  double max_penetration = 0, peak_force = 0, lowest = -1e9;
  bool touched = false;
  for (int k = 0; k < 5000; ++k) {  // 5 s in 1 ms steps, to see the peak
    m.step(0.001, engine_off(), kNoWind);
    for (double pen : m.outputs().penetration) max_penetration = std::max(max_penetration, pen);
    peak_force = std::max(peak_force, m.outputs().contact_force);
    lowest = std::max(lowest, m.state().p_n.z());
    touched = touched || m.outputs().on_ground;
  }
  EXPECT_TRUE(touched);
  EXPECT_GT(max_penetration, 0.0);
  EXPECT_LT(max_penetration, kMaxPenetration);
  // A 3.1 m/s impact: many g on the gear, the body stopped by it well above the ground.
  EXPECT_GT(peak_force, 5 * weight);
  EXPECT_LT(lowest, -skid + 0.15);
  EXPECT_LT(m.state().v_n.norm(), kRest);
  EXPECT_LT(m.state().omega_b.norm(), kRest);
  EXPECT_TRUE(m.outputs().on_ground);
  EXPECT_NEAR(m.outputs().contact_force, weight, 0.01 * weight);
  EXPECT_NEAR(m.state().p_n.z(), resting.state().p_n.z(), 1e-3);
  EXPECT_LT(m.state().p_n.head<2>().norm(), 1e-3);  // a level drop does not wander
}

TEST(VehicleModel, RestingOnTheGroundIsAnEquilibrium) {
  VehicleModel m{VehicleParams{}};
  m.reset_on_ground(3, 4, sim::deg_to_rad(120));
  const Eigen::Vector3d p0 = m.state().p_n;
  for (int k = 0; k < 2000; ++k) m.step(kDt, engine_off(), kNoWind);
  EXPECT_LT((m.state().p_n - p0).norm(), 1e-9);
  EXPECT_NEAR(m.outputs().contact_force, m.params().mass * m.params().gravity, 1e-6);
  // At rest the accelerometer reads −g along body z.
  EXPECT_LT((m.outputs().specific_force_b - Eigen::Vector3d(0, 0, -m.params().gravity)).norm(),
            1e-6);
}

TEST(VehicleModel, FrictionHoldsTheLandedVehicleInStrongWind) {
  constexpr double kGive = 2e-3;   // [m]
  constexpr double kCreep = 1e-5;  // [m] in 15 s
  VehicleModel m{VehicleParams{}};
  m.reset_on_ground(0, 0, sim::deg_to_rad(90));  // broadside to a north wind
  const Eigen::Vector3d wind(-sim::kmh_to_mps(45), 0, 0);
  auto feet = [&] {
    std::array<Eigen::Vector3d, sim::kContactPoints> f;
    for (int i = 0; i < sim::kContactPoints; ++i)
      f[i] = m.state().p_n + m.state().q_n_b * m.contact_points_b()[i];
    return f;
  };
  const auto feet0 = feet();
  for (int k = 0; k < 5 * 200; ++k) m.step(kDt, engine_off(), wind);
  const auto feet5 = feet();
  for (int k = 0; k < 15 * 200; ++k) m.step(kDt, engine_off(), wind);
  // The body leans on its gear (the weight shifts to the lee skid) and the
  // unloaded windward feet give a little as the wind hits; then nothing creeps.
  for (int i = 0; i < sim::kContactPoints; ++i) {
    EXPECT_LT((feet()[i] - feet0[i]).head<2>().norm(), kGive) << i;
    EXPECT_LT((feet()[i] - feet5[i]).head<2>().norm(), kCreep) << i;
  }
  EXPECT_GT(m.outputs().point_force[2], 2 * m.outputs().point_force[0]);
  EXPECT_LT(m.state().v_n.norm(), 1e-4);
}

TEST(VehicleModel, ASlidingLandingStopsAtTheCoulombDistance) {
  constexpr double kTolerance = 0.1;  // relative
  VehicleModel m{VehicleParams{}};
  m.reset_on_ground(0, 0, 0);
  sim::VehicleState s = m.state();
  s.v_n = Eigen::Vector3d(2, 0, 0);
  m.reset(s);
  for (int k = 0; k < 3 * 200; ++k) m.step(kDt, engine_off(), kNoWind);
  const double mu = m.params().skids.friction_coefficient, g = m.params().gravity;
  EXPECT_LT(m.state().v_n.norm(), 1e-3);
  EXPECT_NEAR(m.state().p_n.x(), 4.0 / (2 * mu * g), kTolerance * 4.0 / (2 * mu * g));
}

TEST(VehicleModel, TouchDownAtLandingSpeedGivesAPlausibleLoadFactor) {
  // The paper's touch-down: sink at 20–35 cm/s, ramp the throttle down from
  // 8 cm above the ground; it reports load factors of about 1.4 g on grass.
  constexpr double kMinLoad = 1.2, kMaxLoad = 2.2;  // [g]
  VehicleModel m{VehicleParams{}};
  const double skid = m.params().skids.height, g = m.params().gravity;
  m.reset_airborne(Eigen::Vector3d(0, 0, -(skid + 1.0)), 0);
  VehicleCommand c;
  c.vz = 0.25;
  double ramp_start = -1, touch_speed = -1, load = 0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * kDt;
    if (ramp_start < 0 && -m.state().p_n.z() - skid < 0.08) ramp_start = t;
    if (ramp_start >= 0) c.throttle = std::max(0.0, 1 - (t - ramp_start) / 1.0);
    if (touch_speed < 0 && m.outputs().on_ground) touch_speed = m.state().v_n.z();
    m.step(kDt, c, kNoWind);
    load = std::max(load, m.outputs().specific_force_b.norm() / g);
  }
  ASSERT_GT(touch_speed, 0.18);
  ASSERT_LT(touch_speed, 0.35);
  EXPECT_GT(load, kMinLoad);
  EXPECT_LT(load, kMaxLoad);
  EXPECT_NEAR(m.outputs().contact_force, m.params().mass * g, 0.01 * m.params().mass * g);
  EXPECT_LT(m.state().v_n.norm(), 1e-3);
}

TEST(VehicleModel, SubstepsAreFineOnlyNearTheGround) {
  VehicleModel m{VehicleParams{}};
  m.reset_airborne(Eigen::Vector3d(0, 0, -20), 0);
  m.step(kDt, VehicleCommand{}, kNoWind);
  EXPECT_EQ(m.counters().substeps, 1u);
  EXPECT_EQ(m.counters().contact_substeps, 0u);
  m.reset_on_ground(0, 0, 0);
  m.step(kDt, VehicleCommand{}, kNoWind);
  EXPECT_EQ(m.counters().contact_substeps, 5u);
}

TEST(VehicleModel, RejectsImpossibleParameters) {
  VehicleParams p;
  p.mass = 0;
  EXPECT_THROW(VehicleModel{p}, std::invalid_argument);
  p = VehicleParams{};
  p.inertia.x() = -1;
  EXPECT_THROW(VehicleModel{p}, std::invalid_argument);
}

}  // namespace
