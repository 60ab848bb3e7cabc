#include "monitor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace {

using alight::detail::Histogram;

TEST(Histogram, BucketsCoverEveryValueContiguously) {
  int64_t expected_lower = 0;
  for (int i = 0; i < Histogram::kBuckets; ++i) {
    auto [lo, hi] = Histogram::bounds(i);
    EXPECT_EQ(lo, expected_lower) << "bucket " << i;
    EXPECT_EQ(Histogram::index(lo), i);
    EXPECT_EQ(Histogram::index(hi - 1), i);
    if (lo >= Histogram::kExact) EXPECT_LE(static_cast<double>(hi - lo) / static_cast<double>(lo), 1.0 / 32 + 1e-12);
    else EXPECT_EQ(hi - lo, 1);
    expected_lower = hi;
  }
}

TEST(Histogram, QuantilesWithinBucketResolutionOfExact) {
  std::mt19937_64 rng(5);
  std::lognormal_distribution<double> dist(9.0, 1.5);  // ~8 µs median, heavy tail
  Histogram h;
  std::vector<int64_t> values;
  for (int i = 0; i < 100000; ++i) {
    int64_t v = static_cast<int64_t>(dist(rng));
    values.push_back(v);
    h.record(v);
  }
  std::sort(values.begin(), values.end());
  for (double q : {0.5, 0.9, 0.99, 0.999}) {
    int64_t exact = values[static_cast<size_t>(std::ceil(q * values.size())) - 1];
    EXPECT_NEAR(static_cast<double>(h.quantile(q)), static_cast<double>(exact), exact * 0.02) << "q=" << q;
  }
  EXPECT_EQ(h.max(), values.back());
  EXPECT_EQ(h.min(), values.front());
  EXPECT_EQ(h.count(), values.size());
}

TEST(Histogram, EmptyIsZeroAndExactBelow64) {
  Histogram h;
  EXPECT_EQ(h.quantile(0.5), 0);
  for (int v = 0; v < 10; ++v) h.record(v);
  EXPECT_EQ(h.quantile(0.5), 4);
  EXPECT_EQ(h.quantile(1.0), 9);
}

}  // namespace
