#pragma once
/// Closed contours of an 8-bit grey image, by a single-pass crack follower.
///
/// A pixel is *dark* when its grey level is below the binarisation threshold T,
/// *light* otherwise; pixels outside the image count as light. A contour is a
/// closed chain of cracks (the unit edges between a dark and a light pixel),
/// followed with the dark side on the left (dark regions 8-connected). Every
/// crack belongs to exactly one contour, so one raster scan that starts a trace
/// at each unvisited vertical crack finds every contour exactly once. The outer
/// boundary of a dark region has positive enclosed area; the boundary of a
/// light hole inside a dark region (the white inner disc of a coded pad disc)
/// has negative area.
///
/// Two parameters, as in the paper: the binarisation threshold T and the edge
/// strength, the least grey-level contrast across a crack (between its two
/// pixels, or the next two out where that is more: a blurred edge spreads its
/// step over several pixels) at which a trace starts; a contour whose mean
/// contrast is below it is dropped. Subpixel edge points (edge_points()) interpolate, across each crack,
/// where the grey level crosses T.

#include <vision/image_view.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace landing::vision {

/// One crack: the edge between pixel (x − 1, y) and (x, y) when `vertical`,
/// between (x, y − 1) and (x, y) otherwise.
struct Crack {
  uint16_t x = 0, y = 0;
  uint8_t vertical = 0;
};

/// One closed contour, a range of ContourSet::cracks.
struct Contour {
  uint32_t begin = 0, end = 0;  ///< cracks [begin, end)
  double area = 0;              ///< enclosed area [px²]; > 0 dark region, < 0 light hole
  float mean_contrast = 0;      ///< mean grey-level difference across its cracks
  bool touches_border = false;  ///< runs along the image border (cut off by it)
  int min_x = 0, min_y = 0, max_x = 0, max_y = 0;  ///< bounding box of its pixels [px]

  uint32_t length() const { return end - begin; }
  bool is_hole() const { return area < 0; }
};

/// Every kept contour of one image.
struct ContourSet {
  std::vector<Crack> cracks;
  std::vector<Contour> contours;
  double threshold = 0;  ///< T the contours were traced at
  uint64_t traced = 0;   ///< contours traced, kept or not
};

struct ContourExtractorOptions {
  double min_edge_strength = 16;  ///< least contrast across a crack to start a trace [grey levels]
  uint32_t min_length = 12;       ///< shortest contour kept [cracks]; a 3×3 blob has 12
  uint32_t max_length = 40000;    ///< longest contour kept [cracks]
  bool keep_border_contours = false;  ///< keep contours that touch the image border
};

/// The crack follower. Keeps its buffers between images: no allocation once
/// warmed up on an image size.
class ContourExtractor {
 public:
  explicit ContourExtractor(ContourExtractorOptions options = {}) : options_(options) {}

  /// Traces the contours of `image` at threshold `threshold` (grey levels; a
  /// pixel is dark when its level is below it) into `out` (cleared first).
  /// Precondition: image.width and image.height below 65535.
  void extract(const GreyView& image, double threshold, ContourSet& out);

  const ContourExtractorOptions& options() const { return options_; }
  ContourExtractorOptions& options() { return options_; }

 private:
  ContourExtractorOptions options_;
  std::vector<uint16_t> marks_;  // per vertical crack: the stamp of the image that visited it
  uint16_t stamp_ = 0;
};

/// Subpixel points of `contour`, one for each crack not on the image border:
/// the point on the line through the crack's two pixel centres where the
/// linearly interpolated grey level equals `threshold` (which may differ from
/// the one traced at; the crossing is then looked for `reach` pixels either
/// side, nearest first). Appends to `out`, in contour order, in pixel
/// coordinates. With `step` > 1, of every step-th crack only.
void edge_points(const GreyView& image, const ContourSet& set, const Contour& contour,
                 double threshold, std::vector<Eigen::Vector2d>& out, uint32_t step = 1,
                 int reach = 1);

/// A contour's edge as the grey levels across it show it: how blurred it is,
/// and the levels on its two sides.
struct EdgeProfile {
  /// σ of a Gaussian edge profile with the same contrast and steepest slope,
  /// (light − dark) / (slope √(2π)) [px]. A sharp edge of area-sampled pixels
  /// reads about 0.6 px; a Gaussian defocus of σ_d about √(σ_d² + 0.6²).
  double blur = 0;
  double dark = 0, light = 0;  ///< the levels beside the edge [grey levels]
  int samples = 0;             ///< cracks looked at (0: nothing known)
  double mid_level() const { return 0.5 * (dark + light); }
};

/// The medians over a contour's cracks (`most` of them, at most 256, spread along it):
/// along each crack's line, the darkest level on its dark side and the
/// lightest on its light side within `reach` pixels of it, and the largest step
/// between neighbours within two.
EdgeProfile edge_profile(const GreyView& image, const ContourSet& set, const Contour& contour,
                         int reach = 4, int most = 32);

/// The same, each point where the grey level crosses the mid-level of its own
/// neighbourhood: halfway between the darkest of the three pixels on the
/// crack's dark side and the lightest of the three on its light side, looked
/// for two pixels either side. For contours traced at a threshold far from
/// their own mid-level (a shape partly in a shadow, traced just above the
/// black): the edge where the shape's own contrast puts it.
void local_edge_points(const GreyView& image, const ContourSet& set, const Contour& contour,
                       std::vector<Eigen::Vector2d>& out, uint32_t step = 1);

}  // namespace landing::vision
