// `alight hil`: the world and the vehicle graph as two processes over MAVLink and
// an RTP stream on 127.0.0.1, in real time — a short landing from close in, and
// the ends that must not leave a process behind.

#include "../mavlink/temporary_folder.hpp"
#include "test_util.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <signal.h>

#include <cerrno>
#include <fstream>
#include <string>

namespace {

// Close in, low and facing the pad, the approach at that height and the sink quicker: 22 s
// of flight (the sim clock's all-in-one landing from there takes as long). The vehicle's
// taps stay off (DDS costs start time and nothing here watches them).
const std::string kCloseIn =
    " --set world.position_n=-3,0,-3 --vehicle-set control.h_d1_m=3 --vehicle-set "
    "control.touchdown_vz_mps=0.5"
    " --dds off --timeout 120";
constexpr double kSuccessRadiusM = 0.5;

std::string hil() {
  return std::string(ALIGHT_BIN) + " hil";
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in, nullptr, false);
}

/// Neither process of the report is alive (each was reaped by alight hil).
void expect_no_process_left(const nlohmann::json& report) {
  for (const char* name : {"world_pid", "vehicle_pid"}) {
    const int pid = report["hil"].value(name, 0);
    if (pid <= 0) continue;
    EXPECT_EQ(kill(pid, 0), -1) << name << " " << pid << " still exists";
    EXPECT_EQ(errno, ESRCH);
  }
}

TEST(HilRehearsal, LandsFromCloseInThroughMavlinkAndTheRtpStream) {
  mavlink::TemporaryFolder dir;
  const std::string report_path = dir.path + "/report.json";
  const testutil::CommandResult r = testutil::run_command(
      hil() + kCloseIn + " --report " + report_path + " --log-dir " + dir.path + "/logs");
  const nlohmann::json report = read_json(report_path);
  ASSERT_TRUE(report.is_object()) << r.out << r.err;
  const nlohmann::json& landing = report["landing"];
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(landing.value("success", false)) << landing.dump(2) << "\n" << report["hil"].dump(2);
  EXPECT_LT(landing.value("touchdown_error_m", 1e9), kSuccessRadiusM);
  EXPECT_EQ(report["hil"].value("ended_by", ""), "world ended");
  // The landing went through the transports: attitude targets and pad positions
  // into the world, IMU samples and frames into the vehicle.
  const nlohmann::json& world_autopilot = report["world"]["autopilot"];
  EXPECT_GT(world_autopilot.value("attitude_targets", 0), 100);
  EXPECT_GT(world_autopilot.value("landing_targets", 0), 10);
  EXPECT_FALSE(world_autopilot.value("armed", true));
  EXPECT_GT(report["vehicle"]["autopilot"].value("imu", 0), 1000);
  EXPECT_GT(report["vehicle"]["camera"].value("received", 0), 20);
  EXPECT_GT(report["vehicle"]["ptu"].value("statuses", 0), 100);
  // The modes are the vehicle controller's, ending in shut-off.
  ASSERT_FALSE(landing["modes"].empty());
  EXPECT_EQ(landing["modes"].back().value("mode", ""), "SHUT_OFF");
  expect_no_process_left(report);
}

TEST(HilRehearsal, AVehicleThatCannotStartEndsTheRehearsalAtOnce) {
  mavlink::TemporaryFolder dir;
  const std::string report_path = dir.path + "/report.json";
  const testutil::CommandResult r =
      testutil::run_command(hil() + " --vehicle-set nav.gyro_rate_hz=-5 --dds off --report " +
                            report_path + " --log-dir " + dir.path);
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("vehicle exit 1"), std::string::npos) << r.err;
  const nlohmann::json report = read_json(report_path);
  ASSERT_TRUE(report.is_object());
  EXPECT_EQ(report["hil"].value("ended_by", ""), "vehicle ended");
  EXPECT_TRUE(report["hil"]["world_exit"].is_null());  // never started
  EXPECT_FALSE(report["landing"].value("success", true));
  expect_no_process_left(report);
}

TEST(HilRehearsal, ASignalStopsBothProcessesWithTheirReports) {
  mavlink::TemporaryFolder dir;
  const std::string report_path = dir.path + "/report.json";
  // From sim_landing.xml's start: a flight of a minute, stopped after a few seconds of it.
  const testutil::CommandResult r = testutil::run_command(
      "sh -c '" + hil() + " --dds off --report " + report_path + " --log-dir " + dir.path +
      "/logs & pid=$!; sleep 6; kill -TERM $pid; wait $pid'");
  const nlohmann::json report = read_json(report_path);
  ASSERT_TRUE(report.is_object()) << r.out << r.err;
  EXPECT_EQ(report["hil"].value("ended_by", ""), "signal");
  // Each stopped cleanly (SIGINT: its stages stopped, its report written).
  EXPECT_EQ(report["hil"]["world_exit"], 0);
  EXPECT_EQ(report["hil"]["vehicle_exit"], 0);
  EXPECT_TRUE(report["world"].is_object());
  EXPECT_TRUE(report["vehicle"].is_object());
  EXPECT_FALSE(report["landing"].value("success", true));
  expect_no_process_left(report);
}

TEST(HilRehearsal, BadOptionsAreRefusedByName) {
  EXPECT_EQ(testutil::unexpected_refusals({{hil() + " --timeout nan", "--timeout"},
                                           {hil() + " --timeout -1", "--timeout"},
                                           {hil() + " --dds maybe", "--dds"},
                                           {hil() + " /no/such/graph.xml", "/no/such/graph.xml"}}),
            "");
}

}  // namespace
