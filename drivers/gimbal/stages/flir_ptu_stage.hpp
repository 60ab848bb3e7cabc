#pragma once
// gimbal.flir_ptu: a FLIR (Directed Perception) pan/tilt unit on a serial line.

#include "pan_tilt_ports.hpp"

#include <gimbal/flir_ptu_protocol.hpp>

#include <mavlink/stage_support.hpp>
#include <mavlink/transport.hpp>

#include <landing/angles.hpp>
#include <landing/messages.hpp>

#include <alight/alight.hpp>
#include <alight/checks.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <optional>
#include <string>
#include <tuple>
#include <utility>

namespace gimbal {

/// A FLIR (formerly Directed Perception) pan/tilt unit — PTU-D46 (the paper's
/// kind), D48, D100, D300, E series — on its RS-232 port, in the place of the
/// simulated pan/tilt unit (sim.ptu, the same ports), in the ASCII protocol of
/// flir_ptu_protocol.hpp. At start: echo off (ED), terse replies (FT), each
/// axis' resolution (PR, TR) and limits (PN, PX, TN, TX), the speeds if given
/// (PS, TS): a unit that does not answer, or refuses, fails the start. Then
/// each run: a fresh command as absolute positions (PP, TP), held to the
/// commanded range and the unit's limits, and one position query pair (PP, TP)
/// in flight at a time (a slow line is queried as fast as it answers), each
/// answered pair a PtuState stamped half way through its round trip, the
/// rates from the last two. A request unanswered for reply_timeout_ms, a
/// refusal and an axis at its limit (!P, !T) are stage errors.
/// Inputs:  command (landing::PtuCommand, latest, optional).
/// Outputs: state (landing::PtuState).
/// Graph:   <stage name="ptu" type="gimbal.flir_ptu" rate_hz="50">
///            <param name="serial" value="/dev/ttyUSB0"/></stage>
class FlirPtuStage final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    ports_.declare(spec, "the unit's positions as angles, and rates");
    spec.param("serial", &serial_).doc("the unit's serial device, e.g. /dev/ttyUSB0 (required)");
    spec.param("baud", &baud_)
        .range(9600, 4000000)
        .unit("bit/s")
        .doc("the serial line's rate (the units' factory setting: 9600)");
    spec.param("flow_control", &flow_control_).doc("RTS/CTS on the serial line");
    spec.param("reply_timeout_ms", &reply_timeout_)
        .range(10, 10000)
        .unit("ms")
        .doc("a request unanswered this long is a stage error (at start: the start fails)");
    spec.param("pan_speed_deg_s", &pan_speed_)
        .range(0, 1000)
        .unit("deg/s")
        .doc("the pan speed to set (PS); 0: leave the unit's");
    spec.param("tilt_speed_deg_s", &tilt_speed_)
        .range(0, 1000)
        .unit("deg/s")
        .doc("the tilt speed to set (TS); 0: leave the unit's");
    spec.param("mount", &mount_)
        .one_of({"upright", "inverted"})
        .doc(
            "upright: the unit's positive pan is to the left and positive tilt up (its "
            "manuals'); inverted: hung upside down under the vehicle (both reversed)");
    spec.param("tilt_offset_deg", &tilt_offset_)
        .range(-180, 180)
        .unit("deg")
        .doc("the tilt of the unit's tilt position 0 (down positive)");
  }

  alight::Status validate() const override {
    if (const auto problem = ports_.problem()) return alight::Status::error(*problem);
    return alight::Status::ok();
  }

  alight::Status start(alight::Context& ctx) override {
    name_ = ctx.stage_name();
    if (serial_.empty())
      return alight::Status::error("serial: the unit's serial device is required");
    const std::string device = ctx.resolve_path(serial_);
    std::string error;
    if (!line_.open(device, baud_, flow_control_, error))
      return alight::Status::error("serial: " + error);
    where_ = device + " at " + std::to_string(baud_) + " bit/s";
    // The unit's settings, one request at a time.
    for (const char* setup : {"ED", "FT"})
      if (!request(ptu_query(setup), error)) return alight::Status::error(error);
    const int sign = mount_ == "upright" ? -1 : 1;
    for (auto [axis, letter] : {std::pair{&pan_, 'P'}, std::pair{&tilt_, 'T'}}) {
      axis->sign = sign;
      const std::string l(1, letter);
      const std::optional<double> arcsec = request_number(l + "R", error);
      if (!arcsec) return alight::Status::error(error);
      if (!(*arcsec > 0 && *arcsec < 3600 * 360))
        return alight::Status::error(l + "R: a resolution of " + alight::short_number(*arcsec) +
                                     " seconds of arc per position is not one");
      axis->rad_per_position = arcsec_to_rad(*arcsec);
      const std::optional<double> lo = request_number(l + "N", error), hi = lo ? request_number(l + "X", error) : lo;
      if (!lo || !hi) return alight::Status::error(error);
      if (!(*lo < *hi)) return alight::Status::error(l + "N, " + l + "X: the limits " + alight::short_number(*lo) +
                                                     ", " + alight::short_number(*hi) + " are not a range");
      axis->min_position = std::lround(*lo);
      axis->max_position = std::lround(*hi);
    }
    tilt_.offset_rad = tilt_offset_ * landing::kDeg;
    for (auto [speed, axis, letters] :
         {std::tuple{pan_speed_, &pan_, "PS"}, std::tuple{tilt_speed_, &tilt_, "TS"}})
      if (speed > 0 && !request(ptu_command(letters, std::lround(speed * landing::kDeg /
                                                                 axis->rad_per_position)),
                                error))
        return alight::Status::error(error);
    return alight::Status::ok();
  }

  alight::Status process(alight::Context& ctx) override {
    std::string error;
    alight::Status status = read_replies(ctx);
    if (!pending_.empty() &&
        alight::seconds(ctx.now() - pending_.front().sent) * 1e3 >= reply_timeout_) {
      ++timeouts_;
      const std::string what = pending_.front().text;
      pending_.clear();
      have_pan_ = false;
      return alight::Status::error("no reply to '" + what + "' within " +
                                   alight::short_number(reply_timeout_) + " ms (is the unit on " +
                                   where_ + " and powered?)");
    }
    if (const auto c = ports_.next_command(status)) send_command(ctx, *c);
    // One position query pair in flight at a time.
    if (std::none_of(pending_.begin(), pending_.end(), [](const Pending& p) { return p.query; }))
      if (write(ctx, {Pending{ptu_query("PP"), ctx.now(), true}, Pending{ptu_query("TP"), ctx.now(), true}}))
        ++queries_;
    return status;
  }

  void report(alight::Report& r) const override {
    r.add_json(name_, mavlink::counts_json({
        {"queries", queries_},         {"states", states_},           {"replies", replies_},
        {"commands_sent", commands_},  {"commands_clamped", ports_.clamped}, {"commands_unsent", commands_unsent_},
        {"bad_commands", ports_.bad_commands}, {"refused", refused_},       {"limit_hits", limit_hits_},
        {"timeouts", timeouts_},       {"unparsed_lines", unparsed_}, {"discarded_bytes", reader_.discarded()}}));
  }

 private:
  /// A request sent and not answered yet: its text, when it went, whether it is a position query.
  struct Pending {
    std::string text;
    alight::Time sent;
    bool query = false;
  };

  /// At start: `text` sent, its reply waited for (reply_timeout_ms at most);
  /// nullopt with `error` on a refusal or no reply.
  std::optional<PtuReply> request(const std::string& text, std::string& error) {
    if (!line_.send(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()), error)) {
      error = "cannot write '" + text + "' to " + where_ + (error.empty() ? "" : ": " + error);
      return std::nullopt;
    }
    const int64_t deadline = mavlink::monotonic_ns() + static_cast<int64_t>(reply_timeout_ * 1e6);
    std::array<uint8_t, 256> bytes;
    std::string line;
    while (mavlink::monotonic_ns() < deadline) {
      int64_t arrival = 0;
      const long n = line_.receive(bytes, error, arrival);
      if (n < 0) return std::nullopt;
      reader_.feed(std::span<const uint8_t>(bytes.data(), static_cast<size_t>(n)));
      while (reader_.next(line))
        if (std::optional<PtuReply> reply = parse_ptu_reply(line)) {
          if (reply->kind == PtuReply::Kind::kOk) return reply;
          error = "'" + text + "': the unit answered '!" + reply->text + "'";
          return std::nullopt;
        }
      if (n == 0) usleep(1000);
    }
    error = "no reply to '" + text + "' within " + alight::short_number(reply_timeout_) +
            " ms: is the unit on " + where_ + " and powered?";
    return std::nullopt;
  }
  std::optional<double> request_number(const std::string& letters, std::string& error) {
    const std::optional<PtuReply> reply = request(ptu_query(letters), error);
    if (reply && !reply->number) error = letters + ": no number in the reply '" + reply->text + "'";
    return reply ? reply->number : std::nullopt;
  }

  /// Every reply waiting, each to the oldest request pending.
  alight::Status read_replies(alight::Context& ctx) {
    std::array<uint8_t, 1024> bytes;
    std::string error, line;
    for (int i = 0; i < kMaxReads; ++i) {
      int64_t arrival = 0;
      const long n = line_.receive(bytes, error, arrival);
      if (n < 0) return alight::Status::error(error);
      if (n == 0) break;
      reader_.feed(std::span<const uint8_t>(bytes.data(), static_cast<size_t>(n)));
    }
    alight::Status status = alight::Status::ok();
    while (reader_.next(line)) {
      const std::optional<PtuReply> reply = parse_ptu_reply(line);
      if (!reply) {
        unparsed_ += !line.empty();
        continue;
      }
      if (reply->kind == PtuReply::Kind::kPanLimit || reply->kind == PtuReply::Kind::kTiltLimit) {
        ++limit_hits_;  // unasked: no request is answered by it
        status = alight::Status::error(std::string(reply->kind == PtuReply::Kind::kPanLimit ? "pan" : "tilt") +
                                       " axis at its limit (!" + reply->text + ")");
        continue;
      }
      if (pending_.empty()) {
        ++unparsed_;
        continue;
      }
      ++replies_;
      const Pending asked = pending_.front();
      pending_.pop_front();
      if (reply->kind == PtuReply::Kind::kError) {
        ++refused_;
        have_pan_ = false;
        status = alight::Status::error("'" + asked.text + "': the unit answered '!" + reply->text + "'");
      } else if (asked.query) {
        if (!reply->number) {
          ++unparsed_;
          have_pan_ = false;
        } else if (asked.text[0] == 'P') {
          pan_position_ = std::lround(*reply->number);
          pan_asked_ = asked.sent;
          have_pan_ = true;
        } else if (have_pan_) {
          emit_state(ctx, std::lround(*reply->number));
          have_pan_ = false;
        }
      }
    }
    return status;
  }

  /// The answered pair as a PtuState, stamped half way through its round trip.
  void emit_state(alight::Context& ctx, long tilt_position) {
    landing::PtuState s;
    s.header.stamp.ns = pan_asked_.ns + (ctx.now().ns - pan_asked_.ns) / 2;
    s.pan_rad = pan_.angle(pan_position_);
    s.tilt_rad = tilt_.angle(tilt_position);
    if (last_state_ && s.header.stamp.ns > last_state_->header.stamp.ns) {
      const double dt = 1e-9 * static_cast<double>(s.header.stamp.ns - last_state_->header.stamp.ns);
      s.pan_rate_rad_s = (s.pan_rad - last_state_->pan_rad) / dt;
      s.tilt_rate_rad_s = (s.tilt_rad - last_state_->tilt_rad) / dt;
    }
    last_state_ = s;
    ports_.state.send(std::move(s));
    ++states_;
  }

  void send_command(alight::Context& ctx, PanTiltPorts::PanTilt c) {
    bool pan_clamped = false, tilt_clamped = false;
    const long p = pan_.position(c.pan, pan_clamped), t = tilt_.position(c.tilt, tilt_clamped);
    ports_.clamped += c.clamped || pan_clamped || tilt_clamped;  // the range's, or the unit's limits
    if (write(ctx, {Pending{ptu_command("PP", p), ctx.now()}, Pending{ptu_command("TP", t), ctx.now()}}))
      ++commands_;
    else
      ++commands_unsent_;
  }

  /// The requests written as one piece (or not at all, when the line is full), then pending.
  bool write(alight::Context& ctx, std::initializer_list<Pending> requests) {
    std::string text, error;
    for (const Pending& r : requests) text += r.text;
    if (!line_.send(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()), error)) {
      if (!error.empty() && write_errors_++ == 0) ctx.warn(error + " (told once)");
      return false;
    }
    pending_.insert(pending_.end(), requests.begin(), requests.end());
    return true;
  }

  static constexpr int kMaxReads = 16;

  PanTiltPorts ports_;
  std::string serial_;
  std::string mount_ = "upright";
  int baud_ = 9600;
  bool flow_control_ = false;
  double reply_timeout_ = 500;
  double pan_speed_ = 0;
  double tilt_speed_ = 0;
  double tilt_offset_ = 0;

  std::string name_, where_;
  mavlink::SerialLink line_;
  PtuLineReader reader_;
  PtuAxis pan_, tilt_;
  std::deque<Pending> pending_;
  long pan_position_ = 0;
  alight::Time pan_asked_{};
  bool have_pan_ = false;
  std::optional<landing::PtuState> last_state_;
  uint64_t queries_ = 0, states_ = 0, replies_ = 0, commands_ = 0, commands_unsent_ = 0, refused_ = 0, limit_hits_ = 0, timeouts_ = 0, unparsed_ = 0, write_errors_ = 0;
};

}  // namespace gimbal
