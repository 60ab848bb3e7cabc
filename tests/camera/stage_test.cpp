// camera.gstreamer in graphs, on videotestsrc pipelines: frames at their size
// and rate, stamped on the graph's clock; wrong sizes, unparsable pipelines
// and absent devices refused; a pipeline that stops gives stage errors, not a
// hang; exposure commands without a V4L2 device warned once; bad parameters.

#include "camera_graph.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace {

using alight::ClockKind;
using cameratest::graph;
using cameratest::param;
using cameratest::run_graph;
using cameratest::source_to_sink;
using testutil::stage_report;

/// videotestsrc at 384x288 (the default camera file's size), grey.
std::string test_source(const std::string& source_options, int fps, int width = 384,
                        int height = 288) {
  return "videotestsrc " + source_options + " ! video/x-raw,width=" + std::to_string(width) +
         ",height=" + std::to_string(height) + ",framerate=" + std::to_string(fps) +
         "/1 ! videoconvert ! video/x-raw,format=GRAY8 ! appsink name=sink";
}

std::string camera_graph(const std::string& pipeline, double duration_s,
                         const std::string& params = "",
                         const std::string& attributes = "rate_hz=\"200\"") {
  return graph(source_to_sink("camera.gstreamer", param("pipeline", pipeline) + params, attributes),
               duration_s);
}

