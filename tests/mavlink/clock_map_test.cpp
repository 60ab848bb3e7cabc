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
    if (i >= 8) {
      EXPECT_EQ(mapped, taken + 200'000) << i;  // the least delay seen, 0.2 ms
    }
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

TEST(ClockMap, ARebootFasterThanTheJumpStartsAnew) {
  // The sender's clock steps back by 0.7 s (a simulator restarted): less than
  // the 1 s jump, more than any reordering.
  ClockMap clock;
  for (int i = 0; i < 100; ++i) clock.map(750 * kMs + i * 10 * kMs, 5000 * kMs + i * 10 * kMs);
  EXPECT_EQ(clock.map(1040 * kMs, 6000 * kMs), 6000 * kMs);
}

TEST(ClockMap, TheSendersClockMayBeAheadOrBehindOursByAnyAmount) {
  // No epoch is assumed. Each case: our clock and the sender's at the first
  // message: an autopilot up for eleven days beside a computer up for a
  // minute; one booted 40 ms ago beside one up for a year; the same times.
  struct Clocks {
    int64_t ours, theirs;
  };
  for (const Clocks c : {Clocks{60'000 * kMs, 1'000'000'000 * kMs},
                         Clocks{int64_t{365} * 86'400'000 * kMs, 40 * kMs},
                         Clocks{60'000 * kMs, 60'000 * kMs}}) {
    ClockMap clock;
    for (int i = 0; i < 100; ++i) {
      const int64_t since = i * 10 * kMs;
      const int64_t delay = i == 3 ? 100'000 : 2 * kMs;
      const int64_t mapped = clock.map(c.theirs + since, c.ours + since + delay);
      if (i >= 3) {
        EXPECT_EQ(mapped, c.ours + since + 100'000) << c.theirs << " " << i;
      }
    }
  }
}

TEST(ClockMap, TimeBootMsWrapsWithoutLosingTheOffset) {
  // time_boot_ms wraps after 2^32 ms (49.7 days): the counter goes from
  // 2^32 − 5 ms to 5 ms as 10 ms pass. The offset learnt before holds after.
  ClockMap clock(10.0, 1.0, kBootMsWrapNs);
  const int64_t wrap_ms = int64_t{1} << 32;
  for (int i = 0; i < 200; ++i) {
    const int64_t taken = 1000 * kMs + i * 10 * kMs;
    const int64_t boot_ms = (wrap_ms - 995 + i * 10) % wrap_ms;  // wraps at i = 100
    const int64_t delay = i == 50 ? 100'000 : 3 * kMs;
    const int64_t mapped = clock.map(boot_ms * kMs, taken + delay);
    if (i >= 50) {
      EXPECT_EQ(mapped, taken + 100'000) << i;
    }
  }
}

TEST(ClockMap, AReorderedMessageNearTheWrapIsNotAWrap) {
  ClockMap clock(10.0, 1.0, kBootMsWrapNs);
  const int64_t wrap_ms = int64_t{1} << 32;
  EXPECT_EQ(clock.map((wrap_ms - 20) * kMs, 100 * kMs), 100 * kMs);
  // A message taken 5 ms earlier arrives after it: a step back, not a wrap.
  EXPECT_EQ(clock.map((wrap_ms - 25) * kMs, 101 * kMs), 95 * kMs);
  // Then the counter wraps, as 30 ms pass.
  EXPECT_EQ(clock.map(10 * kMs, 130 * kMs), 130 * kMs);
}

TEST(ClockMap, ARebootJustBeforeTheWrapStartsAnew) {
  ClockMap clock(10.0, 1.0, kBootMsWrapNs);
  const int64_t wrap_ms = int64_t{1} << 32;
  for (int i = 0; i < 10; ++i) clock.map((wrap_ms - 60'000 + i * 10) * kMs, (500 + i * 10) * kMs);
  // 30 s of silence (a reboot) and the counter at 2 s: not the 62 s forward a
  // wrap would be. The first message after it is placed at its arrival.
  EXPECT_EQ(clock.map(2000 * kMs, 30'600 * kMs), 30'600 * kMs);
  EXPECT_EQ(clock.map(2010 * kMs, 30'609 * kMs), 30'609 * kMs);
}

}  // namespace
}  // namespace mavlink
