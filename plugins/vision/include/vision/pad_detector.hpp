#pragma once
/// The vision pipeline of the paper's figure 3, image → pad pose:
///
///   threshold (pattern levels, else brightest surface)
///   → contours (crack follower, edge strength)
///   → subpixel edge points → undistorted (ideal pixels)
///   → ellipse fit + rejection
///   → pad identification (triplets, codes, hypotheses checked against the pad)
///   → coarse pose → Levenberg–Marquardt → covariance
///   → pattern levels for the next frame's threshold.
///
/// In `kPaper` mode the pose uses the identified triplet's three ellipses and
/// the paper's 12 residuals (u_e, v_e, l_a, l_b); in `kFull` mode every matched
/// circle (inner discs and other triplets too) with the full shape and a Huber
/// loss.

#include <landing/camera_model.hpp>
#include <landing/pad.hpp>
#include <vision/contour_extractor.hpp>
#include <vision/ellipse_fit.hpp>
#include <vision/image_view.hpp>
#include <vision/intensity.hpp>
#include <vision/noise_model.hpp>
#include <vision/pad_pattern.hpp>
#include <vision/pad_identifier.hpp>
#include <vision/pose_estimator.hpp>
#include <vision/undistortion_map.hpp>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace landing::vision {

enum class DetectorMode { kPaper, kFull };

