// The ros2 profile's pieces alone: the .msg definitions made from the IDL alight publishes,
// the fallback to ros2idl for what a .msg cannot say, and the offered QoS as rosbag2 writes it.

#include "idl.hpp"
#include "landing_codecs.hpp"
#include "ros2.hpp"

#include <gtest/gtest.h>

#include <string>

const char* alight_framework_schema(std::string_view name);  // framework_schemas.cpp, generated

namespace {

using namespace alight::ground;

const std::string kRule(80, '=');

/// `name`'s ros2msg definition from the self-contained IDL `idl`; fails the test if none.
std::string msg_of(const std::string& idl, const std::string& name) {
  IdlSchema schema;
  EXPECT_FALSE(schema.parse(idl));
  std::string problem;
  auto msg = ros2msg_definition(schema, name, problem);
  EXPECT_TRUE(msg) << problem;
  return msg.value_or("");
}

}  // namespace

TEST(Ros2Msg, ResourceNamesArePackageMsgType) {
  EXPECT_EQ(ros2_resource_name("sensor_msgs::msg::Imu").value_or(""), "sensor_msgs/msg/Imu");
  EXPECT_FALSE(ros2_resource_name("sensor_msgs::Imu"));
  EXPECT_FALSE(ros2_resource_name("sensor_msgs::srv::Imu"));
  EXPECT_FALSE(ros2_resource_name("a::msg::b::C"));
  EXPECT_FALSE(ros2_resource_name("::msg::C"));
  EXPECT_FALSE(ros2_resource_name("a::msg::"));
}

TEST(Ros2Msg, TopicsAreRos2NamesInTheBagAndDdsTopicsOnTheWire) {
  EXPECT_EQ(ros2_topic_name("rt/landing/imu"), "/landing/imu");
  EXPECT_EQ(ros2_topic_name("custom/topic"), "custom/topic") << "not a ROS 2 topic: its DDS name";
  EXPECT_EQ(dds_topic_name("/landing/imu"), "rt/landing/imu");
  EXPECT_EQ(dds_topic_name("rt/landing/imu"), "rt/landing/imu") << "an alight recording's channel";
  EXPECT_EQ(dds_topic_name(ros2_topic_name("rt/alight/timing")), "rt/alight/timing");
}

TEST(Ros2Msg, ImuComesBackAsRos2sOwnFieldsWithEveryDependencyOnce) {
  const std::string expected =
      "std_msgs/Header header\n"
      "geometry_msgs/Quaternion orientation\n"
      "float64[9] orientation_covariance\n"
      "geometry_msgs/Vector3 angular_velocity\n"
      "float64[9] angular_velocity_covariance\n"
      "geometry_msgs/Vector3 linear_acceleration\n"
      "float64[9] linear_acceleration_covariance\n" +
      kRule + "\nMSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n" +
      kRule + "\nMSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n" +
      kRule + "\nMSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n" +
      kRule + "\nMSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n";
  EXPECT_EQ(msg_of(landing_schema("sensor_msgs::msg::Imu"), "sensor_msgs::msg::Imu"), expected);
}

