#pragma once
// TEST ONLY: the detector against ground truth over a grid of viewpoints, on
// synthetic frames. Shared by the accuracy test and the bench tool.

#include "synthetic_image.hpp"

#include <vision/pad_detector.hpp>

#include <map>
#include <string>
#include <vector>

namespace synth {

struct Viewpoint {
  double distance = 5;   ///< camera to pad centre [m]
  double elevation = 1;  ///< above the pad plane [rad]
  double azimuth = 0;    ///< [rad]
  double roll = 0;       ///< about the optical axis [rad]
};

struct Outcome {
  Viewpoint view;
  bool triplet_in_view = false;  ///< some triplet entirely in the image
  bool found = false;
  int triplet = -1;
  double position_error = 0;  ///< |camera position error| / distance
  double attitude_error = 0;  ///< [rad]
  double rms_px = 0;
  /// Found, but the pose is off by more than 10 % of the range or 5°: a wrong identification.
  bool wrong = false;
};

struct Summary {
  int cases = 0, in_view = 0, found_in_view = 0, found = 0, wrong = 0;
  double median_position = 0, p95_position = 0;  ///< relative to range
  double median_attitude = 0, p95_attitude = 0;  ///< [rad]
  std::map<std::string, int> refused;  ///< poses found and refused, by reason
  double detection_rate() const {
    return in_view ? static_cast<double>(found_in_view) / in_view : 0;
  }
};

/// Every combination of the given distances [m], elevations and azimuths [rad].
std::vector<Viewpoint> grid(const std::vector<double>& distances,
                            const std::vector<double>& elevations,
                            const std::vector<double>& azimuths);

/// Renders each viewpoint (seed = base seed + index), detects with a fresh
/// detector state per frame, and compares with the truth.
Summary evaluate(const landing::CameraModel& camera, const landing::Pad& pad,
                 const std::vector<Viewpoint>& views,
                 const landing::vision::DetectorOptions& options, const Scene& scene,
                 std::vector<Outcome>* outcomes = nullptr);

/// The q quantile (0..1) of values (copied).
double quantile(std::vector<double> values, double q);

}  // namespace synth
