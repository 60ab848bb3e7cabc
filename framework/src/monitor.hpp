#pragma once
// The timing monitor's storage. Everything here is written on the hot path by a
// single writer (the stage that owns it, which never runs on two threads at
// once) into memory allocated before the first run: relaxed atomic loads and
// stores, no read-modify-write, no lock, no allocation. Readers (the log thread,
// the report at exit, live statistics) read with relaxed loads.

#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <type_traits>

namespace alight::detail {

inline void bump(std::atomic<uint64_t>& a, uint64_t by = 1) {
  a.store(a.load(std::memory_order_relaxed) + by, std::memory_order_relaxed);
}

/// A log-linear histogram of nanosecond values: exact below 64 ns, then 32
/// buckets per power of two (relative bucket width ≤ 3.2 %), up to 2^40 ns.
class Histogram {
 public:
  static constexpr int kSubBits = 6;
  static constexpr int64_t kExact = int64_t{1} << kSubBits;  // 64
  static constexpr int kHalf = 1 << (kSubBits - 1);         // 32 buckets per octave
  static constexpr int kMaxExponent = 35;                    // v >> 35 < 64 covers 2^41 ns
  static constexpr int kBuckets = kExact + kMaxExponent * kHalf;

  void record(int64_t ns) {
    if (ns < 0) ns = 0;
    bump(counts_[index(ns)]);
    bump(count_);
    bump(sum_, static_cast<uint64_t>(ns));
    if (static_cast<uint64_t>(ns) > max_.load(std::memory_order_relaxed))
      max_.store(static_cast<uint64_t>(ns), std::memory_order_relaxed);
    if (static_cast<uint64_t>(ns) < min_.load(std::memory_order_relaxed))
      min_.store(static_cast<uint64_t>(ns), std::memory_order_relaxed);
  }

  uint64_t count() const { return count_.load(std::memory_order_relaxed); }
  int64_t max() const { return count() ? static_cast<int64_t>(max_.load(std::memory_order_relaxed)) : 0; }
  int64_t min() const { return count() ? static_cast<int64_t>(min_.load(std::memory_order_relaxed)) : 0; }
  double mean() const {
    uint64_t n = count();
    return n ? static_cast<double>(sum_.load(std::memory_order_relaxed)) / static_cast<double>(n) : 0.0;
  }
  /// The q-quantile (0 < q ≤ 1), as the midpoint of its bucket clamped to [min, max].
  int64_t quantile(double q) const;

  static int index(int64_t v) {
    if (v < kExact) return static_cast<int>(v);
    int msb = 63 - __builtin_clzll(static_cast<uint64_t>(v));
    int e = msb - (kSubBits - 1);  // v >> e is in [32, 64)
    if (e > kMaxExponent) return kBuckets - 1;
    return kExact + (e - 1) * kHalf + static_cast<int>((v >> e) - kHalf);
  }
  /// [lower, upper) of bucket i.
  static std::pair<int64_t, int64_t> bounds(int i) {
    if (i < kExact) return {i, i + 1};
    int e = (i - kExact) / kHalf + 1;
    int64_t m = (i - kExact) % kHalf + kHalf;
    return {m << e, (m + 1) << e};
  }

 private:
  std::array<std::atomic<uint64_t>, kBuckets> counts_{};
  std::atomic<uint64_t> count_{0}, sum_{0}, max_{0}, min_{UINT64_MAX};
};

/// Per-stage counters.
struct StageStats {
  std::atomic<uint64_t> runs{0};
  std::atomic<uint64_t> deadline_misses{0};
  std::atomic<uint64_t> overruns{0};  // periodic releases skipped because a run was late
  std::atomic<uint64_t> errors{0};
  std::atomic<uint64_t> faults{0};
  std::atomic<uint64_t> events_lost{0};
  Histogram exec;    // wall-clock run time of process()
  Histogram jitter;  // start − release
};

struct PathStats {
  std::atomic<uint64_t> budget_misses{0};
  Histogram latency;
};

enum class EventKind : uint8_t { kDeadlineMiss, kOverrun, kDrop, kError, kFault, kBudgetMiss, kDisabled };

const char* event_kind_name(EventKind k);

/// One deadline-log record. Times are clock nanoseconds.
struct Event {
  EventKind kind{};
  int32_t stage = -1;  // the stage it concerns
  int32_t aux = -1;    // path index (budget miss) or input index (drop)
  uint64_t run = 0;
  int64_t release_ns = 0, start_ns = 0, end_ns = 0;
  int64_t value = 0;  // late by / skipped releases / seq / latency
  int64_t limit = 0;  // deadline / budget
  char text[112] = {};
  void set_text(const std::string& s) {
    size_t n = std::min(s.size(), sizeof text - 1);
    std::memcpy(text, s.data(), n);
    text[n] = '\0';
  }
};

/// Single-producer single-consumer ring of events. The producer is the stage's
/// run; the consumer is whoever writes the log. A full ring counts the event as
/// lost and says so in the log.
class EventRing {
 public:
  static constexpr size_t kCapacity = 1024;
  bool push(const Event& e) {
    uint64_t w = write_.load(std::memory_order_relaxed);
    if (w - read_.load(std::memory_order_acquire) >= kCapacity) return false;
    std::memcpy(slots_[w % kCapacity].bytes, &e, sizeof e);
    write_.store(w + 1, std::memory_order_release);
    return true;
  }
  bool pop(Event& out) {
    uint64_t r = read_.load(std::memory_order_relaxed);
    if (r == write_.load(std::memory_order_acquire)) return false;
    std::memcpy(&out, slots_[r % kCapacity].bytes, sizeof out);
    read_.store(r + 1, std::memory_order_release);
    return true;
  }
  size_t size() const {
    return write_.load(std::memory_order_acquire) - read_.load(std::memory_order_acquire);
  }

 private:
  // Uninitialised: each slot is written before it is read, and the pages of a
  // ring that stays empty (most are) are never touched.
  struct Slot {
    alignas(Event) unsigned char bytes[sizeof(Event)];
  };
  static_assert(std::is_trivially_copyable_v<Event>);
  std::unique_ptr<Slot[]> slots_{new Slot[kCapacity]};
  alignas(64) std::atomic<uint64_t> write_{0};
  alignas(64) std::atomic<uint64_t> read_{0};
};

}  // namespace alight::detail
