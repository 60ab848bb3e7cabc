// The landing controller against a simple model of a helicopter with its
// attitude controller (test-only: first-order attitude, yaw-rate and
// vertical-speed responses, drag against the wind, a ground), fed perfect
// navigation. The full closed loop with the simulated world lives in tests/landing.

#include <control/landing_controller.hpp>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <numbers>
#include <random>

namespace {

using namespace control;

constexpr double kDeg = std::numbers::pi / 180;

/// The point model below has its body origin on the ground at touch-down.
ControllerOptions point_model_options() {
  ControllerOptions o;
  o.gear_height = 0;
  return o;
}

struct PointHeli {
  Eigen::Vector3d p{0, 0, 0}, v{0, 0, 0};
  double yaw = 0, pitch = 0, roll = 0, yaw_rate = 0;
  Eigen::Vector2d wind_ne{0, 0};
  double gust = 0;  // [m/s] σ of a random gust
  std::mt19937_64 rng{3};
  bool on_ground = false, engine_on = true;
  double touchdown_vz = 0, touchdown_vhor = 0;
  Eigen::Vector2d touchdown_ne{0, 0};
  double touchdown_yaw = 0;

  void step(const Command& c, double dt) {
    const double tau_att = 0.3, tau_yaw = 0.2, tau_vz = 0.6, drag = 0.25;
    pitch += (c.pitch - pitch) / tau_att * dt;
    roll += (c.roll - roll) / tau_att * dt;
    yaw_rate += (c.yaw_rate - yaw_rate) / tau_yaw * dt;
    yaw = std::remainder(yaw + yaw_rate * dt, 2 * std::numbers::pi);
    std::normal_distribution<double> n(0, gust);
    const Eigen::Vector2d air = v.head<2>() - wind_ne - Eigen::Vector2d(n(rng), n(rng));
    const double fwd = -9.81 * std::tan(pitch), right = 9.81 * std::tan(roll);
    Eigen::Vector2d a(std::cos(yaw) * fwd - std::sin(yaw) * right, std::sin(yaw) * fwd + std::cos(yaw) * right);
    a -= drag * air;
    double vz_cmd = engine_on ? c.vz + (1 - c.throttle) * 1.5 : 3.0;  // less throttle: sinks
    if (on_ground) {
      v.setZero();
      return;
    }
    v.head<2>() += a * dt;
    v.z() += (vz_cmd - v.z()) / tau_vz * dt;
    p += v * dt;
    if (p.z() >= 0) {
      on_ground = true;
      touchdown_vz = v.z();
      touchdown_vhor = v.head<2>().norm();
      touchdown_ne = p.head<2>();
      touchdown_yaw = yaw;
      p.z() = 0;
    }
    engine_on = c.engine_on;
  }
};

struct Flight {
  LandingController controller;
  PointHeli heli;
  double t = 0;
  explicit Flight(const ControllerOptions& o) : controller(o) {}

