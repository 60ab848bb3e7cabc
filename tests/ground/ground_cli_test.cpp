// alight-ground's command line: the exit codes in every --help, --domain and
// --dds-profile after the command as before it, ROS_DOMAIN_ID when --domain is not
// given; `record --profile ros2` of a landing in flight, read back with @mcap/core and
// Foxglove's ROS 2 readers (js/check_ros2_mcap.js); the replay of a bag as ROS 2 writes
// one. Everything on loopback.

#include "../framework/test_util.hpp"

#include <alight/mcap.hpp>

#include <alight/version.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

using nlohmann::json;

namespace {

const std::string kAlight = ALIGHT_BIN;
const std::string kGround = ALIGHT_GROUND_BIN;
const std::string kLandingGraph = std::string(ALIGHT_SOURCE_DIR) + "/tests/ground/landing_taps.xml";

/// A domain of this suite's own (the DDS suites run one test at a time besides).
constexpr int kDomain = 170;

/// The topics `alight-ground list --json` printed into `file`.
std::vector<std::string> listed_topics(const std::string& file) {
  std::vector<std::string> topics;
  for (const json& t : json::parse(testutil::read_file(file))) topics.push_back(t["topic"]);
  return topics;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

json check_ros2_mcap(const std::string& file, const std::string& options = "") {
  const auto r = testutil::run_command("cd " GROUND_JS_DIR " && " GROUND_NODE " check_ros2_mcap.js " + file + " " + options);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.exit_code == 0 ? json::parse(r.out) : json::object();
}

}  // namespace

TEST(GroundCli, EveryHelpEndsWithTheExitCodes) {
  for (const char* command : {"", "list ", "echo ", "stats ", "record ", "replay ", "foxglove "}) {
    const auto r = testutil::run_command(kGround + " " + command + "--help");
    EXPECT_EQ(r.exit_code, 0) << command;
    EXPECT_NE(r.out.find("Exit codes:\n  0  success\n  1  failed: "), std::string::npos) << command << r.out;
    EXPECT_NE(r.out.find("  2  usage: "), std::string::npos) << command << r.out;
  }
  const auto record = testutil::run_command(kGround + " record --help");
  EXPECT_NE(record.out.find("--profile"), std::string::npos) << record.out;
  EXPECT_NE(record.out.find("ros2"), std::string::npos) << record.out;
}

TEST(GroundCli, BadOptionsAfterTheCommandAndABadRosDomainIdAreUsageErrors) {
  EXPECT_EQ(testutil::unexpected_refusals({
                {kGround + " record x.mcap --domain 233", "--domain: Value 233 not in range 0 to 232"},
                {kGround + " list --domain -1", "--domain"},
                {kGround + " record x.mcap --profile ros1", "--profile: ros1 not in {none,ros2}"},
                {"ROS_DOMAIN_ID=abc " + kGround + " list --wait 0.1",
                 "alight-ground: ROS_DOMAIN_ID='abc' is not a domain id (0 to 232)"},
                {"ROS_DOMAIN_ID=233 " + kGround + " list --wait 0.1", "ROS_DOMAIN_ID='233' is not a domain id"},
                {"ROS_DOMAIN_ID=' 7' " + kGround + " list --wait 0.1", "ROS_DOMAIN_ID=' 7' is not a domain id"},
                {"ROS_DOMAIN_ID=7x " + kGround + " list --wait 0.1", "ROS_DOMAIN_ID='7x' is not a domain id"},
            }),
            "");
  // ROS 2 reads an empty ROS_DOMAIN_ID as unset; --domain makes a bad one irrelevant.
  EXPECT_EQ(testutil::run_command("ROS_DOMAIN_ID= " + kGround + " list --wait 0.1 --json").exit_code, 0);
  EXPECT_EQ(testutil::run_command("ROS_DOMAIN_ID=abc " + kGround + " list --wait 0.1 --domain 3 --json").exit_code, 0);
}

TEST(GroundCli, TheDomainComesFromRosDomainIdOrFromDomainBeforeOrAfterTheCommand) {
  const std::string dir = testutil::temp_dir();
  testutil::write_file(dir + "/g.xml", testutil::graph("<plugin_dir path=\"" ALIGHT_TEST_PLUGIN_DIR "\"/>\n"
                                                       "<stage name=\"a\" type=\"testkit.counter\" rate_hz=\"50\"/>\n"
                                                       "<tap port=\"a.out\" topic=\"rt/test/count\"/>",
                                                       "name=\"domains\" clock=\"realtime\""));
  const std::string d = std::to_string(kDomain), other = std::to_string(kDomain + 1);
  const std::string list = " list --wait 4 --json > " + dir;
  // One flight on domain d; four ground tools listening at once, each told its domain another way.
  const auto r = testutil::run_command(
      "(timeout 60 " + kAlight + " run " + dir + "/g.xml --duration 6 -q --dds-domain " + d + " & "
      "ROS_DOMAIN_ID=" + d + " " + kGround + list + "/env.json & "
      "ROS_DOMAIN_ID=" + other + " " + kGround + " list --domain " + d + " --wait 4 --json > " + dir + "/after.json & "
      "ROS_DOMAIN_ID=" + other + " " + kGround + " --domain " + d + list + "/before.json & "
      "ROS_DOMAIN_ID=" + d + " " + kGround + " --domain " + other + list + "/elsewhere.json & "
      "wait)");  // the listers' exit codes are in what they printed; the flight's in its topics
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(listed_topics(dir + "/env.json"), "rt/test/count")) << "ROS_DOMAIN_ID alone";
  EXPECT_TRUE(contains(listed_topics(dir + "/after.json"), "rt/test/count")) << "--domain after the command wins";
  EXPECT_TRUE(contains(listed_topics(dir + "/before.json"), "rt/test/count")) << "--domain before the command wins";
  EXPECT_TRUE(listed_topics(dir + "/elsewhere.json").empty()) << testutil::read_file(dir + "/elsewhere.json");
  std::filesystem::remove_all(dir);
}

