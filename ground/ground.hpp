#pragma once
// The ground side of DDS: one participant that discovers the topics on the domain,
// learns their schemas from rt/alight/schema, subscribes to the topics asked for
// with each writer's own QoS, and hands every sample to a callback. It only ever
// reads: nothing here writes to the vehicle (replay has its own writers).

#include "idl.hpp"

#include "dds_common.hpp"

#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace alight::ground {

/// Wall-clock time [ns since the Unix epoch].
int64_t wall_ns();

struct SchemaInfo {
  std::string schema_name;  // "sensor_msgs::msg::Imu"
  std::string encoding;     // "omgidl"
  std::string text;
  std::shared_ptr<IdlSchema> parsed;  // nullptr when the text does not parse
  std::string problem;
};

struct TopicInfo {
  std::string topic, dds_type, qos;  // qos: "telemetry" or "events"
  int writers = 0;
  int64_t deadline_ns = 0;  // offered by the writer; 0 = none
  dds::WriterQosInfo writer_qos;  // of the first writer discovered
  bool subscribed = false;
};

struct Sample {
  std::string topic, dds_type;
  std::vector<unsigned char> data;  // CDR with encapsulation
  int64_t recv_ns = 0;              // wall clock
  int64_t source_ns = 0;            // the writer's source timestamp, wall clock
};

struct TopicHealth {
  uint64_t deadline_missed = 0;
  uint64_t liveliness_lost = 0;
};

class Ground final : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  Ground();
  ~Ground() override;

  /// Joins `domain` (profile as dds::ParticipantSetup). Returns the problem, or nothing.
  std::optional<std::string> open(int domain, const std::string& profile);
  void close();

  /// Which topics to subscribe to: the empty set for all (except rt/alight/schema).
  void subscribe(std::set<std::string> topics, std::function<void(Sample&&)> on_sample);
  /// Creates readers for topics discovered since the last call. Call often from one thread.
  void poll();

  std::vector<TopicInfo> topics() const;
  std::optional<SchemaInfo> schema(const std::string& dds_type) const;
  std::map<std::string, SchemaInfo> schemas() const;
  TopicHealth health(const std::string& topic) const;
  eprosima::fastdds::dds::DomainParticipant* participant() const { return participant_; }

  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;

 private:
  struct Reader;
  void schema_sample(const std::vector<unsigned char>& data);
  bool ensure_type(const std::string& dds_type);

  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  mutable std::mutex mutex_;
  std::map<std::string, TopicInfo> topics_;
  std::map<std::string, dds::WriterQosInfo> writer_qos_;  // of the first writer of each topic
  std::map<std::string, SchemaInfo> schemas_;
  std::map<std::string, TopicHealth> health_;
  std::set<std::string> registered_types_;
  std::vector<std::unique_ptr<Reader>> readers_;
  std::set<std::string> wanted_;
  bool subscribing_ = false;
  std::function<void(Sample&&)> on_sample_;
};

}  // namespace alight::ground
