// alight-ground: watch, record and replay a flight from a ground laptop (docs/ground.md).
// Needs no graph: it learns the topics and their schemas from the domain.

#include <alight/mcap.hpp>
#include "foxglove.hpp"
#include "ground.hpp"
#include "ros2.hpp"

#include "alight_msgs/msg/TypeSchema.h"

#include <alight/cli_checks.hpp>
#include <alight/tap.hpp>
#include <alight/version.hpp>

#include <CLI/CLI.hpp>
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cinttypes>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <thread>

namespace {

using namespace alight::ground;
namespace fdds = eprosima::fastdds::dds;
namespace mcap = alight::mcap;
using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

struct Common {
  int domain = 0;
  std::string profile;  // DDS: "loopback" or a Fast DDS XML profiles file
};

constexpr int kMaxDomain = 232;  // the largest id dds::create_participant takes

const char* kExitCodes =
    "Exit codes:\n"
    "  0  success\n"
    "  1  failed: DDS could not start, a file could not be read or written, echo's --count was not reached,\n"
    "     a replayed file was cut short or has messages on undefined channels (all said on stderr)\n"
    "  2  usage: the command line is wrong, or ROS_DOMAIN_ID is not a domain id\n"
    "\n--domain and --dds-profile may come before or after the command.\n";

/// The domain from ROS_DOMAIN_ID when --domain is not given: unset or empty, as ROS 2
/// reads it, leaves the default. False, with the reason, unless it is a domain id in
/// decimal digits alone.
bool domain_from_environment(int& domain, std::string& error) {
  const char* env = std::getenv("ROS_DOMAIN_ID");
  if (!env || !*env) return true;
  char* end = nullptr;
  errno = 0;
  const long v = std::isdigit(static_cast<unsigned char>(*env)) ? std::strtol(env, &end, 10) : -1;
  if (errno || v < 0 || *end || v > kMaxDomain) {
    error = std::string("ROS_DOMAIN_ID='") + env + "' is not a domain id (0 to " +
            std::to_string(kMaxDomain) + ")";
    return false;
  }
  domain = static_cast<int>(v);
  return true;
}

bool elapsed(Clock::time_point start, double seconds) {
  return seconds > 0 && Clock::now() - start >= std::chrono::duration<double>(seconds);
}

void sleep_ms(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

int open_or_fail(Ground& g, const Common& c) {
  if (auto err = g.open(c.domain, c.profile)) {
    std::fprintf(stderr, "alight-ground: %s\n", err->c_str());
    return 1;
  }
  return 0;
}

// ---- list ---------------------------------------------------------------------------------

int cmd_list(const Common& c, double wait_s, bool json) {
  Ground g;
  if (int rc = open_or_fail(g, c)) return rc;
  const auto start = Clock::now();
  while (!elapsed(start, wait_s) && !g_stop.load()) sleep_ms(50);
  auto topics = g.topics();
  if (json) {
    nlohmann::ordered_json a = nlohmann::ordered_json::array();
    for (auto& t : topics) {
      if (t.writers == 0) continue;
      auto s = g.schema(t.dds_type);
      a.push_back({{"topic", t.topic}, {"dds_type", t.dds_type}, {"schema", s ? s->schema_name : ""},
                   {"qos", t.qos}, {"writers", t.writers},
                   {"deadline_ms", t.deadline_ns ? nlohmann::ordered_json(t.deadline_ns * 1e-6) : nlohmann::ordered_json()}});
    }
    std::printf("%s\n", a.dump(2).c_str());
    return 0;
  }
  size_t w = 5;
  for (auto& t : topics) w = std::max(w, t.topic.size());
  std::printf("%-*s  %-45s %-9s %7s %s\n", static_cast<int>(w), "topic", "type", "qos", "writers", "deadline");
  int n = 0;
  for (auto& t : topics) {
    if (t.writers == 0) continue;
    ++n;
    auto s = g.schema(t.dds_type);
    std::string deadline = t.deadline_ns ? std::to_string(t.deadline_ns / 1'000'000) + " ms" : "-";
    std::printf("%-*s  %-45s %-9s %7d %s%s\n", static_cast<int>(w), t.topic.c_str(),
                (s ? s->schema_name : t.dds_type).c_str(), t.qos.c_str(), t.writers, deadline.c_str(),
                s || t.topic == alight::dds::kSchemaTopic ? "" : "  (no schema)");
  }
  if (n == 0) std::printf("(no topics on domain %d after %.1f s)\n", c.domain, wait_s);
  return 0;
}

// ---- echo ----------------------------------------------------------------------------------

struct Queue {
  std::mutex mutex;
  std::condition_variable cv;
  std::deque<Sample> samples;
  void push(Sample&& s) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (samples.size() > 100000) samples.pop_front();
      samples.push_back(std::move(s));
    }
    cv.notify_one();
  }
  std::vector<Sample> pop_all(int wait_ms) {
    std::unique_lock<std::mutex> lock(mutex);
    cv.wait_for(lock, std::chrono::milliseconds(wait_ms), [&] { return !samples.empty(); });
    std::vector<Sample> v(std::make_move_iterator(samples.begin()), std::make_move_iterator(samples.end()));
    samples.clear();
    return v;
  }
};

