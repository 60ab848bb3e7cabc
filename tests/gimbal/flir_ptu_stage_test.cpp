// gimbal.flir_ptu in a real-time graph against a stand-in FLIR (Directed
// Perception) PTU on a pseudo-terminal: the start's settings, commands as
// positions, positions as states; a unit that is silent from the start or
// falls silent, refuses, or is commanded beyond its limits; bad parameters.

#include "graph_run.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace gimbal::test {
namespace {

/// A PTU-D46 as its manual describes it, on the master side of a
/// pseudo-terminal: 185.1428″ a position on both axes, pan −3090 … 3090,
/// tilt −907 … 604, 1000 positions/s until told otherwise; echo on and
/// verbose until ED and FT; silent from `silent_after_s` on; `refuse`: a
/// command it answers with "! Illegal command".
class StandInPtu {
 public:
  double silent_after_s = 1e9;
  std::string refuse;

  StandInPtu() {
    char name[128] = {};
    EXPECT_EQ(openpty(&master_, &slave_, name, nullptr, nullptr), 0) << std::strerror(errno);
    fcntl(master_, F_SETFL, fcntl(master_, F_GETFL) | O_NONBLOCK);
    device = name;
  }
  ~StandInPtu() {
    stop();
    close(master_);
    close(slave_);
  }
  void start() {
    start_ = std::chrono::steady_clock::now();
    thread_ = std::thread([this] { serve(); });
  }
  void stop() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }
  std::vector<std::string> commands() {
    std::lock_guard<std::mutex> lock(mutex_);
    return commands_;
  }
  std::string device;
  static constexpr double kArcsec = 185.1428;

 private:
  struct Axis {
    double position = 0, target = 0, speed = 1000;  // [positions], [positions/s]
    long min, max;
  };
  Axis pan_{.min = -3090, .max = 3090}, tilt_{.min = -907, .max = 604};
  int master_ = -1, slave_ = -1;
  bool echo_ = true, terse_ = false;
  std::atomic<bool> running_{true};
  std::thread thread_;
  std::mutex mutex_;
  std::vector<std::string> commands_;
  std::chrono::steady_clock::time_point start_;

  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

  void say(const std::string& text) {
    for (size_t at = 0; at < text.size();) {
      const ssize_t n = write(master_, text.data() + at, text.size() - at);
      if (n > 0) at += static_cast<size_t>(n);
      else usleep(100);
    }
  }

  std::string answer(const std::string& c) {
    if (c == refuse) return "! Illegal command";
    const auto axis_of = [&](char letter) { return letter == 'P' ? &pan_ : &tilt_; };
    const std::string word = c.substr(0, 2), name = c[0] == 'P' ? "Pan" : "Tilt";
    const std::string value = c.substr(2);
    if (c == "ED") return echo_ = false, "*";
    if (c == "FT") return terse_ = true, "*";
    if (c == "FV") return terse_ = false, "*";
    if ((c[0] == 'P' || c[0] == 'T') && c.size() >= 2) {
      Axis& a = *axis_of(c[0]);
      const char what = c[1];
      if (what == 'R' && value.empty())
        return terse_ ? "* 185.1428" : "* 185.1428 seconds arc per " + name + " position";
      if (what == 'N' && value.empty())
        return terse_ ? "* " + std::to_string(a.min) : "* Minimum " + name + " position is " + std::to_string(a.min);
      if (what == 'X' && value.empty())
        return terse_ ? "* " + std::to_string(a.max) : "* Maximum " + name + " position is " + std::to_string(a.max);
      if (what == 'P' && value.empty()) {
        const long p = std::lround(a.position);
        return terse_ ? "* " + std::to_string(p) : "* Current " + name + " position is " + std::to_string(p);
      }
      if ((what == 'P' || what == 'S') && !value.empty()) {
        char* end = nullptr;
        const long v = std::strtol(value.c_str(), &end, 10);
        if (*end != '\0') return "! Illegal argument";
        if (what == 'S') return a.speed = static_cast<double>(v), "*";
        if (v > a.max) return "! Maximum allowable " + name + " position is " + std::to_string(a.max);
        if (v < a.min) return "! Minimum allowable " + name + " position is " + std::to_string(a.min);
        return a.target = static_cast<double>(v), "*";
      }
    }
    return "! Illegal command";
  }

  void move(double dt) {
    for (Axis* a : {&pan_, &tilt_}) {
      const double step = a->speed * dt;
      a->position += std::clamp(a->target - a->position, -step, step);
    }
  }

