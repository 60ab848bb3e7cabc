#pragma once
/// Scores the pad detector on the independent image set (tests/vision_set,
/// made with POV-Ray from the pad file alone; README.md there): per image,
/// found or not, and the pose's errors against the exact truth; per class of
/// image, the detection rate over the images in which a whole triplet of at
/// least 4 px disc radius is in view, the gross errors, and the accuracy.

#include <vision/pad_detector.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace vision_set {

/// One image of the set, as the manifest describes it.
struct Entry {
  std::string file, camera;  ///< relative to the set's folder
  bool positive = false;
  landing::vision::PadPose truth;  ///< positives: pad → camera
  double range_m = 0;
  std::vector<std::string> classes;
  bool in_scope = false;  ///< a whole triplet of ≥ 4 px disc radius in view (unoccluded, uncut)
};

/// What the detector made of one image.
struct Outcome {
  Entry entry;
  bool found = false;
  int triplet = -1;
  double position_error = 0;  ///< |camera position − truth| / range [fraction]
  double attitude_error = 0;  ///< angle of R R_truthᵀ [deg]
  bool gross = false;         ///< position error > 10 % of range or attitude error > 10°
  std::string reason;         ///< why nothing was found
  double ms = 0;              ///< detection time
};

/// The statistics of a set of outcomes (a class, or all).
struct Summary {
  int images = 0, in_scope = 0, detected_in_scope = 0, detected = 0;
  int negatives = 0, false_detections = 0, gross = 0;
  double median_position = 0, p95_position = 0, median_attitude = 0;  ///< [%], [%], [deg]
  double detection_rate() const { return in_scope ? double(detected_in_scope) / in_scope : 1.0; }
};

/// Reads `folder`/manifest.json; nothing (and `error`) when it cannot.
std::optional<std::vector<Entry>> read_manifest(const std::string& folder, std::string& error);

/// Runs the detector over `entries`, each image on its own (the detector
/// reset before it), as `alight detect` does; a miss carries its reason.
std::vector<Outcome> score(const std::string& folder, const std::vector<Entry>& entries,
                           const landing::vision::DetectorOptions& options, std::string& error);

/// The summary of the outcomes that carry `label` (empty: all of them).
Summary summarise(const std::vector<Outcome>& outcomes, const std::string& label = "");
/// Every label that appears, sorted.
std::vector<std::string> labels(const std::vector<Outcome>& outcomes);

/// A Markdown table: one row per class, and all.
std::string table(const std::vector<Outcome>& outcomes);

}  // namespace vision_set
