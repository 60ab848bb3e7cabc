#include "dds_taps.hpp"

#include "dds_common.hpp"
#include "monitor_output.hpp"
#include "schedulers.hpp"
#include "tap_channel.hpp"

#include "alight_msgs/msg/TimingEvent.h"
#include "alight_msgs/msg/TypeSchema.h"
#include "diagnostic_msgs/msg/DiagnosticArray.h"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <nlohmann/json.hpp>

#include <pthread.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cinttypes>
#include <cmath>
#include <condition_variable>
#include <map>
#include <mutex>
#include <thread>

const char* alight_framework_schema(std::string_view name);

namespace alight::detail {

namespace fdds = eprosima::fastdds::dds;
using alight::dds::serialize_cdr;

namespace {

constexpr size_t kMaxSample = 64u << 20;  // a codec asking for more is broken [bytes]

std::string fmt(double v, int decimals = 3) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

struct DdsTaps::Impl {
  struct Tap {
    TapConfig* config = nullptr;
    std::unique_ptr<TapChannel> channel;
    std::string dds_type;
    size_t value_offset = 0;  // of the message in its envelope
    fdds::Topic* topic = nullptr;
    fdds::DataWriter* writer = nullptr;
    alight_tap_context context{};
    uint64_t published = 0, skipped = 0, failed = 0;  // publishing thread's
    std::string failure;
  };

  Engine& engine;
  DdsSettings settings;
  std::string warning;
  std::string description;
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  std::map<std::string, fdds::TypeSupport> types;  // by DDS type name
  std::vector<Tap> taps;
  fdds::DataWriter* schema_writer = nullptr;
  fdds::DataWriter* timing_writer = nullptr;
  fdds::DataWriter* events_writer = nullptr;
  std::vector<std::pair<std::string, std::string>> schemas;  // schema name, IDL

  std::thread thread;
  std::atomic<bool> stopping{false};
  std::mutex events_mutex;
  std::vector<alight_msgs::msg::TimingEvent> pending_events;
  std::vector<unsigned char> buffer;
  int64_t stamp_offset_ns = 0;
  uint64_t timing_published = 0, events_published = 0, events_failed = 0;
  std::vector<uint64_t> last_runs, last_misses, last_overruns, last_drops, last_errors;
  int64_t last_timing_ns = 0;
  bool started = false, stopped = false;

  Impl(Engine& e, const DdsSettings& s) : engine(e), settings(s) {}

  bool fail(std::string why) {
    warning = std::move(why);
    return false;
  }

  fdds::Topic* topic_for(const std::string& name, const std::string& dds_type, uint32_t size_hint) {
    if (!types.count(dds_type)) {
      fdds::TypeSupport ts(new dds::RawType(dds_type, size_hint));
      if (ts.register_type(participant) != ReturnCode_t::RETCODE_OK) return nullptr;
      types.emplace(dds_type, ts);
    }
    return participant->create_topic(name, dds_type, fdds::TOPIC_QOS_DEFAULT);
  }

  fdds::DataWriter* writer_for(const std::string& topic, const std::string& dds_type, const dds::WriterOptions& o,
                               fdds::Topic** topic_out = nullptr) {
    fdds::Topic* t = topic_for(topic, dds_type, 1024);
    if (!t) return nullptr;
    if (topic_out) *topic_out = t;
    return publisher->create_datawriter(t, dds::writer_qos(publisher->get_default_datawriter_qos(), o));
  }

  void add_schema(const std::string& name, const char* idl) {
    for (auto& [n, text] : schemas)
      if (n == name) return;
    schemas.emplace_back(name, idl ? idl : "");
  }

