#pragma once
// Conversions of the landing messages to their DDS types (landing/msg/), for
// the tap codecs of landing_taps.cpp and their tests. Frames as in messages.hpp:
// positions and velocities stay NED from the pad centre (frame_id "pad_ned"), body
// quantities FRD ("body_frd"), camera quantities in the OpenCV camera frame ("camera").

#include <landing/messages.hpp>

#include <alight/tap.hpp>

#include "geometry_msgs/msg/PoseWithCovarianceStamped.h"
#include "landing_msgs/msg/ControlCommand.h"
#include "landing_msgs/msg/ExposureCommand.h"
#include "landing_msgs/msg/LandingStatus.h"
#include "landing_msgs/msg/NavState.h"
#include "landing_msgs/msg/PadDetection.h"
#include "landing_msgs/msg/PtuCommand.h"
#include "landing_msgs/msg/PtuState.h"
#include "landing_msgs/msg/VehicleTruth.h"
#include "sensor_msgs/msg/Image.h"
#include "sensor_msgs/msg/Imu.h"

#include <string_view>

/// The self-contained IDL of "pkg::msg::T" (generated from landing/msg/).
const char* landing_schema(std::string_view name);

namespace landing::taps {

/// Each returns false when the message is not worth publishing (an invalid vision pose).
bool to_dds(const VisionPose& m, const alight_tap_context& c, geometry_msgs::msg::PoseWithCovarianceStamped& out);
bool to_dds(const ImuSample& m, const alight_tap_context& c, sensor_msgs::msg::Imu& out);
bool to_dds(const Image& m, const alight_tap_context& c, sensor_msgs::msg::Image& out);
bool to_dds(const NavState& m, const alight_tap_context& c, landing_msgs::msg::NavState& out);
bool to_dds(const PtuState& m, const alight_tap_context& c, landing_msgs::msg::PtuState& out);
bool to_dds(const PtuCommand& m, const alight_tap_context& c, landing_msgs::msg::PtuCommand& out);
bool to_dds(const ExposureCommand& m, const alight_tap_context& c, landing_msgs::msg::ExposureCommand& out);
bool to_dds(const ControlCommand& m, const alight_tap_context& c, landing_msgs::msg::ControlCommand& out);
bool to_dds(const LandingStatus& m, const alight_tap_context& c, landing_msgs::msg::LandingStatus& out);
bool to_dds(const PadDetection& m, const alight_tap_context& c, landing_msgs::msg::PadDetection& out);
bool to_dds(const VehicleTruth& m, const alight_tap_context& c, landing_msgs::msg::VehicleTruth& out);

}  // namespace landing::taps
