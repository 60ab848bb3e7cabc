// ClockMap: a sender's stamps on our clock, from the least delayed message.

#include <mavlink/clock_map.hpp>

#include <gtest/gtest.h>

#include <random>

namespace mavlink {
namespace {

constexpr int64_t kMs = 1'000'000;

TEST(ClockMap, TheLeastDelayedMessageSetsTheOffset) {
  // The sender's clock is ours minus 5 s; messages every 5 ms, delayed
  // 0.2–20 ms, one in fifty by only 0.2 ms.
  ClockMap clock;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int64_t> delay(200'000, 20 * kMs);
  for (int i = 0; i < 2000; ++i) {
    const int64_t taken = 10'000 * kMs + i * 5 * kMs;  // ours
    const int64_t d = i % 50 == 7 ? 200'000 : delay(rng);
    const int64_t mapped = clock.map(taken - 5000 * kMs, taken + d);
    EXPECT_LE(mapped, taken + d);  // never after its arrival
    if (i >= 8) EXPECT_EQ(mapped, taken + 200'000) << i;  // the least delay seen, 0.2 ms
  }
}

TEST(ClockMap, FollowsDriftWithinItsWindow) {
  // The sender's clock runs 100 ppm slow: the offset grows 1 ms in 10 s; a
  // 2 s window follows it to within its growth over 2 s, 0.2 ms.
  ClockMap clock(2.0);
  for (int i = 0; i < 3000; ++i) {
    const int64_t taken = i * 10 * kMs;
    const int64_t remote = taken - taken / 10'000;  // −100 ppm
    const int64_t mapped = clock.map(remote, taken);
    // Early by the offset's growth since the window's oldest message.
    EXPECT_GE(taken - mapped, 0);
    EXPECT_LE(taken - mapped, 200'000 + 1000) << i;
  }
}

TEST(ClockMap, StartsAnewWhenTheSendersClockGoesBack) {
  ClockMap clock;
  for (int i = 0; i < 100; ++i) clock.map(500'000 * kMs + i * 10 * kMs, 1000 * kMs + i * 10 * kMs);
  // The sender reboots: its clock from 0 again. Its first message is placed
  // at its arrival, not 500 s in the past.
  EXPECT_EQ(clock.map(20 * kMs, 2000 * kMs), 2000 * kMs);
  EXPECT_EQ(clock.map(30 * kMs, 2012 * kMs), 2010 * kMs);  // a later one, less delayed
}

}  // namespace
}  // namespace mavlink
