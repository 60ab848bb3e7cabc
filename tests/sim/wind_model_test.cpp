// The wind: mean direction, Dryden turbulence statistics, discrete gusts, seeds.

#include <sim/units.hpp>
#include <sim/wind_model.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using sim::WindModel;
using sim::WindParams;

const Eigen::Vector3d kHovering = Eigen::Vector3d::Zero();

TEST(WindModel, MeanWindBlowsFromItsMeteorologicalDirection) {
  const double speed = sim::kmh_to_mps(20);
  auto mean = [&](double from_deg) {
    return WindModel(WindParams{.mean_speed = speed, .from_direction = sim::deg_to_rad(from_deg)},
                     1)
        .mean_n();
  };
  EXPECT_LT((mean(0) - Eigen::Vector3d(-speed, 0, 0)).norm(),
            1e-12);  // from the north, to the south
  EXPECT_LT((mean(90) - Eigen::Vector3d(0, -speed, 0)).norm(),
            1e-12);  // from the east, to the west
  EXPECT_LT((mean(270) - Eigen::Vector3d(0, speed, 0)).norm(), 1e-12);
  WindModel calm(WindParams{.mean_speed = speed, .from_direction = 0}, 1);
  for (int k = 0; k < 100; ++k) calm.step(0.01, 10, kHovering);
  EXPECT_LT((calm.wind_n() - Eigen::Vector3d(-speed, 0, 0)).norm(),
            1e-12);  // no turbulence, no gusts
}

TEST(WindModel, DrydenScalesFollowTheLowAltitudeSpecification) {
  constexpr double kTolerance = 1e-9;
  const double w20 = 10;
  // At 1000 ft the low-altitude model meets the isotropic one: L = h, σ_u = σ_v = σ_w.
  const sim::DrydenScales high = sim::dryden_low_altitude(sim::feet_to_m(1000), w20);
  EXPECT_NEAR(high.L_u, sim::feet_to_m(1000), 1e-6);
  EXPECT_NEAR(high.L_w, sim::feet_to_m(1000), 1e-6);
  EXPECT_NEAR(high.sigma_u, high.sigma_w, kTolerance);
  // σ_w = 0.1 W20 at every height; the horizontal components are stronger and longer near the
  // ground.
  const sim::DrydenScales low = sim::dryden_low_altitude(10.0, w20);
  EXPECT_NEAR(low.sigma_w, 0.1 * w20, kTolerance);
  EXPECT_NEAR(low.L_w, 10.0, 1e-9);
  EXPECT_GT(low.sigma_u, 1.8 * low.sigma_w);
  EXPECT_GT(low.L_u, 5 * low.L_w);
  // At 100 ft (MIL-F-8785C by hand): σ_u/σ_w = 0.2593^−0.4 = 1.716, L_u = 100 ft / 0.2593^1.2 =
  // 505.2 ft.
  const sim::DrydenScales mid = sim::dryden_low_altitude(sim::feet_to_m(100), w20);
  EXPECT_NEAR(mid.sigma_u / mid.sigma_w, 1.7158, 1e-3);
  EXPECT_NEAR(sim::m_to_feet(mid.L_u), 505.17, 0.05);
  EXPECT_NEAR(mid.L_v, mid.L_u, 1e-9);
  EXPECT_NEAR(sim::m_to_feet(mid.L_w), 100.0, 1e-9);
  // Below 10 ft the scales stay at their 10 ft values.
  const sim::DrydenScales ground = sim::dryden_low_altitude(0.0, w20);
  EXPECT_NEAR(ground.L_w, sim::feet_to_m(10), 1e-9);
}

TEST(WindModel, TurbulenceHasTheConfiguredMeanIntensitiesAndCorrelationTime) {
  constexpr double kIntensityTolerance = 0.10;   // relative, of σ
  constexpr double kMeanTolerance = 0.1;         // of σ_u
  constexpr double kCorrelationTolerance = 0.1;  // of the autocorrelation at one correlation time
  const double altitude = 10, dt = 0.05;
  const WindParams p{.mean_speed = sim::kmh_to_mps(30),
                     .from_direction = sim::deg_to_rad(45),
                     .turbulence_w20 = sim::kmh_to_mps(30)};
  WindModel wind(p, 42);
  const sim::DrydenScales s = sim::dryden_low_altitude(altitude, p.turbulence_w20);
  const size_t n = 400000;  // 20000 s, thousands of correlation times
  std::vector<double> u(n), v(n), w(n);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  // The wind axes: u along the mean wind (towards 225°), v to its right, w down.
  const double to = p.from_direction + sim::kPi;
  const Eigen::Vector3d ex(std::cos(to), std::sin(to), 0), ey(-std::sin(to), std::cos(to), 0);
  for (size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d w_n = wind.step(dt, altitude, kHovering);
    mean += w_n;
    const Eigen::Vector3d d = w_n - wind.mean_n();
    u[k] = d.dot(ex);
    v[k] = d.dot(ey);
    w[k] = d.z();
  }
  mean /= static_cast<double>(n);
  EXPECT_LT((mean - wind.mean_n()).norm(), kMeanTolerance * s.sigma_u);
  auto rms = [](const std::vector<double>& x) {
    double a = 0;
    for (double e : x) a += e * e;
    return std::sqrt(a / static_cast<double>(x.size()));
  };
  EXPECT_NEAR(rms(u), s.sigma_u, kIntensityTolerance * s.sigma_u);
  EXPECT_NEAR(rms(v), s.sigma_v, kIntensityTolerance * s.sigma_v);
  EXPECT_NEAR(rms(w), s.sigma_w, kIntensityTolerance * s.sigma_w);
  // u is first order: its autocorrelation at lag L_u/V is e^{−1}.
  const size_t lag = static_cast<size_t>(std::lround(s.L_u / p.mean_speed / dt));
  double c = 0;
  for (size_t k = 0; k + lag < n; ++k) c += u[k] * u[k + lag];
  c /= static_cast<double>(n - lag) * rms(u) * rms(u);
  EXPECT_NEAR(c, std::exp(-1.0), kCorrelationTolerance);
  // v and w are second order: R(ξ) = σ²(1 − ξ/2L)e^{−ξ/L}, 0.184 at one scale and 0 at two.
  auto correlation = [&](const std::vector<double>& x, double scale, double lags) {
    const size_t l = static_cast<size_t>(std::lround(lags * scale / p.mean_speed / dt));
    double a = 0;
    for (size_t k = 0; k + l < n; ++k) a += x[k] * x[k + l];
    return a / (static_cast<double>(n - l) * rms(x) * rms(x));
  };
  EXPECT_NEAR(correlation(w, s.L_w, 1), 0.5 * std::exp(-1.0), kCorrelationTolerance / 2);
  EXPECT_NEAR(correlation(w, s.L_w, 2), 0.0, kCorrelationTolerance / 2);
  EXPECT_NEAR(correlation(v, s.L_v, 1), 0.5 * std::exp(-1.0), kCorrelationTolerance);
  EXPECT_NEAR(correlation(v, s.L_v, 2), 0.0, kCorrelationTolerance);
}

