// Landings in the simulated world, through the framework, as a user runs them.

#include "test_util.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace {

namespace fs = std::filesystem;

const std::string kTruthVision = ALIGHT_SOURCE_DIR "/graphs/sim_landing_truth_vision.xml";

nlohmann::json land(const std::string& graph, std::vector<std::string> sets, uint64_t seed = 1) {
  std::vector<alight::Problem> problems;
  auto g = alight::Graph::load(graph, testutil::load_options(std::move(sets)), problems);
  std::string all;
  for (auto& p : problems) all += p.str() + "\n";
  EXPECT_TRUE(g) << all;
  if (!g) return {};
  auto r = g->run({.seed = seed, .print_summary = false, .handle_signals = false});
  EXPECT_EQ(r.exit_code, 0) << r.stop_reason;
  EXPECT_EQ(r.stop_reason, "stage 'judge' finished: landed");
  return nlohmann::json::parse(r.report_json);
}

void expect_good_landing(const nlohmann::json& l) {
  EXPECT_TRUE(l["success"].get<bool>()) << l.dump(2);
  EXPECT_LT(l["touchdown_error_m"].get<double>(), 0.10);
  EXPECT_GT(l["vz_mps"].get<double>(), 0.10);
  EXPECT_LT(l["vz_mps"].get<double>(), 0.40);
  EXPECT_LT(l["vhor_mps"].get<double>(), 0.15);
  EXPECT_LT(std::abs(l["heading_error_deg"].get<double>()), 5.0);
  std::vector<std::string> modes;
  for (auto& m : l["modes"]) modes.push_back(m["mode"]);
  EXPECT_EQ(modes, (std::vector<std::string>{"READY", "AIM", "APPROACH", "ALIGN", "DESCEND", "TOUCH_DOWN", "SHUT_OFF"}));
}

TEST(Landing, FilterAndControllerLandFromANearStartInWind) {
  auto r = land(kTruthVision, {"world.position_n=-4,3,-6", "world.wind_mean_kmh=20", "world.wind_from_deg=60",
                               "world.gust_kmh=30", "world.turbulence_kmh=4", "control.wind_kmh=20",
                               "control.wind_from_deg=60"});
  expect_good_landing(r["landing"]);
  EXPECT_NEAR(r["landing"]["target_heading_deg"].get<double>(), 60, 20) << "head wind, tempered by the sun";
  EXPECT_EQ(testutil::stage_report(r, "nav")["errors"], 0);
}

TEST(Landing, TheSameSeedFliesTheSameLanding) {
  const std::vector<std::string> sets = {"world.position_n=-3,2,-5", "world.turbulence_kmh=5"};
  auto a = land(kTruthVision, sets, 4), b = land(kTruthVision, sets, 4), c = land(kTruthVision, sets, 5);
  EXPECT_EQ(a["landing"].dump(), b["landing"].dump());
  EXPECT_NE(a["landing"].dump(), c["landing"].dump());
}

TEST(Landing, FiveSecondsWithoutVisionCostLittleHeight) {
  std::string dir = testutil::temp_dir();
  auto r = land(kTruthVision, {"world.position_n=-3,2,-6", "gate.mode=DESCEND", "gate.after_s=3", "gate.blackout_s=5",
                               "recorder.file=" + dir + "/flight.csv"});
  expect_good_landing(r["landing"]);
  // The height error of the filter when vision returns.
  std::ifstream in(dir + "/flight.csv");
  std::string header, line;
  std::getline(in, header);
  auto col = [&](const std::string& name) {
    std::stringstream ss(header);
    std::string h;
    for (int i = 0; std::getline(ss, h, ','); ++i)
      if (h == name) return i;
    return -1;
  };
  const int vision = col("vision"), true_d = col("true_d"), nav_d = col("nav_d"), t = col("t_s");
  double worst = 0, blind = 0, last_t = 0;
  bool seen = false;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    const double now = std::stod(f[t]);
    if (f[vision] == "1") {
      seen = true;
      blind = 0;
    } else if (seen) {
      blind += now - last_t;
      if (blind < 6) worst = std::max(worst, std::abs(std::stod(f[nav_d]) - std::stod(f[true_d])));
    }
    last_t = now;
  }
  EXPECT_LT(worst, 0.5) << "the paper's figure 8: height holds through a black-out";
  fs::remove_all(dir);
}

