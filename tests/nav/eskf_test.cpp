// The error-state Kalman filter on simulated IMU and vision streams from a known
// trajectory: convergence, bias estimation, consistency, black-outs and the
// paper's T_lim1/T_lim2 logic, outlier rejection, delayed fusion.

#include "trajectory.hpp"

#include <nav/eskf.hpp>
#include <nav/prefilter.hpp>

#include <gtest/gtest.h>

#include <functional>
#include <numbers>
#include <numeric>

namespace {

using namespace nav;

struct Scenario {
  double duration_s = 60;
  double vision_rate_hz = 20;
  double vision_delay_s = 0.110;  // the paper's vision latency
  double vision_sigma_m = 0.02;
  double attitude_sigma_rad = 0.005;
  std::vector<std::pair<double, double>> blackouts;  // [from, to) with no vision
  /// May alter a fix before it is fused; returns false to drop it.
  std::function<bool(double exposure_t, VisionFix&)> tamper;
  EskfOptions options;
  navtest::ImuErrors errors;
  uint64_t seed = 1;
  double warmup_s = 10;
};

struct Sample {
  double t;
  Eigen::Vector3d position_error, velocity_error;
  double attitude_error;  // [rad]
  double nees_position;
  bool valid;
};

struct Outcome {
  std::vector<Sample> samples;
  std::vector<std::pair<double, Eskf::Outcome>> fixes;  // exposure time, what the filter did
  Eskf filter;
  double rms(std::function<double(const Sample&)> f, double from = 0, double to = 1e9) const {
    double s = 0;
    int n = 0;
    for (const Sample& x : samples)
      if (x.valid && x.t >= from && x.t < to) s += f(x) * f(x), ++n;
    return n ? std::sqrt(s / n) : INFINITY;
  }
  const Sample& at(double t) const {
    for (const Sample& s : samples)
      if (s.t >= t - 1e-9) return s;
    return samples.back();
  }
};

bool in_blackout(const Scenario& s, double t) {
  for (auto [a, b] : s.blackouts)
    if (t >= a && t < b) return true;
  return false;
}

Outcome fly(const Scenario& sc) {
  navtest::Trajectory traj;
  Outcome out{{}, {}, Eskf(sc.options)};
  Eskf& filter = out.filter;
  navtest::SensorSim sensors(traj, sc.errors, sc.seed, filter.ins().gravity().z());
  Butterworth2 gyro_lp(25, 200), accel_lp(25, 1000.0 / 15);
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero(), accel = Eigen::Vector3d::Zero();
  struct Pending {
    double deliver_t;
    VisionFix fix;
  };
  std::vector<Pending> pending;
  const double vision_period = 1.0 / sc.vision_rate_hz;
  double next_vision = 0.02;
  // Base tick 1 ms: gyro every 5 ms (200 Hz), accel every 15 ms (66.7 Hz), filter every 20 ms (50 Hz).
  for (int ms = 1; ms <= static_cast<int>(sc.duration_s * 1000); ++ms) {
    const double t = ms * 1e-3;
    if (ms % 5 == 0) gyro = gyro_lp.step(sensors.gyro(t, 200));
    if (ms % 15 == 0) accel = accel_lp.step(sensors.accel(t, 1000.0 / 15));
    if (t >= next_vision - 1e-12) {
      if (!in_blackout(sc, t)) {
        VisionFix f;
        f.t = t;
        f.p_n = sensors.vision_p(t, sc.vision_sigma_m);
        f.cov_p = Eigen::Matrix3d::Identity() * sc.vision_sigma_m * sc.vision_sigma_m;
        f.q_n_b = sensors.vision_q(t, sc.attitude_sigma_rad);
        f.cov_att = Eigen::Matrix3d::Identity() * sc.attitude_sigma_rad * sc.attitude_sigma_rad;
        if (!sc.tamper || sc.tamper(t, f)) pending.push_back({t + sc.vision_delay_s, f});
      }
      next_vision += vision_period;
    }
    if (ms % 20 != 0 || ms < 30) continue;
    filter.predict(t, gyro, accel);
    for (auto it = pending.begin(); it != pending.end();) {
      if (it->deliver_t <= t + 1e-12) {
        out.fixes.emplace_back(it->fix.t, filter.update(it->fix));
        it = pending.erase(it);
      } else {
        ++it;
      }
    }
    Sample s{t, {}, {}, 0, 0, filter.valid()};
    if (s.valid) {
      const InsState& x = filter.state();
      s.position_error = x.r - traj.p(t);
      s.velocity_error = x.v - traj.v(t);
      s.attitude_error = x.q.angularDistance(traj.q(t));
      s.nees_position = s.position_error.dot(filter.covariance().block<3, 3>(0, 0).inverse() * s.position_error);
    }
    if (t >= sc.warmup_s || !s.valid) out.samples.push_back(s);
  }
  return out;
}

double norm_of(const Eigen::Vector3d& v) { return v.norm(); }

TEST(Eskf, ConvergesOnAKnownTrajectory) {
  Outcome o = fly(Scenario{});
  EXPECT_LT(o.rms([](const Sample& s) { return s.position_error.norm(); }), 0.03);
  EXPECT_LT(o.rms([](const Sample& s) { return s.velocity_error.norm(); }), 0.06);
  EXPECT_LT(o.rms([](const Sample& s) { return s.attitude_error; }), 0.3 * std::numbers::pi / 180);
  EXPECT_LE(o.filter.rejected(), o.fixes.size() / 100) << "a 99.9 % gate refuses almost no good fix";
}

TEST(Eskf, EstimatesTheAccelerometerBias) {
  Scenario sc;
  sc.duration_s = 120;
  Outcome o = fly(sc);
  const Eigen::Vector3d error = o.filter.state().accel_bias - sc.errors.accel_bias;
  EXPECT_LT(error.cwiseAbs().maxCoeff(), 0.01) << "estimated " << o.filter.state().accel_bias.transpose();
}

TEST(Eskf, IsConsistent) {
  // Position NEES averaged over the run and several seeds: 3 for a consistent
  // filter; well above means overconfident, well below too cautious.
  double sum = 0;
  int n = 0;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    Scenario sc;
    sc.seed = seed;
    Outcome o = fly(sc);
    for (const Sample& s : o.samples) sum += s.nees_position, ++n;
  }
  const double mean = sum / n;
  EXPECT_GT(mean, 1.0);  // measured 1.85: slightly cautious, as the default process noise is
  EXPECT_LT(mean, 6.0);  // tuned for real IMUs rather than this simulation's
}

