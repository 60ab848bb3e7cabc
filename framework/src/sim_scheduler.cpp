#include "schedulers.hpp"

#include <algorithm>
#include <tuple>

namespace alight::detail {

std::atomic<bool> g_signal_stop{false};

namespace {
struct Later {
  template <class E>
  bool operator()(const E& a, const E& b) const {
    return std::tie(a.t, a.phase, a.rank, a.seq) > std::tie(b.t, b.phase, b.rank, b.seq);
  }
};
}  // namespace

SimScheduler::SimScheduler(Engine& engine) : engine_(engine), executor_(engine), state_(engine.stages.size()) {
  // At most one release, one trigger and one completion per stage are pending,
  // plus messages in flight through a sim_latency.
  heap_.reserve(engine.stages.size() * 3 + 256);
  for (StageState& st : state_) st.deferred.reserve(16);
}

SimScheduler::~SimScheduler() {
  for (StageState& st : state_)
    for (auto& [out, e] : st.deferred) e->release();
  for (Event& ev : heap_)
    if (ev.envelope) ev.envelope->release();
}

void SimScheduler::push(Kind kind, int64_t t, uint32_t phase, StageRuntime& s, int64_t release, OutputPortImpl* out,
                        EnvelopeBase* envelope) {
  heap_.push_back(Event{t, phase, s.rank, seq_++, kind, &s, release, out, envelope});
  std::push_heap(heap_.begin(), heap_.end(), Later{});
}

void SimScheduler::run(std::optional<Duration> duration, LogWriter& log) {
  set_now(Time{0});
  engine_.start_time = now_;
  for (auto& s : engine_.stages)
    if (!s->trigger && !s->replayed)
      push(Kind::kRelease, s->offset.count(), 0, *s, s->offset.count());
  next_replay();
  const int64_t end = duration ? duration->count() : INT64_MAX;
  uint64_t handled = 0;
  // A stop request ends the run after the current instant, so that what a
  // finishing stage sent still reaches its readers.
  std::optional<int64_t> stop_at;
  while (!heap_.empty()) {
    if (!stop_at && (engine_.control.stop_requested() || g_signal_stop.load(std::memory_order_relaxed)))
      stop_at = now_.ns;
    if (stop_at && heap_.front().t > *stop_at) break;
    std::pop_heap(heap_.begin(), heap_.end(), Later{});
    Event ev = heap_.back();
    heap_.pop_back();
    if (ev.t >= end) {
      set_now(Time{end});
      break;
    }
    if (const ArmedFault* f = engine_.freeze;
        f && ev.kind != Kind::kDeliver && f->freezes(ev.stage->thread, ev.t - engine_.start_time.ns)) {
      // The stage's thread is frozen (an injected fault): what was due happens when it thaws, late.
      // Messages still arrive in its queues meanwhile.
      ev.t = engine_.start_time.ns + f->end_ns;
      heap_.push_back(ev);
      std::push_heap(heap_.begin(), heap_.end(), Later{});
      continue;
    }
    set_now(Time{ev.t});
    phase_ = ev.phase;
    StageRuntime& s = *ev.stage;
    StageState& st = state_[s.index];
    switch (ev.kind) {
      case Kind::kRelease:
        if (s.enabled.load(std::memory_order_relaxed)) start_run(s, Time{ev.release});
        break;
      case Kind::kTrigger:
        if (st.busy) {
          st.trigger_waiting = true;  // runs when the current run completes
          break;
        }
        st.trigger_queued = false;
        if (s.enabled.load(std::memory_order_relaxed) && s.trigger->pending_impl() > 0)
          start_run(s, Time{s.trigger_release_ns.load(std::memory_order_relaxed)});
        break;
      case Kind::kComplete:
        finish_run(s);
        break;
      case Kind::kDeliver:
        deliver_now(*ev.out, ev.envelope);
        break;
      case Kind::kReplay:
        if (auto problem = engine_.replay->send_next())
          engine_.control.request_stop(*problem, kExitStageFailed);
        next_replay();
        break;
    }
    if ((++handled & 1023) == 0) log.drain();  // bounded loss if the process dies
  }
  if (heap_.empty() && duration) set_now(Time{end});
}

void SimScheduler::next_replay() {
  int64_t t = 0;
  StageRuntime* stage = nullptr;
  if (engine_.replay && engine_.replay->peek(t, stage))
    push(Kind::kReplay, std::max(t, now_.ns), 0, *stage);
}

void SimScheduler::start_run(StageRuntime& s, Time release) {
  StageState& st = state_[s.index];
  st.busy = true;
  st.release = release;
  st.start = now_;
  running_ = &s;
  executor_.run(s, release, now_);
  running_ = nullptr;
  if (s.sim_exec.count() == 0) finish_run(s);
  else push(Kind::kComplete, now_.ns + s.sim_exec.count(), 0, s);
}

void SimScheduler::finish_run(StageRuntime& s) {
  StageState& st = state_[s.index];
  for (auto& [out, e] : st.deferred) deliver_after_latency(*out, e);
  st.deferred.clear();
  executor_.complete(s, st.release, st.start, now_);
  st.busy = false;
  if (!s.trigger && s.enabled.load(std::memory_order_relaxed)) {
    const int64_t base = s.offset.count(), period = s.period.count();
    int64_t k = st.k + 1;
    if (now_.ns > base + k * period) {
      // The run ended after its next release: run late now, skip what is lost.
      int64_t latest = (now_.ns - base) / period;
      executor_.overrun(s, st.release, now_, static_cast<uint64_t>(latest - k));
      k = latest;
      push(Kind::kRelease, now_.ns, 0, s, base + k * period);
    } else {
      push(Kind::kRelease, base + k * period, 0, s, base + k * period);
    }
    st.k = k;
  }
  if (st.trigger_waiting) {
    st.trigger_waiting = false;
    push(Kind::kTrigger, now_.ns, phase_, s);
  }
}

void SimScheduler::deliver(OutputPortImpl& out, EnvelopeBase* e) {
  if (running_ == out.stage && out.stage->sim_exec.count() > 0) {
    state_[out.stage->index].deferred.emplace_back(&out, e);  // visible when the run completes
    return;
  }
  deliver_after_latency(out, e);
}

void SimScheduler::deliver_after_latency(OutputPortImpl& out, EnvelopeBase* e) {
  const int64_t latency = out.stage->sim_latency.count() + out.stage->fault_delay_ns;
  if (latency > 0)
    push(Kind::kDeliver, now_.ns + latency, 0, *out.stage, 0, &out, e);
  else
    deliver_now(out, e);
}

void SimScheduler::deliver_now(OutputPortImpl& out, EnvelopeBase* e) {
  engine_.push_to_connections(out, e, now_, [this](StageRuntime& reader, const Connection& c) {
    StageState& st = state_[reader.index];
    if (st.trigger_queued) return;
    st.trigger_queued = true;
    reader.trigger_release_ns.store(now_.ns, std::memory_order_relaxed);
    push(Kind::kTrigger, now_.ns, c.delayed ? phase_ + 1 : phase_, reader);
  });
}

}  // namespace alight::detail
