// replay.video on files made here with GStreamer: every frame under the sim
// clock with the same stamps and pixels each time, looping, the recorded rate
// under the realtime clock, bad files; and the pad found by the detector in a
// lossless video of frames that `alight render` drew.

#include "camera_graph.hpp"
#include "gst_test_util.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace fs = std::filesystem;

namespace {

using alight::ClockKind;
using cameratest::graph;
using cameratest::param;
using cameratest::run_graph;
using cameratest::source_to_sink;

/// 40 frames of videotestsrc's ball at 25 Hz, 384x288, MJPEG in AVI (plugins-good).
std::string make_mjpeg_avi(const std::string& dir) {
  const std::string file = dir + "/ball.avi";
  const std::string error = gsttest::run_to_end(
      "videotestsrc num-buffers=40 pattern=ball ! video/x-raw,width=384,height=288,framerate=25/1 "
      "! jpegenc ! "
      "avimux ! filesink location=" +
      file);
  EXPECT_EQ(error, "");
  return file;
}

std::string replay_graph(const std::string& file, double duration_s, const std::string& params = "",
                         const std::string& attributes = "rate_hz=\"100\"") {
  return graph(source_to_sink("replay.video", param("file", file) + params, attributes),
               duration_s);
}

TEST(VideoReplay, UnderTheSimClockEveryFrameComesWithTheSameStampsAndPixelsEachTime) {
  const std::string dir = testutil::temp_dir();
  const std::string file = make_mjpeg_avi(dir);
  const std::string xml = replay_graph(file, 60, "", "rate_hz=\"100\" offset_ms=\"5\"");
  const auto a = run_graph(xml, ClockKind::kSim);
  ASSERT_EQ(a.result.exit_code, 0) << a.problems << a.err;
  EXPECT_EQ(a.result.stop_reason, "stage 'camera' finished: replayed 40 frames");
  const auto& sink = a.report.at("sink");
  ASSERT_EQ(sink.at("count"), 40);
  const std::vector<int64_t> stamps = cameratest::stamps(sink);
  for (size_t i = 0; i < stamps.size();
       ++i)  // from the first release (5 ms), the file's 40 ms a frame
    EXPECT_EQ(stamps[i], 5'000'000 + int64_t(i) * 40'000'000) << i;
  for (uint64_t i = 0; i < 40; ++i) EXPECT_EQ(cameratest::frame_numbers(sink)[i], i);
  EXPECT_EQ(a.report.at("camera").at("lockstep"), true);
  EXPECT_EQ(a.report.at("camera").at("dropped").at("queue"), 0);

  const auto b = run_graph(xml, ClockKind::kSim);
  ASSERT_EQ(b.result.exit_code, 0) << b.err;
  EXPECT_EQ(b.report.at("sink").at("hash"), sink.at("hash"));
  EXPECT_EQ(cameratest::stamps(b.report.at("sink")), stamps);
  fs::remove_all(dir);
}

TEST(VideoReplay, LoopsWithStampsGoingOnAcrossTheEnd) {
  const std::string dir = testutil::temp_dir();
  const std::string file = make_mjpeg_avi(dir);
  const auto r =
      run_graph(replay_graph(file, 1.0, param("loop", "true"), "rate_hz=\"100\" offset_ms=\"5\""),
                ClockKind::kSim);
  ASSERT_EQ(r.result.exit_code, 0) << r.problems << r.err;
  EXPECT_EQ(r.result.stop_reason, "duration reached");
  const std::vector<int64_t> stamps = cameratest::stamps(r.report.at("sink"));
  ASSERT_EQ(stamps.size(), 100u);  // one a run at 100 Hz: two and a half passes
  for (size_t i = 1; i < stamps.size(); ++i) EXPECT_EQ(stamps[i] - stamps[i - 1], 40'000'000) << i;
  EXPECT_EQ(r.report.at("camera").at("passes"), 3);
  fs::remove_all(dir);
}

TEST(VideoReplay, UnderTheRealtimeClockPlaysAtTheRecordedRate) {
  const std::string dir = testutil::temp_dir();
  const std::string file = make_mjpeg_avi(dir);
  const auto r = run_graph(replay_graph(file, 10), ClockKind::kRealtime);
  ASSERT_EQ(r.result.exit_code, 0) << r.problems << r.err;
  EXPECT_EQ(r.result.stop_reason, "stage 'camera' finished: replayed 40 frames");
  const std::vector<int64_t> stamps = cameratest::stamps(r.report.at("sink"));
  ASSERT_EQ(stamps.size(), 40u);
  for (size_t i = 1; i < stamps.size(); ++i) EXPECT_EQ(stamps[i] - stamps[i - 1], 40'000'000) << i;
  EXPECT_GT(stamps.front(), r.begin_ns);
  EXPECT_LT(stamps.back(), r.end_ns);
  EXPECT_GT(r.end_ns - r.begin_ns, 1'500'000'000);  // 1.56 s of video, not as fast as it decodes

  // Looped: the file again from its start, the stamps going on at the clock's pace.
  const auto looped =
      run_graph(replay_graph(file, 2.2, param("loop", "true")), ClockKind::kRealtime);
  ASSERT_EQ(looped.result.exit_code, 0) << looped.problems << looped.err;
  EXPECT_EQ(looped.result.stop_reason, "duration reached");
  EXPECT_EQ(looped.report.at("camera").at("passes"), 2);
  const std::vector<int64_t> again = cameratest::stamps(looped.report.at("sink"));
  ASSERT_GE(again.size(), 50u);  // 55 in 2.2 s
  for (size_t i = 1; i < again.size(); ++i) EXPECT_GT(again[i], again[i - 1]) << i;
  fs::remove_all(dir);
}

TEST(VideoReplay, AMissingOrBrokenFileIsAClearErrorAtStart) {
  const std::string dir = testutil::temp_dir();
  auto r = run_graph(replay_graph(dir + "/missing.avi", 1), ClockKind::kSim);
  EXPECT_EQ(r.result.exit_code, alight::kExitInvalid);
  EXPECT_NE(r.err.find("stage 'camera': start failed: file '" + dir +
                       "/missing.avi': No such file or directory"),
            std::string::npos)
      << r.err;
  testutil::write_file(dir + "/notes.avi", "not a video\n");
  r = run_graph(replay_graph(dir + "/notes.avi", 1), ClockKind::kSim);
  EXPECT_EQ(r.result.exit_code, alight::kExitInvalid);
  EXPECT_NE(
      r.err.find("start failed: pipeline 'filesrc location=\"" + dir + "/notes.avi\" ! decodebin"),
      std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("does not start: "), std::string::npos) << r.err;
  r = run_graph(replay_graph(dir, 1), ClockKind::kSim);
  EXPECT_NE(r.err.find("start failed: file '" + dir + "': a folder, not a file"), std::string::npos)
      << r.err;
  r = run_graph(replay_graph("", 1), ClockKind::kSim);
  EXPECT_NE(r.err.find("start failed: file: no video file given"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

TEST(VideoReplay, TheDetectorFindsThePadInALosslessVideoOfRenderedFrames) {
  const std::string dir = testutil::temp_dir();
  fs::create_directories(dir + "/frames");
  // 12 frames from 5 m, the camera sliding across the pad (and each its own noise).
  constexpr int kFrames = 12;
  for (int i = 0; i < kFrames; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "/frames/frame_%04d.png", i);
    const std::string command = std::string(ALIGHT_BIN) +
                                " render --camera " ALIGHT_SOURCE_DIR
                                "/cameras/default_384x288.yaml --rvec 3.1416,0,0 --tvec " +
                                std::to_string(-0.3 + 0.05 * i) + ",0.1,5 --seed " +
                                std::to_string(i + 1) + " --out " + dir + name;
    const testutil::CommandResult c = testutil::run_command(command);
    ASSERT_EQ(c.exit_code, 0) << command << "\n" << c.err;
  }
  // Uncompressed grey in Matroska: the pixels are the PNGs' to the bit.
  const std::string video = dir + "/pad.mkv";
  ASSERT_EQ(gsttest::run_to_end(
                "multifilesrc location=" + dir +
                "/frames/frame_%04d.png caps=image/png,framerate=10/1 ! pngdec ! videoconvert ! "
                "video/x-raw,format=GRAY8 ! matroskamux ! filesink location=" +
                video),
            "");
  // The graph of this folder: replay.video into vision.detector.
  std::vector<alight::Problem> problems;
  auto graph_file = alight::Graph::load(ALIGHT_SOURCE_DIR "/tests/camera/video_detector.xml",
                                        testutil::load_options({"camera.file=" + video}), problems);
  ASSERT_TRUE(graph_file) << (problems.empty() ? "" : problems.front().str());
  const alight::RunResult run = graph_file->run({.print_summary = false, .handle_signals = false});
  ASSERT_EQ(run.exit_code, 0) << run.stop_reason;
  EXPECT_EQ(run.stop_reason,
            "stage 'camera' finished: replayed " + std::to_string(kFrames) + " frames");
  const nlohmann::json found = nlohmann::json::parse(run.report_json).at("detector");
  EXPECT_EQ(found.at("frames"), kFrames);
  EXPECT_EQ(found.at("found"), kFrames) << found.dump();

  // The same pixels and detections as the PNG files themselves give through replay.images.
  const std::string detector =
      "<stage name=\"detector\" type=\"vision.detector\" trigger=\"image\"/>\n"
      "<connect from=\"camera.image\" to=\"detector.image\" queue=\"4\"/>\n";
  const auto from_video = run_graph(
      graph(source_to_sink("replay.video", param("file", video), "rate_hz=\"10\"") + detector, 60),
      ClockKind::kSim);
  ASSERT_EQ(from_video.result.exit_code, 0) << from_video.problems << from_video.err;
  EXPECT_EQ(from_video.report.at("sink").at("count"), kFrames);
  const auto from_files = run_graph(
      "<graph name=\"files\" duration_s=\"60\">\n<plugin_dir path=\"" SIM_CAMERA_TEST_PLUGIN_DIR
      "\"/>\n"
      "<plugin name=\"replay\"/><plugin name=\"vision\"/><plugin name=\"camtest\"/>\n" +
          source_to_sink("replay.images", param("dir", dir + "/frames"), "rate_hz=\"10\"") +
          detector + "</graph>\n",
      ClockKind::kSim);
  ASSERT_EQ(from_files.result.exit_code, 0) << from_files.problems << from_files.err;
  EXPECT_EQ(from_video.report.at("sink").at("hash"), from_files.report.at("sink").at("hash"));
  EXPECT_EQ(from_video.report.at("detector"), from_files.report.at("detector"));
  fs::remove_all(dir);
}

}  // namespace
