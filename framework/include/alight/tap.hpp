#pragma once
/// Tap codecs: how a message type travels on a DDS tap (docs/ground.md).
///
/// The framework publishes a tapped port (`<tap port="stage.port" topic="rt/..."/>`)
/// without knowing its C++ type: the plugin that knows the type exports a table of
/// codecs, each naming a message type (its `kType`), the DDS type it is published as,
/// the IDL text of that type (for recordings and relays), and a function that
/// serialises one message as CDR. A tap on a port whose type has no codec is a graph
/// validation error. A plugin may export codecs and no stages.
///
///     ALIGHT_PLUGIN_TAP_CODECS("landing_taps",
///         ALIGHT_TAP_CODEC(landing::NavState, "landing_msgs::msg::NavState", kNavStateIdl,
///                          &serialize_nav_state))
///
/// Codecs run on the framework's publishing thread, never on a stage's: they may
/// allocate. alight/tap_cdr.hpp turns a conversion to a fastddsgen type into a codec.

#include <alight/message.hpp>
#include <alight/plugin.hpp>
#include <alight/time.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#define ALIGHT_TAP_CODECS_SYMBOL "alight_plugin_tap_codecs_v1"

extern "C" {

/// What a codec needs besides the message.
struct alight_tap_context {
  /// Added to a run-clock time [ns] (e.g. Header.stamp) to give the published stamp:
  /// in realtime runs the offset from CLOCK_MONOTONIC to the Unix epoch (wall clock),
  /// so that a ground station compares stamps with its own clock; 0 in sim runs
  /// (stamps are then sim time from the start of the run).
  int64_t stamp_offset_ns;
  const char* graph_name;  ///< the graph's name
  const char* topic;       ///< the tap's topic
};

/// One message type a plugin knows how to publish.
struct alight_tap_codec {
  const char* message_type;  ///< the C++ type's kType, e.g. "landing.NavState"
  size_t message_size;       ///< sizeof the C++ type, checked against the tapped port
  /// The IDL name of the DDS type, e.g. "sensor_msgs::msg::Imu". It is published as
  /// the ROS 2 DDS name "sensor_msgs::msg::dds_::Imu_" (the last module gains "dds_"
  /// and the type a trailing "_"), so that ROS 2 tools see it with no code of ours.
  const char* schema_name;
  /// The DDS type and everything it uses as one self-contained OMG IDL text.
  const char* schema_idl;
  /// Serialises `message` (a pointer to the C++ type) as CDR, with its 4-byte
  /// encapsulation header, into `out` (`capacity` bytes). Returns the bytes written;
  /// if they do not fit, a number larger than `capacity` (the size needed, or a
  /// guess: it is called again with a larger buffer); 0 to publish nothing for this
  /// message (e.g. an invalid measurement). Must not throw.
  size_t (*serialize)(const void* message, const alight_tap_context* context, unsigned char* out, size_t capacity);
};

struct alight_tap_codec_table {
  uint32_t abi_version;  ///< ALIGHT_ABI_VERSION
  const char* plugin;    ///< a name for messages (the plugin's name)
  size_t count;
  const alight_tap_codec* codecs;
};

}  // extern "C"

namespace alight {

/// A published stamp: ROS 2 builtin_interfaces/Time.
struct TapStamp {
  int32_t sec = 0;
  uint32_t nanosec = 0;
};

/// The published stamp of run-clock time `t` (see alight_tap_context::stamp_offset_ns).
inline TapStamp tap_stamp(const alight_tap_context& context, Time t) {
  int64_t ns = t.ns + context.stamp_offset_ns;
  int64_t sec = ns >= 0 ? ns / 1'000'000'000 : -((-ns + 999'999'999) / 1'000'000'000);
  return TapStamp{static_cast<int32_t>(sec), static_cast<uint32_t>(ns - sec * 1'000'000'000)};
}

/// "pkg::msg::T" -> "pkg::msg::dds_::T_", the DDS type name ROS 2 uses for an IDL type.
inline std::string ros2_dds_type_name(std::string_view schema_name) {
  size_t at = schema_name.rfind("::");
  if (at == std::string_view::npos) return std::string(schema_name) + "_";
  return std::string(schema_name.substr(0, at)) + "::dds_::" + std::string(schema_name.substr(at + 2)) + "_";
}

}  // namespace alight

/// One codec: C++ message type, IDL name, IDL text, serialise function.
#define ALIGHT_TAP_CODEC(CPP_TYPE, SCHEMA_NAME, SCHEMA_IDL, SERIALIZE) \
  alight_tap_codec { CPP_TYPE::kType.data(), sizeof(CPP_TYPE), SCHEMA_NAME, SCHEMA_IDL, SERIALIZE }

/// The codec table of a plugin (at most one a plugin).
#define ALIGHT_PLUGIN_TAP_CODECS(PLUGIN_NAME, ...)                                                   \
  extern "C" __attribute__((visibility("default"))) const alight_tap_codec_table*                     \
  alight_plugin_tap_codecs_v1() {                                                                     \
    static const alight_tap_codec kCodecs[] = {__VA_ARGS__};                                          \
    static const alight_tap_codec_table kTable{ALIGHT_ABI_VERSION, PLUGIN_NAME,                       \
                                               sizeof(kCodecs) / sizeof(kCodecs[0]), kCodecs};        \
    return &kTable;                                                                                   \
  }
