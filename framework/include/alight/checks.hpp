#pragma once
/// Checks of what a user hands in — files and numbers — made before any work
/// starts, each failure said with the reason, for a message that names the
/// file or the option:
///
///     std::string reason;
///     auto text = alight::read_file(path, alight::kMaxTextFileBytes, reason);
///     if (!text) return path + ": cannot read the pad file: " + reason;
///
///     if (auto err = alight::Bounds::closed(0, 1e9).check(duration_s)) return "--duration: " + *err;

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace alight {

/// The most a text file read whole may hold (graph files and their includes,
/// pads, calibrations, keys) [bytes].
inline constexpr size_t kMaxTextFileBytes = size_t{16} << 20;

/// The longest time a graph file or an option may give [s]: 31 years (int64
/// nanoseconds, alight's time, hold 292).
inline constexpr double kMaxSeconds = 1e9;

/// The whole of the regular file `path`, when it holds at most `max_bytes`.
/// Anything else — missing, a folder, a device, a pipe (never waited on), too
/// long — gives nullopt with `reason` set to why, without the path:
/// strerror's text ("No such file or directory"), "a folder, not a file",
/// "a character device, not a file", "20.5 MiB, more than the limit of 16 MiB".
std::optional<std::string> read_file(const std::string& path, size_t max_bytes, std::string& reason);

/// The reason a regular file at `path` cannot be opened (as read_file says it),
/// or nothing when it can: for files that others read (images, libraries).
std::optional<std::string> regular_file_problem(const std::string& path);

/// `bytes` for a person: "512 bytes", "3.2 KiB", "16 MiB", "1.5 GiB".
std::string size_text(double bytes);

/// `v` as printf's "%g" writes it: at most 6 significant digits, an exponent
/// past them ("0.25", "1e+300", "nan", "-inf"): never 309 digits.
std::string short_number(double v);

/// A closed or half-open interval of allowed values, with the message for a
/// value outside it.
struct Bounds {
  double lo = 0, hi = 0;
  bool lo_open = false;  ///< lo itself not allowed: (lo, hi]

  static constexpr Bounds closed(double lo, double hi) { return {lo, hi, false}; }
  /// (lo, hi]: for what must be more than lo (a positive duration: above(0, …)).
  static constexpr Bounds above(double lo, double hi) { return {lo, hi, true}; }

  bool contains(double v) const { return (lo_open ? v > lo : v >= lo) && v <= hi; }
  /// "[0, 1e+09]", "(0, 1e+09]".
  std::string text() const;
  /// Nothing when `v` is finite and inside; else "nan is not a finite number",
  /// "1e+10 is out of range (0, 1e+09]".
  std::optional<std::string> check(double v) const;
};

/// The same for a number given as text (an option's value): "'abc' is not a number" as well.
std::optional<std::string> check_number_text(std::string_view text, const Bounds& bounds);

/// Parses `text` as a finite number (a leading '+' and surrounding blanks
/// allowed); nothing if it is not one.
std::optional<double> parse_number(std::string_view text);

}  // namespace alight
