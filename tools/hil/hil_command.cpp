// `alight hil`: the hardware-in-the-loop rehearsal (docs/vehicle.md). The
// simulated world (graphs/hil_world.xml) runs as one `alight run` process and
// plays the autopilot, the gimbal and the camera over MAVLink and an RTP stream
// on loopback; the vehicle graph runs unchanged in another, its links and
// pipeline pointed at them. Both are stopped at the end, whatever happens; the
// landing report is the world's judge's, with the vehicle controller's modes.

#include <camera/gst_publisher.hpp>

#include <alight/cli_checks.hpp>
#include <alight/plugin.hpp>
#include <alight/runtime.hpp>

#include <landing/angles.hpp>
#include <landing/data_paths.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace hil {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr double kStopWaitS = 5;      // a process asked to stop gets this long before SIGKILL
constexpr double kDefaultStartS = 2;  // the vehicle's head start: plugins, DDS, links open
constexpr auto kPoll = std::chrono::milliseconds(20);
// The stream's frames are stamped at their arrival in the vehicle: later than their
// exposure by the world's render and push (p50 2.9 ms) and the stream (p50 1.8 ms),
// measured (docs/vehicle.md). Set as the vehicle camera's stamp offset, as a real
// camera's is (docs/camera-capture.md); --vehicle-set camera.stamp_offset_ms overrides it.
constexpr double kStreamStampOffsetMs = -5;

volatile sig_atomic_t g_stop_signal = 0;
void on_signal(int signal) {
  g_stop_signal = signal;
}

/// Free UDP ports on 127.0.0.1, chosen by the kernel (bound to port 0), all
/// held until all are chosen so that they differ; a moment later the
/// processes bind them (another program could take one in between: then a
/// start error names it).
std::optional<std::vector<int>> free_ports(int count, std::string& error) {
  std::vector<int> fds, ports;
  for (int i = 0; i < count; ++i) {
    const int fd = socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t length = sizeof a;
    if (fd < 0 || bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
        getsockname(fd, reinterpret_cast<sockaddr*>(&a), &length) != 0) {
      error = std::string("no free UDP port on 127.0.0.1: ") + std::strerror(errno);
      if (fd >= 0) close(fd);
      break;
    }
    fds.push_back(fd);
    ports.push_back(ntohs(a.sin_port));
  }
  for (const int fd : fds) close(fd);
  if (static_cast<int>(ports.size()) != count) return std::nullopt;
  return ports;
}

/// A child process: `alight run ...`, its output into `log`, killed by the
/// kernel should this process die first (PR_SET_PDEATHSIG), so that no run is
/// left behind.
struct Child {
  std::string name, log;
  pid_t pid = -1;
  std::optional<int> exit_code;
  Clock::time_point stop_asked{};
  bool stop_sent = false, killed = false;

  bool spawn(const std::string& exe, const std::vector<std::string>& args, std::string& error) {
    std::vector<std::string> storage = args;
    storage.insert(storage.begin(), exe);
    std::vector<char*> argv;
    for (std::string& a : storage) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t parent = getpid();
    pid = fork();
    if (pid < 0) {
      error = name + ": cannot start: " + std::strerror(errno);
      return false;
    }
    if (pid == 0) {  // only async-signal-safe calls until exec
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (getppid() != parent) _exit(127);
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        dup2(fd, STDOUT_FILENO);
        dup2(fd, STDERR_FILENO);
      }
      execv(exe.c_str(), argv.data());
      _exit(127);
    }
    return true;
  }

  bool running() const { return pid > 0 && !exit_code; }

  /// Reaps the child if it has ended; SIGKILL once a stop asked kStopWaitS ago was not obeyed.
  void poll() {
    if (!running()) return;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return;
    }
    if (stop_sent && !killed &&
        std::chrono::duration<double>(Clock::now() - stop_asked).count() > kStopWaitS) {
      kill(pid, SIGKILL);
      killed = true;
    }
  }

  /// SIGINT: `alight run` stops its stages and writes its report.
  void stop() {
    if (!running() || stop_sent) return;
    kill(pid, SIGINT);
    stop_sent = true;
    stop_asked = Clock::now();
  }
};

