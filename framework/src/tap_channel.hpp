#pragma once
// The hand-off of a tapped or recorded port's messages from the stage that sends them
// to the publishing (or recording) thread: a bounded single-producer single-consumer ring of
// envelope references, allocated before the run. On the stage's thread, offer() costs a decimation
// check, one reference count and one ring slot: no allocation, no lock, no system call. A full ring
// drops the message and counts it (in sim runs, where no deadline is real, it waits for room
// instead, so that a recording is complete).

#include "engine.hpp"

#include <time.h>

#include <atomic>
#include <memory>
#include <thread>

namespace alight::detail {

class TapChannel {
 public:
  /// `capacity` is rounded up to a power of two; `period_ns` > 0 decimates to one
  /// message a period (by their stamps).
  TapChannel(size_t capacity, int64_t period_ns, bool wait_when_full)
      : period_ns_(period_ns), wait_(wait_when_full) {
    size_t cap = 2;
    while (cap < capacity) cap *= 2;
    mask_ = cap - 1;
    slots_.reset(new Slot[cap]);
  }
  ~TapChannel() {
    while (EnvelopeBase* e = take()) e->release();
  }
  TapChannel(const TapChannel&) = delete;
  TapChannel& operator=(const TapChannel&) = delete;

  /// Stage thread: hands `e` (its header complete), sent at clock time `sent_ns`, to
  /// the publisher, keeping a reference.
  void offer(EnvelopeBase* e, int64_t sent_ns) {
    if (period_ns_ > 0) {
      const int64_t t = e->header->stamp.ns;
      // A little tolerance, so that stamps a hair early (realtime release jitter)
      // do not halve the rate.
      if (next_due_ns_ != INT64_MIN && t < next_due_ns_ - period_ns_ / 16) {
        bump(decimated);
        return;
      }
      next_due_ns_ = (next_due_ns_ == INT64_MIN || t - next_due_ns_ > period_ns_) ? t + period_ns_
                                                                                  : next_due_ns_ + period_ns_;
    }
    uint64_t w = write_.load(std::memory_order_relaxed);
    while (w - read_.load(std::memory_order_acquire) > mask_) {
      if (!wait_ || closed_.load(std::memory_order_acquire)) {
        bump(dropped);
        return;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
    e->retain();
    slots_[w & mask_] = Slot{e, sent_ns};
    write_.store(w + 1, std::memory_order_release);
    bump(queued);
  }

  /// Publishing thread: the oldest message (its reference passes to the caller), or
  /// nullptr; `sent_ns`, when given, receives the time it was sent.
  EnvelopeBase* take(int64_t* sent_ns = nullptr) {
    uint64_t r = read_.load(std::memory_order_relaxed);
    if (r == write_.load(std::memory_order_acquire)) return nullptr;
    const Slot slot = slots_[r & mask_];
    read_.store(r + 1, std::memory_order_release);
    if (sent_ns) *sent_ns = slot.sent_ns;
    return slot.envelope;
  }

  /// No more waiting for room (the publisher is going away).
  void close() { closed_.store(true, std::memory_order_release); }

  TapChannel* next = nullptr;  // the next tap of the same port
  std::atomic<uint64_t> queued{0}, decimated{0}, dropped{0};  // written by the stage only

 private:
  const int64_t period_ns_;
  const bool wait_;
  int64_t next_due_ns_ = INT64_MIN;  // stage's
  size_t mask_ = 0;
  struct Slot {
    EnvelopeBase* envelope = nullptr;
    int64_t sent_ns = 0;
  };
  std::unique_ptr<Slot[]> slots_;
  std::atomic<bool> closed_{false};
  alignas(64) std::atomic<uint64_t> write_{0};
  alignas(64) std::atomic<uint64_t> read_{0};
};

/// CLOCK_REALTIME minus CLOCK_MONOTONIC [ns]: added to a realtime run's stamps, the wall clock.
inline int64_t realtime_minus_monotonic() {
  timespec rt, mono;
  clock_gettime(CLOCK_MONOTONIC, &mono);
  clock_gettime(CLOCK_REALTIME, &rt);
  return (static_cast<int64_t>(rt.tv_sec) - mono.tv_sec) * 1'000'000'000 +
         (rt.tv_nsec - mono.tv_nsec);
}

/// Links `c` into a port's chain of channels (before the stages run).
inline void attach_channel(TapChannel*& head, TapChannel* c) {
  c->next = head;
  head = c;
}

/// Unlinks `c` from a port's chain (after the stages stopped), leaving the others.
inline void detach_channel(TapChannel*& head, TapChannel* c) {
  for (TapChannel** p = &head; *p; p = &(*p)->next)
    if (*p == c) {
      *p = c->next;
      return;
    }
}

}  // namespace alight::detail
