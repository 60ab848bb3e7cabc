#include "recorder.hpp"

#include "monitor_output.hpp"
#include "schedulers.hpp"
#include "tap_channel.hpp"

#include <alight/mcap.hpp>
#include <alight/version.hpp>

#include <nlohmann/json.hpp>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cinttypes>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <thread>

namespace alight::detail {

namespace {

constexpr size_t kMaxMessage = 256u << 20;  // a codec asking for more is broken [bytes]
constexpr size_t kMaxPendingEvents = 4096;  // timing events waiting for the writer
constexpr int kDrainBatch = 256;            // messages a port between other duties
constexpr const char* kEventsTopic = "alight/events";

double thread_cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + t.tv_nsec * 1e-9;
}

}  // namespace

std::string rolled_file_name(const std::string& first, int index) {
  if (index <= 1) return first;
  std::filesystem::path p(first);
  std::filesystem::path name =
      p.stem().string() + "-" + std::to_string(index) + p.extension().string();
  return (p.parent_path() / name).string();
}

struct Recorder::Impl {
  struct Port {
    const RecordPort* config = nullptr;
    std::unique_ptr<TapChannel> channel;
    size_t value_offset = 0;  // of the message in its envelope
    int64_t delivery_ns =
        0;  // sim: from the send to its readers (the stage's sim_exec and sim_latency)
    uint16_t channel_id = 0;  // the same in every file: channels are added in port order
    uint16_t view_id = 0;     // of its Foxglove view (0: none)
    alight_tap_context view_context{};
    uint64_t written = 0, failed = 0, lost = 0;  // the thread's
  };

  Engine& engine;
  const RecordConfig& config;
  const ClockKind clock;
  const int64_t stamp_offset_ns;
  std::vector<Port> ports;
  std::unique_ptr<mcap::Writer> writer;  // of the current file
  uint16_t events_channel = 0;
  std::string error;    // the first file could not be opened
  std::string stopped;  // why the recording ended before the run did
  std::vector<std::string> files;
  uint64_t bytes_closed = 0;  // of the files already closed
  int64_t file_start_ns = INT64_MIN;
  uint64_t messages = 0, events_written = 0, events_lost = 0;
  double cpu_s = 0;

  std::thread thread;
  Time run_started, run_ended;  // set before `stopping`
  std::atomic<bool> stopping{false};
  bool started = false, finished = false;
  std::mutex events_mutex;
  std::vector<std::pair<int64_t, std::string>> pending_events;
  std::vector<unsigned char> buffer;

  Impl(Engine& e, ClockKind c)
      : engine(e),
        config(e.record),
        clock(c),
        stamp_offset_ns(c == ClockKind::kRealtime ? realtime_minus_monotonic() : 0) {
    for (const RecordPort& p : config.ports) {
      Port port;
      port.config = &p;
      const size_t align = p.output->type.align;
      port.value_offset = (sizeof(EnvelopeBase) + align - 1) / align * align;
      if (clock == ClockKind::kSim)
        port.delivery_ns = p.output->stage->sim_exec.count() + p.output->stage->sim_latency.count();
      port.channel = std::make_unique<TapChannel>(config.queue, 0, clock == ClockKind::kSim);
      ports.push_back(std::move(port));
    }
  }

  std::map<std::string, std::string> run_metadata(int index) const {
    return {{"graph", engine.name},
            {"graph_file", engine.file},
            {"clock", clock == ClockKind::kSim ? "sim" : "realtime"},
            {"seed", std::to_string(engine.seed)},
            {"start_time_ns", std::to_string(engine.start_time.ns)},
            {"stamp_offset_ns", std::to_string(stamp_offset_ns)},
            {"file_index", std::to_string(index)},
            {"version", ALIGHT_VERSION}};
  }

  std::optional<std::string> open_file(int index) {
    const std::string path = rolled_file_name(config.path, index);
    writer = std::make_unique<mcap::Writer>();
    if (auto err = writer->open(path, config.compression, "", config.chunk_kb * 1024,
                                "alight " ALIGHT_VERSION))
      return "recording: " + *err;
    files.push_back(path);
    writer->add_metadata(kRunMetadata, run_metadata(index));
    std::map<std::string, uint16_t> schemas;  // by message type
    for (Port& p : ports) {
      const alight_record_codec& c = *p.config->codec;
      auto [it, added] = schemas.emplace(c.message_type, 0);
      if (added) it->second = writer->add_schema(c.message_type, kLayoutEncoding, c.layout);
      p.channel_id = writer->add_channel(it->second, p.config->port, kRecordEncoding,
                                         {{"type", c.message_type},
                                          {"plugin", p.config->codec_plugin},
                                          {"stage", p.config->output->stage->name},
                                          {"stage_type", p.config->output->stage->type},
                                          {"source", p.config->source ? "true" : "false"}});
    }
    for (Port& p : ports) {
      const alight_tap_codec* v = p.config->view;
      if (!v) continue;
      // The tap codec's ROS type under the topic ROS would give it: Foxglove shows an Image as an
      // image.
      auto [it, added] = schemas.emplace(v->schema_name, 0);
      if (added) it->second = writer->add_schema(v->schema_name, "omgidl", v->schema_idl);
      std::string topic = "/" + p.config->port;
      std::replace(topic.begin(), topic.end(), '.', '/');
      p.view_id = writer->add_channel(it->second, topic, "cdr", {{"view_of", p.config->port}});
      p.view_context =
          alight_tap_context{stamp_offset_ns, engine.name.c_str(), p.config->port.c_str()};
    }
    const uint16_t events_schema = writer->add_schema(
        "alight.TimingEvent", "jsonschema", R"({"type":"object","description":"docs/runtime.md"})");
    events_channel = writer->add_channel(events_schema, kEventsTopic, "json", {});
    return std::nullopt;
  }

