#pragma once
// sim.imu: one inertial sensor triad (gyros or accelerometers) of the Yamaha
// attitude sensor, sampling the truth at the stage's rate.

#include <landing/messages.hpp>
#include <sim/imu_model.hpp>
#include <sim/units.hpp>

#include <alight/alight.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <string>

namespace sim {

/// Gyros (angular rate, body) or accelerometers (specific force, body) with
/// white noise, turn-on bias, bias random walk, scale factor, misalignment,
/// quantisation and range (ImuSensorModel). Run one stage per triad at its
/// rate: the paper's YAS gives gyros at 200 Hz and accelerometers at 66 Hz.
/// A sample holds for the run's release time and reads the newest truth (at
/// most one world period older). The first run only notes the time: the noise
/// of a sample depends on the interval since the previous one.
/// Inputs:  truth (landing::VehicleTruth, latest).
/// Outputs: imu (landing::ImuSample, has_gyro or has_accel).
/// Graph:   <stage name="gyro" type="sim.imu" rate_hz="200"><param name="sensor"
/// value="gyro"/></stage>
///          <stage name="accel" type="sim.imu" rate_hz="66"><param name="sensor"
///          value="accel"/></stage>
class ImuStage final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    using namespace tactical;
    truth_ = spec.input<landing::VehicleTruth>("truth").doc("true angular rate and specific force");
    imu_ = spec.output<landing::ImuSample>("imu").doc("one measurement of the triad a run");
    spec.param("sensor", &sensor_).one_of({"gyro", "accel"}).doc("which triad this stage is");

    spec.param("gyro_arw_deg_rth", &gyro_arw_)
        .range(0, 1e3)
        .unit("deg/√h")
        .doc("gyro angle random walk (white noise)");
    spec.param("gyro_bias_deg_h", &gyro_bias_)
        .range(0, 1e5)
        .unit("deg/h")
        .doc("gyro turn-on bias, 1σ per axis");
    spec.param("gyro_bias_rw_deg_h_rth", &gyro_bias_rw_)
        .range(0, 1e5)
        .unit("deg/h/√h")
        .doc("gyro bias random walk (bias instability)");
    spec.param("gyro_scale_ppm", &gyro_scale_)
        .range(0, 1e5)
        .unit("ppm")
        .doc("gyro scale-factor error, 1σ");
    spec.param("gyro_misalign_mrad", &gyro_misalign_)
        .range(0, 100)
        .unit("mrad")
        .doc("gyro axis misalignment, 1σ");
    spec.param("gyro_resolution_deg_s", &gyro_resolution_)
        .range(0, 10)
        .unit("deg/s")
        .doc("gyro output step (0: none)");
    spec.param("gyro_range_deg_s", &gyro_range_)
        .range(0, 1e4)
        .unit("deg/s")
        .doc("gyro measuring range (0: unlimited)");
    spec.param("earth_rate", &earth_rate_)
        .doc("gyros also sense the Earth's rotation at latitude_deg");
    spec.param("latitude_deg", &latitude_)
        .range(-90, 90)
        .unit("deg")
        .doc("latitude for earth_rate (Linköping)");

