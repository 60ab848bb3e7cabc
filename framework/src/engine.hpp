#pragma once
// The runtime model of a loaded graph: stages with their ports, connections,
// paths and threads, as the graph loader builds it and the schedulers run it.
// Internal to the framework library.

#include "faults.hpp"
#include "monitor.hpp"

#include <alight/runtime.hpp>

#include <alight/plugin.hpp>
#include <alight/record.hpp>
#include <alight/stage.hpp>
#include <alight/tap.hpp>

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace alight::detail {

struct StageRuntime;
class OutputPortImpl;
class InputPortImpl;
class Engine;
class TapChannel;

enum class QueuePolicy { kLatest, kDropOldest, kDropNewest };
enum class MissPolicy { kLog, kDisable, kStop };
enum class ErrorPolicy { kContinue, kDisable, kStop };

const char* queue_policy_name(QueuePolicy p);

/// Where a graph element came from, for messages.
struct Location {
  std::string file;
  int line = 0;
};

/// One connection from an output to an input: a bounded ring of message
/// references with a single writer (the output's stage) and a single reader (the
/// input's stage). Ownership moves through each slot by atomic exchange, so the
/// writer can overwrite the oldest unread message without a lock.
class Connection {
 public:
  enum class PushResult { kOk, kSuperseded, kDropped };

  Connection(OutputPortImpl* from, InputPortImpl* to, QueuePolicy policy, size_t depth, bool delayed,
             Location where);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  /// Writer side. Takes the reference `e` holds. On kDropped, `dropped_seq` is
  /// the sequence number of the message that was dropped (`e`'s or the oldest).
  PushResult push(EnvelopeBase* e, uint64_t& dropped_seq);
  /// Reader side: the oldest pending message (its reference passes to the caller), or nullptr.
  EnvelopeBase* take();
  size_t pending() const;
  void clear();

  OutputPortImpl* const from;
  InputPortImpl* const to;
  const QueuePolicy policy;
  const size_t depth;
  const bool delayed;
  const Location where;
  // Written by the writer only: messages dropped by the queue policy, and unread
  // `latest` messages replaced by newer ones (normal for sampling, not a drop).
  std::atomic<uint64_t> dropped{0};
  std::atomic<uint64_t> superseded{0};
  std::atomic<uint64_t> stale{0};  // reader only: passed over after an overflow race

 private:
  std::unique_ptr<std::atomic<EnvelopeBase*>[]> slots_;
  alignas(64) std::atomic<uint64_t> write_{0};
  alignas(64) std::atomic<uint64_t> read_{0};
  uint64_t last_seq_ = 0;  // reader's
};

class InputPortImpl final : public InputPort {
 public:
  InputPortImpl(StageRuntime* stage, std::string name, TypeInfo type, int index);
  ~InputPortImpl();

  EnvelopeBase* latest_impl();
  EnvelopeBase* pop_impl();
  size_t pending_impl() const { return connection ? connection->pending() : 0; }
  /// Releases what the port holds (at teardown).
  void reset();

  StageRuntime* const stage;
  const std::string name;
  const std::string type_name;
  const TypeInfo type;
  const int index;
  bool optional = false;
  std::string doc;
  Connection* connection = nullptr;

 private:
  void consumed(EnvelopeBase* e);
  EnvelopeBase* current_ = nullptr;  // holds one reference
};

class OutputPortImpl final : public OutputPort {
 public:
  OutputPortImpl(StageRuntime* stage, std::string name, TypeInfo type, int index);

  void publish_impl(EnvelopeBase* e);

  StageRuntime* const stage;
  const std::string name;
  const std::string type_name;
  const TypeInfo type;
  const int index;
  std::string doc;
  MessagePool pool;
  std::vector<Connection*> connections;
  bool tapped = false;
  std::vector<ArmedFault*> drop_faults;  // --fault drop:STAGE.PORT
  TapChannel* tap =
      nullptr;  // while DDS taps publish or a recorder records: the first of this port's
  uint64_t seq = 0;
  bool replayed = false;  // sent by a replay (alight replay): headers come from the recording
};

class StageSpecImplCore final : public StageSpecImpl {
 public:
  explicit StageSpecImplCore(StageRuntime* stage) : stage_(stage) {}
  InputPortImpl* add_input_impl(std::string_view name, TypeInfo type);
  OutputPortImpl* add_output_impl(std::string_view name, TypeInfo type);

  std::vector<std::unique_ptr<InputPortImpl>> inputs;
  std::vector<std::unique_ptr<OutputPortImpl>> outputs;
  std::vector<std::unique_ptr<ParamBase>> params;
  std::vector<std::string> problems;  // declaration errors: duplicate names, bad defaults

  InputPortImpl* find_input(std::string_view name) const;
  OutputPortImpl* find_output(std::string_view name) const;
  ParamBase* find_param(std::string_view name) const;

 private:
  StageRuntime* stage_;
};

class ContextImpl final : public Context {
 public:
  explicit ContextImpl(StageRuntime* stage) : stage_(stage) {}
  Time now() const override;
  Time release_time() const override;
  uint64_t run_index() const override;
  std::string_view stage_name() const override;
  ClockKind clock() const override;
  std::mt19937_64& rng() override;
  uint64_t seed() const override;
  std::string resolve_path(std::string_view path) const override;
  void request_stop(std::string_view reason) override;
  void info(std::string_view message) override;
  void warn(std::string_view message) override;

 private:
  StageRuntime* stage_;
};

/// A declared end-to-end path: latency from the origin stamp of `from` to the
/// completion of the run of `to` that first used it.
struct PathRuntime {
  std::string name;
  int index = 0;
  StageRuntime* from = nullptr;
  StageRuntime* to = nullptr;
  std::optional<Duration> budget;
  Location where;
  int64_t last_stamp = INT64_MIN;  // written by `to` only
  PathStats stats;
};

struct ThreadConfig {
  std::string name;
  int priority = 0;  // SCHED_FIFO priority, 0 = normal scheduling
  int cpu = -1;
  int spin_us = 0;   // poll this long for work before sleeping (normal-priority threads only)
  Location where;
};

struct StageRuntime {
  StageRuntime(Engine* engine, int index, std::string name);
  ~StageRuntime();

  Engine* const engine;
  const int index;
  const std::string name;
  std::string type;
  Location where;
  std::string base_dir;  // of the file that declared it, for resolve_path
  const alight_stage_type* type_entry = nullptr;
  Stage* stage = nullptr;
  StageSpecImplCore spec{this};
  ContextImpl ctx{this};

  // Configuration from the graph file.
  double rate_hz = 0;
  Duration period{0};
  Duration offset{0};
  InputPortImpl* trigger = nullptr;
  std::optional<Duration> deadline;
  MissPolicy on_miss = MissPolicy::kLog;
  ErrorPolicy on_error = ErrorPolicy::kContinue;
  ErrorPolicy on_fault = ErrorPolicy::kStop;
  Duration sim_exec{0};
  Duration sim_latency{0};  // outputs reach readers this much after the run completes (sim)
  std::vector<ArmedFault*> run_faults;  // --fault stall|throw|delay:STAGE
  int64_t fault_delay_ns = 0;           // this run's outputs arrive this much later (an injected delay, sim)
  int thread = 0;
  bool replayed =
      false;  // stands in for a stage of a recording (alight replay): no Stage, never run
  int rank = 0;          // topological order over undelayed connections
  uint32_t origin_id = 0;  // nonzero when a path starts here
  std::vector<PathRuntime*> paths_ending_here;

  // Run state, touched by the thread that runs the stage.
  std::atomic<bool> enabled{true};
  bool started = false;
  uint64_t runs = 0;
  Time release;
  std::array<Origin, kMaxOrigins> run_origins{};
  std::mt19937_64 rng;
  uint64_t seed = 0;

  // Trigger hand-off between threads (realtime).
  std::atomic<bool> trigger_pending{false};
  std::atomic<int64_t> trigger_release_ns{0};

  StageStats stats;
  EventRing events;

  void log_event(const Event& e) {
    if (!events.push(e)) bump(stats.events_lost);
  }
  void merge_origins(const Header& h);
};

/// How a run ends early.
class RunControl {
 public:
  void request_stop(std::string reason, int exit_code);
  bool stop_requested() const { return stop_.load(std::memory_order_acquire); }
  std::string reason() const;
  int exit_code() const;

 private:
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  std::string reason_;
  int exit_code_ = 0;
};

/// What a scheduler provides to ports and contexts.
class Scheduler {
 public:
  virtual ~Scheduler() = default;
  virtual Time now() const = 0;
  /// Delivers a message whose header is complete to the output's connections
  /// (now, or when the sending run completes in `sim`).
  virtual void deliver(OutputPortImpl& out, EnvelopeBase* e) = 0;
  virtual ClockKind kind() const = 0;
};

struct TapConfig {
  std::string port;  // "stage.port"
  OutputPortImpl* output = nullptr;
  std::string topic;
  std::string qos;
  std::optional<double> rate_hz;
  std::optional<double> deadline_ms;  // offered DDS deadline; default from the rates
  size_t queue = 256;                 // hand-off ring to the publishing thread [messages]
  const alight_tap_codec* codec = nullptr;
  std::string codec_plugin;
  Location where;
};

/// One recorded output port and its lossless codec.
struct RecordPort {
  std::string port;  // "stage.port"
  OutputPortImpl* output = nullptr;
  const alight_record_codec* codec = nullptr;
  std::string codec_plugin;
  bool source = false;  // its stage is a source: a replay stands in for it by default
  const alight_tap_codec* view =
      nullptr;  // its tap codec: a CDR copy for Foxglove, when views are on
};

/// The graph's onboard recording (<record>, alight run --record; docs/recording.md).
struct RecordConfig {
  std::string path;  // the first file; empty: no recording
  std::vector<RecordPort> ports;
  std::string compression = "zstd";  // zstd | none
  double max_mb = 0;                 // a new file after this many MB (0: no limit)
  double max_s = 0;                  // a new file after this many seconds of run time (0: no limit)
  // The open chunk goes to the file at least this often [s]: what a kill may lose.
  double flush_s = 1;
  size_t queue = 512;  // hand-off ring a port [messages]
  size_t chunk_kb = 1024;
  // Also write each port that has a tap codec as its ROS type (CDR), for Foxglove.
  bool views = true;
  int nice = 10;  // of the recorder's thread in realtime runs: below the stages' threads
  Location where;
};

/// The graph's DDS settings (docs/ground.md); the command line overrides them.
struct DdsConfig {
  std::string mode = "auto";  // auto (on when the graph has taps) | on | off
  int domain = 0;
  std::string profile;        // "", "loopback" or a Fast DDS XML profiles file (resolved path)
  double timing_hz = 1.0;     // rate of the timing statistics topic
};

/// The messages of a replay, in the order of their delivery (replay.cpp).
class ReplayFeed {
 public:
  virtual ~ReplayFeed() = default;
  /// The next message's delivery time [ns of the run's clock] and the stage it stands in
  /// for; false after the last.
  virtual bool peek(int64_t& t_ns, StageRuntime*& stage) const = 0;
  /// Sends the next message on its port. Returns the problem (a message that does not
  /// decode), or nothing.
  virtual std::optional<std::string> send_next() = 0;
};

/// A loaded, validated graph.
class Engine {
 public:
  Engine();
  ~Engine();

  std::string name;
  std::string file;
  ClockKind clock = ClockKind::kSim;
  std::optional<double> duration_s;
  uint64_t seed = 1;
  bool lock_memory = false;
  std::vector<std::unique_ptr<StageRuntime>> stages;
  std::vector<std::unique_ptr<Connection>> connections;
  std::vector<std::unique_ptr<PathRuntime>> paths;
  std::vector<ThreadConfig> threads;  // [0] is the default thread "main"
  std::vector<TapConfig> taps;
  DdsConfig dds;
  RecordConfig record;
  std::vector<std::unique_ptr<ArmedFault>> faults;  // injected (alight run --fault)
  ArmedFault* freeze = nullptr;                      // the `step` fault, when one is armed

  Scheduler* scheduler = nullptr;
  ReplayFeed* replay = nullptr;  // during a replay
  RunControl control;
  Time start_time;  // clock time of the first release

  /// Delivers to each connection, counting drops; wakes triggered readers through `notify`.
  template <class Notify>
  void push_to_connections(OutputPortImpl& out, EnvelopeBase* e, Time now, Notify&& notify);

  void seed_stages();
  StageRuntime* find_stage(std::string_view name) const;
  /// Records a drop on connection `c` in the writer's event ring.
  void record_drop(Connection& c, uint64_t dropped_seq, Time now);
};

template <class Notify>
void Engine::push_to_connections(OutputPortImpl& out, EnvelopeBase* e, Time now, Notify&& notify) {
  for (Connection* c : out.connections) {
    e->retain();
    uint64_t dropped_seq = 0;
    Connection::PushResult r = c->push(e, dropped_seq);
    StageRuntime* reader = c->to->stage;
    if (r == Connection::PushResult::kDropped) {
      bump(c->dropped);
      record_drop(*c, dropped_seq, now);
    } else if (r == Connection::PushResult::kSuperseded) {
      bump(c->superseded);
    }
    if (reader->trigger == c->to && r != Connection::PushResult::kDropped) notify(*reader, *c);
  }
  e->release();
}

/// Adds `o` to an origin set, keeping the newest stamp per origin.
void merge_origin(std::array<Origin, kMaxOrigins>& set, const Origin& o);

/// 64-bit mix (splitmix64), for seeds.
uint64_t mix64(uint64_t x);
uint64_t hash_name(std::string_view s);

}  // namespace alight::detail
