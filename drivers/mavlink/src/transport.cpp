#include <mavlink/transport.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <climits>
#include <cstring>
#include <ctime>

namespace mavlink {

namespace {

int64_t clock_ns(clockid_t clock) {
  timespec t{};
  ::clock_gettime(clock, &t);
  return t.tv_sec * 1'000'000'000LL + t.tv_nsec;
}

}  // namespace

int64_t monotonic_ns() { return clock_ns(CLOCK_MONOTONIC); }
int64_t realtime_ns() { return clock_ns(CLOCK_REALTIME); }

std::optional<sockaddr_in> parse_endpoint(std::string_view text) {
  const size_t colon = text.rfind(':');
  if (colon == std::string_view::npos || colon == 0) return std::nullopt;
  const std::string host(text.substr(0, colon));
  const std::string_view port_text = text.substr(colon + 1);
  unsigned port = 0;
  const auto [end, ec] = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (ec != std::errc() || end != port_text.data() + port_text.size() || port > 65535)
    return std::nullopt;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  if (inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1) return std::nullopt;
  return a;
}

std::string to_string(const sockaddr_in& address) {
  char host[INET_ADDRSTRLEN] = "?";
  inet_ntop(AF_INET, &address.sin_addr, host, sizeof host);
  return std::string(host) + ":" + std::to_string(ntohs(address.sin_port));
}

UdpLink::~UdpLink() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpLink::open(const sockaddr_in& local, const std::optional<sockaddr_in>& remote,
                   std::string& error) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) {
    error = std::string("socket: ") + std::strerror(errno);
    return false;
  }
  const int on = 1;  // the kernel stamps each datagram's arrival
  ::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    error = "bind " + to_string(local) + ": " + std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    return false;
  }
  remote_ = remote;
  fixed_remote_ = remote.has_value();
  return true;
}

long UdpLink::receive(std::span<uint8_t> buffer, std::string& error, int64_t& arrival_ns) {
  sockaddr_in from{};
  iovec io{buffer.data(), buffer.size()};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
  msghdr message{};
  message.msg_name = &from;
  message.msg_namelen = sizeof from;
  message.msg_iov = &io;
  message.msg_iovlen = 1;
  message.msg_control = control;
  message.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd_, &message, 0);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return 0;
    // A previous send's ICMP "port unreachable" comes back here on Linux: not fatal.
    if (errno == ECONNREFUSED) return 0;
    error = std::string("recvmsg: ") + std::strerror(errno);
    return -1;
  }
  // The kernel's arrival stamp is on CLOCK_REALTIME: onto CLOCK_MONOTONIC by
  // the two clocks' difference now, read between two monotonic readings (the
  // closest pair of three tries: a preemption between them would skew it).
  arrival_ns = monotonic_ns();
  for (cmsghdr* c = CMSG_FIRSTHDR(&message); c; c = CMSG_NXTHDR(&message, c))
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS) {
      timespec stamp{};
      std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
      int64_t gap = INT64_MAX, mono_minus_real = 0;
      for (int i = 0; i < 3; ++i) {
        const int64_t before = monotonic_ns(), real = realtime_ns(), after = monotonic_ns();
        if (after - before < gap) {
          gap = after - before;
          mono_minus_real = before + gap / 2 - real;
        }
      }
      const int64_t stamped = stamp.tv_sec * 1'000'000'000LL + stamp.tv_nsec + mono_minus_real;
      if (stamped <= arrival_ns && stamped > arrival_ns - 1'000'000'000LL) arrival_ns = stamped;
    }
  if (!fixed_remote_) remote_ = from;
  return static_cast<long>(n);
}

bool UdpLink::send(std::span<const uint8_t> bytes, std::string& error) {
  if (!remote_) return false;
  const ssize_t n = ::sendto(fd_, bytes.data(), bytes.size(), 0,
                             reinterpret_cast<const sockaddr*>(&*remote_), sizeof *remote_);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ECONNREFUSED) return false;
    error = "sendto " + to_string(*remote_) + ": " + std::strerror(errno);
    return false;
  }
  return true;
}

