// The stage mavlink.link in a real-time graph against a stand-in autopilot on
// 127.0.0.1: HIGHRES_IMU in as IMU samples, vision poses out as
// LANDING_TARGET, HEARTBEATs both ways; bad parameters and bad input.

#include <mavlink/codec.hpp>
#include <mavlink/dialect.hpp>
#include <mavlink/messages.hpp>
#include <mavlink/signing.hpp>
#include <mavlink/transport.hpp>

#include "../framework/test_util.hpp"
#include "temporary_folder.hpp"

#include <landing/frames.hpp>

#include <alight/runtime.hpp>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <fcntl.h>
#include <pty.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <numbers>
#include <thread>

namespace mavlink {
namespace {

/// A free UDP port on 127.0.0.1 (bound and let go: a small race, fine for tests).
uint16_t free_port() {
  UdpLink probe;
  std::string error;
  EXPECT_TRUE(probe.open(*parse_endpoint("127.0.0.1:0"), std::nullopt, error)) << error;
  return probe.local_port();
}

/// The stand-in autopilot's socket on 127.0.0.1, at a port of its own.
struct AutopilotSocket {
  mutable UdpLink link;
  AutopilotSocket() {
    std::string error;
    EXPECT_TRUE(link.open(*parse_endpoint("127.0.0.1:0"), std::nullopt, error)) << error;
  }
  /// Where the stage is to send ("remote").
  std::string address() const { return "127.0.0.1:" + std::to_string(link.local_port()); }
};

std::string graph_xml(uint16_t stage_port, const std::string& remote, const std::string& extra_params,
                      const std::string& pose_params, const std::string& more = "") {
  return "<graph name=\"mavlink_test\" clock=\"realtime\">\n"
         "<plugin name=\"mavlink\"/>\n<plugin name=\"mavtest\"/>\n"
         "<stage name=\"pose\" type=\"mavtest.pose\" rate_hz=\"20\">" + pose_params + "</stage>\n"
         "<stage name=\"autopilot\" type=\"mavlink.link\" rate_hz=\"200\">"
         "<param name=\"bind\" value=\"127.0.0.1:" + std::to_string(stage_port) + "\"/>"
         "<param name=\"remote\" value=\"" + remote + "\"/>" + extra_params + "</stage>\n"
         "<stage name=\"sink\" type=\"mavtest.imu_sink\" trigger=\"imu\"/>\n"
         "<connect from=\"pose.pose\" to=\"autopilot.target\" queue=\"8\"/>\n"
         "<connect from=\"autopilot.imu\" to=\"sink.imu\" queue=\"64\"/>\n" +
         more + "</graph>\n";
}

std::unique_ptr<alight::Graph> load(const std::string& xml, std::string& problems_text) {
  alight::LoadOptions options;
  options.plugin_dirs = {MAVLINK_TEST_PLUGIN_DIR, ALIGHT_PLUGIN_DIR};
  options.default_plugin_dirs = false;
  std::vector<alight::Problem> problems;
  auto graph = alight::Graph::load_string(xml, "mavlink_test.xml", options, problems);
  for (const auto& p : problems) problems_text += p.str() + "\n";
  return graph;
}

alight::RunResult run(alight::Graph& graph, double duration_s) {
  return graph.run({.duration_s = duration_s,
                    .print_summary = false,
                    .realtime_priorities = false,
                    .handle_signals = false,
                    .dds = false});
}

/// How the stand-in autopilot's clock stands to ours (the graph's real-time
/// clock, CLOCK_MONOTONIC) when it starts. None of them depends on how long
/// this machine has been up: each is set from the stand-in's own start.
enum class AutopilotClock {
  kAhead,       ///< up 11.6 days, beside a computer that may be up a minute
  kJustBooted,  ///< up 50 ms
  kWrapping,    ///< time_boot_ms wraps (2^32 ms) 0.6 s after the start
  kRebooting,   ///< up 50 ms, and 0.7 s later booted again (its clocks from 30 ms)
};

/// The autopilot's end of the link, whatever carries the bytes: HIGHRES_IMU
/// frames to send (the 11th with a NaN gyro, every 50th followed by a
/// HEARTBEAT as ArduPilot and a TIMESYNC request as PX4; with `pose`, each
/// followed by its ATTITUDE, nose east, and LOCAL_POSITION_NED, flying north
/// at 1 m/s: x = 10 m + 1 m/s × t, t from the stand-in's start), all stamped
/// with the time of sending on its own clock (`clock`); and what it hears back.
struct StandInAutopilot {
  bool pose = false;
  AutopilotClock clock = AutopilotClock::kAhead;
  const int64_t start_ns = steady_ns();
  std::vector<int64_t> imu_sent_ns;  // the graph's clock, of the IMU samples it takes
  struct Probe {
    int64_t sent_ns, ts1;  // ours, and the autopilot's time it carried
  };
  std::vector<Probe> timesync_probes;
  std::vector<std::pair<Timesync, int64_t>> timesync_answers;  // each with when it was heard

  static int64_t steady_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  /// The autopilot's clock at `now_ns` on ours [ns].
  int64_t autopilot_ns(int64_t now_ns) const {
    constexpr int64_t kMs = 1'000'000;
    const int64_t since = now_ns - start_ns;
    switch (clock) {
      case AutopilotClock::kAhead: return since + 1'000'000'000 * kMs;
      case AutopilotClock::kJustBooted: return since + 50 * kMs;
      case AutopilotClock::kWrapping: return since + ((int64_t{1} << 32) - 600) * kMs;
      case AutopilotClock::kRebooting:
        return since < 700 * kMs ? since + 50 * kMs : since - 700 * kMs + 30 * kMs;
    }
    return since;
  }
  Registry known = common_messages();
  Parser parser{known};
  std::vector<LandingTarget> targets;
  std::vector<Heartbeat> heartbeats;
  std::vector<SetAttitudeTarget> commands;
  int sent = 0;

