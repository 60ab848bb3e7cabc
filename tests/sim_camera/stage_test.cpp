// The stage sim.camera through the framework: a small graph with a truth
// source, optional PTU and exposure sources, and an image sink.

#include "test_scenes.hpp"

#include <sim_camera/camera_pose.hpp>
#include <sim_camera/exposure_model.hpp>
#include <sim_camera/pad_renderer.hpp>

#include <alight/runtime.hpp>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>

namespace fs = std::filesystem;

namespace {

std::string temp_dir() {
  std::string tmpl = (fs::temp_directory_path() / "alight-camera-XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
  return tmpl;
}

struct GraphRun {
  nlohmann::json report;
  int exit_code = 0;
};

/// Runs `stages` (XML) in a sim graph of `duration_s` with seed `seed`.
GraphRun run_graph(const std::string& stages, double duration_s, uint64_t seed,
                   const std::string& dir) {
  const std::string xml =
      "<graph name=\"camera_test\" clock=\"sim\">\n<plugin name=\"sim_camera\"/>\n"
      "<plugin name=\"camtest\"/>\n" +
      stages + "\n</graph>\n";
  alight::LoadOptions options;
  options.plugin_dirs = {SIM_CAMERA_TEST_PLUGIN_DIR, ALIGHT_PLUGIN_DIR};
  options.default_plugin_dirs = false;
  std::vector<alight::Problem> problems;
  auto graph = alight::Graph::load_string(xml, dir + "/graph.xml", options, problems);
  std::string all;
  for (const auto& p : problems) all += p.str() + "\n";
  EXPECT_TRUE(graph) << all;
  if (!graph) return {};
  const alight::RunResult r = graph->run(
      {.duration_s = duration_s, .seed = seed, .print_summary = false, .handle_signals = false});
  return {nlohmann::json::parse(r.report_json), r.exit_code};
}

const nlohmann::json& stage(const nlohmann::json& report, const std::string& name) {
  for (const auto& s : report.at("stages"))
    if (s.at("name") == name) return s;
  throw std::runtime_error("no stage " + name);
}

/// What the stage must have rendered: the library's frame at that pose, exposed without noise.
cv::Mat expected_frame(const sim_camera::CameraPose& pose, double shutter_s, double gain,
                       uint64_t ground_seed) {
  sim_camera::Scene scene;
  scene.ground_seed = ground_seed;
  const sim_camera::PadRenderer renderer(camtest::default_camera(), camtest::default_pad(), scene);
  const std::vector<float> L = renderer.render(pose);
  sim_camera::SensorModel sensor;
  sensor.noise = false;
  cv::Mat out(renderer.height(), renderer.width(), CV_8UC1);
  sim_camera::expose(L, sensor, {shutter_s, gain}, 1, std::span<uint8_t>(out.data, out.total()));
  return out;
}

const char* kHover = R"(
  <stage name="truth" type="camtest.truth" rate_hz="100"/>
  <stage name="camera" type="sim.camera" rate_hz="20" offset_ms="5">
    <param name="noise" value="false"/>
    <param name="shadow" value="false"/>
    <param name="ground_seed" value="7"/>
  </stage>
  <stage name="sink" type="camtest.image_sink" trigger="image"><param name="save_file" value="last.pgm"/></stage>
  <connect from="truth.truth" to="camera.truth"/>
  <connect from="camera.image" to="sink.image" queue="4"/>)";

TEST(CameraStage, LooksStraightDownWithoutAPtuAndStampsTheMiddleOfTheExposure) {
  const std::string dir = temp_dir();
  const GraphRun run = run_graph(kHover, 1.0, 3, dir);
  ASSERT_EQ(run.exit_code, 0);
  const auto& sink = run.report.at("sink");
  ASSERT_EQ(sink.at("count"), 20);
  for (int i = 0; i < 20; ++i) {
    const auto& f = sink.at("frames")[i];
    EXPECT_EQ(f.at("stamp_ns"),
              (5 + 50 * i) * 1000000LL - 2000000LL);  // released at 5 + 50 i ms, 4 ms shutter
    EXPECT_EQ(f.at("frame"), i);
    EXPECT_EQ(f.at("shutter_s"), 0.004);
    EXPECT_EQ(f.at("gain"), 1.0);
    EXPECT_EQ(f.at("w"), 384);
    EXPECT_EQ(f.at("h"), 288);
  }
  EXPECT_EQ(run.report.at("camera").at("frames"), 20);
  EXPECT_EQ(stage(run.report, "camera").at("errors"), 0);
  // The frame: body 5.5 m above the pad, the camera 0.3 m forward (north) and
  // 0.5 m below it, looking straight down with the nose at the top.
  const cv::Mat image = cv::imread(dir + "/last.pgm", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(image.empty());
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  sim_camera::CameraPose pose;
  pose.R_c_p = R;
  pose.t_c_p = -R * Eigen::Vector3d(0, 0.3, 5.0);
  const cv::Mat expected = expected_frame(pose, 0.004, 1.0, 7);
  EXPECT_EQ(cv::norm(image, expected, cv::NORM_INF), 0);
  fs::remove_all(dir);
}

TEST(CameraStage, UsesThePtuAnglesAndTheExposureCommand) {
  const std::string dir = temp_dir();
  const double tilt = std::atan2(3.5, 7.7);
  const std::string stages = R"(
  <stage name="truth" type="camtest.truth" rate_hz="100"><param name="position_n_m" value="-8, 0, -4"/></stage>
  <stage name="ptu" type="camtest.ptu" rate_hz="100"><param name="tilt_deg" value=")" +
                             std::to_string(tilt * 180 / std::numbers::pi) +
                             R"("/><param name="pan_deg" value="3"/></stage>
  <stage name="exposure" type="camtest.exposure" rate_hz="5"/>
  <stage name="camera" type="sim.camera" rate_hz="20" offset_ms="5">
    <param name="noise" value="false"/>
    <param name="shadow" value="false"/>
    <param name="ground_seed" value="9"/>
  </stage>
  <stage name="sink" type="camtest.image_sink" trigger="image"><param name="save_file" value="last.pgm"/></stage>
  <connect from="truth.truth" to="camera.truth"/>
  <connect from="ptu.ptu" to="camera.ptu"/>
  <connect from="exposure.exposure" to="camera.exposure"/>
  <connect from="camera.image" to="sink.image" queue="4"/>)";
  const GraphRun run = run_graph(stages, 0.5, 3, dir);
  ASSERT_EQ(run.exit_code, 0);
  const auto& frames = run.report.at("sink").at("frames");
  ASSERT_EQ(frames.size(), 10u);
  for (const auto& f : frames) {
    EXPECT_EQ(f.at("shutter_s"), 0.002);
    EXPECT_EQ(f.at("gain"), 1.5);
    EXPECT_EQ(f.at("stamp_ns").get<int64_t>() % 50000000,
              4000000);  // released 5 ms after the tick, less half of 2 ms
  }
  const cv::Mat image = cv::imread(dir + "/last.pgm", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(image.empty());
  const sim_camera::CameraPose pose = sim_camera::camera_pose_from_vehicle(
      {-8, 0, -4}, Eigen::Quaterniond::Identity(), 3 * std::numbers::pi / 180,
      std::stod(std::to_string(tilt * 180 / std::numbers::pi)) * std::numbers::pi / 180,
      {0.3, 0, 0.5});
  EXPECT_EQ(cv::norm(image, expected_frame(pose, 0.002, 1.5, 9), cv::NORM_INF), 0);
  // And the pad is in view near the centre: a dark pattern about the principal point.
  const cv::Mat centre = image(cv::Rect(142, 94, 100, 100));
  double lo, hi;
  cv::minMaxLoc(centre, &lo, &hi);
  EXPECT_LT(lo, 0.2 * hi);
  fs::remove_all(dir);
}

TEST(CameraStage, AnExposureCentredOnTimeZeroKeepsItsStamp) {
  // Released at 2 ms with a 4 ms shutter: the middle of the first exposure is
  // t = 0, which the framework would read as "unset"; it is kept 1 ns early.
  const std::string stages =
      std::regex_replace(std::string(kHover), std::regex(R"(offset_ms="5")"), R"(offset_ms="2")");
  const std::string dir = temp_dir();
  const GraphRun run = run_graph(stages, 0.2, 3, dir);
  ASSERT_EQ(run.exit_code, 0);
  const auto& frames = run.report.at("sink").at("frames");
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(frames[0].at("stamp_ns"), -1);
  EXPECT_EQ(frames[1].at("stamp_ns"), 50000000);
  fs::remove_all(dir);
}

TEST(CameraStage, SameSeedSameImagesOtherSeedOther) {
  const std::string stages = std::regex_replace(
      std::string(kHover), std::regex(R"(<param name="noise" value="false"/>)"), "");
  const std::string dir = temp_dir();
  const std::string a = run_graph(stages, 0.3, 11, dir).report.at("sink").at("hash");
  const std::string b = run_graph(stages, 0.3, 11, dir).report.at("sink").at("hash");
  const std::string c = run_graph(stages, 0.3, 12, dir).report.at("sink").at("hash");
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  fs::remove_all(dir);
}

TEST(CameraStage, BlursWhenTheVehicleMovesFast) {
  // 10 m/s at 5 m: 4 cm in 4 ms, 3.7 px: a streak, or four sub-exposures a frame.
  const std::string stages = std::regex_replace(
      std::string(kHover),
      std::regex(R"(<stage name="truth" type="camtest.truth" rate_hz="100"/>)"),
      R"(<stage name="truth" type="camtest.truth" rate_hz="100"><param name="velocity_n_m_s" value="10, 0, 0"/></stage>)");
  const std::string dir = temp_dir();
  // Straight translation over flat ground moves the whole image alike: one
  // streaked frame each.
  const GraphRun run = run_graph(stages, 0.5, 1, dir);
  ASSERT_EQ(run.exit_code, 0);
  EXPECT_EQ(run.report.at("camera").at("streaked"), 10);
  EXPECT_EQ(run.report.at("camera").at("blurred"), 0);
  EXPECT_EQ(run.report.at("camera").at("sub_exposures"), 10);
  // Streaks off: sub-exposures.
  const GraphRun subs = run_graph(
      std::regex_replace(stages, std::regex(R"(<param name="noise" value="false"/>)"),
                         R"(<param name="noise" value="false"/><param name="blur_streak_tolerance_px" value="0"/>)"),
      0.5, 1, dir);
  ASSERT_EQ(subs.exit_code, 0);
  EXPECT_EQ(subs.report.at("camera").at("streaked"), 0);
  EXPECT_EQ(subs.report.at("camera").at("blurred"), 10);
  EXPECT_EQ(subs.report.at("camera").at("sub_exposures"), 40);
  fs::remove_all(dir);
}

TEST(CameraStage, NonFiniteTruthIsAnErrorOfThatFrame) {
  const std::string stages = std::regex_replace(
      std::string(kHover),
      std::regex(R"(<stage name="truth" type="camtest.truth" rate_hz="100"/>)"),
      R"(<stage name="truth" type="camtest.truth" rate_hz="20"><param name="nan_at" value="3"/></stage>)");
  const std::string dir = temp_dir();
  const GraphRun run = run_graph(stages, 0.5, 1, dir);
  EXPECT_EQ(run.exit_code, 0);  // on_error continues by default
  EXPECT_EQ(stage(run.report, "camera").at("errors"), 1);
  EXPECT_EQ(run.report.at("sink").at("count"), 9);
  fs::remove_all(dir);
}

struct Command {
  int exit_code;
  std::string err;
};

Command run_alight(const std::string& args, const std::string& dir) {
  const std::string err = dir + "/stderr";
  const int status =
      std::system((std::string(ALIGHT_BIN) + " " + args + " >/dev/null 2>" + err).c_str());
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, ss.str()};
}

TEST(CameraStage, BadCalibrationOrPadFileFailsStartNamingTheFile) {
  const std::string dir = temp_dir();
  std::ofstream(dir + "/broken.yaml") << "%YAML:1.0\n---\nimage_width: 384\n";
  std::ofstream(dir + "/broken_pad.xml")
      << "<pad name=\"x\" size_m=\"2\" inner_ratios=\"0 0.3\"></pad>\n";
  auto graph = [&](const std::string& param) {
    std::ofstream(dir + "/g.xml") << R"(<graph name="bad" clock="sim" duration_s="0.2">
  <plugin name="sim_camera"/>
  <plugin name="camtest"/>
  <stage name="truth" type="camtest.truth" rate_hz="100"/>
  <stage name="camera" type="sim.camera" rate_hz="20">)"
                                  << param << R"(</stage>
  <connect from="truth.truth" to="camera.truth"/>
</graph>
)";
    return run_alight("run -q --plugin-dir " SIM_CAMERA_TEST_PLUGIN_DIR " " + dir + "/g.xml", dir);
  };
  Command c = graph(R"(<param name="camera_file" value="broken.yaml"/>)");
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("broken.yaml"), std::string::npos) << c.err;
  EXPECT_NE(c.err.find("'camera'"), std::string::npos) << c.err;
  EXPECT_NE(c.err.find("image_height"), std::string::npos) << c.err;  // what is missing
  c = graph(R"(<param name="camera_file" value="missing.yaml"/>)");
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("missing.yaml"), std::string::npos) << c.err;
  c = graph(R"(<param name="pad_file" value="broken_pad.xml"/>)");
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("broken_pad.xml"), std::string::npos) << c.err;
  // The defaults (installed calibration and pad) start and run.
  c = graph("");
  EXPECT_EQ(c.exit_code, 0) << c.err;
  fs::remove_all(dir);
}

}  // namespace
