// The tap codecs of the landing messages: a plugin of codecs only (alight/tap.hpp).
// A graph that taps a landing port needs nothing more; the framework finds this
// plugin on its search path.

#include "landing_codecs.hpp"
#include "landing_record.hpp"

#include <alight/record.hpp>
#include <alight/tap_cdr.hpp>

namespace {

template <class T, class Dds>
bool convert(const T& m, const alight_tap_context& c, Dds& out) {
  return landing::taps::to_dds(m, c, out);
}

}  // namespace

#define LANDING_CODEC(CPP, DDS, NAME) \
  ALIGHT_TAP_CODEC(CPP, NAME, landing_schema(NAME), (&alight::cdr_codec<CPP, DDS, &convert<CPP, DDS>>))

ALIGHT_PLUGIN_TAP_CODECS(
    "landing_taps",
    LANDING_CODEC(landing::VisionPose, geometry_msgs::msg::PoseWithCovarianceStamped, "geometry_msgs::msg::PoseWithCovarianceStamped"),
    LANDING_CODEC(landing::ImuSample, sensor_msgs::msg::Imu, "sensor_msgs::msg::Imu"),
    LANDING_CODEC(landing::Image, sensor_msgs::msg::Image, "sensor_msgs::msg::Image"),
    LANDING_CODEC(landing::NavState, landing_msgs::msg::NavState, "landing_msgs::msg::NavState"),
    LANDING_CODEC(landing::PtuState, landing_msgs::msg::PtuState, "landing_msgs::msg::PtuState"),
    LANDING_CODEC(landing::PtuCommand, landing_msgs::msg::PtuCommand, "landing_msgs::msg::PtuCommand"),
    LANDING_CODEC(landing::ExposureCommand, landing_msgs::msg::ExposureCommand, "landing_msgs::msg::ExposureCommand"),
    LANDING_CODEC(landing::ControlCommand, landing_msgs::msg::ControlCommand, "landing_msgs::msg::ControlCommand"),
    LANDING_CODEC(landing::LandingStatus, landing_msgs::msg::LandingStatus, "landing_msgs::msg::LandingStatus"),
    LANDING_CODEC(landing::PadDetection, landing_msgs::msg::PadDetection, "landing_msgs::msg::PadDetection"),
    LANDING_CODEC(landing::VehicleTruth, landing_msgs::msg::VehicleTruth, "landing_msgs::msg::VehicleTruth"))

// The lossless codecs of the same messages, for flight recordings (alight/record.hpp).
ALIGHT_PLUGIN_RECORD_CODECS(
    "landing_taps", ALIGHT_RECORD_CODEC(landing::Image), ALIGHT_RECORD_CODEC(landing::ImuSample),
    ALIGHT_RECORD_CODEC(landing::VehicleTruth), ALIGHT_RECORD_CODEC(landing::PtuState),
    ALIGHT_RECORD_CODEC(landing::PtuCommand), ALIGHT_RECORD_CODEC(landing::ExposureCommand),
    ALIGHT_RECORD_CODEC(landing::ControlCommand), ALIGHT_RECORD_CODEC(landing::PadDetection),
    ALIGHT_RECORD_CODEC(landing::VisionPose), ALIGHT_RECORD_CODEC(landing::NavState),
    ALIGHT_RECORD_CODEC(landing::LandingStatus))
