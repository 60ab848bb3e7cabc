// The simulated world's stages alone, through alight::testing::StageHarness:
// parameters set, runs at chosen times, outputs and report read back.

#include "stages/imu_stage.hpp"
#include "stages/world_stage.hpp"

#include <alight/testing/stage_harness.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

namespace {

using alight::testing::StageHarness;

TEST(SimStages, AnImuStageRefusesTheOtherTriadsParameters) {
  StageHarness<sim::ImuStage> gyro("gyro");
  gyro.set("accel_vrw_mps_rth", "0.1");
  const alight::Status s = gyro.start();
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find("accel_vrw_mps_rth"), std::string::npos) << s.message();

  StageHarness<sim::ImuStage> accel("accel");
  accel.set("sensor", "accel").set("accel_vrw_mps_rth", "0.1");
  EXPECT_TRUE(accel.start().is_ok()) << "the accelerometer's own parameter";
}

TEST(SimStages, TheWorldRefusesToStartWithItsSkidsUnderground) {
  StageHarness<sim::WorldStage> world("world");
  world.set("position_n", "0, 0, -0.2");
  const alight::Status s = world.start();
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find("position_n"), std::string::npos) << s.message();
}

TEST(SimStages, AWorldStartedOnTheGroundStaysThereUntilCommanded) {
  StageHarness<sim::WorldStage> world("world");
  world.set("on_ground", "true")
      .set("position_n", "0, 0, 0")
      .set("wind_mean_kmh", "30")
      .leave_open("command");
  ASSERT_TRUE(world.start().is_ok());
  constexpr int kRuns = 1000;  // 5 s at 200 Hz
  for (int i = 0; i < kRuns; ++i) ASSERT_TRUE(world.process_at(i / 200.0).is_ok());
  const std::vector<landing::VehicleTruth> truth = world.take<landing::VehicleTruth>("truth");
  ASSERT_EQ(truth.size(), static_cast<size_t>(kRuns)) << "one truth a run";
  for (const landing::VehicleTruth& t : truth) {
    ASSERT_TRUE(t.on_ground) << "at " << t.header.stamp.seconds() << " s";
    ASSERT_LT(t.p_n.head<2>().norm(), 0.01) << "held by its skids in a 30 km/h wind";
  }
  EXPECT_DOUBLE_EQ(truth.back().header.stamp.seconds(), (kRuns - 1) / 200.0)
      << "stamped with the release";
  const nlohmann::json report = nlohmann::json::parse(world.report_json()).at("world");
  EXPECT_EQ(report.at("touchdowns").get<int>(), 0) << "never left the ground";
}

}  // namespace
