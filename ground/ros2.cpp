#include "ros2.hpp"

#include <set>
#include <vector>

namespace alight::ground {

namespace {

/// A message type as a .msg field names it, without "msg/": "geometry_msgs/Vector3".
std::optional<std::string> field_type_name(const std::string& idl_name) {
  auto resource = ros2_resource_name(idl_name);
  if (!resource) return std::nullopt;
  return resource->substr(0, resource->find('/')) + resource->substr(resource->rfind('/'));
}

/// One .msg text at a time, collecting the struct types it uses.
class MsgWriter {
 public:
  explicit MsgWriter(const IdlSchema& schema) : schema_(schema) {}

  /// The .msg of struct `name`, or nothing with `problem` set.
  std::optional<std::string> message(const std::string& name) {
    const IdlStruct* st = schema_.find(name);
    if (!st) return fail("no struct '" + name + "' in the schema");
    seen_.insert(name);
    std::string out;
    for (const IdlConstant& c : schema_.constants(name + "_Constants")) {
      auto type = base_type(c.type);
      if (!type) return std::nullopt;
      out += *type + " " + c.name + "=" + constant_value(c) + "\n";
    }
    for (const IdlMember& m : st->members) {
      auto type = field_type(m.type);
      if (!type) return fail("field '" + m.name + "' of " + name + ": " + problem);
      out += *type + " " + m.name + "\n";
    }
    return out;
  }

  /// Struct types used by the messages written so far, in order of first use.
  std::vector<std::string> used;
  std::string problem;

 private:
  std::nullopt_t fail(std::string why) {
    problem = std::move(why);
    return std::nullopt;
  }

  static std::string constant_value(const IdlConstant& c) {
    if (c.type.kind == Prim::kString) return "\"" + c.value + "\"";
    if (c.type.kind == Prim::kBool) return c.value == "TRUE" ? "true" : c.value == "FALSE" ? "false" : c.value;
    return c.value;
  }

  /// A type without its array or sequence part.
  std::optional<std::string> base_type(const IdlType& t) {
    switch (t.kind) {
      case Prim::kBool: return "bool";
      case Prim::kOctet: return "byte";
      case Prim::kInt8: return "int8";
      case Prim::kUint8: return "uint8";
      case Prim::kInt16: return "int16";
      case Prim::kUint16: return "uint16";
      case Prim::kInt32: return "int32";
      case Prim::kUint32: return "uint32";
      case Prim::kInt64: return "int64";
      case Prim::kUint64: return "uint64";
      case Prim::kFloat: return "float32";
      case Prim::kDouble: return "float64";
      case Prim::kString: return t.bound ? "string<=" + std::to_string(t.bound) : std::string("string");
      case Prim::kStruct: {
        auto type = field_type_name(t.name);
        if (!type) return fail("'" + t.name + "' is not a ROS 2 message name (pkg::msg::Type)");
        if (seen_.insert(t.name).second) used.push_back(t.name);
        return type;
      }
      case Prim::kChar: return fail("an IDL char has no .msg type");
      case Prim::kEnum: return fail("enum '" + t.name + "' has no .msg type");
      case Prim::kSequence: return fail("a sequence of sequences has no .msg type");
    }
    return fail("unknown type");
  }

  std::optional<std::string> field_type(const IdlType& t) {
    if (t.dims.size() > 1) return fail("a .msg array has one dimension");
    if (t.kind == Prim::kSequence) {
      if (!t.dims.empty()) return fail("an array of sequences has no .msg type");
      if (!t.element->dims.empty()) return fail("a sequence of arrays has no .msg type");
      auto element = base_type(*t.element);
      if (!element) return std::nullopt;
      return *element + (t.bound ? "[<=" + std::to_string(t.bound) + "]" : std::string("[]"));
    }
    auto type = base_type(t);
    if (!type) return std::nullopt;
    return t.dims.empty() ? *type : *type + "[" + std::to_string(t.dims[0]) + "]";
  }

