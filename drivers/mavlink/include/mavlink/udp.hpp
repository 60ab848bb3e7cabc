#pragma once
/// A non-blocking UDP socket for MAVLink: bound to a local address, sending
/// to a fixed remote address or, without one, to whoever last sent to it (as
/// MAVLink's UDP ends do: the autopilot speaks first).

#include <netinet/in.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace mavlink {

/// "host:port" (IPv4, dotted quad) as a socket address; nullopt if malformed.
std::optional<sockaddr_in> parse_endpoint(std::string_view text);
std::string to_string(const sockaddr_in& address);

class UdpLink {
 public:
  UdpLink() = default;
  UdpLink(const UdpLink&) = delete;
  UdpLink& operator=(const UdpLink&) = delete;
  ~UdpLink();

  /// Binds to `local`; sends to `remote` if given. False with `error` set on failure.
  bool open(const sockaddr_in& local, const std::optional<sockaddr_in>& remote,
            std::string& error);
  /// One datagram into `buffer`, if one is waiting: its length, else 0 (−1 on
  /// an error, in `error`). Remembers its sender as the remote where none was given.
  long receive(std::span<uint8_t> buffer, std::string& error);
  /// Sends `bytes` to the remote; false when there is none yet (or on an error, in `error`).
  bool send(std::span<const uint8_t> bytes, std::string& error);
  bool has_remote() const { return remote_.has_value(); }
  /// The local port (the one chosen, when bound to port 0).
  uint16_t local_port() const;

 private:
  int fd_ = -1;
  std::optional<sockaddr_in> remote_;
  bool fixed_remote_ = false;
};

}  // namespace mavlink
