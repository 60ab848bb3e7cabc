// The landing controller and the landing report as stages.

#include <control/landing_controller.hpp>

#include <landing/angles.hpp>
#include <landing/frames.hpp>
#include <landing/messages.hpp>

#include <alight/alight.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <optional>

namespace control {

using landing::kDeg;

/// The mode sequence of figure 5 with the outer loop of equation 6.
/// Inputs: nav (NavState). Outputs: command (ControlCommand), status (LandingStatus).
/// Graph:  <stage name="control" type="control.landing" rate_hz="50"/>
class LandingStage final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    nav_in_ = spec.input<landing::NavState>("nav").doc("the navigation filter's estimate");
    command_out_ = spec.output<landing::ControlCommand>("command").doc("inner-loop commands");
    status_out_ = spec.output<landing::LandingStatus>("status").doc("mode and target");
    ControllerOptions& o = options_;  // the library's defaults are the stage's
    spec.param("touchdown_ne_m", &touchdown_ne_)
        .size(2)
        .unit("m")
        .doc("P_TD north, east of the pad centre");
    spec.param("h_d1_m", &o.h_d1).range(1, 50).unit("m").doc("approach height h_D1");
    spec.param("h_d2_m", &o.h_d2).range(0.2, 10).unit("m").doc("descend height h_D2");
    spec.param("gear_height_m", &o.gear_height)
        .range(0, 5)
        .unit("m")
        .doc("body origin above the bottom of the skids");
    spec.param("wind_from_deg", &o.wind_from_deg)
        .range(-360, 360)
        .unit("deg")
        .doc("reported wind direction (from)");
    spec.param("wind_kmh", &o.wind_kmh).range(0, 200).unit("km/h").doc("reported wind speed");
    spec.param("sun_azimuth_deg", &o.sun_azimuth_deg)
        .range(-360, 360)
        .unit("deg")
        .doc("sun azimuth");
    spec.param("sun_elevation_deg", &o.sun_elevation_deg)
        .range(-90, 90)
        .unit("deg")
        .doc("sun elevation");
    spec.param("find_timeout_s", &o.find_timeout_s)
        .at_least(0)
        .unit("s")
        .doc("give up if the pad is not found");
    spec.param("max_retries", &o.max_retries).range(0, 100).doc("approaches after an abort");
    spec.param("approach_speed_mps", &o.approach_speed)
        .range(0.05, 5)
        .unit("m/s")
        .doc("V_HOR in APPROACH");
    spec.param("touchdown_vz_mps", &o.touchdown_vz)
        .range(0.05, 2)
        .unit("m/s")
        .doc("sink rate in DESCEND and TOUCH_DOWN");
    spec.param("shutoff_height_m", &o.shutoff_height)
        .range(0, 2)
        .unit("m")
        .doc("TOUCH_DOWN → SHUT_OFF below this skid height");
    spec.param("touchdown_pause_max_s", &o.touchdown_pause_max_s)
        .range(0, 120)
        .unit("s")
        .doc("TOUCH_DOWN may pause its sink in gusts this long in all (0: never)");
    spec.param("touchdown_gain_factor", &o.touchdown_gain_factor)
        .range(0.5, 10)
        .doc("velocity gains × this in TOUCH_DOWN and SHUT_OFF");
    spec.param("throttle_ramp_s", &o.throttle_ramp_s)
        .range(0.05, 30)
        .unit("s")
        .doc("throttle from 1 to 0 in SHUT_OFF");
    spec.param("nav_timeout_s", &nav_timeout_s_)
        .range(0, 60)
        .unit("s")
        .doc(
            "with no estimate newer than this, command nothing (the autopilot's failsafe then "
            "holds) rather than steer "
            "by an old one (0: never)");
  }

  alight::Status validate() const override {
    if (options_.h_d2 >= options_.h_d1) return alight::Status::error("h_d2_m must be below h_d1_m");
    return alight::Status::ok();
  }

  alight::Status start(alight::Context& ctx) override {
    ControllerOptions o = options_;
    o.touchdown_ne = {touchdown_ne_[0], touchdown_ne_[1]};
    o.descend_vz = o.touchdown_vz;
    controller_.emplace(o);
    name_ = ctx.stage_name();
    return alight::Status::ok();
  }

  alight::Status process(alight::Context& ctx) override {
    NavInput in;
    in.t = ctx.release_time().seconds();
    const landing::NavState* n = nav_in_.latest();
    if (n) seen_nav_ = true;
    if (seen_nav_ && nav_timeout_s_ > 0 &&
        (!n || in.t - n->header.stamp.seconds() > nav_timeout_s_)) {
      // The estimate has stopped: steering by it would fly blind. Say so once a silence.
      if (!nav_silent_) ctx.warn("navigation silent: no commands until it speaks again");
      nav_silent_ = true;
      ++silent_runs_;
      return alight::Status::ok();
    }
    nav_silent_ = false;
    if (n) {
      in.valid = n->valid;
      in.p = n->p_n;
      in.v = n->v_n;
      in.yaw = landing::euler_from_q(n->q_n_b).yaw;
      in.blackout = n->blackout_s;
    }
    const Mode before = controller_->mode();
    const Command c = controller_->step(in);
    if (controller_->mode() != before) {
      char line[96];
      std::snprintf(line, sizeof line, "mode %s", landing::to_string(controller_->mode()));
      ctx.info(line);
    }
    if (c.hand_over) ++handed_over_runs_;
    landing::ControlCommand cmd;
    cmd.pitch_rad = c.pitch;
    cmd.roll_rad = c.roll;
    cmd.yaw_rate_rad_s = c.yaw_rate;
    cmd.vz_mps = c.vz;
    cmd.throttle = c.throttle;
    cmd.engine_on = c.engine_on;
    if (!c.hand_over) command_out_.send(std::move(cmd));
    landing::LandingStatus st;
    st.mode = controller_->mode();
    st.target_n = controller_->target();
    st.target_heading_rad = controller_->target_heading();
    st.touched_down = !c.engine_on;
    status_out_.send(std::move(st));
    return alight::Status::ok();
  }

  void report(alight::Report& r) const override {
    if (!controller_) return;
    nlohmann::json modes = nlohmann::json::array();
    for (auto [m, t] : controller_->timeline())
      modes.push_back({{"mode", landing::to_string(m)}, {"t_s", t}});
    r.add_json(name_, nlohmann::json{{"modes", modes},
                                     {"retries", controller_->retries()},
                                     {"nav_silent_runs", silent_runs_},
                                     {"handed_over_runs", handed_over_runs_},
                                     {"touchdown_heading_deg", controller_->touchdown_heading() / kDeg}}
                          .dump());
  }

 private:
  alight::Input<landing::NavState> nav_in_;
  alight::Output<landing::ControlCommand> command_out_;
  alight::Output<landing::LandingStatus> status_out_;
  ControllerOptions options_;
  std::vector<double> touchdown_ne_{0, 0};
  double nav_timeout_s_ = 0.2;
  std::optional<LandingController> controller_;
  std::string name_;
  bool seen_nav_ = false, nav_silent_ = false;
  uint64_t silent_runs_ = 0, handed_over_runs_ = 0;
};

