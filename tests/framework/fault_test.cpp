// Injected faults (alight run --fault): the spec's grammar, and what each kind
// does to a running graph on the sim clock, exactly.

#include "faults.hpp"
#include "test_util.hpp"

#include <gtest/gtest.h>

namespace {

using alight::detail::FaultKind;
using alight::detail::parse_fault;
using testutil::graph;
using testutil::stage_report;

// A 10 Hz counter feeding a relay and a sink: in 3 s, 30 messages.
const char* kChain = R"(
  <stage name="c" type="testkit.counter" rate_hz="10"/>
  <stage name="r" type="testkit.relay" trigger="in" on_fault="disable"/>
  <stage name="s" type="testkit.sink" trigger="in"/>
  <connect from="c.out" to="r.in"/>
  <connect from="r.out" to="s.in"/>
  <path name="p" from="c" to="s"/>)";

nlohmann::json run_with(std::vector<std::string> faults, alight::RunResult* result = nullptr, uint64_t seed = 1) {
  alight::RunOptions options{.duration_s = 3.0, .seed = seed, .print_summary = false, .handle_signals = false};
  options.faults = std::move(faults);
  return testutil::run(graph(kChain), options, result);
}

TEST(FaultSpec, ParsesEveryPart) {
  std::string error;
  auto f = parse_fault("drop:camera.image@12.5+3,p=0.25", error);
  ASSERT_TRUE(f) << error;
  EXPECT_EQ(f->kind, FaultKind::kDrop);
  EXPECT_EQ(f->stage, "camera");
  EXPECT_EQ(f->port, "image");
  EXPECT_EQ(f->start_s, 12.5);
  EXPECT_EQ(f->duration_s, 3.0);
  EXPECT_EQ(f->probability, 0.25);

  f = parse_fault("delay:detector,ms=400", error);
  ASSERT_TRUE(f) << error;
  EXPECT_EQ(f->kind, FaultKind::kDelay);
  EXPECT_EQ(f->start_s, 0);
  EXPECT_FALSE(f->duration_s);
  EXPECT_EQ(f->ms, 400);

  f = parse_fault("freeze:vision+nav@20,ms=1500", error);
  ASSERT_TRUE(f) << error;
  EXPECT_EQ(f->kind, FaultKind::kFreeze);
  EXPECT_EQ(f->threads, (std::vector<std::string>{"vision", "nav"}));
}

TEST(FaultSpec, SaysWhatIsWrong) {
  const std::pair<const char*, const char*> bad[] = {
      {"bogus:x", "unknown kind 'bogus'"},
      {"stall", "stall needs a target"},
      {"drop:camera", "drop needs a port"},
      {"drop:.image", "drop needs a port"},
      {"stall:ptu@-1", "start [s]: -1 is out of range"},
      {"stall:ptu@nan", "start [s]: 'nan' is not a finite number"},
      {"stall:ptu@1+0", "duration [s]: 0 is out of range"},
      {"drop:a.b,p=1.5", "p: 1.5 is out of range"},
      {"drop:a.b,p=0", "p: 0 is out of range"},
      {"delay:detector", "delay needs ms="},
      {"stall:ptu,ms=5", "stall takes no ms"},
      {"freeze:nav++main,ms=5", "none of them empty"},
      {"freeze@1+2,ms=5", "no +DURATION"},
      {"throw:nav,x=1", "unknown option 'x=1'"},
  };
  for (auto [text, expected] : bad) {
    std::string error;
    EXPECT_FALSE(parse_fault(text, error)) << text;
    EXPECT_NE(error.find(expected), std::string::npos) << text << ": " << error;
  }
}

TEST(Faults, ATargetNotInTheGraphStopsTheRunBeforeItStarts) {
  auto refused = [](std::vector<std::string> faults) {
    std::vector<alight::Problem> problems;
    auto g = alight::Graph::load_string(graph(kChain), "faults.xml", testutil::load_options({}), problems);
    EXPECT_TRUE(g);
    alight::RunOptions options{.duration_s = 3.0, .print_summary = false, .handle_signals = false};
    options.faults = std::move(faults);
    alight::RunResult r = g->run(options);
    EXPECT_EQ(r.exit_code, alight::kExitInvalid);
    EXPECT_TRUE(r.report_json.empty());  // nothing ran
    return r.stop_reason;
  };
  EXPECT_EQ(refused({"stall:c@1", "drop:c.nothing"}), "fault 'drop:c.nothing': stage 'c' has no output 'nothing'");
  EXPECT_EQ(refused({"stall:nobody"}), "fault 'stall:nobody': no stage 'nobody' in the graph");
  EXPECT_EQ(refused({"freeze@1,ms=5", "freeze@2,ms=5"}), "fault 'freeze@2,ms=5': one freeze a run");
  EXPECT_EQ(refused({"freeze:main+gpu@1,ms=5"}), "fault 'freeze:main+gpu@1,ms=5': no thread 'gpu' in the graph");
}

