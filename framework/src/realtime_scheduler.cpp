#include "schedulers.hpp"

#include <linux/futex.h>
#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <thread>

namespace alight::detail {

Time monotonic_now() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return Time{static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec};
}

namespace {

// Sleeps while *word == expected, until woken or the absolute CLOCK_MONOTONIC
// time `until` (FUTEX_WAIT_BITSET takes an absolute timeout, so a late wake-up
// never accumulates into drift).
void futex_wait_until(std::atomic<uint32_t>* word, uint32_t expected, int64_t until_ns) {
  timespec ts{static_cast<time_t>(until_ns / 1'000'000'000), static_cast<long>(until_ns % 1'000'000'000)};
  syscall(SYS_futex, reinterpret_cast<uint32_t*>(word), FUTEX_WAIT_BITSET | FUTEX_PRIVATE_FLAG, expected, &ts,
          nullptr, FUTEX_BITSET_MATCH_ANY);
}

void futex_wake_all(std::atomic<uint32_t>* word) {
  syscall(SYS_futex, reinterpret_cast<uint32_t*>(word), FUTEX_WAKE | FUTEX_PRIVATE_FLAG, INT32_MAX, nullptr, nullptr, 0);
}

/// Bounded multi-producer queue of stages made ready by a message (Vyukov's
/// bounded queue). Each stage is in it at most once (its trigger_pending flag
/// guards the push), so a capacity of one slot per triggered stage never fills.
class ReadyQueue {
 public:
  explicit ReadyQueue(size_t min_capacity) {
    size_t cap = 2;
    while (cap < min_capacity) cap *= 2;
    mask_ = cap - 1;
    cells_.reset(new Cell[cap]);
    for (size_t i = 0; i < cap; ++i) cells_[i].seq.store(i, std::memory_order_relaxed);
  }
  void push(StageRuntime* s) {
    size_t pos = tail_.load(std::memory_order_relaxed);
    for (;;) {
      Cell& c = cells_[pos & mask_];
      size_t seq = c.seq.load(std::memory_order_acquire);
      intptr_t diff = static_cast<intptr_t>(seq) - static_cast<intptr_t>(pos);
      if (diff == 0) {
        if (tail_.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) {
          c.stage = s;
          c.seq.store(pos + 1, std::memory_order_release);
          return;
        }
      } else if (diff < 0) {
        std::fprintf(stderr, "alight: internal error: ready queue full\n");
        std::abort();
      } else {
        pos = tail_.load(std::memory_order_relaxed);
      }
    }
  }
  StageRuntime* pop() {  // single consumer: the worker
    Cell& c = cells_[head_ & mask_];
    size_t seq = c.seq.load(std::memory_order_acquire);
    if (static_cast<intptr_t>(seq) - static_cast<intptr_t>(head_ + 1) < 0) return nullptr;
    StageRuntime* s = c.stage;
    c.seq.store(head_ + mask_ + 1, std::memory_order_release);
    ++head_;
    return s;
  }

 private:
  struct Cell {
    std::atomic<size_t> seq;
    StageRuntime* stage = nullptr;
  };
  std::unique_ptr<Cell[]> cells_;
  size_t mask_ = 0;
  alignas(64) std::atomic<size_t> tail_{0};
  alignas(64) size_t head_ = 0;
};

}  // namespace

struct RealtimeScheduler::Worker {
  explicit Worker(size_t triggered) : ready(triggered + 1) {}
  int index = 0;
  ThreadConfig config;
  std::vector<StageRuntime*> periodic;
  std::vector<int64_t> next_k;
  std::vector<StageRuntime*> local_ready;
  ReadyQueue ready;
  std::atomic<uint32_t> wake_word{0};
  std::atomic<bool> sleeping{false};
  std::thread thread;
};

