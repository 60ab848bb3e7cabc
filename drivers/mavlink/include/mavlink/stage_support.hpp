#pragma once
/// What the stages on a MAVLink link (mavlink.link, gimbal.mavlink) share:
/// the link's parameters, the read loop, the report's counts.

#include <mavlink/codec.hpp>
#include <mavlink/transport.hpp>

#include <alight/alight.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <utility>

namespace mavlink {

struct LinkParams {
  std::string bind, remote, serial;
  int baud = 57600;
  bool flow_control = false;

  /// `peer`: what is at the other end ("the autopilot", "the gimbal").
  void declare(alight::StageSpec& spec, const std::string& default_bind, const std::string& peer) {
    bind = default_bind;
    spec.param("bind", &bind).doc("local address to receive on, host:port (IPv4)");
    spec.param("remote", &remote)
        .doc(peer +
             "'s address, host:port; empty: whoever sends to us first (nothing is sent before)");
    spec.param("serial", &serial)
        .doc("serial device to " + peer + " (e.g. /dev/ttyAMA0); empty: UDP (bind, remote)");
    spec.param("baud", &baud)
        .range(9600, 4000000)
        .unit("bit/s")
        .doc("the serial line's rate (a standard one)");
    spec.param("flow_control", &flow_control).doc("RTS/CTS on the serial line");
  }
  /// The link they name (the serial device's path resolved as the graph's files are).
  LinkOptions options(alight::Context& ctx) const {
    LinkOptions o;
    if (!serial.empty()) o.serial = ctx.resolve_path(serial);
    o.baud = baud;
    o.flow_control = flow_control;
    o.bind = bind;
    o.remote = remote;
    return o;
  }
};

/// Frames `m` from `system`/`component` with sequence number `seq` and sends
/// it on `link`. True when sent (`seq` then rises); false when there is no peer
/// yet or the send failed: every failure counted in `send_errors`, the first
/// told as a warning (a link that drops a frame must not stop the graph).
template <typename Message>
bool send_message(alight::Context& ctx, Transport& link, const Message& m, uint8_t system, uint8_t component,
                  uint8_t& seq, uint64_t& send_errors) {
  std::array<uint8_t, kMaxFrame> bytes;
  const size_t n = encode(m, seq, system, component, bytes);
  std::string error;
  if (!link.send(std::span<const uint8_t>(bytes.data(), n), error)) {
    if (!error.empty() && send_errors++ == 0) ctx.warn(error + " (told once)");
    return false;
  }
  ++seq;
  return true;
}

/// Every frame waiting on `link`, in at most `max_reads` reads a run (so that
/// a flood cannot hold the stage), each handed to `handle(arrival)` with its
/// read's arrival on the graph's clock: the kernel's stamp (a datagram's) or
/// the read's time with the real-time clock, the run's time with sim. False
/// with `error` set on a link error.
template <typename Handle>
bool read_frames(alight::Context& ctx, Transport& link, Parser& parser, Frame& frame, std::span<uint8_t> buffer,
                 int max_reads, std::string& error, Handle&& handle) {
  const bool realtime = ctx.clock() == alight::ClockKind::kRealtime;
  for (int i = 0; i < max_reads; ++i) {
    int64_t arrival = 0;
    const long n = link.receive(buffer, error, arrival);
    if (n < 0) return false;
    if (n == 0) break;
    parser.feed(std::span<const uint8_t>(buffer.data(), static_cast<size_t>(n)));
    arrival = realtime ? std::min(arrival, ctx.now().ns) : ctx.now().ns;
    while (parser.next(frame)) handle(arrival);
  }
  return true;
}

/// A stage's counts as one JSON object for its report: {"name":value,...}.
inline std::string counts_json(std::initializer_list<std::pair<const char*, uint64_t>> counts) {
  std::string json = "{";
  for (const auto& [key, value] : counts)
    json += (json.size() > 1 ? ",\"" : "\"") + std::string(key) + "\":" + std::to_string(value);
  return json + "}";
}

}  // namespace mavlink