TEST(Ros2Msg, DiagnosticsKeepTheirConstantsBytesAndSequences) {
  const std::string msg =
      msg_of(alight_framework_schema("diagnostic_msgs::msg::DiagnosticArray"), "diagnostic_msgs::msg::DiagnosticArray");
  EXPECT_EQ(msg.substr(0, msg.find('\n', msg.find('\n') + 1) + 1),
            "std_msgs/Header header\ndiagnostic_msgs/DiagnosticStatus[] status\n");
  EXPECT_NE(msg.find(kRule + "\nMSG: diagnostic_msgs/DiagnosticStatus\n"
                             "byte OK=0\nbyte WARN=1\nbyte ERROR=2\nbyte STALE=3\n"
                             "byte level\nstring name\nstring message\nstring hardware_id\n"
                             "diagnostic_msgs/KeyValue[] values\n"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find(kRule + "\nMSG: diagnostic_msgs/KeyValue\nstring key\nstring value\n"), std::string::npos) << msg;
}

TEST(Ros2Msg, ImageBytesAreUint8AndBoundsAreKept) {
  const std::string image = msg_of(landing_schema("sensor_msgs::msg::Image"), "sensor_msgs::msg::Image");
  EXPECT_NE(image.find("\nuint8[] data\n"), std::string::npos) << image;
  EXPECT_EQ(msg_of("module p { module msg { struct T { string<8> s; sequence<double, 3> v; sequence<string<4>> w; "
                   "octet b[2]; boolean f; int8 i; unsigned long long u; float g; }; }; };",
                   "p::msg::T"),
            "string<=8 s\nfloat64[<=3] v\nstring<=4[] w\nbyte[2] b\nbool f\nint8 i\nuint64 u\nfloat32 g\n");
}

TEST(Ros2Msg, WhatAMsgCannotSayIsRecordedAsRos2Idl) {
  const std::string idl = "module p { module msg { enum Colour { RED, GREEN }; struct T { Colour c; }; "
                          "struct U { double m[3][3]; }; struct V { sequence<sequence<double>> s; }; }; };";
  for (const char* name : {"p::msg::T", "p::msg::U", "p::msg::V"}) {
    SchemaInfo info;
    info.schema_name = name;
    info.text = idl;
    info.parsed = std::make_shared<IdlSchema>();
    ASSERT_FALSE(info.parsed->parse(idl));
    const Ros2Schema r = ros2_schema(info);
    EXPECT_EQ(r.encoding, "ros2idl") << name;
    EXPECT_EQ(r.data, kRule + "\nIDL: " + *ros2_resource_name(name) + "\n" + idl) << name;
    EXPECT_FALSE(r.note.empty()) << name;
  }
  SchemaInfo unparsed;
  unparsed.schema_name = "p::msg::W";
  unparsed.text = "module p {";
  unparsed.problem = "line 1: module not closed";
  EXPECT_EQ(ros2_schema(unparsed).note, "line 1: module not closed");
  // A ROS 2 type goes as ros2msg, named as ROS 2 names it.
  SchemaInfo imu;
  imu.schema_name = "sensor_msgs::msg::Imu";
  imu.text = landing_schema("sensor_msgs::msg::Imu");
  imu.parsed = std::make_shared<IdlSchema>();
  ASSERT_FALSE(imu.parsed->parse(imu.text));
  const Ros2Schema r = ros2_schema(imu);
  EXPECT_EQ(r.name, "sensor_msgs/msg/Imu");
  EXPECT_EQ(r.encoding, "ros2msg");
  EXPECT_TRUE(r.note.empty()) << r.note;
}

TEST(Ros2Qos, TelemetryAndEventsAsRosbag2WritesThem) {
  alight::dds::WriterQosInfo telemetry;  // best effort, volatile, no deadline
  telemetry.lease = eprosima::fastrtps::Duration_t(2, 0);
  EXPECT_EQ(offered_qos_profiles(telemetry),
            "- history: 3\n  depth: 0\n  reliability: 2\n  durability: 2\n"
            "  deadline:\n    sec: 9223372036\n    nsec: 854775807\n"
            "  lifespan:\n    sec: 9223372036\n    nsec: 854775807\n"
            "  liveliness: 1\n  liveliness_lease_duration:\n    sec: 2\n    nsec: 0\n"
            "  avoid_ros_namespace_conventions: false\n");
  alight::dds::WriterQosInfo events;
  events.reliable = true;
  events.transient_local = true;
  events.deadline = eprosima::fastrtps::Duration_t(3, 500'000'000);
  events.liveliness = eprosima::fastdds::dds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
  const std::string q = offered_qos_profiles(events);
  EXPECT_NE(q.find("  reliability: 1\n  durability: 1\n  deadline:\n    sec: 3\n    nsec: 500000000\n"), std::string::npos) << q;
  EXPECT_NE(q.find("  liveliness: 3\n"), std::string::npos) << q;
}

TEST(Ros2Msg, ConstantsOfEveryKindAndOnesOfUnknownTypesPassedOver) {
  EXPECT_EQ(msg_of("module p { module msg { module T_Constants { const string NAME = \"abc\"; const boolean F = TRUE; "
                   "const Unknown X = 1; const int32 Y = -2; }; struct T { int32 a; }; }; };",
                   "p::msg::T"),
            "string NAME=\"abc\"\nbool F=true\nint32 Y=-2\nint32 a\n");
}
