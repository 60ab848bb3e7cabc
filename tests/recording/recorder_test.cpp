// The onboard recorder (docs/recording.md): what a graph records, a killed run's file
// read back and recovered, a disk that blocks (the stages' timing unchanged, the drops
// counted), a full disk (the recording stops, the run goes on), files rolled over, and
// the graph problems a recording can have.

#include "test_util.hpp"

#include <alight/mcap.hpp>
#include <alight/version.hpp>

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

namespace {

using nlohmann::json;
namespace mcap = alight::mcap;
namespace fs = std::filesystem;

constexpr const char* kTutorial = ALIGHT_SOURCE_DIR "/graphs/tutorial.xml";

std::string alight_cmd() {
  return std::string(ALIGHT_BIN) + " ";
}

/// The messages of `file` on `topic`.
std::vector<const mcap::Message*> on_topic(const mcap::Contents& c, const std::string& topic) {
  std::vector<const mcap::Message*> out;
  for (const mcap::Message& m : c.messages)
    if (c.channels.at(m.channel_id).topic == topic) out.push_back(&m);
  return out;
}

constexpr double kCounterHz = 200;

/// A counter into a sink, recorded with `record` (a <record> element).
std::string counter_graph(const std::string& record) {
  return testutil::graph(R"(
    <stage name="src" type="testkit.counter" rate_hz="200" deadline_ms="5"/>
    <stage name="sink" type="testkit.sink" trigger="in"/>
    <connect from="src.out" to="sink.in" queue="1024"/>
    )" + record,
                         R"(name="counter" clock="realtime")");
}

/// The tutorial graph under the realtime clock, with `record` before its end.
std::string realtime_tutorial(const std::string& record) {
  std::string xml = testutil::read_file(kTutorial);
  xml.replace(xml.find("clock=\"sim\""), 11, "clock=\"realtime\"");
  xml.replace(xml.rfind("</graph>"), 8, record + "</graph>");
  return xml;
}

/// The messages of a recording and of the files it rolled over to.
size_t rolled_messages(const std::string& first) {
  size_t n = 0;
  for (int i = 1;; ++i) {
    std::string f = first;
    if (i > 1) f.insert(f.rfind(".mcap"), "-" + std::to_string(i));
    if (!fs::exists(f)) break;
    mcap::Contents c;
    if (mcap::read(f, c)) break;
    n += c.messages.size();
  }
  return n;
}