  void serve() {
    std::string pending;
    double last = 0;
    while (running_) {
      pollfd p{master_, POLLIN, 0};
      poll(&p, 1, 1);
      const double now = elapsed();
      move(now - last);
      last = now;
      char bytes[256];
      const ssize_t n = read(master_, bytes, sizeof bytes);
      if (n <= 0 || now >= silent_after_s) continue;
      for (ssize_t i = 0; i < n; ++i) {
        const char ch = bytes[i];
        if (echo_) say(std::string(1, ch));
        if (ch != ' ' && ch != '\r' && ch != '\n') {
          pending += ch;
          continue;
        }
        if (pending.empty()) continue;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          commands_.push_back(pending);
        }
        say(answer(pending) + "\r\n");
        pending.clear();
      }
    }
  }
};

/// The driver flown against `ptu` for `seconds`; its counts and the sink's.
struct Flight {
  alight::RunResult result;
  nlohmann::json counts, sink;
  std::string stderr_text;
  double seconds = 0;
};
Flight fly(StandInPtu& ptu, double pan_deg, double tilt_deg, const std::string& params, double seconds,
           const std::string& stage_attributes = "rate_hz=\"50\"", const std::string& command_params = "") {
  Flight f;
  std::string problems;
  auto graph = load(driver_graph("gimbal.flir_ptu",
                                 "<param name=\"serial\" value=\"" + ptu.device + "\"/>" + params, pan_deg,
                                 tilt_deg, stage_attributes, command_params),
                    problems);
  EXPECT_TRUE(graph) << problems;
  if (!graph) return f;
  ptu.start();
  testing::internal::CaptureStderr();
  const auto begin = std::chrono::steady_clock::now();
  f.result = run(*graph, seconds);
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  f.stderr_text = testing::internal::GetCapturedStderr();
  ptu.stop();
  if (!f.result.report_json.empty()) {
    const nlohmann::json report = nlohmann::json::parse(f.result.report_json);
    f.counts = report.value("ptu", nlohmann::json::object());
    f.sink = report.value("sink", nlohmann::json::object());
  }
  return f;
}

constexpr double kStepDeg = StandInPtu::kArcsec / 3600;

TEST(FlirPtu, DrivesAStandInUnitOnAPseudoTerminal) {
  // 20° right and 40° down: on an upright unit pan −389 and tilt −778 positions.
  StandInPtu ptu;
  const Flight f = fly(ptu, 20, 40, "<param name=\"pan_speed_deg_s\" value=\"60\"/>", 1.5, "rate_hz=\"50\"",
                       "<param name=\"nan_at\" value=\"5\"/>");
  ASSERT_EQ(f.result.exit_code, alight::kExitOk) << f.result.stop_reason << f.stderr_text;
  SCOPED_TRACE(f.counts.dump());
  const std::vector<std::string> c = ptu.commands();
  // The settings first, in order: echo off, terse, each axis' resolution and limits, the pan speed.
  const std::vector<std::string> setup{"ED", "FT", "PR", "PN", "PX", "TR", "TN", "TX", "PS1167"};
  ASSERT_GE(c.size(), setup.size());
  EXPECT_EQ(std::vector<std::string>(c.begin(), c.begin() + static_cast<ptrdiff_t>(setup.size())), setup);
  EXPECT_NE(std::find(c.begin(), c.end(), "PP-389"), c.end());
  EXPECT_NE(std::find(c.begin(), c.end(), "TP-778"), c.end());
  EXPECT_EQ(std::count(c.begin(), c.end(), "PP"), f.counts["queries"].get<long>());
  // Where it went, as angles in PtuState's convention, to a position.
  EXPECT_NEAR(f.sink["pan_deg"].get<double>(), 20, kStepDeg);
  EXPECT_NEAR(f.sink["tilt_deg"].get<double>(), 40, kStepDeg);
  EXPECT_NEAR(f.sink["pan_rate_deg_s"].get<double>(), 0, 1e-9);  // arrived
  EXPECT_EQ(f.sink["not_rising"], 0);
  EXPECT_GE(f.sink["count"].get<int>(), 30);
  EXPECT_LE(f.counts["states"].get<int>() - f.sink["count"].get<int>(), 1);  // the last may not be taken
  EXPECT_GE(f.counts["commands_sent"].get<int>(), 20);
  EXPECT_EQ(f.counts["bad_commands"], 1);  // the NaN
  EXPECT_EQ(f.counts["refused"], 0);
  EXPECT_EQ(f.counts["timeouts"], 0);
  EXPECT_EQ(f.counts["unparsed_lines"], 0);
  EXPECT_EQ(f.counts["commands_clamped"], 0);
}