struct DetectorOptions {
  DetectorMode mode = DetectorMode::kFull;
  ContourExtractorOptions contours;
  EllipseFitOptions fit;
  IdentifierOptions identify;
  NoiseModel noise;
  BrightestSurfaceOptions surface;
  double huber = 3.0;          ///< Huber scale of the full mode [σ]
  double fixed_threshold = 0;  ///< > 0: always binarise at this level [grey levels]
  int hold_frames = 10;  ///< keep the pattern's threshold this many frames after losing the pad
  double rethreshold =
      0.05;  ///< re-sample edges when the pattern threshold moved by this fraction of white − black
  double min_pattern_contrast =
      20;  ///< white − black below this: the levels are not trusted [grey levels]
  /// Curvature bias of the threshold crossing [px²]: the camera's blur spreads
  /// a curved edge so that the mid-level crossing lies inside the shape by
  /// κ × curvature, for dark discs and light holes alike. The fitted semi-axes
  /// are corrected by κ a/b² and κ b/a² (the curvatures at their vertices).
  /// 0.075 was measured on area-sampled frames (docs/vision.md); about σ²/2
  /// of the point-spread function plus the interpolation's share.
  double curvature_bias = 0.075;
  /// A blurred frame (defocus, motion, a camera's smoothing) spreads its edges
  /// more: κ grows by (σ² − σ₀²)/2, σ the frame's edge blur (edge_blur() of
  /// its longest contours, the median) and σ₀ = this, what a sharp edge of
  /// area-sampled pixels reads [px] (measured, docs/vision.md).
  double sharp_edge_blur = 0.58;
  /// Verification (docs/vision.md): before a pose is reported, the image must
  /// show the pad's pattern where the pose puts it (PadPattern::check): no
  /// disc centre of the wrong colour, and at least this share of the discs in
  /// view dark against their white (a shadow or an object may hide some).
  double verify_share = 0.8;
  bool verify = true;  ///< false: poses reported unchecked (for studies only)
  /// A pose whose own uncertainty (position_sigma: 1σ of the camera's position,
  /// the fit's covariance scaled by its residuals) exceeds this fraction of the
  /// range is not reported: an error of a tenth of the range must lie beyond
  /// 3σ of what is reported. Far off and looking straight down, the tilt —
  /// and with it where the camera is above the pad — is barely seen.
  double max_position_sigma = 0.03;
  /// A disc counts as dark against its white when its contrast ratio
  /// (white − black) / white reaches this share of the pattern's.
  double verify_contrast = 0.4;
  /// Every other triplet whose three discs were matched must, on its own, put
  /// the pad centre at the pose's distance to within this fraction and in its
  /// direction to within `agree_direction_deg` (neighbouring triplets differ
  /// by a factor of two in size: one taken for another is off by that much).
  double agree_scale = 0.25;
  double agree_direction_deg = 2;
  /// The other tilt (mirrored_tilt, refined on the same circles) must fit
  /// worse by this χ² (the costs' difference over the better fit's cost per
  /// degree of freedom: its residuals' own level), and predict ellipses that
  /// differ by at least `tilt_separation_px` somewhere: else the image cannot
  /// tell the two apart, and nothing is reported. The better of the two is
  /// taken. Poses within `tilt_same_deg` of each other are one.
  double tilt_decisive = 9;
  double tilt_separation_px = 0.1;
  double tilt_same_deg = 2;
  /// A pose within this angle [deg] and this fraction of the range of the
  /// last frame's verified pose continues it: its triplets and tilt are not
  /// checked again (20 Hz of a helicopter's motion changes neither).
  double continue_deg = 5;
  double continue_range = 0.05;
  /// Edge points where the grey level crosses each contour's own mid-level
  /// (EdgeProfile: the median levels beside its edge), not the threshold it was
  /// traced at: shapes keep their size whatever the threshold, the lighting
  /// across the frame (shadows, vignetting) and the blur.
  bool contour_levels = true;
  /// The edges' offset from the light's mid-level (a gamma curve on blurred
  /// edges, flare), measured on the coded discs (outline and hole move
  /// opposite ways: PadDetector::correct_edge_offset) and taken off every
  /// ellipse. Discs with a semi-minor axis below `edge_offset_min_px` do not count.
  bool edge_offset = true;
  /// A frame whose noise (noise_sigma) is more than the outlines' contrast
  /// over this is smoothed (denoise.hpp) before it is traced: traced raw, its
  /// outlines fray into pieces. 0: never.
  double denoise_snr = 25;
  /// Outlines that are no ellipse get a robust fit (fit_ellipse_robust), this
  /// many a pass at most (in the order traced): a disc a shadow's bar or an
  /// object touches still shows most of its outline.
  int robust_fits = 12;
  RobustFitOptions robust;
  double edge_offset_min_px = 4;
  /// While searching (no recent pattern levels), a frame that gives no pad at
  /// the brightest surface's threshold is traced again at these fractions of
  /// it: below, for a brightest surface that is the sky, or snow, not the
  /// pad's white; above, for a black lifted towards the white (a camera's
  /// gamma curve puts a matte black at a third of the white, not a tenth; flare).
  std::vector<double> search_threshold_factors{1.25, 0.8, 0.64};
  /// Last while searching, for a shadow across the pattern with no frame in
  /// full light before it: traced just above the frame's black (the level of
  /// its darkest `dark_search_percentile`) at these fractions of the way to
  /// the brightest surface's white, edge points at their local mid-levels.
  std::vector<double> dark_search_fractions{0.12, 0.25};
  double dark_search_percentile = 0.01;
  /// Shadow pass: when a frame gives no pad at the pattern's threshold, trace
  /// again just above the pattern's black in full light, where a shadowed
  /// white is still light, with edge points at their local mid-levels. The
  /// threshold is the histogram's emptiest level between `shadow_margin` grey
  /// levels and this fraction of the lit contrast above the lit black.
  /// 0: never.
  double shadow_threshold = 0.12;
  double shadow_margin = 1;          ///< [grey levels]
  /// The lit levels serve this many frames after the pad was last found (the
  /// exposure control keeps them where they were).
  int shadow_hold_frames = 200;
  double shadow_edge_strength = 4;   ///< least contrast to trace in the shadow pass [grey levels]
  /// Tracking window: a frame after one that found the pad is searched first
  /// in the box around the circle enclosing every disc where that pose puts
  /// it, grown on every side by this fraction of the box's larger side and at
  /// least `window_margin_px`. The whole frame is searched when the window
  /// would cover most of it, gives no pad, or gives a pose that puts part of
  /// the pad outside the window. Contours cut by the window's edge are
  /// dropped, as at the image's. 0: always the whole frame.
  double window_margin = 0.25;
  double window_margin_px = 16;
  /// Edge points of a contour for its ellipse: of every k-th crack, k the
  /// least that leaves at most this many (the random part of a fit's error
  /// falls as 1/√n; a disc close up has thousands). 0: every crack.
  uint32_t max_fit_points = 128;
};