  std::vector<uint8_t> next_bytes() {
    std::array<uint8_t, kMaxFrame> frame;
    const int64_t now_ns = steady_ns();
    const int64_t own_ns = autopilot_ns(now_ns);
    HighresImu m;
    m.time_usec = static_cast<uint64_t>(own_ns / 1000);
    m.acc = {0.5f, -0.25f, -9.75f};
    m.gyro = {0.125f, 0.0f, -0.0625f};
    m.fields_updated = HighresImu::kAccel | HighresImu::kGyro;
    if (sent == 10)
      m.gyro[1] = NAN;
    else
      imu_sent_ns.push_back(now_ns);
    std::vector<uint8_t> bytes(frame.begin(),
                               frame.begin() + encode(m, static_cast<uint8_t>(sent), 1, 1, frame));
    // Each component numbers its frames on its own.
    const auto append = [&](const auto& message, int seq, uint8_t component) {
      const size_t n = encode(message, static_cast<uint8_t>(seq), 1, component, frame);
      bytes.insert(bytes.end(), frame.begin(), frame.begin() + n);
    };
    if (sent % 50 == 0) {
      Heartbeat h;
      h.type = 2;
      h.autopilot = 3;
      append(h, sent / 25, 2);
      Timesync t;
      t.ts1 = own_ns;
      timesync_probes.push_back({now_ns, own_ns});
      append(t, sent / 25 + 1, 2);
    }
    if (pose) {
      // time_boot_ms: 32 bits of milliseconds, wrapping.
      const auto boot_ms = static_cast<uint32_t>(static_cast<uint64_t>(own_ns / 1'000'000));
      Attitude a;
      a.time_boot_ms = boot_ms;
      a.yaw = static_cast<float>(std::numbers::pi / 2);
      append(a, sent, 3);
      LocalPositionNed l;
      l.time_boot_ms = boot_ms;
      // Where it is at the time its stamp says: the start of the millisecond it was sent in.
      const int64_t stamp_ns = now_ns - own_ns % 1'000'000;
      l.x = static_cast<float>(10 + 1e-9 * static_cast<double>(stamp_ns - start_ns));
      l.y = 20;
      l.z = -6;
      append(l, sent, 4);
    }
    ++sent;
    return bytes;
  }

  void heard(std::span<const uint8_t> bytes) {
    parser.feed(bytes);
    Frame f;
    while (parser.next(f)) {
      EXPECT_EQ(f.system, 1);
      EXPECT_EQ(f.component, kComponentOnboardComputer);
      if (f.id == LandingTarget::kDefinition.id) targets.push_back(LandingTarget::unpack(f.payload));
      if (f.id == Heartbeat::kDefinition.id) heartbeats.push_back(Heartbeat::unpack(f.payload));
      if (f.id == SetAttitudeTarget::kDefinition.id)
        commands.push_back(SetAttitudeTarget::unpack(f.payload));
      if (f.id == Timesync::kDefinition.id)
        timesync_answers.emplace_back(Timesync::unpack(f.payload), steady_ns());
    }
  }

