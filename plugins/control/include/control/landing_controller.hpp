#pragma once
/// The landing controller of the paper's section 4: the mode sequence of figure 5
/// and the outer loop of equation 6, which commands the helicopter's inner loop
/// (pitch angle, roll angle, yaw rate, vertical speed):
///
///   θ_C  = K_px δX + K_pvx δV_X + K_ivx ΣδV_X
///   Δφ_C = K_py δY + K_pvy δV_Y + K_ivy ΣδV_Y
///   V_ZC = K_ivz ΣδV_Z + K_pvz (V_Ztarget − V_Z)
///   V_Ztarget = limit(0.75 δZ, V_Zmin, V_Zmax)
///   ω_C  = limit(K_pw δψ, −26 °/s, 26 °/s)
///
/// δ are control errors (target − estimate) in the heading frame (X forward, Y
/// right), Σ integral terms. Signs: a nose-down pitch (θ < 0) accelerates forward,
/// so K_px and K_pvx are negative; a right roll accelerates right, so K_py, K_pvy
/// are positive. Z and V_Z are NED (down positive). As the paper's footnote says,
/// during DESCEND and TOUCH_DOWN the velocity gains are raised by one fifth.
///
/// Two deliberate departures from equation 6, both for wind: (1) the horizontal
/// integral terms integrate δV + (K_p/K_pv) δ — the velocity error against a
/// reference that includes the position loop's correction — because the integral
/// of δV alone cannot remove the steady position offset that a constant wind
/// causes; (2) they act in every flying mode, not only from DESCEND, because in
/// 30 km/h of wind a proportional position loop leaves metres of offset in
/// APPROACH, more than figure 5's tolerances. The vertical loop feeds V_Ztarget
/// forward to the inner loop (which tracks a commanded vertical speed), with
/// equation 6's PI on the vertical speed error on top.
///
/// Modes (figure 5; every transition is one-directional): READY (wait for the
/// navigation filter) → AIM (turn towards the pad) → APPROACH (fly linearly to 5 m
/// above the touch-down point at < 0.5 m/s, descending at 0.5 m/s) → ALIGN (turn to
/// the touch-down heading: head wind, sun from the side) → DESCEND (to 1 m at
/// 0.2 m/s) → TOUCH_DOWN (0.2 m/s down until 0.1 m) → SHUT_OFF (throttle ramp,
/// engine off once touch-down is detected). What the paper leaves open: ABORT —
/// when the filter's black-out grows past its limit (it has re-initialised) the
/// vehicle levels and climbs to a safe height, and once the filter is valid again
/// for a while it restarts from AIM (at most `max_retries` times); a pad never
/// found within `find_timeout_s` ends the attempt without landing.

#include <landing/mode.hpp>

#include <Eigen/Core>

#include <string>
#include <utility>
#include <vector>

