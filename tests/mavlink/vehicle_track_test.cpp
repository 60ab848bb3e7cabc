// VehicleTrack: the autopilot's pose at an earlier time, from its recent samples.

#include <mavlink/vehicle_track.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace mavlink {
namespace {

constexpr int64_t kMs = 1'000'000;

Eigen::Quaterniond yaw(double rad) { return Eigen::Quaterniond(Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitZ())); }

TEST(VehicleTrack, InterpolatesBetweenSamples) {
  VehicleTrack track;
  EXPECT_FALSE(track.at(0));  // nothing yet
  track.add_position(100 * kMs, {0, 0, -5});
  EXPECT_FALSE(track.at(100 * kMs));  // positions without attitudes
  track.add_attitude(100 * kMs, yaw(0));
  track.add_position(200 * kMs, {1, 2, -7});
  track.add_attitude(200 * kMs, yaw(std::numbers::pi / 2));

  const auto mid = track.at(150 * kMs);
  ASSERT_TRUE(mid);
  EXPECT_TRUE(mid->p.isApprox(Eigen::Vector3d(0.5, 1, -6), 1e-12));
  EXPECT_NEAR(mid->q.angularDistance(yaw(std::numbers::pi / 4)), 0,
              1e-12);  // half way round, not a chord
  const auto quarter = track.at(125 * kMs);
  ASSERT_TRUE(quarter);
  EXPECT_TRUE(quarter->p.isApprox(Eigen::Vector3d(0.25, 0.5, -5.5), 1e-12));
  EXPECT_NEAR(quarter->q.angularDistance(yaw(std::numbers::pi / 8)), 0, 1e-12);
  EXPECT_TRUE(track.at(100 * kMs)->p.isApprox(Eigen::Vector3d(0, 0, -5)));
}

TEST(VehicleTrack, OutsideItsSamples) {
  VehicleTrack track(1.0);
  for (int i = 0; i <= 30; ++i) {
    track.add_position(i * 100 * kMs, {static_cast<double>(i), 0, 0});
    track.add_attitude(i * 100 * kMs, yaw(0));
  }
  // Before the oldest kept (one second behind the newest, 3 s): unknown.
  EXPECT_FALSE(track.at(2000 * kMs - 1));
  EXPECT_TRUE(track.at(2000 * kMs));
  // Past the newest: the newest, within the reach.
  EXPECT_EQ(track.at(3040 * kMs)->p.x(), 30);
  EXPECT_FALSE(track.at(3060 * kMs));
  EXPECT_TRUE(track.at(3060 * kMs, 100 * kMs));
  // A sample older than the newest is ignored.
  track.add_position(2950 * kMs, {-100, 0, 0});
  EXPECT_NEAR(track.at(2950 * kMs)->p.x(), 29.5, 1e-12);
}

}  // namespace
}  // namespace mavlink
