#include "landing_codecs.hpp"

#include <alight/tap_cdr.hpp>

namespace landing::taps {

namespace {

template <class P>
void point(P& out, const Eigen::Vector3d& v) {
  out.x(v.x());
  out.y(v.y());
  out.z(v.z());
}

void quaternion(geometry_msgs::msg::Quaternion& out, const Eigen::Quaterniond& q) {
  out.x(q.x());
  out.y(q.y());
  out.z(q.z());
  out.w(q.w());
}

template <size_t N, class M>
void row_major(std::array<double, N>& out, const M& m) {
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) out[static_cast<size_t>(r * m.cols() + c)] = m(r, c);
}

}  // namespace

bool to_dds(const VisionPose& m, const alight_tap_context& c, geometry_msgs::msg::PoseWithCovarianceStamped& out) {
  if (!m.valid) return false;
  alight::fill_header(out.header(), c, m.header, "pad_ned");
  point(out.pose().pose().position(), m.p_n);
  quaternion(out.pose().pose().orientation(), m.q_n_b);
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();
  cov.topLeftCorner<3, 3>() = m.cov_p;
  cov.bottomRightCorner<3, 3>() = m.cov_att;
  row_major(out.pose().covariance(), cov);
  return true;
}

bool to_dds(const ImuSample& m, const alight_tap_context& c, sensor_msgs::msg::Imu& out) {
  alight::fill_header(out.header(), c, m.header, "body_frd");
  out.orientation().w(1.0);
  out.orientation_covariance()[0] = -1;  // no orientation
  point(out.angular_velocity(), m.gyro_b);
  point(out.linear_acceleration(), m.accel_b);
  if (!m.has_gyro) out.angular_velocity_covariance()[0] = -1;
  if (!m.has_accel) out.linear_acceleration_covariance()[0] = -1;
  return true;
}

bool to_dds(const Image& m, const alight_tap_context& c, sensor_msgs::msg::Image& out) {
  alight::fill_header(out.header(), c, m.header, "camera");
  out.height(static_cast<uint32_t>(m.height));
  out.width(static_cast<uint32_t>(m.width));
  out.encoding("mono8");
  out.is_bigendian(0);
  out.step(static_cast<uint32_t>(m.width));
  out.data(m.pixels);
  return true;
}

bool to_dds(const NavState& m, const alight_tap_context& c, landing_msgs::msg::NavState& out) {
  alight::fill_header(out.header(), c, m.header, "pad_ned");
  out.valid(m.valid);
  point(out.position(), m.p_n);
  point(out.velocity(), m.v_n);
  quaternion(out.orientation(), m.q_n_b);
  point(out.accel_bias(), m.accel_bias_b);
  point(out.sigma_position(), m.cov_p.diagonal().cwiseMax(0).cwiseSqrt());
  point(out.sigma_velocity(), m.cov_v.diagonal().cwiseMax(0).cwiseSqrt());
  out.blackout_s(m.blackout_s);
  out.nis(m.nis);
  return true;
}

bool to_dds(const PtuState& m, const alight_tap_context& c, landing_msgs::msg::PtuState& out) {
  alight::fill_header(out.header(), c, m.header, "body_frd");
  out.pan_rad(m.pan_rad);
  out.tilt_rad(m.tilt_rad);
  out.pan_rate_rad_s(m.pan_rate_rad_s);
  out.tilt_rate_rad_s(m.tilt_rate_rad_s);
  return true;
}

bool to_dds(const PtuCommand& m, const alight_tap_context& c, landing_msgs::msg::PtuCommand& out) {
  alight::fill_header(out.header(), c, m.header, "body_frd");
  out.pan_rad(m.pan_rad);
  out.tilt_rad(m.tilt_rad);
  return true;
}

bool to_dds(const ExposureCommand& m, const alight_tap_context& c, landing_msgs::msg::ExposureCommand& out) {
  alight::fill_header(out.header(), c, m.header, "camera");
  out.shutter_s(m.shutter_s);
  out.gain(m.gain);
  return true;
}

bool to_dds(const ControlCommand& m, const alight_tap_context& c, landing_msgs::msg::ControlCommand& out) {
  alight::fill_header(out.header(), c, m.header, "pad_ned");
  out.pitch_rad(m.pitch_rad);
  out.roll_rad(m.roll_rad);
  out.yaw_rate_rad_s(m.yaw_rate_rad_s);
  out.vz_mps(m.vz_mps);
  out.throttle(m.throttle);
  out.engine_on(m.engine_on);
  return true;
}

bool to_dds(const LandingStatus& m, const alight_tap_context& c, landing_msgs::msg::LandingStatus& out) {
  alight::fill_header(out.header(), c, m.header, "pad_ned");
  out.mode(static_cast<int32_t>(m.mode));
  out.mode_name(to_string(m.mode));
  point(out.target(), m.target_n);
  out.target_heading_rad(m.target_heading_rad);
  out.touched_down(m.touched_down);
  return true;
}

bool to_dds(const PadDetection& m, const alight_tap_context& c, landing_msgs::msg::PadDetection& out) {
  alight::fill_header(out.header(), c, m.header, "camera");
  out.found(m.found);
  out.triplet(m.triplet);
  out.ellipses(m.ellipses);
  point(out.rvec(), m.rvec_c_p);
  point(out.t(), m.t_c_p);
  row_major(out.covariance(), m.covariance);
  out.rms_px(m.rms_px);
  out.center_u_px(m.center_px.x());
  out.center_v_px(m.center_px.y());
  out.background(m.background);
  out.threshold(m.threshold);
  return true;
}

bool to_dds(const VehicleTruth& m, const alight_tap_context& c, landing_msgs::msg::VehicleTruth& out) {
  alight::fill_header(out.header(), c, m.header, "pad_ned");
  point(out.position(), m.p_n);
  point(out.velocity(), m.v_n);
  quaternion(out.orientation(), m.q_n_b);
  point(out.angular_rate(), m.omega_b);
  point(out.acceleration(), m.accel_n);
  point(out.specific_force(), m.specific_force_b);
  point(out.wind(), m.wind_n);
  out.on_ground(m.on_ground);
  out.contact_force_n(m.contact_force_n);
  out.throttle(m.throttle);
  out.engine_on(m.engine_on);
  return true;
}

}  // namespace landing::taps
