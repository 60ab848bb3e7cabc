#pragma once
// What gimbal.mavlink and gimbal.flir_ptu share: sim.ptu's ports, the
// commanded range, and each command checked and held to it.

#include <landing/angles.hpp>
#include <landing/messages.hpp>

#include <alight/alight.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

namespace gimbal {

/// The ports of the simulated unit (sim.ptu) — command (PtuCommand, latest,
/// optional), state (PtuState) — and the range [pan_min, pan_max] ×
/// [tilt_min, tilt_max] commands are held to (angles as landing::PtuState's).
struct PanTiltPorts {
  alight::Input<landing::PtuCommand> command;
  alight::Output<landing::PtuState> state;
  double pan_min = -180, pan_max = 180, tilt_min = -15, tilt_max = 96;  // [deg]
  uint64_t bad_commands = 0, clamped = 0;  ///< clamped: counted by the stage

  void declare(alight::StageSpec& spec, const std::string& state_doc) {
    command = spec.input<landing::PtuCommand>("command").optional().doc("where to point");
    state = spec.output<landing::PtuState>("state").doc(state_doc);
    spec.param("pan_min_deg", &pan_min).range(-360, 360).unit("deg").doc("pan commanded at least");
    spec.param("pan_max_deg", &pan_max).range(-360, 360).unit("deg").doc("pan commanded at most");
    spec.param("tilt_min_deg", &tilt_min)
        .range(-180, 180)
        .unit("deg")
        .doc("tilt commanded at least (up)");
    spec.param("tilt_max_deg", &tilt_max)
        .range(-180, 180)
        .unit("deg")
        .doc("tilt commanded at most (down)");
  }
  /// What is wrong with the range, if anything (for start()).
  std::optional<std::string> problem() const {
    if (!(pan_min < pan_max)) return "pan_min_deg must be below pan_max_deg";
    if (!(tilt_min < tilt_max)) return "tilt_min_deg must be below tilt_max_deg";
    return std::nullopt;
  }

  struct PanTilt {
    double pan, tilt;  ///< [rad]
    bool clamped;      ///< moved into the range (the stage counts it, with its device's own limits)
  };
  /// The fresh command, if there is one, held to the range. One that is not
  /// finite is not returned: `status` is then the stage error (counted in
  /// `bad_commands`).
  std::optional<PanTilt> next_command(alight::Status& status) {
    if (!command.connected() || !command.fresh()) return std::nullopt;
    const landing::PtuCommand& c = *command.latest();
    if (!std::isfinite(c.pan_rad) || !std::isfinite(c.tilt_rad)) {
      ++bad_commands;
      status = alight::Status::error("command: pan or tilt is not finite (seq " + std::to_string(c.header.seq) +
                                     "); not sent");
      return std::nullopt;
    }
    PanTilt held{std::clamp(c.pan_rad, pan_min * landing::kDeg, pan_max * landing::kDeg),
                 std::clamp(c.tilt_rad, tilt_min * landing::kDeg, tilt_max * landing::kDeg), false};
    held.clamped = held.pan != c.pan_rad || held.tilt != c.tilt_rad;
    return held;
  }
};

}  // namespace gimbal
