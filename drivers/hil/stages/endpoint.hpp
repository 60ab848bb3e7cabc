#pragma once
// What the stand-ins of the rehearsal share: one MAVLink component on a UDP
// link (or a serial line), its frames read and its messages sent.

#include <mavlink/codec.hpp>
#include <mavlink/messages.hpp>
#include <mavlink/stage_support.hpp>
#include <mavlink/transport.hpp>

#include <alight/alight.hpp>

#include <array>
#include <memory>
#include <string>

namespace hil {

/// A MAVLink component (`system`, `component`) on a link: open() at start,
/// read() each run, send() each message. Counts for the report.
class Endpoint {
 public:
  /// `peer` names the other end for the parameters' docs ("the vehicle's mavlink.link").
  void declare(alight::StageSpec& spec, const std::string& default_bind, const std::string& peer,
               int default_component) {
    link_params_.declare(spec, default_bind, peer);
    spec.param("system_id", &system_).range(1, 255).doc("our MAVLink system id");
    component_ = default_component;
    spec.param("component_id", &component_).range(1, 255).doc("our MAVLink component id");
  }

  alight::Status open(alight::Context& ctx) {
    std::string error;
    link_ = mavlink::open_link(link_params_.options(ctx), error);
    if (!link_) return alight::Status::error(error);
    parser_ = mavlink::Parser(registry_, link_->framing());
    return alight::Status::ok();
  }

  /// Every frame waiting, each handed to `handle(frame, arrival)`.
  template <typename Handle>
  alight::Status read(alight::Context& ctx, Handle&& handle) {
    std::string error;
    if (!mavlink::read_frames(ctx, *link_, parser_, frame_, datagram_, kMaxReads, error,
                              [&](int64_t arrival) { handle(frame_, arrival); }))
      return alight::Status::error(error);
    return alight::Status::ok();
  }

  /// Framed and sent; false when there is no peer yet or the send failed (told once).
  template <typename Message>
  bool send(alight::Context& ctx, const Message& m) {
    const bool sent = mavlink::send_message(ctx, *link_, m, static_cast<uint8_t>(system_),
                                            static_cast<uint8_t>(component_), seq_, send_errors_);
    if (sent) ++sent_;
    else ++unsent_;
    return sent;
  }

  uint8_t system() const { return static_cast<uint8_t>(system_); }
  const mavlink::Parser::Counts& counts() const { return parser_.counts(); }
  uint64_t sent() const { return sent_; }
  uint64_t unsent() const { return unsent_; }
  uint64_t send_errors() const { return send_errors_; }

 private:
  static constexpr int kMaxReads = 64;

  mavlink::LinkParams link_params_;
  int system_ = 1;
  int component_ = 0;
  std::unique_ptr<mavlink::Transport> link_;
  mavlink::Registry registry_ = mavlink::common_messages();
  mavlink::Parser parser_{registry_};
  mavlink::Frame frame_;
  std::array<uint8_t, 65536> datagram_{};
  uint8_t seq_ = 0;
  uint64_t sent_ = 0, unsent_ = 0, send_errors_ = 0;
};

/// Milliseconds since a pretended boot, as an autopilot stamps its messages:
/// the graph's time plus `boot_age_s`, so that the clocks differ as two machines' do.
inline uint32_t boot_ms(alight::Time t, double boot_age_s) {
  return static_cast<uint32_t>((t.ns + static_cast<int64_t>(boot_age_s * 1e9)) / 1'000'000);
}

}  // namespace hil