  /// Flies until engine off or `max_s`; `nav_valid(t)` may blank the estimate.
  void fly(double max_s, std::function<bool(double)> nav_valid = nullptr) {
    const double dt = 0.02;
    while (t < max_s && (heli.engine_on || !heli.on_ground)) {
      NavInput nav;
      nav.t = t;
      nav.valid = nav_valid ? nav_valid(t) : true;
      nav.p = heli.p;
      nav.v = heli.v;
      nav.yaw = heli.yaw;
      nav.blackout = 0.05;
      Command c = controller.step(nav);
      for (int i = 0; i < 10; ++i) heli.step(c, dt / 10);
      t += dt;
      if (!c.engine_on) heli.engine_on = false;
    }
  }
  std::vector<Mode> modes() const {
    std::vector<Mode> v;
    for (auto [m, time] : controller.timeline()) v.push_back(m);
    return v;
  }
};

const std::vector<Mode> kNominal = {Mode::kReady,   Mode::kAim,       Mode::kApproach, Mode::kAlign,
                                    Mode::kDescend, Mode::kTouchDown, Mode::kShutOff};

TEST(LandingController, LandsThroughEveryModeInOrder) {
  ControllerOptions o = point_model_options();
  o.wind_from_deg = 120;
  o.wind_kmh = 15;
  Flight f(o);
  f.heli.p = {-12, 9, -8};  // 15 m out, 8 m up
  f.heli.yaw = 1.0;
  f.fly(200);
  EXPECT_EQ(f.modes(), kNominal);
  ASSERT_TRUE(f.heli.on_ground);
  EXPECT_FALSE(f.heli.engine_on);
  EXPECT_LT(f.heli.touchdown_ne.norm(), 0.1);
  EXPECT_GT(f.heli.touchdown_vz, 0.15);
  EXPECT_LT(f.heli.touchdown_vz, 0.35);
  EXPECT_NEAR(
      std::remainder(f.heli.touchdown_yaw - f.controller.touchdown_heading(), 2 * std::numbers::pi),
      0, 3 * kDeg);
}

TEST(LandingController, LandsInWindFromAnywhere) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (int run = 0; run < 12; ++run) {
    ControllerOptions o = point_model_options();
    o.wind_from_deg = 360 * u(rng);
    o.wind_kmh = 30 * u(rng);
    Flight f(o);
    const double az = 2 * std::numbers::pi * u(rng), range = 3 + 17 * u(rng),
                 elevation = (20 + 60 * u(rng)) * kDeg;
    f.heli.p = {range * std::cos(elevation) * std::cos(az), range * std::cos(elevation) * std::sin(az),
                -std::max(2.0, range * std::sin(elevation))};
    f.heli.wind_ne = Eigen::Vector2d(-std::cos(o.wind_from_deg * kDeg), -std::sin(o.wind_from_deg * kDeg)) * o.wind_kmh / 3.6;
    f.heli.gust = o.wind_kmh / 3.6 * 0.2;
    f.fly(400);
    EXPECT_EQ(f.modes(), kNominal) << "run " << run;
    EXPECT_LT(f.heli.touchdown_ne.norm(), 0.25) << "run " << run;
    EXPECT_LT(f.heli.touchdown_vz, 0.4) << "run " << run;
    // Holding the point through SHUT_OFF: under 2 cm/s here; levelling in
    // the air instead let the wind push the vehicle to 26–34 cm/s.
    EXPECT_LT(f.heli.touchdown_vhor, 0.15) << "run " << run;
  }
}

TEST(LandingController, TransitionsHappenOnlyWhenTheirConditionsHold) {
  // Log what the controller sees at each transition and check figure 5's condition.
  ControllerOptions o = point_model_options();
  LandingController c(o);
  PointHeli heli;
  heli.p = {8, -6, -7};
  double t = 0;
  Mode last = Mode::kReady;
  int transitions = 0;
  while (t < 200 && !(heli.on_ground && !heli.engine_on)) {
    NavInput nav{t, true, heli.p, heli.v, heli.yaw, 0.05};
    Command cmd = c.step(nav);
    const double h = -heli.p.z();
    if (c.mode() != last) {
      ++transitions;
      const double vhor = heli.v.head<2>().norm();
      switch (c.mode()) {
        case Mode::kApproach:
          EXPECT_LT(
              std::abs(std::remainder(heli.yaw - std::atan2(6.0, -8.0), 2 * std::numbers::pi)),
              5 * kDeg);
          break;
        case Mode::kAlign:
          EXPECT_LT(heli.p.head<2>().norm(), o.approach_pos_tol);
          EXPECT_LT(std::abs(h - o.h_d1), o.approach_h_tol);
          EXPECT_LT(std::abs(heli.v.z()), o.approach_vz_tol);
          EXPECT_LT(vhor, o.approach_vhor_tol);
          break;
        case Mode::kDescend:
          EXPECT_LT(
              std::abs(std::remainder(heli.yaw - c.touchdown_heading(), 2 * std::numbers::pi)),
              3 * kDeg);
          break;
        case Mode::kTouchDown:
          EXPECT_LT(heli.p.head<2>().norm(), 0.25);
          EXPECT_LT(std::abs(h - o.h_d2), 0.1);
          EXPECT_LT(vhor, 0.3);
          EXPECT_LT(std::abs(heli.v.z()), 0.1);
          break;
        case Mode::kShutOff: EXPECT_LT(h, 0.1); break;
        default: break;
      }
      EXPECT_GT(static_cast<int>(c.mode()), static_cast<int>(last)) << "one-directional";
      last = c.mode();
    }
    for (int i = 0; i < 10; ++i) heli.step(cmd, 0.002);
    t += 0.02;
    if (!cmd.engine_on) heli.engine_on = false;
  }
  EXPECT_EQ(transitions, 6);
}