int cmd_echo(const Common& c, const std::string& topic, bool json, int64_t count, double timeout_s, size_t max_bytes) {
  Ground g;
  if (int rc = open_or_fail(g, c)) return rc;
  Queue q;
  g.subscribe({topic}, [&q](Sample&& s) { q.push(std::move(s)); });
  const auto start = Clock::now();
  int64_t printed = 0;
  std::deque<Sample> waiting;  // for their schema
  while (!g_stop.load() && (count <= 0 || printed < count)) {
    g.poll();
    for (Sample& s : q.pop_all(50)) waiting.push_back(std::move(s));
    while (!waiting.empty() && (count <= 0 || printed < count)) {
      Sample& s = waiting.front();
      auto schema = g.schema(s.dds_type);
      if (!schema && !elapsed(start, 2.0)) break;  // schemas arrive shortly after discovery
      nlohmann::ordered_json out;
      if (schema && schema->parsed) {
        try {
          out = schema->parsed->decode(schema->schema_name, s.data.data(), s.data.size(), max_bytes);
        } catch (const std::exception& e) {
          out = {{"error", std::string("cannot decode: ") + e.what()}};
        }
      } else {
        out = {{"bytes", s.data.size()}, {"type", s.dds_type},
               {"error", schema ? "schema does not parse: " + schema->problem : "no schema for this type"}};
      }
      if (json) {
        nlohmann::ordered_json line{{"topic", s.topic}, {"recv_ns", s.recv_ns}, {"source_ns", s.source_ns}, {"msg", out}};
        std::printf("%s\n", line.dump().c_str());
      } else {
        std::printf("--- %s (%s)\n%s\n", s.topic.c_str(), schema ? schema->schema_name.c_str() : s.dds_type.c_str(),
                    out.dump(2).c_str());
      }
      std::fflush(stdout);
      ++printed;
      waiting.pop_front();
    }
    if (timeout_s > 0 && elapsed(start, timeout_s)) break;
  }
  g.close();
  if (count > 0 && printed < count) {
    std::fprintf(stderr, "alight-ground echo: %" PRId64 " of %" PRId64 " samples of %s within %.1f s\n", printed, count,
                 topic.c_str(), timeout_s);
    return 1;
  }
  return 0;
}

// ---- stats ---------------------------------------------------------------------------------

struct TopicStats {
  uint64_t count = 0;
  int64_t first = 0, last = 0;
  std::vector<int64_t> intervals;  // [ns]
  std::vector<int64_t> latencies;  // [ns], wall-clock stamps only
  bool sim_stamps = false;
  bool has_stamps = false;
};

double quantile(std::vector<int64_t> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  size_t i = static_cast<size_t>(std::ceil(q * v.size()));
  return static_cast<double>(v[std::clamp<size_t>(i, 1, v.size()) - 1]);
}

