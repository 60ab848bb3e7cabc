#include <vision/pose_estimator.hpp>

#include <ceres/jet.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace landing::vision {
namespace {

constexpr double kSmoothing = 1e-6;  // [px⁴] under the √ of l_a, l_b (see conic_features)

Eigen::Matrix3d rotation_from_rvec(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  if (angle < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, r / angle).toRotationMatrix();
}

/// Rodrigues' formula, row-major R = cos θ I + sin θ [w]× + (1 − cos θ) w wᵀ
/// for rvec = θ w; near θ = 0 its first order, I + [rvec]×, whose derivative
/// stays finite (that of θ = √(r·r) does not).
template <class T>
void rotation_matrix(const T* r, T* R) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T theta2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
  if (theta2 > T(std::numeric_limits<double>::epsilon())) {
    const T theta = sqrt(theta2);
    const T w[3] = {r[0] / theta, r[1] / theta, r[2] / theta};
    const T c = cos(theta), s = sin(theta), k = T(1) - c;
    R[0] = c + k * w[0] * w[0];
    R[1] = k * w[0] * w[1] - s * w[2];
    R[2] = k * w[0] * w[2] + s * w[1];
    R[3] = k * w[1] * w[0] + s * w[2];
    R[4] = c + k * w[1] * w[1];
    R[5] = k * w[1] * w[2] - s * w[0];
    R[6] = k * w[2] * w[0] - s * w[1];
    R[7] = k * w[2] * w[1] + s * w[0];
    R[8] = c + k * w[2] * w[2];
  } else {
    R[0] = T(1);
    R[1] = -r[2];
    R[2] = r[1];
    R[3] = r[2];
    R[4] = T(1);
    R[5] = -r[0];
    R[6] = -r[1];
    R[7] = r[0];
    R[8] = T(1);
  }
}

/// adj(H) of the plane homography H = K [r₁ r₂ t] of pose x = (rvec, t)
/// (K row-major in k).
template <class T>
void plane_adjugate(const double* k, const T* x, T* J) {
  T R[9];
  rotation_matrix(x, R);
  const T* t = x + 3;
  T H[9];
  for (int i = 0; i < 3; ++i) {
    H[3 * i + 0] = k[3 * i] * R[0] + k[3 * i + 1] * R[3] + k[3 * i + 2] * R[6];
    H[3 * i + 1] = k[3 * i] * R[1] + k[3 * i + 1] * R[4] + k[3 * i + 2] * R[7];
    H[3 * i + 2] = k[3 * i] * t[0] + k[3 * i + 1] * t[1] + k[3 * i + 2] * t[2];
  }
  adjugate(H, J);
}

/// Residuals of one circle for equation 3, whitened by σ.
template <int kN>
struct CircleCost {
  explicit CircleCost(const CircleObservation& o) : o_(o) {
    const Eigen::Matrix2d S = o.measured.shape();
    m_[0] = o.measured.center.x();
    m_[1] = o.measured.center.y();
    if constexpr (kN == 4) {
      // Through the same smoothed formula as the prediction, so that exact
      // ellipses give zero residuals.
      const Eigen::Matrix3d C = conic_from_ellipse(o.measured);
      double c[9];
      for (int i = 0; i < 9; ++i) c[i] = C(i / 3, i % 3);
      ConicFeatures<double> f;
      const bool ok = conic_features(c, f, kSmoothing);
      m_[2] = ok ? f.la : o.measured.a;
      m_[3] = ok ? f.lb : o.measured.b;
    } else {
      m_[2] = S(0, 0);
      m_[3] = std::sqrt(2.0) * S(0, 1);
      m_[4] = S(1, 1);
    }
  }

  /// The predicted features given the adjugate of the pose's plane homography
  /// (plane_adjugate(): the same for every circle of a pose).
  template <class T>
  bool features_from(const T* J, T* out) const {
    T C[9];
    project_circle_adjugate(J, o_.center_p.x(), o_.center_p.y(), o_.radius, C);
    ConicFeatures<T> f;
    if (!conic_features(C, f, kSmoothing, kN == 4)) return false;  // (kN = 5: shape only)
    out[0] = f.u;
    out[1] = f.v;
    if constexpr (kN == 4) {
      out[2] = f.la;
      out[3] = f.lb;
    } else {
      out[2] = f.s11;
      out[3] = T(std::sqrt(2.0)) * f.s12;
      out[4] = f.s22;
    }
    return true;
  }