TEST(Recorder, RecordsEverySourceOutputAndTheNamedPortsWithTheirHeaders) {
  const std::string dir = testutil::temp_dir();
  const auto r =
      testutil::run_command(alight_cmd() + "run " + kTutorial + " -q --record " + dir +
                            "/t.mcap --record-ports filter.out --report " + dir + "/r.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  mcap::Contents c;
  ASSERT_FALSE(mcap::read(dir + "/t.mcap", c));
  EXPECT_TRUE(c.warnings.empty());
  EXPECT_EQ(c.library, "alight " ALIGHT_VERSION);
  ASSERT_TRUE(c.metadata.count("alight.run"));
  EXPECT_EQ(c.metadata["alight.run"]["clock"], "sim");
  // 10 s at 200 Hz: the source's two outputs and the filter's.
  for (const char* topic : {"source.signal", "source.truth", "filter.out"}) {
    const auto messages = on_topic(c, topic);
    ASSERT_EQ(messages.size(), 2000u) << topic;
    for (size_t i = 0; i < messages.size(); ++i) ASSERT_EQ(messages[i]->sequence, i + 1) << topic;
  }
  EXPECT_EQ(on_topic(c, "check_raw.measured").size(), 0u) << "an input is never recorded";
  const json report = json::parse(testutil::read_file(dir + "/r.json"));
  EXPECT_EQ(report["recording"]["messages"], 6000);
  EXPECT_GT(report["recording"]["cpu_s"].get<double>(), 0.0);
}

TEST(Recorder, AKilledRunLeavesAFileReadableUpToItsLastChunkAndRecoverable) {
  const std::string dir = testutil::temp_dir();
  // A recording that hands its chunk to the system every 0.1 s.
  testutil::write_file(dir + "/g.xml",
                       realtime_tutorial("<record path='cut.mcap' flush_s='0.1'/>"));
  const auto r = testutil::run_command("cd " + dir + " && timeout -s KILL 2 " + alight_cmd() +
                                       "run g.xml -q --duration 30");
  EXPECT_EQ(r.exit_code, 137) << "killed: " << r.err;
  mcap::Contents c;
  ASSERT_FALSE(mcap::read(dir + "/cut.mcap", c));
  ASSERT_FALSE(c.warnings.empty()) << "a killed run's file has no end";
  const auto signal = on_topic(c, "source.signal");
  // About a second of 200 Hz samples, less what the last 0.1 s chunk held.
  EXPECT_GT(signal.size(), 100u);
  for (size_t i = 0; i < signal.size(); ++i)
    ASSERT_EQ(signal[i]->sequence, i + 1) << "none lost before the cut";

  const auto rec =
      testutil::run_command(alight_cmd() + "recover " + dir + "/cut.mcap " + dir + "/whole.mcap");
  ASSERT_EQ(rec.exit_code, 0) << rec.err;
  mcap::Contents whole;
  ASSERT_FALSE(mcap::read(dir + "/whole.mcap", whole));
  EXPECT_TRUE(whole.warnings.empty());
  EXPECT_EQ(whole.messages.size(), c.messages.size());
  EXPECT_EQ(whole.metadata, c.metadata);
  // And it replays, for as long as it holds messages.
  const auto replay =
      testutil::run_command(alight_cmd() + "replay -q " + dir + "/whole.mcap " + dir + "/g.xml");
  EXPECT_EQ(replay.exit_code, 0) << replay.err;
}

TEST(Recorder, ADiskThatBlocksChangesNoStageTimingAndItsDropsAreCounted) {
  const std::string dir = testutil::temp_dir();
  const std::string fifo = dir + "/blocked.mcap";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  // A reader that holds the pipe open and reads nothing until the run is over: every
  // write beyond the pipe's capacity blocks the recorder's thread for the whole run.
  const int fd = open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(fd, 0);
  ASSERT_GT(fcntl(fd, F_SETPIPE_SZ, 4096), 0)
      << "a pipe of one page: the recorder blocks within a few chunks";
  constexpr double kSeconds = 1.5;
  std::thread reader([&] {
    std::this_thread::sleep_for(std::chrono::duration<double>(kSeconds + 1.0));
    fcntl(fd, F_SETFL, 0);
    char buf[65536];
    while (read(fd, buf, sizeof buf) > 0) {
    }
  });
  alight::RunOptions o;
  o.duration_s = kSeconds;
  o.realtime_priorities = false;
  const json report = testutil::run(
      counter_graph("<record path='" + fifo + "' compression='none' queue='64' flush_s='0.05'/>"),
      o);
  reader.join();
  close(fd);
  const json& src = testutil::stage_report(report, "src");
  const json& port = report["recording"]["ports"][0];
  const uint64_t runs = src["runs"];
  EXPECT_GT(port["dropped"].get<uint64_t>(), runs / 2)
      << "the ring filled and dropped, the stage went on";
  EXPECT_EQ(port["queued"].get<uint64_t>() + port["dropped"].get<uint64_t>(), runs)
      << "every message counted";
  // Had a send waited for the disk, one run of the source would have lasted as long as
  // the disk blocked (the whole run): robust to a loaded machine, unlike deadline counts.
  EXPECT_LT(src["exec_us"]["max"].get<double>(), 100e3)
      << "handing a message to the recorder never waits";
  EXPECT_GT(static_cast<double>(runs), 0.5 * kSeconds * kCounterHz) << "the source ran on";
}

TEST(Recorder, AFullDiskStopsTheRecordingWithAMessageAndTheRunGoesOn) {
  const std::string dir = testutil::temp_dir();
  testutil::write_file(dir + "/g.xml",
                       realtime_tutorial("<record path='/dev/full' flush_s='0.05'/>"));
  const auto r = testutil::run_command(alight_cmd() + "run " + dir +
                                       "/g.xml -q --duration 1 --report /dev/stdout");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the run goes on"), std::string::npos) << r.err;
  const json report = json::parse(r.out);
  EXPECT_NE(report["recording"]["stopped"].get<std::string>().find("/dev/full"), std::string::npos);
  EXPECT_GT(report["recording"]["ports"][0]["lost"].get<uint64_t>(), 0u);
  EXPECT_GT(testutil::stage_report(report, "check_filtered")["runs"].get<int>(), 150)
      << "the flight went on";
}

TEST(Recorder, FilesRollOverBySizeEachReadableAloneAndReplayedTogether) {
  const std::string dir = testutil::temp_dir();
  std::string xml = testutil::read_file(kTutorial);
  xml.replace(xml.rfind("</graph>"), 8,
              "<record path='" + dir + "/roll.mcap' compression='none' max_mb='0.05'/></graph>");
  testutil::write_file(dir + "/g.xml", xml);
  const auto r = testutil::run_command(alight_cmd() + "run -q " + dir + "/g.xml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> files{dir + "/roll.mcap"};
  for (int i = 2; fs::exists(dir + "/roll-" + std::to_string(i) + ".mcap"); ++i)
    files.push_back(dir + "/roll-" + std::to_string(i) + ".mcap");
  ASSERT_GE(files.size(), 3u);
  size_t total = 0;
  for (const std::string& f : files) {
    mcap::Contents c;
    ASSERT_FALSE(mcap::read(f, c)) << f;
    EXPECT_TRUE(c.warnings.empty()) << f;
    EXPECT_TRUE(c.metadata.count("alight.run")) << f;
    EXPECT_LT(fs::file_size(f), 0.05e6 + 20000) << f;
    total += c.messages.size();
  }
  EXPECT_EQ(total, 4000u);
  std::string all;
  for (const std::string& f : files) all += f + " ";
  const auto replay = testutil::run_command(alight_cmd() + "replay -q " + all + dir +
                                            "/g.xml --record " + dir + "/again.mcap");
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  EXPECT_EQ(rolled_messages(dir + "/again.mcap"), 4000u) << "every rolled file replayed once";
}

TEST(Recorder, TheTimingEventsAreInTheFileAsJson) {
  const std::string dir = testutil::temp_dir();
  alight::RunOptions o;
  o.duration_s = 1.0;
  // Every run of `slow` lasts 2 ms of sim time against a deadline of 1 ms: 100 misses.
  testutil::run(testutil::graph(R"(
      <stage name="src" type="testkit.counter" rate_hz="100"/>
      <stage name="slow" type="testkit.relay" trigger="in" deadline_ms="1" sim_exec_ms="2"/>
      <connect from="src.out" to="slow.in" queue="4"/>
      <record path=")" + dir + R"(/events.mcap"/>)"),
                o);
  mcap::Contents c;
  ASSERT_FALSE(mcap::read(dir + "/events.mcap", c));
  const auto events = on_topic(c, "alight/events");
  size_t misses = 0;
  for (const mcap::Message* m : events) {
    const json e = json::parse(m->data);
    misses += e.value("event", "") == "deadline_miss" && e.value("stage", "") == "slow";
  }
  EXPECT_EQ(misses, 100u) << events.size() << " events";
}

TEST(Recorder, GraphProblemsAreNamedBeforeTheRun) {
  std::vector<alight::Problem> problems;
  EXPECT_FALSE(testutil::load(testutil::graph(R"(
      <stage name="v" type="testkit.value_source" rate_hz="10"/>
      <stage name="s" type="testkit.value_sink" trigger="in"/>
      <connect from="v.out" to="s.in"/>
      <record path="x.mcap" ports="v.nope"/>)"),
                              problems));
  std::string all;
  for (const auto& p : problems) all += p.str() + "\n";
  EXPECT_NE(all.find("record v.out: no record codec for message type 'testkit.Value'"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("has no output 'nope'"), std::string::npos) << all;

  problems.clear();
  EXPECT_FALSE(testutil::load(testutil::graph(R"(
      <stage name="c" type="testkit.counter" rate_hz="10"/>
      <record path="x.mcap" sources="false" max_mb="-1" nice="20"/>)"),
                              problems));
  all.clear();
  for (const auto& p : problems) all += p.str() + "\n";
  EXPECT_NE(all.find("max_mb"), std::string::npos) << all;
  EXPECT_NE(all.find("attribute nice: 20 is out of range [0, 19]"), std::string::npos) << all;
  EXPECT_NE(all.find("nothing to record"), std::string::npos) << all;

  const auto r =
      testutil::run_command(alight_cmd() + "run " + kTutorial + " --record-ports filter.out");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--record-ports: give the file with --record FILE"), std::string::npos)
      << r.err;
  const auto unwritable = testutil::run_command(alight_cmd() + "run " + kTutorial +
                                                " --record /nonexistent/dir/x.mcap");
  EXPECT_EQ(unwritable.exit_code, 1);
  EXPECT_NE(unwritable.err.find("cannot write '/nonexistent/dir/x.mcap'"), std::string::npos)
      << unwritable.err;
}

}  // namespace
