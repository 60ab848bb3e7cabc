// The navigation filter as a stage.

#include <nav/eskf.hpp>
#include <nav/prefilter.hpp>

#include <landing/angles.hpp>
#include <landing/messages.hpp>

#include <alight/alight.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <optional>

namespace nav {

/// INS + error-state Kalman filter at its rate (the paper: 50 Hz), fed by the
/// gyro and accelerometer streams after the 25 Hz prefilter, corrected by
/// vision poses at their exposure times.
/// Inputs: gyro (ImuSample, queue), accel (ImuSample, queue), vision (VisionPose, queue).
/// Outputs: state (NavState).
/// Graph:  <stage name="nav" type="nav.filter" rate_hz="50"/>
class FilterStage final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    gyro_in_ = spec.input<landing::ImuSample>("gyro").doc("gyro samples (connect with a queue)");
    accel_in_ = spec.input<landing::ImuSample>("accel").doc("accelerometer samples (connect with a queue)");
    vision_in_ = spec.input<landing::VisionPose>("vision").optional().doc("vision poses (connect with a queue)");
    state_out_ = spec.output<landing::NavState>("state").doc("the estimate, each run");

    InputOptions& in = input_;
    spec.param("gyro_rate_hz", &in.gyro_rate_hz)
        .range(1, 1e5)
        .unit("Hz")
        .doc("gyro sample rate (prefilter design)");
    spec.param("accel_rate_hz", &in.accel_rate_hz)
        .range(1, 1e5)
        .unit("Hz")
        .doc("accelerometer sample rate (prefilter design)");
    spec.param("gyro_spike_deg_s", &in.gyro_spike_deg_s)
        .range(0, 1e5)
        .unit("deg/s")
        .doc(
            "a gyro sample this far from the median of the last five is a spike, replaced by the "
            "median; set it above "
            "the vibration's level (0: keep every sample)");
    spec.param("accel_spike_mps2", &in.accel_spike_mps2)
        .range(0, 1e5)
        .unit("m/s²")
        .doc("the same for the accelerometer");
    spec.param("prefilter_hz", &in.prefilter_hz)
        .range(0, 1e4)
        .unit("Hz")
        .doc("prefilter cutoff (0: none)");
    EskfOptions& o = options_;  // the library's defaults are the stage's
    spec.param("accel_noise", &o.accel_noise)
        .at_least(1e-6)
        .unit("m/s²/√Hz")
        .doc("specific-force noise density");
    spec.param("gyro_noise", &o.gyro_noise)
        .at_least(1e-8)
        .unit("rad/s/√Hz")
        .doc("gyro noise density incl. unmodelled bias");
    spec.param("accel_bias_sigma", &o.accel_bias_sigma)
        .at_least(1e-6)
        .unit("m/s²")
        .doc("accelerometer bias σ");
    spec.param("accel_bias_tau_s", &o.accel_bias_tau_s)
        .at_least(1)
        .unit("s")
        .doc("bias correlation time 1/β");
    spec.param("gate", &gate_)
        .one_of({"paper", "chi2", "both"})
        .doc("consistency check of each fix");
    spec.param("delta_max_m", &o.delta_max_m)
        .at_least(0.01)
        .unit("m")
        .doc("Δ_max of the paper's check");
    spec.param("chi2_position", &o.chi2_position)
        .at_least(0.1)
        .doc("χ² gate, 3 dof (16.27: 99.9 %, 7.81: 95 %)");
    spec.param("chi2_pose", &o.chi2_pose)
        .at_least(0.1)
        .doc("χ² gate with attitude, 6 dof (22.46: 99.9 %)");
    spec.param("t_lim1_s", &o.t_lim1_s)
        .at_least(0)
        .unit("s")
        .doc("black-out after which fixes pass unchecked");
    spec.param("t_lim2_s", &o.t_lim2_s)
        .at_least(0)
        .unit("s")
        .doc("black-out after which the filter re-initialises");
    spec.param("fuse_attitude", &o.fuse_attitude)
        .doc("also fuse the vision attitude (beyond the paper)");
    spec.param("delay_compensation", &o.delay_compensation)
        .doc("fuse each fix at its exposure time");
    spec.param("earth_rate", &o.ins.earth_rate).doc("include the Earth-rate terms of equation 4");
    spec.param("latitude_deg", &o.ins.latitude_deg)
        .range(-90, 90)
        .unit("deg")
        .doc("for Earth rate and gravity");
  }

  alight::Status validate() const override {
    if (options_.t_lim2_s < options_.t_lim1_s)
      return alight::Status::error("t_lim2_s must not be shorter than t_lim1_s");
    const InputOptions& in = input_;
    for (auto [rate, name] :
         {std::pair{in.gyro_rate_hz, "gyro_rate_hz"}, std::pair{in.accel_rate_hz, "accel_rate_hz"}})
      if (in.prefilter_hz > 0 && in.prefilter_hz >= rate / 2)
        return alight::Status::error(std::string("prefilter_hz must be below half of ") + name);
    return alight::Status::ok();
  }

  alight::Status start(alight::Context& ctx) override {
    EskfOptions o = options_;
    o.gate = gate_ == "paper" ? Gate::kPaper : gate_ == "chi2" ? Gate::kChiSquare : Gate::kBoth;
    filter_.emplace(o);
    const InputOptions& in = input_;
    if (in.prefilter_hz > 0) {
      gyro_filter_.emplace(in.prefilter_hz, in.gyro_rate_hz);
      accel_filter_.emplace(in.prefilter_hz, in.accel_rate_hz);
    }
    if (in.gyro_spike_deg_s > 0) gyro_spikes_.emplace(in.gyro_spike_deg_s * landing::kDeg);
    if (in.accel_spike_mps2 > 0) accel_spikes_.emplace(in.accel_spike_mps2);
    name_ = ctx.stage_name();
    return alight::Status::ok();
  }

  alight::Status process(alight::Context& ctx) override {
    int bad = 0;
    while (alight::Ref<landing::ImuSample> s = gyro_in_.pop()) {
      if (!s->has_gyro) continue;
      if (!s->gyro_b.allFinite()) {
        ++bad;
        continue;
      }
      const Eigen::Vector3d w = gyro_spikes_ ? gyro_spikes_->step(s->gyro_b) : s->gyro_b;
      gyro_ = gyro_filter_ ? gyro_filter_->step(w) : w;
    }
    while (alight::Ref<landing::ImuSample> s = accel_in_.pop()) {
      if (!s->has_accel) continue;
      if (!s->accel_b.allFinite()) {
        ++bad;
        continue;
      }
      const Eigen::Vector3d f = accel_spikes_ ? accel_spikes_->step(s->accel_b) : s->accel_b;
      accel_ = accel_filter_ ? accel_filter_->step(f) : f;
    }
    bad_samples_ += bad;
    if (gyro_ && accel_) filter_->predict(ctx.release_time().seconds(), *gyro_, *accel_);

    while (alight::Ref<landing::VisionPose> v = vision_in_.pop()) {
      if (!v->valid) continue;
      VisionFix fix;
      fix.t = v->header.stamp.seconds();
      fix.p_n = v->p_n;
      fix.cov_p = v->cov_p;
      fix.q_n_b = v->q_n_b;
      fix.cov_att = v->cov_att;
      const Eskf::Outcome o = filter_->update(fix);
      if (o == Eskf::Outcome::kInitialised) {
        ++initialisations_;
        if (initialisations_ > 1) ctx.info("re-initialised from vision after a black-out");
      }
      if (o == Eskf::Outcome::kTooOld) ++too_old_;
      if (o == Eskf::Outcome::kInvalid) ++bad;
    }

    landing::NavState out;
    out.header.stamp = ctx.release_time();
    out.valid = filter_->valid();
    if (out.valid) {
      const InsState& x = filter_->state();
      const Eskf::Matrix12& P = filter_->covariance();
      out.p_n = x.r;
      out.v_n = x.v;
      out.q_n_b = x.q;
      out.accel_bias_b = x.accel_bias;
      out.cov_p = P.block<3, 3>(0, 0);
      out.cov_v = P.block<3, 3>(3, 3);
      out.cov_att = P.block<3, 3>(6, 6);
      out.blackout_s = filter_->blackout();
      out.nis = filter_->last_nis();
    }
    out.updates = filter_->accepted();
    out.rejected = filter_->rejected();
    state_out_.send(std::move(out));
    if (bad) return alight::Status::error(std::to_string(bad) + " IMU or vision inputs not finite, ignored");
    return alight::Status::ok();
  }

  void report(alight::Report& r) const override {
    if (!filter_) return;
    const uint64_t spikes = (gyro_spikes_ ? gyro_spikes_->rejected() : 0) + (accel_spikes_ ? accel_spikes_->rejected() : 0);
    r.add_json(name_, nlohmann::ordered_json{{"accepted", filter_->accepted()},
                                             {"rejected", filter_->rejected()},
                                             {"too_old", too_old_},
                                             {"initialisations", initialisations_},
                                             {"resets_after_t_lim2", filter_->resets()},
                                             {"bad_inputs", bad_samples_},
                                             {"imu_spikes", spikes}}
                          .dump());
  }

 private:
  alight::Input<landing::ImuSample> gyro_in_, accel_in_;
  alight::Input<landing::VisionPose> vision_in_;
  alight::Output<landing::NavState> state_out_;
  /// What becomes of the IMU samples before the filter sees them.
  struct InputOptions {
    double gyro_rate_hz = 200.0,
           accel_rate_hz = 66.0;     ///< sample rates, for the prefilter's design [Hz]
    double gyro_spike_deg_s = 15.0;  ///< spike rejection (0: none) [deg/s]
    double accel_spike_mps2 = 5.0;   ///< [m/s²]
    double prefilter_hz = 25.0;      ///< prefilter cutoff (0: none) [Hz]
  } input_;
  EskfOptions options_;
  std::string gate_ = "both";

  std::optional<Eskf> filter_;
  std::optional<Butterworth2> gyro_filter_, accel_filter_;
  std::optional<SpikeRejector> gyro_spikes_, accel_spikes_;
  std::optional<Eigen::Vector3d> gyro_, accel_;
  std::string name_;
  unsigned too_old_ = 0, initialisations_ = 0, bad_samples_ = 0;
};

}  // namespace nav

ALIGHT_PLUGIN("nav", "1.0",
              ALIGHT_STAGE(nav::FilterStage, "nav.filter",
                           "INS mechanisation and error-state Kalman filter fusing vision (paper section 3)"))