  bool open() {
    if (auto err = open_file(1)) {
      error = *err;
      return false;
    }
    return true;
  }

  void end_recording(const std::string& why) {
    if (!stopped.empty()) return;
    stopped = why + "; the recording stopped after " + std::to_string(messages) +
              " messages, the run goes on";
    std::fprintf(stderr, "alight: warning: %s\n", stopped.c_str());
    close_file();  // what it can still write; the file reads up to its last whole chunk
  }

  std::optional<std::string> close_file() {
    if (!writer) return std::nullopt;
    bytes_closed += writer->bytes();
    auto err = writer->close();
    writer.reset();
    return err;
  }

  void roll_if_due(int64_t sent_ns) {
    if (file_start_ns == INT64_MIN) file_start_ns = sent_ns;
    const bool by_size =
        config.max_mb > 0 && writer->bytes() + writer->pending_bytes() >= config.max_mb * 1e6;
    const bool by_time =
        config.max_s > 0 && sent_ns - file_start_ns >= static_cast<int64_t>(config.max_s * 1e9);
    if (!by_size && !by_time) return;
    if (auto err = close_file()) {
      end_recording("recording: " + *err);
      return;
    }
    file_start_ns = sent_ns;
    if (auto err = open_file(static_cast<int>(files.size()) + 1)) end_recording(*err);
  }

  void write(Port& p, EnvelopeBase* e, int64_t sent_ns) {
    if (!stopped.empty()) {
      ++p.lost;
      return;
    }
    roll_if_due(sent_ns);
    if (!stopped.empty()) {
      ++p.lost;
      return;
    }
    const char* value = reinterpret_cast<const char*>(e) + p.value_offset;
    if (buffer.size() < 4096) buffer.resize(4096);
    size_t n = p.config->codec->encode(value, buffer.data(), buffer.size());
    if (n > buffer.size() && n <= kMaxMessage) {
      buffer.resize(n);
      n = p.config->codec->encode(value, buffer.data(), buffer.size());
    }
    if (n == 0 || n > buffer.size()) {
      ++p.failed;
      return;
    }
    mcap::Message m;
    m.channel_id = p.channel_id;
    m.sequence = static_cast<uint32_t>(e->header->seq);
    m.log_time = static_cast<uint64_t>(sent_ns + p.delivery_ns + stamp_offset_ns);
    m.publish_time = static_cast<uint64_t>(sent_ns + stamp_offset_ns);
    m.data.assign(reinterpret_cast<const char*>(buffer.data()), n);
    writer->write(m);
    ++p.written, ++messages;
    if (p.view_id) write_view(p, value, m);
    if (writer->failed()) end_recording("recording: " + writer->error());
  }

  /// The message as its tap codec publishes it (CDR of its ROS type), beside the lossless copy.
  void write_view(const Port& p, const char* value, mcap::Message& m) {
    const alight_tap_codec& v = *p.config->view;
    size_t n = v.serialize(value, &p.view_context, buffer.data(), buffer.size());
    if (n > buffer.size() && n <= kMaxMessage) {
      buffer.resize(n);
      n = v.serialize(value, &p.view_context, buffer.data(), buffer.size());
    }
    if (n == 0 || n > buffer.size()) return;  // nothing to show for this one (an invalid pose)
    m.channel_id = p.view_id;
    m.data.assign(reinterpret_cast<const char*>(buffer.data()), n);
    writer->write(m);
  }

  bool drain_ports() {
    bool any = false;
    for (Port& p : ports) {
      for (int n = 0; n < kDrainBatch; ++n) {
        int64_t sent_ns = 0;
        EnvelopeBase* e = p.channel->take(&sent_ns);
        if (!e) break;
        any = true;
        write(p, e, sent_ns);
        e->release();
      }
    }
    return any;
  }

  void write_events() {
    std::vector<std::pair<int64_t, std::string>> batch;
    {
      std::lock_guard<std::mutex> lock(events_mutex);
      batch.swap(pending_events);
    }
    for (auto& [t, line] : batch) {
      if (!stopped.empty()) {
        ++events_lost;
        continue;
      }
      mcap::Message m;
      m.channel_id = events_channel;
      m.log_time = m.publish_time = static_cast<uint64_t>(t + stamp_offset_ns);
      m.data = line;
      writer->write(m);
      ++events_written;
    }
  }