/// Judges a simulated landing against the truth, in the form of the paper's
/// figure 10, and ends the run once the vehicle rests with its engine off.
/// Inputs: truth (VehicleTruth, connect with a queue: every world step counts),
/// status (LandingStatus). The report gains "landing": {...}.
/// Graph:  <stage name="judge" type="control.landing_report" trigger="truth"/>
class LandingReportStage final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    truth_in_ = spec.input<landing::VehicleTruth>("truth").doc("ground truth, every step");
    status_in_ = spec.input<landing::LandingStatus>("status").doc("the controller's mode");
    spec.param("touchdown_ne_m", &touchdown_).size(2).unit("m").doc("target touch-down point");
    spec.param("settle_s", &settle_)
        .at_least(0)
        .unit("s")
        .doc("at rest this long after shut-off ends the run");
    spec.param("success_radius_m", &max_error_)
        .at_least(0)
        .unit("m")
        .doc("success: touch-down within this of the target");
    spec.param("finish_run", &finish_).doc("end the run when the landing is over");
  }

  alight::Status process(alight::Context& ctx) override {
    if (const landing::LandingStatus* s = status_in_.latest()) {
      if (modes_.empty() || modes_.back().first != s->mode) modes_.emplace_back(s->mode, s->header.stamp.seconds());
      target_heading_ = s->target_heading_rad;
      shut_off_ = s->touched_down;
    }
    while (alight::Ref<landing::VehicleTruth> t = truth_in_.pop()) {
      wind_sum_ += t->wind_n.head<2>().norm();
      ++wind_n_;
      if (!t->on_ground) airborne_ = true;
      if (airborne_ && t->on_ground && !touchdown_truth_) touchdown_truth_ = *t;
      if (touchdown_truth_) max_contact_n_ = std::max(max_contact_n_, t->contact_force_n);
      const bool at_rest = t->on_ground && t->v_n.norm() < 0.02 && !t->engine_on;
      if (!at_rest) rest_since_ = -1;
      else if (rest_since_ < 0) rest_since_ = t->header.stamp.seconds();
      last_ = *t;
    }
    if (finish_ && touchdown_truth_ && shut_off_ && rest_since_ >= 0 &&
        ctx.release_time().seconds() - rest_since_ >= settle_)
      return alight::Status::finished("landed");
    return alight::Status::ok();
  }

  void report(alight::Report& r) const override {
    nlohmann::json modes = nlohmann::json::array();
    for (auto [m, t] : modes_) modes.push_back({{"mode", landing::to_string(m)}, {"t_s", t}});
    nlohmann::json j;
    j["modes"] = modes;
    j["wind_kmh"] = wind_n_ ? wind_sum_ / wind_n_ * 3.6 : 0.0;
    const Eigen::Vector2d target(touchdown_[0], touchdown_[1]);
    j["target_ne_m"] = {target.x(), target.y()};
    std::string text = "landing: no touch-down";
    bool success = false;
    if (touchdown_truth_) {
      const landing::VehicleTruth& t = *touchdown_truth_;
      const double error = (t.p_n.head<2>() - target).norm();
      const double heading = landing::euler_from_q(t.q_n_b).yaw;
      double heading_error = landing::wrap_angle(heading - target_heading_) / kDeg;
      const double vhor = t.v_n.head<2>().norm();
      success = shut_off_ && error <= max_error_ && std::abs(t.v_n.z()) < 1.0;
      j["touchdown_t_s"] = t.header.stamp.seconds();
      j["touchdown_ne_m"] = {t.p_n.x(), t.p_n.y()};
      j["touchdown_error_m"] = error;
      j["vz_mps"] = t.v_n.z();
      j["v_north_mps"] = t.v_n.x();
      j["v_east_mps"] = t.v_n.y();
      j["vhor_mps"] = vhor;
      j["heading_deg"] = heading / kDeg;
      j["target_heading_deg"] = target_heading_ / kDeg;
      j["heading_error_deg"] = heading_error;
      j["max_contact_force_n"] = max_contact_n_;
      j["engine_off"] = shut_off_;
      char buf[768];
      std::snprintf(buf, sizeof buf,
                    "landing (as the paper's figure 10):\n"
                    "  wind [km/h]  V_Z [cm/s]  V_N [cm/s]  V_E [cm/s]  V_HOR [cm/s]  P_TD measured [cm]  P_TD target [cm]  error [cm]  psi_TD [deg]  psi_target [deg]\n"
                    "  %11.1f  %10.1f  %10.1f  %10.1f  %12.1f  (%7.1f,%7.1f)   (%6.1f,%6.1f)   %10.1f  %12.1f  %16.1f\n"
                    "  %s",
                    j["wind_kmh"].get<double>(), -t.v_n.z() * 100, t.v_n.x() * 100, t.v_n.y() * 100, vhor * 100,
                    t.p_n.x() * 100, t.p_n.y() * 100, target.x() * 100, target.y() * 100, error * 100, heading / kDeg,
                    target_heading_ / kDeg, success ? "success" : "FAILED");
      text = buf;
    }
    j["success"] = success;
    std::string timeline = "\n  modes:";
    for (auto [m, t] : modes_) {
      char item[48];
      std::snprintf(item, sizeof item, " %s@%.1fs", landing::to_string(m), t);
      timeline += item;
    }
    r.add_json("landing", j.dump());
    r.add_text(text + timeline);
  }

 private:
  alight::Input<landing::VehicleTruth> truth_in_;
  alight::Input<landing::LandingStatus> status_in_;
  std::vector<double> touchdown_{0, 0};
  double settle_ = 1.0;
  double max_error_ = 0.5;
  bool finish_ = true;
  std::vector<std::pair<Mode, double>> modes_;
  std::optional<landing::VehicleTruth> touchdown_truth_, last_;
  bool airborne_ = false, shut_off_ = false;
  double target_heading_ = 0, rest_since_ = -1, wind_sum_ = 0, max_contact_n_ = 0;
  uint64_t wind_n_ = 0;
};