/// What one frame gave.
struct DetectionResult {
  bool found = false;
  int triplet = -1;
  PoseResult pose;                  ///< pad in camera
  int ellipses_used = 0;            ///< conics in the final pose
  Eigen::Vector2d center_px{0, 0};  ///< the pad origin in the (distorted) image [px]
  double background = 0;            ///< the pad's white level (found), else the brightest surface's
  double black = 0;                 ///< the pad's black level (found)
  double threshold = 0;             ///< the binarisation threshold used
  int contours = 0;                 ///< contours kept
  int ellipses = 0;                 ///< ellipses fitted
  int hypotheses = 0;               ///< identification poses tried
  bool shadow_pass = false;         ///< found by the shadow pass (DetectorOptions::shadow_threshold)
  bool windowed = false;            ///< found in the tracking window (DetectorOptions::window_margin)
  /// Why nothing was reported though a pose was found: nullptr when found, or
  /// when no pose was found at all. "pattern" (the image does not show the
  /// pad there), "uncertain" (DetectorOptions::max_position_sigma),
  /// "triplets disagree", "tilt ambiguous".
  const char* refused = nullptr;
  PatternVerdict pattern;           ///< the verification of the pose reported (or refused)
  double noise = 0;                 ///< the frame's noise σ [grey levels] (DetectorOptions::denoise_snr)
  bool smoothed = false;            ///< traced smoothed, for its noise
  std::vector<PadMatch>
      matches;  ///< the circles in the final pose (ellipse: index into ellipses())
};

/// What one detection tried, for tools (`alight detect --debug-out`) and
/// tests: each pass over the frame and what it gave, and the contours,
/// ellipses and candidate triples of the pass that found the pad (or of the
/// last one). Filled only when a trace is set: flights pay nothing for it.
struct DetectionTrace {
  struct Pass {
    const char* name = "";  ///< "window", "frame", "search", "shadow", "refit"
    double threshold = 0;   ///< [grey levels]
    bool local = false;     ///< edge points at their local mid-levels
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< the part of the frame searched [px]
    int contours = 0, ellipses = 0;
    IdentifyStats identify;  ///< what the identification made of the ellipses
    bool found = false;
    const char* refused = nullptr;  ///< a pose found but refused: why (DetectionResult::refused)
    PatternVerdict pattern;         ///< of the pose found
  };
  std::vector<Pass> passes;
  /// Of the pass that found the pad, else of the one that got furthest
  /// (passes[shown]): each kept contour's edge points in image pixels (as
  /// measured, distorted), and its ellipses (ideal pixels).
  int shown = -1;
  std::vector<std::vector<Eigen::Vector2d>> contours;
  std::vector<MeasuredEllipse> ellipses;
  std::string reason;  ///< one line: why nothing was found (empty when found)

  void clear() { *this = DetectionTrace{}; }
};

/// One line on why a traced frame gave no pad: how far its furthest pass got.
std::string describe_miss(const DetectionTrace& trace);

class PadDetector {
 public:
  PadDetector(const CameraModel& camera, const Pad& pad, DetectorOptions options = {});