  bool open() {
    std::string error;
    dds::ParticipantSetup setup;
    setup.domain = settings.domain;
    setup.profile = settings.profile;
    setup.name = "alight/" + engine.name;
    participant = dds::create_participant(setup, nullptr, error, description);
    if (!participant) return fail(error);
    publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    if (!publisher) return fail("cannot create a DDS publisher");
    stamp_offset_ns = settings.clock == ClockKind::kRealtime ? realtime_minus_monotonic() : 0;

    for (TapConfig& c : engine.taps) {
      Tap t;
      t.config = &c;
      t.dds_type = ros2_dds_type_name(c.codec->schema_name);
      const size_t align = c.output->type.align;
      t.value_offset = (sizeof(EnvelopeBase) + align - 1) / align * align;
      dds::WriterOptions o;
      o.qos = c.qos == "events" ? dds::QosClass::kEvents : dds::QosClass::kTelemetry;
      o.depth = 1;
      if (c.deadline_ms) {
        o.deadline_ns = static_cast<int64_t>(std::llround(*c.deadline_ms * 1e6));
      } else {
        // Three periods of what should arrive: of the tap's rate, else of the stage's.
        double hz = c.rate_hz ? *c.rate_hz : c.output->stage->rate_hz;
        if (c.rate_hz && c.output->stage->rate_hz > 0) hz = std::min(hz, c.output->stage->rate_hz);
        if (hz > 0) o.deadline_ns = static_cast<int64_t>(std::llround(3e9 / hz));
      }
      t.writer = writer_for(c.topic, t.dds_type, o, &t.topic);
      if (!t.writer) return fail("cannot create the DDS writer of tap '" + c.topic + "' (type " + t.dds_type + ")");
      const int64_t period = c.rate_hz ? static_cast<int64_t>(std::llround(1e9 / *c.rate_hz)) : 0;
      t.channel = std::make_unique<TapChannel>(c.queue, period, settings.clock == ClockKind::kSim);
      t.context.graph_name = engine.name.c_str();
      t.context.topic = c.topic.c_str();
      t.context.stamp_offset_ns = stamp_offset_ns;
      add_schema(c.codec->schema_name, c.codec->schema_idl);
      taps.push_back(std::move(t));
    }
    add_schema("diagnostic_msgs::msg::DiagnosticArray", alight_framework_schema("diagnostic_msgs::msg::DiagnosticArray"));
    add_schema("alight_msgs::msg::TimingEvent", alight_framework_schema("alight_msgs::msg::TimingEvent"));
    add_schema("alight_msgs::msg::TypeSchema", alight_framework_schema("alight_msgs::msg::TypeSchema"));

    dds::WriterOptions events{dds::QosClass::kEvents, static_cast<int>(schemas.size()), std::nullopt};
    schema_writer = writer_for(dds::kSchemaTopic, ros2_dds_type_name("alight_msgs::msg::TypeSchema"), events);
    dds::WriterOptions timing{dds::QosClass::kEvents, 1, std::nullopt};
    if (settings.timing_hz > 0) timing.deadline_ns = static_cast<int64_t>(std::llround(3e9 / settings.timing_hz));
    timing_writer = writer_for(dds::kTimingTopic, ros2_dds_type_name("diagnostic_msgs::msg::DiagnosticArray"), timing);
    dds::WriterOptions ev{dds::QosClass::kEvents, 64, std::nullopt};
    events_writer = writer_for(dds::kEventsTopic, ros2_dds_type_name("alight_msgs::msg::TimingEvent"), ev);
    if (!schema_writer || !timing_writer || !events_writer) return fail("cannot create the DDS writers of the timing monitor");
    publish_schemas();

    // Attach last, when nothing can fail any more: the stages see the taps from the first run.
    for (Tap& t : taps) attach_channel(t.config->output->tap, t.channel.get());
    size_t n = engine.stages.size();
    last_runs.assign(n, 0), last_misses.assign(n, 0), last_overruns.assign(n, 0), last_drops.assign(n, 0),
        last_errors.assign(n, 0);
    return true;
  }

  void close() {
    for (Tap& t : taps) detach_channel(t.config->output->tap, t.channel.get());
    if (participant) dds::delete_participant(participant);
    participant = nullptr;
  }

  bool write(fdds::DataWriter* w, const std::vector<unsigned char>& bytes) {
    dds::RawSample s;
    s.view = bytes.data();
    s.view_size = bytes.size();
    return w->write(&s);
  }

  void publish_schemas() {
    for (auto& [name, idl] : schemas) {
      alight_msgs::msg::TypeSchema m;
      m.dds_type(ros2_dds_type_name(name));
      m.schema_name(name);
      m.encoding("omgidl");
      m.text(idl);
      if (serialize_cdr(m, buffer)) write(schema_writer, buffer);
    }
  }

