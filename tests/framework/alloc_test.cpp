// Steady state allocates nothing: a run three times as long makes exactly as
// many heap allocations (sim), or at most a few more while message pools find
// their size (realtime), so none of them happens per message or per run.

#include "test_util.hpp"

#include <gtest/gtest.h>

#include <sys/prctl.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <new>

namespace {
std::atomic<bool> g_counting{false};
std::atomic<bool> g_workers_only{false};
std::atomic<uint64_t> g_allocations{0};

// Realtime runs count only on the scheduler's worker threads (named "al:..."):
// the log writer and the report allocate, off the hot path, by design.
void count_allocation() {
  if (!g_counting.load(std::memory_order_relaxed)) return;
  if (g_workers_only.load(std::memory_order_relaxed)) {
    char name[16] = {};
    prctl(PR_GET_NAME, name, 0, 0, 0);
    if (std::strncmp(name, "al:", 3) != 0) return;
  }
  g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

// Every replaceable form, so that no allocation bypasses the count and every
// delete matches its new (AddressSanitizer checks that).
static void* counted_alloc(std::size_t n, std::size_t align) {
  count_allocation();
  if (n == 0) n = 1;
  if (align <= alignof(std::max_align_t)) return std::malloc(n);
  return std::aligned_alloc(align, (n + align - 1) / align * align);
}
void* operator new(std::size_t n) {
  if (void* p = counted_alloc(n, 0)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  if (void* p = counted_alloc(n, static_cast<size_t>(a))) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted_alloc(n, 0); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted_alloc(n, 0); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_alloc(n, static_cast<size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted_alloc(n, static_cast<size_t>(a));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

namespace {

const char* kPipeline = R"(<graph>
  <thread name="a"/>
  <thread name="b"/>
  <stage name="c" type="testkit.counter" rate_hz="1000" thread="a" deadline_ms="1"/>
  <stage name="r1" type="testkit.relay" trigger="in" thread="b" deadline_ms="1"/>
  <stage name="r2" type="testkit.relay" trigger="in" thread="a"/>
  <stage name="s" type="testkit.sink" trigger="in" thread="b"/>
  <connect from="c.out" to="r1.in" queue="16"/>
  <connect from="r1.out" to="r2.in"/>
  <connect from="r2.out" to="s.in" queue="16"/>
  <path name="p" from="c" to="s" budget_ms="1000"/>
</graph>)";

uint64_t allocations_during_run(alight::ClockKind clock, double seconds) {
  std::vector<alight::Problem> problems;
  auto g = testutil::load(kPipeline, problems);
  EXPECT_TRUE(g);
  if (!g) return 0;
  g_allocations.store(0);
  g_workers_only.store(clock == alight::ClockKind::kRealtime);
  g_counting.store(true);
  auto r = g->run({.clock = clock, .duration_s = seconds, .print_summary = false, .handle_signals = false});
  g_counting.store(false);
  EXPECT_EQ(r.exit_code, 0);
  auto report = nlohmann::json::parse(r.report_json);
  if (testutil::kFullSpeed) {
    EXPECT_GT(report["s"]["received"].get<uint64_t>(), static_cast<uint64_t>(seconds * 500));
  }
  return g_allocations.load();
}

TEST(Allocation, SimSteadyStateAllocatesNothing) {
  uint64_t short_run = allocations_during_run(alight::ClockKind::kSim, 2.0);
  uint64_t long_run = allocations_during_run(alight::ClockKind::kSim, 6.0);  // 4000 more messages per stage
  EXPECT_GT(short_run, 0u) << "the counter works";
  EXPECT_EQ(long_run, short_run);
}

TEST(Allocation, RealtimeSteadyStateAllocatesNothing) {
  uint64_t short_run = allocations_during_run(alight::ClockKind::kRealtime, 0.5);
  uint64_t long_run = allocations_during_run(alight::ClockKind::kRealtime, 1.5);  // 1000 more per stage
  EXPECT_LE(long_run, short_run + 8) << "only pool growth while the queues find their depth";
  EXPECT_LE(long_run, 32u) << "worker threads allocate only while pools grow";
}

}  // namespace
