#pragma once
/// What real cameras do to a frame beyond what the renderer and the sensor
/// model (exposure_model.hpp) give: a defocused lens, vignetting, a gamma
/// curve and JPEG compression — so that the landing system can be flown on
/// frames that look like an ordinary camera's rather than an ideal one's
/// (docs/camera.md, "Image effects"). All off by default.
///
/// Optics act on the scene light before exposure (apply_optics): defocus as a
/// Gaussian point-spread function of σ = defocus_px, vignetting as the
/// radial falloff v(r) = 1 − vignetting · (r / r_c)², r the distance from the
/// principal point and r_c that of the farthest image corner. Encoding acts on
/// the 8-bit frame after it (apply_encoding): the gamma curve
/// DN' = 255 (DN / 255)^(1/γ) as a camera's video output applies it, then a
/// JPEG round trip at `jpeg_quality` (libjpeg's baseline codec).

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace sim_camera {

struct ImageEffects {
  double defocus_px = 0;  ///< σ of the defocus blur [px]; 0: sharp
  double vignetting = 0;  ///< light lost at the farthest corner [fraction, 0–0.9]; 0: none
  double gamma = 1;       ///< output gamma (2.2: video); 1: linear
  int jpeg_quality = 0;   ///< JPEG quality 1–100; 0: not compressed

  /// What is wrong with the values, if anything (names the option).
  std::optional<std::string> check() const;
  bool optics() const { return defocus_px > 0 || vignetting > 0; }
  bool encoding() const { return gamma != 1 || jpeg_quality > 0; }
};

/// Defocus and vignetting on `light` (width × height, row-major), with the
/// principal point at (cx, cy) [px]. `scratch` is reused between frames.
/// Precondition: light.size() == width × height.
void apply_optics(const ImageEffects& effects, int width, int height, double cx, double cy,
                  std::span<float> light, std::vector<float>& scratch);

/// Gamma and JPEG on the exposed 8-bit frame `pixels` (width × height); what
/// went wrong, if the codec failed. Precondition: pixels.size() == width × height.
std::optional<std::string> apply_encoding(const ImageEffects& effects, int width, int height,
                                          std::span<uint8_t> pixels);

}  // namespace sim_camera
