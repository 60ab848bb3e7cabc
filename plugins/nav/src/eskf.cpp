#include <nav/eskf.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include <cmath>
#include <numbers>

namespace nav {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

namespace {

/// ψ with (I + [ψ]×) ≈ R, for a rotation R close to identity.
Eigen::Vector3d small_rotation(const Eigen::Quaterniond& q) {
  Eigen::AngleAxisd aa(q.normalized());
  double angle = aa.angle();
  if (angle > std::numbers::pi) angle -= 2 * std::numbers::pi;
  return aa.axis() * angle;
}

using Matrix12 = Eskf::Matrix12;

/// Which 3 × 3 blocks of a 12 × 12 matrix are not all zero: bit 4 i + j for
/// block (i, j).
uint32_t nonzero_blocks(const Matrix12& m) {
  uint32_t mask = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (!m.block<3, 3>(3 * i, 3 * j).isZero(0)) mask |= 1u << (4 * i + j);
  return mask;
}

/// a b, by 3 × 3 blocks, skipping the products of zero blocks: the error
/// state's matrices (the transition, the noise terms) are mostly zero blocks.
Matrix12 block_product(const Matrix12& a, uint32_t a_blocks, const Matrix12& b,
                       uint32_t b_blocks) {
  Matrix12 c = Matrix12::Zero();
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) {
      if (!(a_blocks >> (4 * i + k) & 1)) continue;
      const Eigen::Matrix3d aik = a.block<3, 3>(3 * i, 3 * k);
      for (int j = 0; j < 4; ++j)
        if (b_blocks >> (4 * k + j) & 1)
          c.block<3, 3>(3 * i, 3 * j) += aik.lazyProduct(b.block<3, 3>(3 * k, 3 * j));
    }
  return c;
}

/// The blocks of mᵀ given those of m.
uint32_t transposed_blocks(uint32_t mask) {
  uint32_t t = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (mask >> (4 * i + j) & 1) t |= 1u << (4 * j + i);
  return t;
}

}  // namespace

Eskf::Eskf(const EskfOptions& options)
    : options_(options),
      ins_(options.ins),
      beta_(1.0 / options.accel_bias_tau_s),
      history_(static_cast<size_t>(std::ceil(options.history_s * options.max_predict_hz)) + 8) {}

double Eskf::time() const { return size_ ? at(size_ - 1).t : 0; }
const InsState& Eskf::state() const { return at(size_ - 1).x; }
const Eskf::Matrix12& Eskf::covariance() const { return at(size_ - 1).P; }

void Eskf::propagate(InsState& x, Matrix12& P, const Eigen::Vector3d& gyro, const Eigen::Vector3d& accel,
                     double dt) const {
  if (dt <= 0) return;
  const Eigen::Matrix3d C = x.q.toRotationMatrix();
  const Eigen::Vector3d f_n = C * (accel - x.accel_bias);
  const Eigen::Vector3d& w_ie = ins_.earth_rate();
  Matrix12 A = Matrix12::Zero();
  A.block<3, 3>(0, 3).setIdentity();
  A.block<3, 3>(3, 3) = -2 * skew(w_ie);
  A.block<3, 3>(3, 6) = -skew(f_n);  // ψ × fⁿ = −fⁿ × ψ
  A.block<3, 3>(3, 9) = -C;
  A.block<3, 3>(6, 6) = -skew(w_ie);
  A.block<3, 3>(9, 9) = -beta_ * Eigen::Matrix3d::Identity();
  // Qc is diagonal. A and Φ are mostly zero blocks: the products by 3 × 3
  // blocks, those of zero blocks skipped.
  Vector12 q = Vector12::Zero();
  q.segment<3>(3).setConstant(options_.accel_noise * options_.accel_noise);
  q.segment<3>(6).setConstant(options_.gyro_noise * options_.gyro_noise);
  q.segment<3>(9).setConstant(2 * beta_ * options_.accel_bias_sigma * options_.accel_bias_sigma);
  const uint32_t a_blocks = nonzero_blocks(A), at_blocks = transposed_blocks(a_blocks);
  const Matrix12 Adt = A * dt;
  const Matrix12 Phi =
      Matrix12::Identity() + Adt + 0.5 * block_product(Adt, a_blocks, Adt, a_blocks);
  // Discrete process noise to third order in dt, so that position picks up the
  // integrated velocity noise (σ² dt³ / 3).
  const Matrix12 AQ = A * q.asDiagonal();
  const Matrix12 Qd = Matrix12(q.asDiagonal()) * dt + (AQ + AQ.transpose()) * (dt * dt / 2) +
                      block_product(AQ, a_blocks, A.transpose(), at_blocks) * (dt * dt * dt / 3);
  ins_.propagate(x, gyro, accel, dt);
  const uint32_t phi_blocks = nonzero_blocks(Phi), all = 0xffffu;
  const Matrix12 PhiP = block_product(Phi, phi_blocks, P, all);
  P = block_product(PhiP, all, Phi.transpose(), transposed_blocks(phi_blocks)) + Qd;
  P = 0.5 * (P + P.transpose());
}

