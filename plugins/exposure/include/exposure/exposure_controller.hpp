#pragma once
/// Keeps the pad's background (its white) in a target range of grey levels by
/// setting shutter time, then gain (paper section 2: "the exposure controller
/// controls the camera shutter time and iris aiming at keeping the background
/// intensity in a certain range").
///
/// Log-domain control of the exposure E = shutter × gain: a level L measured
/// at exposure E asks for E' = E (L* / L)^k, k ∈ (0, 1], the factor limited to
/// [1/max_step, max_step] per frame. Inside [low, high] nothing changes
/// (a dead band, so that the threshold the vision learnt stays valid). A
/// saturated reading (≥ saturation) says only "too bright": E is halved.
/// E' is split shutter first (less noise), up to max_shutter (motion blur),
/// then gain up to max_gain.

#include <optional>

namespace exposure {

struct ExposureSettings {
  double shutter_s = 0.004;  ///< [s]
  double gain = 1;           ///< [1]
  double exposure() const { return shutter_s * gain; }
};

struct ExposureOptions {
  double target = 190;           ///< L* [grey levels]
  double low = 165, high = 215;  ///< dead band [grey levels]
  double k = 0.8;                ///< fraction of the log error corrected per frame
  double max_step = 4;           ///< largest change of E per frame [factor]
  double saturation = 250;       ///< readings at or above are clipped [grey levels]
  double min_shutter_s = 2e-5, max_shutter_s = 0.01;
  double min_gain = 1, max_gain = 16;

  /// A problem with the options, or nothing.
  std::optional<const char*> validate() const;
};

class ExposureController {
 public:
  explicit ExposureController(ExposureOptions options = {}) : options_(options) {}

  /// The settings for the next frame, given the background level measured in a
  /// frame taken with `current`. A level that is not finite or not positive
  /// (nothing measured) leaves the settings as they are.
  ExposureSettings update(double level, const ExposureSettings& current) const;
  /// The split of exposure E into shutter and gain.
  ExposureSettings split(double exposure) const;

  const ExposureOptions& options() const { return options_; }

 private:
  ExposureOptions options_;
};

}  // namespace exposure