TEST(FlirPtu, CommandsHeldToTheUnitsLimits) {
  // 80° down is beyond the unit's tilt limit (907 positions, 46.6°): sent as
  // the limit, never refused; 200° right beyond pan_max_deg (150 here).
  StandInPtu ptu;
  const Flight f = fly(ptu, 200, 80, "<param name=\"pan_max_deg\" value=\"150\"/>", 1.0);
  ASSERT_EQ(f.result.exit_code, alight::kExitOk) << f.result.stop_reason << f.stderr_text;
  EXPECT_EQ(f.counts["refused"], 0) << f.counts.dump();
  EXPECT_EQ(f.counts["commands_clamped"], f.counts["commands_sent"]);
  const std::vector<std::string> c = ptu.commands();
  EXPECT_NE(std::find(c.begin(), c.end(), "TP-907"), c.end());
  EXPECT_NE(std::find(c.begin(), c.end(), "PP-" + std::to_string(std::lround(150 / kStepDeg))), c.end());
}

TEST(FlirPtu, ASilentUnitFailsTheStart) {
  // Nothing answers: the start fails after reply_timeout_ms, naming the device.
  StandInPtu ptu;
  ptu.silent_after_s = 0;
  const Flight f = fly(ptu, 0, 0, "<param name=\"reply_timeout_ms\" value=\"100\"/>", 5);
  EXPECT_EQ(f.result.exit_code, alight::kExitInvalid);
  EXPECT_NE(f.stderr_text.find("stage 'ptu': start failed: no reply to 'ED ' within 100 ms: is the unit on " +
                               ptu.device + " at 9600 bit/s and powered?"),
            std::string::npos)
      << f.stderr_text;
  EXPECT_LT(f.seconds, 2);
}

TEST(FlirPtu, AUnitFallingSilentIsAStageError) {
  // It answers for 0.5 s, then nothing: a stage error within reply_timeout_ms,
  // and on_error="stop" ends the run then — no hang.
  StandInPtu ptu;
  ptu.silent_after_s = 0.5;
  const Flight f = fly(ptu, 10, 10, "<param name=\"reply_timeout_ms\" value=\"100\"/>", 10,
                       "rate_hz=\"50\" on_error=\"stop\"");
  EXPECT_NE(f.result.exit_code, alight::kExitOk);
  EXPECT_NE((f.result.stop_reason + f.stderr_text).find("no reply to '"), std::string::npos)
      << f.result.stop_reason << f.stderr_text;
  EXPECT_LT(f.seconds, 3);
}

TEST(FlirPtu, RefusalsAndBadParametersAreClearErrors) {
  {
    StandInPtu ptu;
    ptu.refuse = "TR";
    const Flight f = fly(ptu, 0, 0, "", 1);
    EXPECT_EQ(f.result.exit_code, alight::kExitInvalid);
    EXPECT_NE(f.stderr_text.find("start failed: 'TR ': the unit answered '!Illegal command'"), std::string::npos)
        << f.stderr_text;
  }
  const auto start_error = [](const std::string& params) { return failed_start("gimbal.flir_ptu", params); };
  EXPECT_NE(start_error("").find("start failed: serial: the unit's serial device is required"), std::string::npos);
  EXPECT_NE(start_error("<param name=\"serial\" value=\"/dev/null\"/>").find("start failed: serial: /dev/null: not a serial line"),
            std::string::npos);
  StandInPtu ptu;
  EXPECT_NE(start_error("<param name=\"serial\" value=\"" + ptu.device +
                        "\"/><param name=\"tilt_min_deg\" value=\"50\"/><param "
                        "name=\"tilt_max_deg\" value=\"10\"/>")
                .find("stage 'ptu': tilt_min_deg must be below tilt_max_deg"),
            std::string::npos)
      << "refused when the graph loads, before the unit is opened";
  // Out of a parameter's range: refused when the graph loads.
  const std::string problems = start_error("<param name=\"serial\" value=\"x\"/><param name=\"reply_timeout_ms\" value=\"1\"/>");
  EXPECT_NE(problems.find("reply_timeout_ms"), std::string::npos) << problems;
  const std::string mount = start_error("<param name=\"serial\" value=\"x\"/><param name=\"mount\" value=\"sideways\"/>");
  EXPECT_NE(mount.find("mount"), std::string::npos) << mount;
}

}  // namespace
}  // namespace gimbal::test