TEST(Campaign, RunsLandingsInParallelAndWritesItsResults) {
  std::string dir = testutil::temp_dir();
  auto r = testutil::run_command(std::string(ALIGHT_BIN) + " campaign --graph " + kTruthVision +
                                 " --runs 4 --jobs 2 --seed 3 --max-range 8 --out " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.err.find("[   4/5] 0 failed"), std::string::npos) << r.err;
  auto summary = nlohmann::json::parse(testutil::read_file(dir + "/summary.json"));
  EXPECT_EQ(summary["runs"], 4);
  EXPECT_EQ(summary["success_rate"], 1.0);
  for (const char* k : {"touchdown_error_m", "vz_mps", "vhor_mps"}) EXPECT_TRUE(summary.contains(k)) << k;
  EXPECT_GT(nlohmann::json::parse(testutil::read_file(dir + "/timing.json"))["realtime_factor"]
                .get<double>(),
            50.0);
  std::ifstream csv(dir + "/runs.csv");
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, 5);
  for (const char* png : {"touchdown_scatter.png", "landing_history.png", "blackout_altitude.png"})
    EXPECT_GT(fs::file_size(dir + "/" + png), 10000u) << png;
  // The same seed draws the same scenarios.
  std::string again = testutil::temp_dir();
  testutil::run_command(std::string(ALIGHT_BIN) + " campaign --graph " + kTruthVision +
                        " --runs 4 --jobs 2 --seed 3 --max-range 8 --no-plots --no-extra --out " + again);
  // runs.csv holds no CPU time (timing.csv does): the same, byte for byte.
  EXPECT_EQ(testutil::read_file(dir + "/runs.csv"), testutil::read_file(again + "/runs.csv"));
  // A run (forked from the campaign's process) flies again the same by hand,
  // as its .cmd file says.
  std::string cmd = testutil::read_file(dir + "/runs/run_0001.cmd");
  const std::string report = dir + "/runs/run_0001.json", again_report = again + "/by_hand.json";
  ASSERT_EQ(cmd.rfind("alight ", 0), 0u) << cmd;
  ASSERT_NE(cmd.find(report), std::string::npos) << cmd;
  cmd.replace(cmd.find(report), report.size(), again_report);
  auto by_hand = testutil::run_command(std::string(ALIGHT_BIN) + cmd.substr(6));
  ASSERT_EQ(by_hand.exit_code, 0) << by_hand.err;
  EXPECT_EQ(nlohmann::json::parse(testutil::read_file(report))["landing"],
            nlohmann::json::parse(testutil::read_file(again_report))["landing"]);
  fs::remove_all(dir);
  fs::remove_all(again);
}

}  // namespace

namespace {

TEST(Landing, TheMainJobLandsThroughTheCameraAndTheVisionSystem) {
  // graphs/sim_landing.xml from a near start: rendering, vision, exposure and
  // pan/tilt control, filter and controller all in the loop.
  auto r = land(ALIGHT_SOURCE_DIR "/graphs/sim_landing.xml",
                {"world.position_n=-4,2,-6", "world.heading_deg=30", "world.wind_mean_kmh=10", "world.wind_from_deg=200",
                 "control.wind_kmh=10", "control.wind_from_deg=200",
                 // engaged with the pad in view: pan to the pad's bearing −26.6°, tilt 55° down
                 "ptu.initial_pan_deg=-56.6", "ptu.initial_tilt_deg=55"});
  expect_good_landing(r["landing"]);
  const auto& detector = testutil::stage_report(r, "detector");
  EXPECT_EQ(detector["errors"], 0);
  EXPECT_GT(r["nav"]["accepted"].get<int>(), 400) << "vision fixes fused";
  EXPECT_EQ(r["paths"][0]["name"], "vision_latency");
  EXPECT_LT(r["paths"][0]["latency_ms"]["p99"].get<double>(), 150.0);
}

TEST(Campaign, RefusesOptionsOutOfRangeBeforeAnyRun) {
  std::string dir = testutil::temp_dir();
  const std::string base = std::string(ALIGHT_BIN) + " campaign --graph " + kTruthVision + " --runs 1 --out " + dir + "/c ";
  EXPECT_EQ(testutil::unexpected_refusals({
                {base + "--max-range -5", "--max-range: -5 is out of range (0, 1000]"},
                {base + "--min-range 10 --max-range 5", "alight campaign: --min-range 10 is more than --max-range 5"},
                {base + "--max-wind nan", "--max-wind: 'nan' is not a finite number"},
                {base + "--max-wind 1e308", "--max-wind: 1e+308 is out of range [0, 200]"},
                {base + "--timeout-s -1", "--timeout-s: -1 is out of range (0, 1e+09]"},
                {base + "--timeout-s nan", "--timeout-s: 'nan' is not a finite number"},
                {base + "--jobs 1000", "--jobs: 1000 is out of range [1, "},
            }),
            "");
  EXPECT_FALSE(fs::exists(dir + "/c")) << "nothing may start";
  fs::remove_all(dir);
}

TEST(Campaign, ANoWindCampaignFliesItsRuns) {
  std::string dir = testutil::temp_dir();
  auto r = testutil::run_command(std::string(ALIGHT_BIN) + " campaign --graph " + kTruthVision +
                                 " --runs 1 --jobs 1 --max-wind 0 --max-gust 0 --max-range 8 --no-plots --no-extra --out " +
                                 dir);
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const std::string cmd = testutil::read_file(dir + "/runs/run_0000.cmd");
  EXPECT_NE(cmd.find("'world.gust_kmh=0'"), std::string::npos) << cmd;
  EXPECT_EQ(cmd.find("nan"), std::string::npos) << cmd;
  auto summary = nlohmann::json::parse(testutil::read_file(dir + "/summary.json"));
  EXPECT_EQ(summary["success_rate"], 1.0);
  fs::remove_all(dir);
}

}  // namespace
