#pragma once
/// The undistorted viewing ray of every pixel of a calibration, computed once
/// and shared: the renderer's per-pixel lens model.

#include <landing/camera_model.hpp>
#include <sim_camera/huge_pages.hpp>

#include <cstddef>
#include <memory>
#include <vector>

namespace sim_camera {

/// For each pixel centre (u, v) (OpenCV convention: integer coordinates are pixel
/// centres), the undistorted normalised coordinates (x, y) of its ray and the
/// ray's length |(x, y, 1)|: the ray is (x, y, 1) in the camera frame and
/// CameraModel::project maps it back to (u, v). Held for u in [−1, width] and v
/// in [−1, height] (a one-pixel apron), so that central differences give the ray
/// Jacobian at every pixel.
class RayTable {
 public:
  explicit RayTable(const landing::CameraModel& camera);
  RayTable(const RayTable&) = delete;  // (it points into its own storage)
  RayTable& operator=(const RayTable&) = delete;

  /// The table for `camera`, built once and shared by every user of an identical
  /// calibration while any holds it. Thread-safe.
  static std::shared_ptr<const RayTable> for_camera(const landing::CameraModel& camera);

  int width() const { return width_; }
  int height() const { return height_; }
  /// Row v of x, y and |(x, y, 1)|, as pointers to pixel u = 0; valid for
  /// v ∈ [−1, height] and indices u ∈ [−1, width]. Pixels whose distortion
  /// cannot be inverted hold NaN.
  const float* x_row(int v) const { return x_ + index(0, v); }
  const float* y_row(int v) const { return y_ + index(0, v); }
  const float* length_row(int v) const { return length_ + index(0, v); }
  /// Floats between one row and the next.
  ptrdiff_t row_stride() const { return static_cast<ptrdiff_t>(stride_); }

  /// Largest ray spread per pixel relative to 1 / min(fx, fy): max over the image
  /// of σ_max(∂(x, y)/∂(u, v)) · min(fx, fy) (1 without distortion). The renderer
  /// bounds pixel footprints with it.
  double max_magnification() const { return max_magnification_; }
  /// Pixels (of the image proper) whose ray could not be computed.
  int invalid_pixels() const { return invalid_pixels_; }

 private:
  int width_ = 0, height_ = 0;
  size_t stride_ = 0;  // pixels a row, apron included
  size_t index(int u, int v) const {
    return static_cast<size_t>(v + 1) * stride_ + static_cast<size_t>(u + 1);
  }
  // The three planes of (width + 2) × (height + 2) in one block, each plane's
  // every entry written once (huge pages where the block is large enough).
  std::vector<float, HugePageAllocator<float>> planes_;
  float *x_ = nullptr, *y_ = nullptr, *length_ = nullptr;
  double max_magnification_ = 1;
  int invalid_pixels_ = 0;
};

}  // namespace sim_camera
