#pragma once
// What the onboard taps and the ground tool share: a participant set up the same
// way (loopback by default, Fast DDS XML profiles honoured), a DDS type that carries
// ready-serialised CDR, and the QoS of alight's topics. Internal; links Fast DDS.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace alight::dds {

/// Topics of the onboard side besides the taps.
inline constexpr const char* kSchemaTopic = "rt/alight/schema";   // alight_msgs/TypeSchema, one a type
inline constexpr const char* kTimingTopic = "rt/alight/timing";   // diagnostic_msgs/DiagnosticArray
inline constexpr const char* kEventsTopic = "rt/alight/events";   // alight_msgs/TimingEvent

/// How to set up a participant.
struct ParticipantSetup {
  int domain = 0;
  /// "loopback" (UDPv4 on 127.0.0.1 only, unicast, no multicast, no shared memory), a Fast
  /// DDS XML profiles file (its default participant profile is used), or "" for: the
  /// XML profiles of FASTRTPS_DEFAULT_PROFILES_FILE (or ./DEFAULT_FASTRTPS_PROFILES.xml)
  /// when there are any, else loopback.
  std::string profile;
  std::string name;  // participant name, for discovery tools
};

/// Creates the participant; nullptr with a one-line reason in `error` on failure.
/// `description` says which configuration was used ("loopback", "profiles file x.xml").
eprosima::fastdds::dds::DomainParticipant* create_participant(const ParticipantSetup& setup,
                                                               eprosima::fastdds::dds::DomainParticipantListener* listener,
                                                               std::string& error, std::string& description);
void delete_participant(eprosima::fastdds::dds::DomainParticipant* participant);

/// A sample of RawType: CDR bytes with their encapsulation header. Written from
/// `view` when set (no copy), read into `bytes`.
struct RawSample {
  std::vector<unsigned char> bytes;
  const unsigned char* view = nullptr;
  size_t view_size = 0;
  const unsigned char* data() const { return view ? view : bytes.data(); }
  size_t size() const { return view ? view_size : bytes.size(); }
};

/// A DDS type of any name whose samples are already serialised: the framework
/// publishes what a tap codec wrote, the ground tool records what arrived.
class RawType final : public eprosima::fastdds::dds::TopicDataType {
 public:
  /// `size_hint`: the payload size to preallocate [bytes]; larger samples still go.
  explicit RawType(const std::string& dds_type_name, uint32_t size_hint = 1024);
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override;
};

/// The QoS classes of docs/ground.md.
enum class QosClass {
  kTelemetry,  // best effort, keep last, volatile: fresh data, nothing retried
  kEvents,     // reliable, transient local, keep last `depth`: a late joiner gets the last ones
};

struct WriterOptions {
  QosClass qos = QosClass::kTelemetry;
  int depth = 1;
  /// Offered deadline: the longest gap between samples the writer promises [ns]; a
  /// reader that asks for it is told when it is exceeded (a stalled stage).
  std::optional<int64_t> deadline_ns;
};

eprosima::fastdds::dds::DataWriterQos writer_qos(const eprosima::fastdds::dds::DataWriterQos& base,
                                                 const WriterOptions& options);
/// Liveliness lease of every alight writer [s]: a reader notices a dead vehicle within it.
inline constexpr double kLivelinessLeaseS = 2.0;

/// What a reader needs of a discovered writer's QoS.
struct WriterQosInfo {
  bool reliable = false;
  bool transient_local = false;
  eprosima::fastrtps::Duration_t deadline = eprosima::fastrtps::c_TimeInfinite;
  eprosima::fastdds::dds::LivelinessQosPolicyKind liveliness = eprosima::fastdds::dds::AUTOMATIC_LIVELINESS_QOS;
  eprosima::fastrtps::Duration_t lease = eprosima::fastrtps::c_TimeInfinite;
  /// "telemetry" or "events", for messages and recordings.
  std::string qos_class() const { return reliable ? "events" : "telemetry"; }
};
WriterQosInfo writer_qos_info(const eprosima::fastrtps::rtps::WriterProxyData& writer);

/// The reader QoS that matches a discovered writer with its own reliability,
/// durability, deadline and liveliness (so deadline misses and lost liveliness of
/// that writer are reported), keeping `depth` samples.
eprosima::fastdds::dds::DataReaderQos reader_qos_for(const eprosima::fastdds::dds::DataReaderQos& base,
                                                     const WriterQosInfo& writer, int depth);

/// Serialises a fastddsgen type `d` as CDR with its encapsulation into `buf`
/// (grown as needed, then cut to the bytes written). False if it did not fit.
template <class T>
bool serialize_cdr(const T& d, std::vector<unsigned char>& buf) {
  const size_t needed = T::getCdrSerializedSize(d) + 4;
  if (buf.size() < needed) buf.resize(needed);
  eprosima::fastcdr::FastBuffer fb(reinterpret_cast<char*>(buf.data()), buf.size());
  eprosima::fastcdr::Cdr cdr(fb, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    cdr.serialize_encapsulation();
    d.serialize(cdr);
  } catch (...) {
    return false;
  }
  buf.resize(cdr.getSerializedDataLength());
  return true;
}

}  // namespace alight::dds