struct Options {
  std::string vehicle_graph, world_graph, report, log_dir, dds;
  std::vector<std::string> world_sets, vehicle_sets;
  double timeout_s = 0, start_s = kDefaultStartS;
};

/// The ports of one rehearsal: each link's two ends and the stream.
struct Ports {
  int autopilot_world, autopilot_vehicle, gimbal_world, gimbal_vehicle, video;
};
std::string at(int port) {
  return "127.0.0.1:" + std::to_string(port);
}

std::vector<std::string> world_args(const Options& o, const Ports& p, const std::string& report) {
  std::vector<std::string> a = {"run",      o.world_graph,
                                "--report", report,
                                "--clock",  "realtime",
                                "--set",    "autopilot.bind=" + at(p.autopilot_world),
                                "--set",    "autopilot.remote=" + at(p.autopilot_vehicle),
                                "--set",    "gimbal.bind=" + at(p.gimbal_world),
                                "--set",    "gimbal.remote=" + at(p.gimbal_vehicle),
                                "--set",    "video.pipeline=" + camera::rtp_raw_sender(p.video)};
  for (const std::string& s : o.world_sets) a.insert(a.end(), {"--set", s});
  return a;
}

std::vector<std::string> vehicle_args(const Options& o, const Ports& p, const std::string& report) {
  // The default camera (384x288) is the simulated one's.
  constexpr int kWidth = 384, kHeight = 288;
  std::vector<std::string> a = {
      "run",      o.vehicle_graph,
      "--report", report,
      "--clock",  "realtime",
      "--set",    "autopilot.serial=",
      "--set",    "autopilot.bind=" + at(p.autopilot_vehicle),
      "--set",    "autopilot.remote=" + at(p.autopilot_world),
      "--set",    "ptu.serial=",
      "--set",    "ptu.bind=" + at(p.gimbal_vehicle),
      "--set",    "ptu.remote=" + at(p.gimbal_world),
      "--set",    "camera.pipeline=" + camera::rtp_raw_receiver(p.video, kWidth, kHeight),
      "--set",    "camera.stamp_offset_ms=" + alight::short_number(kStreamStampOffsetMs)};
  if (!o.dds.empty()) a.insert(a.end(), {"--dds", o.dds});
  for (const std::string& s : o.vehicle_sets) a.insert(a.end(), {"--set", s});
  return a;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  return nlohmann::json::parse(in, nullptr, false);
}

/// A path's latency [ms] from a report ("p50", "max", ...), null if absent.
nlohmann::json path_latency(const nlohmann::json& report, const std::string& name) {
  if (!report.is_object() || !report.contains("paths")) return nullptr;
  for (const nlohmann::json& p : report["paths"])
    if (p.value("name", "") == name) return p.value("latency_ms", nlohmann::json());
  return nullptr;
}

/// The world judge's landing, with the modes and target heading of the
/// vehicle's controller (the judge's own status is the autopilot's).
nlohmann::json merged_landing(const nlohmann::json& world, const nlohmann::json& vehicle) {
  nlohmann::json landing =
      world.is_object() ? world.value("landing", nlohmann::json()) : nlohmann::json();
  if (!landing.is_object())
    return nlohmann::json{{"success", false}, {"reason", "no landing in the world's report"}};
  const nlohmann::json control =
      vehicle.is_object() ? vehicle.value("control", nlohmann::json()) : nlohmann::json();
  if (control.is_object()) {
    landing["modes"] = control.value("modes", nlohmann::json::array());
    if (control.contains("touchdown_heading_deg") && landing.contains("heading_deg")) {
      const double target = control["touchdown_heading_deg"].get<double>();
      landing["target_heading_deg"] = target;
      landing["heading_error_deg"] =
          landing::wrap_angle((landing["heading_deg"].get<double>() - target) * landing::kDeg) /
          landing::kDeg;
    }
  }
  return landing;
}

