// graphs/sim_world.xml through the framework: the world, its sensors and the
// hover source run together, hold the target, and repeat bit for bit.

#include <alight/runtime.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const std::string kGraph = std::string(ALIGHT_SOURCE_DIR) + "/graphs/sim_world.xml";

std::string temp_dir() {
  std::string tmpl = (fs::temp_directory_path() / "alight-sim-test-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
  return tmpl;
}

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs the graph with `sets` for `seconds`; returns the report.
nlohmann::json run(std::vector<std::string> sets, double seconds, uint64_t seed) {
  alight::LoadOptions options;
  options.plugin_dirs = {ALIGHT_PLUGIN_DIR};
  options.default_plugin_dirs = false;
  options.sets = std::move(sets);
  std::vector<alight::Problem> problems;
  auto graph = alight::Graph::load(kGraph, options, problems);
  std::string all;
  for (const auto& p : problems) all += p.str() + "\n";
  EXPECT_TRUE(graph) << all;
  if (!graph) return {};
  alight::RunOptions run;
  run.duration_s = seconds;
  run.seed = seed;
  run.print_summary = false;
  run.handle_signals = false;
  const alight::RunResult r = graph->run(run);
  EXPECT_EQ(r.exit_code, alight::kExitOk) << r.stop_reason;
  return nlohmann::json::parse(r.report_json);
}

const nlohmann::json& stage(const nlohmann::json& report, const std::string& name) {
  for (const auto& s : report.at("stages"))
    if (s.at("name") == name) return s;
  throw std::runtime_error("no stage " + name);
}

const std::vector<std::string> kWindy = {"world.wind_mean_kmh=20", "world.wind_from_deg=45",
                                         "world.turbulence_kmh=20", "world.gust_kmh=30",
                                         "hover.settle_s=10"};

TEST(SimWorldGraph, HoldsItsHoverTargetInWindWithEverySensorAtItsRate) {
  constexpr double kSeconds = 30;
  constexpr double kHorizontalRms = 0.5, kVerticalRms = 0.3;  // [m], moderate turbulence and gusts
  const nlohmann::json report = run(kWindy, kSeconds, 3);
  const nlohmann::json& hover = report.at("hover");
  EXPECT_GT(hover.at("samples").get<int>(), 900);
  EXPECT_LT(hover.at("rms_horizontal_m").get<double>(), kHorizontalRms) << hover.dump();
  EXPECT_LT(hover.at("rms_vertical_m").get<double>(), kVerticalRms) << hover.dump();
  EXPECT_EQ(report.at("world").at("touchdowns").get<int>(), 0);
  // Every stage ran at its rate, without errors.
  const std::vector<std::pair<std::string, double>> rates = {
      {"world", 200}, {"gyro", 200}, {"accel", 66}, {"ptu", 100}, {"hover", 50}};
  for (const auto& [name, hz] : rates) {
    const nlohmann::json& s = stage(report, name);
    EXPECT_NEAR(s.at("runs").get<double>(), hz * kSeconds, 2) << name;
    EXPECT_EQ(s.at("errors").get<int>(), 0) << name;
  }
}

TEST(SimWorldGraph, TheSameSeedGivesIdenticalTruthAndAnotherSeedDoesNot) {
  const std::string dir = temp_dir();
  auto truth = [&](uint64_t seed, const std::string& file) {
    std::vector<std::string> sets = kWindy;
    sets.push_back("world.record_file=" + dir + "/" + file);
    run(sets, 5, seed);
    return read(dir + "/" + file);
  };
  const std::string a = truth(8, "a.csv"), b = truth(8, "b.csv"), c = truth(9, "c.csv");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 1 + 1000);  // header + 5 s at 200 Hz
  EXPECT_TRUE(a == b) << "two runs with seed 8 differ";
  EXPECT_FALSE(a == c) << "seeds 8 and 9 gave the same wind";
  fs::remove_all(dir);
}

}  // namespace
