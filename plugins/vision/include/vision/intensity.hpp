#pragma once
/// The two intensity analyses of the paper's section 2: before the pad is
/// found, the pad's background is taken to be the brightest large surface of
/// the image; once found, the background (white) and black levels are
/// measured on the pattern itself, and the binarisation threshold is midway
/// between them.

#include <vision/image_view.hpp>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <span>

namespace landing::vision {

struct SurfaceLevels {
  double white = 0;      ///< level of the brightest large surface [grey levels]
  double threshold = 0;  ///< `threshold_ratio` × white
};

struct BrightestSurfaceOptions {
  double top_fraction = 0.005;  ///< a surface is large when it covers this fraction of the image
  /// The pattern's black over its white, as the camera sees them (matte print:
  /// about 0.1), midway: (1 + 0.1) / 2. Not the image's darkest level: the
  /// ground around the pad is darker than the white but much lighter than the
  /// black, and a threshold between ground and white would swallow thin white gaps.
  double threshold_ratio = 0.56;
  int max_samples = 20000;  ///< pixels looked at (a regular subsample)
};

/// The levels from a subsampled histogram: white is the level that the
/// brightest `top_fraction` of the pixels reach (so small specular spots do not
/// count).
SurfaceLevels brightest_surface(const GreyView& image, const BrightestSurfaceOptions& options = {});

/// The histogram of grey levels of every `step`-th pixel of every `step`-th
/// row, starting at step / 2 (step 1: the whole image), into `counts`. (Four
/// partial histograms side by side: neighbouring pixels of one level do not
/// wait on each other's increments.)
void level_histogram(const GreyView& image, int step, std::array<uint32_t, 256>& counts);

/// Bilinearly interpolated grey level at pixel coordinates p (clamped to the image).
double sample(const GreyView& image, const Eigen::Vector2d& p);

/// The median of `values` (reordered). Precondition: not empty.
double median(std::span<double> values);

}  // namespace landing::vision