RealtimeScheduler::RealtimeScheduler(Engine& engine, bool priorities)
    : engine_(engine), executor_(engine), priorities_(priorities) {
  for (size_t t = 0; t < engine.threads.size(); ++t) {
    size_t triggered = 0;
    bool used = false;
    for (auto& s : engine.stages) {
      if (s->thread != static_cast<int>(t)) continue;
      used = true;
      if (s->trigger) ++triggered;
    }
    auto w = std::make_unique<Worker>(triggered);
    w->index = static_cast<int>(t);
    w->config = engine.threads[t];
    for (auto& s : engine.stages)
      if (s->thread == static_cast<int>(t) && !s->trigger) w->periodic.push_back(s.get());
    w->next_k.assign(w->periodic.size(), 0);
    w->local_ready.reserve(triggered + 1);
    if (!used) w->config.name.clear();  // no thread for an unused declaration
    workers_.push_back(std::move(w));
  }
}

RealtimeScheduler::~RealtimeScheduler() {
  stop_.store(true);
  for (auto& w : workers_) {
    wake(*w);
    if (w->thread.joinable()) w->thread.join();
  }
}

Time RealtimeScheduler::now() const { return monotonic_now(); }

void RealtimeScheduler::wake(Worker& w) {
  w.wake_word.fetch_add(1, std::memory_order_seq_cst);
  if (w.sleeping.load(std::memory_order_seq_cst)) futex_wake_all(&w.wake_word);
}

void RealtimeScheduler::deliver(OutputPortImpl& out, EnvelopeBase* e) {
  Time now = monotonic_now();
  engine_.push_to_connections(out, e, now, [this, now](StageRuntime& reader, const Connection&) {
    if (reader.trigger_pending.exchange(true, std::memory_order_acq_rel)) return;  // already queued
    reader.trigger_release_ns.store(now.ns, std::memory_order_relaxed);
    Worker& w = *workers_[reader.thread];
    w.ready.push(&reader);
    wake(w);
  });
}

void RealtimeScheduler::start() {
  engine_.start_time = monotonic_now() + Duration{20'000'000};  // let every worker get ready
  for (auto& w : workers_)
    if (!w->config.name.empty()) w->thread = std::thread([this, &w = *w] { worker_main(w); });
}

void RealtimeScheduler::wait_and_stop(std::optional<Duration> duration) {
  const int64_t end = duration ? (engine_.start_time + *duration).ns : INT64_MAX;
  while (!engine_.control.stop_requested() && !g_signal_stop.load()) {
    int64_t now = monotonic_now().ns;
    if (now >= end) break;
    timespec ts;
    int64_t until = std::min(end, now + 10'000'000);
    ts.tv_sec = until / 1'000'000'000;
    ts.tv_nsec = until % 1'000'000'000;
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
  }
  stop_.store(true, std::memory_order_seq_cst);
  for (auto& w : workers_) {
    wake(*w);
    if (w->thread.joinable()) w->thread.join();
  }
}

