#include <gimbal/flir_ptu_protocol.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

namespace gimbal {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

/// The first number in `text` ("185.1428 seconds arc", "Current pan position is -500").
std::optional<double> first_number(std::string_view text) {
  for (size_t i = 0; i < text.size(); ++i) {
    const bool sign = (text[i] == '-' || text[i] == '+') && i + 1 < text.size() &&
                      std::isdigit(static_cast<unsigned char>(text[i + 1]));
    if (!sign && !std::isdigit(static_cast<unsigned char>(text[i]))) continue;
    const std::string number(text.substr(i, std::min<size_t>(text.size() - i, 32)));
    char* end = nullptr;
    const double v = std::strtod(number.c_str(), &end);
    if (end != number.c_str() && std::isfinite(v)) return v;
    return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace

std::optional<PtuReply> parse_ptu_reply(std::string_view line) {
  const size_t at = line.find_first_of("*!");
  if (at == std::string_view::npos) return std::nullopt;
  PtuReply r;
  const std::string_view rest = line.substr(at + 1);
  if (line[at] == '*') {
    r.kind = PtuReply::Kind::kOk;
  } else if (!rest.empty() && (rest[0] == 'P' || rest[0] == 'T') && trim(rest.substr(1)).empty()) {
    r.kind = rest[0] == 'P' ? PtuReply::Kind::kPanLimit : PtuReply::Kind::kTiltLimit;
  } else {
    r.kind = PtuReply::Kind::kError;
  }
  r.text = std::string(trim(rest));
  r.number = first_number(r.text);
  return r;
}

void PtuLineReader::feed(std::span<const uint8_t> bytes) {
  buffer_.append(bytes.begin(), bytes.end());
  // A line that never ends (noise, a wrong baud rate) cannot grow for ever.
  const size_t end = buffer_.rfind('\n');
  const size_t open = end == std::string::npos ? buffer_.size() : buffer_.size() - end - 1;
  if (open > kMaxLine) {
    discarded_ += open;
    buffer_.erase(buffer_.size() - open);
  }
}

bool PtuLineReader::next(std::string& line) {
  const size_t end = buffer_.find('\n');
  if (end == std::string::npos) return false;
  line.assign(buffer_, 0, end);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  buffer_.erase(0, end + 1);
  return true;
}

long PtuAxis::position(double angle_rad, bool& clamped) const {
  const double p = std::round((angle_rad - offset_rad) / (sign * rad_per_position));
  const double lo = static_cast<double>(min_position), hi = static_cast<double>(max_position);
  clamped = !(p >= lo && p <= hi);
  return static_cast<long>(std::clamp(std::isnan(p) ? 0.0 : p, lo, hi));
}

double PtuAxis::min_angle() const { return std::min(angle(min_position), angle(max_position)); }
double PtuAxis::max_angle() const { return std::max(angle(min_position), angle(max_position)); }

std::string ptu_command(std::string_view letters, long value) {
  return std::string(letters) + std::to_string(value) + " ";
}

std::string ptu_query(std::string_view letters) { return std::string(letters) + " "; }

}  // namespace gimbal