  /// The whitened residuals given the pose's plane_adjugate().
  template <class T>
  bool residuals_from(const T* J, T* r) const {
    T f[kN];
    if (!features_from(J, f)) return false;
    for (int i = 0; i < kN; ++i) r[i] = (f[i] - T(m_[i])) / T(i < 2 ? o_.sigma_center : o_.sigma_axis);
    return true;
  }

  CircleObservation o_;
  double m_[kN];
};

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Jacobian = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;

/// The robustified least-squares problem of equation 3 over x = (rvec, t):
/// cost ½ Σ_c ρ(‖r_c‖²) over the circles' whitened residual blocks r_c, with
/// the Huber loss ρ of scale δ (ρ(s) = s up to δ², 2δ√s − δ² beyond; none
/// for δ = 0).
template <int kN>
class PoseProblem {
 public:
  PoseProblem(const Eigen::Matrix3d& K, std::span<const CircleObservation> obs, double huber)
      : huber_(huber) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) k_[3 * i + j] = K(i, j);
    costs_.reserve(obs.size());
    for (const CircleObservation& o : obs) costs_.emplace_back(o);
  }
  /// K, row-major.
  const double* k() const { return k_; }
  int residuals() const { return static_cast<int>(costs_.size()) * kN; }
  const std::vector<CircleCost<kN>>& costs() const { return costs_; }

  /// The cost at x and, with J, the residuals and Jacobian as the loss
  /// reweights them: √ρ′ r_c and √ρ′ ∂r_c/∂x (ρ″ ≤ 0 for the Huber loss, so
  /// that this is Triggs' correction whole), with which the Gauss–Newton
  /// model of the cost is ½‖r + J δ‖². False where a circle has no image.
  bool evaluate(const Vector6& x, double& cost, Eigen::VectorXd* r, Jacobian* J) const {
    using Jet = ceres::Jet<double, 6>;
    cost = 0;
    Jet xj[6];
    if (J) {
      for (int i = 0; i < 6; ++i) xj[i] = Jet(x[i], i);
      r->resize(residuals());
      J->resize(residuals(), 6);
    }
    // The plane homography's adjugate, once for all circles.
    double adj[9];
    Jet adj_j[9];
    if (J)
      plane_adjugate(k_, xj, adj_j);
    else
      plane_adjugate(k_, x.data(), adj);
    for (size_t c = 0; c < costs_.size(); ++c) {
      double rc[kN];
      Jet rj[kN];
      if (J) {
        if (!costs_[c].residuals_from(adj_j, rj)) return false;
        for (int i = 0; i < kN; ++i) rc[i] = rj[i].a;
      } else if (!costs_[c].residuals_from(adj, rc)) {
        return false;
      }
      double s = 0;
      for (int i = 0; i < kN; ++i) s += rc[i] * rc[i];
      if (!std::isfinite(s)) return false;
      double rho = s, scale = 1;
      if (huber_ > 0 && s > huber_ * huber_) {
        const double root = std::sqrt(s);
        rho = 2 * huber_ * root - huber_ * huber_;
        scale = std::sqrt(huber_ / root);
      }
      cost += 0.5 * rho;
      if (!J) continue;
      for (int i = 0; i < kN; ++i) {
        const int row = static_cast<int>(c) * kN + i;
        (*r)[row] = scale * rc[i];
        J->row(row) = scale * rj[i].v.transpose();
      }
    }
    return true;
  }

 private:
  std::vector<CircleCost<kN>> costs_;
  double k_[9];
  double huber_;
};