  /// Processes one frame. Precondition: the image has the camera's size.
  DetectionResult detect(const GreyView& image);
  /// From now on, each detect() fills `trace` (nullptr: no more).
  void set_trace(DetectionTrace* trace) { trace_ = trace; }
  /// Forgets the pattern levels and the tracking window of earlier frames.
  void reset();

  const CameraModel& camera() const { return camera_; }
  const Pad& pad() const { return pad_; }
  const DetectorOptions& options() const { return options_; }
  /// Poses found but refused by the verification, since construction.
  uint64_t refusals() const { return refusals_; }
  /// The ellipses of the last frame (ideal pixels), for tools and tests.
  const std::vector<MeasuredEllipse>& ellipses() const { return ellipses_; }
  /// The contours of the last search, in the pixels of the part of the frame
  /// it searched, whose first pixel is contours_origin().
  const ContourSet& contours() const { return contours_; }
  Eigen::Vector2d contours_origin() const { return origin_; }

 private:
  /// A part of the frame, [x0, x1) × [y0, y1) [px].
  struct Window {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  };
  /// The box around the pad's discs where `pose` puts them, grown on every side
  /// by `grow` of its larger side and at least `least` pixels, cut to the
  /// frame; nothing when a part of the pad is behind the camera.
  std::optional<Window> pad_box(const PadPose& pose, double grow, double least, int width,
                                int height) const;
  /// The tracking window around the pad where `pose` puts it, if it is worth
  /// searching first.
  std::optional<Window> window_for(const PadPose& pose, int width, int height) const;
  /// Whether a pad found in `window` at `pose` lies within it: else what the
  /// window held was only a part of the pad.
  bool window_holds(const Window& window, const PadPose& pose, int width, int height) const;
  /// An identification and its pose.
  struct Found {
    Identification id;
    PoseResult pose;
    int used = 0;
    std::vector<PadMatch> matches;  ///< the circles in the pose
    PatternVerdict pattern;
    PatternLevels levels;
    bool has_levels = false;
    bool shadow_pass = false;
  };
  /// Contours of `window` of the frame (all of it: none) at `threshold`
  /// (edge points at it, or at their local levels), ellipses, identification,
  /// pose; counts into `out`.
  std::optional<Found> find(const char* pass, const GreyView& image,
                            const std::optional<Window>& window, double threshold, bool local,
                            DetectionResult& out);
  /// The shadow pass's threshold (DetectorOptions::shadow_threshold).
  double shadow_pass_threshold(const GreyView& image, double lit_white, double lit_black);
  void fit_contours(double threshold, bool local);
  /// The edge offset (DetectorOptions::edge_offset) of ellipses_, taken off them.
  void correct_edge_offset();
  static constexpr int kMostOffsets = 32;
  static constexpr double kOffsetRatioTolerance = 0.12, kMostOffsetPx = 1.5, kLeastOffsetPx = 0.02,
                          kOffsetRingBlurs = 4;
  /// The frame's edge blur (EdgeProfile::blur), the median over its longest contours [px].
  double frame_blur(int reach) const;
  /// The blur of the contours just traced: how far to look beside their edges
  /// (edge_reach_) and κ (curvature_bias_, curvature_bias grown by the blur).
  void measure_blur();
  static constexpr int kProfileReach = 4, kMostProfileReach = 9;  // [px]
  static constexpr double kWideBlur = 1.4;                          // [px]
  static constexpr int kLevelCracks = 16;      // a contour's levels: the medians of so many cracks
  static constexpr int kBlurEveryFrames = 10;  // while tracking, the blur measured so often
  /// The ellipse of contour `c` of view_ (edge points in the whole frame's pixels).
  std::optional<MeasuredEllipse> measure(const Contour& c, double threshold, bool local);
  /// The frame to trace: `image`, or smoothed when it is too noisy.
  GreyView denoised(const GreyView& image);
  static constexpr int kNoiseEveryFrames = 10;
  /// The threshold to trace at: fixed, the pattern's from recent frames, or
  /// the brightest surface's.
  double initial_threshold(const GreyView& image, const SurfaceLevels*& surface);
  /// The passes over the frame until one gives a pose that verifies: the
  /// tracking window, the whole frame, lower thresholds while searching, the
  /// shadow pass.
  std::optional<Found> search(const GreyView& image, double threshold, DetectionResult& out);
  /// The search's last passes, just above the frame's black (DetectorOptions::dark_search_fractions).
  std::optional<Found> search_shadowed(const GreyView& image, DetectionResult& out);
  /// Why `found` must not be reported (nullptr: it may): the pattern check
  /// (its levels and verdict kept in `found`), the other triplets' agreement,
  /// the tilt ambiguity.
  const char* verify(const GreyView& image, Found& found, DetectionResult& out);
  /// Whether a triplet matched whole puts the camera elsewhere than the pose.
  const char* disagreeing_triplets(const Found& found) const;
  /// The other tilt of a planar pose: taken when it fits far better, refused
  /// when the image cannot tell the two apart.
  const char* resolve_tilt(Found& found) const;
  /// The 1σ of the camera's position of `pose` [m] (DetectorOptions::max_position_sigma).
  static double position_sigma(const PoseResult& pose);
  /// Whether `pose` continues the last frame's verified pose (options' continue_*).
  bool continues_last_pose(const PadPose& pose) const;
  /// The pose's circles as observations.
  std::vector<CircleObservation> observations(const Identification& id,
                                              const std::vector<MeasuredEllipse>& ellipses) const;
  /// Re-measures the matched contours at the pattern's mid-level (contour
  /// levels off) and refines again; the pattern's levels for the next frame.
  /// False when the pattern's levels are not to be trusted.
  bool follow_pattern_levels(Found& found, double threshold, DetectionResult& out);
  std::optional<PoseResult> final_pose(const Identification& id,
                                       const std::vector<MeasuredEllipse>& ellipses,
                                       const PadPose& initial, int& used) const;
  PoseOptions final_pose_options() const;

