// Camera calibration files (landing/src/camera_model.cpp): OpenCV
// FileStorage YAML or XML, its sizes, matrix and distortion checked. Input:
// the file's text. A camera accepted is then used: pixels through the lens
// model and back.
// Checked beyond "no crash": a camera accepted keeps the limits CameraModel documents.

#include <landing/camera_model.hpp>

#include <cmath>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using landing::CameraModel;
  std::string error;
  const auto camera = CameraModel::parse(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml", error);
  if (!camera) return 0;
  const int w = camera->width(), h = camera->height();
  if (w < 1 || h < 1 || w > CameraModel::kMaxSide || h > CameraModel::kMaxSide ||
      int64_t{w} * h > CameraModel::kMaxPixels)
    std::abort();
  if (!(camera->fx() >= CameraModel::kMinFocal && camera->fx() <= CameraModel::kMaxFocal &&
        camera->fy() >= CameraModel::kMinFocal && camera->fy() <= CameraModel::kMaxFocal))
    std::abort();
  if (!(camera->cx() >= 0 && camera->cx() <= w && camera->cy() >= 0 && camera->cy() <= h)) std::abort();
  for (double k : camera->distortion())
    if (!std::isfinite(k)) std::abort();
  for (const Eigen::Vector2d& pixel : {Eigen::Vector2d(0, 0), Eigen::Vector2d(w - 1, h - 1),
                                       Eigen::Vector2d(camera->cx(), camera->cy())}) {
    const Eigen::Vector2d n = camera->unproject(pixel);
    (void)camera->project(Eigen::Vector3d(n.x(), n.y(), 1));
  }
  (void)camera->horizontal_fov();
  return 0;
}
