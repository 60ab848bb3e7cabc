#include <sim_camera/motion_blur.hpp>

#include <algorithm>
#include <cmath>

namespace sim_camera {

double image_motion_px(const landing::CameraModel& camera, const CameraPose& a,
                       const CameraPose& b) {
  const Eigen::Vector3d C = a.center_p();
  const Eigen::Matrix3d R_p_c = a.R_c_p.transpose();
  double worst = 0;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {
      const Eigen::Vector2d px((camera.width() - 1) * i / 4.0, (camera.height() - 1) * j / 4.0);
      const Eigen::Vector2d n = camera.unproject(px);
      const Eigen::Vector3d d = R_p_c * Eigen::Vector3d(n.x(), n.y(), 1.0);
      Eigen::Vector3d X = C + 1000.0 * d.normalized();
      if (d.z() < -1e-9 && C.z() > 0) {
        const double s = -C.z() / d.z();
        if (s * d.norm() < 1000.0) X = C + s * d;
      }
      const auto q = camera.project(b.R_c_p * X + b.t_c_p);
      worst = std::max(worst, q ? (*q - px).norm() : 1e6);
    }
  return worst;
}

std::vector<CameraPose> exposure_poses(const std::function<CameraPose(double)>& pose_at,
                                       const landing::CameraModel& camera,
                                       const BlurOptions& options) {
  int n = 1;
  if (options.max_samples > 1 && options.px_per_sample > 0) {
    const double motion = image_motion_px(camera, pose_at(0.0), pose_at(1.0));
    n = static_cast<int>(std::clamp(std::ceil(motion / options.px_per_sample), 1.0,
                                    static_cast<double>(options.max_samples)));
  }
  std::vector<CameraPose> poses;
  poses.reserve(n);
  for (int i = 0; i < n; ++i) poses.push_back(pose_at((i + 0.5) / n));
  return poses;
}

}  // namespace sim_camera
