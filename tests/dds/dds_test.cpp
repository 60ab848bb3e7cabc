// DDS taps and alight-ground, end to end on loopback: a tapped graph in one process,
// the ground tool in others (label dds). Every process is started here and ended here.

#include "../framework/test_util.hpp"

#include <alight/mcap.hpp>
#include "idl.hpp"
#include "landing_codecs.hpp"
#include "plugin_registry.hpp"

#include <alight/tap_cdr.hpp>
#include <alight/version.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kAlight = ALIGHT_BIN;
const std::string kGround = ALIGHT_GROUND_BIN;
const std::string kJs = std::string(ALIGHT_SOURCE_DIR) + "/tests/dds/js";

/// A process started with `sh -c "exec COMMAND"`, its output in files; killed if still
/// running when it goes out of scope.
class Proc {
 public:
  Proc(const std::string& command, const std::string& dir) {
    out_ = dir + "/proc" + std::to_string(counter_) + ".out";
    err_ = dir + "/proc" + std::to_string(counter_++) + ".err";
    pid_ = fork();
    if (pid_ == 0) {
      int o = open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      int e = open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(o, 1);
      dup2(e, 2);
      execl("/bin/sh", "sh", "-c", ("exec " + command).c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  ~Proc() {
    if (pid_ > 0 && !done_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  /// Waits up to `timeout_s`; returns the exit code, or -1 on a timeout (then kills it).
  int wait(double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        done_ = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    done_ = true;
    return -1;
  }
  void signal(int sig) { kill(pid_, sig); }
  std::string out() const { return testutil::read_file(out_); }
  std::string err() const { return testutil::read_file(err_); }

 private:
  static inline int counter_ = 0;
  pid_t pid_ = -1;
  bool done_ = false;
  std::string out_, err_;
};

/// A domain of its own for each test (even domains, so that d + 1 is free too;
/// CTest runs the DDS tests one at a time besides).
int test_domain() {
  const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  return static_cast<int>(10 + 2 * (std::hash<std::string>{}(name) % 100));
}

std::string ground(int domain) { return kGround + " --domain " + std::to_string(domain) + " "; }

/// A tapped graph: a 100 Hz counter tapped whole and at 10 Hz, with the testkit codecs.
std::string counter_graph(const std::string& extra_attrs = "", const std::string& extra = "") {
  return testutil::graph(std::string("<plugin_dir path=\"") + ALIGHT_TEST_PLUGIN_DIR + "\"/>\n"
                         "<stage name=\"a\" type=\"testkit.counter\" rate_hz=\"100\" deadline_ms=\"5\"/>\n"
                         "<stage name=\"sink\" type=\"testkit.sink\" trigger=\"in\"/>\n"
                         "<connect from=\"a.out\" to=\"sink.in\" queue=\"16\"/>\n"
                         "<tap port=\"a.out\" topic=\"rt/test/count\"/>\n"
                         "<tap port=\"a.out\" topic=\"rt/test/count_10hz\" rate_hz=\"10\"/>\n" +
                             extra,
                         "name=\"dds_test\" " + extra_attrs);
}

std::string write_graph(const std::string& dir, const std::string& xml) {
  std::string path = dir + "/g.xml";
  testutil::write_file(path, xml);
  return path;
}

json parse_last_json(const std::string& text) {
  size_t at = text.find('{');
  return json::parse(text.substr(at == std::string::npos ? 0 : at));
}

}  // namespace

TEST(DdsTaps, SubscriberInAnotherProcessReceivesTheTapsAtTheirRates) {
  std::string dir = testutil::temp_dir();
  int d = test_domain();
  std::string g = write_graph(dir, counter_graph());
  Proc vehicle(kAlight + " run " + g + " --clock realtime --duration 4 --dds-domain " + std::to_string(d) +
                   " --report " + dir + "/report.json",
               dir);
  Proc stats(ground(d) + "stats --duration 3 --json", dir);
  ASSERT_EQ(stats.wait(20), 0) << stats.err();
  ASSERT_EQ(vehicle.wait(20), 0) << vehicle.err();
  json s = parse_last_json(stats.out());
  ASSERT_TRUE(s.contains("rt/test/count")) << stats.out();
  ASSERT_TRUE(s.contains("rt/test/count_10hz")) << stats.out();
  if (testutil::kFullSpeed) {
    EXPECT_NEAR(s["rt/test/count"]["rate_hz"].get<double>(), 100.0, 10.0) << s.dump(2);
    EXPECT_NEAR(s["rt/test/count_10hz"]["rate_hz"].get<double>(), 10.0, 1.5) << s.dump(2);
    EXPECT_GT(s["rt/test/count"]["count"].get<int>(), 150);
  }
  EXPECT_EQ(s["rt/test/count"]["clock"], "wall");
  if (testutil::kFullSpeed) {
    EXPECT_LT(s["rt/test/count"]["latency_ms"]["p50"].get<double>(), 20.0);
  }
  EXPECT_GE(s["rt/test/count"]["latency_ms"]["p50"].get<double>(), 0.0);
  // Best effort over UDP: a loaded machine may lose the odd sample, never many.
  if (testutil::kFullSpeed) {
    EXPECT_LE(s["rt/test/count"]["gaps"].get<int>(), s["rt/test/count"]["count"].get<int>() / 50) << s.dump(2);
  }
  ASSERT_TRUE(s.contains("rt/alight/timing")) << "the timing monitor's topic";
  if (testutil::kFullSpeed) {
    EXPECT_GE(s["rt/alight/timing"]["count"].get<int>(), 2);
  }
  // The vehicle's report counts what it published.
  json report = json::parse(testutil::read_file(dir + "/report.json"));
  ASSERT_TRUE(report.contains("dds")) << report.dump(2);
  EXPECT_TRUE(report["dds"]["enabled"].get<bool>());
  EXPECT_EQ(report["dds"]["transport"], "loopback");
  const json& taps = report["dds"]["taps"];
  ASSERT_EQ(taps.size(), 2u);
  EXPECT_EQ(taps[0]["dropped"].get<int>(), 0);
  if (testutil::kFullSpeed) {
    EXPECT_GE(taps[0]["published"].get<int>(), 395);
    EXPECT_NEAR(taps[1]["published"].get<double>(), 40, 2);
    EXPECT_GT(taps[1]["decimated"].get<int>(), 350);
  }
  EXPECT_NE(vehicle.out().find("DDS taps on domain"), std::string::npos) << vehicle.out();
}

TEST(DdsTaps, EchoDecodesSamplesAndSimRunsAreStampedWithSimTime) {
  std::string dir = testutil::temp_dir();
  int d = test_domain();
  // A sim run paced to about real time by a stage that sleeps 10 ms a run.
  std::string g = write_graph(dir, counter_graph("clock=\"sim\"",
                                                 "<stage name=\"w\" type=\"testkit.workload\" rate_hz=\"100\">"
                                                 "<param name=\"sleep_ms\" value=\"10\"/></stage>\n"));
  Proc vehicle(kAlight + " run " + g + " --duration 4 -q --dds-domain " + std::to_string(d), dir);
  Proc echo(ground(d) + "echo rt/test/count_10hz --json --count 5 --timeout 15", dir);
  ASSERT_EQ(echo.wait(20), 0) << echo.err();
  ASSERT_EQ(vehicle.wait(20), 0) << vehicle.err();
  std::istringstream lines(echo.out());
  std::string line;
  int n = 0;
  uint64_t last_seq = 0;
  while (std::getline(lines, line)) {
    json j = json::parse(line);
    const json& m = j["msg"];
    EXPECT_EQ(m["header"]["frame_id"], "testkit");
    // Sim time from the start of the run, not the wall clock.
    EXPECT_LT(m["header"]["stamp"]["sec"].get<int64_t>(), 10);
    const uint64_t seq = m["seq"].get<uint64_t>();
    EXPECT_EQ(m["n"].get<uint64_t>() + 1, seq);
    if (n) {
      EXPECT_EQ(seq, last_seq + 10) << "decimated to every 10th of 100 Hz";
    }
    last_seq = seq;
    ++n;
  }
  EXPECT_EQ(n, 5);
}

TEST(DdsTaps, RecordThenReplayReproducesTheSampleCountsAndNodeReadsBothFiles) {
  std::string dir = testutil::temp_dir();
  int d = test_domain(), d2 = d + 1;
  std::string g = write_graph(dir, counter_graph());
  {
    Proc rec(ground(d) + "record " + dir + "/flight.mcap --duration 4", dir);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    Proc vehicle(kAlight + " run " + g + " --clock realtime --duration 2.5 -q --dds-domain " + std::to_string(d), dir);
    ASSERT_EQ(vehicle.wait(20), 0) << vehicle.err();
    ASSERT_EQ(rec.wait(20), 0) << rec.err();
  }
  {
    Proc rec(ground(d2) + "record " + dir + "/replay.mcap --duration 5 --compression none", dir);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    Proc replay(ground(d2) + "replay " + dir + "/flight.mcap", dir);
    ASSERT_EQ(replay.wait(20), 0) << replay.err();
    ASSERT_EQ(rec.wait(20), 0) << rec.err();
  }
  auto check = [&](const std::string& file) {
    auto r = testutil::run_command("cd " + kJs + " && node check_mcap.js " + file);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? json::parse(r.out) : json();
  };
  json a = check(dir + "/flight.mcap"), b = check(dir + "/replay.mcap");
  ASSERT_FALSE(a.is_null());
  ASSERT_FALSE(b.is_null());
  // 250 samples flown at 100 Hz; those before discovery completes are lost (best
  // effort), which on a loaded 2-core machine can take the best part of a second.
  const int flown = a["topics"]["rt/test/count"]["count"].get<int>();
  EXPECT_GT(flown, 100);
  EXPECT_EQ(a["topics"]["rt/test/count"]["schema"], "testkit_msgs::msg::Count");
  EXPECT_EQ(a["topics"]["rt/test/count"]["first"]["header"]["frame_id"], "testkit");
  for (const char* t : {"rt/test/count", "rt/test/count_10hz", "rt/alight/timing"}) {
    ASSERT_TRUE(b["topics"].contains(t)) << t;
    EXPECT_NEAR(b["topics"][t]["count"].get<double>(), a["topics"][t]["count"].get<double>(),
                std::max(1.0, 0.01 * a["topics"][t]["count"].get<double>()))
        << t;
  }
  // And our own reader agrees with Node's.
  alight::mcap::Contents c;
  ASSERT_FALSE(alight::mcap::read(dir + "/flight.mcap", c));
  EXPECT_EQ(static_cast<int>(c.messages.size()), a["messages"].get<int>());
}

TEST(DdsTaps, FoxgloveServerAnswersARealClient) {
  std::string dir = testutil::temp_dir();
  int d = test_domain();
  std::string g = write_graph(dir, counter_graph());
  Proc fox(ground(d) + "foxglove --port 0 --duration 12", dir);
  std::string url;
  for (int i = 0; i < 100 && url.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::string out = fox.out();
    size_t at = out.find("ws://");
    if (at != std::string::npos) url = out.substr(at, out.find(' ', at) - at);
  }
  ASSERT_FALSE(url.empty()) << fox.err();
  Proc vehicle(kAlight + " run " + g + " --clock realtime --duration 5 -q --dds-domain " + std::to_string(d), dir);
  auto r = testutil::run_command("cd " + kJs + " && timeout 20 node foxglove_client.js " + url +
                                 " 10 10 rt/test/count rt/test/count_10hz");
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  json j = json::parse(r.out);
  EXPECT_EQ(j["serverInfo"]["name"], "alight-ground");
  EXPECT_GE(j["topics"]["rt/test/count"]["count"].get<int>(), 10);
  EXPECT_EQ(j["topics"]["rt/test/count"]["schema"], "testkit_msgs::msg::Count");
  EXPECT_EQ(j["topics"]["rt/test/count"]["last"]["header"]["frame_id"], "testkit");
  EXPECT_EQ(vehicle.wait(20), 0);
  fox.signal(SIGINT);
  EXPECT_EQ(fox.wait(10), 0) << fox.err();
}

namespace {

struct Timing {
  uint64_t misses = 0;
  double exec_p50 = 0, exec_p99 = 0;
  int dropped = 0, published = 0;
};

Timing timing_of(const std::string& report_file) {
  json r = json::parse(testutil::read_file(report_file));
  Timing t;
  const json& a = testutil::stage_report(r, "a");
  t.misses = a["deadline_misses"].get<uint64_t>();
  t.exec_p50 = a["exec_us"]["p50"].get<double>();
  t.exec_p99 = a["exec_us"]["p99"].get<double>();
  t.dropped = r["dds"]["taps"][0]["dropped"].get<int>();
  t.published = r["dds"]["taps"][0]["published"].get<int>();
  return t;
}

}  // namespace

TEST(DdsTaps, AStalledSubscriberChangesNoOnboardTiming) {
  std::string dir = testutil::temp_dir();
  int d = test_domain();
  std::string g = write_graph(dir, counter_graph());
  auto run = [&](const std::string& name) {
    Proc v(kAlight + " run " + g + " --clock realtime --duration 3 -q --dds-domain " + std::to_string(d) +
               " --report " + dir + "/" + name + ".json",
           dir);
    EXPECT_EQ(v.wait(20), 0) << v.err();
    return timing_of(dir + "/" + name + ".json");
  };
  Timing alone = run("alone");
  // Subscribers that match, then stop reading: SIGSTOP freezes them, sockets and all.
  Proc echo(ground(d) + "echo rt/test/count --json", dir);
  Proc stats(ground(d) + "stats --interval 0", dir);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  Proc vehicle(kAlight + " run " + g + " --clock realtime --duration 3 -q --dds-domain " + std::to_string(d) +
                   " --report " + dir + "/stalled.json",
               dir);
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  echo.signal(SIGSTOP);
  stats.signal(SIGSTOP);
  EXPECT_EQ(vehicle.wait(20), 0) << vehicle.err();
  Timing stalled = timing_of(dir + "/stalled.json");
  echo.signal(SIGCONT);
  stats.signal(SIGCONT);
  // Beyond noise: a handful of misses on a shared machine, the median run time within 3x + 20 µs.
  EXPECT_LE(stalled.misses, alone.misses + 3);
  EXPECT_LE(stalled.exec_p50, 3 * alone.exec_p50 + 20) << "alone " << alone.exec_p50 << " µs";
  EXPECT_EQ(stalled.dropped, 0);
  EXPECT_GE(stalled.published, 295);
}

TEST(DdsTaps, AMalformedProfileIsOneClearWarningAndTheGraphFliesOn) {
  std::string dir = testutil::temp_dir();
  std::string g = write_graph(dir, counter_graph());
  testutil::write_file(dir + "/bad.xml", "<profiles><participant profile_name=\"x\"><rtps><oops></rtps></profiles>");
  auto check = [&](const std::string& cmd, const std::string& file) {
    auto r = testutil::run_command(cmd);
    r.out += r.err;
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("alight: warning: DDS taps off: the Fast DDS profiles file '" + file), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("the graph runs without them"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("DDS taps: off ("), std::string::npos) << "the summary says so: " << r.out;
    EXPECT_NE(r.out.find("a     100 Hz"), std::string::npos) << "the graph ran: " << r.out;
  };
  check(kAlight + " run " + g + " --clock sim --duration 1 --dds-profile " + dir + "/bad.xml", dir + "/bad.xml");
  check("FASTRTPS_DEFAULT_PROFILES_FILE=" + dir + "/bad.xml " + kAlight + " run " + g + " --clock sim --duration 1",
        dir + "/bad.xml");
  auto missing = testutil::run_command(kAlight + " run " + g + " --duration 1 -q --dds-profile " + dir + "/none.xml");
  EXPECT_EQ(missing.exit_code, 0);
  EXPECT_NE(missing.err.find("cannot read the Fast DDS profiles file"), std::string::npos) << missing.err;
}

TEST(DdsTaps, TheShippedLoopbackProfileConnectsVehicleAndGround) {
  std::string dir = testutil::temp_dir();
  int d = test_domain();
  const std::string profile = std::string(ALIGHT_BUILD_DIR) + "/share/alight/dds/loopback.xml";
  ASSERT_TRUE(fs::exists(profile));
  std::string g = write_graph(dir, counter_graph());
  Proc vehicle(kAlight + " run " + g + " --clock realtime --duration 4 -q --dds-domain " + std::to_string(d) +
                   " --dds-profile " + profile,
               dir);
  auto r = testutil::run_command("FASTRTPS_DEFAULT_PROFILES_FILE=" + profile + " " + ground(d) + "list --wait 2.5 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json list = json::parse(r.out);
  bool found = false;
  for (auto& t : list)
    if (t["topic"] == "rt/test/count") {
      found = true;
      EXPECT_EQ(t["schema"], "testkit_msgs::msg::Count");
      EXPECT_EQ(t["dds_type"], "testkit_msgs::msg::dds_::Count_");
      EXPECT_EQ(t["qos"], "telemetry");
      EXPECT_NEAR(t["deadline_ms"].get<double>(), 30.0, 0.01);
    }
  EXPECT_TRUE(found) << r.out;
  EXPECT_EQ(vehicle.wait(20), 0) << vehicle.err();
}

TEST(DdsTaps, DeadlineEventsReachALateJoiner) {
  std::string dir = testutil::temp_dir();
  int d = test_domain();
  // Every 5th run of `w` sleeps past its 5 ms deadline.
  std::string g = write_graph(dir, counter_graph("", "<stage name=\"w\" type=\"testkit.workload\" rate_hz=\"50\" deadline_ms=\"5\">"
                                                     "<param name=\"overrun_every\" value=\"5\"/>"
                                                     "<param name=\"overrun_ms\" value=\"8\"/></stage>\n"));
  Proc vehicle(kAlight + " run " + g + " --clock realtime --duration 4 -q --dds-domain " + std::to_string(d), dir);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // events happen before the ground joins
  auto r = testutil::run_command(ground(d) + "echo rt/alight/events --json --count 3 --timeout 10");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json first = json::parse(r.out.substr(0, r.out.find('\n')));
  EXPECT_EQ(first["msg"]["kind"], "deadline_miss");
  if (testutil::kFullSpeed) {  // under TSan, the others miss too
    EXPECT_EQ(first["msg"]["stage"], "w");
  }
  EXPECT_NEAR(first["msg"]["limit"].get<double>(), 5.0, 1e-9);
  EXPECT_GT(first["msg"]["value"].get<double>(), 0.0);
  EXPECT_NE(first["msg"]["json"].get<std::string>().find("\"event\":\"deadline_miss\""), std::string::npos);
  EXPECT_EQ(vehicle.wait(20), 0);
}

// ---- Landing codecs: what a codec writes decodes with the IDL it publishes, here and in Node.

namespace {

/// Serialises with the codec that the landing_taps plugin exports for T.
template <class T, class Dds>
std::string serialize(const T& m, const alight_tap_context& ctx) {
  auto& registry = alight::detail::PluginRegistry::instance();
  static bool loaded = [&] {
    auto err = registry.load_file(std::string(ALIGHT_PLUGIN_DIR) + "/landing_taps.so");
    EXPECT_FALSE(err) << *err;
    return true;
  }();
  (void)loaded;
  auto codec = registry.find_codec(T::kType);
  EXPECT_TRUE(codec) << T::kType;
  if (!codec) return {};
  EXPECT_EQ(codec->codec->message_size, sizeof(T));
  EXPECT_STREQ(codec->codec->schema_idl, landing_schema(codec->codec->schema_name));
  std::vector<unsigned char> buf(64);  // small: the codec asks for more
  size_t n = codec->codec->serialize(&m, &ctx, buf.data(), buf.size());
  if (n > buf.size()) {
    buf.resize(n);
    n = codec->codec->serialize(&m, &ctx, buf.data(), buf.size());
  }
  return std::string(reinterpret_cast<const char*>(buf.data()), n);
}

json decode(const std::string& schema, const std::string& bytes) {
  alight::ground::IdlSchema s;
  auto err = s.parse(landing_schema(schema));
  EXPECT_FALSE(err) << *err;
  return s.decode(schema, reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), 1 << 20);
}

// ---- Bad recordings: bounded, said, and never a replay that sleeps for ever -------------

namespace mcap = alight::mcap;

/// An MCAP record: opcode, little-endian length, content.
std::string record(uint8_t op, const std::string& content) {
  std::string r(1, static_cast<char>(op));
  for (int i = 0; i < 8; ++i) r.push_back(static_cast<char>((content.size() >> (8 * i)) & 0xff));
  return r + content;
}
template <class T>
std::string le(T v) {
  std::string s;
  for (size_t i = 0; i < sizeof(T); ++i) s.push_back(static_cast<char>((static_cast<uint64_t>(v) >> (8 * i)) & 0xff));
  return s;
}
std::string str(const std::string& v) { return le<uint32_t>(static_cast<uint32_t>(v.size())) + v; }
const std::string kMcapMagic("\x89MCAP0\r\n", 8);

/// A recording made by hand, messages outside chunks: magic, header, a CDR
/// channel 1 of type testkit Count, the messages (channel, log_time), data end, magic.
std::string recording(const std::vector<std::pair<uint16_t, uint64_t>>& messages, bool whole = true) {
  std::string f = kMcapMagic + record(0x01, str("") + str("test"));
  f += record(0x04, le<uint16_t>(1) + le<uint16_t>(0) + str("rt/test/count") + str("cdr") +
                        str(str("dds_type") + str("testkit_msgs::msg::dds_::Count_")));
  uint32_t seq = 0;
  for (const auto& [channel, t] : messages)
    f += record(0x05, le<uint16_t>(channel) + le<uint32_t>(++seq) + le<uint64_t>(t) + le<uint64_t>(t) + std::string(8, '\0'));
  if (!whole) return f;
  return f + record(0x0f, le<uint32_t>(0)) + kMcapMagic;
}

// ---- Schemas from the domain: any peer may publish one (found by fuzz/idl_fuzz.cpp) ------

std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

TEST(Idl, DeepNestingIsRefusedNotAStackOverflow) {
  alight::ground::IdlSchema modules;
  auto err = modules.parse(repeat("module a { ", 30000));
  ASSERT_TRUE(err);
  EXPECT_NE(err->find("modules nested more than 64 deep"), std::string::npos) << *err;
  alight::ground::IdlSchema sequences;
  err = sequences.parse("struct S { " + repeat("sequence<", 20000) + "long" + repeat(">", 20000) + " x; };");
  ASSERT_TRUE(err);
  EXPECT_NE(err->find("sequences nested more than 64 deep"), std::string::npos) << *err;
}

// Typedefs of typedefs nest a type beyond what the text shows: the decoder
// counts every level, and a sample of counts 1, 1, 1, ... ends in an error.
TEST(Idl, SequencesNestedThroughTypedefsDecodeToAnErrorNotAStackOverflow) {
  std::string idl = "typedef sequence<long> T0;\n";
  for (int i = 1; i < 5000; ++i)
    idl += "typedef sequence<T" + std::to_string(i - 1) + "> T" + std::to_string(i) + ";\n";
  idl += "struct S { T4999 x; };";
  alight::ground::IdlSchema s;
  ASSERT_FALSE(s.parse(idl));
  std::string sample("\0\1\0\0", 4);
  for (int i = 0; i < 5000; ++i) sample += std::string("\1\0\0\0", 4);
  try {
    s.decode("S", reinterpret_cast<const unsigned char*>(sample.data()), sample.size());
    ADD_FAILURE() << "decoded";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "types nested too deeply");
  }
}

// Every member takes a byte of the sample at least: a struct without members
// (or an array of none) would let 4 000 000 000 values decode from 4 bytes.
TEST(Idl, EmptyStructsAndArraysAreRefused) {
  alight::ground::IdlSchema empty;
  auto err = empty.parse("module m { struct E { }; struct S { E e[4000000000]; }; };");
  ASSERT_TRUE(err);
  EXPECT_NE(err->find("line 1: a struct needs at least one member"), std::string::npos) << *err;
  alight::ground::IdlSchema none;
  err = none.parse("struct S { long x[0]; };");
  ASSERT_TRUE(err);
  EXPECT_NE(err->find("an array size must be positive"), std::string::npos) << *err;
}

TEST(Mcap, EndlessFilesAndAbsurdChunkSizesAreRefusedBeforeAllocating) {
  mcap::Contents c;
  auto err = mcap::read("/dev/zero", c);
  ASSERT_TRUE(err);
  EXPECT_EQ(*err, "cannot read '/dev/zero': a character device, not a file");

  // A chunk of the writer's, its uncompressed_size changed to 2^30 and 2^40.
  std::string dir = testutil::temp_dir();
  {
    mcap::Writer w;
    ASSERT_FALSE(w.open(dir + "/good.mcap"));
    const uint16_t ch = w.add_channel(0, "rt/x", "cdr", {});
    w.write(mcap::Message{ch, 1, 10, 10, "abcdefgh"});
    ASSERT_FALSE(w.close());
  }
  const std::string good = testutil::read_file(dir + "/good.mcap");
  // Magic, then the header (opcode, length, profile "", library): the chunk's opcode after it.
  const size_t header_end = 8 + 1 + 8 + 4 + 4 + std::string("alight-ground " ALIGHT_VERSION).size();
  const size_t chunk = good.find('\x06', header_end);
  ASSERT_EQ(chunk, header_end);
  for (uint64_t declared : {uint64_t{1} << 30, uint64_t{1} << 40}) {
    std::string bad = good;
    bad.replace(chunk + 1 + 8 + 16, 8, le<uint64_t>(declared));
    testutil::write_file(dir + "/bad.mcap", bad);
    mcap::Contents b;
    err = mcap::read(dir + "/bad.mcap", b);
    ASSERT_TRUE(err) << declared;
    EXPECT_NE(err->find("a chunk declares " + std::to_string(declared) + " bytes decompressed, more than the"),
              std::string::npos)
        << *err;
  }
  fs::remove_all(dir);
}

TEST(Mcap, ACutRecordingIsReadWithAWarning) {
  std::string dir = testutil::temp_dir();
  testutil::write_file(dir + "/cut.mcap", recording({{1, 10}, {1, 20}}, false));
  mcap::Contents c;
  ASSERT_FALSE(mcap::read(dir + "/cut.mcap", c));
  EXPECT_EQ(c.messages.size(), 2u);
  ASSERT_EQ(c.warnings.size(), 1u);
  EXPECT_NE(c.warnings[0].find("cut.mcap' is cut short (a recording that did not finish?): it ends after byte"),
            std::string::npos)
      << c.warnings[0];
  // Cut in the middle of its last record: the whole ones are read.
  const std::string whole = recording({{1, 10}, {1, 20}}, false);
  testutil::write_file(dir + "/mid.mcap", whole.substr(0, whole.size() - 5));
  mcap::Contents m;
  ASSERT_FALSE(mcap::read(dir + "/mid.mcap", m));
  EXPECT_EQ(m.messages.size(), 1u);
  EXPECT_EQ(m.warnings.size(), 1u);
  // The data whole, no footer.
  const std::string finished = recording({{1, 10}});
  testutil::write_file(dir + "/nofooter.mcap", finished.substr(0, finished.size() - 8));
  mcap::Contents n;
  ASSERT_FALSE(mcap::read(dir + "/nofooter.mcap", n));
  ASSERT_EQ(n.warnings.size(), 1u);
  EXPECT_NE(n.warnings[0].find("the summary and footer after it are missing"), std::string::npos) << n.warnings[0];
  mcap::Contents ok;
  testutil::write_file(dir + "/whole.mcap", finished);
  ASSERT_FALSE(mcap::read(dir + "/whole.mcap", ok));
  EXPECT_TRUE(ok.warnings.empty());
  fs::remove_all(dir);
}

TEST(Replay, ACutRecordingAndMessagesOnUndefinedChannelsAreSaidAndCounted) {
  std::string dir = testutil::temp_dir();
  testutil::write_file(dir + "/odd.mcap", recording({{1, 10}, {7, 20}, {7, 30}, {1, 40}}, false));
  Proc replay(ground(test_domain()) + "replay --start-delay 0 " + dir + "/odd.mcap", dir);
  EXPECT_EQ(replay.wait(10), 1) << replay.err();
  EXPECT_NE(replay.err().find("warning: '" + dir + "/odd.mcap' is cut short"), std::string::npos) << replay.err();
  EXPECT_NE(replay.err().find("warning: 2 messages on channel 7, which the file does not define, were not sent"),
            std::string::npos)
      << replay.err();
  EXPECT_NE(replay.err().find("sent 2 messages"), std::string::npos) << replay.err();
  fs::remove_all(dir);
}

TEST(Replay, AbsurdPausesAreCutWithAWarning) {
  std::string dir = testutil::temp_dir();
  testutil::write_file(dir + "/jump.mcap", recording({{1, 10}, {1, 10 + 1'000'000'000'000'000'000ull}}));
  const auto t0 = std::chrono::steady_clock::now();
  Proc jump(ground(test_domain()) + "replay --start-delay 0 " + dir + "/jump.mcap", dir);
  EXPECT_EQ(jump.wait(10), 0) << jump.err();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 8.0);
  EXPECT_NE(jump.err().find("warning: the recording pauses 1e+09 s before message 2 of channel 1; pauses over 60 s "
                            "are replayed as 1 s"),
            std::string::npos)
      << jump.err();
  fs::remove_all(dir);
}

TEST(Replay, ASignalEndsAPause) {
  std::string dir = testutil::temp_dir();
  // A pause of 50 s is replayed as it is, and SIGTERM ends it.
  testutil::write_file(dir + "/pause.mcap", recording({{1, 10}, {1, 10 + 50'000'000'000ull}}));
  Proc pause(ground(test_domain()) + "replay --start-delay 0 " + dir + "/pause.mcap", dir);
  // (Under TSan its start, to the handler of SIGTERM, takes seconds.)
  std::this_thread::sleep_for(std::chrono::milliseconds(testutil::kFullSpeed ? 700 : 5000));
  const auto signalled = std::chrono::steady_clock::now();
  pause.signal(SIGTERM);
  EXPECT_EQ(pause.wait(5), 0) << pause.err();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count(), 2.0);
  fs::remove_all(dir);
}

TEST(GroundOptions, NumbersOutOfRangeAreRefusedNamingTheOption) {
  EXPECT_EQ(testutil::unexpected_refusals({
                {kGround + " record x.mcap --duration -1", "--duration: -1 is out of range [0, 1e+09]"},
                {kGround + " record x.mcap --duration nan", "--duration: 'nan' is not a finite number"},
                {kGround + " replay x.mcap --rate nan", "--rate: 'nan' is not a finite number"},
                {kGround + " replay x.mcap --start-delay 1e300", "--start-delay: 1e+300 is out of range [0, 3600]"},
            }),
            "");
}

}  // namespace

TEST(LandingCodecs, MessagesDecodeWithTheirPublishedIdl) {
  alight_tap_context ctx{1'000'000'000'000'000'000, "g", "t"};
  landing::NavState nav;
  nav.header.stamp = alight::Time::from_seconds(2.5);
  nav.valid = true;
  nav.p_n = {1, -2, -3};
  nav.v_n = {0.1, 0.2, 0.3};
  nav.q_n_b = Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  nav.cov_p.diagonal() << 0.01 * 0.01, 0.02 * 0.02, 0.03 * 0.03;
  nav.blackout_s = 0.25;
  nav.nis = 3.5;
  json j = decode("landing_msgs::msg::NavState", serialize<landing::NavState, landing_msgs::msg::NavState>(nav, ctx));
  EXPECT_EQ(j["header"]["stamp"]["sec"], 1'000'000'002);
  EXPECT_EQ(j["header"]["stamp"]["nanosec"], 500'000'000);
  EXPECT_EQ(j["header"]["frame_id"], "pad_ned");
  EXPECT_EQ(j["valid"], true);
  EXPECT_EQ(j["position"]["z"], -3.0);
  EXPECT_DOUBLE_EQ(j["orientation"]["w"].get<double>(), nav.q_n_b.w());
  EXPECT_DOUBLE_EQ(j["orientation"]["z"].get<double>(), nav.q_n_b.z());
  EXPECT_EQ(j["sigma_position"]["y"], 0.02);
  EXPECT_EQ(j["nis"], 3.5);

  landing::VisionPose pose;
  pose.valid = true;
  pose.p_n = {4, 5, -6};
  pose.cov_p = Eigen::Matrix3d::Identity() * 0.04;
  pose.cov_att = Eigen::Matrix3d::Identity() * 0.001;
  pose.cov_p(0, 1) = 0.002;
  j = decode("geometry_msgs::msg::PoseWithCovarianceStamped",
             serialize<landing::VisionPose, geometry_msgs::msg::PoseWithCovarianceStamped>(pose, ctx));
  EXPECT_EQ(j["pose"]["pose"]["position"]["y"], 5.0);
  EXPECT_EQ(j["pose"]["covariance"].size(), 36u);
  EXPECT_EQ(j["pose"]["covariance"][0], 0.04);
  EXPECT_EQ(j["pose"]["covariance"][1], 0.002);
  EXPECT_EQ(j["pose"]["covariance"][35], 0.001);
  landing::VisionPose invalid;
  std::string none = serialize<landing::VisionPose, geometry_msgs::msg::PoseWithCovarianceStamped>(invalid, ctx);
  EXPECT_TRUE(none.empty()) << "an invalid vision pose is not published";

  landing::ImuSample imu;
  imu.has_gyro = true;
  imu.gyro_b = {0.1, 0.2, 0.3};
  j = decode("sensor_msgs::msg::Imu", serialize<landing::ImuSample, sensor_msgs::msg::Imu>(imu, ctx));
  EXPECT_EQ(j["angular_velocity"]["z"], 0.3);
  EXPECT_EQ(j["orientation_covariance"][0], -1.0);
  EXPECT_EQ(j["linear_acceleration_covariance"][0], -1.0) << "no accelerometer reading";

  landing::Image img;
  img.width = 4;
  img.height = 3;
  img.pixels = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
  j = decode("sensor_msgs::msg::Image", serialize<landing::Image, sensor_msgs::msg::Image>(img, ctx));
  EXPECT_EQ(j["encoding"], "mono8");
  EXPECT_EQ(j["step"], 4);
  EXPECT_EQ(j["data"][11], 11);

  landing::LandingStatus st;
  st.mode = landing::Mode::kDescend;
  st.target_n = {0, 0, -1};
  j = decode("landing_msgs::msg::LandingStatus", serialize<landing::LandingStatus, landing_msgs::msg::LandingStatus>(st, ctx));
  EXPECT_EQ(j["mode"], 4);
  EXPECT_EQ(j["mode_name"], "DESCEND");

  landing::PadDetection pd;
  pd.found = true;
  pd.triplet = 2;
  pd.center_px = {190.5, 140.25};
  pd.covariance(5, 5) = 0.5;
  j = decode("landing_msgs::msg::PadDetection", serialize<landing::PadDetection, landing_msgs::msg::PadDetection>(pd, ctx));
  EXPECT_EQ(j["triplet"], 2);
  EXPECT_EQ(j["center_v_px"], 140.25);
  EXPECT_EQ(j["covariance"][35], 0.5);
}

TEST(LandingCodecs, EveryModeReachesTheTapByItsName) {
  // Through the codec that the tap thread calls: every mode, FAILED too, goes
  // to the ground with its number and its name, and the published IDL's
  // constants give it the same number.
  alight_tap_context ctx{0, "g", "t"};
  const std::string idl = landing_schema("landing_msgs::msg::LandingStatus");
  for (landing::Mode m : landing::kModes) {
    landing::LandingStatus st;
    st.mode = m;
    json j = decode("landing_msgs::msg::LandingStatus",
                    serialize<landing::LandingStatus, landing_msgs::msg::LandingStatus>(st, ctx));
    EXPECT_EQ(j["mode"], static_cast<int>(m));
    EXPECT_EQ(j["mode_name"], landing::to_string(m));
    EXPECT_NE(j["mode_name"], "UNKNOWN");
    const std::string constant = std::string("const int32 ") + landing::to_string(m) + " = " +
                                 std::to_string(static_cast<int>(m)) + ";";
    EXPECT_NE(idl.find(constant), std::string::npos) << constant << " in\n" << idl;
  }
}

TEST(LandingCodecs, EveryLandingTypeDecodesInNodeFromAnMcapFile) {
  std::string dir = testutil::temp_dir();
  alight_tap_context ctx{0, "g", "t"};
  alight::mcap::Writer w;
  ASSERT_FALSE(w.open(dir + "/landing.mcap"));
  auto add = [&](const std::string& topic, const std::string& schema, const std::string& bytes) {
    ASSERT_FALSE(bytes.empty()) << topic;
    uint16_t s = w.add_schema(schema, "omgidl", landing_schema(schema));
    uint16_t c = w.add_channel(s, topic, "cdr", {});
    for (uint32_t i = 0; i < 3; ++i) {
      alight::mcap::Message m;
      m.channel_id = c;
      m.sequence = i;
      m.log_time = m.publish_time = 1000 + i;
      m.data = bytes;
      w.write(m);
    }
  };
  landing::VisionPose pose;
  pose.valid = true;
  add("rt/vision_pose", "geometry_msgs::msg::PoseWithCovarianceStamped",
      serialize<landing::VisionPose, geometry_msgs::msg::PoseWithCovarianceStamped>(pose, ctx));
  add("rt/imu", "sensor_msgs::msg::Imu", serialize<landing::ImuSample, sensor_msgs::msg::Imu>(landing::ImuSample{}, ctx));
  landing::Image img;
  img.width = 384, img.height = 288;
  img.pixels.assign(384 * 288, 7);
  add("rt/image", "sensor_msgs::msg::Image", serialize<landing::Image, sensor_msgs::msg::Image>(img, ctx));
  add("rt/nav", "landing_msgs::msg::NavState", serialize<landing::NavState, landing_msgs::msg::NavState>({}, ctx));
  add("rt/ptu", "landing_msgs::msg::PtuState", serialize<landing::PtuState, landing_msgs::msg::PtuState>({}, ctx));
  add("rt/ptu_cmd", "landing_msgs::msg::PtuCommand", serialize<landing::PtuCommand, landing_msgs::msg::PtuCommand>({}, ctx));
  add("rt/exposure", "landing_msgs::msg::ExposureCommand",
      serialize<landing::ExposureCommand, landing_msgs::msg::ExposureCommand>({}, ctx));
  add("rt/control", "landing_msgs::msg::ControlCommand",
      serialize<landing::ControlCommand, landing_msgs::msg::ControlCommand>({}, ctx));
  add("rt/status", "landing_msgs::msg::LandingStatus",
      serialize<landing::LandingStatus, landing_msgs::msg::LandingStatus>({}, ctx));
  add("rt/pad", "landing_msgs::msg::PadDetection", serialize<landing::PadDetection, landing_msgs::msg::PadDetection>({}, ctx));
  add("rt/truth", "landing_msgs::msg::VehicleTruth",
      serialize<landing::VehicleTruth, landing_msgs::msg::VehicleTruth>({}, ctx));
  ASSERT_FALSE(w.close());
  auto r = testutil::run_command("cd " + kJs + " && node check_mcap.js " + dir + "/landing.mcap");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json j = json::parse(r.out);
  EXPECT_EQ(j["messages"], 33);
  EXPECT_EQ(j["topics"].size(), 11u);
  EXPECT_EQ(j["topics"]["rt/image"]["first"]["width"], 384);
  EXPECT_EQ(j["topics"]["rt/nav"]["first"]["orientation"]["w"], 1);
  EXPECT_EQ(j["topics"]["rt/status"]["first"]["mode_name"], "READY");
}
