#include <landing/frames.hpp>

#include <gtest/gtest.h>

#include <numbers>

namespace {

using namespace landing;

void expect_near(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  EXPECT_NEAR((a - b).norm(), 0.0, 1e-12) << a.transpose() << " vs " << b.transpose();
}

TEST(Frames, CameraPointsForwardThenDownWithTilt) {
  const Eigen::Vector3d optical_axis_c(0, 0, 1), right_c(1, 0, 0);
  expect_near(R_b_c(0, 0) * optical_axis_c, Eigen::Vector3d::UnitX());
  expect_near(R_b_c(0, 0) * right_c, Eigen::Vector3d::UnitY());
  expect_near(R_b_c(0, std::numbers::pi / 2) * optical_axis_c, Eigen::Vector3d::UnitZ());
  expect_near(R_b_c(std::numbers::pi / 2, 0) * optical_axis_c,
              Eigen::Vector3d::UnitY());  // pan right
  EXPECT_NEAR(R_b_c(0.3, 0.7).determinant(), 1.0, 1e-12);
}

TEST(Frames, PadFrameIsEastNorthUp) {
  EXPECT_NEAR(R_n_p().determinant(), 1.0, 1e-12);
  expect_near(R_n_p() * Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX());   // pad +y is north
  expect_near(R_n_p() * Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ());  // pad +z is up
}

TEST(Frames, EulerRoundTrip) {
  Euler e{0.1, -0.2, 2.5};
  Euler back = euler_from_q(q_from_euler(e));
  EXPECT_NEAR(back.roll, e.roll, 1e-12);
  EXPECT_NEAR(back.pitch, e.pitch, 1e-12);
  EXPECT_NEAR(back.yaw, e.yaw, 1e-12);
}

}  // namespace
