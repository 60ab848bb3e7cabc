#pragma once
/// Which ellipses are which circles of the pad.
///
/// 1. Candidates: triples of dark-disc ellipses of similar size whose centres,
///    normalised by the discs' mean shape S̄ (p = S̄⁻¹(c − c̄), which undoes the
///    affine part of the projection), form an equilateral triangle of
///    circumradius R_k / r_k (4/√3 for the default pad). Largest first.
/// 2. Orientation: a view of the pad's printed face maps the plane with
///    det H = f_x f_y (r₃ · t) < 0 (the camera is on the +z side, so r₃ · t < 0),
///    i.e. it reverses orientation in (u, v) (v down): the pad's counter-clockwise
///    order is the order in which (c₂ − c₁) × (c₃ − c₁) < 0. This holds for every
///    front view, whatever the azimuth, roll or elevation.
/// 3. Codes: each disc's concentric hole, if any, and its size ratio give the
///    codes it may have. A solid-looking disc may still carry a hole too small
///    to resolve; that disc then allows those codes too. A hole with no disc
///    around it stands in for the disc of each code it could belong to (scaled
///    by 1 / ratio): at long range the outer discs touch the pad's border, and
///    on dark ground their outline merges with the ground's.
/// 4. Hypotheses: every (triplet, disc 0) that the codes allow. Each gets a pose
///    from its three discs, and is then checked against every other circle of
///    the pad that this pose puts entirely in the image and large enough to be
///    seen: matched, missed, or contradicted (a hole where the pad has none or
///    of the wrong size). A hypothesis with contradictions or too many misses
///    fails; if two survive with similar scores the triple is ambiguous and the
///    next one is tried. This is what separates neighbouring triplets, which
///    look alike at twice the distance.

#include <landing/camera_model.hpp>
#include <landing/pad.hpp>
#include <vision/ellipse_fit.hpp>
#include <vision/pose_estimator.hpp>

#include <array>
#include <optional>
#include <span>
#include <vector>

namespace landing::vision {

/// One fitted ellipse with what the identifier needs to know about it.
struct MeasuredEllipse {
  FittedEllipse fit;                              ///< in ideal pixels
  bool hole = false;                              ///< boundary of a light region inside a dark one
  int contour = -1;                               ///< index in the frame's ContourSet
  double sigma_center = 0.05, sigma_axis = 0.05;  ///< [px], from the NoiseModel
};

struct IdentifierOptions {
  double max_size_ratio = 1.8;      ///< largest l_a over smallest within a triplet
  double triangle_tolerance = 0.3;  ///< relative error allowed in the normalised circumradius
  double angle_tolerance = 0.45;    ///< [rad] allowed off 120° in the normalised triangle
  double shape_tolerance = 0.45;    ///< ‖S̄⁻¹ S − I‖ allowed per disc
  double min_hole_px = 1.3;         ///< a hole needs this semi-minor axis to be seen [px]
  double min_ring_px = 1.0;         ///< and a ring at least this thick around it [px]
  /// … and, in a blurred frame (edge blur σ), a semi-minor axis of this many σ
  /// and a ring of this many σ: a light disc of radius ρ blurred by σ rises
  /// above the mid-level only for ρ > 1.18 σ, a dark ring of width w stays
  /// below it only for w > 1.35 σ (with a margin for noise).
  double min_hole_blurs = 1.5, min_ring_blurs = 1.7;
  /// … and an outer disc is expected only with a semi-minor axis of this many
  /// σ (a dark disc reaches below the mid-level for ρ > 1.18 σ; a margin for
  /// its contour to be traced and fitted).
  double min_disc_blurs = 2.0;
  double min_disc_px = 2.5;     ///< an outer disc needs this semi-minor axis to be expected [px]
  double max_rms_whitened = 5;  ///< gate on the three-disc fit (σ units) …
  double max_rms_px = 0.15;     ///< … or on its pixel RMS, whichever is looser [px] …
  /// … grown by this many times the frame's edge blur: a blurred edge, and a
  /// camera's gamma curve on it, bias the three ellipses' sizes by tenths of
  /// a pixel, a wrong hypothesis misfits by pixels.
  double max_rms_blurs = 0.3;
  /// The coarse pose's tilt is kept without trying the mirrored one when its
  /// fit is this good (σ units); the two differ by far more at short range.
  double unambiguous_rms = 1.5;
  double match_center = 0.2;        ///< centre tolerance: 0.6 px + this × l_b
  double match_size = 0.2;          ///< semi-axis tolerance: 0.6 px + this × the axis
  double max_missed_certain = 0.5;  ///< misses allowed (fraction of expected, at least one) when
                                    ///< the codes were read for sure
  double max_missed = 0.34;         ///< otherwise
  double ambiguity_margin = 2;      ///< score lead the best hypothesis needs over the next
  int max_candidates = 40;          ///< largest dark ellipses considered
  int max_hypotheses = 40;          ///< poses tried per frame
  int border_margin = 2;  ///< predicted circles this close to the border are not expected [px]
};

/// One pad circle matched to an ellipse.
struct PadMatch {
  int triplet = 0, disc = 0;
  bool inner = false;  ///< the white inner disc (a hole ellipse) rather than the black disc
  int ellipse = -1;    ///< index into the identifier's input
};

struct Identification {
  int triplet = -1;  ///< the triplet identified (the largest accepted)
  /// The three circles the identification rests on, disc j of `triplet` at j:
  /// the black disc, or its inner disc where only that was seen (a disc that
  /// merged with a dark ground beyond the pad's narrow white margin).
  std::array<PadMatch, 3> base{};
  PoseResult pose;                ///< from its three discs (paper residuals)
  std::vector<PadMatch> matches;  ///< every circle matched under that pose, the three included
  int expected = 0, matched = 0, missed = 0;  ///< of the other circles
  int hypotheses = 0;                         ///< poses tried
};

/// What the identification made of a frame's ellipses: for reports and for
/// telling why nothing was identified.
struct IdentifyStats {
  int discs = 0;         ///< dark-disc candidates (stand-ins for holes included)
  int triples = 0;       ///< triples shaped like a triplet
  int hypotheses = 0;    ///< (triplet, disc 0) poses tried
  int bad_fits = 0;      ///< hypotheses whose three discs fit no pose
  int contradicted = 0;  ///< hypotheses the rest of the pad contradicted (codes, holes)
  int missed = 0;        ///< hypotheses with too many of the pad's circles missing
  int ambiguous = 0;     ///< triples with two surviving hypotheses of similar score
  int conflicts = 0;     ///< identifications refused by a larger look-alike around them
  /// The candidate triples as ellipse indices (filled only when asked for).
  std::vector<std::array<int, 3>> triple_ellipses;
};

/// The largest triplet that the evidence identifies without ambiguity, or
/// nothing. `camera` gives the image size and lens for visibility checks.
/// `blur_px`: the frame's edge blur (EdgeProfile::blur), which decides the
/// holes that can be seen. `stats`, when given, gets what was tried (and the
/// triples when `list_triples`).
std::optional<Identification> identify_pad(std::span<const MeasuredEllipse> ellipses,
                                           const Pad& pad, const CameraModel& camera,
                                           const IdentifierOptions& options, double blur_px = 0,
                                           IdentifyStats* stats = nullptr,
                                           bool list_triples = false);

/// The pad circle `m` (its centre in the pad plane and radius) [m].
CircleObservation observation(const Pad& pad, const PadMatch& m, const MeasuredEllipse& e);

}  // namespace landing::vision
