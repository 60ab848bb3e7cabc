// gimbal.mavlink in a real-time graph against node-mavlink's stand-in gimbal
// device (tests/mavlink/js/standin_gimbal.js) on 127.0.0.1; a silent gimbal;
// bad parameters.

#include "graph_run.hpp"

#include <mavlink/transport.hpp>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>
#include <thread>

namespace gimbal::test {
namespace {

uint16_t free_port() {
  mavlink::UdpLink probe;
  std::string error;
  EXPECT_TRUE(probe.open(*mavlink::parse_endpoint("127.0.0.1:0"), std::nullopt, error)) << error;
  return probe.local_port();
}

TEST(MavlinkGimbal, DrivesNodeMavlinksStandInGimbal) {
  // Pan 30° right, tilt 60° down: the gimbal turns there (200°/s) and says so.
  const uint16_t port = free_port();
  std::string problems;
  // (timeout_s past node's start on a loaded machine: the gimbal is not silent, only late.)
  auto graph = load(driver_graph("gimbal.mavlink",
                                 "<param name=\"bind\" value=\"127.0.0.1:" + std::to_string(port) +
                                     "\"/><param name=\"timeout_s\" value=\"2.5\"/>",
                                 30, 60, "rate_hz=\"100\"", "<param name=\"nan_at\" value=\"3\"/>"),
                    problems);
  ASSERT_TRUE(graph) << problems;
  alight::RunResult result;
  std::thread flying([&] { result = run(*graph, 3.0); });
  usleep(200'000);
  char err_path[] = "/tmp/alight-gimbal-XXXXXX";
  close(mkstemp(err_path));
  const std::string command = std::string("cd ") + MAVLINK_JS_DIR + " && " + MAVLINK_NODE +
                              " standin_gimbal.js --stage 127.0.0.1:" + std::to_string(port) + " --seconds 1.5 2>" +
                              err_path;
  std::string text;
  FILE* standin = popen(command.c_str(), "r");
  ASSERT_TRUE(standin);
  char chunk[4096];
  for (size_t n; (n = fread(chunk, 1, sizeof chunk, standin)) > 0;) text.append(chunk, n);
  const int status = pclose(standin);
  flying.join();
  std::ifstream err_in(err_path);
  const std::string err((std::istreambuf_iterator<char>(err_in)), {});
  unlink(err_path);
  ASSERT_EQ(status, 0) << err;
  ASSERT_EQ(result.exit_code, alight::kExitOk) << result.stop_reason;
  const nlohmann::json gimbal = nlohmann::json::parse(text);
  const nlohmann::json report = nlohmann::json::parse(result.report_json);
  SCOPED_TRACE(gimbal.dump());
  SCOPED_TRACE(report.dump());
  // The stand-in's checks of every frame (checksum, flags, target, rates, quaternion).
  EXPECT_TRUE(gimbal["failures"].empty());
  EXPECT_EQ(gimbal["splitter"]["invalid"], 0);
  EXPECT_GE(gimbal["received"].value("GIMBAL_DEVICE_SET_ATTITUDE", 0), 20);
  EXPECT_GE(gimbal["received"].value("HEARTBEAT", 0), 1);
  EXPECT_NEAR(gimbal["target"]["yaw"].get<double>() * 180 / std::numbers::pi, 30, 1e-4);
  EXPECT_NEAR(gimbal["target"]["pitch"].get<double>() * 180 / std::numbers::pi, -60, 1e-4);
  // What the driver made of its statuses: there, and still.
  const nlohmann::json& sink = report["sink"];
  EXPECT_NEAR(sink["pan_deg"].get<double>(), 30, 1e-3);
  EXPECT_NEAR(sink["tilt_deg"].get<double>(), 60, 1e-3);
  EXPECT_NEAR(sink["tilt_rate_deg_s"].get<double>(), 0, 1e-3);
  EXPECT_EQ(sink["not_rising"], 0);
  const nlohmann::json& counts = report["ptu"];
  EXPECT_LE(counts["statuses"].get<int>() - sink["count"].get<int>(), 1);  // the last may not be taken
  EXPECT_GE(counts["statuses"].get<int>(), 0.8 * gimbal["statuses"].get<int>());
  EXPECT_EQ(counts["crc_errors"], 0);
  EXPECT_EQ(counts["bad_statuses"], 0);
  EXPECT_EQ(counts["bad_commands"], 1);  // the NaN
  EXPECT_EQ(counts["timeouts"], 0);
  EXPECT_GE(counts["gimbal_heartbeats"].get<int>(), 1);
  EXPECT_GE(counts["commands_sent"], gimbal["received"]["GIMBAL_DEVICE_SET_ATTITUDE"]);
}

TEST(MavlinkGimbal, ASilentGimbalIsAStageError) {
  // No gimbal: after timeout_s a stage error; on_error="stop" ends the run there.
  std::string problems;
  auto graph = load(driver_graph("gimbal.mavlink",
                                 "<param name=\"bind\" value=\"127.0.0.1:" + std::to_string(free_port()) +
                                     "\"/><param name=\"timeout_s\" value=\"0.3\"/>",
                                 0, 0, "rate_hz=\"100\" on_error=\"stop\""),
                    problems);
  ASSERT_TRUE(graph) << problems;
  testing::internal::CaptureStderr();
  const auto begin = std::chrono::steady_clock::now();
  const alight::RunResult result = run(*graph, 10);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(result.exit_code, alight::kExitOk);
  EXPECT_NE((result.stop_reason + err).find("no GIMBAL_DEVICE_ATTITUDE_STATUS from system 1 component 154 for 0.3 s"),
            std::string::npos)
      << result.stop_reason << err;
  EXPECT_LT(seconds, 3);
}

TEST(MavlinkGimbal, BadParametersAreClearErrors) {
  const auto start_error = [](const std::string& params) { return failed_start("gimbal.mavlink", params); };
  const std::string bind = "<param name=\"bind\" value=\"127.0.0.1:" + std::to_string(free_port()) + "\"/>";
  EXPECT_NE(
      start_error(
          bind +
          "<param name=\"pan_min_deg\" value=\"10\"/><param name=\"pan_max_deg\" value=\"0\"/>")
          .find("stage 'ptu': pan_min_deg must be below pan_max_deg"),
      std::string::npos);
  EXPECT_NE(start_error("<param name=\"bind\" value=\"localhost\"/>").find("start failed: bind: not an IPv4 host:port"),
            std::string::npos);
  EXPECT_NE(start_error(bind + "<param name=\"timeout_s\" value=\"0\"/>").find("timeout_s"), std::string::npos);
  EXPECT_NE(start_error(bind + "<param name=\"gimbal_component\" value=\"300\"/>").find("gimbal_component"),
            std::string::npos);
}

}  // namespace
}  // namespace gimbal::test