TEST(WindModel, TurbulenceIntensityIsExactForAnyStepLength) {
  // The filters are discretised exactly: even steps as long as the correlation
  // time keep the stationary intensities.
  constexpr double kTolerance = 0.03;  // relative; 200 000 nearly independent samples
  const double altitude = 10, dt = 1.0;
  const WindParams p{.mean_speed = sim::kmh_to_mps(30), .turbulence_w20 = sim::kmh_to_mps(30)};
  const sim::DrydenScales s = sim::dryden_low_altitude(altitude, p.turbulence_w20);
  ASSERT_GT(p.mean_speed * dt / s.L_w, 0.5);  // a = V dt / L_w: a coarse step
  WindModel wind(p, 17);
  Eigen::Vector3d sum2 = Eigen::Vector3d::Zero();
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    wind.step(dt, altitude, kHovering);
    sum2 += wind.turbulence_uvw().cwiseAbs2();
  }
  const Eigen::Vector3d rms = (sum2 / n).cwiseSqrt();
  EXPECT_NEAR(rms.x(), s.sigma_u, kTolerance * s.sigma_u);
  EXPECT_NEAR(rms.y(), s.sigma_v, kTolerance * s.sigma_v);
  EXPECT_NEAR(rms.z(), s.sigma_w, kTolerance * s.sigma_w);
}

TEST(WindModel, GustsPeakAtTheirConfiguredSpeed) {
  constexpr double kPeakTolerance = 0.01;  // [m/s]
  const WindParams p{.mean_speed = sim::kmh_to_mps(30),
                     .from_direction = sim::deg_to_rad(200),
                     .gust_peak_speed = sim::kmh_to_mps(45),
                     .gust_duration = 3,
                     .gust_interval = 20};
  WindModel wind(p, 7);
  double top = 0, bottom = 1e9;
  int gusts = 0;
  bool in_gust = false;
  const double dt = 0.01;
  const double seconds = 2300;  // about 100 gusts of 3 s every ~23 s
  for (int k = 0; k < static_cast<int>(seconds / dt); ++k) {
    const double speed = wind.step(dt, 10, kHovering).norm();
    top = std::max(top, speed);
    bottom = std::min(bottom, speed);
    if (!in_gust && wind.gust() > 0) ++gusts;
    in_gust = wind.gust() > 0;
    // Gusts add along the mean wind only.
    ASSERT_LT((wind.wind_n().normalized() - wind.mean_n().normalized()).norm(), 1e-12);
  }
  EXPECT_NEAR(top, p.gust_peak_speed, kPeakTolerance);
  EXPECT_NEAR(bottom, p.mean_speed, 1e-9);
  EXPECT_GT(gusts, 70);  // Poisson, mean 100
  EXPECT_LT(gusts, 130);
}

TEST(WindModel, TheSameSeedGivesTheSameWindAndAnotherSeedAnother) {
  const WindParams p{.mean_speed = 5, .turbulence_w20 = 5, .gust_peak_speed = 8};
  WindModel a(p, 3), b(p, 3), c(p, 4);
  bool differs = false;
  for (int k = 0; k < 5000; ++k) {
    const Eigen::Vector3d wa = a.step(0.01, 8, kHovering), wb = b.step(0.01, 8, kHovering);
    const Eigen::Vector3d wc = c.step(0.01, 8, kHovering);
    ASSERT_EQ(wa, wb);
    differs = differs || wa != wc;
  }
  EXPECT_TRUE(differs);
}

TEST(WindModel, RejectsNegativeSpeeds) {
  EXPECT_THROW(WindModel(WindParams{.mean_speed = -1}, 1), std::invalid_argument);
  EXPECT_THROW(WindModel(WindParams{.gust_duration = 0}, 1), std::invalid_argument);
}

}  // namespace
