// The sim clock: deterministic, exact virtual timing, policies.

#include "test_util.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

namespace {

using testutil::graph;
using testutil::stage_report;

std::string tutorial_xml() { return testutil::read_file(ALIGHT_SOURCE_DIR "/graphs/tutorial.xml"); }

/// Runs the tutorial graph and returns what its checker recorded, bit for bit.
std::string tutorial_record(const std::string& xml, uint64_t seed) {
  std::string dir = testutil::temp_dir();
  std::vector<alight::Problem> problems;
  auto g = alight::Graph::load_string(xml, ALIGHT_SOURCE_DIR "/graphs/tutorial.xml",
                                      testutil::load_options({"check_filtered.record_file=" + dir + "/record.csv"}),
                                      problems);
  EXPECT_TRUE(g);
  if (!g) return {};
  auto r = g->run({.duration_s = 3.0, .seed = seed, .print_summary = false, .handle_signals = false});
  EXPECT_EQ(r.exit_code, 0);
  std::string record = testutil::read_file(dir + "/record.csv");
  std::filesystem::remove_all(dir);
  return record;
}

TEST(Sim, SameSeedGivesIdenticalMessagesDifferentSeedDifferent) {
  std::string a = tutorial_record(tutorial_xml(), 11);
  std::string b = tutorial_record(tutorial_xml(), 11);
  std::string c = tutorial_record(tutorial_xml(), 12);
  EXPECT_GT(a.size(), 10000u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(Sim, ThreadLayoutDoesNotChangeTheMessages) {
  std::string spread = tutorial_xml();
  std::string single = std::regex_replace(spread, std::regex(R"( thread="\w+")"), "");
  ASSERT_NE(single, spread);
  EXPECT_EQ(tutorial_record(spread, 3), tutorial_record(single, 3));
}

const char* kChain = R"(
  <stage name="c" type="testkit.counter" rate_hz="10"/>
  <stage name="r" type="testkit.relay" trigger="in" %EXEC%/>
  <stage name="s" type="testkit.sink" trigger="in"/>
  <connect from="c.out" to="r.in"/>
  <connect from="r.out" to="s.in"/>
  <path name="p" from="c" to="s"/>)";

std::string chain(const std::string& exec) { return std::regex_replace(kChain, std::regex("%EXEC%"), exec); }

TEST(Sim, TriggeredStagesRunInTheSameInstant) {
  auto report = testutil::run(graph(chain("")), {.duration_s = 1.0});
  EXPECT_EQ(stage_report(report, "c")["runs"], 10);
  EXPECT_EQ(stage_report(report, "s")["runs"], 10);
  EXPECT_EQ(report["s"]["received"], 10);
  EXPECT_EQ(report["paths"][0]["count"], 10);
  EXPECT_EQ(report["paths"][0]["latency_ms"]["max"], 0.0);
}

TEST(Sim, SimExecDelaysOutputsByExactlyThatMuch) {
  auto report = testutil::run(graph(chain(R"(sim_exec_ms="30")")), {.duration_s = 1.0});
  EXPECT_EQ(report["paths"][0]["count"], 10);
  EXPECT_EQ(report["paths"][0]["latency_ms"]["max"], 30.0);
  EXPECT_EQ(report["paths"][0]["latency_ms"]["mean"], 30.0);
}

TEST(Sim, SimLatencyDelaysOutputsWithoutMakingTheStageBusy) {
  // A 100 Hz chain through a stage with a 30 ms pipeline latency: every
  // message still arrives (the stage is never busy), each 30 ms late.
  auto report = testutil::run(graph(std::regex_replace(chain(R"(sim_latency_ms="30")"), std::regex(R"(rate_hz="10")"),
                                                       R"(rate_hz="100")")),
                              {.duration_s = 1.0});
  EXPECT_EQ(stage_report(report, "r")["runs"], 100);
  EXPECT_EQ(stage_report(report, "r")["overruns"], 0);
  EXPECT_EQ(report["s"]["received"], 97) << "the last three are still in flight at the end";
  EXPECT_EQ(report["paths"][0]["latency_ms"]["max"], 30.0);
  EXPECT_EQ(report["paths"][0]["latency_ms"]["mean"], 30.0);
}

TEST(Sim, RunsLongerThanThePeriodOverrunAndSkipReleases) {
  auto report = testutil::run(graph(R"(
    <stage name="w" type="testkit.workload" rate_hz="100" sim_exec_ms="25" deadline_ms="10"/>)"),
                              {.duration_s = 1.0});
  const auto& w = stage_report(report, "w");
  EXPECT_EQ(w["runs"], 40);             // one every 25 ms
  EXPECT_EQ(w["overruns"], 39);         // the 40th completes at 1.000 s, after the end
  EXPECT_EQ(w["deadline_misses"], 39);  // each responds ≥ 25 ms after its release
}

TEST(Sim, DelayedConnectionsAreSeenOneInstantLater) {
  const char* body = R"(
    <stage name="s" type="testkit.sink" rate_hz="10"/>
    <stage name="c" type="testkit.counter" rate_hz="10"/>
    <connect from="c.out" to="s.in" %DELAY%/>
    <path name="p" from="c" to="s"/>)";
  auto undelayed = testutil::run(graph(std::regex_replace(body, std::regex("%DELAY%"), "")), {.duration_s = 1.0});
  EXPECT_EQ(undelayed["paths"][0]["latency_ms"]["max"], 0.0) << "the sink ranks after the counter";
  auto delayed =
      testutil::run(graph(std::regex_replace(body, std::regex("%DELAY%"), R"(delay="true")")), {.duration_s = 1.0});
  EXPECT_EQ(delayed["paths"][0]["latency_ms"]["max"], 100.0) << "declared first, the sink sees the previous count";
}

TEST(Sim, AStageCanFinishTheRun) {
  alight::RunResult r;
  auto report = testutil::run(graph(R"(
    <stage name="c" type="testkit.counter" rate_hz="10"><param name="stop_after" value="5"/></stage>)"),
                              {.duration_s = 100.0}, &r);
  EXPECT_EQ(r.exit_code, alight::kExitOk);
  EXPECT_EQ(r.stop_reason, "stage 'c' finished: counted");
  EXPECT_EQ(stage_report(report, "c")["runs"], 5);
  EXPECT_NEAR(report["duration_s"].get<double>(), 0.4, 1e-9);
}

TEST(Sim, FullQueuesDropAndEveryDropIsLogged) {
  std::string dir = testutil::temp_dir();
  auto report = testutil::run(graph(R"(
    <stage name="c" type="testkit.counter" rate_hz="100"/>
    <stage name="w" type="testkit.workload" trigger="in" sim_exec_ms="50"/>
    <connect from="c.out" to="w.in" queue="2" full="drop_newest"/>)"),
                              {.duration_s = 1.0, .log_dir = dir});
  auto events = testutil::read_jsonl(dir + "/deadline.jsonl");
  size_t drops = 0;
  for (auto& e : events) {
    if (e["event"] != "drop") continue;
    ++drops;
    EXPECT_EQ(e["stage"], "w");
    EXPECT_EQ(e["port"], "in");
    EXPECT_EQ(e["from"], "c.out");
    EXPECT_EQ(e["policy"], "drop_newest");
  }
  EXPECT_GT(drops, 50u);
  EXPECT_EQ(stage_report(report, "w")["dropped_inputs"], drops);
  EXPECT_EQ(events.front()["event"], "start");
  EXPECT_EQ(events.back()["event"], "stop");
  std::filesystem::remove_all(dir);
}

struct PolicyCase {
  std::string name;
  std::string attributes;
  std::string param;
  int exit_code;
  int runs;
  std::string state;
  std::string reason;
};

const char* kErrorAt3 = R"(<param name="error_at" value="3"/>)";
const char* kThrowAt2 = R"(<param name="throw_at" value="2"/>)";

class SimPolicy : public testing::TestWithParam<PolicyCase> {};

TEST_P(SimPolicy, HandlesErrorsAndFaultsAsConfigured) {
  const PolicyCase& c = GetParam();
  alight::RunResult r;
  auto report = testutil::run(graph(R"(<stage name="w" type="testkit.workload" rate_hz="10" )" + c.attributes + ">" +
                                    c.param + "</stage>"),
                              {.duration_s = 1.0}, &r);
  const auto& w = stage_report(report, "w");
  EXPECT_EQ(r.exit_code, c.exit_code);
  EXPECT_EQ(w["runs"], c.runs);
  EXPECT_EQ(w["state"], c.state);
  EXPECT_NE(r.stop_reason.find(c.reason), std::string::npos) << r.stop_reason;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SimPolicy,
    testing::Values(
        PolicyCase{"ErrorContinue", R"(on_error="continue")", kErrorAt3, 0, 10, "enabled", "duration reached"},
        PolicyCase{"ErrorDisable", R"(on_error="disable")", kErrorAt3, 0, 4, "disabled", "duration reached"},
        PolicyCase{"ErrorStop", R"(on_error="stop")", kErrorAt3, 3, 4, "enabled",
                   "stage 'w' failed: error on purpose at run 3"},
        PolicyCase{"ThrowStopsByDefault", "", kThrowAt2, 3, 3, "enabled", "stage 'w' threw: thrown on purpose at run 2"},
        PolicyCase{"ThrowDisable", R"(on_fault="disable")", kThrowAt2, 0, 3, "disabled", "duration reached"}),
    [](const auto& info) { return info.param.name; });

TEST(Sim, StartFailuresStopTheGraphBeforeTheFirstTick) {
  std::vector<alight::Problem> problems;
  auto g = testutil::load(graph(R"(
    <stage name="a" type="testkit.workload" rate_hz="10"><param name="fail_start" value="true"/></stage>
    <stage name="b" type="testkit.workload" rate_hz="10"><param name="fail_start" value="true"/></stage>)"),
                          problems);
  ASSERT_TRUE(g);
  testing::internal::CaptureStderr();
  auto r = g->run({.duration_s = 1.0, .print_summary = false, .handle_signals = false});
  std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(r.exit_code, alight::kExitInvalid);
  EXPECT_NE(err.find(":3: stage 'a': start failed: told to fail"), std::string::npos) << err;
  EXPECT_NE(err.find(":4: stage 'b': start failed: told to fail"), std::string::npos) << err;
}

}  // namespace