/// What the transports cost: the MAVLink round trip, the IMU's age at the
/// filter, the frames' age when streamed and at the filter.
nlohmann::json latencies(const nlohmann::json& world, const nlohmann::json& vehicle) {
  nlohmann::json j;
  if (world.is_object() && world.contains("autopilot"))
    j["mavlink_round_trip_ms"] =
        world["autopilot"].value("timesync_round_trip_ms", nlohmann::json());
  j["exposure_to_stream_ms"] = path_latency(world, "exposure_to_stream");
  j["imu_age_at_filter_ms"] = path_latency(vehicle, "imu_age");
  j["arrival_to_filter_ms"] = path_latency(vehicle, "vision_latency");
  return j;
}

/// Runs both processes to the end of the world's; false on a usage problem (said).
int rehearse(const Options& o) {
  std::string error;
  const std::optional<std::vector<int>> chosen = free_ports(5, error);
  if (!chosen) {
    std::fprintf(stderr, "alight hil: %s\n", error.c_str());
    return alight::kExitInvalid;
  }
  const std::vector<int>& c = *chosen;
  const Ports ports{c[0], c[1], c[2], c[3], c[4]};
  std::error_code ec;
  std::string dir = o.log_dir;
  if (dir.empty()) {
    std::string pattern = (fs::temp_directory_path(ec) / "alight-hil-XXXXXX").string();
    if (!mkdtemp(pattern.data())) {
      std::fprintf(stderr, "alight hil: no temporary folder: %s\n", std::strerror(errno));
      return alight::kExitInvalid;
    }
    dir = pattern;
  } else if (fs::create_directories(dir, ec); ec) {
    std::fprintf(stderr, "alight hil: --log-dir %s: %s\n", dir.c_str(), ec.message().c_str());
    return alight::kExitInvalid;
  }
  const std::string exe = fs::read_symlink("/proc/self/exe", ec).string();
  const std::string world_report = dir + "/world.json", vehicle_report = dir + "/vehicle.json";

  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  Child vehicle{.name = "vehicle", .log = dir + "/vehicle.log"},
      world{.name = "world", .log = dir + "/world.log"};
  if (!vehicle.spawn(exe, vehicle_args(o, ports, vehicle_report), error)) {
    std::fprintf(stderr, "alight hil: %s\n", error.c_str());
    return alight::kExitInvalid;
  }
  const Clock::time_point begun = Clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - begun).count(); };
  while (elapsed() < o.start_s && vehicle.running() && !g_stop_signal) {
    std::this_thread::sleep_for(kPoll);
    vehicle.poll();
  }
  if (vehicle.running() && !g_stop_signal &&
      !world.spawn(exe, world_args(o, ports, world_report), error))
    std::fprintf(stderr, "alight hil: %s\n", error.c_str());
  std::string ended_by;
  // The first to end ends the other; a signal or the timeout ends both.
  while (vehicle.running() || world.running()) {
    std::this_thread::sleep_for(kPoll);
    vehicle.poll();
    world.poll();
    if (ended_by.empty()) {
      if (g_stop_signal)
        ended_by = "signal";
      else if (o.timeout_s > 0 && elapsed() > o.timeout_s)
        ended_by = "timeout";
      else if (!world.running())
        ended_by = "world ended";
      else if (!vehicle.running())
        ended_by = "vehicle ended";
    }
    if (!ended_by.empty()) {
      world.stop();
      vehicle.stop();
    }
  }

  // Ended before the world started: the vehicle could not start, or a signal came.
  if (ended_by.empty()) ended_by = g_stop_signal ? "signal" : "vehicle ended";
  const nlohmann::json w = read_json(world_report), v = read_json(vehicle_report);
  nlohmann::json out;
  out["landing"] = merged_landing(w, v);
  out["hil"] = {
      {"ended_by", ended_by},
      {"wall_s", elapsed()},
      {"logs", dir},
      {"world_exit", world.exit_code ? nlohmann::json(*world.exit_code) : nlohmann::json()},
      {"vehicle_exit", vehicle.exit_code ? nlohmann::json(*vehicle.exit_code) : nlohmann::json()},
      {"world_pid", world.pid},
      {"vehicle_pid", vehicle.pid},
      {"ports",
       {{"autopilot", {ports.autopilot_world, ports.autopilot_vehicle}},
        {"gimbal", {ports.gimbal_world, ports.gimbal_vehicle}},
        {"video", ports.video}}},
      {"latency", latencies(w, v)}};
  out["world"] = w;
  out["vehicle"] = v;
  if (!o.report.empty() && !(std::ofstream(o.report) << out.dump(2) << "\n")) {
    std::fprintf(stderr, "alight hil: --report %s: cannot be written\n", o.report.c_str());
    return alight::kExitInvalid;
  }
  std::printf("landing: %s\nhil: %s\n", out["landing"].dump(2).c_str(), out["hil"].dump(2).c_str());
  const bool processes_ok = world.exit_code == 0 && vehicle.exit_code == 0;
  if (!processes_ok)
    std::fprintf(stderr, "alight hil: world exit %s, vehicle exit %s (%s); their output is in %s\n",
                 out["hil"]["world_exit"].dump().c_str(), out["hil"]["vehicle_exit"].dump().c_str(),
                 ended_by.c_str(), dir.c_str());
  if (!processes_ok) return alight::kExitStageFailed;
  return out["landing"].value("success", false) ? alight::kExitOk : alight::kExitStageFailed;
}

