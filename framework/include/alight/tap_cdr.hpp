#pragma once
/// A tap codec from a conversion to a fastddsgen-generated type (alight/tap.hpp).
///
///     void to_dds(const landing::PtuState& m, const alight_tap_context& ctx, landing_msgs::msg::PtuState& out);
///     ALIGHT_TAP_CODEC(landing::PtuState, "landing_msgs::msg::PtuState", idl_text,
///                      (&alight::cdr_codec<landing::PtuState, landing_msgs::msg::PtuState, &to_dds>))
///
/// A plugin that includes this links fastcdr (and the generated types).

#include <alight/tap.hpp>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

namespace alight {

/// Fills `header` (a generated std_msgs::msg::Header) from an alight Header.
template <class RosHeader>
void fill_header(RosHeader& header, const alight_tap_context& ctx, const Header& h, const char* frame_id) {
  TapStamp s = tap_stamp(ctx, h.stamp);
  header.stamp().sec(s.sec);
  header.stamp().nanosec(s.nanosec);
  header.frame_id(frame_id);
}

/// Serialise function of a codec: converts with `Convert`, then writes CDR
/// (little endian, with the encapsulation header). `Convert` returns false to publish
/// nothing for this message.
template <class T, class Dds, bool (*Convert)(const T&, const alight_tap_context&, Dds&)>
size_t cdr_codec(const void* message, const alight_tap_context* ctx, unsigned char* out, size_t capacity) noexcept {
  try {
    Dds d;
    if (!Convert(*static_cast<const T*>(message), *ctx, d)) return 0;
    const size_t needed = Dds::getCdrSerializedSize(d) + 4;
    if (needed > capacity) return needed;
    eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(out), capacity);
    eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
    cdr.serialize_encapsulation();
    d.serialize(cdr);
    return cdr.getSerializedDataLength();
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return capacity * 2 + 64;
  } catch (...) {
    return 0;
  }
}

}  // namespace alight
