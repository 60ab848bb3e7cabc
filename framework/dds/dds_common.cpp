#include "dds_common.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <regex>

namespace alight::dds {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

namespace {

// Fast DDS logs to stdout by default; our tools print data there. Errors go to stderr.
void route_fastdds_log() {
  static std::once_flag once;
  std::call_once(once, [] {
    Log::ClearConsumers();
    Log::RegisterConsumer(std::make_unique<StdoutErrConsumer>());
    Log::SetVerbosity(Log::Kind::Error);
  });
}

void apply_loopback(DomainParticipantQos& q) {
  q.transport().use_builtin_transports = false;  // no shared memory, no UDP on every interface
  q.transport().user_transports.clear();
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.push_back("127.0.0.1");
  q.transport().user_transports.push_back(udp);
  Locator_t local;
  local.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(local, 127, 0, 0, 1);
  auto& builtin = q.wire_protocol().builtin;
  builtin.initialPeersList.clear();
  builtin.initialPeersList.push_back(local);  // port 0: the well-known ports of the first participants
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(local);  // with a unicast locator, no multicast one is added
  builtin.metatrafficMulticastLocatorList.clear();
  q.wire_protocol().default_unicast_locator_list.clear();
  q.wire_protocol().default_unicast_locator_list.push_back(local);
  q.wire_protocol().default_multicast_locator_list.clear();
  builtin.discovery_config.leaseDuration = eprosima::fastrtps::Duration_t(5, 0);
  builtin.discovery_config.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(1, 0);
}

// The profile_name of the <participant> marked is_default_profile="true", or "".
std::string default_participant_profile(const std::string& path) {
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const std::regex participant(R"re(<participant\b([^>]*)>)re");
  static const std::regex name(R"re(profile_name\s*=\s*"([^"]*)")re");
  static const std::regex is_default(R"re(is_default_profile\s*=\s*"true")re");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), participant); it != std::sregex_iterator(); ++it) {
    const std::string attrs = (*it)[1];
    std::smatch m;
    if (std::regex_search(attrs, is_default) && std::regex_search(attrs, m, name)) return m[1];
  }
  return {};
}

bool readable(const std::string& path) {
  std::ifstream in(path);
  return static_cast<bool>(in);
}

}  // namespace

DomainParticipant* create_participant(const ParticipantSetup& setup, DomainParticipantListener* listener,
                                      std::string& error, std::string& description) {
  route_fastdds_log();
  DomainParticipantFactory* factory = DomainParticipantFactory::get_instance();
  if (setup.domain < 0 || setup.domain > 232) {
    error = "DDS domain " + std::to_string(setup.domain) + " is out of range [0, 232]";
    return nullptr;
  }
  std::string profile = setup.profile;
  const char* env = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  const bool env_profiles = (env && *env) || std::filesystem::exists("DEFAULT_FASTRTPS_PROFILES.xml");
  DomainParticipantQos qos;
  if (profile.empty() && env_profiles) {
    std::string file = env && *env ? env : "DEFAULT_FASTRTPS_PROFILES.xml";
    if (env && *env && !readable(file)) {
      error = "cannot read the Fast DDS profiles file '" + file + "' (FASTRTPS_DEFAULT_PROFILES_FILE)";
      return nullptr;
    }
    // load_profiles() says OK even when the file did not parse (then Fast DDS's own
    // defaults, multicast on every interface, would be used): load it explicitly.
    if (factory->load_profiles() != ReturnCode_t::RETCODE_OK ||
        factory->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
      error = "the Fast DDS profiles file '" + file + "' (FASTRTPS_DEFAULT_PROFILES_FILE) is not valid";
      return nullptr;
    }
    qos = factory->get_default_participant_qos();
    description = "profiles file " + file;
  } else if (profile.empty() || profile == "loopback") {
    factory->load_profiles();
    qos = factory->get_default_participant_qos();
    apply_loopback(qos);
    description = "loopback";
  } else {
    if (!readable(profile)) {
      error = "cannot read the Fast DDS profiles file '" + profile + "'";
      return nullptr;
    }
    factory->load_profiles();
    if (factory->load_XML_profiles_file(profile) != ReturnCode_t::RETCODE_OK) {
      error = "the Fast DDS profiles file '" + profile + "' is not valid (malformed XML or unknown elements)";
      return nullptr;
    }
    // The factory's default QoS follows only the profiles loaded at its start
    // (FASTRTPS_DEFAULT_PROFILES_FILE): take the file's default participant profile by name.
    std::string name = default_participant_profile(profile);
    if (name.empty() || factory->get_participant_qos_from_profile(name, qos) != ReturnCode_t::RETCODE_OK) {
      error = "the Fast DDS profiles file '" + profile + "' has no participant profile with is_default_profile=\"true\"";
      return nullptr;
    }
    description = "profiles file " + profile;
  }
  if (!setup.name.empty()) qos.name(setup.name);
  DomainParticipant* p = factory->create_participant(static_cast<DomainId_t>(setup.domain), qos, listener,
                                                     StatusMask::none());
  if (!p) {
    error = "cannot create a DDS participant on domain " + std::to_string(setup.domain) + " (" + description +
            "): no usable network transport?";
    return nullptr;
  }
  // The participant's listener gets discovery only: with data statuses in its mask,
  // its on_data_on_readers would take the readers' on_data_available.
  return p;
}

