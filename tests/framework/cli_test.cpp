// The `alight` command as a user runs it: exit codes, report, log, signals, crashes.

#include "test_util.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace {

using testutil::run_command;

const std::string kAlight = ALIGHT_BIN;
const std::string kTestPlugins = std::string(" --plugin-dir ") + ALIGHT_TEST_PLUGIN_DIR;

std::string write_graph(const std::string& dir, const std::string& body) {
  std::string path = dir + "/g.xml";
  testutil::write_file(path, testutil::graph(body));
  return path;
}

TEST(Cli, ValidateExitsZeroForValidGraphsAndOneWithTheProblems) {
  auto ok = run_command(kAlight + " validate " ALIGHT_SOURCE_DIR "/graphs/tutorial.xml");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("tutorial.xml: valid"), std::string::npos);
  auto bad = run_command(kAlight + " validate " ALIGHT_SOURCE_DIR "/tests/graphs/bad/port_type_mismatch.xml" + kTestPlugins);
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("port_type_mismatch.xml:4: connect counts.out -> values.in: type mismatch"), std::string::npos)
      << bad.err;
  EXPECT_NE(bad.err.find("1 problem found"), std::string::npos) << bad.err;
}

TEST(Cli, RunWritesTheReportAndTheDeadlineLog) {
  std::string dir = testutil::temp_dir();
  auto r = run_command(kAlight + " run " ALIGHT_SOURCE_DIR "/graphs/tutorial.xml --duration 2 --seed 3 --report " + dir +
                       "/report.json --log-dir " + dir + "/log");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("alight: graph 'tutorial' ran 2.000 s (sim clock, seed 3): duration reached"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("check_filtered: 400 samples"), std::string::npos) << r.out;
  auto report = nlohmann::json::parse(testutil::read_file(dir + "/report.json"));
  EXPECT_EQ(report["clock"], "sim");
  EXPECT_EQ(report["duration_s"], 2.0);
  for (const auto& s : report["stages"]) {
    for (const char* key : {"name", "runs", "rate_hz", "exec_us", "deadline_misses"}) EXPECT_TRUE(s.contains(key)) << key;
    for (const char* key : {"p50", "p99", "max"}) EXPECT_TRUE(s["exec_us"].contains(key)) << key;
  }
  EXPECT_EQ(testutil::stage_report(report, "source")["runs"], 400);
  EXPECT_EQ(testutil::stage_report(report, "source")["rate_hz"], 200.0);
  ASSERT_EQ(report["paths"].size(), 1u);
  EXPECT_EQ(report["paths"][0]["name"], "sensing");
  EXPECT_EQ(report["check_filtered"]["pass"], true);
  auto log = testutil::read_jsonl(dir + "/log/deadline.jsonl");
  ASSERT_GE(log.size(), 2u);
  EXPECT_EQ(log.front()["event"], "start");
  EXPECT_EQ(log.back()["event"], "stop");
  std::filesystem::remove_all(dir);
}