uint16_t UdpLink::local_port() const {
  sockaddr_in a{};
  socklen_t length = sizeof a;
  if (fd_ < 0 || ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &length) != 0) return 0;
  return ntohs(a.sin_port);
}

namespace {

/// The termios speed constant of a baud rate, or 0 if it is not a standard one.
speed_t speed_of(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 576000: return B576000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 1500000: return B1500000;
    case 2000000: return B2000000;
    case 3000000: return B3000000;
    case 4000000: return B4000000;
    default: return 0;
  }
}

}  // namespace

SerialLink::~SerialLink() {
  if (fd_ >= 0) ::close(fd_);
}

bool SerialLink::open(const std::string& device, int baud, bool flow_control, std::string& error) {
  device_ = device;
  const speed_t speed = speed_of(baud);
  if (!speed) {
    error = device + ": " + std::to_string(baud) + " is not a standard baud rate";
    return false;
  }
  fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) {
    error = device + ": " + std::strerror(errno);
    return false;
  }
  termios t{};
  if (::tcgetattr(fd_, &t) != 0) {
    error = device + ": not a serial line (" + std::strerror(errno) + ")";
    ::close(fd_);
    fd_ = -1;
    return false;
  }
  ::cfmakeraw(&t);  // 8 bits, no parity, no echo, no line editing or translation
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~(CSTOPB | CRTSCTS);
  if (flow_control) t.c_cflag |= CRTSCTS;
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  ::cfsetispeed(&t, speed);
  ::cfsetospeed(&t, speed);
  if (::tcsetattr(fd_, TCSANOW, &t) != 0) {
    error = device + ": cannot set " + std::to_string(baud) + " baud (" + std::strerror(errno) + ")";
    ::close(fd_);
    fd_ = -1;
    return false;
  }
  ::tcflush(fd_, TCIOFLUSH);
  return true;
}

long SerialLink::receive(std::span<uint8_t> buffer, std::string& error, int64_t& arrival_ns) {
  arrival_ns = monotonic_ns();  // (when read: bytes may have waited up to the reader's period)
  const ssize_t n = ::read(fd_, buffer.data(), buffer.size());
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return 0;
    error = device_ + ": " + std::strerror(errno);
    return -1;
  }
  return static_cast<long>(n);
}

namespace {
constexpr int kStallMs = 20;  // how long a frame begun may wait for room on the line
}  // namespace

bool SerialLink::send(std::span<const uint8_t> bytes, std::string& error) {
  // A frame goes whole or not at all: half a frame would cost the next one too.
  int queued = 0;
  if (::ioctl(fd_, TIOCOUTQ, &queued) == 0 && queued > 4096) return false;
  size_t at = 0;
  while (at < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + at, bytes.size() - at);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) {
        if (at == 0) return false;
        // The rest of a frame begun: wait for room, a little (a line held by
        // flow control must not hold the stage), then give the frame up.
        pollfd p{fd_, POLLOUT, 0};
        if (::poll(&p, 1, kStallMs) > 0) continue;
        error = device_ + ": output stalled mid-frame for " + std::to_string(kStallMs) + " ms";
        return false;
      }
      error = device_ + ": " + std::strerror(errno);
      return false;
    }
    at += static_cast<size_t>(n);
  }
  return true;
}

std::unique_ptr<Transport> open_link(const LinkOptions& options, std::string& error) {
  if (!options.serial.empty()) {
    auto serial = std::make_unique<SerialLink>();
    if (!serial->open(options.serial, options.baud, options.flow_control, error)) {
      error = "serial: " + error;
      return nullptr;
    }
    return serial;
  }
  const auto local = parse_endpoint(options.bind);
  if (!local) {
    error = "bind: not an IPv4 host:port: '" + options.bind + "'";
    return nullptr;
  }
  std::optional<sockaddr_in> remote;
  if (!options.remote.empty()) {
    remote = parse_endpoint(options.remote);
    if (!remote) {
      error = "remote: not an IPv4 host:port: '" + options.remote + "'";
      return nullptr;
    }
  }
  auto udp = std::make_unique<UdpLink>();
  if (!udp->open(*local, remote, error)) return nullptr;
  return udp;
}

}  // namespace mavlink
