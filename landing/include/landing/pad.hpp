#pragma once
/// The landing pad: triplets of black discs with white inner code discs (PAD.md).
/// One loader for every tool that draws, renders or detects a pad.

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace landing {

/// One black disc, in the pad frame (z = 0 plane, metres).
struct PadDisc {
  int triplet = 0;               ///< k
  int index = 0;                 ///< j = 0, 1, 2 (counter-clockwise seen from above)
  Eigen::Vector2d center{0, 0};  ///< [m]
  double radius = 0;             ///< [m]
  int code = 0;                  ///< index into Pad::inner_ratios; 0 = solid
  double inner_radius = 0;       ///< white inner disc [m]; 0 when solid
};

struct PadTriplet {
  int id = 0;
  double disc_radius = 0;   ///< r_k [m]
  double side = 0;          ///< d_k, distance between disc centres [m]
  double circumradius = 0;  ///< R_k = d_k / √3 [m]
  double rotation = 0;      ///< [rad]
  std::array<int, 3> codes{};
  std::array<PadDisc, 3> discs{};
};

class Pad {
 public:
  /// Reads and checks a pad file. On failure returns nullopt and sets `error` to
  /// "file:line: what" (overlapping discs, codes ambiguous under rotation,
  /// unknown elements or attributes, bad values).
  static std::optional<Pad> load(const std::string& path, std::string& error);
  static std::optional<Pad> parse(const std::string& xml, const std::string& path, std::string& error);

  /// The most triplets a pad may have (identification and the checks here
  /// grow with their square), and its largest side [m].
  static constexpr size_t kMaxTriplets = 64;
  static constexpr double kMaxSize = 100;

  /// The project's default pad file: pads/witas5.xml of the source tree or of
  /// the install prefix, found relative to the running executable.
  static std::string default_path();

  const std::string& name() const { return name_; }
  double size() const { return size_; }  ///< side of the white square [m]
  const std::vector<PadTriplet>& triplets() const { return triplets_; }
  const std::vector<double>& inner_ratios() const { return inner_ratios_; }
  /// All discs of all triplets.
  std::vector<PadDisc> discs() const;
  /// Radius of the smallest circle about the origin that holds every disc [m].
  double extent() const;

 private:
  std::string name_;
  double size_ = 0;
  std::vector<double> inner_ratios_;
  std::vector<PadTriplet> triplets_;
};

}  // namespace landing
