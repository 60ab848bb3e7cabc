#pragma once
// sim.world: the simulated helicopter and its wind.

#include <landing/messages.hpp>
#include <sim/hover_controller.hpp>
#include <sim/vehicle_model.hpp>
#include <sim/wind_model.hpp>

#include <alight/alight.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace sim {

/// The helicopter (VehicleModel) flying in the wind (WindModel), stepped once a
/// run by the time since the previous run.
/// Inputs:  command (landing::ControlCommand, optional; until one arrives the
///          vehicle holds hover trim, or ground idle when it starts on the ground;
///          command_timeout_s without one, airborne, its autopilot holds its position).
/// Outputs: truth (landing::VehicleTruth, stamped with the run's release time).
/// Graph:   <stage name="world" type="sim.world" rate_hz="200"/>
///          <connect from="hover.command" to="world.command" delay="true"/>
class WorldStage final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    command_ = spec.input<landing::ControlCommand>("command").optional().doc(
        "inner-loop command (pitch, roll, yaw rate, vertical speed, throttle, engine); hover trim "
        "until the first");
    truth_ = spec.output<landing::VehicleTruth>("truth").doc(
        "true state of the vehicle and the wind at it");

    spec.param("position_n", &position_)
        .size(3)
        .range(-1e5, 1e5)
        .unit("m")
        .doc(
            "initial position of the centre of mass, NED from the pad centre (z "
            "ignored on the ground)");
    spec.param("heading_deg", &heading_)
        .range(-360, 360)
        .unit("deg")
        .doc("initial heading, clockwise from north");
    spec.param("on_ground", &on_ground_)
        .doc("start at rest on the ground (ground idle) instead of hovering");

    spec.param("mass_kg", &mass_).range(10, 1000).unit("kg").doc("take-off mass");
    spec.param("max_thrust_ratio", &thrust_ratio_)
        .range(0, 5)
        .doc("full-throttle thrust over the weight");
    spec.param("drag_area_m2", &drag_area_)
        .size(3)
        .range(0, 100)
        .unit("m²")
        .doc("C_D·A along body x, y, z (drag relative to the air)");
    spec.param("attitude_wn_rad_s", &attitude_wn_)
        .range(0.1, 50)
        .unit("rad/s")
        .doc("natural frequency of the pitch and roll responses");
    spec.param("attitude_damping", &attitude_zeta_)
        .range(0.05, 5)
        .doc("damping ratio of the pitch and roll responses");
    spec.param("yaw_rate_tau_s", &yaw_tau_)
        .range(0.01, 10)
        .unit("s")
        .doc("time constant of the yaw-rate response");
    spec.param("vz_tau_s", &vz_tau_)
        .range(0.01, 10)
        .unit("s")
        .doc("time constant of the vertical-speed response");
    spec.param("command_timeout_s", &command_timeout_)
        .range(0, 60)
        .unit("s")
        .doc(
            "the autopilot's failsafe: airborne without a new command for this long, it holds "
            "its position (as PX4 holds on losing offboard control, from its own navigation); "
            "a new command takes over again (0: never)");
    spec.param("max_tilt_deg", &max_tilt_)
        .range(1, 60)
        .unit("deg")
        .doc("limit of commanded pitch and roll");
    spec.param("max_tilt_rate_deg_s", &max_tilt_rate_)
        .range(1, 500)
        .unit("deg/s")
        .doc("limit of pitch and roll rates");
    spec.param("max_yaw_rate_deg_s", &max_yaw_rate_)
        .range(1, 500)
        .unit("deg/s")
        .doc("limit of the commanded yaw rate");
    spec.param("max_climb_mps", &max_climb_)
        .range(0.1, 20)
        .unit("m/s")
        .doc("limit of the commanded climb speed");
    spec.param("max_sink_mps", &max_sink_)
        .range(0.1, 20)
        .unit("m/s")
        .doc("limit of the commanded sink speed");

    spec.param("wind_mean_kmh", &wind_mean_).range(0, 150).unit("km/h").doc("mean wind speed");
    spec.param("wind_from_deg", &wind_from_)
        .range(-360, 360)
        .unit("deg")
        .doc("direction the wind blows from, clockwise from north (meteorological)");
    spec.param("gust_kmh", &gust_)
        .range(0, 200)
        .unit("km/h")
        .doc(
            "peak wind speed in gusts (1-cos gusts along the mean wind; not above the "
            "mean: none)");
    spec.param("gust_duration_s", &gust_duration_)
        .range(0.1, 600)
        .unit("s")
        .doc("length of one gust");
    spec.param("gust_interval_s", &gust_interval_)
        .range(0.1, 1e5)
        .unit("s")
        .doc("mean gap between gusts");
    spec.param("turbulence_kmh", &turbulence_)
        .range(0, 150)
        .unit("km/h")
        .doc(
            "W20 of the Dryden low-altitude turbulence (sigma_w = 0.1 W20); 0: none; "
            "= wind_mean_kmh: standard");

    spec.param("max_substep_ms", &max_substep_)
        .range(0.01, 100)
        .unit("ms")
        .doc("longest integration substep in the air");
    spec.param("contact_substep_ms", &contact_substep_)
        .range(0.01, 10)
        .unit("ms")
        .doc("longest integration substep near the ground");
    spec.param("record_file", &record_).doc("write the truth of every run to this CSV file");
  }

  alight::Status start(alight::Context& ctx) override {
    name_ = std::string(ctx.stage_name());
    VehicleParams p;
    p.mass = mass_;
    p.max_thrust_ratio = thrust_ratio_;
    p.drag_area = Eigen::Vector3d(drag_area_[0], drag_area_[1], drag_area_[2]);
    p.inner.attitude_natural_frequency = attitude_wn_;
    p.inner.attitude_damping = attitude_zeta_;
    p.inner.yaw_rate_time_constant = yaw_tau_;
    p.inner.vertical_speed_time_constant = vz_tau_;
    p.inner.max_tilt_command = deg_to_rad(max_tilt_);
    p.inner.max_tilt_rate = deg_to_rad(max_tilt_rate_);
    p.inner.max_yaw_rate = deg_to_rad(max_yaw_rate_);
    p.inner.max_climb_speed = max_climb_;
    p.inner.max_sink_speed = max_sink_;
    p.max_substep = max_substep_ * 1e-3;
    p.contact_substep = contact_substep_ * 1e-3;
    // The inertia scales with the mass (same shape as the 95 kg RMAX).
    p.inertia *= p.mass / 95.0;

    WindParams w;
    w.mean_speed = kmh_to_mps(wind_mean_);
    w.from_direction = deg_to_rad(wind_from_);
    w.gust_peak_speed = kmh_to_mps(gust_);
    w.gust_duration = gust_duration_;
    w.gust_interval = gust_interval_;
    w.turbulence_w20 = kmh_to_mps(turbulence_);
    try {
      vehicle_.emplace(p);
      wind_.emplace(w, ctx.seed());
    } catch (const std::exception& e) {
      return alight::Status::error(e.what());
    }
    const auto& pos = position_;
    const double heading = deg_to_rad(heading_);
    if (on_ground_) {
      vehicle_->reset_on_ground(pos[0], pos[1], heading);
      command_value_.throttle = 0;  // ground idle until told otherwise
      was_on_ground_ = true;
    } else {
      if (pos[2] > -p.skids.height)
        return alight::Status::error("position_n: z = " + std::to_string(pos[2]) +
                                     " m puts the skids below the ground (z must be < " +
                                     std::to_string(-p.skids.height) + " m, or set on_ground)");
      vehicle_->reset_airborne(Eigen::Vector3d(pos[0], pos[1], pos[2]), heading);
    }
    vehicle_->evaluate(command_value_, wind_->wind_n());
    if (!record_.empty()) {
      const std::string path = ctx.resolve_path(record_);
      file_.reset(std::fopen(path.c_str(), "w"));
      if (!file_) return alight::Status::error("cannot write record_file '" + path + "'");
      std::fprintf(
          file_.get(),
          "t_s,north_m,east_m,down_m,vn_mps,ve_mps,vd_mps,roll_rad,pitch_rad,yaw_rad,p_rad_s,q_rad_"
          "s,r_rad_s,"
          "wind_n_mps,wind_e_mps,wind_d_mps,contact_force_n,on_ground,throttle,engine_on\n");
    }
    return alight::Status::ok();
  }

  alight::Status process(alight::Context& ctx) override {
    const alight::Time now = ctx.release_time();
    alight::Status status = alight::Status::ok();
    if (!first_run_) first_run_ = now;
    if (command_.connected() && command_.fresh()) {
      status = take_command(*command_.latest());
      last_command_ = now;
      hold_.reset();
    }
    if (last_) {
      const double dt = alight::seconds(now - *last_);
      failsafe(now, dt);
      vehicle_->step(dt, command_value_, wind_->wind_n());
      const VehicleState& s = vehicle_->state();
      wind_->step(dt, -s.p_n.z(), s.v_n);
    }
    last_ = now;
    publish(now);
    return status;
  }

  void stop(alight::Context&) override {
    if (file_) std::fflush(file_.get());
  }

  void report(alight::Report& r) const override {
    if (!vehicle_) return;
    const VehicleState& s = vehicle_->state();
    const VehicleCounters& c = vehicle_->counters();
    r.add_json(name_, nlohmann::ordered_json{{"steps", c.steps},
                                             {"substeps", c.substeps},
                                             {"contact_substeps", c.contact_substeps},
                                             {"final_p_n", {s.p_n.x(), s.p_n.y(), s.p_n.z()}},
                                             {"final_v_n", {s.v_n.x(), s.v_n.y(), s.v_n.z()}},
                                             {"touchdowns", touchdowns_},
                                             {"max_contact_force_n", max_contact_force_},
                                             {"max_penetration_m", max_penetration_},
                                             {"failsafes", failsafes_},
                                             {"failsafe_s", failsafe_s_}}
                          .dump());
    char text[256];
    std::snprintf(text, sizeof text,
                  "%s: final position N %.2f E %.2f D %.2f m, speed %.2f m/s, %llu touch-downs, "
                  "peak contact force %.0f N",
                  name_.c_str(), s.p_n.x(), s.p_n.y(), s.p_n.z(), s.v_n.norm(),
                  static_cast<unsigned long long>(touchdowns_), max_contact_force_);
    r.add_text(text);
  }

 private:
  static inline const VehicleParams kDefaults{};
  static inline const InnerLoopParams& kInner = kDefaults.inner;
  static inline const WindParams kWind{};
  alight::Status take_command(const landing::ControlCommand& c) {
    const bool finite = std::isfinite(c.pitch_rad) && std::isfinite(c.roll_rad) &&
                        std::isfinite(c.yaw_rate_rad_s) && std::isfinite(c.vz_mps) &&
                        std::isfinite(c.throttle);
    if (!finite)
      return alight::Status::error("command: not a finite number (seq " +
                                   std::to_string(c.header.seq) +
                                   "); keeping the previous command");
    if (c.throttle < 0 || c.throttle > 1)
      return alight::Status::error("command: throttle " + std::to_string(c.throttle) +
                                   " is outside [0, 1]; keeping the previous command");
    command_value_ = VehicleCommand{c.pitch_rad, c.roll_rad, c.yaw_rate_rad_s,
                                    c.vz_mps,    c.throttle, c.engine_on};
    return alight::Status::ok();
  }

  /// The autopilot's answer to a silent companion computer: hold where it is.
  void failsafe(alight::Time now, double dt) {
    // Silent since the last command, or since the start when none came yet.
    const bool silent =
        command_timeout_ > 0 && command_.connected() && first_run_ &&
        alight::seconds(now - last_command_.value_or(*first_run_)) > command_timeout_;
    if (!silent || !command_value_.engine_on || vehicle_->outputs().on_ground) return;
    const VehicleState& s = vehicle_->state();
    if (!hold_) {
      HoverParams h;
      h.target_n = s.p_n;
      h.target_heading = euler_from_rotation(s.q_n_b.toRotationMatrix()).z();
      hold_.emplace(h);
      ++failsafes_;
    }
    const bool engine = command_value_.engine_on;
    const double throttle = command_value_.throttle;
    command_value_ = hold_->update(dt, s.p_n, s.v_n, s.q_n_b);
    command_value_.engine_on = engine;
    command_value_.throttle = throttle;
    failsafe_s_ += dt;
  }

  void publish(alight::Time now) {
    const VehicleState& s = vehicle_->state();
    const VehicleOutputs& o = vehicle_->outputs();
    landing::VehicleTruth m;
    m.header.stamp = now;
    m.p_n = s.p_n;
    m.v_n = s.v_n;
    m.q_n_b = s.q_n_b;
    m.omega_b = s.omega_b;
    m.accel_n = o.accel_n;
    m.specific_force_b = o.specific_force_b;
    m.wind_n = wind_->wind_n();
    m.on_ground = o.on_ground;
    m.contact_force_n = o.contact_force;
    m.throttle = command_value_.engine_on ? std::clamp(command_value_.throttle, 0.0, 1.0) : 0.0;
    m.engine_on = command_value_.engine_on;
    if (o.on_ground && !was_on_ground_) ++touchdowns_;
    was_on_ground_ = o.on_ground;
    max_contact_force_ = std::max(max_contact_force_, o.contact_force);
    for (double pen : o.penetration) max_penetration_ = std::max(max_penetration_, pen);
    if (file_) {
      const Eigen::Vector3d e = euler_from_rotation(s.q_n_b.toRotationMatrix());
      std::fprintf(file_.get(),
                   "%.9f,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%."
                   "17g,%.17g,%.17g,"
                   "%.17g,%d,%.17g,%d\n",
                   now.seconds(), s.p_n.x(), s.p_n.y(), s.p_n.z(), s.v_n.x(), s.v_n.y(), s.v_n.z(),
                   e.x(), e.y(), e.z(), s.omega_b.x(), s.omega_b.y(), s.omega_b.z(), m.wind_n.x(),
                   m.wind_n.y(), m.wind_n.z(), o.contact_force, o.on_ground ? 1 : 0, m.throttle,
                   m.engine_on ? 1 : 0);
    }
    truth_.send(std::move(m));
  }

 private:
  struct FileCloser {
    void operator()(FILE* f) const { std::fclose(f); }
  };
  alight::Input<landing::ControlCommand> command_;
  alight::Output<landing::VehicleTruth> truth_;
  std::vector<double> drag_area_{kDefaults.drag_area.x(), kDefaults.drag_area.y(),
                                 kDefaults.drag_area.z()};
  std::vector<double> position_ = {-15.0, 0.0, -8.0};
  double gust_duration_ = kWind.gust_duration;
  double gust_interval_ = kWind.gust_interval;
  double heading_ = 0.0;
  double mass_ = kDefaults.mass;
  double thrust_ratio_ = kDefaults.max_thrust_ratio;
  double attitude_wn_ = kInner.attitude_natural_frequency;
  double attitude_zeta_ = kInner.attitude_damping;
  double yaw_tau_ = kInner.yaw_rate_time_constant;
  double vz_tau_ = kInner.vertical_speed_time_constant;
  double max_tilt_ = rad_to_deg(kInner.max_tilt_command);
  double max_tilt_rate_ = rad_to_deg(kInner.max_tilt_rate);
  double max_yaw_rate_ = rad_to_deg(kInner.max_yaw_rate);
  double max_climb_ = kInner.max_climb_speed;
  double max_sink_ = kInner.max_sink_speed;
  double wind_mean_ = 0.0;
  double wind_from_ = 0.0;
  double gust_ = 0.0;
  double turbulence_ = 0.0;
  double max_substep_ = kDefaults.max_substep * 1e3;
  double contact_substep_ = kDefaults.contact_substep * 1e3;
  bool on_ground_ = false;
  std::string record_;

  std::optional<VehicleModel> vehicle_;
  std::optional<WindModel> wind_;
  VehicleCommand command_value_;
  std::optional<alight::Time> last_;
  double command_timeout_ = 1.0;
  std::optional<alight::Time> last_command_, first_run_;
  std::optional<HoverController> hold_;  // while the failsafe holds
  uint64_t failsafes_ = 0;
  double failsafe_s_ = 0;
  std::unique_ptr<FILE, FileCloser> file_;
  std::string name_;
  uint64_t touchdowns_ = 0;
  bool was_on_ground_ = false;
  double max_contact_force_ = 0, max_penetration_ = 0;
};

}  // namespace sim
