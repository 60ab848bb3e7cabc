// The truth-based hover source, flying the vehicle model.

#include <sim/hover_controller.hpp>
#include <sim/vehicle_model.hpp>
#include <sim/wind_model.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace {

constexpr double kDt = 0.005;     // world step [s]
constexpr int kControlEvery = 4;  // the controller at 50 Hz

/// Flies `seconds` with the controller closing the loop on the truth; returns
/// the largest distance to the target over the last `tail` seconds.
double fly(sim::VehicleModel& heli, sim::HoverController& hover, sim::WindModel& wind,
           double seconds, double tail) {
  sim::VehicleCommand c;
  double worst = 0;
  const int steps = static_cast<int>(seconds / kDt);
  for (int k = 0; k < steps; ++k) {
    const sim::VehicleState& s = heli.state();
    if (k % kControlEvery == 0) c = hover.update(kControlEvery * kDt, s.p_n, s.v_n, s.q_n_b);
    heli.step(kDt, c, wind.wind_n());
    wind.step(kDt, -heli.state().p_n.z(), heli.state().v_n);
    if (k * kDt >= seconds - tail)
      worst = std::max(worst, (heli.state().p_n - hover.params().target_n).norm());
  }
  return worst;
}

TEST(HoverController, ReachesAndHoldsADistantTarget) {
  constexpr double kHoldTolerance = 0.02;  // [m]
  sim::VehicleModel heli{sim::VehicleParams{}};
  heli.reset_airborne(Eigen::Vector3d(-15, 0, -8), 0);
  sim::HoverParams p;
  p.target_n = Eigen::Vector3d(-5, 4, -4);
  p.target_heading = sim::deg_to_rad(-60);
  sim::HoverController hover(p);
  sim::WindModel calm(sim::WindParams{}, 1);
  EXPECT_LT(fly(heli, hover, calm, 60, 10), kHoldTolerance);
  EXPECT_NEAR(sim::euler_from_rotation(heli.state().q_n_b.toRotationMatrix()).z(), p.target_heading,
              1e-3);
}

TEST(HoverController, IntegralActionRemovesTheOffsetInASteadyWind) {
  constexpr double kHoldTolerance = 0.02;  // [m]
  sim::VehicleModel heli{sim::VehicleParams{}};
  heli.reset_airborne(Eigen::Vector3d(-15, 0, -8), 0);
  sim::HoverController hover{sim::HoverParams{}};
  sim::WindModel wind(
      sim::WindParams{.mean_speed = sim::kmh_to_mps(30), .from_direction = sim::deg_to_rad(60)}, 1);
  EXPECT_LT(fly(heli, hover, wind, 120, 20), kHoldTolerance);
  // Holding station against the wind means leaning into it.
  const Eigen::Vector3d e = sim::euler_from_rotation(heli.state().q_n_b.toRotationMatrix());
  EXPECT_GT(std::hypot(e.x(), e.y()), sim::deg_to_rad(1));
}

TEST(HoverController, PointAtAimsTheCameraAtThePad) {
  double pan = 0, tilt = 0;
  const Eigen::Quaterniond level_north = sim::quaternion_from_euler(0, 0, 0);
  sim::point_at(Eigen::Vector3d(-15, 0, -8), level_north, Eigen::Vector3d::Zero(), pan, tilt);
  EXPECT_NEAR(pan, 0, 1e-12);
  EXPECT_NEAR(tilt, std::atan2(8.0, 15.0), 1e-12);  // 28° down
  const Eigen::Quaterniond facing_east = sim::quaternion_from_euler(0, 0, sim::kPi / 2);
  sim::point_at(Eigen::Vector3d(-15, 0, -8), facing_east, Eigen::Vector3d::Zero(), pan, tilt);
  EXPECT_NEAR(pan, -sim::kPi / 2, 1e-12);  // the pad is to the left
}

}  // namespace