int count_of(const std::string& text, const std::string& part) {
  int n = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

TEST(GstreamerStage, LiveFramesAreStampedOnTheGraphsClockAtThePipelinesRate) {
  const auto r = run_graph(camera_graph(test_source("is-live=true pattern=ball", 30), 1.5),
                           ClockKind::kRealtime);
  ASSERT_EQ(r.result.exit_code, 0) << r.problems << r.err;
  const auto& sink = r.report.at("sink");
  const std::vector<int64_t> stamps = cameratest::stamps(sink);
  ASSERT_GE(stamps.size(), 35u) << r.report.dump();  // 45 in 1.5 s, less the pipeline's start
  ASSERT_LE(stamps.size(), 50u);                     // (and those of the stage's start)
  // Stamps on CLOCK_MONOTONIC (the realtime clock): within the run, 1/30 s
  // apart for each frame number between them. On a loaded machine the capture
  // thread may fall behind and frames be lost: counted as gaps in the numbers.
  EXPECT_GT(stamps.front(), r.begin_ns);
  EXPECT_LT(stamps.back(), r.end_ns);
  constexpr int64_t kTolerance_ns =
      1'000'000;  // videotestsrc's stamps are exact; the offset's error is µs
  const std::vector<uint64_t> numbers = cameratest::frame_numbers(sink);
  uint64_t missing = 0;
  for (size_t i = 1; i < stamps.size(); ++i) {
    ASSERT_GT(numbers[i], numbers[i - 1]);
    missing += numbers[i] - numbers[i - 1] - 1;
    EXPECT_NEAR(stamps[i] - stamps[i - 1], int64_t(numbers[i] - numbers[i - 1]) * 33'333'333,
                kTolerance_ns)
        << i;
  }
  const auto& camera = r.report.at("camera");
  // Every frame not sent was counted: those between and those before the first sent (numbered from
  // 0).
  EXPECT_EQ(camera.at("dropped").at("gaps").get<uint64_t>() +
                camera.at("dropped").at("queue").get<uint64_t>(),
            missing + numbers.front());
  EXPECT_LE(missing, 5u);
  for (const auto& f : sink.at("frames")) {
    EXPECT_EQ(f.at("w"), 384);
    EXPECT_EQ(f.at("h"), 288);
  }
  EXPECT_EQ(camera.at("live"), true);
  EXPECT_EQ(camera.at("sent"), stamps.size());
  EXPECT_LE(camera.at("late"), 3);  // sent more than 100 ms after the exposure: only under load
  EXPECT_LT(camera.at("clock").at("uncertainty_ns").get<int64_t>(), 1'000'000);
  EXPECT_LT(std::abs(camera.at("clock").at("drift_ns").get<int64_t>()), 1'000'000);
  EXPECT_EQ(stage_report(r.report, "camera").at("errors"), 0);
}

TEST(GstreamerStage, ANonLivePipelinePlaysAtItsRateOnTheClock) {
  // late_ms 0.1: every frame sent more than 0.1 ms after its stamp counts as
  // late, as nearly all are (the stage looks for frames every 5 ms).
  // queue_frames 16: the graph may start late on a loaded machine; none is dropped waiting for it.
  const auto r = run_graph(camera_graph(test_source("num-buffers=20", 50), 2.0,
                                        param("late_ms", "0.1") + param("queue_frames", "16")),
                           ClockKind::kRealtime);
  ASSERT_EQ(r.result.exit_code, 0) << r.problems << r.err;
  const std::vector<int64_t> stamps = cameratest::stamps(r.report.at("sink"));
  ASSERT_EQ(stamps.size(), 20u) << r.report.at("camera").dump() << r.report.at("sink").dump();
  for (size_t i = 1; i < stamps.size(); ++i) EXPECT_EQ(stamps[i] - stamps[i - 1], 20'000'000) << i;
  EXPECT_EQ(r.report.at("camera").at("live"), false);
  EXPECT_GE(r.report.at("camera").at("late"), 18);
  EXPECT_EQ(r.report.at("camera").at("dropped").at("queue"), 0);
  // Played at 50 Hz, not as fast as possible: the last frame 0.38 s after the first.
  EXPECT_GT(stamps.back() - r.begin_ns, 380'000'000);
}

TEST(GstreamerStage, UnderTheSimClockFramesComeOneARunStampedMidExposure) {
  const std::string xml = camera_graph(test_source("pattern=snow", 25), 0.5,
                                       param("shutter_ms", "4"), "rate_hz=\"20\" offset_ms=\"10\"");
  const auto a = run_graph(xml, ClockKind::kSim);
  ASSERT_EQ(a.result.exit_code, 0) << a.problems << a.err;
  const std::vector<int64_t> stamps = cameratest::stamps(a.report.at("sink"));
  ASSERT_EQ(stamps.size(), 10u);
  for (size_t i = 0; i < stamps.size(); ++i)  // first release 10 ms, 40 ms a frame, half of 4 ms
    EXPECT_EQ(stamps[i], 10'000'000 + int64_t(i) * 40'000'000 + 2'000'000);
  for (const auto& f : a.report.at("sink").at("frames")) EXPECT_EQ(f.at("shutter_s"), 0.004);
  const auto b = run_graph(xml, ClockKind::kSim);
  EXPECT_EQ(b.report.at("sink").at("hash"),
            a.report.at("sink").at("hash"));  // videotestsrc's snow is seeded
}

TEST(GstreamerStage, FramesOfAnotherSizeThanTheCameraFileAreRefusedNamingBoth) {
  // Known before the first frame (a prerolled pipeline): refused at start.
  auto r = run_graph(camera_graph(test_source("", 30, 640, 480), 1), ClockKind::kRealtime);
  EXPECT_EQ(r.result.exit_code, alight::kExitInvalid);
  EXPECT_NE(r.err.find("stage 'camera': start failed: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("frames of 640x480, but camera file '"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("default_384x288.yaml' is 384x288"), std::string::npos) << r.err;
  // Known only once frames come (a live source): each refused, a stage error.
  const std::string dir = testutil::temp_dir();
  r = run_graph(camera_graph(test_source("is-live=true", 30, 640, 480), 0.5), ClockKind::kRealtime,
                {}, dir);
  ASSERT_EQ(r.result.exit_code, 0) << r.problems << r.err;
  EXPECT_EQ(r.report.at("sink").at("count"), 0);
  EXPECT_GE(r.report.at("camera").at("refused").at("size"), 5);
  EXPECT_GE(stage_report(r.report, "camera").at("errors"), 5);
  const std::vector<nlohmann::json> events = testutil::read_jsonl(dir + "/deadline.jsonl");
  const auto error = std::find_if(events.begin(), events.end(),
                                  [](const auto& e) { return e.at("event") == "error"; });
  ASSERT_NE(error, events.end());
  EXPECT_NE(error->at("message").template get<std::string>().find("is 640x480, but camera file '"),
            std::string::npos)
      << error->dump();
  std::filesystem::remove_all(dir);
}

TEST(GstreamerStage, AnUnparsablePipelineOrAnAbsentDeviceIsRefusedAtStart) {
  auto r = run_graph(camera_graph("videotestsrc ! nosuchelement", 1), ClockKind::kRealtime);
  EXPECT_EQ(r.result.exit_code, alight::kExitInvalid);
  EXPECT_NE(r.err.find("stage 'camera': start failed: pipeline 'videotestsrc ! nosuchelement' does "
                       "not parse: no "
                       "element \"nosuchelement\""),
            std::string::npos)
      << r.err;
  r = run_graph(camera_graph("v4l2src device=/dev/video99", 1), ClockKind::kRealtime);
  EXPECT_EQ(r.result.exit_code, alight::kExitInvalid);
  EXPECT_NE(r.err.find("start failed: pipeline 'v4l2src device=/dev/video99 ! videoconvert ! "
                       "video/x-raw,format=GRAY8 ! appsink name=sink' does not start: "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("Cannot identify device '/dev/video99'"), std::string::npos) << r.err;
}

TEST(GstreamerStage, APipelineThatStopsGivesStageErrorsAfterTheTimeoutNotAHang) {
  const std::string dir = testutil::temp_dir();
  const auto r = run_graph(camera_graph(test_source("is-live=true num-buffers=5", 30), 1.5,
                                        param("timeout_s", "0.4"), "rate_hz=\"50\""),
                           ClockKind::kRealtime, {}, dir);
  ASSERT_EQ(r.result.exit_code, 0) << r.problems << r.err;
  EXPECT_EQ(r.report.at("sink").at("count"), 5);
  const int errors = stage_report(r.report, "camera").at("errors");
  EXPECT_GE(errors, 20);  // about 50 Hz × (1.5 − 0.17 − 0.4) s
  EXPECT_EQ(r.report.at("camera").at("timeouts"), errors);
  std::vector<double> error_times;
  for (const auto& e : testutil::read_jsonl(dir + "/deadline.jsonl"))
    if (e.at("event") == "error") {
      error_times.push_back(e.at("t"));
      EXPECT_NE(e.at("message").get<std::string>().find(
                    "(timeout_s 0.4): the pipeline reached the end of its stream"),
                std::string::npos)
          << e.dump();
    }
  ASSERT_FALSE(error_times.empty());
  EXPECT_GT(error_times.front(),
            0.4);  // frames were taken from t = 0 on: none is an error before the timeout

  // With on_error="stop" the graph's policy ends the run soon after the timeout.
  const auto stopped =
      run_graph(camera_graph(test_source("is-live=true num-buffers=5", 30), 30,
                             param("timeout_s", "0.3"), "rate_hz=\"50\" on_error=\"stop\""),
                ClockKind::kRealtime);
  EXPECT_EQ(stopped.result.exit_code, alight::kExitStageFailed) << stopped.err;
  EXPECT_LT(stopped.end_ns - stopped.begin_ns, 5'000'000'000);
  std::filesystem::remove_all(dir);
}

TEST(GstreamerStage, AnErrorWhileStreamingIsAStageErrorNamedInTheTimeoutsAfterIt) {
  // identity error-after=5: the pipeline fails after its fifth frame, as an unplugged camera would.
  const std::string dir = testutil::temp_dir();
  const auto r = run_graph(
      camera_graph("videotestsrc is-live=true ! video/x-raw,width=384,height=288,framerate=30/1 "
                   "! identity error-after=5 name=failing",
                   1.0, param("timeout_s", "0.3"), "rate_hz=\"50\""),
      ClockKind::kRealtime, {}, dir);
  ASSERT_EQ(r.result.exit_code, 0) << r.problems << r.err;
  EXPECT_EQ(r.report.at("sink").at("count"), 4);  // the fifth is the one refused
  EXPECT_GE(r.report.at("camera").at("pipeline_errors"),
            1);  // and videotestsrc's own, as its stream ends
  std::vector<std::string> messages;
  for (const auto& e : testutil::read_jsonl(dir + "/deadline.jsonl"))
    if (e.at("event") == "error") messages.push_back(e.at("message"));
  ASSERT_GE(messages.size(), 2u);
  EXPECT_EQ(messages.front().rfind("pipeline error: failing: ", 0), 0u) << messages.front();
  EXPECT_NE(messages.back().find("; last pipeline error: "), std::string::npos) << messages.back();
  EXPECT_EQ(stage_report(r.report, "camera").at("errors"), messages.size());
  std::filesystem::remove_all(dir);
}

TEST(GstreamerStage, ExposureCommandsWithoutAV4l2DeviceAreWarnedOnceAndIgnored) {
  const std::string stages =
      source_to_sink("camera.gstreamer", param("pipeline", test_source("is-live=true", 30)) +
                                             param("shutter_ms", "3") + param("gain", "2")) +
      "<stage name=\"exposure\" type=\"camtest.exposure\" rate_hz=\"20\"/>\n"
      "<connect from=\"exposure.exposure\" to=\"camera.exposure\"/>\n";
  const auto r = run_graph(graph(stages, 1.0), ClockKind::kRealtime);
  ASSERT_EQ(r.result.exit_code, 0) << r.problems << r.err;
  EXPECT_EQ(
      count_of(r.err, "exposure commands ignored: no V4L2 device in the pipeline (no v4l2src)"), 1)
      << r.err;
  EXPECT_EQ(stage_report(r.report, "camera").at("errors"), 0);
  EXPECT_GE(r.report.at("camera").at("exposure").at("commands"), 10);
  EXPECT_EQ(r.report.at("camera").at("exposure").at("applied"), 0);
  ASSERT_GE(r.report.at("sink").at("count"), 20);
  for (const auto& f : r.report.at("sink").at("frames")) {  // the parameters', not the commands'
    EXPECT_EQ(f.at("shutter_s"), 0.003);
    EXPECT_EQ(f.at("gain"), 2.0);
  }
}

TEST(GstreamerStage, BadParametersAreClearErrorsBeforeTheFirstFrame) {
  const std::string ok = test_source("", 30);
  // Out of range, or not a number: the graph does not load.
  for (const auto& [set, expected] : std::vector<std::pair<std::string, std::string>>{
           {"camera.timeout_s=nan", "not a finite number"},
           {"camera.timeout_s=0", "timeout_s"},
           {"camera.queue_frames=0", "queue_frames"},
           {"camera.shutter_ms=-1", "shutter_ms"},
           {"camera.late_ms=inf", "late_ms"}}) {
    const auto r = run_graph(camera_graph(ok, 1), ClockKind::kRealtime, {set});
    EXPECT_TRUE(r.report.is_null()) << set;
    EXPECT_NE(r.problems.find(expected), std::string::npos) << set << ": " << r.problems;
    EXPECT_NE(r.problems.find("camera"), std::string::npos) << set << ": " << r.problems;
  }
  // No pipeline, no camera file: refused at start, naming the parameter.
  auto r = run_graph(camera_graph("", 1), ClockKind::kRealtime);
  EXPECT_EQ(r.result.exit_code, alight::kExitInvalid);
  EXPECT_NE(r.err.find("stage 'camera': start failed: pipeline: no pipeline given"),
            std::string::npos)
      << r.err;
  r = run_graph(camera_graph(ok, 1, param("camera_file", "/nonexistent/cam.yaml")),
                ClockKind::kRealtime);
  EXPECT_EQ(r.result.exit_code, alight::kExitInvalid);
  EXPECT_NE(r.err.find("start failed: camera_file: /nonexistent/cam.yaml"), std::string::npos)
      << r.err;
}

}  // namespace