void RealtimeScheduler::worker_main(Worker& w) {
  std::string tname = ("al:" + w.config.name).substr(0, 15);
  pthread_setname_np(pthread_self(), tname.c_str());
  prctl(PR_SET_TIMERSLACK, 1UL, 0, 0, 0);  // default 50 µs slack would dominate release jitter
  if (w.config.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(w.config.cpu, &set);
    if (int err = pthread_setaffinity_np(pthread_self(), sizeof set, &set))
      std::fprintf(stderr, "alight: warning: thread '%s': cannot pin to CPU %d (%s); it runs on any CPU\n",
                   w.config.name.c_str(), w.config.cpu, std::strerror(err));
  }
  if (w.config.priority > 0 && priorities_) {
    sched_param sp{};
    sp.sched_priority = w.config.priority;
    if (int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp))
      std::fprintf(stderr,
                   "alight: warning: thread '%s': cannot use SCHED_FIFO priority %d (%s); it runs with normal "
                   "priority (needs CAP_SYS_NICE or an rtprio limit)\n",
                   w.config.name.c_str(), w.config.priority, std::strerror(err));
  }

  const int64_t t0 = engine_.start_time.ns;
  while (!stop_.load(std::memory_order_acquire)) {
    while (StageRuntime* s = w.ready.pop()) w.local_ready.push_back(s);
    int64_t now = monotonic_now().ns;
    if (const ArmedFault* f = engine_.freeze; f && f->freezes(w.index, now - t0)) {
      // This thread is frozen (an injected fault): it sleeps through it.
      const int64_t thaw = t0 + f->end_ns;
      timespec ts{static_cast<time_t>(thaw / 1'000'000'000), static_cast<long>(thaw % 1'000'000'000)};
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
      continue;
    }

    // Earliest release first, among triggered stages that are ready and
    // periodic stages that are due.
    int64_t best_release = INT64_MAX;
    int best_ready = -1, best_periodic = -1;
    for (size_t i = 0; i < w.local_ready.size(); ++i) {
      int64_t r = w.local_ready[i]->trigger_release_ns.load(std::memory_order_relaxed);
      if (r < best_release) best_release = r, best_ready = static_cast<int>(i);
    }
    int64_t next_wake = INT64_MAX;
    for (size_t i = 0; i < w.periodic.size(); ++i) {
      StageRuntime& s = *w.periodic[i];
      if (!s.enabled.load(std::memory_order_relaxed)) continue;
      int64_t r = t0 + s.offset.count() + w.next_k[i] * s.period.count();
      if (r <= now && r < best_release) best_release = r, best_periodic = static_cast<int>(i), best_ready = -1;
      if (r > now) next_wake = std::min(next_wake, r);
    }

    if (best_periodic >= 0) {
      StageRuntime& s = *w.periodic[best_periodic];
      Time release{best_release}, start{now};
      executor_.run(s, release, start);
      Time end = monotonic_now();
      executor_.complete(s, release, start, end);
      const int64_t base = t0 + s.offset.count(), period = s.period.count();
      int64_t k = w.next_k[best_periodic] + 1;
      if (end.ns > base + k * period) {
        int64_t latest = (end.ns - base) / period;
        executor_.overrun(s, release, end, static_cast<uint64_t>(latest - k));
        k = latest;  // run the latest release now, late; the ones before it are lost
      }
      w.next_k[best_periodic] = k;
      continue;
    }
    if (best_ready >= 0) {
      StageRuntime& s = *w.local_ready[best_ready];
      w.local_ready.erase(w.local_ready.begin() + best_ready);
      // Cleared before the run: a message that arrives during it queues the stage again.
      s.trigger_pending.store(false, std::memory_order_seq_cst);
      if (!s.enabled.load(std::memory_order_relaxed) || s.trigger->pending_impl() == 0) continue;
      Time release{best_release}, start{now};
      executor_.run(s, release, start);
      Time end = monotonic_now();
      executor_.complete(s, release, start, end);
      continue;
    }

    // Optionally poll a little before sleeping: a message that follows soon is
    // then taken without a futex wake-up (which costs tens of µs on a VM).
    if (w.config.spin_us > 0) {
      const int64_t until = std::min<int64_t>(next_wake, now + int64_t{w.config.spin_us} * 1000);
      StageRuntime* got = nullptr;
      while (!got && !stop_.load(std::memory_order_relaxed) && monotonic_now().ns < until) {
        for (int i = 0; i < 32 && !(got = w.ready.pop()); ++i) __builtin_ia32_pause();
      }
      if (got) {
        w.local_ready.push_back(got);
        continue;
      }
      if (monotonic_now().ns >= next_wake) continue;
    }

    // Nothing to do: sleep until the next release or a message. A stop is
    // noticed within 100 ms at the latest.
    uint32_t seen = w.wake_word.load(std::memory_order_seq_cst);
    w.sleeping.store(true, std::memory_order_seq_cst);
    if (!stop_.load(std::memory_order_seq_cst)) {
      // Re-check for work published before we said we sleep.
      StageRuntime* s = w.ready.pop();
      if (s) {
        w.local_ready.push_back(s);
      } else {
        futex_wait_until(&w.wake_word, seen, std::min(next_wake, now + 100'000'000));
      }
    }
    w.sleeping.store(false, std::memory_order_relaxed);
  }
}

}  // namespace alight::detail
