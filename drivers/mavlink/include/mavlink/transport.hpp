#pragma once
/// The byte links MAVLink runs over: a non-blocking UDP socket (bound to a
/// local address, sending to a fixed remote address or, without one, to
/// whoever last sent to it, as MAVLink's UDP ends do: the autopilot speaks
/// first) and a serial line (raw, 8N1, at a given baud rate).

#include <mavlink/codec.hpp>

#include <netinet/in.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace mavlink {

/// "host:port" (IPv4, dotted quad) as a socket address; nullopt if malformed.
std::optional<sockaddr_in> parse_endpoint(std::string_view text);
std::string to_string(const sockaddr_in& address);

/// The time on CLOCK_MONOTONIC, and on CLOCK_REALTIME (the time of day) [ns].
int64_t monotonic_ns();
int64_t realtime_ns();

/// What the link stage needs of a link. Neither call blocks.
class Transport {
 public:
  virtual ~Transport() = default;
  /// Bytes waiting, into `buffer`: how many (0: none), −1 on an error (in
  /// `error`); `arrival_ns` gets when they arrived (CLOCK_MONOTONIC): the
  /// kernel's stamp of a datagram, the time of the read of a serial line's bytes.
  virtual long receive(std::span<uint8_t> buffer, std::string& error, int64_t& arrival_ns) = 0;
  /// Sends `bytes` whole; false when it cannot now (no peer yet, a full
  /// line) or on an error (then in `error`).
  virtual bool send(std::span<const uint8_t> bytes, std::string& error) = 0;
  /// How what receive() gives is to be parsed: each read a whole datagram, or
  /// a piece of a stream (for the Parser's constructor).
  virtual Framing framing() const = 0;
};

class UdpLink final : public Transport {
 public:
  UdpLink() = default;
  UdpLink(const UdpLink&) = delete;
  UdpLink& operator=(const UdpLink&) = delete;
  ~UdpLink() override;

  /// Binds to `local`; sends to `remote` if given. False with `error` set on failure.
  bool open(const sockaddr_in& local, const std::optional<sockaddr_in>& remote,
            std::string& error);
  /// One datagram, if one is waiting (its sender becomes the remote where
  /// none was given).
  long receive(std::span<uint8_t> buffer, std::string& error, int64_t& arrival_ns) override;
  /// One datagram to the remote; false when there is none yet.
  bool send(std::span<const uint8_t> bytes, std::string& error) override;
  Framing framing() const override { return Framing::kDatagrams; }
  bool has_remote() const { return remote_.has_value(); }
  /// The local port (the one chosen, when bound to port 0).
  uint16_t local_port() const;

 private:
  int fd_ = -1;
  std::optional<sockaddr_in> remote_;
  bool fixed_remote_ = false;
};

/// A serial line (a UART to the autopilot's telemetry port, a USB adapter):
/// raw bytes, 8 data bits, no parity, one stop bit, optional RTS/CTS.
class SerialLink final : public Transport {
 public:
  SerialLink() = default;
  SerialLink(const SerialLink&) = delete;
  SerialLink& operator=(const SerialLink&) = delete;
  ~SerialLink() override;

  /// Opens `device` at `baud` (one of the standard rates, 9600 … 4000000).
  bool open(const std::string& device, int baud, bool flow_control, std::string& error);
  long receive(std::span<uint8_t> buffer, std::string& error, int64_t& arrival_ns) override;
  /// Writes the frame whole, or nothing when the line's output buffer lacks room.
  bool send(std::span<const uint8_t> bytes, std::string& error) override;
  Framing framing() const override { return Framing::kStream; }

 private:
  int fd_ = -1;
  std::string device_;
};

/// Where a link goes: a serial line if `serial` names one, else UDP.
struct LinkOptions {
  std::string serial;
  int baud = 57600;
  bool flow_control = false;
  std::string bind = "127.0.0.1:14540", remote;  // remote empty: whoever speaks first
};
/// The link `options` name, opened; null with `error` naming the option and
/// the problem ("bind: not an IPv4 host:port: '…'", "serial: /dev/…: …").
std::unique_ptr<Transport> open_link(const LinkOptions& options, std::string& error);

}  // namespace mavlink