  void publish(Tap& t, EnvelopeBase* e) {
    const char* value = reinterpret_cast<const char*>(e) + t.value_offset;
    const char* header = reinterpret_cast<const char*>(e->header);
    if (header < value || header >= value + t.config->output->type.size) {
      ++t.failed;  // the envelope is not laid out as this framework lays it out
      t.failure = "message layout not understood";
      return;
    }
    if (buffer.size() < 4096) buffer.resize(4096);
    size_t n = t.config->codec->serialize(value, &t.context, buffer.data(), buffer.size());
    for (int tries = 0; n > buffer.size() && tries < 3; ++tries) {
      if (n > kMaxSample) break;
      buffer.resize(n);
      n = t.config->codec->serialize(value, &t.context, buffer.data(), buffer.size());
    }
    if (n == 0) {
      ++t.skipped;
      return;
    }
    if (n > buffer.size() || n < 4) {
      ++t.failed;
      t.failure = "the codec could not serialise a message";
      return;
    }
    dds::RawSample s;
    s.view = buffer.data();
    s.view_size = n;
    if (t.writer->write(&s)) ++t.published;
    else ++t.failed, t.failure = "DDS write failed";
  }

  void publish_events() {
    std::vector<alight_msgs::msg::TimingEvent> batch;
    {
      std::lock_guard<std::mutex> lock(events_mutex);
      batch.swap(pending_events);
    }
    for (auto& ev : batch) {
      if (serialize_cdr(ev, buffer) && write(events_writer, buffer)) ++events_published;
      else ++events_failed;
    }
  }

  static uint64_t input_drops(const StageRuntime& s) {
    uint64_t n = 0;
    for (auto& in : s.spec.inputs)
      if (in->connection) n += in->connection->dropped.load(std::memory_order_relaxed) + in->connection->stale.load(std::memory_order_relaxed);
    return n;
  }

  void publish_timing() {
    const int64_t now = engine.scheduler ? engine.scheduler->now().ns : last_timing_ns;
    const double dt = last_timing_ns ? (now - last_timing_ns) * 1e-9 : 0.0;
    last_timing_ns = now;
    diagnostic_msgs::msg::DiagnosticArray a;
    TapStamp st = tap_stamp(alight_tap_context{stamp_offset_ns, nullptr, nullptr}, Time{now});
    a.header().stamp().sec(st.sec);
    a.header().stamp().nanosec(st.nanosec);
    a.header().frame_id(engine.name);
    auto kv = [](diagnostic_msgs::msg::DiagnosticStatus& s, std::string k, std::string v) {
      diagnostic_msgs::msg::KeyValue x;
      x.key(std::move(k));
      x.value(std::move(v));
      s.values().push_back(std::move(x));
    };
    for (auto& sp : engine.stages) {
      const StageRuntime& s = *sp;
      const StageStats& x = s.stats;
      const uint64_t runs = x.runs.load(std::memory_order_relaxed), misses = x.deadline_misses.load(std::memory_order_relaxed),
                     overruns = x.overruns.load(std::memory_order_relaxed), drops = input_drops(s),
                     errors = x.errors.load(std::memory_order_relaxed), faults = x.faults.load(std::memory_order_relaxed);
      const int i = s.index;
      diagnostic_msgs::msg::DiagnosticStatus d;
      d.name("alight/" + engine.name + "/" + s.name);
      d.hardware_id(engine.name);
      const bool enabled = s.enabled.load(std::memory_order_relaxed);
      std::string msg;
      auto add = [&](uint64_t n, const char* what) {
        if (n) msg += (msg.empty() ? "" : ", ") + std::to_string(n) + " " + what;
      };
      add(misses - last_misses[i], "deadline misses");
      add(overruns - last_overruns[i], "overruns");
      add(drops - last_drops[i], "dropped inputs");
      add(errors - last_errors[i], "errors");
      uint8_t level = msg.empty() ? 0 : 1;
      if (!enabled) level = 2, msg = "disabled";
      else if (faults) level = 2, msg += (msg.empty() ? "" : ", ") + std::to_string(faults) + " faults";
      if (!msg.empty() && enabled && level == 1) msg += " since the last report";
      d.level(level);
      d.message(msg.empty() ? "ok" : msg);
      kv(d, "type", s.type);
      kv(d, "thread", engine.threads[s.thread].name);
      kv(d, "runs", std::to_string(runs));
      kv(d, "rate_hz", fmt(dt > 0 ? (runs - last_runs[i]) / dt : 0.0, 2));
      kv(d, "exec_p50_us", fmt(x.exec.quantile(0.5) * 1e-3, 1));
      kv(d, "exec_p90_us", fmt(x.exec.quantile(0.9) * 1e-3, 1));
      kv(d, "exec_p99_us", fmt(x.exec.quantile(0.99) * 1e-3, 1));
      kv(d, "exec_max_us", fmt(x.exec.max() * 1e-3, 1));
      kv(d, "jitter_p99_us", fmt(x.jitter.quantile(0.99) * 1e-3, 1));
      kv(d, "deadline_ms", s.deadline ? fmt(s.deadline->count() * 1e-6) : "");
      kv(d, "deadline_misses", std::to_string(misses));
      kv(d, "overruns", std::to_string(overruns));
      kv(d, "dropped_inputs", std::to_string(drops));
      kv(d, "errors", std::to_string(errors));
      kv(d, "faults", std::to_string(faults));
      a.status().push_back(std::move(d));
      last_runs[i] = runs, last_misses[i] = misses, last_overruns[i] = overruns, last_drops[i] = drops,
      last_errors[i] = errors;
    }
    for (auto& p : engine.paths) {
      diagnostic_msgs::msg::DiagnosticStatus d;
      d.name("alight/" + engine.name + "/path/" + p->name);
      d.hardware_id(engine.name);
      const uint64_t misses = p->stats.budget_misses.load(std::memory_order_relaxed);
      d.level(misses ? 1 : 0);
      d.message(misses ? std::to_string(misses) + " budget misses" : "ok");
      const Histogram& h = p->stats.latency;
      kv(d, "from", p->from->name);
      kv(d, "to", p->to->name);
      kv(d, "count", std::to_string(h.count()));
      kv(d, "latency_p50_ms", fmt(h.quantile(0.5) * 1e-6));
      kv(d, "latency_p99_ms", fmt(h.quantile(0.99) * 1e-6));
      kv(d, "latency_max_ms", fmt(h.max() * 1e-6));
      kv(d, "budget_ms", p->budget ? fmt(p->budget->count() * 1e-6) : "");
      kv(d, "budget_misses", std::to_string(misses));
      a.status().push_back(std::move(d));
    }
    if (!taps.empty()) {
      diagnostic_msgs::msg::DiagnosticStatus d;
      d.name("alight/" + engine.name + "/taps");
      d.hardware_id(engine.name);
      uint64_t dropped = 0;
      for (Tap& t : taps) {
        dropped += t.channel->dropped.load(std::memory_order_relaxed) + t.failed;
        kv(d, t.config->topic + ".published", std::to_string(t.published));
        kv(d, t.config->topic + ".dropped", std::to_string(t.channel->dropped.load(std::memory_order_relaxed)));
      }
      d.level(dropped ? 1 : 0);
      d.message(dropped ? std::to_string(dropped) + " messages not published" : "ok");
      a.status().push_back(std::move(d));
    }
    if (serialize_cdr(a, buffer) && write(timing_writer, buffer)) ++timing_published;
  }

