// The IMU's spike rejector: single-sample spikes out, the signal's real changes through.

#include <nav/prefilter.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace {

using nav::SpikeRejector;

TEST(SpikeRejector, ReplacesASpikeByTheMedianOfTheLastFive) {
  SpikeRejector r(5.0);
  for (int i = 0; i < 10; ++i) r.step(Eigen::Vector3d(0.1 * i, 0, 9.81));
  const Eigen::Vector3d out = r.step(Eigen::Vector3d(1.0, 0, 9.81 + 30));  // a spike on z
  EXPECT_DOUBLE_EQ(out.z(), 9.81);
  EXPECT_DOUBLE_EQ(out.x(), 0.8);  // the whole sample is the median's: x's median of 0.6 … 1.0
  EXPECT_EQ(r.rejected(), 1u);
  EXPECT_DOUBLE_EQ(r.step(Eigen::Vector3d(1.1, 0, 9.81)).x(), 1.1) << "the next sample is itself again";
}

TEST(SpikeRejector, LetsAStepThroughOnceItHasLastedThreeSamples) {
  SpikeRejector r(5.0);
  for (int i = 0; i < 10; ++i) r.step(Eigen::Vector3d(0, 0, 0));
  EXPECT_DOUBLE_EQ(r.step(Eigen::Vector3d(0, 0, 20)).z(), 0);
  EXPECT_DOUBLE_EQ(r.step(Eigen::Vector3d(0, 0, 20)).z(), 0);
  EXPECT_DOUBLE_EQ(r.step(Eigen::Vector3d(0, 0, 20)).z(), 20);  // now the median itself
  EXPECT_DOUBLE_EQ(r.step(Eigen::Vector3d(0, 0, 20)).z(), 20);
  EXPECT_EQ(r.rejected(), 2u);
}

TEST(SpikeRejector, PassesASmoothSignalUnchanged) {
  SpikeRejector r(0.5);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d x(std::sin(0.01 * i), 3 * std::cos(0.02 * i), 0.001 * i);
    EXPECT_EQ(r.step(x), x);
  }
  EXPECT_EQ(r.rejected(), 0u);
}

}  // namespace
