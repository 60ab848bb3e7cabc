#include <sim/units.hpp>
#include <sim/wind_model.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sim {

namespace {

/// One step of the Dryden second-order filter (1 + √3·T s)/(1 + T s)² in
/// normalised coordinates ξ = (2√T·z, 2T^{3/2}·ż), whose stationary covariance is
/// the identity whatever T: ξ' = Φ ξ + chol(I − Φ Φᵀ)·n, with a = dt/T,
/// Φ = e^{−a} [[1 + a, a], [−a, 1 − a]]. The output is (ξ₁ + √3 ξ₂)/2, of unit variance.
void second_order_step(Eigen::Vector2d& xi, double a, double n1, double n2) {
  const double e = std::exp(-a);
  const Eigen::Vector2d next(e * ((1 + a) * xi(0) + a * xi(1)), e * (-a * xi(0) + (1 - a) * xi(1)));
  double q11, q12, q22;
  if (a < 1e-3) {
    // Series of 4∫₀ᵃ e^{−2b}(b², b(1−b), (1−b)²) db: the closed form cancels badly here.
    q11 = 4 * (a * a * a / 3 - a * a * a * a / 2);
    q12 = 4 * (a * a / 2 - a * a * a);
    q22 = 4 * (a - 2 * a * a);
  } else {
    const double e2 = e * e;
    q11 = 1 - e2 * (1 + 2 * a + 2 * a * a);
    q12 = 2 * a * a * e2;
    q22 = 1 - e2 * (1 - 2 * a + 2 * a * a);
  }
  const double l11 = std::sqrt(std::max(q11, 0.0));
  const double l21 = l11 > 0 ? q12 / l11 : 0.0;
  const double l22 = std::sqrt(std::max(q22 - l21 * l21, 0.0));
  xi = next + Eigen::Vector2d(l11 * n1, l21 * n1 + l22 * n2);
}

}  // namespace

DrydenScales dryden_low_altitude(double altitude_m, double w20) {
  // MIL-F-8785C low altitude (h < 1000 ft), h in feet:
  //   L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2
  //   σ_w = 0.1 W20, σ_u = σ_v = σ_w / (0.177 + 0.000823 h)^0.4
  const double h = std::clamp(m_to_feet(altitude_m), 10.0, 1000.0);
  const double k = 0.177 + 0.000823 * h;
  DrydenScales s;
  s.L_w = feet_to_m(h);
  s.L_u = s.L_v = feet_to_m(h / std::pow(k, 1.2));
  s.sigma_w = 0.1 * w20;
  s.sigma_u = s.sigma_v = s.sigma_w / std::pow(k, 0.4);
  return s;
}

WindModel::WindModel(const WindParams& p, uint64_t seed) : params_(p), rng_(seed) {
  if (p.mean_speed < 0 || p.turbulence_w20 < 0 || p.gust_peak_speed < 0)
    throw std::invalid_argument("wind parameters: speeds must not be negative");
  if (!(p.gust_duration > 0) || !(p.gust_interval > 0))
    throw std::invalid_argument("wind parameters: gust duration and interval must be positive");
  if (!(p.min_airspeed > 0))
    throw std::invalid_argument("wind parameters: min_airspeed must be positive");
  // Start in the stationary distribution (unit variance in normalised states).
  u_ = normal_(rng_);
  v_state_ = Eigen::Vector2d(normal_(rng_), normal_(rng_));
  w_state_ = Eigen::Vector2d(normal_(rng_), normal_(rng_));
  // Gusts draw from their own stream, so that they do not change the turbulence.
  gust_rng_.seed(seed ^ 0x9e3779b97f4a7c15ull);
  next_gust_ = std::exponential_distribution<double>(1.0 / p.gust_interval)(gust_rng_);
  gust_start_ = -1;
  wind_n_ = mean_n();
}

Eigen::Vector3d WindModel::mean_n() const {
  const double to = params_.from_direction + kPi;  // the direction the air moves to
  return params_.mean_speed * Eigen::Vector3d(std::cos(to), std::sin(to), 0);
}

Eigen::Vector3d WindModel::turbulence_uvw() const {
  constexpr double kSqrt3 = 1.7320508075688772;
  return {sigma_u_ * u_, sigma_v_ * 0.5 * (v_state_(0) + kSqrt3 * v_state_(1)),
          sigma_w_ * 0.5 * (w_state_(0) + kSqrt3 * w_state_(1))};
}

void WindModel::update_gust() {
  const double amplitude = params_.gust_peak_speed - params_.mean_speed;
  if (amplitude <= 0) {
    gust_ = 0;
    return;
  }
  if (gust_start_ < 0 && t_ >= next_gust_) gust_start_ = next_gust_;
  if (gust_start_ >= 0) {
    const double s = (t_ - gust_start_) / params_.gust_duration;
    if (s >= 1) {
      // The gust is over: the next one starts an exponential gap later.
      next_gust_ = gust_start_ + params_.gust_duration +
                   std::exponential_distribution<double>(1.0 / params_.gust_interval)(gust_rng_);
      gust_start_ = -1;
      gust_ = 0;
      update_gust();  // a gap shorter than one step
      return;
    }
    gust_ = 0.5 * amplitude * (1 - std::cos(2 * kPi * s));
  } else {
    gust_ = 0;
  }
}

const Eigen::Vector3d& WindModel::step(double dt, double altitude, const Eigen::Vector3d& v_n) {
  if (!(dt > 0)) return wind_n_;
  t_ += dt;
  const Eigen::Vector3d mean = mean_n();
  if (params_.turbulence_w20 > 0) {
    const DrydenScales s = dryden_low_altitude(altitude, params_.turbulence_w20);
    sigma_u_ = s.sigma_u;
    sigma_v_ = s.sigma_v;
    sigma_w_ = s.sigma_w;
    // Frozen turbulence carried past the vehicle at its speed through the air.
    const double V = std::max((v_n - mean).norm(), params_.min_airspeed);
    const double a_u = V * dt / s.L_u;
    u_ = std::exp(-a_u) * u_ + std::sqrt(-std::expm1(-2 * a_u)) * normal_(rng_);
    const double n1 = normal_(rng_), n2 = normal_(rng_), n3 = normal_(rng_), n4 = normal_(rng_);
    second_order_step(v_state_, V * dt / s.L_v, n1, n2);
    second_order_step(w_state_, V * dt / s.L_w, n3, n4);
  }
  update_gust();
  const Eigen::Vector3d uvw = turbulence_uvw() + Eigen::Vector3d(gust_, 0, 0);
  const double to = params_.from_direction + kPi;
  const double c = std::cos(to), s = std::sin(to);
  // u along the mean wind, v to its right (horizontal), w down.
  wind_n_ = mean + Eigen::Vector3d(c * uvw.x() - s * uvw.y(), s * uvw.x() + c * uvw.y(), uvw.z());
  return wind_n_;
}

}  // namespace sim
