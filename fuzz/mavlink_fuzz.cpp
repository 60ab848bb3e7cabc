// MAVLink frames (drivers/mavlink codec.cpp): the Parser over a stream (a
// serial line, fed in pieces) and over datagrams (UDP), then every message
// unpacked from the frames it gives.
//
// Input: one byte, bit 0 the framing (1: datagrams) and bits 1-7 the size of
// the pieces fed (0: all at once), then the bytes.
// Checked beyond "no crash": a frame has its message's full payload, and an
// unsigned MAVLink 2 frame encoded again parses to the same frame.

#include <mavlink/messages.hpp>

#include <cstdlib>

namespace {

const mavlink::Registry& known() {
  static const mavlink::Registry r = mavlink::common_messages();
  return r;
}

void unpack(const mavlink::Frame& f) {
  const std::span<const uint8_t> p(f.payload);
  switch (f.id) {
    case mavlink::Heartbeat::kDefinition.id: (void)mavlink::Heartbeat::unpack(p); break;
    case mavlink::Attitude::kDefinition.id: (void)mavlink::Attitude::unpack(p); break;
    case mavlink::LocalPositionNed::kDefinition.id: (void)mavlink::LocalPositionNed::unpack(p); break;
    case mavlink::HighresImu::kDefinition.id: (void)mavlink::HighresImu::unpack(p); break;
    case mavlink::Timesync::kDefinition.id: (void)mavlink::Timesync::unpack(p); break;
    case mavlink::SetAttitudeTarget::kDefinition.id: (void)mavlink::SetAttitudeTarget::unpack(p); break;
    case mavlink::LandingTarget::kDefinition.id: (void)mavlink::LandingTarget::unpack(p); break;
    default: std::abort();  // the parser gave a frame of a message it does not know
  }
}

void check_round_trip(const mavlink::Frame& f) {
  const mavlink::Registry::Known* k = known().find(f.id);
  if (!k || f.payload.size() != k->definition.length) std::abort();
  if (f.version != 2 || f.signed_frame) return;
  std::array<uint8_t, mavlink::kMaxFrame> wire;
  const size_t n = mavlink::encode(k->definition, f.seq, f.system, f.component, f.payload, wire);
  mavlink::Parser again(known(), mavlink::Framing::kDatagrams);
  again.feed(std::span<const uint8_t>(wire.data(), n));
  mavlink::Frame g;
  if (!again.next(g) || g.payload != f.payload || g.id != f.id || g.seq != f.seq || g.system != f.system ||
      g.component != f.component)
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const auto framing = data[0] & 1 ? mavlink::Framing::kDatagrams : mavlink::Framing::kStream;
  const size_t piece = data[0] >> 1;
  std::span<const uint8_t> rest(data + 1, size - 1);
  mavlink::Parser parser(known(), framing);
  mavlink::Frame frame;
  while (!rest.empty()) {
    const size_t n = piece ? std::min(piece, rest.size()) : rest.size();
    parser.feed(rest.first(n));
    rest = rest.subspan(n);
    while (parser.next(frame)) {
      unpack(frame);
      check_round_trip(frame);
    }
  }
  const mavlink::Parser::Counts& c = parser.counts();
  if (c.frames > size) std::abort();
  return 0;
}