void Eskf::predict(double t, const Eigen::Vector3d& gyro_b, const Eigen::Vector3d& accel_b) {
  Step s;
  s.t = t;
  s.gyro = gyro_b;
  s.accel = accel_b;
  if (size_) {
    const Step& last = at(size_ - 1);
    s.dt = t - last.t;
    if (s.dt <= 0) return;  // not after the last step: nothing to do
    s.x = last.x;
    s.P = last.P;
    if (valid_) propagate(s.x, s.P, gyro_b, accel_b, s.dt);
  }
  if (size_ < history_.size()) {
    at(size_) = s;
    ++size_;
  } else {
    history_[head_] = s;
    head_ = (head_ + 1) % history_.size();
  }
  if (valid_ && t - last_update_t_ > options_.t_lim2_s) {
    valid_ = false;  // the paper: past T_lim2 the filter is re-initialised (from the next fix)
    ++resets_;
  }
}

void Eskf::initialise(InsState& x, Matrix12& P, const VisionFix& fix) const {
  x.r = fix.p_n;
  x.v.setZero();
  x.accel_bias.setZero();
  if (fix.q_n_b) x.q = fix.q_n_b->normalized();
  P.setZero();
  P.block<3, 3>(0, 0) = fix.cov_p + Eigen::Matrix3d::Identity() * options_.min_sigma_p * options_.min_sigma_p;
  P.block<3, 3>(3, 3).diagonal().setConstant(options_.init_sigma_v * options_.init_sigma_v);
  const double sa = fix.q_n_b ? options_.init_sigma_att : options_.init_sigma_att_unknown;
  P.block<3, 3>(6, 6).diagonal().setConstant(sa * sa);
  P.block<3, 3>(9, 9).diagonal().setConstant(options_.init_sigma_bias * options_.init_sigma_bias);
}

/// The measurement of one fix against a state: rows of H, innovation y, noise
/// R and innovation covariance S (three rows, or six with attitude), sized at
/// run time and stored in place (no allocation).
struct Eskf::Innovation {
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, 12, 0, 6, 12>;
  using Square = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
  bool with_attitude = false;
  Rows H;
  Vector y;
  Square R, S;
  Eigen::LLT<Square> llt;
};

bool Eskf::fix_is_finite(const VisionFix& fix) {
  return std::isfinite(fix.t) && fix.p_n.allFinite() && fix.cov_p.allFinite() &&
         (!fix.q_n_b || (fix.q_n_b->coeffs().allFinite() && fix.cov_att.allFinite()));
}

Eskf::Outcome Eskf::update(const VisionFix& fix) {
  if (!fix_is_finite(fix)) return Outcome::kInvalid;
  if (!size_) return Outcome::kNoImu;
  const double t_m = options_.delay_compensation ? std::min(fix.t, time()) : time();
  if (t_m < at(0).t) return Outcome::kTooOld;

  StateAt s = state_at(t_m);
  Outcome outcome = Outcome::kInitialised;
  if (!valid_) {
    initialise(s.x, s.P, fix);
    valid_ = true;
  } else {
    Innovation in;
    if (!innovate(fix, s.x, s.P, in)) return Outcome::kInvalid;
    if (!consistent(in, t_m - last_update_t_)) {
      ++rejected_;
      return Outcome::kRejected;
    }
    correct(in, s.x, s.P);
    ++accepted_;
    outcome = Outcome::kAccepted;
  }
  last_update_t_ = t_m;
  repropagate(s, t_m);
  return outcome;
}

