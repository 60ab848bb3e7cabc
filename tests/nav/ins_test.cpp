#include "trajectory.hpp"

#include <nav/ins.hpp>
#include <nav/prefilter.hpp>

#include <gtest/gtest.h>

#include <numbers>

namespace {

using namespace nav;

TEST(Ins, FollowsAKnownTrajectoryFromPerfectSensors) {
  navtest::Trajectory traj;
  Ins ins;
  InsState x;
  x.r = traj.p(0);
  x.v = traj.v(0);
  x.q = traj.q(0);
  const double dt = 0.005;
  for (double t = 0; t < 20 - 1e-9; t += dt) {
    const double mid = t + dt / 2;  // sensors report the mean over the step
    ins.propagate(x, traj.omega_b(mid), traj.specific_force_b(mid, ins.gravity()), dt);
  }
  EXPECT_LT((x.r - traj.p(20)).norm(), 0.05) << "pure dead reckoning, 20 s, 200 Hz";
  EXPECT_LT((x.v - traj.v(20)).norm(), 0.01);
  EXPECT_LT(x.q.angularDistance(traj.q(20)), 1e-4);
}

TEST(Ins, LevelAtRestStaysAtRest) {
  Ins ins;
  InsState x;
  for (int i = 0; i < 1000; ++i) ins.propagate(x, Eigen::Vector3d::Zero(), -ins.gravity(), 0.02);
  EXPECT_LT(x.r.norm(), 1e-9);
  EXPECT_LT(x.v.norm(), 1e-9);
}

TEST(Ins, EarthRateTermsKeepAStationaryIMUStationary) {
  // A unit at rest on the Earth senses the Earth's rotation; with the Earth-rate
  // terms on, the attitude must not drift from it.
  InsOptions o;
  o.earth_rate = true;
  Ins ins(o);
  InsState x;
  const Eigen::Vector3d w_ie_b = x.q.conjugate() * ins.earth_rate();
  for (int i = 0; i < 3000; ++i) ins.propagate(x, w_ie_b, -ins.gravity(), 0.02);
  EXPECT_LT(x.q.angularDistance(Eigen::Quaterniond::Identity()), 1e-9);
  Ins without;
  InsState y;
  for (int i = 0; i < 3000; ++i) without.propagate(y, w_ie_b, -without.gravity(), 0.02);
  EXPECT_GT(y.q.angularDistance(Eigen::Quaterniond::Identity()), 1e-3) << "without the terms it drifts";
}

TEST(Ins, NormalGravity) {
  EXPECT_NEAR(normal_gravity(0), 9.7803, 1e-4);
  EXPECT_NEAR(normal_gravity(90), 9.8322, 1e-4);
}

TEST(Butterworth2, UnitDcGainAndMinus3dBAtCutoff) {
  auto gain_at = [](double f, double fc, double fs) {
    Butterworth2 lp(fc, fs);
    double peak = 0;
    for (int i = 0; i < 20000; ++i) {
      double x = std::sin(2 * std::numbers::pi * f * i / fs);
      double y = lp.step(Eigen::Vector3d::Constant(x)).x();
      if (i > 10000) peak = std::max(peak, std::abs(y));
    }
    return peak;
  };
  EXPECT_NEAR(gain_at(0.01, 25, 200), 1.0, 1e-3);
  EXPECT_NEAR(gain_at(25, 25, 200), std::sqrt(0.5), 0.01);
  EXPECT_LT(gain_at(80, 25, 200), 0.12);
  EXPECT_NEAR(gain_at(25, 25, 66), std::sqrt(0.5), 0.02);
}

}  // namespace
