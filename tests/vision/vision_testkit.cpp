// TEST ONLY: stages that drive the vision, exposure and PTU stages through
// the framework: a scene that renders synthetic frames of the pad from a
// known vehicle pose (answering exposure and PTU commands), and sinks that
// check what comes back.

#include "synthetic_image.hpp"

#include <landing/frames.hpp>
#include <landing/messages.hpp>

#include <alight/alight.hpp>

#include <cmath>
#include <cstdio>
#include <deque>
#include <numbers>
#include <optional>

namespace vision_testkit {

using namespace landing;

/// A vehicle circling the pad at `distance_m` and `elevation`, its camera on a
/// PTU. Runs at the PTU's rate; every `frame_every`-th run it also renders a
/// frame (stamped with the middle of its exposure, between PTU samples).
/// Optional inputs close the loops: exposure (ExposureCommand) sets shutter and
/// gain, which scale the scene's brightness; ptu_command (PtuCommand) moves the
/// unit at up to `ptu_rate` rad/s. Without ptu_command the unit tracks the pad
/// exactly, plus a slow nod of `nod` rad.
/// Outputs: image (Image), ptu (PtuState), truth (VehicleTruth, at image stamps).
class Scene final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    exposure_ = spec.input<ExposureCommand>("exposure").optional();
    command_ = spec.input<PtuCommand>("ptu_command").optional();
    image_ = spec.output<Image>("image");
    ptu_ = spec.output<PtuState>("ptu");
    truth_ = spec.output<VehicleTruth>("truth");
    camera_file_ = spec.param<std::string>("camera_file", "");
    distance_ = spec.param<double>("distance_m", 8.0).range(0.5, 100);
    elevation_ = spec.param<double>("elevation", 1.0).range(0.1, std::numbers::pi / 2);
    orbit_rate_ = spec.param<double>("orbit_rate", 0.2).range(-10, 10).unit("rad/s");
    nod_ = spec.param<double>("nod", 0.02).range(0, 1).unit("rad");
    frame_every_ = spec.param<int>("frame_every", 4).range(1, 1000);
    shutter_ =
        spec.param<double>("shutter_s", 0.004).range(1e-6, 1).unit("s").doc("initial shutter");
    ptu_rate_ = spec.param<double>("ptu_rate", 5.0).range(0, 100).unit("rad/s");
    ptu_offset_ =
        spec.param<double>("ptu_offset", 0.0).range(-1, 1).unit("rad").doc("initial pan error");
    offset_ = spec.param<std::vector<double>>("camera_offset_m", std::vector<double>{0.3, 0.0, 0.5})
                  .size(3);
  }

  alight::Status start(alight::Context& ctx) override {
    std::string error;
    auto cam = CameraModel::load(ctx.resolve_path(*camera_file_), error);
    if (!cam) return alight::Status::error(error);
    camera_ = *cam;
    shutter_s_ = *shutter_;
    return alight::Status::ok();
  }

  alight::Status process(alight::Context& ctx) override {
    const double t = ctx.release_time().seconds();
    const double dt = 0.01;
    if (auto e = exposure_.connected() ? exposure_.latest() : nullptr) {
      shutter_s_ = e->shutter_s;
      gain_ = e->gain;
    }
    // Vehicle: on the orbit, heading to the pad, gently rolling and pitching.
    VehicleTruth v;
    const double az = *orbit_rate_ * t;
    const double d = *distance_, el = *elevation_;
    const Eigen::Vector3d p_p(d * std::cos(el) * std::cos(az), d * std::cos(el) * std::sin(az),
                              d * std::sin(el));
    v.p_n = R_n_p() * p_p;
    const double yaw = std::atan2(-v.p_n.y(), -v.p_n.x());
    v.q_n_b = q_from_euler({0.03 * std::sin(1.3 * t), 0.02 * std::cos(0.9 * t), yaw});
    const Eigen::Matrix3d R_n_b = v.q_n_b.toRotationMatrix();
    const Eigen::Vector3d offset((*offset_)[0], (*offset_)[1], (*offset_)[2]);
    // Where the PTU must point for the pad to be in the middle.
    const Eigen::Vector3d to_pad_b = R_n_b.transpose() * (-(v.p_n + R_n_b * offset));
    const double want_pan = std::atan2(to_pad_b.y(), to_pad_b.x());
    const double want_tilt = std::atan2(to_pad_b.z(), std::hypot(to_pad_b.x(), to_pad_b.y()));
    if (!pan_) {
      pan_ = want_pan + *ptu_offset_;
      tilt_ = want_tilt;
    }
    double pan_rate = 0, tilt_rate = 0;
    if (command_.connected()) {
      if (const PtuCommand* c = command_.latest()) {
        const double max = *ptu_rate_ * dt;
        const double dp =
            std::clamp(std::remainder(c->pan_rad - *pan_, 2 * std::numbers::pi), -max, max);
        const double dtl = std::clamp(c->tilt_rad - tilt_, -max, max);
        pan_ = *pan_ + dp;
        tilt_ += dtl;
        pan_rate = dp / dt;
        tilt_rate = dtl / dt;
      }
    } else {
      const double nod = *nod_ * std::sin(2.0 * t);
      pan_rate = (want_pan + nod - *pan_) / dt;
      pan_ = want_pan + nod;
      tilt_rate = (want_tilt - nod - tilt_) / dt;
      tilt_ = want_tilt - nod;
    }
    PtuState s;
    s.header.stamp = ctx.release_time();
    s.pan_rad = *pan_;
    s.tilt_rad = tilt_;
    s.pan_rate_rad_s = pan_rate;
    s.tilt_rate_rad_s = tilt_rate;
    ptu_.send(std::move(s));
    history_.push_back({t, *pan_, tilt_, v});
    if (history_.size() > 4) history_.pop_front();

    if (ctx.run_index() % static_cast<uint64_t>(*frame_every_) != 0 || history_.size() < 2)
      return alight::Status::ok();
    // The exposure's middle: halfway between the last two PTU samples.
    const Sample& a = history_[history_.size() - 2];
    const Sample& b = history_.back();
    const double te = 0.5 * (a.t + b.t);
    VehicleTruth vt = a.vehicle;
    vt.p_n = 0.5 * (a.vehicle.p_n + b.vehicle.p_n);
    vt.q_n_b = a.vehicle.q_n_b.slerp(0.5, b.vehicle.q_n_b);
    vt.header.stamp = alight::Time::from_seconds(te);
    const double pan = 0.5 * (a.pan + b.pan), tilt = 0.5 * (a.tilt + b.tilt);
    const Eigen::Matrix3d Rnb = vt.q_n_b.toRotationMatrix();
    const Eigen::Matrix3d R_n_c = Rnb * R_b_c(pan, tilt);
    const Eigen::Vector3d p_n_cam = vt.p_n + Rnb * offset;
    const Eigen::Matrix3d R_c_p = R_n_c.transpose() * R_n_p();
    const synth::PadPose pose =
        synth::PadPose::from(R_c_p, -R_c_p * (R_n_p().transpose() * p_n_cam));
    synth::Scene scene;
    const double brightness = shutter_s_ * gain_ / 0.004;
    scene.white = std::min(255.0, 200 * brightness);
    scene.black = std::min(255.0, 25 * brightness);
    scene.ground = std::min(255.0, 90 * brightness);
    scene.seed = ctx.seed() + ctx.run_index();
    const cv::Mat img = synth::render(camera_, synth::default_pad(), pose, scene);
    Image out;
    out.header.stamp = vt.header.stamp;
    out.width = img.cols;
    out.height = img.rows;
    out.pixels.assign(img.datastart, img.dataend);
    out.shutter_s = shutter_s_;
    out.gain = gain_;
    out.frame = frames_++;
    image_.send(std::move(out));
    truth_.send(std::move(vt));
    return alight::Status::ok();
  }

 private:
  struct Sample {
    double t, pan, tilt;
    VehicleTruth vehicle;
  };
  alight::Input<ExposureCommand> exposure_;
  alight::Input<PtuCommand> command_;
  alight::Output<Image> image_;
  alight::Output<PtuState> ptu_;
  alight::Output<VehicleTruth> truth_;
  alight::Param<std::string> camera_file_;
  alight::Param<double> distance_, elevation_, orbit_rate_, nod_, shutter_, ptu_rate_, ptu_offset_;
  alight::Param<int> frame_every_;
  alight::Param<std::vector<double>> offset_;
  CameraModel camera_;
  std::deque<Sample> history_;
  std::optional<double> pan_;
  double tilt_ = 0, shutter_s_ = 0.004, gain_ = 1;
  uint64_t frames_ = 0;
};