TEST(GroundRecord, Ros2ProfileFollowsTheRegistryAndRos2ReadersDecodeEveryMessage) {
  const std::string dir = testutil::temp_dir();
  const std::string d = std::to_string(kDomain);
  // The landing in real time for 9 s; both profiles recorded from the same flight, the
  // options after the command.
  const auto r = testutil::run_command(
      "(timeout 90 " + kGround + " record " + dir + "/ros2.mcap --profile ros2 --duration 10 --domain " + d + " & "
      "timeout 90 " + kGround + " record " + dir + "/default.mcap --duration 10 --domain " + d + " & "
      "sleep 0.5; timeout 60 " + kAlight + " run " + kLandingGraph + " --duration 9 -q --dds-domain " + d +
      "; a=$?; wait; exit $a)");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json ros2 = check_ros2_mcap(dir + "/ros2.mcap");
  ASSERT_TRUE(ros2.contains("topics")) << ros2.dump();
  EXPECT_EQ(ros2["profile"], "ros2");
  EXPECT_EQ(ros2["library"], std::string("alight-ground ") + ALIGHT_VERSION);
  const json& t = ros2["topics"];
  const std::map<std::string, std::string> standard{
      {"/landing/imu", "sensor_msgs/msg/Imu"},
      {"/landing/image", "sensor_msgs/msg/Image"},
      {"/alight/timing", "diagnostic_msgs/msg/DiagnosticArray"},
      {"/landing/nav_state", "landing_msgs/msg/NavState"},
      {"/landing/status", "landing_msgs/msg/LandingStatus"},
      {"/landing/truth", "landing_msgs/msg/VehicleTruth"},
  };
  for (const auto& [topic, schema] : standard) {
    ASSERT_TRUE(t.contains(topic)) << topic << ": " << ros2.dump();
    EXPECT_EQ(t[topic]["schema"], schema) << topic;
    EXPECT_EQ(t[topic]["schema_encoding"], "ros2msg") << topic;
    EXPECT_GT(t[topic]["count"].get<int>(), 0) << topic;
  }
  if (t.contains("/landing/vision_pose")) {
    EXPECT_EQ(t["/landing/vision_pose"]["schema"], "geometry_msgs/msg/PoseWithCovarianceStamped");
  }
  // Decoded by ROS 2's readers from the .msg alone.
  EXPECT_EQ(t["/landing/imu"]["first"]["header"]["frame_id"], "body_frd");
  EXPECT_EQ(t["/landing/imu"]["first"]["orientation_covariance"][0], -1) << "no orientation";
  EXPECT_EQ(t["/landing/image"]["first"]["encoding"], "mono8");
  EXPECT_GT(t["/landing/image"]["first"]["width"].get<int>(), 0);
  const json& status = t["/alight/timing"]["first"]["status"];
  ASSERT_TRUE(status.is_array() && !status.empty()) << t["/alight/timing"].dump();
  EXPECT_EQ(status[0]["hardware_id"], "ground_interop");
  EXPECT_EQ(status[0]["name"].get<std::string>().rfind("alight/ground_interop/", 0), 0u) << status[0].dump();
  // Each channel's offered QoS as its writer offered it.
  EXPECT_NE(t["/landing/imu"]["qos"].get<std::string>().find("reliability: 2\n  durability: 2\n"), std::string::npos);
  EXPECT_NE(t["/landing/status"]["qos"].get<std::string>().find("reliability: 1\n  durability: 1\n"), std::string::npos);
  EXPECT_NE(t["/alight/timing"]["qos"].get<std::string>().find("deadline:\n    sec: 3\n    nsec: 0\n"),
            std::string::npos)
      << t["/alight/timing"]["qos"];

  // The default stays MCAP's empty profile with the IDL as published (what Foxglove reads best).
  const json plain = check_ros2_mcap(dir + "/default.mcap", "--any-profile");
  ASSERT_TRUE(plain.contains("topics")) << plain.dump();
  EXPECT_EQ(plain["profile"], "");
  for (const auto& [topic, info] : plain["topics"].items()) {
    EXPECT_EQ(info["schema_encoding"], "omgidl") << topic;
    EXPECT_TRUE(info["qos"].is_null()) << topic;
  }
  EXPECT_EQ(plain["topics"]["rt/landing/imu"]["schema"], "sensor_msgs::msg::Imu");
  std::filesystem::remove_all(dir);
}