/// Levenberg–Marquardt (Madsen, Nielsen and Tingleff, "Methods for non-linear
/// least squares problems", 2004, §3.2): the damped Gauss–Newton step
/// (JᵀJ + μ diag(JᵀJ)) δ = −Jᵀr, accepted when the cost falls by at least a
/// thousandth of what the model predicts, the damping then relaxed by
/// max(⅓, 1 − (2ϱ − 1)³) and otherwise raised by factors 2, 4, 8, …
/// Returns the iterations (the start and each step tried, as Ceres counts
/// them), or −1 where the start has no cost; `cost` and `JtJ` are those at x.
template <int kN>
int levenberg_marquardt(const PoseProblem<kN>& problem, Vector6& x, int max_iterations,
                        double& cost, Matrix6& JtJ) {
  // Far below the noise: the cost (½ χ², about half the residuals) falling by
  // a relative 1e-7 moves the pose by ~0.003 of its σ. (1e-9 took 5.1
  // iterations a frame in the main job, this 4.4, with the same accuracy.)
  constexpr double kFunctionTolerance = 1e-7, kGradientTolerance = 1e-12,
                   kParameterTolerance = 1e-10, kMinRelativeDecrease = 1e-3;
  Eigen::VectorXd r;
  Jacobian J;
  if (!problem.evaluate(x, cost, &r, &J)) return -1;
  JtJ = J.transpose().lazyProduct(J);  // (tall and thin: no blocked kernel)
  Vector6 g = J.transpose() * r;
  double mu = 1e-4, raise = 2;
  int iterations = 1;
  for (; iterations < max_iterations; ++iterations) {
    if (g.lpNorm<Eigen::Infinity>() <= kGradientTolerance) break;
    Matrix6 A = JtJ;
    for (int i = 0; i < 6; ++i) A(i, i) += mu * std::clamp(JtJ(i, i), 1e-6, 1e32);
    const Vector6 step = A.ldlt().solve(-g);
    if (!step.allFinite()) break;
    if (step.norm() <= kParameterTolerance * (x.norm() + kParameterTolerance)) break;
    const double predicted = -(g.dot(step) + 0.5 * step.dot(JtJ * step));
    const Vector6 trial = x + step;
    double trial_cost = 0;
    const bool valid = problem.evaluate(trial, trial_cost, nullptr, nullptr);
    const double ratio = valid && predicted > 0 ? (cost - trial_cost) / predicted : -1;
    if (ratio < kMinRelativeDecrease) {
      mu *= raise;
      raise *= 2;
      if (mu > 1e32) break;
      continue;
    }
    const bool converged = cost - trial_cost <= kFunctionTolerance * cost;
    x = trial;
    if (!problem.evaluate(x, cost, &r, &J)) return -1;  // valid a moment ago
    JtJ = J.transpose().lazyProduct(J);
    g = J.transpose() * r;
    if (converged) {
      ++iterations;
      break;
    }
    mu = std::max(mu * std::max(1.0 / 3, 1 - std::pow(2 * ratio - 1, 3)), 1e-16);
    raise = 2;
  }
  return iterations;
}

template <int kN>
std::optional<PoseResult> solve(const Eigen::Matrix3d& K, std::span<const CircleObservation> obs,
                                const PadPose& initial, const PoseOptions& options) {
  if (static_cast<int>(obs.size()) * kN < 6) return std::nullopt;
  const PoseProblem<kN> problem(K, obs, options.huber);
  Vector6 x;
  x << initial.rvec, initial.t;
  double cost = 0;
  Matrix6 JtJ;
  const int iterations = levenberg_marquardt(problem, x, options.max_iterations, cost, JtJ);
  if (iterations < 0) return std::nullopt;

  // Keep the rotation angle in [0, π]: the same rotation, and the covariance
  // below is evaluated at the reported parameters (again where they changed).
  Eigen::Vector3d rv = x.head<3>();
  const double angle = rv.norm();
  if (angle > std::numbers::pi) {
    rv *= (angle - 2 * std::numbers::pi) / angle;
    x.head<3>() = rv;
    Eigen::VectorXd r;
    Jacobian J;
    if (!problem.evaluate(x, cost, &r, &J)) return std::nullopt;
    JtJ = J.transpose().lazyProduct(J);
  }

  PoseResult result;
  result.pose.rvec = rv;
  result.pose.t = x.tail<3>();
  result.iterations = iterations;
  result.residuals = problem.residuals();

  result.cost = cost;
  const Eigen::FullPivLU<Matrix6> lu(JtJ);
  if (!lu.isInvertible()) return std::nullopt;
  result.covariance = lu.inverse();
  result.covariance = 0.5 * (result.covariance + result.covariance.transpose());

  double sum_px = 0, sum_w = 0;
  double adj[9];
  plane_adjugate(problem.k(), x.data(), adj);
  for (const CircleCost<kN>& c : problem.costs()) {
    double f[kN];
    if (!c.features_from(adj, f)) return std::nullopt;
    for (int i = 0; i < kN; ++i) {
      const double d = f[i] - c.m_[i];
      const double s = i < 2 ? c.o_.sigma_center : c.o_.sigma_axis;
      sum_px += d * d;
      sum_w += d * d / (s * s);
    }
  }
  result.rms_px = std::sqrt(sum_px / result.residuals);
  result.rms_whitened = std::sqrt(sum_w / result.residuals);
  return result;
}

}  // namespace