Eskf::StateAt Eskf::state_at(double t_m) const {
  // The last step at or before the fix's time, propagated the rest of the way
  // with the IMU values of the step that spans it.
  StateAt s;
  s.k = size_ - 1;
  while (s.k > 0 && at(s.k).t > t_m) --s.k;
  s.x = at(s.k).x;
  s.P = at(s.k).P;
  s.inside = s.k + 1 < size_;
  if (s.inside && valid_) propagate(s.x, s.P, at(s.k + 1).gyro, at(s.k + 1).accel, t_m - at(s.k).t);
  return s;
}

bool Eskf::innovate(const VisionFix& fix, const InsState& x, const Matrix12& P, Innovation& in) {
  in.with_attitude = options_.fuse_attitude && fix.q_n_b.has_value();
  const int m = in.with_attitude ? 6 : 3;
  in.H = Innovation::Rows::Zero(m, 12);
  in.y.resize(m);
  in.R = Innovation::Square::Zero(m, m);
  in.H.block<3, 3>(0, 0).setIdentity();
  in.y.head<3>() = fix.p_n - x.r;
  in.R.block<3, 3>(0, 0) =
      fix.cov_p + Eigen::Matrix3d::Identity() * options_.min_sigma_p * options_.min_sigma_p;
  if (in.with_attitude) {
    in.H.block<3, 3>(3, 6).setIdentity();
    in.y.tail<3>() = small_rotation(*fix.q_n_b * x.q.conjugate());
    in.R.block<3, 3>(3, 3) =
        fix.cov_att + Eigen::Matrix3d::Identity() * options_.min_sigma_att * options_.min_sigma_att;
  }
  in.S = in.H * P * in.H.transpose() + in.R;
  in.llt.compute(in.S);
  if (in.llt.info() != Eigen::Success) return false;
  last_nis_ = in.y.dot(in.llt.solve(in.y));
  return true;
}

bool Eskf::consistent(const Innovation& in, double blackout) const {
  // After a black-out longer than T_lim1 every fix passes (the paper).
  if (blackout >= options_.t_lim1_s) return true;
  const bool paper_ok = in.y.head<3>().norm() < options_.delta_max_m;
  const double nis_position =
      in.y.head<3>().dot(in.S.block<3, 3>(0, 0).llt().solve(in.y.head<3>()));
  const bool chi2_ok =
      in.with_attitude ? last_nis_ < options_.chi2_pose : nis_position < options_.chi2_position;
  switch (options_.gate) {
    case Gate::kPaper:
      return paper_ok;
    case Gate::kChiSquare:
      return chi2_ok;
    case Gate::kBoth:
      break;
  }
  return paper_ok && chi2_ok;
}

void Eskf::correct(const Innovation& in, InsState& x, Matrix12& P) const {
  const Eigen::Matrix<double, 12, Eigen::Dynamic, 0, 12, 6> K =
      P * in.H.transpose() * in.llt.solve(Innovation::Square::Identity(in.y.size(), in.y.size()));
  const Vector12 dx = K * in.y;
  const Matrix12 IKH = Matrix12::Identity() - K * in.H;
  P = IKH * P * IKH.transpose() + K * in.R * K.transpose();  // Joseph form
  // Feedback: correct the INS and reset the error state to zero.
  x.r += dx.segment<3>(0);
  x.v += dx.segment<3>(3);
  x.q = (rotation_vector_to_quaternion(dx.segment<3>(6)) * x.q).normalized();
  x.accel_bias += dx.segment<3>(9);
}

void Eskf::repropagate(StateAt& s, double t_m) {
  // From the fix's time to now with the kept IMU values.
  if (!s.inside) {
    at(s.k).x = s.x;
    at(s.k).P = s.P;
    return;
  }
  propagate(s.x, s.P, at(s.k + 1).gyro, at(s.k + 1).accel, at(s.k + 1).t - t_m);
  at(s.k + 1).x = s.x;
  at(s.k + 1).P = s.P;
  for (size_t j = s.k + 2; j < size_; ++j) {
    propagate(s.x, s.P, at(j).gyro, at(j).accel, at(j).dt);
    at(j).x = s.x;
    at(j).P = s.P;
  }
}

}  // namespace nav