TEST(GroundReplay, ABagWithRos2NamesAndNoDdsTypesReplaysUnderRos2TypeNames) {
  namespace mcap = alight::mcap;
  const std::string dir = testutil::temp_dir();
  // As ROS 2's recorder writes a bag: ros2 profile, ros2msg schemas, no alight metadata.
  mcap::Writer w;
  ASSERT_FALSE(w.open(dir + "/bag.mcap", "zstd", "ros2"));
  const uint16_t schema = w.add_schema("std_msgs/msg/Header", "ros2msg", "builtin_interfaces/Time stamp\nstring frame_id\n");
  const uint16_t channel = w.add_channel(schema, "/bag/header", "cdr", {{"offered_qos_profiles", ""}});
  // A Header: stamp {1, 2}, frame_id "bag", little-endian CDR.
  const std::string header("\x00\x01\x00\x00\x01\x00\x00\x00\x02\x00\x00\x00\x04\x00\x00\x00" "bag\x00", 20);
  for (uint32_t i = 0; i < 40; ++i) {
    mcap::Message m;
    m.channel_id = channel;
    m.sequence = i + 1;
    m.log_time = m.publish_time = 1'000'000'000ull + i * 100'000'000ull;  // 10 Hz for 4 s
    m.data = header;
    w.write(m);
  }
  ASSERT_FALSE(w.close());
  const std::string d = std::to_string(kDomain + 2);
  const auto r = testutil::run_command("(timeout 60 " + kGround + " list --wait 3 --json --domain " + d + " > " + dir +
                                       "/list.json & timeout 60 " + kGround + " replay " + dir + "/bag.mcap --domain " +
                                       d + "; a=$?; wait; exit $a)");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("note: the schema of std_msgs/msg/Header (ros2msg) is not OMG IDL"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sent 40 messages"), std::string::npos) << r.err;
  std::string dds_type;
  for (const json& t : json::parse(testutil::read_file(dir + "/list.json")))
    if (t["topic"] == "rt/bag/header") dds_type = t["dds_type"];
  EXPECT_EQ(dds_type, "std_msgs::msg::dds_::Header_") << testutil::read_file(dir + "/list.json");
  std::filesystem::remove_all(dir);
}
