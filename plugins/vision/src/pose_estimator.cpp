#include <vision/pose_estimator.hpp>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <cmath>
#include <memory>
#include <vector>

namespace landing::vision {
namespace {

constexpr double kSmoothing = 1e-6;  // [px⁴] under the √ of l_a, l_b (see conic_features)

Eigen::Matrix3d rotation_from_rvec(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  if (angle < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, r / angle).toRotationMatrix();
}

/// Residuals of one circle for equation 3, whitened by σ.
template <int kN>
struct CircleCost {
  CircleCost(const Eigen::Matrix3d& K, const CircleObservation& o) : o_(o) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) k_[3 * i + j] = K(i, j);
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

  template <class T>
  bool features(const T* rvec, const T* t, T* out) const {
    T R[9];
    ceres::AngleAxisToRotationMatrix(rvec, ceres::RowMajorAdapter3x3(R));
    T H[9];
    for (int i = 0; i < 3; ++i) {
      H[3 * i + 0] = k_[3 * i] * R[0] + k_[3 * i + 1] * R[3] + k_[3 * i + 2] * R[6];
      H[3 * i + 1] = k_[3 * i] * R[1] + k_[3 * i + 1] * R[4] + k_[3 * i + 2] * R[7];
      H[3 * i + 2] = k_[3 * i] * t[0] + k_[3 * i + 1] * t[1] + k_[3 * i + 2] * t[2];
    }
    T C[9];
    project_circle(H, o_.center_p.x(), o_.center_p.y(), o_.radius, C);
    ConicFeatures<T> f;
    if (!conic_features(C, f, kSmoothing)) return false;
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

  template <class T>
  bool operator()(const T* rvec, const T* t, T* r) const {
    T f[kN];
    if (!features(rvec, t, f)) return false;
    for (int i = 0; i < kN; ++i)
      r[i] = (f[i] - T(m_[i])) / T(i < 2 ? o_.sigma_center : o_.sigma_axis);
    return true;
  }

  CircleObservation o_;
  double k_[9];
  double m_[kN];
};

template <int kN>
std::optional<PoseResult> solve(const Eigen::Matrix3d& K, std::span<const CircleObservation> obs,
                                const PadPose& initial, const PoseOptions& options) {
  if (static_cast<int>(obs.size()) * kN < 6) return std::nullopt;
  double rvec[3] = {initial.rvec.x(), initial.rvec.y(), initial.rvec.z()};
  double t[3] = {initial.t.x(), initial.t.y(), initial.t.z()};
  ceres::Problem::Options po;
  po.enable_fast_removal = false;
  po.disable_all_safety_checks = true;
  ceres::Problem problem(po);
  std::vector<const CircleCost<kN>*> costs;
  for (const CircleObservation& o : obs) {
    auto* functor = new CircleCost<kN>(K, o);
    costs.push_back(functor);
    auto* cost = new ceres::AutoDiffCostFunction<CircleCost<kN>, kN, 3, 3>(functor);
    ceres::LossFunction* loss = options.huber > 0 ? new ceres::HuberLoss(options.huber) : nullptr;
    problem.AddResidualBlock(cost, loss, rvec, t);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  // Far below the noise: a relative cost change of 1e-9 moves the pose by
  // ~1e-5 of its σ.
  so.function_tolerance = 1e-9;
  so.gradient_tolerance = 1e-12;
  so.parameter_tolerance = 1e-10;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable() || !std::isfinite(summary.final_cost)) return std::nullopt;

  // Keep the rotation angle in [0, π]: the same rotation, and the covariance
  // below is evaluated at the reported parameters.
  Eigen::Vector3d rv(rvec[0], rvec[1], rvec[2]);
  const double angle = rv.norm();
  if (angle > M_PI) {
    rv *= (angle - 2 * M_PI) / angle;
    for (int i = 0; i < 3; ++i) rvec[i] = rv[i];
  }

  PoseResult result;
  result.pose.rvec = rv;
  result.pose.t = Eigen::Vector3d(t[0], t[1], t[2]);
  result.iterations = static_cast<int>(summary.iterations.size());
  result.residuals = static_cast<int>(obs.size()) * kN;

  ceres::Problem::EvaluateOptions eo;
  eo.apply_loss_function = true;
  double cost = 0;
  std::vector<double> residuals;
  ceres::CRSMatrix J;
  if (!problem.Evaluate(eo, &cost, &residuals, nullptr, &J)) return std::nullopt;
  result.cost = cost;
  Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
  for (int row = 0; row < J.num_rows; ++row) {
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    for (int k = J.rows[row]; k < J.rows[row + 1]; ++k) g[J.cols[k]] = J.values[k];
    JtJ += g * g.transpose();
  }
  // Parameter blocks are ordered as added: rvec (0..2), t (3..5).
  const Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(JtJ);
  if (!lu.isInvertible()) return std::nullopt;
  result.covariance = lu.inverse();
  result.covariance = 0.5 * (result.covariance + result.covariance.transpose());

  double sum_px = 0, sum_w = 0;
  for (const CircleCost<kN>* c : costs) {
    double f[kN];
    if (!c->features(rvec, t, f)) return std::nullopt;
    for (int i = 0; i < kN; ++i) {
      const double d = f[i] - c->m_[i];
      const double s = i < 2 ? c->o_.sigma_center : c->o_.sigma_axis;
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
