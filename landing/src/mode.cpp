#include <landing/mode.hpp>

namespace landing {

const char* to_string(Mode m) {
  switch (m) {
    case Mode::kReady:
      return "READY";
    case Mode::kAim:
      return "AIM";
    case Mode::kApproach:
      return "APPROACH";
    case Mode::kAlign:
      return "ALIGN";
    case Mode::kDescend:
      return "DESCEND";
    case Mode::kTouchDown:
      return "TOUCH_DOWN";
    case Mode::kShutOff:
      return "SHUT_OFF";
    case Mode::kAbort:
      return "ABORT";
    case Mode::kFailed:
      return "FAILED";
  }
  return "UNKNOWN";
}

std::optional<Mode> parse_mode(std::string_view name) {
  for (Mode m : kModes)
    if (to_string(m) == name) return m;
  return std::nullopt;
}

}  // namespace landing
