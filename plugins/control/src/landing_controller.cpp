#include <control/landing_controller.hpp>

#include <landing/angles.hpp>

#include <algorithm>
#include <cmath>

namespace control {

namespace {

using landing::kDeg;
using landing::wrap_angle;

constexpr double kFirstStepS =
    0.02;  ///< the time step assumed on the first step: the paper's 50 Hz [s]
constexpr double kMaxStepS = 0.1;  ///< longer gaps integrate as this, not as a jump [s]
constexpr double kAimAtPadBeyondM =
    0.5;  ///< closer than this the vehicle keeps its heading to aim [m]
constexpr double kNoDistanceM = 1e-6;  ///< an approach this short has no direction [m]

/// Distance and speed along a straight line of length `d` at time `t` of a
/// trapezoidal speed profile (acceleration `a`, top speed `v`), so that the
/// reference neither jumps to speed nor stops dead.
std::pair<double, double> trapezoid(double d, double v, double a, double t) {
  if (d <= 0) return {0, 0};
  const double t_acc = std::min(v / a, std::sqrt(d / a));  // triangular when d < v²/a
  const double v_top = a * t_acc;
  const double t_cruise = (d - a * t_acc * t_acc) / v_top;
  if (t <= 0) return {0, 0};
  if (t < t_acc) return {0.5 * a * t * t, a * t};
  if (t < t_acc + t_cruise) return {0.5 * a * t_acc * t_acc + v_top * (t - t_acc), v_top};
  const double td = t - t_acc - t_cruise;
  if (td < t_acc) return {d - 0.5 * a * (t_acc - td) * (t_acc - td), a * (t_acc - td)};
  return {d, 0};
}

}  // namespace

double touchdown_heading(double wind_from, double wind_kmh, double sun_azimuth, double sun_elevation) {
  const double w = wind_kmh / 10.0;
  // The higher the sun, the closer under the vehicle its shadow falls: from
  // ahead or behind, the fuselage's shadow lies on the pad through the whole
  // descent (docs/landing.md).
  const double e = std::sin(std::max(0.0, sun_elevation));
  const double s = 0.5 + 2 * e * e;
  double best = wind_from, best_cost = INFINITY;
  for (int deg = 0; deg < 360; ++deg) {
    const double psi = deg * kDeg;
    const double c = std::cos(psi - sun_azimuth);
    const double cost = w * (1 - std::cos(psi - wind_from)) + s * c * c;
    if (cost < best_cost - 1e-12) best_cost = cost, best = psi;
  }
  return wrap_angle(best);
}

LandingController::LandingController(const ControllerOptions& options) : options_(options) {
  heading_td_ = control::touchdown_heading(options.wind_from_deg * kDeg, options.wind_kmh,
                                           options.sun_azimuth_deg * kDeg, options.sun_elevation_deg * kDeg);
}

void LandingController::enter(Mode m, double t) {
  mode_ = m;
  mode_t0_ = t;
  timeline_.emplace_back(m, t);
}

Command LandingController::outer_loop(const NavInput& nav, const Eigen::Vector3d& target,
                                      const Eigen::Vector2d& v_ref_ne, double vz_min, double vz_max,
                                      double gain_factor, double dt) {
  const ControllerOptions& o = options_;
  const double c = std::cos(nav.yaw), s = std::sin(nav.yaw);
  auto to_heading = [&](const Eigen::Vector2d& ne) { return Eigen::Vector2d(c * ne.x() + s * ne.y(), -s * ne.x() + c * ne.y()); };
  const Eigen::Vector2d d = to_heading(target.head<2>() - nav.p.head<2>());       // δX, δY
  const Eigen::Vector2d dv = to_heading(v_ref_ne - nav.v.head<2>());              // δV_X, δV_Y
  const double f = gain_factor;
  // The integral terms integrate the velocity error against a reference that
  // includes the position loop's correction (K_p/K_pv) δ, so that they remove a
  // steady position offset (wind) and not only a velocity-tracking error.
  const Eigen::Vector2d dv_integrated(dv.x() + o.k_px / o.k_pvx * d.x(), dv.y() + o.k_py / o.k_pvy * d.y());
  const double lim_x = o.integral_limit / std::abs(o.k_ivx), lim_y = o.integral_limit / std::abs(o.k_ivy);
  integral_.x() = std::clamp(integral_.x() + dv_integrated.x() * dt, -lim_x, lim_x);
  integral_.y() = std::clamp(integral_.y() + dv_integrated.y() * dt, -lim_y, lim_y);
  const double max_tilt = o.max_tilt_deg * kDeg;
  Command cmd;
  cmd.pitch = std::clamp(o.k_px * d.x() + f * o.k_pvx * dv.x() + o.k_ivx * integral_.x(), -max_tilt, max_tilt);
  cmd.roll = std::clamp(o.k_py * d.y() + f * o.k_pvy * dv.y() + o.k_ivy * integral_.y(), -max_tilt, max_tilt);
  // Vertical: V_Ztarget from the height error, then a PI on the vertical speed
  // around the inner loop, with V_Ztarget fed forward (the inner loop tracks V_ZC).
  const double vz_target = std::clamp(o.vz_gain * (target.z() - nav.p.z()), vz_min, vz_max);
  const double dvz = vz_target - nav.v.z();
  integral_.z() = std::clamp(integral_.z() + dvz * dt, -o.integral_limit / o.k_ivz, o.integral_limit / o.k_ivz);
  cmd.vz = vz_target + o.k_pvz * dvz + o.k_ivz * integral_.z();
  const double max_rate = o.max_yaw_rate_deg * kDeg;
  cmd.yaw_rate = std::clamp(o.k_pw * wrap_angle(heading_target_ - nav.yaw), -max_rate, max_rate);
  return cmd;
}

Command LandingController::step(const NavInput& nav) {
  Step st;
  st.nav = &nav;
  st.dt = last_t_ < 0 ? kFirstStepS : std::clamp(nav.t - last_t_, 0.0, kMaxStepS);
  last_t_ = nav.t;
  if (timeline_.empty()) enter(Mode::kReady, nav.t);

  // Beyond the paper: a filter that has given up (black-out past T_lim2) aborts
  // the approach; SHUT_OFF carries on, the vehicle is on the ground by then.
  const bool flying_on_nav = mode_ == Mode::kAim || mode_ == Mode::kApproach || mode_ == Mode::kAlign ||
                             mode_ == Mode::kDescend || mode_ == Mode::kTouchDown;
  if (flying_on_nav && !nav.valid) {
    enter(Mode::kAbort, nav.t);
    valid_since_ = -1;
  }
  st.h = height(nav);
  st.vhor = nav.v.head<2>().norm();

  Command cmd;
  switch (mode_) {
    case Mode::kReady:
      cmd = ready(st);
      break;
    case Mode::kAim:
      cmd = aim(st);
      break;
    case Mode::kApproach:
      cmd = approach(st);
      break;
    case Mode::kAlign:
      cmd = align(st);
      break;
    case Mode::kDescend:
      cmd = descend(st);
      break;
    case Mode::kTouchDown:
      cmd = touch_down(st);
      break;
    case Mode::kShutOff:
      cmd = shut_off(st);
      break;
    case Mode::kAbort:
      cmd = abort_and_climb(st);
      break;
    case Mode::kFailed:
      cmd.hand_over = true;
      break;  // level with no climb would drift with the wind
  }
  cmd.engine_on = engine_on_;
  return cmd;
}

Eigen::Vector3d LandingController::touchdown_point() const {
  return Eigen::Vector3d(options_.touchdown_ne.x(), options_.touchdown_ne.y(),
                         -options_.gear_height);
}

Eigen::Vector3d LandingController::above_touchdown(double height) const {
  const Eigen::Vector3d p_td = touchdown_point();
  return Eigen::Vector3d(p_td.x(), p_td.y(), -(height + options_.gear_height));
}

Command LandingController::ready(const Step& st) {
  const NavInput& nav = *st.nav;
  if (nav.valid) {
    target_ = nav.p;
    const Eigen::Vector2d to_pad = touchdown_point().head<2>() - nav.p.head<2>();
    heading_aim_ = to_pad.norm() > kAimAtPadBeyondM ? std::atan2(to_pad.y(), to_pad.x()) : nav.yaw;
    heading_target_ = heading_aim_;
    enter(Mode::kAim, nav.t);
  } else if (nav.t - mode_t0_ > options_.find_timeout_s) {
    enter(Mode::kFailed, nav.t);
  }
  // Until the pad is found there is no position to steer by: the autopilot holds.
  Command cmd;
  cmd.hand_over = !nav.valid;
  return cmd;
}

Command LandingController::aim(const Step& st) {
  const ControllerOptions& o = options_;
  const NavInput& nav = *st.nav;
  heading_target_ = heading_aim_;
  const Command cmd =
      outer_loop(nav, target_, Eigen::Vector2d::Zero(), -o.approach_vz, o.approach_vz, 1.0, st.dt);
  if (std::abs(wrap_angle(nav.yaw - heading_aim_)) < o.aim_yaw_tol_deg * kDeg) {
    approach_start_ne_ = target_.head<2>();
    approach_distance_ = (above_touchdown(o.h_d1).head<2>() - approach_start_ne_).norm();
    enter(Mode::kApproach, nav.t);
  }
  return cmd;
}

Command LandingController::approach(const Step& st) {
  // The reference moves in a straight line to P_D1 at V_HOR; the height goes
  // to h_D1 at the approach rate.
  const ControllerOptions& o = options_;
  const NavInput& nav = *st.nav;
  const Eigen::Vector2d end = above_touchdown(o.h_d1).head<2>();
  const Eigen::Vector2d dir = approach_distance_ > kNoDistanceM
                                  ? Eigen::Vector2d((end - approach_start_ne_) / approach_distance_)
                                  : Eigen::Vector2d::Zero();
  const auto [travelled, speed] =
      trapezoid(approach_distance_, o.approach_speed, o.approach_accel, nav.t - mode_t0_);
  const bool moving = travelled < approach_distance_;
  target_ =
      Eigen::Vector3d(approach_start_ne_.x() + dir.x() * travelled,
                      approach_start_ne_.y() + dir.y() * travelled, above_touchdown(o.h_d1).z());
  heading_target_ = heading_aim_;
  const Command cmd = outer_loop(nav, target_, Eigen::Vector2d(dir * speed), -o.approach_vz,
                                 o.approach_vz, 1.0, st.dt);
  if (!moving && (nav.p.head<2>() - end).norm() < o.approach_pos_tol &&
      std::abs(st.h - o.h_d1) < o.approach_h_tol && std::abs(nav.v.z()) < o.approach_vz_tol &&
      st.vhor < o.approach_vhor_tol &&
      std::abs(wrap_angle(nav.yaw - heading_aim_)) < o.approach_yaw_tol_deg * kDeg) {
    target_ = above_touchdown(o.h_d1);
    enter(Mode::kAlign, nav.t);
  }
  return cmd;
}

Command LandingController::align(const Step& st) {
  const ControllerOptions& o = options_;
  const NavInput& nav = *st.nav;
  heading_target_ = heading_td_;
  target_ = above_touchdown(o.h_d1);
  const Command cmd =
      outer_loop(nav, target_, Eigen::Vector2d::Zero(), -o.approach_vz, o.approach_vz, 1.0, st.dt);
  if (std::abs(wrap_angle(nav.yaw - heading_td_)) < o.align_yaw_tol_deg * kDeg)
    enter(Mode::kDescend, nav.t);
  return cmd;
}

Command LandingController::descend(const Step& st) {
  const ControllerOptions& o = options_;
  const NavInput& nav = *st.nav;
  heading_target_ = heading_td_;
  target_ = above_touchdown(o.h_d2);
  const Command cmd = outer_loop(nav, target_, Eigen::Vector2d::Zero(), -o.descend_vz, o.descend_vz,
                                 o.descent_gain_factor, st.dt);
  if ((nav.p.head<2>() - target_.head<2>()).norm() < o.descend_pos_tol &&
      std::abs(st.h - o.h_d2) < o.descend_h_tol && st.vhor < o.descend_vhor_tol &&
      std::abs(nav.v.z()) < o.descend_vz_tol && nav.blackout < o.vision_valid_blackout_s) {
    paused_s_ = 0;
    enter(Mode::kTouchDown, nav.t);
  }
  return cmd;
}

Command LandingController::touch_down(const Step& st) {
  const ControllerOptions& o = options_;
  const NavInput& nav = *st.nav;
  const Eigen::Vector3d p_td = touchdown_point();
  heading_target_ = heading_td_;
  target_ = p_td;
  Command cmd =
      outer_loop(nav, target_, Eigen::Vector2d::Zero(), 0, 0, o.touchdown_gain_factor, st.dt);
  // Beyond the paper: a gust that pushes the vehicle off the point or sets
  // it moving pauses the sink (above the last `touchdown_pause_floor`),
  // for `touchdown_pause_max_s` at most in all, so that the skids meet the
  // ground in a calm moment.
  const double off = (nav.p.head<2>() - p_td.head<2>()).norm();
  const bool unsettled = st.vhor > o.touchdown_pause_vhor || off > o.touchdown_pause_offset;
  const bool pause =
      unsettled && st.h > o.touchdown_pause_floor && paused_s_ < o.touchdown_pause_max_s;
  if (pause) paused_s_ += st.dt;
  cmd.vz = pause ? 0.0 : o.touchdown_vz;
  if (st.h < o.shutoff_height) {
    shutoff_t0_ = nav.t;
    enter(Mode::kShutOff, nav.t);
  }
  return cmd;
}

Command LandingController::shut_off(const Step& st) {
  // Throttle back down a ramp; engine off once the vehicle has been still
  // on the ground for a moment (or the ramp is done). Until it is still,
  // the horizontal loop keeps holding P_TD: levelling in the air lets the
  // wind that the vehicle was leaning into push it off at touch-down.
  const ControllerOptions& o = options_;
  const NavInput& nav = *st.nav;
  const bool still = std::abs(nav.v.z()) < o.still_vz && st.h < o.still_height;
  Command cmd;
  if (!still) {
    heading_target_ = heading_td_;
    cmd = outer_loop(nav, touchdown_point(), Eigen::Vector2d::Zero(), 0, 0, o.touchdown_gain_factor,
                     st.dt);
  }
  cmd.vz = o.touchdown_vz;
  cmd.throttle = std::max(0.0, 1.0 - (nav.t - shutoff_t0_) / o.throttle_ramp_s);
  if (!still)
    still_since_ = -1;
  else if (still_since_ < 0)
    still_since_ = nav.t;
  if (cmd.throttle <= 0 || (still_since_ >= 0 && nav.t - still_since_ >= o.touchdown_detect_s))
    engine_on_ = false;
  if (!engine_on_) cmd.throttle = 0;
  return cmd;
}

Command LandingController::abort_and_climb(const Step& st) {
  // Level off and climb to a safe height; hold position if the filter knows it.
  const ControllerOptions& o = options_;
  const NavInput& nav = *st.nav;
  heading_target_ = nav.yaw;
  Command cmd;
  if (nav.valid) {
    cmd = outer_loop(nav, Eigen::Vector3d(nav.p.x(), nav.p.y(), -(o.abort_height + o.gear_height)),
                     Eigen::Vector2d::Zero(), -o.abort_climb, o.abort_climb, 1.0, st.dt);
    if (valid_since_ < 0) valid_since_ = nav.t;
    if (nav.t - valid_since_ >= o.retry_settle_s && retries_ < o.max_retries) {
      ++retries_;
      target_ = nav.p;
      enter(Mode::kAim, nav.t);
    }
  } else {
    // Climb clear of the ground, then, with no position to hold, hand over.
    valid_since_ = -1;
    cmd.vz = nav.t - mode_t0_ < o.abort_climb_s ? -o.abort_climb : 0.0;
    cmd.hand_over = nav.t - mode_t0_ >= o.abort_climb_s;
  }
  return cmd;
}

}  // namespace control
