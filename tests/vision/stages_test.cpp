// The vision, exposure and PTU stages through the framework, on graphs of the
// test plugin's synthetic scene.

#include <alight/runtime.hpp>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <filesystem>
#include <numbers>
#include <string>

#include <unistd.h>

namespace {

const std::string kCamera = ALIGHT_SOURCE_DIR "/cameras/default_384x288.yaml";

struct GraphRun {
  int exit_code = -1;
  std::string stop_reason;
  nlohmann::json report;
  std::string problems;
};

GraphRun run_graph(const std::string& body, double seconds, std::vector<std::string> sets = {}) {
  alight::LoadOptions lo;
  lo.plugin_dirs = {ALIGHT_TEST_PLUGIN_DIR, ALIGHT_PLUGIN_DIR};
  lo.default_plugin_dirs = false;
  lo.sets = std::move(sets);
  std::vector<alight::Problem> problems;
  const std::string xml =
      "<graph seed=\"3\">\n<plugin name=\"vision\"/><plugin name=\"exposure\"/>"
      "<plugin name=\"ptu\"/><plugin name=\"vision_testkit\"/>\n" +
      body + "\n</graph>\n";
  GraphRun r;
  auto g = alight::Graph::load_string(xml, ALIGHT_SOURCE_DIR "/tests/vision/stages_test.xml", lo,
                                      problems);
  for (const auto& p : problems) r.problems += p.str() + "\n";
  if (!g) return r;
  auto result = g->run({.duration_s = seconds, .print_summary = false, .handle_signals = false});
  r.exit_code = result.exit_code;
  r.stop_reason = result.stop_reason;
  if (!result.report_json.empty()) r.report = nlohmann::json::parse(result.report_json);
  return r;
}

const nlohmann::json& stage(const nlohmann::json& report, const std::string& name) {
  for (const auto& s : report.at("stages"))
    if (s.at("name") == name) return s;
  throw std::runtime_error("no stage " + name);
}

std::string scene(const std::string& params) {
  return R"(<stage name="scene" type="vision_test.scene" rate_hz="100">
    <param name="camera_file" value=")" +
         kCamera + "\"/>" + params + "</stage>\n";
}

const char* kDetector = R"(
  <stage name="vision" type="vision.detector" trigger="image">
    <param name="camera_file" value="%CAMERA%"/>
  </stage>)";

std::string detector(const std::string& camera = kCamera) {
  std::string s = kDetector;
  s.replace(s.find("%CAMERA%"), 8, camera);
  return s;
}

TEST(VisionStages, DetectorAndToBodyGiveTheVehiclePoseAtEachExposure) {
  const GraphRun r = run_graph(scene(R"(<param name="distance_m" value="8"/>)") + detector() + R"(
    <stage name="to_body" type="vision.to_body" trigger="detection"/>
    <stage name="check" type="vision_test.pose_check" trigger="pose"/>
    <stage name="sink" type="vision_test.detection_sink" trigger="detection"/>
    <connect from="scene.image" to="vision.image"/>
    <connect from="vision.detection" to="to_body.detection"/>
    <connect from="scene.ptu" to="to_body.ptu" queue="64"/>
    <connect from="to_body.pose" to="check.pose" queue="8"/>
    <connect from="scene.truth" to="check.truth" queue="16"/>
    <connect from="vision.detection" to="sink.detection" queue="8"/>)",
                               3.0);
  ASSERT_EQ(r.exit_code, 0) << r.problems << r.stop_reason;
  const auto& check = r.report.at("check");
  EXPECT_GE(check["poses"].get<int>(), 70);
  EXPECT_EQ(check["valid"], check["poses"]);
  EXPECT_EQ(check["unmatched"], 0);
  // 8 m away: well under 0.5 % of the range, and attitude to a fraction of a degree.
  EXPECT_LT(check["max_position_error_m"].get<double>(), 0.04);
  EXPECT_LT(check["max_attitude_error_rad"].get<double>(), 0.5 * std::numbers::pi / 180);
  // Covariances that fit the errors (3 degrees of freedom).
  EXPECT_GT(check["mean_nees"].get<double>(), 0.3);
  EXPECT_LT(check["mean_nees"].get<double>(), 9.0);
  EXPECT_EQ(r.report.at("sink")["triplet"], 4);
  EXPECT_EQ(stage(r.report, "vision")["errors"], 0);
  EXPECT_EQ(stage(r.report, "to_body")["errors"], 0);
}

