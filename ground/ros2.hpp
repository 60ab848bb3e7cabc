#pragma once
// What MCAP's `ros2` profile (https://mcap.dev/spec/registry) asks of a recording beyond
// CDR messages: `ros2msg` schemas and each channel's `offered_qos_profiles`.
//
// ROS 2 message definitions (.msg) come from the OMG IDL a type is published with. The IDL of
// alight's topics is ROS 2's own layout (rosidl writes .msg as this IDL), so the .msg
// comes back field for field: the same names, types, array sizes, bounds and constants,
// without the comments.

#include "ground.hpp"
#include "idl.hpp"

#include "dds_common.hpp"

#include <optional>
#include <string>
#include <string_view>

namespace alight::ground {

/// The ROS 2 package resource name of an IDL struct: "sensor_msgs::msg::Imu" gives
/// "sensor_msgs/msg/Imu". Nothing for a name not of the form pkg::msg::Type.
std::optional<std::string> ros2_resource_name(std::string_view idl_name);

/// The complete ros2msg definition of struct `root` of `schema`: its own .msg first, then
/// the .msg of every type it uses, directly or not, each once, behind a line of 80 '='
/// and a line `MSG: pkg/Type`, the type as the fields name it (what rosbag2 writes).
/// Nothing, with the reason in `problem`, for a type a .msg cannot describe: an enum, an
/// array of more than one dimension, a sequence of arrays or of sequences, an IDL char,
/// a struct name not of the form pkg::msg::Type.
std::optional<std::string> ros2msg_definition(const IdlSchema& schema, const std::string& root, std::string& problem);

/// A DDS topic as ROS 2 names it, the name a ros2 recording's channel has:
/// "rt/landing/imu" is "/landing/imu". A topic outside ROS 2's "rt/" keeps its name.
std::string ros2_topic_name(const std::string& dds_topic);
/// The DDS topic of a channel's name: "/landing/imu" (a ROS 2 name) is
/// "rt/landing/imu"; any other name is the DDS topic itself.
std::string dds_topic_name(const std::string& channel_topic);

/// A schema record of the ros2 profile.
struct Ros2Schema {
  std::string name;      // "sensor_msgs/msg/Imu"
  std::string encoding;  // "ros2msg", or "ros2idl"
  std::string data;
  std::string note;      // why it is ros2idl; empty for ros2msg
};

/// The ros2 profile's schema of a type published with IDL: ros2msg from that IDL when
/// a .msg can describe the type, else ros2idl (the IDL as it came, as one definition
/// behind a line of 80 '=' and `IDL: pkg/msg/Type`), with the reason in `note`.
Ros2Schema ros2_schema(const SchemaInfo& schema);

/// The `offered_qos_profiles` of a channel as rosbag2 writes them (YAML, a list of one
/// profile, policies as rmw's enum values, durations as sec and nsec; history is not
/// discovered over DDS: unknown, depth 0), for the QoS of the topic's writer.
std::string offered_qos_profiles(const dds::WriterQosInfo& writer);

}  // namespace alight::ground