Eigen::Matrix3d PadPose::R() const {
  return rotation_from_rvec(rvec);
}

PadPose PadPose::from(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  const Eigen::AngleAxisd aa(R);
  PadPose p;
  p.rvec = aa.angle() * aa.axis();
  p.t = t;
  return p;
}

Eigen::Matrix3d plane_homography(const Eigen::Matrix3d& K, const PadPose& pose) {
  const Eigen::Matrix3d R = pose.R();
  Eigen::Matrix3d M;
  M.col(0) = R.col(0);
  M.col(1) = R.col(1);
  M.col(2) = pose.t;
  return K * M;
}

std::optional<Ellipse> predict_ellipse(const Eigen::Matrix3d& K, const PadPose& pose,
                                       const Eigen::Vector2d& c, double radius) {
  const Eigen::Matrix3d R = pose.R();
  // The whole circle in front of the camera: the nearest depth of its points.
  const Eigen::Vector3d center = R * Eigen::Vector3d(c.x(), c.y(), 0) + pose.t;
  const double spread = radius * std::hypot(R(2, 0), R(2, 1));
  if (center.z() - spread <= 1e-6) return std::nullopt;
  const Eigen::Matrix3d H = plane_homography(K, pose);
  double h[9], C[9];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) h[3 * i + j] = H(i, j);
  project_circle(h, c.x(), c.y(), radius, C);
  Eigen::Matrix3d Cm;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Cm(i, j) = C[3 * i + j];
  return ellipse_from_conic(Cm);
}

std::optional<PadPose> coarse_pose(const Eigen::Matrix3d& K,
                                   std::span<const CircleObservation> obs) {
  if (obs.size() < 3) return std::nullopt;
  const double f = std::sqrt(K(0, 0) * K(1, 1));
  const Eigen::Matrix3d Ki = K.inverse();
  std::vector<Eigen::Vector3d> X, P;
  for (const CircleObservation& o : obs) {
    const Eigen::Vector3d ray =
        (Ki * Eigen::Vector3d(o.measured.center.x(), o.measured.center.y(), 1)).normalized();
    X.push_back(ray * (f * o.radius / o.measured.a));
    P.emplace_back(o.center_p.x(), o.center_p.y(), 0);
  }
  Eigen::Vector3d xm = Eigen::Vector3d::Zero(), pm = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < X.size(); ++i) {
    xm += X[i];
    pm += P[i];
  }
  xm /= static_cast<double>(X.size());
  pm /= static_cast<double>(P.size());
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < X.size(); ++i) S += (X[i] - xm) * (P[i] - pm).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  if (svd.singularValues()[1] <= 1e-12 * std::max(1.0, svd.singularValues()[0]))
    return std::nullopt;
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  const Eigen::Matrix3d R = svd.matrixU() * D * svd.matrixV().transpose();
  const Eigen::Vector3d t = xm - R * pm;
  if (!R.allFinite() || !t.allFinite() || t.z() <= 0) return std::nullopt;
  return PadPose::from(R, t);
}

PadPose mirrored_tilt(const PadPose& pose) {
  const Eigen::Matrix3d R = pose.R();
  const Eigen::Vector3d s = pose.t.normalized();
  const Eigen::Vector3d n = R.col(2);
  const Eigen::Vector3d n2 = 2 * n.dot(s) * s - n;
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(n, n2);
  return PadPose::from(q.toRotationMatrix() * R, pose.t);
}

std::optional<PoseResult> refine_pose(const Eigen::Matrix3d& K,
                                      std::span<const CircleObservation> observations,
                                      const PadPose& initial, const PoseOptions& options) {
  if (options.residuals == PoseResiduals::kPaper)
    return solve<4>(K, observations, initial, options);
  return solve<5>(K, observations, initial, options);
}

}  // namespace landing::vision