TEST(VisionStages, FrameWriterWritesTheFramesItIsAskedFor) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("alight_frames_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  // Frames every 40 ms; every second one from 0.1 s to 0.5 s.
  const GraphRun r = run_graph(scene(R"(<param name="distance_m" value="6"/>)") + R"(
    <stage name="frames" type="vision.frame_writer" trigger="image">
      <param name="dir" value=")" + dir.string() + R"("/>
      <param name="every" value="2"/><param name="from_s" value="0.1"/><param name="to_s" value="0.5"/>
    </stage>
    <connect from="scene.image" to="frames.image" queue="4"/>)",
                               1.0);
  ASSERT_EQ(r.exit_code, 0) << r.problems << r.stop_reason;
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty());
  EXPECT_EQ(r.report.at("frames")["written"], static_cast<int>(files.size()));
  EXPECT_LE(files.size(), 6u);
  for (const auto& f : files) {
    const std::string name = f.filename().string();
    ASSERT_EQ(name.rfind("frame_", 0), 0u) << name;
    const double t = std::stod(name.substr(name.find("_t") + 2));
    EXPECT_GE(t, 0.1) << name;
    EXPECT_LE(t, 0.5) << name;
    const cv::Mat img = cv::imread(f.string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(img.type(), CV_8UC1) << name;
    EXPECT_EQ(img.cols, 384);
    EXPECT_EQ(img.rows, 288);
  }
  // A folder it cannot create fails the start (the message, on stderr, names it).
  const GraphRun bad = run_graph(scene("") + R"(
    <stage name="frames" type="vision.frame_writer" trigger="image">
      <param name="dir" value="/proc/alight_no_such_dir"/></stage>
    <connect from="scene.image" to="frames.image"/>)",
                                 0.2);
  EXPECT_EQ(bad.exit_code, alight::kExitInvalid) << bad.problems;
  std::filesystem::remove_all(dir);
}

TEST(VisionStages, PaperModeRunsToo) {
  const GraphRun r = run_graph(scene(R"(<param name="distance_m" value="5"/>)") + detector() + R"(
    <stage name="to_body" type="vision.to_body" trigger="detection"/>
    <stage name="check" type="vision_test.pose_check" trigger="pose"/>
    <connect from="scene.image" to="vision.image"/>
    <connect from="vision.detection" to="to_body.detection"/>
    <connect from="scene.ptu" to="to_body.ptu" queue="64"/>
    <connect from="to_body.pose" to="check.pose" queue="8"/>
    <connect from="scene.truth" to="check.truth" queue="16"/>)",
                               1.0, {"vision.mode=paper"});
  ASSERT_EQ(r.exit_code, 0) << r.problems << r.stop_reason;
  EXPECT_EQ(r.report.at("check")["valid"], r.report.at("check")["poses"]);
  EXPECT_LT(r.report.at("check")["max_position_error_m"].get<double>(), 0.05);
}

TEST(VisionStages, BadCalibrationStopsTheGraphBeforeTheFirstTick) {
  const GraphRun r = run_graph(scene("") + detector("/nonexistent/camera.yaml") + R"(
    <connect from="scene.image" to="vision.image"/>)",
                               0.5);
  EXPECT_EQ(r.exit_code, alight::kExitInvalid) << r.problems;
}

TEST(VisionStages, ImagesOfTheWrongSizeAreCountedErrors) {
  const GraphRun r = run_graph(
      scene("") + detector(ALIGHT_SOURCE_DIR "/tests/vision/data/camera_640x480.yaml") + R"(
    <stage name="sink" type="vision_test.detection_sink" trigger="detection"/>
    <connect from="scene.image" to="vision.image"/>
    <connect from="vision.detection" to="sink.detection" queue="8"/>)",
      0.5);
  ASSERT_EQ(r.exit_code, 0) << r.problems << r.stop_reason;
  EXPECT_GT(stage(r.report, "vision")["errors"].get<int>(), 5);
  EXPECT_EQ(r.report.at("sink")["found"], 0);
}