TEST(LandingController, ApproachesAtTheLimitedSpeed) {
  Flight f(point_model_options());
  f.heli.p = {-15, 0, -5};
  double max_vhor = 0;
  for (int i = 0; i < 1500; ++i) {
    f.fly(f.t + 0.02);
    if (f.controller.mode() == Mode::kApproach) max_vhor = std::max(max_vhor, f.heli.v.head<2>().norm());
  }
  EXPECT_LT(max_vhor, 0.6);
  EXPECT_GT(max_vhor, 0.4);
}

TEST(LandingController, AbortsOnALostEstimateAndRetries) {
  Flight f(point_model_options());
  f.heli.p = {-10, 5, -6};
  f.fly(300, [](double t) { return t < 20 || t > 30; });  // the filter gives up for 10 s mid-approach
  std::vector<Mode> m = f.modes();
  ASSERT_GE(m.size(), 4u);
  EXPECT_NE(std::find(m.begin(), m.end(), Mode::kAbort), m.end());
  EXPECT_EQ(f.controller.retries(), 1);
  EXPECT_EQ(m.back(), Mode::kShutOff) << "landed on the retry";
  EXPECT_LT(f.heli.touchdown_ne.norm(), 0.25);
}

TEST(LandingController, HandsOverToTheAutopilotWithNoPositionToHold) {
  // A lost estimate aborts: first a climb clear of the ground, then, still
  // without a position, no command (the autopilot holds); the estimate back, it steers again.
  LandingController c(point_model_options());
  NavInput nav;
  EXPECT_TRUE(c.step(nav).hand_over) << "READY, the pad not found yet: the autopilot holds";
  nav.valid = true;
  nav.p = {-10, 0, -6};
  for (nav.t = 0; nav.t < 2; nav.t += 0.02) EXPECT_FALSE(c.step(nav).hand_over);
  nav.valid = false;
  const double lost = nav.t, climb = point_model_options().abort_climb_s;
  for (; nav.t < lost + climb - 0.05; nav.t += 0.02) EXPECT_FALSE(c.step(nav).hand_over) << nav.t;
  EXPECT_EQ(c.mode(), Mode::kAbort);
  for (nav.t += 0.1; nav.t < lost + climb + 2; nav.t += 0.02) EXPECT_TRUE(c.step(nav).hand_over) << nav.t;
  nav.valid = true;
  EXPECT_FALSE(c.step(nav).hand_over);
}

TEST(LandingController, GivesUpWhenThePadIsNeverFound) {
  ControllerOptions o = point_model_options();
  o.find_timeout_s = 10;
  Flight f(o);
  f.heli.p = {0, 0, -8};
  f.fly(20, [](double) { return false; });
  EXPECT_EQ(f.controller.mode(), Mode::kFailed);
  EXPECT_FALSE(f.heli.on_ground);
  EXPECT_TRUE(f.controller.step(NavInput{.t = f.t + 0.02}).hand_over) << "the autopilot holds";
}

TEST(TouchdownHeading, HeadsIntoTheWindWithTheSunFromTheSide) {
  // Strong wind from the east: land facing east, whatever the sun.
  EXPECT_NEAR(touchdown_heading(90 * kDeg, 30, 90 * kDeg, 30 * kDeg), 90 * kDeg, 20 * kDeg);
  // Calm: the sun from the side (sun in the south: face east or west).
  const double calm = touchdown_heading(0, 0, 180 * kDeg, 30 * kDeg);
  EXPECT_NEAR(std::abs(std::sin(calm - 180 * kDeg)), 1.0, 1e-3);
  // Light wind from the north, sun in the south-west: head wind wins over a perfect side sun,
  // and never a tail wind.
  const double h = touchdown_heading(0, 5, 225 * kDeg, 30 * kDeg);
  EXPECT_LT(std::abs(std::remainder(h, 2 * std::numbers::pi)), 60 * kDeg);
  // A high sun behind a moderate head wind (19 km/h from 206°, sun at 30°, 67°
  // up): straight into the wind would lay the fuselage's shadow on the pad; the
  // sun comes from well off the nose, the wind still from ahead.
  const double high = touchdown_heading(206 * kDeg, 19, 30 * kDeg, 67 * kDeg);
  const double off_wind = std::abs(std::remainder(high - 206 * kDeg, 2 * std::numbers::pi));
  EXPECT_GT(off_wind, 45 * kDeg);
  EXPECT_LT(off_wind, 80 * kDeg);
}

}  // namespace
