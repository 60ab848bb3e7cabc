#pragma once
// sim.vision_pose: a stand-in for the whole vision system, from the truth.

#include <landing/angles.hpp>
#include <landing/messages.hpp>

#include <alight/alight.hpp>

#include <cmath>
#include <random>

namespace sim {

/// The vehicle pose as a vision system would measure it, made from the TRUE
/// pose plus seeded noise that grows with the distance to the pad, and blind
/// where a camera would be (too far, too close). No camera, no image processing:
/// it lets the filter and the controller fly closed-loop at thousands of times
/// real time, and isolates them from the vision system in tests. Give it the
/// vision system's latency with sim_latency_ms.
/// Inputs: truth (VehicleTruth, latest). Outputs: pose (VisionPose, stamped at the
/// measurement time).
/// Graph:  <stage name="vision" type="sim.vision_pose" rate_hz="20" sim_latency_ms="110"/>
class VisionPoseStage final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    truth_ = spec.input<landing::VehicleTruth>("truth").doc("the true state (this stage cheats)");
    pose_ = spec.output<landing::VisionPose>("pose").doc("noisy pose, as vision would measure it");
    spec.param("sigma_m", &sigma0_).at_least(0).unit("m").doc("position noise σ at the pad");
    spec.param("sigma_per_m", &sigma_per_m_)
        .at_least(0)
        .unit("m/m")
        .doc("growth of σ with distance");
    spec.param("sigma_att_deg", &sigma_att_).at_least(0).unit("deg").doc("attitude noise σ");
    spec.param("max_range_m", &max_range_).at_least(0).unit("m").doc("blind beyond this distance");
    spec.param("min_height_m", &min_height_)
        .at_least(0)
        .unit("m")
        .doc("blind below this height of the body origin (the paper's last 50 cm)");
  }

  alight::Status process(alight::Context& ctx) override {
    const landing::VehicleTruth* t = truth_.latest();
    if (!t) return alight::Status::ok();
    const double range = t->p_n.norm(), height = -t->p_n.z();
    if (range > max_range_ || height < min_height_) return alight::Status::ok();
    const double sigma = sigma0_ + sigma_per_m_ * range;
    const double sigma_att = sigma_att_ * landing::kDeg;
    landing::VisionPose p;
    p.header.stamp = t->header.stamp;
    p.valid = true;
    p.p_n = t->p_n + Eigen::Vector3d(n_(ctx.rng()), n_(ctx.rng()), n_(ctx.rng())) * sigma;
    const Eigen::Vector3d e(n_(ctx.rng()) * sigma_att, n_(ctx.rng()) * sigma_att, n_(ctx.rng()) * sigma_att);
    p.q_n_b = (Eigen::Quaterniond(Eigen::AngleAxisd(e.norm(), e.norm() > 0 ? Eigen::Vector3d(e / e.norm()) : Eigen::Vector3d::UnitX())) * t->q_n_b).normalized();
    p.cov_p = Eigen::Matrix3d::Identity() * sigma * sigma;
    p.cov_att = Eigen::Matrix3d::Identity() * sigma_att * sigma_att;
    pose_.send(std::move(p));
    return alight::Status::ok();
  }

 private:
  alight::Input<landing::VehicleTruth> truth_;
  alight::Output<landing::VisionPose> pose_;
  double sigma0_ = 0.005;
  double sigma_per_m_ = 0.002;
  double sigma_att_ = 0.3;
  double max_range_ = 30.0;
  double min_height_ = 1.2;
  std::normal_distribution<double> n_{0.0, 1.0};
};

}  // namespace sim
