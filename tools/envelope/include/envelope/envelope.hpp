#pragma once
/// The vision system's accuracy over the landing envelope (the paper's figure 6):
/// position and attitude errors of the camera pose over a hemisphere of
/// ranges × elevations × azimuths around the pad, the camera aimed at the pad
/// centre, by two methods:
///
/// - **paper**: the paper's own — the ideal ellipses of one triplet (the
///   largest entirely in view and resolvable), their features perturbed with
///   the feature noise model's σ_c, σ_l (NoiseModel, the edge points' σ_p and
///   their number from the ellipse's size), the pose solved from the coarse
///   pose by Levenberg–Marquardt on the 12 residuals of equation 3, many
///   samples per position;
/// - **rendered**: end-to-end — frames rendered and exposed by the simulated
///   camera (PadRenderer + expose, noise on, seeded) through the whole
///   PadDetector, a fresh detector state per frame.
///
/// Errors are those of the camera centre in the pad frame (horizontal: x, y;
/// vertical: z) and the angle of R_est R_trueᵀ.

#include <sim_camera/camera_pose.hpp>
#include <sim_camera/exposure_model.hpp>
#include <sim_camera/pad_renderer.hpp>
#include <vision/noise_model.hpp>
#include <vision/pad_detector.hpp>

#include <landing/camera_model.hpp>
#include <landing/pad.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <vector>

namespace landing::envelope {

/// A camera position on the hemisphere: `range_m` from the pad centre,
/// `elevation_deg` above the pad plane, `azimuth_deg` counter-clockwise from
/// pad +x (east) seen from above.
struct GridPoint {
  double range_m = 5, elevation_deg = 45, azimuth_deg = 0;
  /// The camera there, aimed at the pad centre (image up towards pad +z).
  sim_camera::CameraPose pose() const;
};

struct Grid {
  std::vector<double> ranges_m, elevations_deg, azimuths_deg;
  /// Ranges 1–20 m, elevations 15–90°, azimuths every 30°.
  static Grid full();
  /// A coarse grid for tests: 2, 5, 10, 20 m × 30, 60, 90° × three azimuths.
  static Grid quick();
  std::vector<GridPoint> points() const;
};

/// What one position gave.
struct PositionResult {
  GridPoint point;
  int n = 0;         ///< samples (paper) or frames (rendered)
  int detected = 0;  ///< of them, with a pose
  bool triplet_in_view = false;  ///< some triplet's three discs entirely in the image
  double horizontal_rms_m = 0, vertical_rms_m = 0, attitude_rms_deg = 0;  ///< over the detected
  std::vector<double> position_errors;  ///< |camera position error| / range, per detection
  std::vector<double> attitude_errors;  ///< [rad], per detection
  int wrong = 0;  ///< detections off by more than 10 % of the range or 5°
  double sum_horizontal2 = 0, sum_vertical2 = 0, sum_attitude2 = 0;  ///< [m², m², rad²]
};

/// Accumulates errors into a PositionResult.
void add_error(PositionResult& r, const sim_camera::CameraPose& truth, const Eigen::Matrix3d& R,
               const Eigen::Vector3d& t);
/// Turns the accumulated squared errors into RMS values.
void finish(PositionResult& r);

/// Whether every disc of triplet k lies in the image, `margin` px inside its border.
bool triplet_in_view(const CameraModel& camera, const Pad& pad, const sim_camera::CameraPose& pose,
                     int k, double margin = 2);

struct PaperMethodOptions {
  vision::NoiseModel noise;
  double edge_rms_px = 0.05;  ///< fit residual of the edge points [px] (docs/vision.md, section 4)
  double min_semi_minor_px = 2.5;  ///< a triplet's discs must be at least this wide to be used
  int samples = 1000;
};

/// The paper's method at one position: nothing detected when no triplet is
/// entirely in view and resolvable.
PositionResult paper_method(const CameraModel& camera, const Pad& pad, const GridPoint& point,
                            const PaperMethodOptions& options, std::mt19937_64& rng);

/// End-to-end: rendered frames through the whole detector.
class RenderedEvaluator {
 public:
  /// The pad's white is exposed to 190 DN (where the exposure controller keeps it).
  RenderedEvaluator(const CameraModel& camera, const Pad& pad, const sim_camera::Scene& scene = {},
                    const vision::DetectorOptions& options = {});
  /// `frames` frames at the position, noise seeded from `seed`.
  PositionResult evaluate(const GridPoint& point, int frames, uint64_t seed);
  /// Whether the detector claims a pad in a frame of the ground alone: the same
  /// view as `point`'s, shifted 40 m east and 25 m north, away from the pad.
  bool detects_without_pad(const GridPoint& point, uint64_t seed);

 private:
  vision::DetectionResult detect(const sim_camera::CameraPose& pose, uint64_t seed);
  CameraModel camera_;
  Pad pad_;
  sim_camera::PadRenderer renderer_;
  sim_camera::SensorModel sensor_;
  sim_camera::Exposure exposure_;
  vision::PadDetector detector_;
  std::vector<float> radiance_;
  std::vector<uint8_t> pixels_;
};

}  // namespace landing::envelope
