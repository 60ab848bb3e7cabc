#include "executor.hpp"

#include <chrono>
#include <stdexcept>
#include <thread>

namespace alight::detail {

thread_local const StageRuntime* tls_running_stage = nullptr;

namespace {

/// What the faults injected into `s` (alight run --fault) do to its run released
/// `since_start_ns` after the run's start.
struct Injected {
  bool stall = false, raise = false;
  int64_t delay_ns = 0;
};

Injected inject_faults(StageRuntime& s, int64_t since_start_ns) {
  Injected in;
  for (ArmedFault* f : s.run_faults) {
    if (!f->strikes(since_start_ns)) continue;
    switch (f->spec.kind) {
      case FaultKind::kStall: in.stall = true; break;
      case FaultKind::kThrow:
        in.raise = true;
        if (!f->spec.duration_s) f->end_ns = since_start_ns;  // once
        break;
      case FaultKind::kDelay: in.delay_ns += static_cast<int64_t>(f->spec.ms * 1e6); break;
      default: break;  // drops strike at the ports, freezes in the schedulers
    }
  }
  return in;
}

}  // namespace

void Executor::run(StageRuntime& s, Time release, Time start) {
  s.release = release;
  s.run_origins = {};
  tls_running_stage = &s;
  Status status = Status::ok();
  bool faulted = false;
  const char* fault_text = nullptr;
  std::string fault_message;
  const Injected injected = inject_faults(s, (release - engine_.start_time).count());
  if (injected.stall) {
    tls_running_stage = nullptr;
    return;  // a stalled stage does not run at all
  }
  s.fault_delay_ns = injected.delay_ns;
  if (injected.delay_ns > 0 && engine_.clock == ClockKind::kRealtime)
    std::this_thread::sleep_for(std::chrono::nanoseconds(injected.delay_ns));  // a slow run
  auto t0 = std::chrono::steady_clock::now();
  try {
    if (injected.raise) throw std::runtime_error("injected fault");
    status = s.stage->process(s.ctx);
  } catch (const std::exception& ex) {
    faulted = true;
    fault_message = ex.what();
  } catch (...) {
    faulted = true;
    fault_text = "unknown exception";
  }
  auto t1 = std::chrono::steady_clock::now();
  tls_running_stage = nullptr;

  s.stats.exec.record(std::chrono::duration_cast<Duration>(t1 - t0).count());
  s.stats.jitter.record((start - release).count());
  bump(s.stats.runs);
  ++s.runs;

  if (faulted) {
    if (fault_text) fault_message = fault_text;
    bump(s.stats.faults);
    Event e{EventKind::kFault, s.index};
    e.run = s.runs - 1;
    e.release_ns = release.ns;
    e.start_ns = start.ns;
    e.set_text(fault_message);
    s.log_event(e);
    apply(s, s.on_fault, "threw", fault_message);
    return;
  }
  switch (status.code()) {
    case Status::Code::kOk: break;
    case Status::Code::kError: {
      bump(s.stats.errors);
      Event e{EventKind::kError, s.index};
      e.run = s.runs - 1;
      e.release_ns = release.ns;
      e.start_ns = start.ns;
      e.set_text(status.message());
      s.log_event(e);
      apply(s, s.on_error, "failed", status.message());
      break;
    }
    case Status::Code::kFinished:
      engine_.control.request_stop(
          "stage '" + s.name + "' finished" + (status.message().empty() ? "" : ": " + status.message()), kExitOk);
      break;
  }
}

void Executor::apply(StageRuntime& s, ErrorPolicy policy, const char* what, const std::string& message) {
  switch (policy) {
    case ErrorPolicy::kContinue: break;
    case ErrorPolicy::kDisable: {
      s.enabled.store(false, std::memory_order_release);
      Event e{EventKind::kDisabled, s.index};
      e.run = s.runs - 1;
      e.set_text(std::string(what) + ": " + message);
      s.log_event(e);
      break;
    }
    case ErrorPolicy::kStop:
      engine_.control.request_stop("stage '" + s.name + "' " + what + ": " + message, kExitStageFailed);
      break;
  }
}

void Executor::complete(StageRuntime& s, Time release, Time start, Time end) {
  if (s.deadline && end - release > *s.deadline) {
    bump(s.stats.deadline_misses);
    Event e{EventKind::kDeadlineMiss, s.index};
    e.run = s.runs - 1;
    e.release_ns = release.ns;
    e.start_ns = start.ns;
    e.end_ns = end.ns;
    e.value = (end - release - *s.deadline).count();
    e.limit = s.deadline->count();
    s.log_event(e);
    if (s.on_miss == MissPolicy::kDisable) {
      apply(s, ErrorPolicy::kDisable, "missed its deadline", "");
    } else if (s.on_miss == MissPolicy::kStop) {
      engine_.control.request_stop("stage '" + s.name + "' missed its deadline", kExitStageFailed);
    }
  }
  for (PathRuntime* p : s.paths_ending_here) {
    for (const Origin& o : s.run_origins) {
      if (o.source != p->from->origin_id || o.stamp_ns <= p->last_stamp) continue;
      p->last_stamp = o.stamp_ns;
      int64_t latency = end.ns - o.stamp_ns;
      p->stats.latency.record(latency);
      if (p->budget && latency > p->budget->count()) {
        bump(p->stats.budget_misses);
        Event e{EventKind::kBudgetMiss, s.index, p->index};
        e.run = s.runs - 1;
        e.release_ns = o.stamp_ns;  // the origin stamp
        e.end_ns = end.ns;
        e.value = latency;
        e.limit = p->budget->count();
        s.log_event(e);
      }
    }
  }
}

void Executor::overrun(StageRuntime& s, Time release, Time end, uint64_t skipped) {
  bump(s.stats.overruns);
  Event e{EventKind::kOverrun, s.index};
  e.run = s.runs - 1;
  e.release_ns = release.ns;
  e.end_ns = end.ns;
  e.value = static_cast<int64_t>(skipped);
  e.limit = s.period.count();
  s.log_event(e);
}

}  // namespace alight::detail