void delete_participant(DomainParticipant* p) {
  if (!p) return;
  p->set_listener(nullptr);
  p->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(p);
}

// ---- RawType -----------------------------------------------------------------------------

RawType::RawType(const std::string& name, uint32_t size_hint) {
  setName(name.c_str());
  m_typeSize = size_hint + 4;
  m_isGetKeyDefined = false;
  auto_fill_type_information(false);
  auto_fill_type_object(false);
}

bool RawType::serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) {
  const auto* s = static_cast<const RawSample*>(data);
  const size_t n = s->size();
  if (n < 4) return false;
  if (payload->max_size < n) payload->reserve(static_cast<uint32_t>(n));
  std::memcpy(payload->data, s->data(), n);
  payload->length = static_cast<uint32_t>(n);
  payload->encapsulation = s->data()[1] == 1 ? CDR_LE : CDR_BE;
  return true;
}

bool RawType::deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) {
  auto* s = static_cast<RawSample*>(data);
  s->view = nullptr;
  s->bytes.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<uint32_t()> RawType::getSerializedSizeProvider(void* data) {
  const auto* s = static_cast<const RawSample*>(data);
  return [s] { return static_cast<uint32_t>(s->size()); };
}

void* RawType::createData() { return new RawSample(); }
void RawType::deleteData(void* data) { delete static_cast<RawSample*>(data); }
bool RawType::getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) { return false; }

// ---- QoS ---------------------------------------------------------------------------------------

DataWriterQos writer_qos(const DataWriterQos& base, const WriterOptions& o) {
  DataWriterQos q = base;
  if (o.qos == QosClass::kTelemetry) {
    q.reliability().kind = BEST_EFFORT_RELIABILITY_QOS;
    q.durability().kind = VOLATILE_DURABILITY_QOS;
  } else {
    q.reliability().kind = RELIABLE_RELIABILITY_QOS;
    q.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 10'000'000);
    q.durability().kind = TRANSIENT_LOCAL_DURABILITY_QOS;
  }
  q.history().kind = KEEP_LAST_HISTORY_QOS;
  q.history().depth = o.depth;
  q.publish_mode().kind = SYNCHRONOUS_PUBLISH_MODE;
  q.data_sharing().off();
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  q.liveliness().kind = AUTOMATIC_LIVELINESS_QOS;
  q.liveliness().lease_duration = eprosima::fastrtps::Duration_t(kLivelinessLeaseS);
  q.liveliness().announcement_period = eprosima::fastrtps::Duration_t(kLivelinessLeaseS / 4);
  if (o.deadline_ns)
    q.deadline().period = eprosima::fastrtps::Duration_t(static_cast<int32_t>(*o.deadline_ns / 1'000'000'000),
                                                         static_cast<uint32_t>(*o.deadline_ns % 1'000'000'000));
  return q;
}

WriterQosInfo writer_qos_info(const eprosima::fastrtps::rtps::WriterProxyData& w) {
  WriterQosInfo i;
  i.reliable = w.m_qos.m_reliability.kind == RELIABLE_RELIABILITY_QOS;
  i.transient_local = w.m_qos.m_durability.kind != VOLATILE_DURABILITY_QOS;
  i.deadline = w.m_qos.m_deadline.period;
  i.liveliness = w.m_qos.m_liveliness.kind;
  i.lease = w.m_qos.m_liveliness.lease_duration;
  return i;
}

DataReaderQos reader_qos_for(const DataReaderQos& base, const WriterQosInfo& w, int depth) {
  DataReaderQos q = base;
  q.reliability().kind = w.reliable ? RELIABLE_RELIABILITY_QOS : BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = w.transient_local ? TRANSIENT_LOCAL_DURABILITY_QOS : VOLATILE_DURABILITY_QOS;
  q.history().kind = KEEP_LAST_HISTORY_QOS;
  q.history().depth = depth;
  q.deadline().period = w.deadline;
  q.liveliness().kind = w.liveliness;
  q.liveliness().lease_duration = w.lease;
  q.data_sharing().off();
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  return q;
}

}  // namespace alight::dds
