// The pan/tilt unit: mechanical limits, rate and acceleration limits, latency, resolution.

#include <sim/ptu_model.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace {

using sim::deg_to_rad;
using sim::PtuModel;
using sim::PtuParams;

constexpr double kStepTolerance = 1e-9;  // [rad]

bool whole_steps(double angle, double resolution) {
  const double n = angle / resolution;
  return std::abs(n - std::round(n)) < 1e-6;
}

TEST(PtuModel, CommandsBeyondTheMechanicalRangeStopAtTheLastStepInside) {
  const PtuParams p;
  PtuModel ptu(p, 0, 0);
  ptu.command(0, deg_to_rad(200), deg_to_rad(120));
  ptu.advance(3);
  EXPECT_LE(ptu.pan().position, p.pan_max);
  EXPECT_GT(ptu.pan().position, p.pan_max - p.resolution);
  EXPECT_LE(ptu.tilt().position, p.tilt_max);
  EXPECT_GT(ptu.tilt().position, p.tilt_max - p.resolution);
  ptu.command(3, deg_to_rad(-200), deg_to_rad(-40));
  ptu.advance(6);
  EXPECT_GE(ptu.pan().position, p.pan_min);
  EXPECT_LT(ptu.pan().position, p.pan_min + p.resolution);
  EXPECT_GE(ptu.tilt().position, p.tilt_min);
  EXPECT_LT(ptu.tilt().position, p.tilt_min + p.resolution);
  // The tilt range is the paper's 111 degrees.
  EXPECT_NEAR(sim::rad_to_deg(p.tilt_max - p.tilt_min), 111.0, 1e-9);
}

TEST(PtuModel, ALongMoveRespectsTheRateAndAccelerationLimitsAndArrivesOnTime) {
  constexpr double kTimeTolerance = 0.005;  // [s]
  const PtuParams p;
  PtuModel ptu(p, 0, 0);
  const double target = deg_to_rad(170);
  ptu.command(0, target, 0);
  const double dt = 0.001;
  double arrived = -1, last_v = 0;
  double max_rate = 0, max_accel = 0;
  for (int k = 1; k <= 2000; ++k) {
    ptu.advance(k * dt);
    const double v = ptu.pan_rate();
    max_rate = std::max(max_rate, std::abs(v));
    if (ptu.pan().position != ptu.pan().target)
      max_accel = std::max(max_accel, std::abs(v - last_v) / dt);
    last_v = v;
    if (arrived < 0 && k * dt > p.latency && ptu.pan().position == ptu.pan().target && v == 0)
      arrived = k * dt;
  }
  EXPECT_LE(max_rate, p.max_rate * (1 + 1e-12));
  EXPECT_GT(max_rate, 0.99 * p.max_rate);  // it does reach full speed on a long move
  EXPECT_LE(max_accel, p.max_accel * (1 + 1e-9));
  // Trapezoid: accelerate for v/a, cruise, decelerate for v/a: d/v + v/a after the latency.
  const double expected = p.latency + target / p.max_rate + p.max_rate / p.max_accel;
  ASSERT_GT(arrived, 0);
  EXPECT_NEAR(arrived, expected, kTimeTolerance);
  EXPECT_NEAR(ptu.pan().position, ptu.to_step(target, p.pan_min, p.pan_max), kStepTolerance);
}

TEST(PtuModel, ACommandTakesEffectAfterTheLatency) {
  PtuParams p;
  p.latency = 0.05;
  PtuModel ptu(p, 0, 0);
  ptu.advance(1.0);
  ptu.command(1.0, 0, deg_to_rad(30));
  ptu.advance(1.0 + p.latency - 1e-4);
  EXPECT_EQ(ptu.tilt().position, 0.0);
  EXPECT_EQ(ptu.tilt_rate(), 0.0);
  ptu.advance(1.0 + p.latency + 0.005);
  EXPECT_GT(ptu.tilt().position, 0.0);
  EXPECT_GT(ptu.tilt_rate(), 0.0);
}

TEST(PtuModel, MeasuredAnglesAreWholeStepsAndSmallCommandsRoundToTheNearestStep) {
  const PtuParams p;
  PtuModel ptu(p, deg_to_rad(10.01), deg_to_rad(45.02));
  EXPECT_TRUE(whole_steps(ptu.measured_pan(), p.resolution));
  EXPECT_TRUE(whole_steps(ptu.measured_tilt(), p.resolution));
  const double start = ptu.tilt().position;
  ptu.command(0, ptu.pan().position, start + 0.4 * p.resolution);  // under half a step: stays
  ptu.advance(1);
  EXPECT_EQ(ptu.tilt().position, start);
  ptu.command(1, ptu.pan().position, start + 0.6 * p.resolution);  // over half: one step
  for (int k = 1; k <= 1000; ++k) {
    ptu.advance(1 + k * 0.001);
    ASSERT_TRUE(whole_steps(ptu.measured_tilt(), p.resolution));
  }
  EXPECT_NEAR(ptu.tilt().position, start + p.resolution, kStepTolerance);
}

TEST(PtuModel, PanDoesNotWrapThroughItsStop) {
  const PtuParams p;
  PtuModel ptu(p, deg_to_rad(170), 0);
  ptu.command(0, deg_to_rad(-170), 0);
  bool crossed_forward = false;
  for (int k = 1; k <= 3000; ++k) {
    ptu.advance(k * 0.001);
    crossed_forward = crossed_forward || std::abs(ptu.pan().position) < deg_to_rad(1);
  }
  EXPECT_TRUE(crossed_forward);  // the long way round, through 0
  EXPECT_NEAR(ptu.pan().position, ptu.to_step(deg_to_rad(-170), p.pan_min, p.pan_max),
              kStepTolerance);
}

TEST(PtuModel, TooManyCommandsInFlightDropTheOldest) {
  PtuParams p;
  p.latency = 1.0;
  PtuModel ptu(p, 0, 0);
  for (int k = 0; k < 40; ++k) ptu.command(k * 0.001, deg_to_rad(k), 0);
  EXPECT_EQ(ptu.dropped(), 8u);
  ptu.advance(3);
  EXPECT_NEAR(ptu.pan().position, ptu.to_step(deg_to_rad(39), p.pan_min, p.pan_max),
              kStepTolerance);
}

TEST(PtuModel, RejectsAnEmptyRange) {
  PtuParams p;
  p.tilt_max = p.tilt_min;
  EXPECT_THROW(PtuModel(p, 0, 0), std::invalid_argument);
}

}  // namespace