/// Counts detections; reports the last one's levels.
class DetectionSink final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override { in_ = spec.input<PadDetection>("detection"); }
  alight::Status start(alight::Context& ctx) override {
    name_ = ctx.stage_name();
    return alight::Status::ok();
  }
  alight::Status process(alight::Context&) override {
    while (alight::Ref<PadDetection> d = in_.pop()) {
      ++count_;
      found_ += d->found;
      last_ = *d;
      if (d->found) last_center_offset_ = (d->center_px - Eigen::Vector2d(191.5, 143.5)).norm();
    }
    return alight::Status::ok();
  }
  void report(alight::Report& r) const override {
    char json[512];
    std::snprintf(
        json, sizeof json,
        R"({"count":%llu,"found":%llu,"triplet":%d,"threshold":%.3f,"background":%.3f,"shutter_s":%.6g,"gain":%.6g,"center_offset_px":%.3f,"ellipses":%d})",
        static_cast<unsigned long long>(count_), static_cast<unsigned long long>(found_),
        last_.triplet, last_.threshold, last_.background, last_.shutter_s, last_.gain,
        last_center_offset_, last_.ellipses);
    r.add_json(name_, json);
  }

 private:
  alight::Input<PadDetection> in_;
  std::string name_;
  uint64_t count_ = 0, found_ = 0;
  PadDetection last_;
  double last_center_offset_ = -1;  // of the pad centre from the image centre (384×288) [px]
};

