// The realtime clock. These tests sleep, never spin, and last a few seconds at most.

#include "test_util.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

namespace {

using testutil::graph;
using testutil::stage_report;

TEST(Realtime, ExactlyTheRunsThatOverranOnPurposeMissTheirDeadline) {
  // 25 Hz, deadline 20 ms; every 10th run sleeps 25 ms (a miss, but shorter than
  // the 40 ms period, so no overrun); the others return at once.
  std::string dir = testutil::temp_dir();
  auto report = testutil::run(graph(R"(
    <stage name="w" type="testkit.workload" rate_hz="25" deadline_ms="20">
      <param name="overrun_every" value="10"/>
      <param name="overrun_ms" value="25"/>
    </stage>)"),
                              {.clock = alight::ClockKind::kRealtime, .duration_s = 2.1, .log_dir = dir});
  const auto& w = stage_report(report, "w");
  const uint64_t runs = w["runs"];
  EXPECT_GE(runs, 50u);
  std::set<uint64_t> expected, logged;
  for (uint64_t k = 9; k < runs; k += 10) expected.insert(k);
  for (auto& e : testutil::read_jsonl(dir + "/deadline.jsonl")) {
    if (e["event"] != "deadline_miss") continue;
    EXPECT_EQ(e["stage"], "w");
    EXPECT_GT(e["response_ms"].get<double>(), 20.0);
    EXPECT_EQ(e["deadline_ms"].get<double>(), 20.0);
    logged.insert(e["run"].get<uint64_t>());
  }
  if (testutil::kFullSpeed) {  // under TSan, other runs are late too
    EXPECT_EQ(logged, expected);
    EXPECT_EQ(w["deadline_misses"], expected.size());
    EXPECT_EQ(w["overruns"], 0);
  }
  std::filesystem::remove_all(dir);
}

TEST(Realtime, MessagesCrossThreadsInOrder) {
  auto report = testutil::run(graph(R"(
    <thread name="a"/>
    <thread name="b"/>
    <stage name="c" type="testkit.counter" rate_hz="500" thread="a"/>
    <stage name="r" type="testkit.relay" trigger="in" thread="b"/>
    <stage name="s" type="testkit.sink" trigger="in" thread="a"/>
    <connect from="c.out" to="r.in" queue="64"/>
    <connect from="r.out" to="s.in" queue="64"/>
    <path name="p" from="c" to="s"/>)"),
                              {.clock = alight::ClockKind::kRealtime, .duration_s = 1.0});
  const uint64_t sent = stage_report(report, "c")["runs"];
  if (testutil::kFullSpeed) {
    EXPECT_GT(sent, 400u);
  }
  EXPECT_GE(report["s"]["received"].get<uint64_t>() + 2, sent);
  EXPECT_EQ(report["s"]["out_of_order"], 0);
  EXPECT_EQ(stage_report(report, "s")["dropped_inputs"], 0);
  if (testutil::kFullSpeed) {
    EXPECT_GT(report["paths"][0]["count"].get<uint64_t>(), 400u);
  }
}

TEST(Realtime, AThrowingStageStopsTheGraph) {
  alight::RunResult r;
  auto report = testutil::run(graph(R"(
    <stage name="w" type="testkit.workload" rate_hz="50"><param name="throw_at" value="5"/></stage>)"),
                              {.clock = alight::ClockKind::kRealtime, .duration_s = 5.0}, &r);
  EXPECT_EQ(r.exit_code, alight::kExitStageFailed);
  EXPECT_EQ(stage_report(report, "w")["faults"], 1);
  EXPECT_LT(report["duration_s"].get<double>(), 1.0) << "stopped promptly";
}

TEST(Realtime, ADisabledStageStopsRunningAndTheGraphFliesOn) {
  alight::RunResult r;
  auto report = testutil::run(graph(R"(
    <stage name="w" type="testkit.workload" rate_hz="50" on_error="disable"><param name="error_at" value="4"/></stage>
    <stage name="c" type="testkit.counter" rate_hz="50"/>)"),
                              {.clock = alight::ClockKind::kRealtime, .duration_s = 0.5}, &r);
  EXPECT_EQ(r.exit_code, alight::kExitOk);
  EXPECT_EQ(stage_report(report, "w")["runs"], 5);
  EXPECT_EQ(stage_report(report, "w")["state"], "disabled");
  if (testutil::kFullSpeed) {
    EXPECT_GE(stage_report(report, "c")["runs"].get<int>(), 20);
  }
}

}  // namespace
