// Replay (docs/recording.md): a recording replayed into the graph that recorded it
// gives the same messages bit for bit; into an edited graph it runs and `alight diff`
// names what changed; a recording of another message layout is refused. The landing
// graph recorded in a realtime run (images, IMU, PTU) replays deterministically.

#include "test_util.hpp"

#include <alight/mcap.hpp>
#include <alight/runtime.hpp>

#include <gtest/gtest.h>

namespace {

using nlohmann::json;
namespace mcap = alight::mcap;

constexpr const char* kTutorial = ALIGHT_SOURCE_DIR "/graphs/tutorial.xml";
constexpr const char* kLanding = ALIGHT_SOURCE_DIR "/graphs/sim_landing.xml";

std::string alight_cmd() {
  return std::string(ALIGHT_BIN) + " ";
}

testutil::CommandResult must(const std::string& command) {
  auto r = testutil::run_command(command);
  EXPECT_EQ(r.exit_code, 0) << command << "\n" << r.err;
  return r;
}

TEST(Replay, ASimRecordingReplayedIntoItsGraphGivesEveryMessageBitForBit) {
  const std::string dir = testutil::temp_dir();
  must(alight_cmd() + "run -q " + kTutorial + " --record " + dir +
       "/a.mcap --record-ports filter.out");
  must(alight_cmd() + "replay -q " + dir + "/a.mcap " + kTutorial + " --record " + dir +
       "/b.mcap --record-ports filter.out");
  const auto d = testutil::run_command(alight_cmd() + "diff " + dir + "/a.mcap " + dir +
                                       "/b.mcap --json " + dir + "/d.json");
  EXPECT_EQ(d.exit_code, 0) << d.out << d.err;
  const json j = json::parse(testutil::read_file(dir + "/d.json"));
  EXPECT_EQ(j["topics"]["filter.out"]["identical"], 2000);
}

TEST(Replay, AnEditedGraphRunsOnTheRecordingAndTheDiffNamesWhatChanged) {
  const std::string dir = testutil::temp_dir();
  must(alight_cmd() + "run -q " + kTutorial + " --record " + dir +
       "/a.mcap --record-ports filter.out");
  must(alight_cmd() + "replay -q " + dir + "/a.mcap " + kTutorial +
       " --set filter.cutoff_hz=1 --record " + dir + "/b.mcap --record-ports filter.out");
  const auto d = testutil::run_command(alight_cmd() + "diff " + dir + "/a.mcap " + dir +
                                       "/b.mcap --json " + dir + "/d.json");
  EXPECT_EQ(d.exit_code, 1) << d.out << d.err;
  EXPECT_NE(d.out.find("filter.out (tutorial.Sample): 2000 vs 2000 messages"), std::string::npos)
      << d.out;
  const json j = json::parse(testutil::read_file(dir + "/d.json"));
  const json& f = j["topics"]["filter.out"];
  EXPECT_EQ(f["first_difference"]["field"], "value");
  EXPECT_GT(f["fields"][0]["max_abs_diff"].get<double>(), 0.0);
  EXPECT_EQ(j["topics"]["source.signal"]["identical"], 2000)
      << "the replayed source is the flight's";
}

TEST(Replay, ARecordingOfAnotherMessageLayoutIsRefusedNotMisread) {
  const std::string dir = testutil::temp_dir();
  // As an older build would have written it: tutorial.Sample with a float value.
  mcap::Writer w;
  ASSERT_FALSE(w.open(dir + "/old.mcap", "zstd", "", 1 << 20, "alight 0.1.0"));
  w.add_metadata("alight.run",
                 {{"clock", "sim"}, {"start_time_ns", "0"}, {"stamp_offset_ns", "0"}});
  const uint16_t s = w.add_schema("tutorial.Sample", "alight.layout", "header.v1; f32 value");
  for (const char* port : {"source.signal", "source.truth"}) {
    mcap::Message m;
    m.channel_id = w.add_channel(s, port, "alight.record.v1", {{"source", "true"}});
    m.data = std::string(64 + 4, '\0');
    w.write(m);
  }
  ASSERT_FALSE(w.close());
  const auto r =
      testutil::run_command(alight_cmd() + "replay -q " + dir + "/old.mcap " + kTutorial);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("port 'source.signal' was recorded with another layout of tutorial.Sample"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("recorded:   header.v1; f32 value"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("this build: header.v1; f64 value"), std::string::npos) << r.err;
}

TEST(Replay, FilesThatAreNoFlightRecordingAreRefusedWithTheirName) {
  const std::string dir = testutil::temp_dir();
  testutil::write_file(dir + "/junk.mcap", "not an mcap file");
  auto r = testutil::run_command(alight_cmd() + "replay -q " + dir + "/junk.mcap " + kTutorial);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(dir + "/junk.mcap' is not an MCAP file"), std::string::npos) << r.err;
  mcap::Writer w;
  ASSERT_FALSE(w.open(dir + "/taps.mcap"));
  ASSERT_FALSE(w.close());
  r = testutil::run_command(alight_cmd() + "replay -q " + dir + "/taps.mcap " + kTutorial);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("is not an alight flight recording"), std::string::npos) << r.err;
  must(alight_cmd() + "run -q " + kTutorial + " --record " + dir + "/a.mcap");
  r = testutil::run_command(alight_cmd() + "replay -q " + dir + "/a.mcap " + kTutorial +
                            " --replace filter");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--replace filter: the recording has no port of stage 'filter'"),
            std::string::npos)
      << r.err;
}