  CameraModel camera_;
  Pad pad_;
  DetectorOptions options_;
  UndistortionMap undistort_;
  ContourExtractor extractor_;
  ContourSet contours_;
  GreyView view_;                 // what contours_ were traced in: the frame, or a window of it
  Eigen::Vector2d origin_{0, 0};  // view_'s first pixel in the frame
  std::optional<Window> window_;  // to search first in the next frame
  std::optional<PadPose> last_pose_;  // the last frame's, when it was found
  std::vector<MeasuredEllipse> ellipses_;
  std::vector<Eigen::Vector2d> points_;
  PadPattern pattern_;
  std::optional<SurfaceLevels> surface_;  // this frame's brightest surface, once needed
  std::array<uint32_t, 256> histogram_{};
  std::optional<double> pattern_threshold_;
  std::optional<std::pair<double, double>> lit_levels_;  // white, black in full light
  int frames_lost_ = 0;
  uint64_t refusals_ = 0;  // poses found and refused
  double curvature_bias_ = 0;  // of the contours traced last [px²]
  int edge_reach_ = kProfileReach;  // [px]
  double blur_ = 0;                 // the frame's edge blur [px]
  double edge_offset_ = 0;          // of the last contours [px]
  int robust_left_ = 0;             // robust fits left in this pass
  std::vector<Eigen::Vector2d> robust_points_;
  double noise_ = 0;                // the frame's noise σ [grey levels]
  int frames_since_noise_ = 0;
  bool smoothed_ = false;
  std::vector<uint8_t> denoised_;
  std::vector<uint16_t> denoise_scratch_;
  int frames_since_blur_ = 0;
  DetectionTrace* trace_ = nullptr;
  /// The trace's record of a pass, and its contours and ellipses.
  void trace_pass(const char* name, double threshold, bool local, bool found,
                  const IdentifyStats& stats);
};

}  // namespace landing::vision
