// replay.images: a simulated flight's frames, written by vision.frame_writer,
// played back through the detector: the same pixels, the same frame numbers,
// the same detections. Bad folders and files: clear errors naming them.

#include "test_util.hpp"

#include <alight/runtime.hpp>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace {

using testutil::stage_report;
using testutil::temp_dir;

struct GraphRun {
  alight::RunResult result;
  nlohmann::json report;
  std::string err;  // stderr
};

/// Runs `xml` (the camera tests' stages found too) to its end, quietly.
GraphRun run_graph(const std::string& xml) {
  std::vector<alight::Problem> problems;
  auto graph = testutil::load(xml, problems);
  std::string all;
  for (const auto& p : problems) all += p.str() + "\n";
  EXPECT_TRUE(graph) << all;
  if (!graph) return {};
  GraphRun r;
  testing::internal::CaptureStderr();
  r.result = graph->run({.print_summary = false, .handle_signals = false});
  r.err = testing::internal::GetCapturedStderr();
  if (!r.result.report_json.empty()) r.report = nlohmann::json::parse(r.result.report_json);
  return r;
}

/// The detector and an image sink after `source`'s image port.
std::string vision_after(const std::string& source) {
  return "<stage name=\"detector\" type=\"vision.detector\" trigger=\"image\"/>\n"
         "<stage name=\"sink\" type=\"camtest.image_sink\" trigger=\"image\"/>\n"
         "<connect from=\"" + source + "\" to=\"detector.image\" queue=\"4\"/>\n"
         "<connect from=\"" + source + "\" to=\"sink.image\" queue=\"4\"/>\n";
}

std::string replay_graph(const std::string& frames, const std::string& params = "") {
  return "<graph name=\"replay\" clock=\"sim\" duration_s=\"60\">\n"
         "<plugin_dir path=\"" SIM_CAMERA_TEST_PLUGIN_DIR "\"/>\n"
         "<plugin name=\"replay\"/><plugin name=\"vision\"/><plugin name=\"camtest\"/>\n"
         "<stage name=\"camera\" type=\"replay.images\" rate_hz=\"20\">"
         "<param name=\"dir\" value=\"" + frames + "\"/>" + params + "</stage>\n" +
         vision_after("camera.image") + "</graph>\n";
}

std::vector<uint64_t> frame_numbers(const nlohmann::json& sink) {
  std::vector<uint64_t> numbers;
  for (const auto& f : sink.at("frames")) numbers.push_back(f.at("frame"));
  return numbers;
}

TEST(Replay, RecordedFramesGiveTheSamePixelsAndDetections) {
  const std::string dir = temp_dir(), frames = dir + "/frames";
  // A simulated hover in front of the pad: the camera's frames to the
  // detector, to a sink that hashes their pixels, and to PNG files.
  const GraphRun recorded = run_graph(
      "<graph name=\"record\" clock=\"sim\" duration_s=\"3\">\n"
      "<include file=\"" ALIGHT_SOURCE_DIR "/graphs/sim_camera.xml\"/>\n"
      "<plugin_dir path=\"" SIM_CAMERA_TEST_PLUGIN_DIR "\"/>\n"
      "<plugin name=\"vision\"/><plugin name=\"camtest\"/>\n" +
          vision_after("camera.image") +
          "<stage name=\"frames\" type=\"vision.frame_writer\" trigger=\"image\">"
          "<param name=\"dir\" value=\"" + frames + "\"/></stage>\n"
          "<connect from=\"camera.image\" to=\"frames.image\" queue=\"4\"/>\n</graph>\n");
  ASSERT_EQ(recorded.result.exit_code, 0) << recorded.err;
  const nlohmann::json& original = recorded.report.at("sink");
  ASSERT_GE(original.at("count").get<int>(), 50);
  ASSERT_GE(recorded.report.at("detector").at("found").get<int>(), 50) << recorded.report.dump();

  const GraphRun replayed = run_graph(replay_graph(frames));
  ASSERT_EQ(replayed.result.exit_code, 0) << replayed.err;
  EXPECT_EQ(replayed.result.stop_reason,
            "stage 'camera' finished: replayed " + std::to_string(original.at("count").get<int>()) +
                " frames");
  const nlohmann::json& again = replayed.report.at("sink");
  EXPECT_EQ(again.at("count"), original.at("count"));
  EXPECT_EQ(again.at("hash"), original.at("hash"));  // every pixel of every frame
  EXPECT_EQ(frame_numbers(again), frame_numbers(original));
  EXPECT_EQ(replayed.report.at("detector"), recorded.report.at("detector"));
  EXPECT_EQ(replayed.report.at("camera").at("sent"), original.at("count"));

  // Looped: the folder twice over in a run long enough for it.
  const GraphRun looped = run_graph(replay_graph(frames, "<param name=\"loop\" value=\"true\"/>"));
  EXPECT_EQ(looped.result.stop_reason, "duration reached");
  EXPECT_EQ(looped.report.at("camera").at("sent"), 60 * 20);
  fs::remove_all(dir);
}

TEST(Replay, BadFoldersAndFilesAreClearErrors) {
  const std::string dir = temp_dir();
  // No folder, an empty one.
  GraphRun r = run_graph(replay_graph(dir + "/missing"));
  EXPECT_EQ(r.result.exit_code, alight::kExitInvalid);
  EXPECT_NE(r.err.find("stage 'camera': start failed: dir '" + dir + "/missing': "),
            std::string::npos)
      << r.err;
  fs::create_directories(dir + "/empty");
  testutil::write_file(dir + "/empty/notes.txt", "not an image\n");
  r = run_graph(replay_graph(dir + "/empty"));
  EXPECT_EQ(r.result.exit_code, alight::kExitInvalid);
  EXPECT_NE(r.err.find("dir '" + dir + "/empty': no image files"), std::string::npos) << r.err;

  // A broken file among good ones: told by name and counted, the others played;
  // a frame of another size: the same.
  const std::string frames = dir + "/frames";
  fs::create_directories(frames);
  const auto pgm = [&](const std::string& name, int w, int h) {
    std::ofstream f(frames + "/" + name, std::ios::binary);
    f << "P5\n" << w << " " << h << "\n255\n" << std::string(static_cast<size_t>(w) * h, '\x80');
  };
  pgm("a.pgm", 16, 8);
  testutil::write_file(frames + "/b.png", "not a PNG");
  pgm("c.pgm", 16, 8);
  pgm("d.pgm", 8, 8);
  pgm("e.pgm", 16, 8);
  pgm("frame_123456789012345678901234567890.pgm", 16, 8);  // a frame number too long: its index
  r = run_graph(replay_graph(frames));
  EXPECT_EQ(r.result.exit_code, 0) << r.err;
  EXPECT_EQ(r.report.at("sink").at("count"), 4);
  EXPECT_EQ(frame_numbers(r.report.at("sink")), (std::vector<uint64_t>{0, 1, 2, 3}));
  EXPECT_EQ(stage_report(r.report, "camera").at("errors"), 2);
  EXPECT_NE(r.err.find(frames + "/b.png: not a readable image"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(frames + "/d.pgm: 8x8, the frames before it 16x8"), std::string::npos)
      << r.err;
  fs::remove_all(dir);
}

}  // namespace