TEST(Faults, DropLosesTheMessagesOfItsWindowOnly) {
  auto report = run_with({"drop:c.out@1+1"});
  EXPECT_EQ(stage_report(report, "c")["runs"], 30);
  EXPECT_EQ(report["s"]["received"], 20);  // the ten of [1, 2) s are lost
  EXPECT_EQ(report["faults"][0]["hits"], 10);
}

TEST(Faults, DropWithAProbabilityRepeatsWithTheSeedAndDiffersWithAnother) {
  auto a = run_with({"drop:c.out,p=0.5"}, nullptr, 7);
  auto b = run_with({"drop:c.out,p=0.5"}, nullptr, 7);
  auto c = run_with({"drop:c.out,p=0.5"}, nullptr, 8);
  EXPECT_EQ(a["s"]["received"], b["s"]["received"]);
  EXPECT_GT(a["faults"][0]["hits"].get<int>(), 5);
  EXPECT_LT(a["faults"][0]["hits"].get<int>(), 25);
  EXPECT_EQ(a["s"]["received"].get<int>() + a["faults"][0]["hits"].get<int>(), 30);
  EXPECT_NE(a.dump(), c.dump());
}

TEST(Faults, AStalledStageDoesNotRun) {
  auto report = run_with({"stall:c@1+1.5"});
  EXPECT_EQ(stage_report(report, "c")["runs"], 15);
  EXPECT_EQ(report["s"]["received"], 15);
}

TEST(Faults, AThrowGoesThroughTheStagesFaultPolicy) {
  // The relay's policy is disable: it runs no more, the graph flies on.
  alight::RunResult result;
  auto report = run_with({"throw:r@1"}, &result);
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_EQ(stage_report(report, "r")["faults"], 1);
  EXPECT_EQ(report["s"]["received"], 10);  // 0.0 … 0.9 s
  // The counter's is the default, stop: the run ends with the injected fault's message.
  run_with({"throw:c@1"}, &result);
  EXPECT_EQ(result.exit_code, alight::kExitStageFailed);
  EXPECT_EQ(result.stop_reason, "stage 'c' threw: injected fault");
}

TEST(Faults, ADelayMakesTheOutputsLateByExactlyThatMuch) {
  auto report = run_with({"delay:r@1+1,ms=30"});
  EXPECT_EQ(report["paths"][0]["count"], 30);
  EXPECT_EQ(report["paths"][0]["latency_ms"]["max"], 30.0);
  EXPECT_EQ(report["faults"][0]["hits"], 10);
}

TEST(Faults, AFreezeStopsTheGraphAndItsPeriodicStagesSkipWhatTheyMissed) {
  // Frozen from 1.0 to 1.45 s: at the thaw the counter runs its release of
  // 1.0 s, late, then skips those of 1.1 to 1.3 s (one overrun) and runs the
  // latest, 1.4 s, at once.
  auto report = run_with({"freeze@1,ms=450"});
  EXPECT_EQ(stage_report(report, "c")["runs"], 27);
  EXPECT_EQ(stage_report(report, "c")["overruns"], 1);
  EXPECT_EQ(stage_report(report, "c")["jitter_us"]["max"], 450000.0);
  EXPECT_EQ(report["faults"][0]["hits"], 1);
}

TEST(Faults, AFreezeOfOneThreadLeavesTheOthersRunning) {
  const char* two_threads = R"(
    <thread name="a"/>
    <thread name="b"/>
    <stage name="c" type="testkit.counter" rate_hz="10" thread="a"/>
    <stage name="d" type="testkit.counter" rate_hz="10" thread="b"/>)";
  alight::RunOptions options{.duration_s = 3.0, .print_summary = false, .handle_signals = false};
  options.faults = {"freeze:a@1,ms=500"};
  auto report = testutil::run(graph(two_threads), options);
  EXPECT_EQ(stage_report(report, "c")["runs"], 26);  // 1.0 s late at 1.5 s; 1.1 … 1.4 s skipped
  EXPECT_EQ(stage_report(report, "c")["overruns"], 1);
  EXPECT_EQ(stage_report(report, "d")["runs"], 30);
  EXPECT_EQ(stage_report(report, "d")["overruns"], 0);
}

TEST(Faults, AFreezeOnTheRealtimeClockMakesTheWorkersSleepThroughIt) {
  alight::RunOptions options{.clock = alight::ClockKind::kRealtime, .duration_s = 1.5, .print_summary = false,
                             .handle_signals = false};
  options.faults = {"freeze@0.5,ms=300"};
  auto report = testutil::run(graph(R"(<stage name="c" type="testkit.counter" rate_hz="10"/>)"), options);
  const auto& c = stage_report(report, "c");
  EXPECT_EQ(c["overruns"], 1);  // the releases of 0.6 and 0.7 s skipped
  EXPECT_GE(c["jitter_us"]["max"].get<double>(), 290e3);
  EXPECT_EQ(report["faults"][0]["hits"], 1);
}

}  // namespace
