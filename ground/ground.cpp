#include "ground.hpp"

#include "alight_msgs/msg/TypeSchema.h"

#include <alight/tap.hpp>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <time.h>

#include <cstdio>

namespace alight::ground {

namespace fdds = eprosima::fastdds::dds;

int64_t wall_ns() {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

struct Ground::Reader final : public fdds::DataReaderListener {
  Ground* ground = nullptr;
  std::string topic, dds_type;
  bool schema_reader = false;
  fdds::Topic* dds_topic = nullptr;
  fdds::DataReader* reader = nullptr;
  int64_t last_warning_ns = 0;
  bool lost = false;

  void on_data_available(fdds::DataReader* r) override {
    dds::RawSample raw;
    fdds::SampleInfo info;
    while (r->take_next_sample(&raw, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (schema_reader) {
        ground->schema_sample(raw.bytes);
        continue;
      }
      Sample s;
      s.topic = topic;
      s.dds_type = dds_type;
      s.data = std::move(raw.bytes);
      s.recv_ns = wall_ns();
      s.source_ns = info.source_timestamp.to_ns();
      if (ground->on_sample_) ground->on_sample_(std::move(s));
    }
  }

  void on_requested_deadline_missed(fdds::DataReader*, const fdds::RequestedDeadlineMissedStatus& st) override {
    {
      std::lock_guard<std::mutex> lock(ground->mutex_);
      ground->health_[topic].deadline_missed += st.total_count_change;
    }
    const int64_t now = wall_ns();
    if (now - last_warning_ns > 5'000'000'000) {
      last_warning_ns = now;
      std::fprintf(stderr, "alight-ground: %s: no sample within its deadline (a stalled stage?)\n", topic.c_str());
    }
  }

  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& st) override {
    if (st.not_alive_count_change > 0) {
      {
        std::lock_guard<std::mutex> lock(ground->mutex_);
        ground->health_[topic].liveliness_lost += static_cast<uint64_t>(st.not_alive_count_change);
      }
      lost = true;
      std::fprintf(stderr, "alight-ground: %s: its writer lost liveliness (vehicle process dead or link down)\n",
                   topic.c_str());
    } else if (st.alive_count_change > 0 && lost) {
      lost = false;
      std::fprintf(stderr, "alight-ground: %s: its writer is alive again\n", topic.c_str());
    }
  }
};

Ground::Ground() = default;
Ground::~Ground() { close(); }

std::optional<std::string> Ground::open(int domain, const std::string& profile) {
  dds::ParticipantSetup setup;
  setup.domain = domain;
  setup.profile = profile;
  setup.name = "alight-ground";
  std::string error, description;
  participant_ = dds::create_participant(setup, this, error, description);
  if (!participant_) return error;
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (!subscriber_) return std::string("cannot create a DDS subscriber");
  // The schemas of the vehicle's types: reliable and transient local, so that they
  // arrive whenever we join.
  const std::string type = ros2_dds_type_name("alight_msgs::msg::TypeSchema");
  if (!ensure_type(type)) return std::string("cannot register the schema type");
  auto r = std::make_unique<Reader>();
  r->ground = this;
  r->topic = dds::kSchemaTopic;
  r->dds_type = type;
  r->schema_reader = true;
  r->dds_topic = participant_->create_topic(dds::kSchemaTopic, type, fdds::TOPIC_QOS_DEFAULT);
  dds::WriterQosInfo w;
  w.reliable = true;
  w.transient_local = true;
  fdds::DataReaderQos q = dds::reader_qos_for(subscriber_->get_default_datareader_qos(), w, 256);
  r->reader = subscriber_->create_datareader(r->dds_topic, q, r.get());
  if (!r->reader) return std::string("cannot create the schema reader");
  readers_.push_back(std::move(r));
  return std::nullopt;
}

void Ground::close() {
  if (!participant_) return;
  for (auto& r : readers_)
    if (r->reader) r->reader->set_listener(nullptr);
  dds::delete_participant(participant_);
  participant_ = nullptr;
  readers_.clear();
}

bool Ground::ensure_type(const std::string& dds_type) {
  if (registered_types_.count(dds_type)) return true;
  fdds::TypeSupport ts(new dds::RawType(dds_type, 1024));
  if (ts.register_type(participant_) != ReturnCode_t::RETCODE_OK) return false;
  registered_types_.insert(dds_type);
  return true;
}

void Ground::on_publisher_discovery(fdds::DomainParticipant* p, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
  const auto& d = info.info;
  if (p && d.guid().guidPrefix == p->guid().guidPrefix) return;  // our own writers (replay)
  const std::string topic = d.topicName().to_string();
  std::lock_guard<std::mutex> lock(mutex_);
  TopicInfo& t = topics_[topic];
  t.topic = topic;
  if (info.status == Status::DISCOVERED_WRITER) {
    if (t.writers == 0) {
      t.dds_type = d.typeName().to_string();
      dds::WriterQosInfo q = dds::writer_qos_info(d);
      writer_qos_[topic] = q;
      t.qos = q.qos_class();
      t.writer_qos = q;
      t.deadline_ns = q.deadline == eprosima::fastrtps::c_TimeInfinite ? 0 : q.deadline.to_ns();
    }
    ++t.writers;
  } else if (info.status == Status::REMOVED_WRITER) {
    if (t.writers > 0) --t.writers;
  }
}

void Ground::schema_sample(const std::vector<unsigned char>& data) {
  alight_msgs::msg::TypeSchema ts;
  try {
    eprosima::fastcdr::FastBuffer fb(reinterpret_cast<char*>(const_cast<unsigned char*>(data.data())), data.size());
    eprosima::fastcdr::Cdr cdr(fb, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
    cdr.read_encapsulation();
    ts.deserialize(cdr);
  } catch (...) {
    std::fprintf(stderr, "alight-ground: a malformed sample on %s\n", dds::kSchemaTopic);
    return;
  }
  SchemaInfo s;
  s.schema_name = ts.schema_name();
  s.encoding = ts.encoding();
  s.text = ts.text();
  auto parsed = std::make_shared<IdlSchema>();
  if (auto err = parsed->parse(s.text)) s.problem = *err;
  else if (!parsed->find(s.schema_name)) s.problem = "the schema does not define " + s.schema_name;
  else s.parsed = parsed;
  std::lock_guard<std::mutex> lock(mutex_);
  schemas_[ts.dds_type()] = std::move(s);
}

void Ground::subscribe(std::set<std::string> topics, std::function<void(Sample&&)> on_sample) {
  std::lock_guard<std::mutex> lock(mutex_);
  wanted_ = std::move(topics);
  on_sample_ = std::move(on_sample);
  subscribing_ = true;
}

void Ground::poll() {
  std::vector<std::pair<TopicInfo, dds::WriterQosInfo>> todo;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!subscribing_) return;
    for (auto& [name, t] : topics_) {
      if (t.subscribed || t.writers == 0 || name == dds::kSchemaTopic) continue;
      if (!wanted_.empty() && !wanted_.count(name)) continue;
      t.subscribed = true;
      todo.emplace_back(t, writer_qos_[name]);
    }
  }
  for (auto& [t, w] : todo) {
    if (!ensure_type(t.dds_type)) {
      std::fprintf(stderr, "alight-ground: %s: cannot use type %s\n", t.topic.c_str(), t.dds_type.c_str());
      continue;
    }
    auto r = std::make_unique<Reader>();
    r->ground = this;
    r->topic = t.topic;
    r->dds_type = t.dds_type;
    r->dds_topic = participant_->create_topic(t.topic, t.dds_type, fdds::TOPIC_QOS_DEFAULT);
    if (!r->dds_topic) {
      std::fprintf(stderr, "alight-ground: %s: cannot create the topic\n", t.topic.c_str());
      continue;
    }
    fdds::DataReaderQos q = dds::reader_qos_for(subscriber_->get_default_datareader_qos(), w, w.reliable ? 64 : 16);
    r->reader = subscriber_->create_datareader(r->dds_topic, q, r.get(), fdds::StatusMask::all());
    if (!r->reader) {
      std::fprintf(stderr, "alight-ground: %s: cannot create a reader\n", t.topic.c_str());
      continue;
    }
    readers_.push_back(std::move(r));
  }
}

std::vector<TopicInfo> Ground::topics() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<TopicInfo> v;
  for (auto& [n, t] : topics_) v.push_back(t);
  return v;
}

std::optional<SchemaInfo> Ground::schema(const std::string& dds_type) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = schemas_.find(dds_type);
  if (it == schemas_.end()) return std::nullopt;
  return it->second;
}

std::map<std::string, SchemaInfo> Ground::schemas() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return schemas_;
}

TopicHealth Ground::health(const std::string& topic) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = health_.find(topic);
  return it == health_.end() ? TopicHealth{} : it->second;
}

}  // namespace alight::ground