/// Writes the flight's time histories to CSV: truth, estimate, mode, commands,
/// vision — what the paper's figures 8 and 9 plot.
/// Inputs: truth, nav, status, command, vision (optional, connect with a queue).
/// Graph:  <stage name="recorder" type="control.flight_recorder" rate_hz="20"/>
class FlightRecorderStage final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    truth_in_ = spec.input<landing::VehicleTruth>("truth").optional();
    nav_in_ = spec.input<landing::NavState>("nav").optional();
    status_in_ = spec.input<landing::LandingStatus>("status").optional();
    command_in_ = spec.input<landing::ControlCommand>("command").optional();
    vision_in_ = spec.input<landing::VisionPose>("vision").optional();
    spec.param("file", &file_).doc("CSV file to write (empty: record nothing)");
  }
  alight::Status start(alight::Context& ctx) override {
    if (file_.empty()) return alight::Status::ok();
    const std::string path = ctx.resolve_path(file_);
    out_ = std::fopen(path.c_str(), "w");
    if (!out_) return alight::Status::error("cannot write '" + path + "'");
    std::fprintf(out_,
                 "t_s,true_n,true_e,true_d,true_vn,true_ve,true_vd,true_roll_deg,true_pitch_deg,true_yaw_deg,on_ground,"
                 "nav_valid,nav_n,nav_e,nav_d,nav_vn,nav_ve,nav_vd,nav_yaw_deg,nav_sigma_d,blackout_s,mode,"
                 "cmd_pitch_deg,cmd_roll_deg,cmd_yaw_rate_dps,cmd_vz,cmd_throttle,vision,vision_n,vision_e,vision_d\n");
    return alight::Status::ok();
  }
  alight::Status process(alight::Context& ctx) override {
    bool vision = false;
    Eigen::Vector3d vp = Eigen::Vector3d::Constant(NAN);
    while (alight::Ref<landing::VisionPose> v = vision_in_.pop())  // also when not recording: no queue fills
      if (v->valid) vision = true, vp = v->p_n;
    if (!out_) return alight::Status::ok();
    const landing::VehicleTruth* t = truth_in_.latest();
    const landing::NavState* n = nav_in_.latest();
    const landing::LandingStatus* s = status_in_.latest();
    const landing::ControlCommand* c = command_in_.latest();
    const landing::VehicleTruth tt = t ? *t : landing::VehicleTruth{};
    const landing::NavState nn = n ? *n : landing::NavState{};
    const landing::ControlCommand cc = c ? *c : landing::ControlCommand{};
    const landing::Euler te = landing::euler_from_q(tt.q_n_b), ne = landing::euler_from_q(nn.q_n_b);
    std::fprintf(out_,
                 "%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%d,%d,%.4f,%.4f,%.4f,%.4f,%.4f,"
                 "%.4f,%.3f,%.4f,%.3f,%s,"
                 "%.3f,%.3f,%.3f,%.4f,%.3f,%d,%.4f,%.4f,%.4f\n",
                 ctx.release_time().seconds(), tt.p_n.x(), tt.p_n.y(), tt.p_n.z(), tt.v_n.x(),
                 tt.v_n.y(), tt.v_n.z(), te.roll / kDeg, te.pitch / kDeg, te.yaw / kDeg,
                 tt.on_ground ? 1 : 0, nn.valid ? 1 : 0, nn.p_n.x(), nn.p_n.y(), nn.p_n.z(),
                 nn.v_n.x(), nn.v_n.y(), nn.v_n.z(), ne.yaw / kDeg, std::sqrt(nn.cov_p(2, 2)),
                 nn.blackout_s, s ? landing::to_string(s->mode) : "", cc.pitch_rad / kDeg,
                 cc.roll_rad / kDeg, cc.yaw_rate_rad_s / kDeg, cc.vz_mps, cc.throttle,
                 vision ? 1 : 0, vp.x(), vp.y(), vp.z());
    if (++lines_ % 20 == 0) std::fflush(out_);
    return alight::Status::ok();
  }
  void stop(alight::Context&) override {
    if (out_) std::fclose(out_);
    out_ = nullptr;
  }
  ~FlightRecorderStage() override {
    if (out_) std::fclose(out_);
  }

 private:
  alight::Input<landing::VehicleTruth> truth_in_;
  alight::Input<landing::NavState> nav_in_;
  alight::Input<landing::LandingStatus> status_in_;
  alight::Input<landing::ControlCommand> command_in_;
  alight::Input<landing::VisionPose> vision_in_;
  std::string file_;
  FILE* out_ = nullptr;
  uint64_t lines_ = 0;
};