  /// What the stage must have sent and counted for the mavtest.pose below.
  /// `late_ns`: how much later than taken an IMU sample's stamp may be.
  void check(const alight::RunResult& result, int64_t late_ns) const {
    ASSERT_EQ(result.exit_code, alight::kExitOk) << result.stop_reason;
    const nlohmann::json report = nlohmann::json::parse(result.report_json);
    // The pad from the vehicle: 1 m north, 2 m west, 6 m up of it, nose east:
    // in the body frame 2 m forward, 1 m right, 6 m down. In the autopilot's
    // frame (with `pose`): 1 m south, 2 m east and 6 m down of where it was at
    // the exposure.
    ASSERT_GE(targets.size(), 10u);
    for (const LandingTarget& t : targets) {
      EXPECT_EQ(t.position_valid, 1);
      EXPECT_EQ(t.type, kTargetVisionFiducial);
      if (pose) {
        EXPECT_EQ(t.frame, kFrameLocalNed);
        // Positions stamped with their own times (to the millisecond) mapped
        // to the graph's clock, late by the least delayed message's delay.
        const double t_s = 1e-6 * static_cast<double>(t.time_usec) - 1e-9 * static_cast<double>(start_ns);
        if (testutil::kFullSpeed) {
          EXPECT_NEAR(t.x, 10 + t_s - 1, 0.003);
        }
        EXPECT_NEAR(t.y, 22, 1e-4);
        EXPECT_NEAR(t.z, 0, 1e-4);
      } else {
        EXPECT_EQ(t.frame, kFrameBodyFrd);
        EXPECT_NEAR(t.x, 2, 1e-5);
        EXPECT_NEAR(t.y, 1, 1e-5);
        EXPECT_NEAR(t.z, 6, 1e-5);
      }
      EXPECT_NEAR(t.distance, std::sqrt(41.0), 1e-5);
      EXPECT_NEAR(t.angle_x, std::atan2(1.0, 6.0), 1e-6);   // to the right
      EXPECT_NEAR(t.angle_y, std::atan2(-2.0, 6.0), 1e-6);  // ahead: towards the image's top
    }
    ASSERT_GE(heartbeats.size(), 1u);
    EXPECT_EQ(heartbeats[0].type, kTypeOnboardController);
    EXPECT_EQ(heartbeats[0].autopilot, kAutopilotInvalid);

    SCOPED_TRACE(report.dump());
    const auto& counts = report["autopilot"];
    EXPECT_EQ(counts["crc_errors"], 0);
    EXPECT_EQ(counts["lost"], 0);
    EXPECT_GE(counts["imu"].get<int>(), sent / 2);
    EXPECT_EQ(counts["rejected"], 1);  // the NaN gyro
    EXPECT_GE(counts["autopilot_heartbeats"].get<int>(), 1);
    EXPECT_GE(counts["bad_poses"].get<int>(), 2);  // every fourth pose has a NaN
    EXPECT_EQ(counts["targets_sent"].get<size_t>(), targets.size());
    // Poses from before the first positions cannot be placed.
    if (pose) {
      EXPECT_LE(counts["targets_unlocated"].get<int>(), 5);
    }
    const auto& sink = report["sink"];
    EXPECT_EQ(sink["count"], counts["imu"]);
    // Each IMU sample stamped when it was taken (sent, here), on the graph's
    // clock: the autopilot's stamp plus the clocks' offset, seen with the
    // least delay, never before it was taken.
    const std::vector<int64_t> stamps = sink["stamps_ns"];
    ASSERT_LE(stamps.size(), imu_sent_ns.size());
    int late = 0;
    for (size_t i = 0; i < stamps.size(); ++i) {
      // (time_usec: to the microsecond; the kernel's stamps onto our clock: to a few.)
      if (testutil::kFullSpeed) {
        EXPECT_GE(stamps[i], imu_sent_ns[i] - 20'000) << i;
      }
      late += stamps[i] - imu_sent_ns[i] > late_ns;
    }
    if (testutil::kFullSpeed) {
      EXPECT_EQ(late, 0) << "of " << stamps.size();
    }
    EXPECT_EQ(sink["has_accel"], true);
    EXPECT_EQ(sink["has_gyro"], true);
    EXPECT_EQ(sink["accel"], nlohmann::json::parse("[0.5,-0.25,-9.75]"));
    EXPECT_EQ(sink["gyro"], nlohmann::json::parse("[0.125,0,-0.0625]"));

    // Each TIMESYNC request answered at once with our clock: a time between
    // the request's sending and the answer's arrival, as PX4 needs it to put
    // LANDING_TARGET's stamps on its own clock.
    ASSERT_GE(timesync_answers.size(), 1u);
    for (const auto& [answer, heard_ns] : timesync_answers) {
      const auto probe = std::find_if(timesync_probes.begin(), timesync_probes.end(),
                                      [&](const Probe& p) { return p.ts1 == answer.ts1; });
      ASSERT_NE(probe, timesync_probes.end()) << answer.ts1;
      EXPECT_GE(answer.tc1, probe->sent_ns);
      EXPECT_LE(answer.tc1, heard_ns);
      EXPECT_EQ(answer.target_system, 1);
      EXPECT_EQ(answer.target_component, 2);
    }
    EXPECT_EQ(counts["timesyncs_answered"].get<size_t>(), timesync_answers.size());
  }
};

const std::string kPose =
    "<param name=\"position_n_m\" value=\"1, -2, -6\"/>"
    "<param name=\"euler_deg\" value=\"0, 0, 90\"/>"
    "<param name=\"nan_every\" value=\"4\"/>"
    "<param name=\"latency_ms\" value=\"100\"/>";

/// Flies the graph against the stand-in autopilot over UDP for 1.5 s: with
/// `local`, LANDING_TARGET in the autopilot's local frame (PX4's), else in the
/// body frame (ArduPilot's); `more`: stages and connections added to the graph.
StandInAutopilot fly_over_udp(bool local, const std::string& more = "",
                              AutopilotClock clock = AutopilotClock::kAhead) {
  // The stand-in autopilot: its own socket, the stage told where it is.
  std::string error;
  const AutopilotSocket autopilot;
  const uint16_t stage_port = free_port();
  std::string problems;
  auto graph = load(graph_xml(stage_port, autopilot.address(),
                              local ? "<param name=\"target_frame\" value=\"local_ned\"/>" : "",
                              kPose, more),
                    problems);
  StandInAutopilot standin;
  standin.pose = local;
  standin.clock = clock;
  EXPECT_TRUE(graph) << problems;
  if (!graph) return standin;

  alight::RunResult result;
  std::thread flying([&] { result = run(*graph, 1.5); });
  // HIGHRES_IMU at about 200 Hz from another socket; read what comes back.
  const auto to_stage = parse_endpoint("127.0.0.1:" + std::to_string(stage_port));
  UdpLink sender;
  EXPECT_TRUE(sender.open(*parse_endpoint("127.0.0.1:0"), to_stage, error)) << error;
  const auto read_replies = [&] {
    std::array<uint8_t, 2048> in;
    int64_t arrival = 0;
    for (long got; (got = autopilot.link.receive(in, error, arrival)) > 0;)
      standin.heard(std::span<const uint8_t>(in.data(), static_cast<size_t>(got)));
  };
  // The stage's first heartbeat says it is listening: what is sent before may be lost.
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(1300);
  while (standin.heartbeats.empty() && std::chrono::steady_clock::now() < until) {
    read_replies();
    usleep(1000);
  }
  while (std::chrono::steady_clock::now() < until) {
    sender.send(standin.next_bytes(), error);
    read_replies();
    usleep(5000);
  }
  flying.join();
  read_replies();  // what came after the last datagram sent
  standin.check(result, 1'000'000);  // the kernel's arrival stamps: to well under 1 ms
  return standin;
}

TEST(MavlinkLink, ImuInLandingTargetOverUdp) { fly_over_udp(false); }

TEST(MavlinkLink, LandingTargetInTheAutopilotsFrameForPx4) { fly_over_udp(true); }

// The autopilot's clock against ours, whatever either's epoch: the stamps
// above hold for an autopilot booted a moment ago, one whose time_boot_ms
// wraps, and one that reboots in flight (its samples from then on placed anew).
TEST(MavlinkLink, AnAutopilotJustBooted) { fly_over_udp(true, "", AutopilotClock::kJustBooted); }
TEST(MavlinkLink, AnAutopilotWhoseTimeBootMsWraps) {
  fly_over_udp(true, "", AutopilotClock::kWrapping);
}
TEST(MavlinkLink, AnAutopilotThatRebootsInFlight) {
  fly_over_udp(true, "", AutopilotClock::kRebooting);
}

TEST(MavlinkLink, ControllerCommandsAsAttitudeTargets) {
  // The autopilot's nose east; the controller: roll 0.1, pitch −0.05 rad,
  // turning right at 0.5 rad/s, sinking at 0.3 m/s.
  const StandInAutopilot standin = fly_over_udp(
      true,
      "<stage name=\"control\" type=\"mavtest.command\" rate_hz=\"50\">"
      "<param name=\"roll_pitch_yawrate_vz\" value=\"0.1, -0.05, 0.5, 0.3\"/></stage>\n"
      "<connect from=\"control.command\" to=\"autopilot.command\" queue=\"8\"/>\n");
  ASSERT_GE(standin.commands.size(), 40u);
  double first_ms = -1, last_lead = 0;
  for (const SetAttitudeTarget& m : standin.commands) {
    EXPECT_EQ(m.type_mask, SetAttitudeTarget::kIgnoreBodyRates);
    EXPECT_EQ(m.target_system, 1);
    EXPECT_EQ(m.target_component, 1);
    EXPECT_NEAR(m.thrust, 0.5 - 0.5 * 0.3 / 1.5, 1e-6);  // descending at 0.3 of 1.5 m/s
    // The heading: from the autopilot's at the first command, at 0.5 rad/s,
    // never more than 20° ahead of it.
    if (first_ms < 0) first_ms = m.time_boot_ms;
    const double lead =
        std::min(0.5 * 1e-3 * (m.time_boot_ms - first_ms), 20 * std::numbers::pi / 180);
    const Eigen::Quaterniond q(m.q[0], m.q[1], m.q[2], m.q[3]);
    EXPECT_NEAR(q.angularDistance(landing::q_from_euler({0.1, -0.05, std::numbers::pi / 2 + lead})),
                0, 1e-4)
        << "at " << m.time_boot_ms - first_ms << " ms";
    last_lead = lead;
  }
  EXPECT_NEAR(last_lead, 20 * std::numbers::pi / 180, 1e-4);  // held at the limit by the end
}

TEST(MavlinkLink, ImuInLandingTargetOverASerialLine) {
  // A pseudo-terminal stands in for the UART: the stage opens its slave end.
  int master = -1, slave = -1;
  char name[128] = {};
  ASSERT_EQ(openpty(&master, &slave, name, nullptr, nullptr), 0) << std::strerror(errno);
  ASSERT_EQ(fcntl(master, F_SETFL, fcntl(master, F_GETFL) | O_NONBLOCK), 0);
  std::string problems;
  auto graph = load(graph_xml(free_port(), "",
                              std::string("<param name=\"serial\" value=\"") + name +
                                  "\"/><param name=\"baud\" value=\"921600\"/>",
                              kPose),
                    problems);
  ASSERT_TRUE(graph) << problems;

  alight::RunResult result;
  std::thread flying([&] { result = run(*graph, 1.5); });
  StandInAutopilot standin;
  const auto read_replies = [&] {
    std::array<uint8_t, 2048> in;
    for (ssize_t got; (got = read(master, in.data(), in.size())) > 0;)
      standin.heard(std::span<const uint8_t>(in.data(), static_cast<size_t>(got)));
  };
  // The stage's first heartbeat says the line is raw: bytes written before
  // might still meet the terminal's line editing.
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(1300);
  while (standin.heartbeats.empty() && std::chrono::steady_clock::now() < until) {
    read_replies();
    usleep(1000);
  }
  // The frames in pieces of odd sizes, as a UART's reads return them.
  std::vector<uint8_t> pending;
  size_t piece = 1;
  while (std::chrono::steady_clock::now() < until) {
    const std::vector<uint8_t> bytes = standin.next_bytes();
    pending.insert(pending.end(), bytes.begin(), bytes.end());
    while (pending.size() >= piece) {
      ASSERT_EQ(write(master, pending.data(), piece), static_cast<ssize_t>(piece));
      pending.erase(pending.begin(), pending.begin() + static_cast<ptrdiff_t>(piece));
      piece = piece % 37 + 7;
    }
    read_replies();
    usleep(5000);
  }
  flying.join();
  read_replies();
  close(master);
  close(slave);
  // A serial line's bytes are stamped when read: up to the stage's period (5 ms) late.
  standin.check(result, 6'000'000);
}

TEST(MavlinkLink, ADatagramCutShortCostsNoFrameOfTheNext) {
  // A HEARTBEAT flagged signed but without its signature, then a HIGHRES_IMU,
  // each a datagram of its own: the first is cut short by its datagram's end
  // and skipped, the second read whole.
  const uint16_t stage_port = free_port();
  std::string problems;
  auto graph = load(graph_xml(stage_port, "", "", ""), problems);
  ASSERT_TRUE(graph) << problems;
  alight::RunResult result;
  std::thread flying([&] { result = run(*graph, 1.0); });
  std::string error;
  UdpLink sender;
  ASSERT_TRUE(sender.open(*parse_endpoint("127.0.0.1:0"),
                          parse_endpoint("127.0.0.1:" + std::to_string(stage_port)), error))
      << error;
  std::array<uint8_t, kMaxFrame> frame;
  std::vector<uint8_t> flagged(frame.begin(), frame.begin() + encode(Heartbeat{}, 0, 1, 1, frame));
  flagged[2] = 0x01;  // incompatibility flags: signed
  HighresImu imu;
  imu.time_usec = 1;
  imu.fields_updated = HighresImu::kAccel | HighresImu::kGyro;
  const std::vector<uint8_t> good(frame.begin(), frame.begin() + encode(imu, 1, 1, 1, frame));
  usleep(300'000);  // the stage listening (pairs sent before it is are lost whole)
  for (int i = 0; i < 5; ++i) {
    sender.send(flagged, error);
    sender.send(good, error);
    usleep(20'000);
  }
  flying.join();
  ASSERT_EQ(result.exit_code, alight::kExitOk) << result.stop_reason;
  const auto counts = nlohmann::json::parse(result.report_json)["autopilot"];
  EXPECT_GE(counts["imu"].get<int>(), 1) << counts.dump();
  EXPECT_EQ(counts["imu"], counts["truncated"]) << counts.dump();
  EXPECT_EQ(counts["crc_errors"], 0) << counts.dump();
}

TEST(MavlinkLink, SendsNothingUntilTheAutopilotSpeaks) {
  // Without a remote, the stage has no one to send to: nothing leaves it.
  const uint16_t stage_port = free_port();
  std::string problems;
  auto graph = load(graph_xml(stage_port, "", "", ""), problems);
  ASSERT_TRUE(graph) << problems;
  const alight::RunResult result = run(*graph, 0.3);
  ASSERT_EQ(result.exit_code, alight::kExitOk) << result.stop_reason;
  const auto counts = nlohmann::json::parse(result.report_json)["autopilot"];
  EXPECT_EQ(counts["heartbeats_sent"], 0);
  EXPECT_EQ(counts["targets_sent"], 0);
  EXPECT_GE(counts["targets_unsent"].get<int>(), 3);
}

TEST(MavlinkLink, BadAddressesAreClearErrors) {
  // The graph's start fails, naming the stage, the parameter and its value.
  const auto start_error = [](const std::string& xml) {
    std::string problems;
    auto graph = load(xml, problems);
    EXPECT_TRUE(graph) << problems;
    if (!graph) return std::string();
    testing::internal::CaptureStderr();
    const alight::RunResult result = run(*graph, 0.2);
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(result.exit_code, alight::kExitInvalid);
    return err;
  };
  const uint16_t port = free_port();
  std::string xml = graph_xml(port, "", "", "");
  const std::string bind = "127.0.0.1:" + std::to_string(port);
  xml.replace(xml.find(bind), bind.size(), "localhost:1");
  std::string err = start_error(xml);
  EXPECT_NE(err.find("stage 'autopilot': start failed: bind: not an IPv4 host:port: 'localhost:1'"),
            std::string::npos)
      << err;
  err = start_error(graph_xml(port, "10.0.0.1", "", ""));
  EXPECT_NE(err.find("stage 'autopilot': start failed: remote: not an IPv4 host:port: '10.0.0.1'"),
            std::string::npos)
      << err;
  // Serial lines: no such device, not a terminal, a rate that is not a standard one.
  err = start_error(graph_xml(port, "", "<param name=\"serial\" value=\"/dev/alight-none\"/>", ""));
  EXPECT_NE(err.find("start failed: serial: /dev/alight-none: No such file or directory"),
            std::string::npos)
      << err;
  err = start_error(graph_xml(port, "", "<param name=\"serial\" value=\"/dev/null\"/>", ""));
  EXPECT_NE(err.find("start failed: serial: /dev/null: not a serial line"), std::string::npos) << err;
  err = start_error(graph_xml(port, "",
                              "<param name=\"serial\" value=\"/dev/null\"/>"
                              "<param name=\"baud\" value=\"100000\"/>",
                              ""));
  EXPECT_NE(err.find("start failed: serial: /dev/null: 100000 is not a standard baud rate"),
            std::string::npos)
      << err;
  // Signing keys: no such file, an endless device, not a key.
  err = start_error(graph_xml(port, "", "<param name=\"signing_key_file\" value=\"/nonexistent/key\"/>", ""));
  EXPECT_NE(err.find("start failed: signing_key_file '/nonexistent/key': No such file or directory"),
            std::string::npos)
      << err;
  err = start_error(graph_xml(port, "", "<param name=\"signing_key_file\" value=\"/dev/zero\"/>", ""));
  EXPECT_NE(err.find("start failed: signing_key_file '/dev/zero': a character device, not a file"),
            std::string::npos)
      << err;
  char key_path[] = "/tmp/alight-key-XXXXXX";
  const int fd = mkstemp(key_path);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(write(fd, "12345", 5), 5);
  close(fd);
  err = start_error(graph_xml(
      port, "", std::string("<param name=\"signing_key_file\" value=\"") + key_path + "\"/>", ""));
  unlink(key_path);
  EXPECT_NE(err.find(std::string("signing_key_file '") + key_path +
                     "': not a key (64 hexadecimal digits)"),
            std::string::npos)
      << err;
  // A port already taken.
  UdpLink taken;
  std::string error;
  ASSERT_TRUE(taken.open(*parse_endpoint("127.0.0.1:0"), std::nullopt, error));
  err = start_error(graph_xml(taken.local_port(), "", "", ""));
  EXPECT_NE(err.find("stage 'autopilot': start failed: bind 127.0.0.1:" +
                     std::to_string(taken.local_port()) + ": Address already in use"),
            std::string::npos)
      << err;
}

TEST(MavlinkLink, SignedLink) {
  // A signing key shared by the stage and the stand-in autopilot: the stage
  // reads only frames signed with it (each once), and signs its own.
  char key_path[] = "/tmp/alight-key-XXXXXX";
  const int fd = mkstemp(key_path);
  ASSERT_GE(fd, 0);
  const std::string key_hex(64, 'c');
  ASSERT_EQ(write(fd, key_hex.data(), key_hex.size()), 64);
  close(fd);
  const SigningKey key = *parse_signing_key(key_hex);

  std::string error;
  const AutopilotSocket autopilot;
  const uint16_t stage_port = free_port();
  std::string problems;
  auto graph = load(graph_xml(stage_port, autopilot.address(),
                              std::string("<param name=\"signing_key_file\" value=\"") + key_path +
                                  "\"/>",
                              ""),
                    problems);
  ASSERT_TRUE(graph) << problems;
  alight::RunResult result;
  std::thread flying([&] { result = run(*graph, 1.0); });

  Registry known = common_messages();
  Parser parser(known);
  Verifier verifier(key);
  int heard = 0, verified = 0;
  const auto read_replies = [&] {
    std::array<uint8_t, 2048> in;
    int64_t arrival = 0;
    for (long got; (got = autopilot.link.receive(in, error, arrival)) > 0;) {
      parser.feed(std::span<const uint8_t>(in.data(), static_cast<size_t>(got)));
      Frame f;
      while (parser.next(f)) {
        ++heard;
        verified += f.signed_frame && verifier.check(f, 0) == Verifier::Verdict::kGood;
      }
    }
  };
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(900);
  while (heard == 0 && std::chrono::steady_clock::now() < until) {
    read_replies();
    usleep(1000);
  }
  UdpLink sender;
  ASSERT_TRUE(sender.open(*parse_endpoint("127.0.0.1:0"),
                          parse_endpoint("127.0.0.1:" + std::to_string(stage_port)), error));
  Signer ours(key, 0), forger(*parse_signing_key(std::string(64, 'd')), 0);
  const auto send = [&](Signer* signer, int i) {
    HighresImu m;
    m.acc = {0, 0, -9.8f};
    m.fields_updated = HighresImu::kAccel;
    std::array<uint8_t, kMaxFrame> bytes;
    size_t n = encode(m, static_cast<uint8_t>(i), 1, 1, bytes);
    const int64_t unix_ns = 1'800'000'000'000'000'000 + i * 1'000'000LL;
    if (signer) n = signer->sign(bytes, n, HighresImu::kDefinition, unix_ns);
    std::vector<uint8_t> datagram(bytes.begin(), bytes.begin() + static_cast<ptrdiff_t>(n));
    sender.send(datagram, error);
    usleep(3000);
    return datagram;
  };
  std::vector<uint8_t> replay;
  for (int i = 0; i < 50; ++i) {
    const std::vector<uint8_t> sent = send(&ours, i);
    if (i == 20) replay = sent;
  }
  for (int i = 50; i < 60; ++i) send(nullptr, i);
  for (int i = 60; i < 65; ++i) send(&forger, i);
  sender.send(replay, error);
  flying.join();
  read_replies();
  unlink(key_path);
  unlink((std::string(key_path) + ".timestamp").c_str());
  ASSERT_EQ(result.exit_code, alight::kExitOk) << result.stop_reason;
  const nlohmann::json counts = nlohmann::json::parse(result.report_json)["autopilot"];
  EXPECT_EQ(counts["imu"], 50) << counts.dump();
  EXPECT_EQ(counts["unsigned_dropped"], 10);
  EXPECT_EQ(counts["bad_signatures"], 5);
  EXPECT_EQ(counts["replayed"], 1);
  EXPECT_GE(heard, 1);
  EXPECT_EQ(verified, heard);  // every frame it sent signed with the key
}

/// A signed link's run against a stand-in autopilot that sends a signed
/// HIGHRES_IMU at each of `their_unix_ns` (after the stage's first frame):
/// the signature timestamps of the stage's frames, in order, and its stderr.
struct SignedRun {
  std::vector<uint64_t> stamps;  // of the stage's frames, all checked with `key`
  uint64_t theirs_max = 0;       // the newest timestamp the stand-in signed with
  int bad = 0;                   // stage frames unsigned or not signed with the key
  nlohmann::json counts;
  std::string stderr_text;
};
SignedRun run_signed(const std::string& signing_params, const SigningKey& key,
                     const std::vector<int64_t>& their_unix_ns, double seconds = 0.6) {
  SignedRun out;
  std::string error;
  const AutopilotSocket autopilot;
  const uint16_t stage_port = free_port();
  std::string problems;
  // Heartbeats at 20 Hz: frames enough to see the timestamps rise.
  auto graph = load(graph_xml(stage_port, autopilot.address(),
                              signing_params + "<param name=\"heartbeat_hz\" value=\"20\"/>", ""),
                    problems);
  EXPECT_TRUE(graph) << problems;
  if (!graph) return out;
  testing::internal::CaptureStderr();
  alight::RunResult result;
  std::thread flying([&] { result = run(*graph, seconds); });
  Registry known = common_messages();
  Parser parser(known, Framing::kDatagrams);
  Verifier verifier(key);
  const auto read_replies = [&] {
    std::array<uint8_t, 2048> in;
    int64_t arrival = 0;
    for (long got; (got = autopilot.link.receive(in, error, arrival)) > 0;) {
      parser.feed(std::span<const uint8_t>(in.data(), static_cast<size_t>(got)));
      for (Frame f; parser.next(f);) {
        if (f.signed_frame && verifier.check(f, 0) == Verifier::Verdict::kGood)
          out.stamps.push_back(timestamp_of(f));
        else
          ++out.bad;
      }
    }
  };
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int>(seconds * 900));
  while (out.stamps.empty() && std::chrono::steady_clock::now() < until) {
    read_replies();
    usleep(1000);
  }
  UdpLink sender;
  EXPECT_TRUE(sender.open(*parse_endpoint("127.0.0.1:0"),
                          parse_endpoint("127.0.0.1:" + std::to_string(stage_port)), error));
  Signer theirs(key, 1);
  for (size_t i = 0; i < their_unix_ns.size(); ++i) {
    HighresImu m;
    m.fields_updated = HighresImu::kAccel;
    std::array<uint8_t, kMaxFrame> bytes;
    const size_t n = theirs.sign(bytes, encode(m, static_cast<uint8_t>(i), 1, 1, bytes),
                                 HighresImu::kDefinition, their_unix_ns[i]);
    sender.send(std::span<const uint8_t>(bytes.data(), n), error);
    out.theirs_max = theirs.last();
    usleep(20'000);
    read_replies();
  }
  while (std::chrono::steady_clock::now() < until) {
    read_replies();
    usleep(1000);
  }
  flying.join();
  read_replies();
  out.stderr_text = testing::internal::GetCapturedStderr();
  EXPECT_EQ(result.exit_code, alight::kExitOk) << result.stop_reason << out.stderr_text;
  out.counts = nlohmann::json::parse(result.report_json)["autopilot"];
  return out;
}

TEST(MavlinkLink, SigningTimestampSurvivesARestartWithAnOldClock) {
  // The last run signed an hour ahead of this machine's clock now (a companion
  // computer booted with a clock an hour old): an autopilot that saw those
  // timestamps refuses any below them. The kept timestamp carries us past them.
  TemporaryFolder keys;
  const std::string key_hex(64, 'e');
  const SigningKey key = *parse_signing_key(key_hex);
  const std::string key_file = keys.write("link.key", key_hex + "\n");
  const uint64_t kept = signing_timestamp(realtime_ns()) + 3600ull * 100'000;
  keys.write("link.key.timestamp", std::to_string(kept) + "\n");
  const std::string params = "<param name=\"signing_key_file\" value=\"" + key_file + "\"/>";
  const SignedRun first = run_signed(params, key, {});
  ASSERT_GE(first.stamps.size(), 5u) << first.counts.dump();
  EXPECT_EQ(first.bad, 0);
  EXPECT_GT(first.stamps.front(), kept);
  EXPECT_TRUE(std::is_sorted(first.stamps.begin(), first.stamps.end()));
  EXPECT_EQ(first.stderr_text.find("warning"), std::string::npos) << first.stderr_text;
  // Saved at the stop: at least the last timestamp sent.
  const uint64_t saved = std::stoull(keys.read("link.key.timestamp"));
  EXPECT_GE(saved, first.stamps.back());

  // Restarted: above everything the first run sent. Then the autopilot signs
  // two hours ahead of us: our frames from then on carry timestamps above its.
  const int64_t ahead_ns = realtime_ns() + 7'200'000'000'000LL;
  const SignedRun second = run_signed(params, key, {ahead_ns, ahead_ns + 1'000'000});
  ASSERT_GE(second.stamps.size(), 5u) << second.counts.dump();
  EXPECT_EQ(second.bad, 0);
  EXPECT_GT(second.stamps.front(), first.stamps.back());
  EXPECT_EQ(second.counts["imu"], 2) << second.counts.dump();
  EXPECT_TRUE(std::is_sorted(second.stamps.begin(), second.stamps.end()));
  EXPECT_GT(second.stamps.back(), second.theirs_max);  // taken up
  EXPECT_GE(std::stoull(keys.read("link.key.timestamp")), second.stamps.back());
}

TEST(MavlinkLink, SignedWithAPassphraseFileAndNoTimestampKept) {
  // The key a ground station makes of the passphrase; the timestamp file
  // corrupt, then missing: each said, and the clock used.
  TemporaryFolder keys;
  const std::string passphrase_file = keys.write("link.passphrase", "correct horse battery staple\n");
  keys.write("link.passphrase.timestamp", "garbage\n");
  const SigningKey key = key_from_passphrase("correct horse battery staple");
  const std::string params = "<param name=\"signing_passphrase_file\" value=\"" + passphrase_file + "\"/>";
  SignedRun signed_run = run_signed(params, key, {realtime_ns()});
  ASSERT_GE(signed_run.stamps.size(), 5u) << signed_run.counts.dump();
  EXPECT_EQ(signed_run.bad, 0);
  EXPECT_EQ(signed_run.counts["imu"], 1) << signed_run.counts.dump();
  EXPECT_NE(signed_run.stderr_text.find("warning: autopilot: signing timestamp '" + passphrase_file +
                                 ".timestamp': not a signing timestamp"),
            std::string::npos)
      << signed_run.stderr_text;
  const uint64_t now = signing_timestamp(realtime_ns());
  EXPECT_LE(signed_run.stamps.back(), now);  // from the clock
  EXPECT_GT(signed_run.stamps.front(), now - 100'000);
  unlink((passphrase_file + ".timestamp").c_str());
  signed_run = run_signed(params, key, {});
  EXPECT_NE(signed_run.stderr_text.find(".timestamp': No such file or directory; starting from the clock's"),
            std::string::npos)
      << signed_run.stderr_text;
  EXPECT_EQ(signed_run.bad, 0);
  // Both a key and a passphrase: which one is meant is not guessed.
  std::string problems;
  const std::string key_file = keys.write("link.key", std::string(64, 'a'));
  auto graph = load(graph_xml(free_port(), "", params + "<param name=\"signing_key_file\" value=\"" + key_file + "\"/>", ""),
                    problems);
  ASSERT_TRUE(graph) << problems;
  testing::internal::CaptureStderr();
  EXPECT_EQ(run(*graph, 0.2).exit_code, alight::kExitInvalid);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("signing_key_file and signing_passphrase_file: give one of them"), std::string::npos) << err;
}

TEST(MavlinkCommand, KeyFromPassphrase) {
  // As MAVProxy's `signing setup PASSPHRASE` and QGroundControl make it: SHA-256.
  const std::string command = "printf 'abc\\n' | " + std::string(ALIGHT_BIN) + " mavlink --key-from-passphrase";
  FILE* out = popen(command.c_str(), "r");
  ASSERT_TRUE(out);
  char line[128] = {};
  ASSERT_TRUE(fgets(line, sizeof line, out));
  EXPECT_EQ(pclose(out), 0);
  EXPECT_EQ(std::string(line), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad\n");
  EXPECT_NE(std::system(("printf '' | " + std::string(ALIGHT_BIN) + " mavlink --key-from-passphrase 2>/dev/null").c_str()), 0);
}

/// The stage against node-mavlink's stand-in autopilot
/// (tests/mavlink/js/standin_autopilot.js): a graph with the pose and command
/// sources flown for 4 s while the stand-in sends for 1.2 s; its report
/// (what it sent, heard, and every failure of its checks) and the stage's counts.
struct InteropRun {
  nlohmann::json standin, counts;
};
InteropRun fly_against_node_mavlink(const std::string& target_frame, const std::string& key_hex = "") {
  InteropRun out;
  TemporaryFolder keys;
  std::string params = "<param name=\"target_frame\" value=\"" + target_frame +
                       "\"/><param name=\"heartbeat_hz\" value=\"5\"/>";
  if (!key_hex.empty())
    params += "<param name=\"signing_key_file\" value=\"" + keys.write("link.key", key_hex) + "\"/>";
  const uint16_t stage_port = free_port();
  std::string problems;
  auto graph = load(graph_xml(stage_port, "", params, kPose,
                              "<stage name=\"control\" type=\"mavtest.command\" rate_hz=\"50\">"
                              "<param name=\"roll_pitch_yawrate_vz\" value=\"0.1, -0.05, 0.5, 0.3\"/></stage>\n"
                              "<connect from=\"control.command\" to=\"autopilot.command\" queue=\"8\"/>\n"),
                    problems);
  EXPECT_TRUE(graph) << problems;
  if (!graph) return out;
  alight::RunResult result;
  // (4 s: node starts slowly on a loaded machine, and the stage must outlast what it sends.)
  std::thread flying([&] { result = run(*graph, 4.0); });
  usleep(200'000);  // the stage bound (what the stand-in sends before is lost)
  const std::string command = std::string("cd ") + MAVLINK_JS_DIR + " && " + MAVLINK_NODE +
                              " standin_autopilot.js --stage 127.0.0.1:" + std::to_string(stage_port) +
                              " --seconds 1.2 --frame " + target_frame +
                              (key_hex.empty() ? "" : " --key " + key_hex) + " 2>" + keys.path + "/stderr";
  std::string text;
  if (FILE* standin = popen(command.c_str(), "r")) {
    char chunk[4096];
    for (size_t n; (n = fread(chunk, 1, sizeof chunk, standin)) > 0;) text.append(chunk, n);
    EXPECT_EQ(pclose(standin), 0) << keys.read("stderr");
  }
  flying.join();
  EXPECT_EQ(result.exit_code, alight::kExitOk) << result.stop_reason;
  out.standin = nlohmann::json::parse(text, nullptr, false);
  if (out.standin.is_discarded()) {
    ADD_FAILURE() << "the stand-in said no JSON: " << text << keys.read("stderr");
    out.standin = nlohmann::json::object();
  }
  if (result.exit_code == alight::kExitOk) out.counts = nlohmann::json::parse(result.report_json)["autopilot"];
  return out;
}

/// What every run against the stand-in must show: its checks all passed on
/// frames of every kind the stage sends, and the stage read all it was sent.
void expect_interop(const InteropRun& r) {
  SCOPED_TRACE(r.standin.dump());
  SCOPED_TRACE(r.counts.dump());
  ASSERT_TRUE(r.standin.contains("failures"));
  EXPECT_TRUE(r.standin["failures"].empty());
  EXPECT_EQ(r.standin["splitter"]["invalid"], 0);  // node-mavlink found no wrong checksum
  EXPECT_EQ(r.standin["splitter"]["unknown"], 0);
  const nlohmann::json& heard = r.standin["received"];
  EXPECT_GE(heard.value("HEARTBEAT", 0), 4);
  EXPECT_GE(heard.value("LANDING_TARGET", 0), 10);
  EXPECT_GE(heard.value("SET_ATTITUDE_TARGET", 0), 40);
  EXPECT_GE(r.standin["probes"].get<int>(), 5);
  EXPECT_EQ(heard.value("TIMESYNC", 0), r.standin["probes"]);  // every request answered
  EXPECT_EQ(r.counts["crc_errors"], 0);
  EXPECT_EQ(r.counts["unknown"], 0);
  EXPECT_EQ(r.counts["imu"], r.standin["imu_good"]);  // each of its IMU samples, once
  EXPECT_EQ(r.counts["rejected"], 0);
  EXPECT_GE(r.counts["autopilot_heartbeats"].get<int>(), 2);
  EXPECT_EQ(r.counts["timesyncs_answered"], r.standin["probes"]);
  // (The stage flies on after the stand-in has stopped listening.)
  EXPECT_GE(r.counts["targets_sent"], heard.value("LANDING_TARGET", 0));
  EXPECT_GE(r.counts["commands_sent"], heard.value("SET_ATTITUDE_TARGET", 0));
}

TEST(MavlinkInterop, NodeMavlinkAutopilotUnsignedBodyFrame) {
  const InteropRun r = fly_against_node_mavlink("body_frd");
  expect_interop(r);
  EXPECT_EQ(r.counts["unsigned_dropped"], 0);
  EXPECT_EQ(r.counts["lost"], 0);  // its sequence numbers followed without a gap
}

TEST(MavlinkInterop, NodeMavlinkAutopilotSignedLocalFrame) {
  // Signed both ways, the stand-in's clock an hour ahead: the stage's
  // timestamps take its up; its unsigned, forged and replayed frames refused.
  const InteropRun r = fly_against_node_mavlink("local_ned", std::string(32, 'a') + std::string(32, '5'));
  expect_interop(r);
  EXPECT_EQ(r.counts["unsigned_dropped"], 10);
  EXPECT_EQ(r.counts["bad_signatures"], 5);
  EXPECT_EQ(r.counts["replayed"], 1);
  EXPECT_GT(r.standin.value("/signed_timestamps/stage_last"_json_pointer, 0),
            r.standin.value("/signed_timestamps/ours_last"_json_pointer, 0));
}

TEST(MavlinkCommand, TellsWhatArrives) {
  // `alight mavlink` listening while a stand-in autopilot sends HIGHRES_IMU at
  // about 200 Hz with a HEARTBEAT every 50th, and one frame corrupted.
  const uint16_t port = free_port();
  char err_path[] = "/tmp/alight-mavlink-XXXXXX";
  const int err_fd = mkstemp(err_path);
  ASSERT_GE(err_fd, 0);
  close(err_fd);
  const std::string command = std::string(ALIGHT_BIN) + " mavlink --bind 127.0.0.1:" +
                              std::to_string(port) + " --seconds 3 --json 2>" + err_path;
  FILE* out = popen(command.c_str(), "r");
  ASSERT_TRUE(out);
  // It says on stderr when it listens (a sanitised build takes a while to start).
  const auto said = [&] {
    std::ifstream in(err_path);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  for (int i = 0; i < 5000 && said().find("listening on") == std::string::npos; ++i) usleep(1000);
  ASSERT_NE(said().find("alight mavlink: listening on 127.0.0.1:" + std::to_string(port) + " for 3 s"),
            std::string::npos)
      << said();
  std::string error;
  UdpLink sender;
  ASSERT_TRUE(sender.open(*parse_endpoint("127.0.0.1:0"),
                          parse_endpoint("127.0.0.1:" + std::to_string(port)), error));
  StandInAutopilot standin;
  const auto begin = std::chrono::steady_clock::now(), until = begin + std::chrono::milliseconds(1200);
  while (std::chrono::steady_clock::now() < until) {
    std::vector<uint8_t> bytes = standin.next_bytes();
    if (standin.sent == 100) bytes[20] ^= 1;
    sender.send(bytes, error);
    usleep(5000);
  }
  const double sent_hz = (standin.sent - 1) /
                         std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  std::string text;
  char chunk[4096];
  for (size_t n; (n = fread(chunk, 1, sizeof chunk, out)) > 0;) text.append(chunk, n);
  ASSERT_EQ(pclose(out), 0) << text << said();
  unlink(err_path);
  const nlohmann::json report = nlohmann::json::parse(text);
  EXPECT_EQ(report["crc_errors"], 1) << text;
  bool imu = false, heartbeat = false;
  for (const auto& m : report["messages"]) {
    if (m["id"] == 105) {
      imu = true;
      EXPECT_EQ(m["name"], "HIGHRES_IMU");
      EXPECT_EQ(m["system"], 1);
      EXPECT_EQ(m["component"], 1);
      EXPECT_EQ(m["count"].get<int>(), standin.sent - 1);  // all but the corrupted one
      if (testutil::kFullSpeed) {
        EXPECT_NEAR(m["rate_hz"].get<double>(), sent_hz, 0.1 * sent_hz);
      }
    }
    if (m["id"] == 0) heartbeat = m["component"] == 2;
  }
  EXPECT_TRUE(imu) << text;
  EXPECT_TRUE(heartbeat) << text;
}

TEST(MavlinkCommand, NamesEveryCommonMessageAndUnknownIdsByNumber) {
  // SYS_STATUS and GIMBAL_DEVICE_ATTITUDE_STATUS (no structs of alight's: the
  // generated dialect's), and a message of id 12345 that no dialect here has.
  const uint16_t port = free_port();
  const std::string said = testing::TempDir() + "alight-mavlink-" + std::to_string(port) + ".err";
  const std::string command = std::string(ALIGHT_BIN) +
                              " mavlink --bind 127.0.0.1:" + std::to_string(port) +
                              " --seconds 1.5 --json 2>" + said;
  FILE* out = popen(command.c_str(), "r");
  ASSERT_TRUE(out);
  // Sent once it says it listens (its 1.5 s run from there): a loaded or
  // sanitised machine may take seconds to start it.
  const auto said_so_far = [&said] {
    std::ifstream in(said);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  for (int i = 0; i < 3000 && said_so_far().find("listening on") == std::string::npos; ++i)
    usleep(10'000);
  ASSERT_NE(said_so_far().find("listening on"), std::string::npos) << said_so_far();
  std::string error;
  UdpLink sender;
  ASSERT_TRUE(sender.open(*parse_endpoint("127.0.0.1:0"), parse_endpoint("127.0.0.1:" + std::to_string(port)), error));
  const Field foreign_fields[] = {{"uint32_t", "x"}};
  const Definition foreign{12345, "FOREIGN", foreign_fields, 4, 4};
  std::array<uint8_t, 255> payload{};
  payload.fill(7);
  for (int i = 0; i < 10; ++i)
    for (const Definition* d : {&find_published(1)->definition, &find_published(285)->definition, &foreign}) {
      std::array<uint8_t, kMaxFrame> frame;
      const size_t n = encode(*d, static_cast<uint8_t>(i), 1, 1, std::span<const uint8_t>(payload.data(), d->length), frame);
      sender.send(std::span<const uint8_t>(frame.data(), n), error);
      usleep(10'000);
    }
  std::string text;
  char chunk[4096];
  for (size_t n; (n = fread(chunk, 1, sizeof chunk, out)) > 0;) text.append(chunk, n);
  ASSERT_EQ(pclose(out), 0) << text;
  const nlohmann::json report = nlohmann::json::parse(text);
  std::map<uint32_t, nlohmann::json> by_id;
  for (const auto& m : report["messages"]) by_id[m["id"].get<uint32_t>()] = m;
  ASSERT_TRUE(by_id.count(1) && by_id.count(285) && by_id.count(12345)) << text;
  EXPECT_EQ(by_id[1]["name"], "SYS_STATUS");
  EXPECT_EQ(by_id[1]["checked"], true);
  EXPECT_EQ(by_id[285]["name"], "GIMBAL_DEVICE_ATTITUDE_STATUS");
  EXPECT_EQ(by_id[12345]["name"], "12345");  // by number, unchecked
  EXPECT_EQ(by_id[12345]["checked"], false);
  EXPECT_GE(by_id[12345]["count"].get<int>(), 5);
  EXPECT_GE(by_id[1]["count"].get<int>(), 5);
  EXPECT_EQ(report["crc_errors"], 0);
}

}  // namespace
}  // namespace mavlink
