#pragma once
/// The navigation filter of the paper's section 3 (figure 4): an error-state
/// ("indirect") Kalman filter with feedback mechanisation. Its 12 states are the
/// INS errors x = (δr, δv, ψ, δa) — position, velocity and attitude errors in n
/// and the accelerometer biases in b — with the error dynamics of equation 5:
///
///   δṙ = δv                                   (the ω_en × δr term is below 1e-6 /s)
///   δv̇ = −(ω_ie + ω_in) × δv + ψ × fⁿ − Cᵇⁿ δa
///   ψ̇  = −ω_in × ψ
///   δȧ = −β δa
///
/// Conventions: truth = estimate + error, and Cᵇⁿ_true = (I + [ψ]×) Cᵇⁿ_est. With
/// this sign of ψ the specific-force coupling is +ψ × fⁿ; the paper's −ψ × f is
/// the same term for ψ of the opposite sign. δa is the error of the estimated
/// accelerometer bias (true bias = estimate + δa).
///
/// Observations: vision position (and, beyond the paper, vision attitude), as the
/// difference to the INS position. The paper's architecture decides what is
/// fused: while the black-out time T_bo (since the last accepted update) is below
/// T_lim1, an update is accepted only if it is consistent with the prediction
/// (|ΔP| < Δ_max); after T_lim1 it is passed directly; after T_lim2 the filter
/// declares itself invalid and re-initialises from the next fix. Beyond the
/// paper: the full innovation is gated with its covariance (χ²), the vision
/// covariance is the measurement noise, and each fix is fused at its exposure
/// time — the filter keeps its recent history, applies the update at the state of
/// the fix's time and re-propagates to now — so vision latency costs no accuracy.

#include <nav/ins.hpp>

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace nav {

/// A vision measurement of the body pose, in n.
struct VisionFix {
  double t = 0;                                      ///< exposure time [s]
  Eigen::Vector3d p_n = Eigen::Vector3d::Zero();     ///< [m]
  Eigen::Matrix3d cov_p = Eigen::Matrix3d::Identity() * 1e-4;
  std::optional<Eigen::Quaterniond> q_n_b;           ///< attitude, when fused
  Eigen::Matrix3d cov_att = Eigen::Matrix3d::Identity() * 1e-4;
};

enum class Gate {
  kPaper,      ///< |ΔP| < Δ_max
  kChiSquare,  ///< NIS below the χ² threshold
  kBoth,       ///< both
};

struct EskfOptions {
  InsOptions ins;
  double accel_noise = 0.01;        ///< white noise of the prefiltered specific force [m/s²/√Hz]
  double gyro_noise = 0.0005;       ///< white noise plus unmodelled gyro bias [rad/s/√Hz]
  double accel_bias_sigma = 0.1;    ///< steady-state σ of the bias process [m/s²]
  double accel_bias_tau_s = 600;    ///< its correlation time 1/β [s]
  double init_sigma_v = 0.5;        ///< [m/s]
  double init_sigma_att = 0.03;     ///< [rad]
  double init_sigma_att_unknown = 0.1;  ///< … when the first fix has no attitude [rad]
  double init_sigma_bias = 0.1;     ///< [m/s²]
  double min_sigma_p = 0.003;       ///< floor on a fix's position σ [m]
  double min_sigma_att = 0.002;     ///< floor on a fix's attitude σ [rad]
  Gate gate = Gate::kBoth;
  double delta_max_m = 1.0;         ///< Δ_max [m]
  double chi2_position = 16.27;     ///< 3 dof, 99.9 % (a 95 % gate would refuse 1 good fix in 20)
  double chi2_pose = 22.46;         ///< 6 dof, 99.9 %
  double t_lim1_s = 2.0;            ///< T_lim1 [s]
  double t_lim2_s = 8.0;            ///< T_lim2 [s]
  bool fuse_attitude = true;
  bool delay_compensation = true;   ///< fuse at the fix's time (else at the latest step)
  double history_s = 1.5;           ///< how late a fix may arrive [s]
  double max_predict_hz = 100;  ///< the history has room for history_s at this predict() rate [Hz]
};

class Eskf {
 public:
  using Matrix12 = Eigen::Matrix<double, 12, 12>;
  using Vector12 = Eigen::Matrix<double, 12, 1>;

  enum class Outcome {
    kInitialised,  ///< the fix (re)initialised the filter
    kAccepted,
    kRejected,     ///< failed the consistency check
    kTooOld,       ///< older than the kept history
    kNoImu,        ///< no IMU step yet to anchor it to
    kInvalid,      ///< not finite, or a covariance not positive definite
  };

  explicit Eskf(const EskfOptions& options);

  /// Advances to time t [s] with prefiltered IMU values that hold over the step
  /// since the previous call (the first call only sets the time).
  void predict(double t, const Eigen::Vector3d& gyro_b, const Eigen::Vector3d& accel_b);
  Outcome update(const VisionFix& fix);

  bool valid() const { return valid_; }
  double time() const;
  const InsState& state() const;
  const Matrix12& covariance() const;
  /// T_bo: time since the last accepted fix at the latest step [s].
  double blackout() const { return valid_ ? time() - last_update_t_ : 0; }
  double last_nis() const { return last_nis_; }
  unsigned accepted() const { return accepted_; }
  unsigned rejected() const { return rejected_; }
  /// Times the filter declared itself invalid after T_lim2.
  unsigned resets() const { return resets_; }
  const Ins& ins() const { return ins_; }
  const EskfOptions& options() const { return options_; }

 private:
  struct Step {
    double t = 0, dt = 0;
    Eigen::Vector3d gyro = Eigen::Vector3d::Zero(), accel = Eigen::Vector3d::Zero();
    InsState x;
    Matrix12 P = Matrix12::Zero();
  };
  Step& at(size_t i) { return history_[(head_ + i) % history_.size()]; }
  const Step& at(size_t i) const { return history_[(head_ + i) % history_.size()]; }
  void propagate(InsState& x, Matrix12& P, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel, double dt) const;
  void initialise(InsState& x, Matrix12& P, const VisionFix& fix) const;

  // The steps of update(): the state at the fix's time, the innovation, the
  // gate, the correction, and the re-propagation to now.
  struct Innovation;
  struct StateAt {
    size_t k = 0;         ///< the last kept step at or before the fix
    bool inside = false;  ///< a later step exists (the fix is not at the newest one)
    InsState x;
    Matrix12 P;
  };
  static bool fix_is_finite(const VisionFix& fix);
  StateAt state_at(double t_m) const;
  bool innovate(const VisionFix& fix, const InsState& x, const Matrix12& P, Innovation& in);
  bool consistent(const Innovation& in, double blackout) const;
  void correct(const Innovation& in, InsState& x, Matrix12& P) const;
  void repropagate(StateAt& s, double t_m);

  EskfOptions options_;
  Ins ins_;
  double beta_;
  std::vector<Step> history_;  // ring: [head_, head_ + size_)
  size_t head_ = 0, size_ = 0;
  bool valid_ = false;
  double last_update_t_ = 0;
  double last_nis_ = 0;
  unsigned accepted_ = 0, rejected_ = 0, resets_ = 0;
};

Eigen::Matrix3d skew(const Eigen::Vector3d& v);

}  // namespace nav