/// Passes vision poses on, except during a chosen black-out: from
/// `blackout_from_s` of clock time, or `after_s` after the controller enters
/// `mode` — for the paper's figure 8 and for tests.
/// Inputs: in (VisionPose, triggers), status (LandingStatus, optional). Outputs: out (VisionPose).
/// Graph:  <stage name="gate" type="control.vision_gate" trigger="in"/>
class VisionGateStage final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    in_ = spec.input<landing::VisionPose>("in");
    status_in_ = spec.input<landing::LandingStatus>("status").optional().doc("for a black-out tied to a mode");
    out_ = spec.output<landing::VisionPose>("out");
    spec.param("blackout_from_s", &from_)
        .unit("s")
        .doc("start of the black-out in clock time (negative: none)");
    spec.param("mode", &mode_)
        .one_of({"", "AIM", "APPROACH", "ALIGN", "DESCEND", "TOUCH_DOWN"})
        .doc("or: start the black-out after entering this mode");
    spec.param("after_s", &after_).at_least(0).unit("s").doc("... this long after entering it");
    spec.param("blackout_s", &for_).at_least(0).unit("s").doc("length of the black-out");
  }
  alight::Status process(alight::Context&) override {
    if (const landing::LandingStatus* st = status_in_.latest(); st && !mode_.empty() && start_ < 0)
      if (mode_ == landing::to_string(st->mode)) start_ = st->header.stamp.seconds() + after_;
    const double from = mode_.empty() ? from_ : start_;
    while (alight::Ref<landing::VisionPose> v = in_.pop()) {
      const double t = v->header.stamp.seconds();
      if (from >= 0 && t >= from && t < from + for_) {
        ++dropped_;
        continue;
      }
      out_.send(*v);
    }
    return alight::Status::ok();
  }

 private:
  alight::Input<landing::VisionPose> in_;
  alight::Input<landing::LandingStatus> status_in_;
  alight::Output<landing::VisionPose> out_;
  double from_ = -1.0;
  double after_ = 0.0;
  double for_ = 0.0;
  std::string mode_;
  double start_ = -1;
  uint64_t dropped_ = 0;
};

}  // namespace control

ALIGHT_PLUGIN("control", "1.0",
              ALIGHT_STAGE(control::LandingStage, "control.landing",
                           "Landing mode sequence (figure 5) and outer loop (equation 6)"),
              ALIGHT_STAGE(control::LandingReportStage, "control.landing_report",
                           "Judges a simulated landing against the truth (figure 10)"),
              ALIGHT_STAGE(control::FlightRecorderStage, "control.flight_recorder",
                           "Writes truth, estimate, mode and commands to CSV (figures 8, 9)"),
              ALIGHT_STAGE(control::VisionGateStage, "control.vision_gate", "Drops vision poses during a chosen black-out"))