int hil_main(int argc, char** argv) {
  CLI::App app{
      "The hardware-in-the-loop rehearsal: the simulated world as one process playing the "
      "autopilot\n"
      "(MAVLink over UDP), the gimbal and the camera (an RTP stream over UDP) on 127.0.0.1, the "
      "vehicle\n"
      "graph as another, real time. Prints and writes the landing report (docs/vehicle.md).\n"
      "Exit codes: 0 landed; 1 could not start; 2 usage; 3 the landing failed or a process did."};
  Options o;
  o.vehicle_graph = landing::data_file("graphs", "vehicle_ardupilot.xml");
  o.world_graph = landing::data_file("graphs", "hil_world.xml");
  app.add_option("graph", o.vehicle_graph,
                 "The vehicle graph (default: graphs/vehicle_ardupilot.xml)")
      ->check(CLI::ExistingFile);
  app.add_option("--world", o.world_graph, "The world's graph (default: graphs/hil_world.xml)")
      ->check(CLI::ExistingFile);
  app.add_option("--report", o.report,
                 "Write the report (the landing, both processes' reports) to FILE");
  app.add_option("--set", o.world_sets,
                 "Override a parameter of the world: stage.param=value (repeatable)");
  app.add_option("--vehicle-set", o.vehicle_sets,
                 "Override a parameter of the vehicle graph (repeatable)");
  app.add_option("--log-dir", o.log_dir,
                 "Keep both processes' output and reports in DIR (default: a temporary folder)");
  app.add_option("--timeout", o.timeout_s,
                 "Stop both after this many seconds (default: when the world ends)")
      ->check(alight::within(alight::Bounds::closed(0, 1e6)));
  app.add_option("--vehicle-start", o.start_s,
                 "Seconds the vehicle process gets to start before the world")
      ->check(alight::within(alight::Bounds::closed(0, 60)));
  app.add_option("--dds", o.dds, "The vehicle's taps on DDS: on or off (default: the graph's)")
      ->check(CLI::IsMember({"on", "off"}));
  if (auto code = alight::parse_arguments(app, argc, argv)) return *code;
  return rehearse(o);
}

}  // namespace
}  // namespace hil

ALIGHT_PLUGIN("hil_rehearsal", "1.0")
ALIGHT_PLUGIN_COMMANDS(
    ALIGHT_COMMAND("hil", "the hardware-in-the-loop rehearsal: world and vehicle as two processes",
                   &hil::hil_main))