nlohmann::ordered_json stats_json(const TopicStats& s, const TopicHealth& h) {
  nlohmann::ordered_json j;
  j["count"] = s.count;
  const double span = (s.last - s.first) * 1e-9;
  j["rate_hz"] = s.count > 1 && span > 0 ? (s.count - 1) / span : 0.0;
  const double median = quantile(s.intervals, 0.5);
  uint64_t gaps = 0;
  for (int64_t i : s.intervals)
    if (median > 0 && i > 3 * median) ++gaps;
  j["max_gap_ms"] = s.intervals.empty() ? 0.0 : *std::max_element(s.intervals.begin(), s.intervals.end()) * 1e-6;
  j["gaps"] = gaps;
  if (!s.latencies.empty()) {
    j["clock"] = "wall";
    j["latency_ms"] = {{"p50", quantile(s.latencies, 0.5) * 1e-6}, {"p99", quantile(s.latencies, 0.99) * 1e-6},
                       {"max", quantile(s.latencies, 1.0) * 1e-6}};
  } else {
    j["clock"] = s.sim_stamps ? "sim" : "none";
    j["latency_ms"] = nullptr;
  }
  j["deadline_missed"] = h.deadline_missed;
  j["liveliness_lost"] = h.liveliness_lost;
  return j;
}

int cmd_stats(const Common& c, std::vector<std::string> topics, double duration_s, double interval_s, bool json) {
  Ground g;
  if (int rc = open_or_fail(g, c)) return rc;
  Queue q;
  g.subscribe(std::set<std::string>(topics.begin(), topics.end()), [&q](Sample&& s) { q.push(std::move(s)); });
  std::map<std::string, TopicStats> stats;
  const auto start = Clock::now();
  auto next_print = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(interval_s));
  auto print = [&] {
    std::printf("%-28s %8s %9s %9s %6s %10s %10s %10s\n", "topic", "count", "rate/Hz", "maxgap/ms", "gaps", "lat p50/ms",
                "p99", "max");
    for (auto& [t, s] : stats) {
      auto j = stats_json(s, g.health(t));
      if (j["latency_ms"].is_null())
        std::printf("%-28s %8" PRIu64 " %9.2f %9.1f %6" PRIu64 " %10s\n", t.c_str(), s.count, j["rate_hz"].get<double>(),
                    j["max_gap_ms"].get<double>(), j["gaps"].get<uint64_t>(), s.sim_stamps ? "(sim clock)" : "-");
      else
        std::printf("%-28s %8" PRIu64 " %9.2f %9.1f %6" PRIu64 " %10.3f %10.3f %10.3f\n", t.c_str(), s.count,
                    j["rate_hz"].get<double>(), j["max_gap_ms"].get<double>(), j["gaps"].get<uint64_t>(),
                    j["latency_ms"]["p50"].get<double>(), j["latency_ms"]["p99"].get<double>(),
                    j["latency_ms"]["max"].get<double>());
    }
    std::printf("\n");
    std::fflush(stdout);
  };
  while (!g_stop.load() && !elapsed(start, duration_s)) {
    g.poll();
    for (Sample& s : q.pop_all(50)) {
      TopicStats& st = stats[s.topic];
      if (st.count) st.intervals.push_back(s.recv_ns - st.last);
      else st.first = s.recv_ns;
      st.last = s.recv_ns;
      ++st.count;
      if (auto schema = g.schema(s.dds_type); schema && schema->parsed) {
        if (auto stamp = schema->parsed->stamp_ns(schema->schema_name, s.data.data(), s.data.size())) {
          st.has_stamps = true;
          const int64_t lat = s.recv_ns - *stamp;
          // Sim runs stamp with run time from 0: not comparable with a wall clock.
          if (std::llabs(lat) < 86'400'000'000'000LL) st.latencies.push_back(lat);
          else st.sim_stamps = true;
        }
      }
    }
    if (!json && interval_s > 0 && Clock::now() >= next_print) {
      print();
      next_print += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(interval_s));
    }
  }
  if (json) {
    nlohmann::ordered_json out = nlohmann::ordered_json::object();
    for (auto& [t, s] : stats) out[t] = stats_json(s, g.health(t));
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    print();
  }
  g.close();
  return 0;
}

// ---- record --------------------------------------------------------------------------------

/// The MCAP profile of a recording: none (Foxglove's best: omgidl schemas, the IDL as
/// published) or ros2 (ros2msg schemas and offered_qos_profiles, for ROS 2's tools).
enum class RecordProfile { kNone, kRos2 };