    spec.param("accel_vrw_mps_rth", &accel_vrw_)
        .range(0, 1e3)
        .unit("m/s/√h")
        .doc("accelerometer velocity random walk (white noise)");
    spec.param("accel_bias_mg", &accel_bias_)
        .range(0, 1e4)
        .unit("mg")
        .doc("accelerometer turn-on bias, 1σ per axis");
    spec.param("accel_bias_rw_mg_rth", &accel_bias_rw_)
        .range(0, 1e4)
        .unit("mg/√h")
        .doc("accelerometer bias random walk (bias instability)");
    spec.param("accel_scale_ppm", &accel_scale_)
        .range(0, 1e5)
        .unit("ppm")
        .doc("accelerometer scale-factor error, 1σ");
    spec.param("accel_misalign_mrad", &accel_misalign_)
        .range(0, 100)
        .unit("mrad")
        .doc("accelerometer axis misalignment, 1σ");
    spec.param("accel_resolution_mg", &accel_resolution_)
        .range(0, 1e3)
        .unit("mg")
        .doc("accelerometer output step (0: none)");
    spec.param("accel_range_g", &accel_range_)
        .range(0, 1e3)
        .unit("g")
        .doc("accelerometer measuring range (0: unlimited)");
    // Faults of a real sensor, off by default (docs/faults.md).
    spec.param("spike_probability", &spike_probability_)
        .range(0, 1)
        .doc("a fault: the chance that a sample has a spike on one axis");
    spec.param("spike_size", &spike_size_)
        .range(0, 1e6)
        .unit("deg/s or m/s2")
        .doc(
            "a spike's size, in the sensor's unit (gyro: deg/s, accelerometer: m/s2), either sign");
    spec.param("nan_probability", &nan_probability_)
        .range(0, 1)
        .doc("a fault: the chance that a sample has NaN on one axis");
  }

  alight::Status start(alight::Context& ctx) override {
    using namespace tactical;
    gyro_ = sensor_ == "gyro";
    name_ = ctx.stage_name();
    // A parameter of the other triad has no effect here: say so rather than ignore it.
    std::string unused;
    auto check = [&](double p, double def, const char* name) {
      if (p != def) unused += std::string(unused.empty() ? "" : ", ") + name;
    };
    if (gyro_) {
      check(accel_vrw_, kAccelVrw, "accel_vrw_mps_rth");
      check(accel_bias_, kAccelBias, "accel_bias_mg");
      check(accel_bias_rw_, kAccelBiasRw, "accel_bias_rw_mg_rth");
      check(accel_scale_, kAccelScale, "accel_scale_ppm");
      check(accel_misalign_, kAccelMisalign, "accel_misalign_mrad");
      check(accel_resolution_, kAccelResolution, "accel_resolution_mg");
      check(accel_range_, kAccelRange, "accel_range_g");
    } else {
      check(gyro_arw_, kGyroArw, "gyro_arw_deg_rth");
      check(gyro_bias_, kGyroBias, "gyro_bias_deg_h");
      check(gyro_bias_rw_, kGyroBiasRw, "gyro_bias_rw_deg_h_rth");
      check(gyro_scale_, kGyroScale, "gyro_scale_ppm");
      check(gyro_misalign_, kGyroMisalign, "gyro_misalign_mrad");
      check(gyro_resolution_, kGyroResolution, "gyro_resolution_deg_s");
      check(gyro_range_, kGyroRange, "gyro_range_deg_s");
      if (earth_rate_) unused += std::string(unused.empty() ? "" : ", ") + "earth_rate";
    }
    if (!unused.empty())
      return alight::Status::error("sensor is '" + sensor_ +
                                   "', so these parameters have no effect: " + unused);

    ImuErrorParams p;
    if (gyro_) {
      p = gyro_errors(gyro_arw_, gyro_bias_, gyro_bias_rw_, gyro_scale_, gyro_misalign_,
                      gyro_resolution_, gyro_range_);
      const double lat = deg_to_rad(latitude_);
      earth_rate_n_ =
          earth_rate_ ? Eigen::Vector3d(kEarthRate * std::cos(lat), 0, -kEarthRate * std::sin(lat))
                      : Eigen::Vector3d::Zero();
    } else {
      p = accel_errors(accel_vrw_, accel_bias_, accel_bias_rw_, accel_scale_, accel_misalign_,
                       accel_resolution_, accel_range_);
    }
    model_.emplace(p, ctx.seed());
    faults_.seed(ctx.seed() ^ 0x676c69746368ull);  // their own draws: the noise is the same with or without
    return alight::Status::ok();
  }

  alight::Status process(alight::Context& ctx) override {
    const alight::Time now = ctx.release_time();
    const landing::VehicleTruth* truth = truth_.latest();
    if (!truth) return alight::Status::ok();  // the world has not spoken yet
    if (!last_) {
      last_ = now;
      return alight::Status::ok();
    }
    const double dt = alight::seconds(now - *last_);
    last_ = now;
    if (!(dt > 0)) return alight::Status::ok();
    landing::ImuSample s;
    s.header.stamp = now;
    if (gyro_) {
      const Eigen::Vector3d w = truth->omega_b + truth->q_n_b.conjugate() * earth_rate_n_;
      if (!w.allFinite()) return alight::Status::error("truth: angular rate is not finite");
      s.has_gyro = true;
      s.gyro_b = model_->sample(w, dt);
    } else {
      if (!truth->specific_force_b.allFinite())
        return alight::Status::error("truth: specific force is not finite");
      s.has_accel = true;
      s.accel_b = model_->sample(truth->specific_force_b, dt);
    }
    Eigen::Vector3d& value = gyro_ ? s.gyro_b : s.accel_b;
    glitch(value);
    imu_.send(std::move(s));
    return alight::Status::ok();
  }

  void report(alight::Report& r) const override {
    if (spikes_ + nans_ == 0) return;
    r.add_json(name_, nlohmann::ordered_json{{"spikes", spikes_}, {"nans", nans_}}.dump());
  }

 private:
  /// The injected faults of one sample: a spike or a NaN on a random axis.
  void glitch(Eigen::Vector3d& value) {
    if (spike_probability_ == 0 && nan_probability_ == 0) return;
    std::uniform_real_distribution<double> u(0, 1);
    const int axis = static_cast<int>(faults_() % 3);
    if (u(faults_) < spike_probability_) {
      const double size = gyro_ ? deg_to_rad(spike_size_) : spike_size_;
      value[axis] += u(faults_) < 0.5 ? -size : size;
      ++spikes_;
    }
    if (u(faults_) < nan_probability_) {
      value[axis] = std::numeric_limits<double>::quiet_NaN();
      ++nans_;
    }
  }

  alight::Input<landing::VehicleTruth> truth_;
  alight::Output<landing::ImuSample> imu_;
  std::string sensor_ = "gyro";
  double gyro_arw_ = tactical::kGyroArw;
  double gyro_bias_ = tactical::kGyroBias;
  double gyro_bias_rw_ = tactical::kGyroBiasRw;
  double gyro_scale_ = tactical::kGyroScale;
  double gyro_misalign_ = tactical::kGyroMisalign;
  double gyro_resolution_ = tactical::kGyroResolution;
  double gyro_range_ = tactical::kGyroRange;
  double latitude_ = 58.4;
  double accel_vrw_ = tactical::kAccelVrw;
  double accel_bias_ = tactical::kAccelBias;
  double accel_bias_rw_ = tactical::kAccelBiasRw;
  double accel_scale_ = tactical::kAccelScale;
  double accel_misalign_ = tactical::kAccelMisalign;
  double accel_resolution_ = tactical::kAccelResolution;
  double accel_range_ = tactical::kAccelRange;
  bool earth_rate_ = false;

  bool gyro_ = true;
  Eigen::Vector3d earth_rate_n_ = Eigen::Vector3d::Zero();
  std::optional<ImuSensorModel> model_;
  std::optional<alight::Time> last_;
  double spike_probability_ = 0.0;
  double spike_size_ = 0.0;
  double nan_probability_ = 0.0;
  std::mt19937_64 faults_;
  uint64_t spikes_ = 0, nans_ = 0;
  std::string name_;
};

}  // namespace sim