  void run() {
    pthread_setname_np(pthread_self(), "al:record");
    // Below every stage thread in realtime: the recorder never takes a CPU from a stage. In sim
    // the stages wait for it when its rings are full: it runs as they do.
    if (clock == ClockKind::kRealtime)
      setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), config.nice);
    const auto flush_period = std::chrono::nanoseconds(static_cast<int64_t>(config.flush_s * 1e9));
    auto next_flush = std::chrono::steady_clock::now() + flush_period;
    while (!stopping.load(std::memory_order_acquire)) {
      const bool any = drain_ports();
      write_events();
      if (std::chrono::steady_clock::now() >= next_flush) {
        if (stopped.empty()) writer->flush();
        if (stopped.empty() && writer->failed()) end_recording("recording: " + writer->error());
        next_flush = std::chrono::steady_clock::now() + flush_period;
      }
      if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    for (Port& p : ports) p.channel->close();
    while (drain_ports()) {
    }
    write_events();
    if (stopped.empty()) {
      // Where the run ended, for a replay's duration (a killed run's file has no such record).
      writer->add_metadata(kEndMetadata, {{"start_time_ns", std::to_string(run_started.ns)},
                                          {"end_time_ns", std::to_string(run_ended.ns)}});
      if (auto err = close_file()) end_recording("recording: " + *err);
    }
    cpu_s = thread_cpu_seconds();
  }
};

Recorder::Recorder(Engine& engine, ClockKind clock) : impl_(std::make_unique<Impl>(engine, clock)) {
  impl_->open();
}

Recorder::~Recorder() {
  stop(impl_->engine.start_time, impl_->engine.start_time);
}

const std::string& Recorder::error() const {
  return impl_->error;
}

void Recorder::start() {
  if (!impl_->error.empty() || impl_->started) return;
  impl_->started = true;
  for (auto& p : impl_->ports) attach_channel(p.config->output->tap, p.channel.get());
  impl_->thread = std::thread([this] { impl_->run(); });
}

void Recorder::stop(Time started, Time ended) {
  if (!impl_->started || impl_->finished) return;
  impl_->run_started = started, impl_->run_ended = ended;
  impl_->stopping.store(true, std::memory_order_release);
  impl_->thread.join();
  impl_->finished = true;
  for (auto& p : impl_->ports) detach_channel(p.config->output->tap, p.channel.get());
}

void Recorder::event(const Event& e, const std::string& line) {
  std::lock_guard<std::mutex> lock(impl_->events_mutex);
  if (impl_->pending_events.size() < kMaxPendingEvents)
    impl_->pending_events.emplace_back(event_time(e), line);
  else
    ++impl_->events_lost;
}

std::string Recorder::report_json() const {
  const Impl& r = *impl_;
  nlohmann::ordered_json j;
  j["files"] = r.files;
  j["compression"] = r.config.compression.empty() ? "none" : r.config.compression;
  j["bytes"] = r.bytes_closed;
  j["messages"] = r.messages;
  j["events"] = r.events_written;
  j["events_lost"] = r.events_lost;
  j["cpu_s"] = r.cpu_s;
  if (!r.stopped.empty()) j["stopped"] = r.stopped;
  nlohmann::ordered_json ports = nlohmann::ordered_json::array();
  for (const auto& p : r.ports)
    ports.push_back({{"port", p.config->port},
                     {"type", p.config->output->type_name},
                     {"queued", p.channel->queued.load()},
                     {"dropped", p.channel->dropped.load()},
                     {"written", p.written},
                     {"failed", p.failed},
                     {"lost", p.lost}});
  j["ports"] = ports;
  return j.dump();
}

std::string Recorder::summary_text() const {
  const Impl& r = *impl_;
  char line[256];
  std::snprintf(line, sizeof line,
                "Recording %s (%zu file%s, %.2f MB, %" PRIu64 " messages, %" PRIu64
                " timing events; recorder thread CPU %.3f s):",
                r.config.path.c_str(), r.files.size(), r.files.size() == 1 ? "" : "s",
                r.bytes_closed * 1e-6, r.messages, r.events_written, r.cpu_s);
  std::string s = line;
  size_t w = 4;
  for (auto& p : r.ports) w = std::max(w, p.config->port.size());
  std::snprintf(line, sizeof line, "\n  %-*s %10s %10s %8s %8s", static_cast<int>(w), "port",
                "written", "dropped", "failed", "lost");
  s += line;
  for (auto& p : r.ports) {
    std::snprintf(line, sizeof line, "\n  %-*s %10" PRIu64 " %10" PRIu64 " %8" PRIu64 " %8" PRIu64,
                  static_cast<int>(w), p.config->port.c_str(), p.written, p.channel->dropped.load(),
                  p.failed, p.lost);
    s += line;
  }
  if (!r.stopped.empty()) s += "\n  " + r.stopped;
  return s;
}

}  // namespace alight::detail