namespace control {

using landing::Mode;

struct ControllerOptions {
  // Where and how to land.
  Eigen::Vector2d touchdown_ne{0, 0};  ///< P_TD, north/east of the pad centre [m]
  double h_d1 = 5.0;                   ///< approach height h_D1 [m]
  double h_d2 = 1.0;                   ///< descend height h_D2 [m]
  double approach_speed = 0.45;        ///< reference speed in APPROACH, below the paper's V_HOR < 0.5 m/s [m/s]
  double approach_accel = 0.15;        ///< reference acceleration in APPROACH [m/s²]
  double approach_vz = 0.5;            ///< climb/sink rate in APPROACH [m/s]
  double descend_vz = 0.2;             ///< sink rate in DESCEND [m/s]
  double touchdown_vz = 0.2;           ///< sink rate in TOUCH_DOWN [m/s]
  double shutoff_height = 0.1;         ///< TOUCH_DOWN → SHUT_OFF below this height [m]
  double throttle_ramp_s = 1.5;        ///< throttle from 1 to 0 [s]
  double gear_height = 0.7;            ///< body origin above the bottom of the skids [m]: h = −z − gear_height
  // Transition conditions (figure 5).
  double aim_yaw_tol_deg = 5;
  double approach_pos_tol = 2.0, approach_h_tol = 0.4, approach_vz_tol = 0.1, approach_vhor_tol = 0.3,
         approach_yaw_tol_deg = 3;
  double align_yaw_tol_deg = 3;
  double descend_pos_tol = 0.25, descend_h_tol = 0.1, descend_vhor_tol = 0.3, descend_vz_tol = 0.1;
  double vision_valid_blackout_s = 0.5;  ///< "vision data VALID": a fix within this time
  // Gains of equation 6 (angles in rad, lengths in m).
  double k_px = -0.04, k_pvx = -0.12, k_ivx = -0.04;
  double k_py = 0.04, k_pvy = 0.12, k_ivy = 0.04;
  double k_pvz = 1.0, k_ivz = 0.3;
  double k_pw = 1.0;                ///< [1/s]
  double vz_gain = 0.75;            ///< δZ → V_Ztarget [1/s]
  double max_tilt_deg = 20;         ///< limit of θ_C and φ_C
  double max_yaw_rate_deg = 26;
  double descent_gain_factor = 1.2;  ///< the footnote's "one fifth"
  /// The velocity gains in TOUCH_DOWN and SHUT_OFF, close to the ground where a
  /// gust's push shows in the touch-down speed (beyond the paper's fifth).
  double touchdown_gain_factor = 3.0;
  double integral_limit = 0.3;      ///< |K_i Σ| at most this [rad] or [m/s]
  // Touch-down heading.
  double wind_from_deg = 0, wind_kmh = 0;            ///< as the ground station reports it
  double sun_azimuth_deg = 180, sun_elevation_deg = 40;
  // Beyond the paper.
  double abort_height = 6.0;        ///< climb to this height on ABORT [m]
  double abort_climb = 0.5;         ///< [m/s]
  double abort_climb_s = 4.0;       ///< with no estimate at all, climb this long, then hover [s]
  double retry_settle_s = 2.0;      ///< filter valid this long before a retry
  int max_retries = 2;
  double find_timeout_s = 60;       ///< READY this long without a valid filter: FAILED
  double touchdown_detect_s = 0.3;  ///< still on the ground this long: engine off
  double still_vz = 0.05;           ///< "still" in SHUT_OFF: sinking slower than this [m/s] …
  double still_height = 0.15;       ///< … with the skids lower than this [m]
  /// TOUCH_DOWN pauses its sink while the horizontal speed exceeds this [m/s] …
  double touchdown_pause_vhor = 0.08;
  double touchdown_pause_offset = 0.10;  ///< … or the offset from P_TD this [m] …
  double touchdown_pause_floor = 0.12;   ///< … above this skid height [m] …
  double touchdown_pause_max_s = 8;      ///< … for this long at most in all [s]
};

/// What the controller knows each step (from the navigation filter).
struct NavInput {
  double t = 0;          ///< [s]
  bool valid = false;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  ///< NED [m]
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  ///< NED [m/s]
  double yaw = 0;        ///< heading [rad]
  double blackout = 0;   ///< time since the last vision fix [s]
};

struct Command {
  double pitch = 0, roll = 0, yaw_rate = 0;  ///< [rad], [rad/s]
  double vz = 0;                             ///< NED [m/s]
  double throttle = 1;
  bool engine_on = true;
  /// Beyond the paper: the controller cannot steer (no position to hold, or it
  /// has given up): send nothing, and the autopilot's failsafe holds with its
  /// own navigation.
  bool hand_over = false;
};

/// The heading to land on: nose into the wind (never tail wind) and the sun from
/// the side, weighed by wind speed and sun elevation. Minimises
///   J(ψ) = (w/10 km/h) (1 − cos(ψ − ψ_wind)) + s cos²(ψ − ψ_sun),  s = 0.5 + 2 sin²(elevation):
/// a high sun from ahead or behind puts the fuselage's shadow on the pad.
/// Angles from north, clockwise [rad].
double touchdown_heading(double wind_from, double wind_kmh, double sun_azimuth, double sun_elevation);

class LandingController {
 public:
  explicit LandingController(const ControllerOptions& options);

  /// One control step at time nav.t (the paper: 50 Hz).
  Command step(const NavInput& nav);

  Mode mode() const { return mode_; }
  /// Mode changes: (mode, time entered).
  const std::vector<std::pair<Mode, double>>& timeline() const { return timeline_; }
  Eigen::Vector3d target() const { return target_; }  ///< the point being flown to, NED
  double target_heading() const { return heading_target_; }
  double touchdown_heading() const { return heading_td_; }
  int retries() const { return retries_; }
  /// Height of the skids above the pad plane for an estimate [m].
  double height(const NavInput& nav) const { return -nav.p.z() - options_.gear_height; }

 private:
  /// What every mode's step uses.
  struct Step {
    const NavInput* nav = nullptr;
    double dt = 0;    ///< since the last step [s]
    double h = 0;     ///< height of the skids [m]
    double vhor = 0;  ///< horizontal speed [m/s]
  };
  // One step in each mode (figure 5): the command, and the transition out.
  Command ready(const Step& st);
  Command aim(const Step& st);
  Command approach(const Step& st);
  Command align(const Step& st);
  Command descend(const Step& st);
  Command touch_down(const Step& st);
  Command shut_off(const Step& st);
  Command abort_and_climb(const Step& st);
  /// P_TD: the touch-down point (NED, the body origin when the skids rest on the pad).
  Eigen::Vector3d touchdown_point() const;
  /// Above P_TD with the skids `height` up.
  Eigen::Vector3d above_touchdown(double height) const;

  void enter(Mode m, double t);
  Command outer_loop(const NavInput& nav, const Eigen::Vector3d& target, const Eigen::Vector2d& v_ref_ne,
                     double vz_min, double vz_max, double gain_factor, double dt);

  ControllerOptions options_;
  Mode mode_ = Mode::kReady;
  std::vector<std::pair<Mode, double>> timeline_;
  double mode_t0_ = 0, last_t_ = -1;
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  Eigen::Vector2d approach_start_ne_ = Eigen::Vector2d::Zero();
  double approach_distance_ = 0;
  double heading_target_ = 0, heading_aim_ = 0, heading_td_ = 0;
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();  // ΣδV_X, ΣδV_Y, ΣδV_Z
  double shutoff_t0_ = 0, still_since_ = -1;
  double paused_s_ = 0;  // TOUCH_DOWN's sink paused so far [s]
  double valid_since_ = -1;
  int retries_ = 0;
  bool engine_on_ = true;
};

}  // namespace control
