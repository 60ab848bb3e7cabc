#include <sim_camera/camera_pose.hpp>

#include <landing/frames.hpp>

#include <cmath>

namespace sim_camera {

CameraPose CameraPose::from_rvec_tvec(const Eigen::Vector3d& rvec, const Eigen::Vector3d& tvec) {
  CameraPose pose;
  const double angle = rvec.norm();
  if (angle > 0) pose.R_c_p = Eigen::AngleAxisd(angle, rvec / angle).toRotationMatrix();
  pose.t_c_p = tvec;
  return pose;
}

Eigen::Vector3d CameraPose::rvec() const {
  Eigen::AngleAxisd aa(R_c_p);
  return aa.angle() * aa.axis();
}

CameraPose CameraPose::looking_at(const Eigen::Vector3d& center_p,
                                  const Eigen::Vector3d& target_p) {
  const Eigen::Vector3d z = (target_p - center_p).normalized();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  if (std::abs(z.dot(up)) > 0.999) up = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d y = -(up - up.dot(z) * z).normalized();  // image down
  const Eigen::Vector3d x = y.cross(z);
  CameraPose pose;
  pose.R_c_p.row(0) = x.transpose();
  pose.R_c_p.row(1) = y.transpose();
  pose.R_c_p.row(2) = z.transpose();
  pose.t_c_p = -pose.R_c_p * center_p;
  return pose;
}

CameraPose camera_pose_from_vehicle(const Eigen::Vector3d& p_n, const Eigen::Quaterniond& q_n_b,
                                    double pan, double tilt, const Eigen::Vector3d& mount_b) {
  const Eigen::Matrix3d R_n_b = q_n_b.normalized().toRotationMatrix();
  const Eigen::Matrix3d R_n_c = R_n_b * landing::R_b_c(pan, tilt);
  const Eigen::Vector3d c_n = p_n + R_n_b * mount_b;
  const Eigen::Matrix3d R_p_n = landing::R_n_p().transpose();
  CameraPose pose;
  pose.R_c_p = (R_p_n * R_n_c).transpose();
  pose.t_c_p = -pose.R_c_p * (R_p_n * c_n);
  return pose;
}

}  // namespace sim_camera