TEST(Eskf, FiveSecondsOfBlackOutCostLessThanHalfAMetreOfAltitude) {
  Scenario sc;
  sc.blackouts = {{40, 45}};
  Outcome o = fly(sc);
  const Sample& end = o.at(45.0);
  ASSERT_TRUE(end.valid);
  EXPECT_LT(std::abs(end.position_error.z()), 0.5);
  EXPECT_LT(end.position_error.head<2>().norm(), 1.0);
  // And the filter knows it is uncertain: its 3σ covers the error.
  EXPECT_LT(end.nees_position, 14.2) << "χ²(3) 99.7 %";
}

TEST(Eskf, PassesFixesUncheckedAfterTLim1) {
  // A 0.9 s black-out, then fixes 1.5 m off: rejected (T_bo < T_lim1 = 2 s).
  // A 3 s black-out, then the same: accepted, because past T_lim1 the check is off.
  auto offset_after = [](double from) {
    return [from](double t, VisionFix& f) {
      if (t >= from && t < from + 0.05) f.p_n.x() += 1.5;
      return true;
    };
  };
  Scenario short_gap;
  short_gap.blackouts = {{30, 30.9}};
  short_gap.tamper = offset_after(30.9);
  Outcome a = fly(short_gap);
  Scenario long_gap;
  long_gap.blackouts = {{30, 33}};
  long_gap.tamper = offset_after(33);
  Outcome b = fly(long_gap);
  auto outcome_at = [](const Outcome& o, double t) {
    for (auto [ft, r] : o.fixes)
      if (ft >= t - 1e-9) return r;
    return Eskf::Outcome::kInvalid;
  };
  EXPECT_EQ(outcome_at(a, 30.9), Eskf::Outcome::kRejected);
  EXPECT_EQ(outcome_at(b, 33), Eskf::Outcome::kAccepted);
}

TEST(Eskf, ReinitialisesAfterTLim2) {
  Scenario sc;
  sc.options.t_lim2_s = 4;
  sc.blackouts = {{30, 35}};
  Outcome o = fly(sc);
  EXPECT_FALSE(o.at(34.5).valid) << "invalid past T_lim2";
  EXPECT_TRUE(o.at(35.5).valid) << "re-initialised by the next fix";
  EXPECT_EQ(o.filter.resets(), 1u);
  EXPECT_LT(o.rms([](const Sample& s) { return s.position_error.norm(); }, 40, 60), 0.05);
}

TEST(Eskf, RejectsALateOutlier) {
  Scenario sc;
  sc.tamper = [](double t, VisionFix& f) {
    if (std::abs(t - 25.02) < 1e-6) f.p_n.z() += 0.6;  // below Δ_max: only the χ² gate sees it
    return true;
  };
  Outcome o = fly(sc);
  bool rejected = false;
  for (auto [t, r] : o.fixes)
    if (std::abs(t - 25.02) < 1e-6) rejected = r == Eskf::Outcome::kRejected;
  EXPECT_TRUE(rejected);
  EXPECT_LT(std::abs(o.at(25.2).position_error.z()), 0.05) << "the outlier left no mark";
}

TEST(Eskf, DelayedFixesAreFusedAtTheirExposureTime) {
  Scenario compensated;
  compensated.options.fuse_attitude = false;
  Scenario naive = compensated;
  naive.options.delay_compensation = false;
  naive.options.gate = Gate::kPaper;  // fusing late fixes as if current would otherwise be gated away
  const double with = fly(compensated).rms([](const Sample& s) { return s.position_error.norm(); });
  const double without = fly(naive).rms([](const Sample& s) { return s.position_error.norm(); });
  EXPECT_LT(with, 0.5 * without) << "with " << with << " m, without " << without << " m";
}

TEST(Eskf, RefusesNonFiniteFixes) {
  Eskf f{EskfOptions{}};
  f.predict(0.0, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -9.81));
  VisionFix bad;
  bad.p_n.x() = std::nan("");
  EXPECT_EQ(f.update(bad), Eskf::Outcome::kInvalid);
  EXPECT_FALSE(f.valid());
}

}  // namespace
