#pragma once
/// The ASCII serial protocol of FLIR (formerly Directed Perception) pan/tilt
/// units — PTU-D46, D48, D100, D300 and the E series — as their manuals give
/// it (Directed Perception, "PTU-D46 User's Manual" v2.14.0, 2006, chapter 4;
/// FLIR, "PTU-D300 User's Manual" v2.18/2.19; FLIR, "Pan-Tilt Unit (E Series)
/// Command Reference Manual" v6/v7; docs/ptu.md):
///
/// - a command is letters, an optional signed number and a delimiter (a space
///   or Enter): `PP-500 ` sets the absolute pan position, `PP ` queries it;
/// - positions are counted in steps of the axis' resolution, which `PR ` and
///   `TR ` report in seconds of arc per position (`* 185.1428 seconds arc per
///   Pan position`: 0.0514°); `PN`, `PX`, `TN`, `TX` report the axis limits
///   found at reset, `PS`, `TS` set the speeds in positions per second;
/// - positive pan is to the left, positive tilt up (the manuals' examples:
///   `PO1500` moves 1500 positions left);
/// - every command is answered: `*` and, for a query, the value
///   (terse mode, `FT`: `* 22`; verbose: `* Current pan position is 22`);
///   a refused one `!` and why (`! Maximum allowable Pan position is 3090`);
///   `!P` and `!T` come unasked when an axis hits its limit. The unit echoes
///   what it is sent until `ED` (echo disabled).
///
/// Replies are read as lines ending in a line feed (a carriage return before
/// it dropped). Nothing here touches a device (flir_ptu_stage.hpp does).

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace gimbal {

/// One line from the unit.
struct PtuReply {
  enum class Kind {
    kOk,         ///< `*`, with the value of a query if it has one
    kError,      ///< `! …`: a command refused
    kPanLimit,   ///< `!P`: the pan axis hit its limit (unasked)
    kTiltLimit,  ///< `!T`: the tilt axis hit its limit (unasked)
  };
  Kind kind = Kind::kOk;
  std::string text;               ///< after the `*` or `!`, trimmed
  std::optional<double> number;   ///< the first number in `text`, if any
};

/// A line as a reply: whatever precedes the first `*` or `!` (an echo of the
/// command) is skipped; nullopt for a line with neither.
std::optional<PtuReply> parse_ptu_reply(std::string_view line);

/// Lines out of the bytes a serial line gives, in any pieces.
class PtuLineReader {
 public:
  void feed(std::span<const uint8_t> bytes);
  /// The next whole line (without its line end); false when none is whole yet.
  bool next(std::string& line);
  /// Bytes thrown away: lines longer than kMaxLine (noise, a wrong baud rate).
  uint64_t discarded() const { return discarded_; }
  static constexpr size_t kMaxLine = 256;

 private:
  std::string buffer_;
  uint64_t discarded_ = 0;
};

/// One axis of the unit: positions to angles in landing::PtuState's
/// convention (pan positive to the right, tilt positive down) and back.
/// angle = sign · position · rad_per_position + offset_rad, where sign is −1
/// for a unit standing upright (its positive pan is to the left, positive
/// tilt up) and +1 for one hanging upside down under the vehicle.
struct PtuAxis {
  double rad_per_position = 0;
  int sign = -1;
  double offset_rad = 0;
  long min_position = 0, max_position = 0;  ///< the unit's limits (PN/PX, TN/TX)

  double angle(long position) const { return sign * static_cast<double>(position) * rad_per_position + offset_rad; }
  /// The nearest position of `angle_rad`, within the limits; `clamped` says whether it had to be moved.
  long position(double angle_rad, bool& clamped) const;
  /// The limits as angles, the smaller first.
  double min_angle() const;
  double max_angle() const;
};

/// Seconds of arc [″] in radians.
constexpr double arcsec_to_rad(double arcsec) { return arcsec * 3.14159265358979323846 / (180.0 * 3600.0); }

/// The command `letters` with `value` and the delimiter: "PP-500 ".
std::string ptu_command(std::string_view letters, long value);
/// The query `letters` with the delimiter: "PP ".
std::string ptu_query(std::string_view letters);

}  // namespace gimbal
