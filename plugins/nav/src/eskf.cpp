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
    : options_(options), ins_(options.ins), beta_(1.0 / options.accel_bias_tau_s),
      history_(static_cast<size_t>(std::ceil(options.history_s * 100)) + 8) {}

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
  const double sa = fix.q_n_b ? options_.init_sigma_att : 0.1;
  P.block<3, 3>(6, 6).diagonal().setConstant(sa * sa);
  P.block<3, 3>(9, 9).diagonal().setConstant(options_.init_sigma_bias * options_.init_sigma_bias);
}

Eskf::Outcome Eskf::update(const VisionFix& fix) {
  if (!std::isfinite(fix.t) || !fix.p_n.allFinite() || !fix.cov_p.allFinite() ||
      (fix.q_n_b && (!fix.q_n_b->coeffs().allFinite() || !fix.cov_att.allFinite())))
    return Outcome::kInvalid;
  if (!size_) return Outcome::kNoImu;
  const double t_m = options_.delay_compensation ? std::min(fix.t, time()) : time();
  if (t_m < at(0).t) return Outcome::kTooOld;

  // The state at the fix's time: the last step at or before it, propagated the
  // rest of the way with the IMU values of the step that spans it.
  size_t k = size_ - 1;
  while (k > 0 && at(k).t > t_m) --k;
  InsState x = at(k).x;
  Matrix12 P = at(k).P;
  const bool inside = k + 1 < size_;
  if (inside && valid_) propagate(x, P, at(k + 1).gyro, at(k + 1).accel, t_m - at(k).t);

  Outcome outcome;
  if (!valid_) {
    initialise(x, P, fix);
    valid_ = true;
    outcome = Outcome::kInitialised;
  } else {
    const bool with_attitude = options_.fuse_attitude && fix.q_n_b.has_value();
    const int m = with_attitude ? 6 : 3;
    // Three or six rows: sized at run time, stored in place (no allocation).
    using Rows = Eigen::Matrix<double, Eigen::Dynamic, 12, 0, 6, 12>;
    using Square = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
    Rows H = Rows::Zero(m, 12);
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> y(m);
    Square R = Square::Zero(m, m);
    H.block<3, 3>(0, 0).setIdentity();
    y.head<3>() = fix.p_n - x.r;
    R.block<3, 3>(0, 0) = fix.cov_p + Eigen::Matrix3d::Identity() * options_.min_sigma_p * options_.min_sigma_p;
    if (with_attitude) {
      H.block<3, 3>(3, 6).setIdentity();
      y.tail<3>() = small_rotation(*fix.q_n_b * x.q.conjugate());
      R.block<3, 3>(3, 3) = fix.cov_att + Eigen::Matrix3d::Identity() * options_.min_sigma_att * options_.min_sigma_att;
    }
    const Square S = H * P * H.transpose() + R;
    Eigen::LLT<Square> llt(S);
    if (llt.info() != Eigen::Success) return Outcome::kInvalid;
    last_nis_ = y.dot(llt.solve(y));
    const double nis_position = y.head<3>().dot(S.block<3, 3>(0, 0).llt().solve(y.head<3>()));
    const double blackout = t_m - last_update_t_;
    bool consistent = true;
    if (blackout < options_.t_lim1_s) {
      const bool paper_ok = y.head<3>().norm() < options_.delta_max_m;
      const bool chi2_ok = with_attitude ? last_nis_ < options_.chi2_pose : nis_position < options_.chi2_position;
      consistent = options_.gate == Gate::kPaper ? paper_ok
                   : options_.gate == Gate::kChiSquare ? chi2_ok
                                                       : paper_ok && chi2_ok;
    }
    if (!consistent) {
      ++rejected_;
      return Outcome::kRejected;
    }
    const Eigen::Matrix<double, 12, Eigen::Dynamic, 0, 12, 6> K =
        P * H.transpose() * llt.solve(Square::Identity(m, m));
    const Vector12 dx = K * y;
    const Matrix12 IKH = Matrix12::Identity() - K * H;
    P = IKH * P * IKH.transpose() + K * R * K.transpose();  // Joseph form
    // Feedback: correct the INS and reset the error state to zero.
    x.r += dx.segment<3>(0);
    x.v += dx.segment<3>(3);
    x.q = (rotation_vector_to_quaternion(dx.segment<3>(6)) * x.q).normalized();
    x.accel_bias += dx.segment<3>(9);
    ++accepted_;
    outcome = Outcome::kAccepted;
  }
  last_update_t_ = t_m;

  // Re-propagate from the fix's time to now with the kept IMU values.
  if (inside) {
    propagate(x, P, at(k + 1).gyro, at(k + 1).accel, at(k + 1).t - t_m);
    at(k + 1).x = x;
    at(k + 1).P = P;
    for (size_t j = k + 2; j < size_; ++j) {
      propagate(x, P, at(j).gyro, at(j).accel, at(j).dt);
      at(j).x = x;
      at(j).P = P;
    }
  } else {
    at(k).x = x;
    at(k).P = P;
  }
  return outcome;
}

}  // namespace nav