// The proof: the landing graph flown in realtime for a few seconds, its camera,
// IMUs and pan/tilt unit recorded with what the vision, the filter and the controller
// made of them; replayed into the same graph under the sim clock. The replay's own
// recording replayed again gives every downstream message bit for bit, and replaying
// the flight twice gives the same messages.
TEST(Replay, TheLandingGraphRecordedInRealtimeReplaysDeterministically) {
  const std::string dir = testutil::temp_dir();
  const std::string sensors =
      " --record-ports camera.image --record-ports gyro.imu --record-ports accel.imu "
      "--record-ports ptu.state";
  const std::string downstream =
      " --record-ports detector.detection --record-ports nav.state "
      "--record-ports control.command --record-ports control.status";
  const std::string replace = " --replace camera --replace gyro --replace accel --replace ptu";
  must(alight_cmd() + "run -q " + kLanding +
       " --clock realtime --duration 4 --no-rt-priorities --dds off --record " + dir +
       "/flight.mcap" + sensors + downstream + " --report " + dir + "/flight.json");
  mcap::Contents flight;
  ASSERT_FALSE(mcap::read(dir + "/flight.mcap", flight));
  size_t images = 0;
  for (const auto& m : flight.messages)
    images += flight.channels.at(m.channel_id).topic == "camera.image";
  EXPECT_GT(images, 40u) << "20 Hz images for 4 s";
  // Foxglove's view of the images: sensor_msgs/Image in CDR, one for each recorded image.
  size_t views = 0;
  for (const auto& m : flight.messages) {
    const mcap::Channel& ch = flight.channels.at(m.channel_id);
    if (ch.topic != "/camera/image") continue;
    ++views;
    EXPECT_EQ(ch.message_encoding, "cdr");
    EXPECT_EQ(flight.schemas.at(ch.schema_id).name, "sensor_msgs::msg::Image");
    EXPECT_EQ(flight.schemas.at(ch.schema_id).encoding, "omgidl");
  }
  EXPECT_EQ(views, images);
  EXPECT_TRUE(flight.metadata.count("alight.end"));

  for (const char* name : {"r1", "r2"})
    must(alight_cmd() + "replay -q " + dir + "/flight.mcap " + kLanding + replace + " --record " +
         dir + "/" + name + ".mcap" + sensors + downstream);
  must(alight_cmd() + "replay -q " + dir + "/r1.mcap " + kLanding + replace + " --record " + dir +
       "/r3.mcap" + sensors + downstream);
  auto d = testutil::run_command(alight_cmd() + "diff " + dir + "/r1.mcap " + dir + "/r2.mcap");
  EXPECT_EQ(d.exit_code, 0) << "the same flight replayed twice:\n" << d.out;
  d = testutil::run_command(alight_cmd() + "diff " + dir + "/r1.mcap " + dir + "/r3.mcap --json " +
                            dir + "/d.json");
  EXPECT_EQ(d.exit_code, 0) << "a replay's recording replayed into the same graph:\n" << d.out;
  const json j = json::parse(testutil::read_file(dir + "/d.json"));
  for (const char* topic :
       {"detector.detection", "nav.state", "control.command", "control.status"}) {
    EXPECT_GT(j["topics"][topic]["count_a"].get<size_t>(), 10u) << topic;
    EXPECT_EQ(j["topics"][topic]["identical"], j["topics"][topic]["count_a"]) << topic;
  }
  // The replayed images are the flight's, pixel for pixel (their stamps moved to the replay's
  // clock).
  d = testutil::run_command(alight_cmd() + "diff " + dir + "/flight.mcap " + dir +
                            "/r1.mcap --json " + dir + "/f.json");
  const json f = json::parse(testutil::read_file(dir + "/f.json"));
  EXPECT_EQ(f["topics"]["camera.image"]["count_a"], f["topics"]["camera.image"]["count_b"]);
  for (const auto& field : f["topics"]["camera.image"]["fields"]) {
    if (field["field"] == "header.stamp_s") continue;
    EXPECT_EQ(field["max_abs_diff"], 0.0) << field.dump();
  }
}

}  // namespace