int cmd_record(const Common& c, const std::string& file, std::vector<std::string> topics, double duration_s,
               const std::string& compression, RecordProfile profile) {
  const bool ros2 = profile == RecordProfile::kRos2;
  mcap::Writer w;
  if (auto err = w.open(file, compression == "none" ? "" : compression, ros2 ? "ros2" : "")) {
    std::fprintf(stderr, "alight-ground record: %s\n", err->c_str());
    return 1;
  }
  Ground g;
  if (int rc = open_or_fail(g, c)) return rc;
  Queue q;
  g.subscribe(std::set<std::string>(topics.begin(), topics.end()), [&q](Sample&& s) { q.push(std::move(s)); });
  std::map<std::string, uint16_t> schema_ids;   // by DDS type
  std::map<std::string, uint16_t> channel_ids;  // by topic
  std::map<std::string, uint32_t> sequences;
  std::map<std::string, std::deque<Sample>> pending;  // waiting for their schema
  std::map<std::string, TopicInfo> info_of;  // by topic
  auto add_schema = [&](const SchemaInfo& schema) {
    if (!ros2) return w.add_schema(schema.schema_name, "omgidl", schema.text);
    const Ros2Schema r = ros2_schema(schema);
    if (!r.note.empty())
      std::fprintf(stderr, "alight-ground record: %s recorded as ros2idl: %s\n", r.name.c_str(), r.note.c_str());
    return w.add_schema(r.name, r.encoding, r.data);
  };
  auto channel_for = [&](const Sample& s, bool schemaless_ok) -> uint16_t {
    if (auto it = channel_ids.find(s.topic); it != channel_ids.end()) return it->second;
    auto schema = g.schema(s.dds_type);
    if (!schema && !schemaless_ok) return 0;
    uint16_t sid = 0;
    if (schema) {
      auto it = schema_ids.find(s.dds_type);
      if (it == schema_ids.end()) it = schema_ids.emplace(s.dds_type, add_schema(*schema)).first;
      sid = it->second;
    } else if (ros2) {
      std::fprintf(stderr, "alight-ground record: %s recorded without a schema (none came in 5 s): ROS 2's "
                           "player needs its type installed\n", s.topic.c_str());
    }
    if (!info_of.count(s.topic))
      for (auto& t : g.topics()) info_of[t.topic] = t;
    const TopicInfo& t = info_of[s.topic];
    std::map<std::string, std::string> metadata{{"dds_type", s.dds_type}, {"qos", t.qos}};
    if (ros2) metadata["offered_qos_profiles"] = offered_qos_profiles(t.writer_qos);
    uint16_t id = w.add_channel(sid, ros2 ? ros2_topic_name(s.topic) : s.topic, "cdr", metadata);
    channel_ids[s.topic] = id;
    return id;
  };
  auto write = [&](Sample& s, uint16_t ch) {
    mcap::Message m;
    m.channel_id = ch;
    m.sequence = ++sequences[s.topic];
    m.log_time = static_cast<uint64_t>(s.recv_ns);
    m.publish_time = static_cast<uint64_t>(s.source_ns);
    m.data.assign(reinterpret_cast<const char*>(s.data.data()), s.data.size());
    w.write(m);
  };
  std::fprintf(stderr, "alight-ground record: recording %s to %s (Ctrl-C to stop)\n",
               topics.empty() ? "every topic" : "the topics named", file.c_str());
  const auto start = Clock::now();
  auto drain = [&](bool final) {
    for (auto& [topic, list] : pending) {
      while (!list.empty()) {
        uint16_t ch = channel_for(list.front(), final);
        if (!ch) break;
        write(list.front(), ch);
        list.pop_front();
      }
    }
  };
  while (!g_stop.load() && !elapsed(start, duration_s)) {
    g.poll();
    for (Sample& s : q.pop_all(50)) pending[s.topic].push_back(std::move(s));
    drain(elapsed(start, 5.0));  // after 5 s, a topic still without schema is recorded without one
  }
  g.close();
  for (Sample& s : q.pop_all(0)) pending[s.topic].push_back(std::move(s));
  drain(true);
  uint64_t n = w.message_count();
  if (auto err = w.close()) {
    std::fprintf(stderr, "alight-ground record: %s\n", err->c_str());
    return 1;
  }
  std::fprintf(stderr, "alight-ground record: %" PRIu64 " messages on %zu topics in %s\n", n, channel_ids.size(),
               file.c_str());
  return 0;
}

// ---- replay --------------------------------------------------------------------------------


