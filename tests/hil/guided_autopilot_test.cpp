// The rehearsal's stand-in autopilot alone: attitude targets flown as ArduPilot's
// Guided_NoGPS reads them, their timeout, bad targets refused, the land detector.

#include <hil/guided_autopilot.hpp>

#include <landing/angles.hpp>
#include <landing/frames.hpp>

#include <gtest/gtest.h>

namespace {

using hil::GuidedAutopilot;
using landing::kDeg;

constexpr double kTolerance = 1e-9;

landing::VehicleTruth airborne_at(double t_s, double heading_rad = 0) {
  landing::VehicleTruth truth;
  truth.header.stamp.ns = static_cast<int64_t>(t_s * 1e9);
  truth.q_n_b = landing::q_from_euler({0, 0, heading_rad});
  truth.p_n = {0, 0, -5};
  return truth;
}

TEST(GuidedAutopilot, FliesTheTargetsRollPitchAndClimbRate) {
  GuidedAutopilot autopilot({.climb_rate_max = 2.0, .descent_rate_max = 1.0});
  ASSERT_TRUE(autopilot.take_target(landing::q_from_euler({0.1, -0.05, 0}), 0.25, 1.0));
  const auto c = autopilot.command(airborne_at(1.01));
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->roll_rad, 0.1, kTolerance);
  EXPECT_NEAR(c->pitch_rad, -0.05, kTolerance);
  EXPECT_NEAR(c->vz_mps, 0.5, kTolerance);  // thrust 0.25: half the descent rate, down
  EXPECT_TRUE(c->engine_on);
  ASSERT_TRUE(autopilot.take_target(landing::q_from_euler({0, 0, 0}), 1.0, 1.02));
  EXPECT_NEAR(autopilot.command(airborne_at(1.03))->vz_mps, -2.0, kTolerance);  // full climb
  ASSERT_TRUE(autopilot.take_target(landing::q_from_euler({0, 0, 0}), 0.5, 1.04));
  EXPECT_NEAR(autopilot.command(airborne_at(1.05))->vz_mps, 0.0, kTolerance);  // holds height
}

TEST(GuidedAutopilot, TurnsTowardsTheTargetHeadingAtABoundedRate) {
  GuidedAutopilot autopilot({.yaw_gain = 3.0, .yaw_rate_max = 0.8});
  ASSERT_TRUE(autopilot.take_target(landing::q_from_euler({0, 0, 10 * kDeg}), 0.5, 0));
  EXPECT_NEAR(autopilot.command(airborne_at(0))->yaw_rate_rad_s, 3.0 * 10 * kDeg, kTolerance);
  // From 170° to −170° is 20° clockwise, not 340° the other way; 3 × 20° exceeds the bound.
  ASSERT_TRUE(autopilot.take_target(landing::q_from_euler({0, 0, -170 * kDeg}), 0.5, 0));
  EXPECT_NEAR(autopilot.command(airborne_at(0, 170 * kDeg))->yaw_rate_rad_s, 0.8, kTolerance);
}

TEST(GuidedAutopilot, AnOldTargetIsNotFlownAndBadOnesAreRefused) {
  GuidedAutopilot autopilot({.target_timeout_s = 3.0});
  EXPECT_FALSE(autopilot.command(airborne_at(0)));  // nothing yet: the vehicle's own hold
  ASSERT_TRUE(autopilot.take_target(Eigen::Quaterniond::Identity(), 0.5, 10));
  EXPECT_TRUE(autopilot.command(airborne_at(12.9)));
  EXPECT_FALSE(autopilot.command(airborne_at(13.1)));
  EXPECT_FALSE(autopilot.take_target(Eigen::Quaterniond(NAN, 0, 0, 0), 0.5, 14));
  EXPECT_FALSE(autopilot.take_target(Eigen::Quaterniond(2, 0, 0, 0), 0.5, 14));  // not a rotation
  EXPECT_FALSE(autopilot.take_target(Eigen::Quaterniond::Identity(), 1.5, 14));
  EXPECT_FALSE(autopilot.take_target(Eigen::Quaterniond::Identity(), NAN, 14));
  EXPECT_FALSE(autopilot.command(airborne_at(14)));  // none of them taken
}

TEST(GuidedAutopilot, DisarmsAfterRestingOnTheGroundAndStaysDisarmed) {
  GuidedAutopilot autopilot({.land_detect_s = 1.0});
  ASSERT_TRUE(autopilot.take_target(Eigen::Quaterniond::Identity(), 0.3, 0));
  landing::VehicleTruth ground = airborne_at(0);
  ground.on_ground = true;
  for (double t : {0.0, 0.5, 0.99}) {
    ground.header.stamp.ns = static_cast<int64_t>(t * 1e9);
    EXPECT_TRUE(autopilot.command(ground)->engine_on) << t;
  }
  ground.header.stamp.ns = 1'000'000'000;
  const auto off = autopilot.command(ground);
  ASSERT_TRUE(off);
  EXPECT_FALSE(off->engine_on);
  EXPECT_EQ(off->throttle, 0);
  EXPECT_FALSE(autopilot.armed());
  // A climb target after disarming does not start the engine again.
  ASSERT_TRUE(autopilot.take_target(Eigen::Quaterniond::Identity(), 1.0, 1.1));
  EXPECT_FALSE(autopilot.command(airborne_at(1.2))->engine_on);
}

TEST(GuidedAutopilot, ABounceOrAClimbOnTheGroundDoesNotDisarm) {
  GuidedAutopilot autopilot({.land_detect_s = 1.0});
  ASSERT_TRUE(autopilot.take_target(Eigen::Quaterniond::Identity(), 0.3, 0));
  landing::VehicleTruth t = airborne_at(0);
  t.on_ground = true;
  EXPECT_TRUE(autopilot.command(t)->engine_on);
  t.header.stamp.ns = 600'000'000;
  t.on_ground = false;  // bounced: the timer starts again
  EXPECT_TRUE(autopilot.command(t)->engine_on);
  t.on_ground = true;
  for (double s : {0.7, 1.5}) {
    t.header.stamp.ns = static_cast<int64_t>(s * 1e9);
    EXPECT_TRUE(autopilot.command(t)->engine_on) << s;
  }
  ASSERT_TRUE(autopilot.take_target(Eigen::Quaterniond::Identity(), 0.8, 1.6));  // climbing away
  t.header.stamp.ns = 3'000'000'000;
  EXPECT_TRUE(autopilot.command(t)->engine_on);
}

}  // namespace
