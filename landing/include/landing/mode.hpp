#pragma once
/// The landing controller's modes (the paper's figure 5, and what it leaves
/// open: ABORT and FAILED), with their one table of names. Reports, log lines
/// and DDS taps name a mode through `to_string`; a mode travels in messages as
/// this type, never as a bare int.

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace landing {

/// In the order of figure 5; every transition goes forward, except ABORT's
/// return to AIM. The values are those of landing_msgs/msg/LandingStatus's
/// constants on a DDS tap.
enum class Mode : int32_t {
  kReady = 0,
  kAim,
  kApproach,
  kAlign,
  kDescend,
  kTouchDown,
  kShutOff,
  kAbort,
  kFailed
};

/// Every mode, in order.
inline constexpr std::array<Mode, 9> kModes = {Mode::kReady,   Mode::kAim,     Mode::kApproach,
                                               Mode::kAlign,   Mode::kDescend, Mode::kTouchDown,
                                               Mode::kShutOff, Mode::kAbort,   Mode::kFailed};

/// "READY", "AIM", "APPROACH", "ALIGN", "DESCEND", "TOUCH_DOWN", "SHUT_OFF",
/// "ABORT", "FAILED" (string literals); "UNKNOWN" for a value outside the enum.
const char* to_string(Mode m);

/// The mode named `name` (as `to_string` spells it), or nothing.
std::optional<Mode> parse_mode(std::string_view name);

}  // namespace landing