/// Sleeps until `due`, in short steps that a stop signal ends.
void sleep_until_or_stopped(Clock::time_point due) {
  constexpr auto kStep = std::chrono::milliseconds(20);
  for (auto now = Clock::now(); now < due && !g_stop.load(); now = Clock::now())
    std::this_thread::sleep_for(std::min<Clock::duration>(due - now, kStep));
}

// A pause in a recording longer than this is replayed as kGapReplayed, with a
// warning: a log_time that jumps by years must not put the replay to sleep for them.
constexpr uint64_t kMaxGapNs = 60'000'000'000ull;
constexpr uint64_t kGapReplayedNs = 1'000'000'000ull;

int cmd_replay(const Common& c, const std::string& file, double rate, double start_delay_s) {
  mcap::Contents contents;
  if (auto err = mcap::read(file, contents)) {
    std::fprintf(stderr, "alight-ground replay: %s\n", err->c_str());
    return 1;
  }
  for (const std::string& w : contents.warnings) std::fprintf(stderr, "alight-ground replay: warning: %s\n", w.c_str());
  alight::dds::ParticipantSetup setup{c.domain, c.profile, "alight-ground replay"};
  std::string error, description;
  fdds::DomainParticipant* p = alight::dds::create_participant(setup, nullptr, error, description);
  if (!p) {
    std::fprintf(stderr, "alight-ground replay: %s\n", error.c_str());
    return 1;
  }
  fdds::Publisher* pub = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  std::map<std::string, bool> registered;
  auto writer = [&](const std::string& topic, const std::string& type, alight::dds::WriterOptions o) -> fdds::DataWriter* {
    if (!registered[type]) {
      fdds::TypeSupport ts(new alight::dds::RawType(type, 1024));
      ts.register_type(p);
      registered[type] = true;
    }
    fdds::Topic* t = p->create_topic(topic, type, fdds::TOPIC_QOS_DEFAULT);
    return t ? pub->create_datawriter(t, alight::dds::writer_qos(pub->get_default_datawriter_qos(), o)) : nullptr;
  };
  // The schemas again, so that a ground tool decodes the replay as it would the flight.
  alight::dds::WriterOptions sch{alight::dds::QosClass::kEvents, std::max<int>(1, static_cast<int>(contents.schemas.size())), std::nullopt};
  fdds::DataWriter* schema_writer = writer(alight::dds::kSchemaTopic, alight::ros2_dds_type_name("alight_msgs::msg::TypeSchema"), sch);
  std::map<uint16_t, fdds::DataWriter*> writers;
  std::map<uint16_t, std::string> dds_types;
  for (auto& [id, ch] : contents.channels) {
    if (ch.message_encoding != "cdr") continue;
    std::string type = ch.metadata.count("dds_type") ? ch.metadata.at("dds_type") : "";
    if (type.empty() && contents.schemas.count(ch.schema_id)) {
      // An IDL name, or a ROS 2 resource name (the ros2 profile: a bag of ROS 2's too).
      std::string name = contents.schemas[ch.schema_id].name;
      for (size_t at; (at = name.find('/')) != std::string::npos;) name.replace(at, 1, "::");
      type = alight::ros2_dds_type_name(name);
    }
    if (type.empty()) continue;
    dds_types[id] = type;
    alight::dds::WriterOptions o;
    o.qos = ch.metadata.count("qos") && ch.metadata.at("qos") == "events" ? alight::dds::QosClass::kEvents
                                                                          : alight::dds::QosClass::kTelemetry;
    writers[id] = writer(dds_topic_name(ch.topic), type, o);  // a ROS 2 name ("/x") goes as rt/x
  }
  std::vector<unsigned char> buf;
  std::set<std::string> not_idl;  // schemas the ground's decoder cannot take (ros2msg)
  for (auto& [id, ch] : contents.channels) {
    if (!contents.schemas.count(ch.schema_id) || !dds_types.count(id)) continue;
    const mcap::Schema& s = contents.schemas[ch.schema_id];
    if (s.encoding != "omgidl") {
      not_idl.insert(s.name + " (" + s.encoding + ")");
      continue;
    }
    alight_msgs::msg::TypeSchema ts;
    ts.dds_type(dds_types[id]);
    ts.schema_name(s.name);
    ts.encoding(s.encoding);
    ts.text(s.data);
    alight::dds::RawSample raw;
    if (schema_writer && alight::dds::serialize_cdr(ts, buf)) {
      raw.view = buf.data();
      raw.view_size = buf.size();
      schema_writer->write(&raw);
    }
  }
  for (const std::string& n : not_idl)
    std::fprintf(stderr, "alight-ground replay: note: the schema of %s is not OMG IDL and is not published on %s: "
                         "ROS 2 tools decode its samples, alight-ground does not\n", n.c_str(), alight::dds::kSchemaTopic);
  std::sort(contents.messages.begin(), contents.messages.end(),
            [](const mcap::Message& a, const mcap::Message& b) { return a.log_time < b.log_time; });
  std::fprintf(stderr, "alight-ground replay: %zu messages on %zu topics from %s\n", contents.messages.size(),
               writers.size(), file.c_str());
  // Let subscribers discover the writers before the first sample.
  sleep_until_or_stopped(Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(start_delay_s)));
  uint64_t sent = 0, unsendable = 0, gaps_cut = 0;
  std::map<uint16_t, uint64_t> undefined;  // messages by channel id the file does not define
  if (!contents.messages.empty()) {
    const auto t0 = Clock::now();
    uint64_t last = contents.messages.front().log_time, at_ns = 0;  // recording time, gaps cut
    for (const mcap::Message& m : contents.messages) {
      if (g_stop.load()) break;
      const uint64_t gap = m.log_time - last;
      last = m.log_time;
      if (gap > kMaxGapNs) {
        if (gaps_cut++ == 0)
          std::fprintf(stderr, "alight-ground replay: warning: the recording pauses %s s before message %" PRIu32
                               " of channel %u; pauses over %s s are replayed as %s s\n",
                       alight::short_number(gap * 1e-9).c_str(), m.sequence, m.channel_id,
                       alight::short_number(kMaxGapNs * 1e-9).c_str(), alight::short_number(kGapReplayedNs * 1e-9).c_str());
        at_ns += kGapReplayedNs;
      } else {
        at_ns += gap;
      }
      auto it = writers.find(m.channel_id);
      if (it == writers.end()) {
        ++(contents.channels.count(m.channel_id) ? unsendable : undefined[m.channel_id]);
        continue;
      }
      if (!it->second) {
        ++unsendable;
        continue;
      }
      sleep_until_or_stopped(t0 + std::chrono::nanoseconds(static_cast<int64_t>(static_cast<double>(at_ns) / rate)));
      if (g_stop.load()) break;
      alight::dds::RawSample raw;
      raw.view = reinterpret_cast<const unsigned char*>(m.data.data());
      raw.view_size = m.data.size();
      if (it->second->write(&raw)) ++sent;
    }
  }
  sleep_ms(200);  // let the last samples (and reliable resends) go out
  alight::dds::delete_participant(p);
  std::fprintf(stderr, "alight-ground replay: sent %" PRIu64 " messages\n", sent);
  if (gaps_cut > 1) std::fprintf(stderr, "alight-ground replay: warning: %" PRIu64 " pauses were cut\n", gaps_cut);
  for (const auto& [channel, n] : undefined)
    std::fprintf(stderr, "alight-ground replay: warning: %" PRIu64 " messages on channel %u, which the file does not "
                         "define, were not sent\n", n, channel);
  if (unsendable)
    std::fprintf(stderr, "alight-ground replay: warning: %" PRIu64 " messages on channels that are not CDR or have no "
                         "DDS type were not sent\n", unsendable);
  return contents.warnings.empty() && undefined.empty() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"alight-ground: watch, record and replay a flight's DDS topics from a ground station (docs/ground.md)"};
  app.set_version_flag("--version", std::string("alight-ground ") + ALIGHT_VERSION);
  app.require_subcommand(1);
  using alight::within;
  const alight::Bounds kSeconds = alight::Bounds::closed(0, alight::kMaxSeconds);  // 0: no limit
  // Inherited by every command: the options below are taken after the command too, and
  // every --help ends with the exit codes.
  app.fallthrough();
  app.footer(std::string("\n") + kExitCodes);
  Common c;
  auto* domain = app.add_option("--domain", c.domain, "DDS domain id (default: ROS_DOMAIN_ID, else 0)")
                     ->check(CLI::Range(0, kMaxDomain));
  app.add_option("--dds-profile", c.profile,
                 "loopback, or a Fast DDS XML profiles file (default: FASTRTPS_DEFAULT_PROFILES_FILE, else loopback)");

  auto* list = app.add_subcommand("list", "Topics on the domain, with their types and QoS");
  double wait_s = 2.0;
  bool json = false;
  list->add_option("--wait", wait_s, "Seconds of discovery before listing (default 2)")->check(within(kSeconds));
  list->add_flag("--json", json, "As JSON");

  auto* echo = app.add_subcommand("echo", "Print the samples of a topic, decoded with its schema");
  std::string topic;
  int64_t count = 0;
  double timeout_s = 0;
  size_t max_bytes = 64;
  echo->add_option("topic", topic, "Topic, e.g. rt/landing/nav_state")->required();
  echo->add_flag("--json", json, "One JSON object a line");
  echo->add_option("--count", count, "Stop after N samples");
  echo->add_option("--timeout", timeout_s, "Give up after S seconds (exit 1 if --count was not reached)")
      ->check(within(kSeconds));
  echo->add_option("--max-bytes", max_bytes, "Print byte arrays up to this length, summarise longer ones (default 64)");

  auto* stats = app.add_subcommand("stats", "Per topic: rate, gaps, and latency from the message stamps to reception");
  std::vector<std::string> topics;
  double duration_s = 0, interval_s = 1.0;
  stats->add_option("topics", topics, "Topics (default: all)");
  stats->add_option("--duration", duration_s, "Seconds to measure (default: until Ctrl-C)")->check(within(kSeconds));
  stats->add_option("--interval", interval_s, "Seconds between printed tables (default 1)")->check(within(kSeconds));
  stats->add_flag("--json", json, "One JSON object at the end");

  auto* record = app.add_subcommand("record", "Record topics to an MCAP file (opens in Foxglove)");
  std::string file, compression = "zstd";
  record->add_option("file", file, "MCAP file to write")->required();
  record->add_option("topics", topics, "Topics (default: all)");
  record->add_option("--duration", duration_s, "Seconds to record (default: until Ctrl-C)")->check(within(kSeconds));
  record->add_option("--compression", compression, "zstd (default) or none")->check(CLI::IsMember({"zstd", "none"}));
  std::string record_profile = "none";
  record->add_option("--profile", record_profile,
                     "MCAP profile: none (default: OMG IDL schemas, what Foxglove reads best) or ros2 (ros2msg "
                     "schemas and offered_qos_profiles, for ROS 2's bag tools)")
      ->check(CLI::IsMember({"none", "ros2"}));

  auto* replay = app.add_subcommand("replay", "Publish an MCAP recording again, with its original timing");
  double rate = 1.0, start_delay_s = 1.0;
  replay->add_option("file", file, "MCAP file")->required();
  replay->add_option("--rate", rate, "Speed factor (default 1)")->check(within(alight::Bounds::closed(1e-3, 1e3)));
  replay->add_option("--start-delay", start_delay_s, "Seconds for subscribers to discover the writers (default 1)")
      ->check(within(alight::Bounds::closed(0, 3600)));

  auto* fox = app.add_subcommand("foxglove", "Relay the live topics to Foxglove (WebSocket, foxglove.websocket.v1)");
  FoxgloveOptions fo;
  fox->add_option("--port", fo.port, "TCP port (default 8765; 0: any free port)");
  fox->add_option("--address", fo.address, "Address to listen on (default 127.0.0.1)");
  fox->add_option("--duration", fo.duration_s, "Seconds to run (default: until Ctrl-C)")->check(within(kSeconds));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (domain->count() == 0) {
    std::string error;
    if (!domain_from_environment(c.domain, error)) {
      std::fprintf(stderr, "alight-ground: %s\n", error.c_str());
      return 2;
    }
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (*list) return cmd_list(c, wait_s, json);
  if (*echo) return cmd_echo(c, topic, json, count, timeout_s, max_bytes);
  if (*stats) return cmd_stats(c, topics, duration_s, interval_s, json);
  if (*record)
    return cmd_record(c, file, topics, duration_s, compression,
                      record_profile == "ros2" ? RecordProfile::kRos2 : RecordProfile::kNone);
  if (*replay) return cmd_replay(c, file, rate, start_delay_s);
  if (*fox) {
    Ground g;
    if (int rc = open_or_fail(g, c)) return rc;
    return run_foxglove(g, fo, g_stop);
  }
  return 2;
}
