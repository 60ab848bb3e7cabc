#pragma once
/// The pad's printed pattern seen in an image at a pose: where to read its
/// black and white levels, and whether the image shows the pattern the pose
/// says it should — the check that a pose found from a few ellipses is the
/// pad's, before it is reported (docs/vision.md, "Verification").
///
/// Samples are points of the pad plane well inside one colour (their
/// clearance to the nearest edge between colours is known): per disc, points
/// of its black (the ring of a coded disc, around the centre of a solid one),
/// its centre (white inner disc, or black), and points of the white around it.

#include <landing/camera_model.hpp>
#include <landing/pad.hpp>
#include <vision/image_view.hpp>
#include <vision/pose_estimator.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <vector>

namespace landing::vision {

/// The pattern's levels where a pose puts it [grey levels].
struct PatternLevels {
  double white = 0, black = 0;  ///< medians
  double lit_black = 0;         ///< the black in full light: its 90th percentile (shadows are darker)
};

/// What the image shows of the pattern at a pose.
struct PatternVerdict {
  int expected = 0;      ///< discs in view, large enough to be checked
  int contrasted = 0;    ///< of those, dark against their white surround
  int contradicted = 0;  ///< of those, whose centre is the other colour (a hole where none, or none)
  /// The pattern is there: no contradiction, and at least `pass_share` of the
  /// discs expected contrasted (and one; three where three can be checked).
  /// Far off and low, the identified triplet's three discs may be all that can
  /// be checked, or not even they: the identification then rests on them.
  bool holds(double pass_share) const {
    return expected >= 1 && contradicted == 0 && contrasted >= std::min(expected, 3) &&
           contrasted >= pass_share * expected;
  }
};

class PadPattern {
 public:
  explicit PadPattern(const Pad& pad);

  /// Reads `image` at every sample where `pose` puts it: what levels() and
  /// check() go by.
  void look(const GreyView& image, const CameraModel& camera, const PadPose& pose);

  /// The pattern's median white and black, from samples at least 1.5 px from
  /// an edge; false when fewer than three of each are in the image.
  bool levels(PatternLevels& out) const;

  /// Each disc wholly in the image with room for its samples (`clear_px` from
  /// every edge, ≥ 1 px; more in a blurred frame): its black against its white
  /// surround, and its centre's colour, each judged by the disc's own levels
  /// (a shadow darkens both). A disc is contrasted when (white − black) /
  /// white reaches `contrast_share` of the pattern's (`levels`); its centre
  /// contradicts when it lies on the other side of the disc's mid-level.
  PatternVerdict check(const PatternLevels& levels, double clear_px, double contrast_share) const;

 private:
  struct Sample {
    Eigen::Vector2d p;  // on the pad [m]
    double clearance;   // to the nearest edge between colours [m]
    bool black;
    bool center;        // the disc's centre
  };
  struct Disc {
    size_t begin, end;  // its samples
    Eigen::Vector2d center;
    double radius;
    bool whole;  // in view, at the last look()
  };
  struct Look {
    double level = 0;         // [grey levels]
    double clearance_px = -1;  // < 0: not in the image
  };
  std::vector<Sample> samples_;
  std::vector<Disc> discs_;
  std::vector<Look> looks_;  // of samples_, at the last look()
  mutable std::vector<double> white_, black_;  // scratch
};

}  // namespace landing::vision
