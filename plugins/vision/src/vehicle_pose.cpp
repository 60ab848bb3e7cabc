#include <algorithm>
#include <cmath>

#include <vision/vehicle_pose.hpp>

#include <landing/frames.hpp>

namespace landing::vision {
namespace {

Eigen::Matrix3d rotation(const Eigen::Vector3d& r) {
  const double a = r.norm();
  return a < 1e-15 ? Eigen::Matrix3d::Identity() : Eigen::AngleAxisd(a, r / a).toRotationMatrix();
}

Eigen::Vector3d log_so3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

using Params = Eigen::Matrix<double, 8, 1>;  // rvec, t, pan, tilt

void evaluate(const Params& x, const Eigen::Vector3d& p_b_cam, Eigen::Vector3d& p_n,
              Eigen::Matrix3d& R_n_b) {
  const Eigen::Matrix3d R_c_p = rotation(x.segment<3>(0));
  const Eigen::Vector3d t = x.segment<3>(3);
  const Eigen::Matrix3d Rbc = R_b_c(x[6], x[7]);
  R_n_b = R_n_p() * R_c_p.transpose() * Rbc.transpose();
  p_n = R_n_p() * (-R_c_p.transpose() * t) - R_n_b * p_b_cam;
}

}  // namespace

std::optional<PtuAngles> ptu_angles_at(std::span<const PtuSample> s, double stamp,
                                       double max_extrapolation_s) {
  if (s.empty() || stamp < s.front().stamp_s) return std::nullopt;
  for (size_t i = 1; i < s.size(); ++i) {
    if (stamp > s[i].stamp_s) continue;
    const double dt = s[i].stamp_s - s[i - 1].stamp_s;
    const double f = dt > 0 ? (stamp - s[i - 1].stamp_s) / dt : 1.0;
    return PtuAngles{s[i - 1].pan + f * (s[i].pan - s[i - 1].pan),
                     s[i - 1].tilt + f * (s[i].tilt - s[i - 1].tilt)};
  }
  const PtuSample& last = s.back();
  const double ahead = stamp - last.stamp_s;
  if (ahead > max_extrapolation_s) return std::nullopt;
  return PtuAngles{last.pan + ahead * last.pan_rate, last.tilt + ahead * last.tilt_rate};
}

VehiclePose vehicle_pose(const Eigen::Vector3d& rvec, const Eigen::Vector3d& t,
                         const Eigen::Matrix<double, 6, 6>& cov, const PtuAngles& ptu,
                         double ptu_sigma, const Eigen::Vector3d& p_b_cam) {
  Params x;
  x << rvec, t, ptu.pan, ptu.tilt;
  VehiclePose out;
  Eigen::Matrix3d R0;
  evaluate(x, p_b_cam, out.p_n, R0);
  out.q_n_b = Eigen::Quaterniond(R0).normalized();

  Eigen::Matrix<double, 6, 8> J;
  for (int i = 0; i < 8; ++i) {
    const double h = 1e-6;
    Params a = x, b = x;
    a[i] += h;
    b[i] -= h;
    Eigen::Vector3d pa, pb;
    Eigen::Matrix3d Ra, Rb;
    evaluate(a, p_b_cam, pa, Ra);
    evaluate(b, p_b_cam, pb, Rb);
    J.block<3, 1>(0, i) = (pa - pb) / (2 * h);
    J.block<3, 1>(3, i) = (log_so3(Ra * R0.transpose()) - log_so3(Rb * R0.transpose())) / (2 * h);
  }
  Eigen::Matrix<double, 8, 8> S = Eigen::Matrix<double, 8, 8>::Zero();
  S.topLeftCorner<6, 6>() = cov;
  S(6, 6) = S(7, 7) = ptu_sigma * ptu_sigma;
  const Eigen::Matrix<double, 6, 6> C = J * S * J.transpose();
  out.cov_p = C.topLeftCorner<3, 3>();
  out.cov_att = C.bottomRightCorner<3, 3>();
  return out;
}

}  // namespace landing::vision