  // Drains every ring once; returns whether anything was there.
  bool drain_taps() {
    bool any = false;
    for (Tap& t : taps) {
      for (int n = 0; n < 256; ++n) {
        EnvelopeBase* e = t.channel->take();
        if (!e) break;
        any = true;
        publish(t, e);
        e->release();
      }
    }
    return any;
  }

  void run() {
    pthread_setname_np(pthread_self(), "al:dds");
    // Below every stage thread: taps never take a CPU from a stage.
    setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 10);
    const int64_t period = settings.timing_hz > 0 ? static_cast<int64_t>(std::llround(1e9 / settings.timing_hz)) : 0;
    int64_t next_timing = monotonic_now().ns + period;
    while (!stopping.load(std::memory_order_acquire)) {
      bool any = drain_taps();
      publish_events();
      const int64_t now = monotonic_now().ns;
      if (period > 0 && now >= next_timing) {
        publish_timing();
        next_timing = std::max(next_timing + period, now);
      }
      if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    for (Tap& t : taps) t.channel->close();
    while (drain_taps()) {
    }
    publish_events();
    publish_timing();
  }
};

DdsTaps::DdsTaps(Engine& engine, const DdsSettings& settings) : impl_(std::make_unique<Impl>(engine, settings)) {
  if (!impl_->open()) impl_->close();
}

DdsTaps::~DdsTaps() {
  stop();
  impl_->close();
}

bool DdsTaps::active() const { return impl_->participant != nullptr; }
const std::string& DdsTaps::warning() const { return impl_->warning; }

void DdsTaps::start() {
  if (!active() || impl_->started) return;
  impl_->started = true;
  impl_->thread = std::thread([this] { impl_->run(); });
}

void DdsTaps::stop() {
  if (!impl_->started || impl_->stopped) return;
  impl_->stopped = true;
  impl_->stopping.store(true, std::memory_order_release);
  impl_->thread.join();
  for (auto& t : impl_->taps) detach_channel(t.config->output->tap, t.channel.get());
}

void DdsTaps::event(const Event& e, const std::string& line) {
  if (!active()) return;
  Engine& engine = impl_->engine;
  alight_msgs::msg::TimingEvent m;
  const int64_t t = event_time(e);
  TapStamp st = tap_stamp(alight_tap_context{impl_->stamp_offset_ns, nullptr, nullptr}, Time{t});
  m.header().stamp().sec(st.sec);
  m.header().stamp().nanosec(st.nanosec);
  m.header().frame_id(engine.name);
  m.kind(event_kind_name(e.kind));
  m.stage(e.stage >= 0 ? engine.stages[e.stage]->name : "");
  m.run(e.run);
  m.t_s((t - engine.start_time.ns) * 1e-9);
  switch (e.kind) {
    case EventKind::kDeadlineMiss:
    case EventKind::kBudgetMiss:
      m.value(e.value * 1e-6);
      m.limit(e.limit * 1e-6);
      break;
    case EventKind::kOverrun:
      m.value(static_cast<double>(e.value));
      m.limit(e.limit * 1e-6);
      break;
    case EventKind::kDrop:
      m.value(static_cast<double>(e.value));
      m.limit(static_cast<double>(e.limit));
      break;
    default: break;
  }
  m.json(line);
  std::lock_guard<std::mutex> lock(impl_->events_mutex);
  if (impl_->pending_events.size() < 4096) impl_->pending_events.push_back(std::move(m));
  else ++impl_->events_failed;
}

std::string DdsTaps::report_json() const {
  nlohmann::ordered_json j;
  j["enabled"] = active();
  j["domain"] = impl_->settings.domain;
  j["transport"] = impl_->description;
  if (!impl_->warning.empty()) j["error"] = impl_->warning;
  nlohmann::ordered_json taps = nlohmann::ordered_json::array();
  for (auto& t : impl_->taps) {
    const TapConfig& c = *t.config;
    taps.push_back({{"topic", c.topic},
                    {"port", c.port},
                    {"type", c.output->type_name},
                    {"dds_type", t.dds_type},
                    {"qos", c.qos},
                    {"rate_hz", c.rate_hz ? nlohmann::ordered_json(*c.rate_hz) : nlohmann::ordered_json()},
                    {"queued", t.channel->queued.load()},
                    {"decimated", t.channel->decimated.load()},
                    {"dropped", t.channel->dropped.load()},
                    {"published", t.published},
                    {"skipped", t.skipped},
                    {"failed", t.failed}});
  }
  j["taps"] = taps;
  j["timing_published"] = impl_->timing_published;
  j["events_published"] = impl_->events_published;
  j["events_failed"] = impl_->events_failed;
  return j.dump();
}

std::string DdsTaps::summary_text() const {
  std::string s;
  if (!active()) return "DDS taps: off (" + impl_->warning + ")";
  char line[256];
  std::snprintf(line, sizeof line, "DDS taps on domain %d (%s):", impl_->settings.domain, impl_->description.c_str());
  s = line;
  size_t w = 5;
  for (auto& t : impl_->taps) w = std::max(w, t.config->topic.size());
  std::snprintf(line, sizeof line, "\n  %-*s %10s %10s %10s %8s", static_cast<int>(w), "topic", "published", "decimated",
                "dropped", "failed");
  s += line;
  for (auto& t : impl_->taps) {
    std::snprintf(line, sizeof line, "\n  %-*s %10" PRIu64 " %10" PRIu64 " %10" PRIu64 " %8" PRIu64, static_cast<int>(w),
                  t.config->topic.c_str(), t.published, t.channel->decimated.load(), t.channel->dropped.load(),
                  t.failed + t.skipped * 0);
    s += line;
    if (!t.failure.empty()) s += "  (" + t.failure + ")";
  }
  std::snprintf(line, sizeof line, "\n  timing statistics published %" PRIu64 " times on %s, %" PRIu64 " events on %s",
                impl_->timing_published, dds::kTimingTopic, impl_->events_published, dds::kEventsTopic);
  s += line;
  return s;
}

}  // namespace alight::detail
