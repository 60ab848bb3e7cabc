// The wire interoperability ROS 2 users rely on, tried against a second DDS implementation:
// Cyclone DDS's subscriber (cyclone_subscriber.cpp: Cyclone's own types from the same IDL,
// ROS 2's type names) takes the landing taps and rt/alight/timing of `alight run` in
// another process; and the other way, a Cyclone writer recorded by alight-ground and read
// by its IDL reader. Loopback only, no multicast: Fast DDS by alight's loopback profile,
// Cyclone by loopback.xml beside this file.

#include "../framework/test_util.hpp"

#include <alight/mcap.hpp>
#include "idl.hpp"
#include "landing_codecs.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

using nlohmann::json;

namespace {

constexpr int kDomain = 174;  // of this suite's own; the DDS suites run one test at a time
// The least share of a tap's published samples Cyclone must take: discovery on
// loopback takes up to a second or so of the 8-s flight, and what a best-effort
// tap sends before it has matched Cyclone's reader is for nobody (measured: 141
// of 161 IMU samples on a loaded machine, all of them once matched).
constexpr double kTaken = 0.8;
const std::string kLandingGraph = std::string(ALIGHT_SOURCE_DIR) + "/tests/ground/landing_taps.xml";

}  // namespace

TEST(CycloneDds, TakesTheLandingTapsAndTheTimingUnderRos2TypeNames) {
  const std::string dir = testutil::temp_dir();
  const std::string d = std::to_string(kDomain);
  // Cyclone first, the flight a second later: the events topics reach it as they
  // would a ROS 2 node that was there before the vehicle, the telemetry as it flows.
  const auto r = testutil::run_command(
      "(CYCLONEDDS_URI=file://" CYCLONE_CONFIG " timeout 60 " CYCLONE_SUBSCRIBER " --domain " + d +
      " --seconds 11 > " + dir + "/cyclone.json & sleep 1; "
      "timeout 60 " ALIGHT_BIN " run " + kLandingGraph + " --duration 8 -q --dds-domain " + d + " --report " + dir +
      "/report.json"
      "; a=$?; wait $!; s=$?; echo \"alight: $a, cyclone_subscriber: $s\" >&2; [ $a -eq 0 ] && [ $s -eq 0 ])");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json got = json::parse(testutil::read_file(dir + "/cyclone.json"));
  // Every tap of the graph (the pose only once the pad is found and verified).
  for (const char* topic : {"rt/landing/imu", "rt/landing/image", "rt/landing/nav_state", "rt/landing/truth",
                            "rt/landing/detection", "rt/landing/ptu", "rt/landing/command", "rt/landing/status",
                            "rt/alight/timing"}) {
    ASSERT_TRUE(got.contains(topic)) << topic;
    EXPECT_EQ(got[topic]["matched_writers"], 1) << topic << ": " << got[topic].dump();
    EXPECT_GT(got[topic]["samples"].get<int>(), 0) << topic << ": " << got[topic].dump();
  }
  // What the flight published, Cyclone took: all of it on loopback once matched.
  const json report = json::parse(testutil::read_file(dir + "/report.json"));
  for (const json& tap : report["dds"]["taps"]) {
    const std::string topic = tap["topic"];
    ASSERT_TRUE(got.contains(topic)) << topic;
    EXPECT_GE(got[topic]["samples"].get<double>(), kTaken * tap["published"].get<double>())
        << topic << ": published " << tap["published"] << ", taken " << got[topic]["samples"];
  }
  EXPECT_GE(got["rt/alight/timing"]["samples"].get<double>(), kTaken * report["dds"]["timing_published"].get<double>());
  EXPECT_GT(got["rt/landing/imu"]["samples"].get<int>(), 100) << "20 Hz for 8 s";

  // Each type's fields where the IDL puts them, as Cyclone's own code reads them.
  const json& imu = got["rt/landing/imu"]["first"];
  EXPECT_EQ(imu["header"]["frame_id"], "body_frd");
  EXPECT_GT(imu["header"]["stamp"]["sec"].get<int64_t>(), 1'600'000'000) << "a realtime run stamps wall clock";
  EXPECT_EQ(imu["orientation_covariance0"], -1.0) << "no orientation";
  const json& image = got["rt/landing/image"]["first"];
  EXPECT_EQ(image["encoding"], "mono8");
  EXPECT_GT(image["width"].get<int>(), 0);
  EXPECT_EQ(image["bytes"].get<int>(), image["step"].get<int>() * image["height"].get<int>()) << image.dump();
  EXPECT_EQ(got["rt/landing/nav_state"]["first"]["header"]["frame_id"], "pad_ned");
  EXPECT_EQ(got["rt/landing/detection"]["first"]["header"]["frame_id"], "camera");
  EXPECT_FALSE(got["rt/landing/status"]["first"]["mode_name"].get<std::string>().empty());
  const json& timing = got["rt/alight/timing"]["first"];
  EXPECT_EQ(timing["header"]["frame_id"], "ground_interop");
  ASSERT_GT(timing["status"].size(), 10u) << "one status a stage";
  bool camera = false;
  for (const json& s : timing["status"]) {
    EXPECT_EQ(s["hardware_id"], "ground_interop");
    EXPECT_EQ(s["name"].get<std::string>().rfind("alight/ground_interop/", 0), 0u) << s.dump();
    if (s["name"] == "alight/ground_interop/camera") {
      camera = true;
      EXPECT_EQ(s["values"]["type"], "sim.camera");
      EXPECT_TRUE(s["values"].contains("runs")) << s.dump();
    }
  }
  EXPECT_TRUE(camera) << timing.dump();
  if (got["rt/landing/vision_pose"]["samples"].get<int>() > 0) {
    EXPECT_EQ(got["rt/landing/vision_pose"]["first"]["header"]["frame_id"], "pad_ned");
  }
}

TEST(CycloneDds, ItsImuWriterIsRecordedByTheGroundAndDecodesWithThePublishedIdl) {
  namespace ground = alight::ground;
  const std::string dir = testutil::temp_dir();
  const std::string d = std::to_string(kDomain + 2);
  constexpr int kCount = 100;
  // Cyclone's writer sends no schema: the ground records it without one after 5 s.
  const auto r = testutil::run_command(
      "(timeout 60 " ALIGHT_GROUND_BIN " record " + dir + "/cyclone.mcap --duration 9 --domain " + d +
      " & sleep 1; CYCLONEDDS_URI=file://" CYCLONE_CONFIG " timeout 60 " CYCLONE_PUBLISHER " --domain " + d +
      " --count " + std::to_string(kCount) + " --rate-hz 50; p=$?; wait $!; g=$?; "
      "echo \"cyclone_publisher: $p, alight-ground: $g\" >&2; [ $p -eq 0 ] && [ $g -eq 0 ])");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  alight::mcap::Contents c;
  ASSERT_FALSE(alight::mcap::read(dir + "/cyclone.mcap", c));
  uint16_t channel = 0;
  for (const auto& [id, ch] : c.channels)
    if (ch.topic == "rt/cyclone/imu") {
      channel = id;
      EXPECT_EQ(ch.metadata.at("dds_type"), "sensor_msgs::msg::dds_::Imu_");
      EXPECT_EQ(ch.metadata.at("qos"), "telemetry");
    }
  ASSERT_NE(channel, 0) << "the ground discovered Cyclone's writer";
  // Cyclone's bytes, read by the ground's own IDL reader with the IDL alight publishes.
  ground::IdlSchema idl;
  ASSERT_FALSE(idl.parse(landing_schema("sensor_msgs::msg::Imu")));
  int decoded = 0;
  for (const alight::mcap::Message& m : c.messages) {
    if (m.channel_id != channel) continue;
    ASSERT_GE(m.data.size(), 4u);
    EXPECT_EQ(m.data.substr(0, 2), std::string("\x00\x01", 2)) << "XCDR1, little-endian (CDR_LE)";
    const auto* bytes = reinterpret_cast<const unsigned char*>(m.data.data());
    const json s = idl.decode("sensor_msgs::msg::Imu", bytes, m.data.size());
    const int i = s["header"]["stamp"]["sec"].get<int>() - 1000;
    EXPECT_TRUE(i >= 0 && i < kCount) << s.dump();
    EXPECT_EQ(s["header"]["frame_id"], "cyclone");
    EXPECT_EQ(s["orientation_covariance"][0], -1.0);
    EXPECT_EQ(s["angular_velocity"]["x"], static_cast<double>(i));
    EXPECT_EQ(s["angular_velocity"]["y"], -static_cast<double>(i));
    EXPECT_EQ(s["angular_velocity"]["z"], 0.5 * i);
    EXPECT_EQ(s["linear_acceleration_covariance"][8], 0.0);
    ++decoded;
  }
  EXPECT_GE(decoded, kTaken * kCount) << "best effort on loopback";
  std::filesystem::remove_all(dir);
}
