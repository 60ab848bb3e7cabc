#pragma once
// The two clocks' schedulers.

#include "engine.hpp"
#include "executor.hpp"
#include "monitor_output.hpp"

#include <atomic>
#include <optional>

namespace alight::detail {

/// Set by SIGINT/SIGTERM while a run handles signals.
extern std::atomic<bool> g_signal_stop;

/// Virtual time, discrete events, as fast as the machine allows, on the calling
/// thread. Events at the same instant run in a fixed order: by phase (a message
/// that crossed a delayed connection comes one phase later), then by the stage's
/// topological rank, then by when they were scheduled. So the same graph and
/// seed give the same messages, bit for bit, whatever the thread layout.
class SimScheduler final : public Scheduler {
 public:
  explicit SimScheduler(Engine& engine);
  ~SimScheduler() override;

  /// Also read by the DdsTaps thread (its timing messages), hence the atomic copy.
  Time now() const override { return Time{now_ns_.load(std::memory_order_relaxed)}; }
  ClockKind kind() const override { return ClockKind::kSim; }
  void deliver(OutputPortImpl& out, EnvelopeBase* e) override;

  void run(std::optional<Duration> duration, LogWriter& log);

 private:
  enum class Kind : uint8_t { kRelease, kTrigger, kComplete, kDeliver, kReplay };
  struct Event {
    int64_t t;
    uint32_t phase;
    int32_t rank;
    uint64_t seq;
    Kind kind;
    StageRuntime* stage;
    int64_t release;  // for kRelease: the release time (later than t only for a late run)
    OutputPortImpl* out = nullptr;   // for kDeliver: a message sent `sim_latency` earlier
    EnvelopeBase* envelope = nullptr;
  };
  struct StageState {
    int64_t k = 0;  // index of the current or next periodic release
    bool busy = false;
    bool trigger_queued = false;
    bool trigger_waiting = false;
    Time release, start;
    std::vector<std::pair<OutputPortImpl*, EnvelopeBase*>> deferred;  // sends of a run with sim_exec
  };

  void push(Kind kind, int64_t t, uint32_t phase, StageRuntime& s, int64_t release = 0,
            OutputPortImpl* out = nullptr, EnvelopeBase* envelope = nullptr);
  /// Delivers now, or schedules the delivery after the sender's sim_latency.
  void deliver_after_latency(OutputPortImpl& out, EnvelopeBase* e);
  void start_run(StageRuntime& s, Time release);
  void finish_run(StageRuntime& s);
  void deliver_now(OutputPortImpl& out, EnvelopeBase* e);
  /// Schedules the replay's next message, if there is one.
  void next_replay();

  Engine& engine_;
  Executor executor_;
  std::vector<StageState> state_;
  std::vector<Event> heap_;
  Time now_;                          // the scheduler's thread's
  std::atomic<int64_t> now_ns_{0};    // now_, for now() on any thread
  void set_now(Time t) {
    now_ = t;
    now_ns_.store(t.ns, std::memory_order_relaxed);
  }
  uint32_t phase_ = 0;
  uint64_t seq_ = 0;
  StageRuntime* running_ = nullptr;
};

/// CLOCK_MONOTONIC, one worker thread per <thread> of the graph, periodic
/// release with absolute sleeps, triggered stages woken through a futex.
class RealtimeScheduler final : public Scheduler {
 public:
  RealtimeScheduler(Engine& engine, bool priorities);
  ~RealtimeScheduler() override;

  Time now() const override;
  ClockKind kind() const override { return ClockKind::kRealtime; }
  void deliver(OutputPortImpl& out, EnvelopeBase* e) override;

  /// Starts the workers; the first releases are at start_time().
  void start();
  /// Waits until `duration` has passed or a stop was requested, then stops and
  /// joins the workers.
  void wait_and_stop(std::optional<Duration> duration);

 private:
  struct Worker;
  void worker_main(Worker& w);
  void wake(Worker& w);

  Engine& engine_;
  Executor executor_;
  bool priorities_;
  std::vector<std::unique_ptr<Worker>> workers_;
  std::atomic<bool> stop_{false};
};

Time monotonic_now();

}  // namespace alight::detail