/// Compares vision poses with the truth of the same stamp: errors and NEES.
class PoseCheck final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    pose_ = spec.input<VisionPose>("pose");
    truth_ = spec.input<VehicleTruth>("truth");
  }
  alight::Status start(alight::Context& ctx) override {
    name_ = ctx.stage_name();
    return alight::Status::ok();
  }
  alight::Status process(alight::Context&) override {
    while (alight::Ref<VehicleTruth> t = truth_.pop()) {
      truths_.push_back(t);
      if (truths_.size() > 64) truths_.pop_front();
    }
    while (alight::Ref<VisionPose> p = pose_.pop()) {
      ++poses_;
      if (!p->valid) continue;
      const VehicleTruth* truth = nullptr;
      for (const auto& t : truths_)
        if (t->header.stamp == p->header.stamp) truth = t.get();
      if (!truth) {
        ++unmatched_;
        continue;
      }
      ++valid_;
      const Eigen::Vector3d e = p->p_n - truth->p_n;
      max_position_error_ = std::max(max_position_error_, e.norm());
      const Eigen::AngleAxisd da(p->q_n_b.toRotationMatrix() *
                                 truth->q_n_b.toRotationMatrix().transpose());
      max_attitude_error_ = std::max(max_attitude_error_, da.angle());
      nees_sum_ += e.dot(p->cov_p.ldlt().solve(e));
      sigma_sum_ += std::sqrt(p->cov_p.trace());
    }
    return alight::Status::ok();
  }
  void report(alight::Report& r) const override {
    char json[512];
    const double n = std::max<double>(1, static_cast<double>(valid_));
    std::snprintf(
        json, sizeof json,
        R"({"poses":%llu,"valid":%llu,"unmatched":%llu,"max_position_error_m":%.6g,"max_attitude_error_rad":%.6g,"mean_nees":%.4g,"mean_sigma_m":%.4g})",
        static_cast<unsigned long long>(poses_), static_cast<unsigned long long>(valid_),
        static_cast<unsigned long long>(unmatched_), max_position_error_, max_attitude_error_,
        nees_sum_ / n, sigma_sum_ / n);
    r.add_json(name_, json);
  }

 private:
  alight::Input<VisionPose> pose_;
  alight::Input<VehicleTruth> truth_;
  std::deque<alight::Ref<VehicleTruth>> truths_;
  std::string name_;
  uint64_t poses_ = 0, valid_ = 0, unmatched_ = 0;
  double max_position_error_ = 0, max_attitude_error_ = 0, nees_sum_ = 0, sigma_sum_ = 0;
};

/// Records the last exposure and PTU commands.
class CommandSink final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    exposure_ = spec.input<ExposureCommand>("exposure").optional();
    ptu_ = spec.input<PtuCommand>("ptu").optional();
  }
  alight::Status start(alight::Context& ctx) override {
    name_ = ctx.stage_name();
    return alight::Status::ok();
  }
  alight::Status process(alight::Context&) override {
    if (exposure_.connected())
      while (auto e = exposure_.pop()) {
        ++exposures_;
        last_exposure_ = *e;
      }
    if (ptu_.connected())
      while (auto p = ptu_.pop()) {
        ++ptus_;
        last_ptu_ = *p;
      }
    return alight::Status::ok();
  }
  void report(alight::Report& r) const override {
    char json[384];
    std::snprintf(
        json, sizeof json,
        R"({"exposures":%llu,"shutter_s":%.6g,"gain":%.6g,"ptus":%llu,"pan":%.6g,"tilt":%.6g})",
        static_cast<unsigned long long>(exposures_), last_exposure_.shutter_s, last_exposure_.gain,
        static_cast<unsigned long long>(ptus_), last_ptu_.pan_rad, last_ptu_.tilt_rad);
    r.add_json(name_, json);
  }

 private:
  alight::Input<ExposureCommand> exposure_;
  alight::Input<PtuCommand> ptu_;
  std::string name_;
  uint64_t exposures_ = 0, ptus_ = 0;
  ExposureCommand last_exposure_;
  PtuCommand last_ptu_;
};

}  // namespace vision_testkit

ALIGHT_PLUGIN("vision_testkit", "1.0",
              ALIGHT_STAGE(vision_testkit::Scene, "vision_test.scene",
                           "synthetic frames of the pad from a known pose"),
              ALIGHT_STAGE(vision_testkit::DetectionSink, "vision_test.detection_sink",
                           "counts detections"),
              ALIGHT_STAGE(vision_testkit::PoseCheck, "vision_test.pose_check",
                           "vision poses against the truth"),
              ALIGHT_STAGE(vision_testkit::CommandSink, "vision_test.command_sink",
                           "records exposure and PTU commands"))