  const IdlSchema& schema_;
  std::set<std::string> seen_;
};

}  // namespace

std::optional<std::string> ros2_resource_name(std::string_view idl_name) {
  const size_t first = idl_name.find("::");
  if (first == std::string_view::npos || first == 0) return std::nullopt;
  const std::string_view rest = idl_name.substr(first + 2);
  if (rest.substr(0, 5) != "msg::" || rest.size() == 5 || rest.find("::", 5) != std::string_view::npos)
    return std::nullopt;
  return std::string(idl_name.substr(0, first)) + "/msg/" + std::string(rest.substr(5));
}

std::optional<std::string> ros2msg_definition(const IdlSchema& schema, const std::string& root, std::string& problem) {
  if (!ros2_resource_name(root)) {
    problem = "'" + root + "' is not a ROS 2 message name (pkg::msg::Type)";
    return std::nullopt;
  }
  MsgWriter writer(schema);
  auto text = writer.message(root);
  // `used` grows while the dependencies are written: each brings its own.
  for (size_t i = 0; text && i < writer.used.size(); ++i) {
    const std::string name = writer.used[i];
    auto dependency = writer.message(name);
    if (!dependency) {
      text.reset();
      break;
    }
    // Named as its fields name it (rosbag2 does; readers match the two names exactly).
    *text += std::string(80, '=') + "\nMSG: " + *field_type_name(name) + "\n" + *dependency;
  }
  if (!text) problem = writer.problem;
  return text;
}

std::string ros2_topic_name(const std::string& dds_topic) {
  return dds_topic.rfind("rt/", 0) == 0 ? dds_topic.substr(2) : dds_topic;
}

std::string dds_topic_name(const std::string& channel_topic) {
  return channel_topic.rfind('/', 0) == 0 ? "rt" + channel_topic : channel_topic;
}

Ros2Schema ros2_schema(const SchemaInfo& schema) {
  Ros2Schema out;
  const auto resource = ros2_resource_name(schema.schema_name);
  out.name = schema.schema_name;
  if (resource) out.name = *resource;
  for (size_t at; !resource && (at = out.name.find("::")) != std::string::npos;) out.name.replace(at, 2, "/");
  std::string problem = schema.problem;
  if (schema.parsed) {
    if (auto msg = ros2msg_definition(*schema.parsed, schema.schema_name, problem)) {
      out.encoding = "ros2msg";
      out.data = std::move(*msg);
      return out;
    }
  }
  out.encoding = "ros2idl";
  out.data = std::string(80, '=') + "\nIDL: " + out.name + "\n" + schema.text;
  out.note = problem;
  return out;
}

namespace {

// rmw's values (rmw/types.h), as rosbag2 stores them.
constexpr int kHistoryUnknown = 3;
constexpr int kReliable = 1, kBestEffort = 2;
constexpr int kTransientLocal = 1, kVolatile = 2;
constexpr int kLivelinessAutomatic = 1, kLivelinessManualByNode = 2, kLivelinessManualByTopic = 3;

std::string duration_yaml(const char* key, const eprosima::fastrtps::Duration_t& d) {
  // rmw's infinite duration: RMW_DURATION_INFINITE, {9223372036 s, 854775807 ns}.
  const bool infinite = d == eprosima::fastrtps::c_TimeInfinite;
  return std::string("  ") + key + ":\n    sec: " + (infinite ? "9223372036" : std::to_string(d.seconds)) +
         "\n    nsec: " + (infinite ? "854775807" : std::to_string(d.nanosec)) + "\n";
}

int liveliness_value(eprosima::fastdds::dds::LivelinessQosPolicyKind kind) {
  switch (kind) {
    case eprosima::fastdds::dds::AUTOMATIC_LIVELINESS_QOS: return kLivelinessAutomatic;
    case eprosima::fastdds::dds::MANUAL_BY_PARTICIPANT_LIVELINESS_QOS: return kLivelinessManualByNode;
    case eprosima::fastdds::dds::MANUAL_BY_TOPIC_LIVELINESS_QOS: return kLivelinessManualByTopic;
  }
  return kLivelinessAutomatic;
}

}  // namespace

std::string offered_qos_profiles(const dds::WriterQosInfo& w) {
  return "- history: " + std::to_string(kHistoryUnknown) + "\n  depth: 0\n  reliability: " +
         std::to_string(w.reliable ? kReliable : kBestEffort) +
         "\n  durability: " + std::to_string(w.transient_local ? kTransientLocal : kVolatile) + "\n" +
         duration_yaml("deadline", w.deadline) + duration_yaml("lifespan", eprosima::fastrtps::c_TimeInfinite) +
         "  liveliness: " + std::to_string(liveliness_value(w.liveliness)) + "\n" +
         duration_yaml("liveliness_lease_duration", w.lease) + "  avoid_ros_namespace_conventions: false\n";
}

}  // namespace alight::ground