TEST(Cli, PluginsListsStageTypesWithPortsAndParameters) {
  auto r = run_command(kAlight + " plugins");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("tutorial.noisy_source: A sine wave with seeded Gaussian noise"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("out  signal"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("param noise_std"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("testkit."), std::string::npos) << "test plugins are not on the default path";
  auto j = run_command(kAlight + " plugins --json tutorial.lowpass");
  ASSERT_EQ(j.exit_code, 0);
  auto list = nlohmann::json::parse(j.out);
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["params"][0]["name"], "cutoff_hz");
  EXPECT_EQ(list[0]["params"][0]["unit"], "Hz");
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(run_command(kAlight + " run").exit_code, 2);
  EXPECT_EQ(run_command(kAlight + " run x.xml --clock sundial").exit_code, 2);
  EXPECT_EQ(run_command(kAlight + " frobnicate").exit_code, 2);
  auto help = run_command(kAlight + " --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("Exit codes:"), std::string::npos);
}

TEST(Cli, AFailingStageExitsThree) {
  std::string dir = testutil::temp_dir();
  auto r = run_command(kAlight + " run " +
                       write_graph(dir, R"(<stage name="w" type="testkit.workload" rate_hz="10">
                         <param name="throw_at" value="2"/></stage>)") +
                       kTestPlugins + " -q");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("alight: stage 'w' threw: thrown on purpose at run 2"), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

TEST(Cli, ACrashNamesTheStageAndKeepsTheLogWrittenSoFar) {
  std::string dir = testutil::temp_dir();
  auto r = run_command(kAlight + " run " +
                       write_graph(dir, R"(<stage name="w" type="testkit.workload" rate_hz="10">
                         <param name="error_at" value="1"/><param name="crash_at" value="3"/></stage>)") +
                       kTestPlugins + " --log-dir " + dir + "/log");
  EXPECT_EQ(r.exit_code, 128 + 11) << r.err;
  EXPECT_NE(r.err.find("alight: fatal signal Segmentation fault in stage 'w' (type testkit.workload)"), std::string::npos)
      << r.err;
  auto log = testutil::read_jsonl(dir + "/log/deadline.jsonl");
  bool error_logged = false;
  for (auto& e : log) error_logged = error_logged || (e["event"] == "error" && e["run"] == 1);
  EXPECT_TRUE(error_logged) << testutil::read_file(dir + "/log/deadline.jsonl");
  std::filesystem::remove_all(dir);
}

TEST(Cli, SigintStopsARealtimeRunCleanly) {
  std::string dir = testutil::temp_dir();
  std::string g = write_graph(dir, R"(<stage name="c" type="testkit.counter" rate_hz="100"/>)");
  auto r = run_command("(" + kAlight + " run " + g + kTestPlugins + " --clock realtime --report " + dir +
                       "/r.json & pid=$!; sleep 2; kill -INT $pid; wait $pid)");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("stopped by signal"), std::string::npos) << r.out;
  auto report = nlohmann::json::parse(testutil::read_file(dir + "/r.json"));
  EXPECT_GT(testutil::stage_report(report, "c")["runs"].get<int>(), 50) << "ran for about a second of its two";
  std::filesystem::remove_all(dir);
}

// ---- Bad input: refused before any work, with the option or file named and why ----------

TEST(Cli, RunRefusesADurationThatIsNotAFiniteTimeItCanCount) {
  std::string dir = testutil::temp_dir();
  std::string g = write_graph(dir, R"(<stage name="c" type="testkit.counter" rate_hz="10"/>)");
  auto big = run_command(kAlight + " run " + g + kTestPlugins + " --duration 1e10");
  EXPECT_EQ(big.exit_code, 2) << big.err;
  EXPECT_NE(big.err.find("--duration: 1e+10 is out of range (0, 1e+09]"), std::string::npos) << big.err;
  auto nan = run_command(kAlight + " run " + g + kTestPlugins + " --duration nan");
  EXPECT_EQ(nan.exit_code, 2) << nan.err;
  EXPECT_NE(nan.err.find("--duration: 'nan' is not a finite number"), std::string::npos) << nan.err;
  std::filesystem::remove_all(dir);
}

TEST(Cli, AnUnwritableReportOrLogIsFoundBeforeTheRunAndSaidOnce) {
  std::string dir = testutil::temp_dir();
  std::string g = write_graph(dir, R"(<stage name="c" type="testkit.counter" rate_hz="10"/>)");
  auto report = run_command(kAlight + " run " + g + kTestPlugins + " --duration 100000 --report " + dir + "/no/r.json");
  EXPECT_EQ(report.exit_code, 1) << report.err;
  EXPECT_NE(report.err.find("alight: cannot write the report '" + dir + "/no/r.json': No such file or directory"),
            std::string::npos)
      << report.err;
  EXPECT_EQ(report.out.find("ran"), std::string::npos) << "nothing ran: " << report.out;

  testutil::write_file(dir + "/file", "");
  auto log = run_command(kAlight + " run " + g + kTestPlugins + " --duration 1 --log-dir " + dir + "/file");
  EXPECT_EQ(log.exit_code, 1) << log.err;
  const std::string said = "cannot write the deadline log '" + dir + "/file/deadline.jsonl': Not a directory";
  const size_t first = log.err.find(said);
  EXPECT_NE(first, std::string::npos) << log.err;
  EXPECT_EQ(log.err.find(said, first + 1), std::string::npos) << "said twice:\n" << log.err;
  std::filesystem::remove_all(dir);
}

TEST(Cli, GraphFilesThatAreNotRegularFilesAreRefusedWithWhatTheyAre) {
  std::string dir = testutil::temp_dir();
  auto zero = run_command(kAlight + " validate /dev/zero");
  EXPECT_EQ(zero.exit_code, 1);
  EXPECT_NE(zero.err.find("/dev/zero: cannot read graph file: a character device, not a file"), std::string::npos)
      << zero.err;
  auto folder = run_command(kAlight + " validate " + dir);
  EXPECT_EQ(folder.exit_code, 1);
  EXPECT_NE(folder.err.find(dir + ": cannot read graph file: a folder, not a file"), std::string::npos) << folder.err;
  auto missing = run_command(kAlight + " validate " + dir + "/none.xml");
  EXPECT_NE(missing.err.find("none.xml: cannot read graph file: No such file or directory"), std::string::npos)
      << missing.err;
  auto include = run_command(kAlight + " validate " + write_graph(dir, R"(<include file="/dev/zero"/>)") + kTestPlugins);
  EXPECT_EQ(include.exit_code, 1);
  EXPECT_NE(include.err.find("g.xml:2: include '/dev/zero': cannot read it: a character device, not a file"),
            std::string::npos)
      << include.err;
  std::filesystem::remove_all(dir);
}

TEST(Cli, AStageMissingEveryDeadlineWritesABoundedLogAndSaysSo) {
  std::string dir = testutil::temp_dir();
  std::string g = write_graph(
      dir, R"(<stage name="w" type="testkit.workload" rate_hz="1000" sim_exec_ms="0.9" deadline_ms="0.5"/>)");
  auto r = run_command(kAlight + " run " + g + kTestPlugins + " -q --duration 20 --log-dir " + dir + "/log");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto log = testutil::read_jsonl(dir + "/log/deadline.jsonl");
  size_t misses = 0;
  uint64_t suppressed = 0;
  bool limit_said = false;
  for (auto& e : log) {
    misses += e["event"] == "deadline_miss";
    limit_said = limit_said || e["event"] == "limit";
    if (e["event"] == "suppressed") suppressed += e["count"].get<uint64_t>();
  }
  EXPECT_EQ(misses, 1000u);
  EXPECT_TRUE(limit_said);
  EXPECT_GE(misses + suppressed, 19990u);  // every run but one cut by the end
  EXPECT_LT(log.size(), 1100u);
  EXPECT_NE(r.err.find("more were counted, not written"), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

}  // namespace
