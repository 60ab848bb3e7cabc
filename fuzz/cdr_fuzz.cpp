// CDR samples into alight-ground's decoder (ground/idl.cpp), on the real
// schemas of the messages alight publishes: the framework's and the landing
// messages' (ROS 2 layouts).
//
// Input: one byte choosing the type, then the sample (with its 4-byte
// encapsulation header).

#include "idl.hpp"

#include <array>
#include <cstdlib>
#include <stdexcept>
#include <string_view>

const char* fuzz_schema(std::string_view name);

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::array<const char*, 8> kTypes = {
      "diagnostic_msgs::msg::DiagnosticArray", "alight_msgs::msg::TimingEvent", "alight_msgs::msg::TypeSchema",
      "sensor_msgs::msg::Imu", "sensor_msgs::msg::Image", "geometry_msgs::msg::PoseWithCovarianceStamped",
      "landing_msgs::msg::PadDetection", "landing_msgs::msg::NavState"};
  static const std::array<alight::ground::IdlSchema, kTypes.size()> schemas = [] {
    std::array<alight::ground::IdlSchema, kTypes.size()> s;
    for (size_t i = 0; i < kTypes.size(); ++i)
      if (!fuzz_schema(kTypes[i]) || s[i].parse(fuzz_schema(kTypes[i])) || !s[i].find(kTypes[i])) std::abort();
    return s;
  }();
  if (size < 1) return 0;
  const size_t type = data[0] % kTypes.size();
  try {
    (void)schemas[type].decode(kTypes[type], data + 1, size - 1);
  } catch (const std::runtime_error&) {
  }
  (void)schemas[type].stamp_ns(kTypes[type], data + 1, size - 1);
  return 0;
}