TEST(VisionStages, ToBodyWithoutPtuAnglesReportsInvalidPoses) {
  // The PTU states never arrive (the scene's are not connected): no pose.
  const GraphRun r = run_graph(scene(R"(<param name="distance_m" value="6"/>)") + detector() + R"(
    <stage name="silent" type="vision_test.scene" rate_hz="1">
      <param name="camera_file" value=")" +
                                   kCamera + R"("/><param name="frame_every" value="1000"/></stage>
    <stage name="to_body" type="vision.to_body" trigger="detection">
      <param name="max_extrapolation_s" value="0"/></stage>
    <stage name="check" type="vision_test.pose_check" trigger="pose"/>
    <connect from="scene.image" to="vision.image"/>
    <connect from="vision.detection" to="to_body.detection"/>
    <connect from="silent.ptu" to="to_body.ptu" queue="4"/>
    <connect from="to_body.pose" to="check.pose" queue="8"/>
    <connect from="scene.truth" to="check.truth" queue="16"/>)",
                               0.5);
  ASSERT_EQ(r.exit_code, 0) << r.problems << r.stop_reason;
  EXPECT_GT(r.report.at("check")["poses"].get<int>(), 5);
  EXPECT_EQ(r.report.at("check")["valid"], 0);
  EXPECT_GT(stage(r.report, "to_body")["errors"].get<int>(), 5);
}

TEST(ExposureStage, BringsADarkPadIntoTheTargetRange) {
  // Starts at a quarter of the light: the pad's white near 50.
  const GraphRun r = run_graph(
      scene(R"(<param name="distance_m" value="6"/><param name="shutter_s" value="0.001"/>)") +
          detector() + R"(
    <stage name="exposure" type="exposure.control" trigger="detection"/>
    <stage name="sink" type="vision_test.detection_sink" trigger="detection"/>
    <stage name="commands" type="vision_test.command_sink" trigger="exposure"/>
    <connect from="scene.image" to="vision.image"/>
    <connect from="vision.detection" to="exposure.detection"/>
    <connect from="exposure.command" to="scene.exposure" delay="true"/>
    <connect from="exposure.command" to="commands.exposure" queue="8"/>
    <connect from="vision.detection" to="sink.detection" queue="8"/>)",
      2.0);
  ASSERT_EQ(r.exit_code, 0) << r.problems << r.stop_reason;
  const auto& sink = r.report.at("sink");
  EXPECT_GT(sink["background"].get<double>(), 165);
  EXPECT_LT(sink["background"].get<double>(), 215);
  EXPECT_GT(sink["shutter_s"].get<double>(), 0.003);
  EXPECT_GT(r.report.at("commands")["exposures"].get<int>(), 30);
}

TEST(PtuStage, CentresThePad) {
  const GraphRun r = run_graph(
      scene(R"(<param name="distance_m" value="7"/><param name="ptu_offset" value="0.2"/>)"
            R"(<param name="orbit_rate" value="0.1"/>)") +
          detector() + R"(
    <stage name="ptu_control" type="ptu.control" trigger="detection">
      <param name="camera_file" value=")" +
          kCamera + R"("/></stage>
    <stage name="sink" type="vision_test.detection_sink" trigger="detection"/>
    <stage name="commands" type="vision_test.command_sink" trigger="ptu"/>
    <connect from="scene.image" to="vision.image"/>
    <connect from="vision.detection" to="ptu_control.detection"/>
    <connect from="scene.ptu" to="ptu_control.ptu" queue="64"/>
    <connect from="ptu_control.command" to="scene.ptu_command" delay="true"/>
    <connect from="ptu_control.command" to="commands.ptu" queue="8"/>
    <connect from="vision.detection" to="sink.detection" queue="8"/>)",
      2.0);
  ASSERT_EQ(r.exit_code, 0) << r.problems << r.stop_reason;
  const auto& sink = r.report.at("sink");
  EXPECT_EQ(sink["found"], sink["count"]);
  // 0.2 rad ≈ 90 px off at first; centred to a few pixels.
  EXPECT_LT(sink["center_offset_px"].get<double>(), 5.0);
  EXPECT_EQ(stage(r.report, "ptu_control")["errors"], 0);
}

}  // namespace
