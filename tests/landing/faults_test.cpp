// The landing system's answers to faults (docs/faults.md), flown in the main
// job from a near start: a frozen camera, an IMU's NaNs and spikes, a filter
// or a controller that dies, and a campaign that gives every run a fault.

#include "test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace {

namespace fs = std::filesystem;

const std::string kMainJob = ALIGHT_SOURCE_DIR "/graphs/sim_landing.xml";

// A near start with the pad in view (as Landing.TheMainJobLandsThroughTheCameraAndTheVisionSystem).
const std::vector<std::string> kNearStart = {"world.position_n=-4,2,-6", "world.heading_deg=30",
                                             "ptu.initial_pan_deg=-56.6", "ptu.initial_tilt_deg=55"};

nlohmann::json fly(std::vector<std::string> sets, std::vector<std::string> faults, double duration_s,
                   alight::RunResult& result) {
  std::vector<alight::Problem> problems;
  sets.insert(sets.begin(), kNearStart.begin(), kNearStart.end());
  auto g = alight::Graph::load(kMainJob, testutil::load_options(std::move(sets)), problems);
  EXPECT_TRUE(g);
  if (!g) return {};
  alight::RunOptions options{.duration_s = duration_s, .seed = 3, .print_summary = false, .handle_signals = false};
  options.faults = std::move(faults);
  result = g->run(options);
  return nlohmann::json::parse(result.report_json);
}

double speed(const nlohmann::json& v) { return std::hypot(v[0].get<double>(), v[1].get<double>(), v[2].get<double>()); }

TEST(Faults, AFrozenCameraIsNotBelievedAndTheLandingGoesOn) {
  alight::RunResult result;
  auto r = fly({"camera.freeze_s=12,2"}, {}, 300, result);
  EXPECT_EQ(result.stop_reason, "stage 'judge' finished: landed");
  EXPECT_EQ(r["camera"]["frozen"], 40);    // 2 s at 20 Hz
  EXPECT_EQ(r["detector"]["frozen"], 40);  // every one of them seen for what it is
  EXPECT_TRUE(r["landing"]["success"].get<bool>());
}

TEST(Faults, TheFilterRefusesAnImusNaNsAndSpikes) {
  alight::RunResult result;
  auto r = fly({"gyro.nan_probability=0.01", "accel.spike_probability=0.01", "accel.spike_size=30"}, {}, 300, result);
  EXPECT_GT(r["gyro"]["nans"].get<int>(), 20);
  EXPECT_GT(r["accel"]["spikes"].get<int>(), 5);
  EXPECT_EQ(result.stop_reason, "stage 'judge' finished: landed");
  EXPECT_TRUE(r["landing"]["success"].get<bool>()) << r["landing"].dump(2);
}

TEST(Faults, ADeadFilterLeavesTheVehicleHoveringInTheAutopilotsHold) {
  // The filter throws at 20 s and is disabled (its on_fault); the controller
  // stops commanding within nav_timeout_s; the autopilot's failsafe holds.
  alight::RunResult result;
  auto r = fly({}, {"throw:nav@20"}, 60, result);
  EXPECT_EQ(result.exit_code, 0) << result.stop_reason;
  EXPECT_EQ(testutil::stage_report(r, "nav")["faults"], 1);
  EXPECT_GT(r["control"]["nav_silent_runs"].get<int>(), 1900);  // 40 s at 50 Hz, less the timeout
  EXPECT_EQ(r["world"]["failsafes"], 1);
  EXPECT_EQ(r["world"]["touchdowns"], 0);
  EXPECT_LT(speed(r["world"]["final_v_n"]), 0.2);
  EXPECT_LT(r["world"]["final_p_n"][2].get<double>(), -2.0) << "still in the air";
}

TEST(Faults, ACampaignGivesEachRunItsFaultAndSaysHowItEnded) {
  std::string dir = testutil::temp_dir();
  auto r = testutil::run_command(std::string(ALIGHT_BIN) + " campaign --graph " + kMainJob +
                                 " --runs 2 --jobs 2 --max-range 8 --seed 5 --faults stage_throw,ptu_stall"
                                 " --no-plots --no-extra --out " + dir);
  EXPECT_NE(r.exit_code, 2) << r.err;
  const std::string csv = testutil::read_file(dir + "/runs.csv");
  EXPECT_NE(csv.find(",fault_kind,fault,outcome\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",stage_throw,\"throw:"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",ptu_stall,\"stall:ptu@"), std::string::npos) << csv;
  EXPECT_NE(testutil::read_file(dir + "/runs/run_0000.cmd").find("'--fault' 'throw:"), std::string::npos);
  auto summary = nlohmann::json::parse(testutil::read_file(dir + "/summary.json"));
  for (const char* kind : {"stage_throw", "ptu_stall"}) {
    const auto& k = summary["faults"][kind];
    EXPECT_EQ(k["runs"], 1) << summary.dump(2);
    EXPECT_EQ(k["landed"].get<int>() + k["hovering"].get<int>() + k["failed"].get<int>(), 1);
  }
  fs::remove_all(dir);
}

}  // namespace
