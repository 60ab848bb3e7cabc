#include <vision/vehicle_pose.hpp>

#include <landing/frames.hpp>

#include <gtest/gtest.h>

#include <random>

namespace {

using namespace landing::vision;

struct Truth {
  Eigen::Vector3d p_n;
  Eigen::Matrix3d R_n_b;
  double pan, tilt;
  Eigen::Vector3d p_b_cam{0.3, 0, 0.5};
  /// The pad's pose in the camera that this vehicle state gives.
  void pad_in_camera(Eigen::Vector3d& rvec, Eigen::Vector3d& t) const {
    const Eigen::Matrix3d R_b_c = landing::R_b_c(pan, tilt);
    const Eigen::Matrix3d R_n_c = R_n_b * R_b_c;
    const Eigen::Vector3d p_n_cam = p_n + R_n_b * p_b_cam;
    const Eigen::Matrix3d R_c_p = R_n_c.transpose() * landing::R_n_p();
    t = -R_c_p * (landing::R_n_p().transpose() * p_n_cam);
    const Eigen::AngleAxisd aa(R_c_p);
    rvec = aa.angle() * aa.axis();
  }
};

TEST(VehiclePose, RecoversTheVehicleFromThePadPose) {
  const Truth truth{
      {-8.0, 3.0, -6.5}, landing::q_from_euler({0.05, -0.08, 2.1}).toRotationMatrix(), 0.4, 0.9};
  Eigen::Vector3d rvec, t;
  truth.pad_in_camera(rvec, t);
  const auto v = vehicle_pose(rvec, t, Eigen::Matrix<double, 6, 6>::Identity() * 1e-6,
                              {truth.pan, truth.tilt}, 0, truth.p_b_cam);
  EXPECT_LT((v.p_n - truth.p_n).norm(), 1e-9);
  EXPECT_LT(Eigen::AngleAxisd(v.q_n_b.toRotationMatrix() * truth.R_n_b.transpose()).angle(), 1e-9);
}

TEST(VehiclePose, PropagatedCovarianceMatchesMonteCarlo) {
  const Truth truth{
      {5.0, -2.0, -10.0}, landing::q_from_euler({0.02, 0.03, -0.7}).toRotationMatrix(), -0.3, 1.1};
  Eigen::Vector3d rvec, t;
  truth.pad_in_camera(rvec, t);
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();
  cov.diagonal() << 1e-5, 2e-5, 1e-5, 1e-4, 1e-4, 4e-4;
  cov(3, 5) = cov(5, 3) = 1e-4;
  const double ptu_sigma = 0.001;
  const auto v = vehicle_pose(rvec, t, cov, {truth.pan, truth.tilt}, ptu_sigma, truth.p_b_cam);
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0, 1);
  const Eigen::Matrix<double, 6, 6> L = cov.llt().matrixL();
  Eigen::Matrix3d sp = Eigen::Matrix3d::Zero(), sa = Eigen::Matrix3d::Zero();
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    Eigen::Matrix<double, 6, 1> z;
    for (int k = 0; k < 6; ++k) z[k] = g(rng);
    const Eigen::Matrix<double, 6, 1> x = L * z;
    const auto s = vehicle_pose(rvec + x.head<3>(), t + x.tail<3>(), cov,
                                {truth.pan + ptu_sigma * g(rng), truth.tilt + ptu_sigma * g(rng)},
                                0, truth.p_b_cam);
    const Eigen::Vector3d dp = s.p_n - v.p_n;
    const Eigen::AngleAxisd da(s.q_n_b.toRotationMatrix() * v.q_n_b.toRotationMatrix().transpose());
    const Eigen::Vector3d dt = da.angle() * da.axis();
    sp += dp * dp.transpose() / n;
    sa += dt * dt.transpose() / n;
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(sp(i, i), v.cov_p(i, i), 0.12 * v.cov_p(i, i)) << i;
    EXPECT_NEAR(sa(i, i), v.cov_att(i, i), 0.12 * v.cov_att(i, i)) << i;
  }
}

TEST(VehiclePose, InterpolatesPtuAnglesAtTheExposureStamp) {
  const std::vector<PtuSample> s{
      {1.00, 0.10, 0.50, 1.0, 0.0}, {1.02, 0.12, 0.52, 1.0, 1.0}, {1.04, 0.14, 0.53, 1.0, 0.5}};
  auto a = ptu_angles_at(s, 1.01, 0.05);
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->pan, 0.11, 1e-12);
  EXPECT_NEAR(a->tilt, 0.51, 1e-12);
  a = ptu_angles_at(s, 1.04, 0.05);
  EXPECT_NEAR(a->tilt, 0.53, 1e-12);
  a = ptu_angles_at(s, 1.06, 0.05);  // beyond the newest: its rates
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->pan, 0.16, 1e-12);
  EXPECT_NEAR(a->tilt, 0.54, 1e-12);
  EXPECT_FALSE(ptu_angles_at(s, 1.2, 0.05));   // too far beyond
  EXPECT_FALSE(ptu_angles_at(s, 0.99, 0.05));  // older than all
  EXPECT_FALSE(ptu_angles_at({}, 1.0, 0.05));
}

}  // namespace
