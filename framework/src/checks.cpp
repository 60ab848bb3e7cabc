#include <alight/checks.hpp>
#include <alight/param.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace alight {
namespace {

/// What a file that is not a regular file is, for "a folder, not a file".
std::string kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a pipe";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string too_long(double size, size_t max_bytes) {
  return size_text(size) + ", more than the limit of " + size_text(static_cast<double>(max_bytes));
}

/// Opens `path` for reading as a regular file: its descriptor and size, or -1 with `reason`.
int open_regular(const std::string& path, off_t& size, std::string& reason) {
  // O_NONBLOCK: opening a pipe must not wait for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) {
    reason = std::strerror(errno);
    return -1;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    reason = std::strerror(errno);
    ::close(fd);
    return -1;
  }
  if (!S_ISREG(st.st_mode)) {
    reason = kind_of(st.st_mode);
    if (reason != "not a regular file") reason += ", not a file";
    ::close(fd);
    return -1;
  }
  size = st.st_size;
  return fd;
}

}  // namespace

std::optional<std::string> read_file(const std::string& path, size_t max_bytes, std::string& reason) {
  off_t size = 0;
  const int fd = open_regular(path, size, reason);
  if (fd < 0) return std::nullopt;
  if (static_cast<uintmax_t>(size) > max_bytes) {
    reason = too_long(static_cast<double>(size), max_bytes);
    ::close(fd);
    return std::nullopt;
  }
  // Read to the end, not to the size seen: the file may change meanwhile, and
  // must still stay within the limit.
  std::string text(static_cast<size_t>(size) + 1, '\0');
  size_t used = 0;
  for (;;) {
    if (used == text.size()) {
      if (text.size() > max_bytes) {
        reason = too_long(static_cast<double>(text.size()), max_bytes);
        ::close(fd);
        return std::nullopt;
      }
      text.resize(std::min(max_bytes + 1, text.size() * 2));
    }
    const ssize_t n = ::read(fd, text.data() + used, text.size() - used);
    if (n < 0) {
      if (errno == EINTR) continue;
      reason = std::strerror(errno);
      ::close(fd);
      return std::nullopt;
    }
    if (n == 0) break;
    used += static_cast<size_t>(n);
  }
  ::close(fd);
  text.resize(used);
  return text;
}

std::optional<std::string> regular_file_problem(const std::string& path) {
  off_t size = 0;
  std::string reason;
  const int fd = open_regular(path, size, reason);
  if (fd < 0) return reason;
  ::close(fd);
  return std::nullopt;
}

std::string size_text(double bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int unit = 0;
  while (bytes >= 1024 && unit < 6) bytes /= 1024, ++unit;
  char buf[48];
  std::snprintf(buf, sizeof buf, unit == 0 ? "%.0f %s" : "%.3g %s", bytes, units[unit]);
  return buf;
}

std::string short_number(double v) {
  char buf[32];  // "%g" writes at most 13 characters
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string Bounds::text() const {
  return std::string(lo_open ? "(" : "[") + short_number(lo) + ", " + short_number(hi) + "]";
}

std::optional<std::string> Bounds::check(double v) const {
  if (!std::isfinite(v)) return short_number(v) + " is not a finite number";
  if (!contains(v)) return short_number(v) + " is out of range " + text();
  return std::nullopt;
}

std::optional<double> parse_number(std::string_view text) {
  double v = 0;
  if (detail::parse_value(text, v)) return std::nullopt;
  return v;
}

std::optional<std::string> check_number_text(std::string_view text, const Bounds& bounds) {
  double v = 0;
  if (auto err = detail::parse_value(text, v)) return err;  // "'nan' is not a finite number", "'abc' is not a number"
  return bounds.check(v);
}

}  // namespace alight
