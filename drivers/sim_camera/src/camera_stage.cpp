// The plugin `sim_camera`: the simulated pan/tilt camera stage and the commands
// `alight render` and `alight pad`.

#include <sim_camera/camera_pose.hpp>
#include <sim_camera/exposure_model.hpp>
#include <sim_camera/fast_random.hpp>
#include <sim_camera/helicopter_shadow.hpp>
#include <sim_camera/image_effects.hpp>
#include <sim_camera/motion_blur.hpp>
#include <sim_camera/pad_renderer.hpp>

#include <landing/angles.hpp>
#include <landing/camera_model.hpp>
#include <landing/frames.hpp>
#include <landing/messages.hpp>
#include <landing/pad.hpp>

#include <alight/alight.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <optional>

namespace sim_camera {

namespace {

bool finite(const landing::VehicleTruth& t) {
  return t.p_n.allFinite() && t.v_n.allFinite() && t.q_n_b.coeffs().allFinite() &&
         t.omega_b.allFinite() && t.q_n_b.norm() > 0.5;
}

}  // namespace

/// The simulated camera on its pan/tilt unit: renders the pad as the camera on
/// the vehicle sees it, through the calibration's lens, with exposure, noise,
/// motion blur, sun and the vehicle's shadow.
/// Inputs:  truth (VehicleTruth, latest), ptu (PtuState, latest; optional:
///          without it the camera looks straight down), exposure
///          (ExposureCommand, latest; optional: else the shutter_ms and gain parameters).
/// Outputs: image (Image): stamped with the middle of the exposure, which ends at
///          the stage's release; carries the shutter and gain used.
/// Graph:   <stage name="camera" type="sim.camera" rate_hz="20"/>
class CameraStage final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    truth_ = spec.input<landing::VehicleTruth>("truth").doc(
        "vehicle pose and rates (extrapolated to the exposure)");
    ptu_ = spec.input<landing::PtuState>("ptu").optional().doc(
        "pan/tilt angles; unconnected: straight down");
    exposure_ =
        spec.input<landing::ExposureCommand>("exposure").optional().doc("shutter and gain to use");
    image_ = spec.output<landing::Image>("image").doc(
        "8-bit grey frame, stamped with the middle of its exposure");
    spec.param("camera_file", &camera_file_)
        .doc(
            "calibration, OpenCV YAML; empty: "
            "<prefix>/share/alight/cameras/default_384x288.yaml");
    spec.param("pad_file", &pad_file_).doc("pad file; empty: the default pad (pads/witas5.xml)");
    spec.param("mount_offset_m", &mount_)
        .size(3)
        .range(-20, 20)
        .unit("m")
        .doc("camera centre in the body frame (FRD: forward, right, down)");
    spec.param("ground", &ground_)
        .one_of({"grass", "snow", "concrete"})
        .doc("ground texture around the pad");
    spec.param("sun_azimuth_deg", &sun_azimuth_)
        .range(-360, 360)
        .unit("deg")
        .doc("direction towards the sun, clockwise from north");
    spec.param("sun_elevation_deg", &sun_elevation_)
        .range(0, 90)
        .unit("deg")
        .doc("sun above the horizon");
    spec.param("sun_irradiance_w_m2", &sun_irradiance_)
        .range(0, 1e5)
        .unit("W/m^2")
        .doc("direct sunlight on a surface facing the sun");
    spec.param("sky_irradiance_w_m2", &sky_irradiance_)
        .range(0, 1e5)
        .unit("W/m^2")
        .doc("diffuse skylight on the ground");
    spec.param("ground_seed", &ground_seed_)
        .at_least(0)
        .doc("seed of the ground texture; 0: derived from the run's seed");
    spec.param("shadow", &shadow_).doc("cast the helicopter's shadow on the ground and the pad");
    spec.param("shutter_ms", &shutter_ms_)
        .range(0.001, 1000)
        .unit("ms")
        .doc("shutter time until an exposure command arrives");
    spec.param("gain", &gain_)
        .range(0.001, 1000)
        .doc("iris/gain factor until an exposure command arrives");
    spec.param("response", &response_)
        .range(1e-9, 1e12)
        .unit("DN/(W/m^2*s)")
        .doc("radiometric constant: grey level per E*rho and second at gain 1");
    spec.param("noise", &noise_).doc("photon (shot) noise and read noise");
    spec.param("full_well_e", &full_well_).range(255, 1e9).unit("e-").doc("electrons at 255 DN");
    spec.param("read_noise_e", &read_noise_).range(0, 1e6).unit("e-").doc("read noise, rms");
    spec.param("blur_max_samples", &blur_samples_)
        .range(1, 64)
        .doc("sub-exposures at most for motion blur (1: no blur)");
    spec.param("blur_px_per_sample", &blur_px_)
        .range(0.05, 1000)
        .unit("px")
        .doc("one sub-exposure per this much image motion during the exposure");
    spec.param("blur_streak_tolerance_px", &streak_tolerance_)
        .range(0, 1000)
        .unit("px")
        .doc(
            "motion blur as one streaked frame when the image moves alike within this; "
            "0: sub-exposures always");
    spec.param("defocus_px", &defocus_)
        .range(0, 20)
        .unit("px")
        .doc("defocus: σ of a Gaussian blur of the scene light; 0: sharp");
    spec.param("vignetting", &vignetting_)
        .range(0, 0.9)
        .doc("light lost at the farthest image corner (radial falloff); 0: none");
    spec.param("gamma", &gamma_)
        .range(0.2, 5)
        .doc("output gamma: levels 255 (DN/255)^(1/gamma) (2.2: video); 1: linear");
    spec.param("jpeg_quality", &jpeg_quality_)
        .range(0, 100)
        .doc("each frame through JPEG at this quality; 0: not compressed");
    spec.param("freeze_s", &freeze_)
        .size(2)
        .range(0, 1e9)
        .unit("s")
        .doc(
            "a fault: from the first time for the second's length, every frame repeats the last "
            "one's "
            "pixels with a new stamp and frame number, as a hung image pipeline re-delivers its "
            "last "
            "buffer (0, 0: never)");
    spec.param("white_reflectance", &white_).range(0, 1).doc("the pad's white");
    spec.param("black_reflectance", &black_).range(0, 1).doc("the discs' black");
  }

  alight::Status start(alight::Context& ctx) override {
    name_ = ctx.stage_name();
    const std::string camera_path = camera_file_.empty() ? landing::CameraModel::default_path()
                                                         : ctx.resolve_path(camera_file_);
    const std::string pad_path =
        pad_file_.empty() ? landing::Pad::default_path() : ctx.resolve_path(pad_file_);
    std::string error;
    auto camera = landing::CameraModel::load(camera_path, error);
    if (!camera) return alight::Status::error("camera_file: " + error);
    auto pad = landing::Pad::load(pad_path, error);
    if (!pad) return alight::Status::error("pad_file: " + error);
    sensor_.response = response_;
    sensor_.full_well_e = full_well_;
    sensor_.read_noise_e = read_noise_;
    sensor_.noise = noise_;
    if (auto problem = sensor_.check()) return alight::Status::error(*problem);
    if (black_ >= white_)
      return alight::Status::error("black_reflectance must be below white_reflectance");
    effects_ = ImageEffects{defocus_, vignetting_, gamma_, jpeg_quality_};
    if (auto problem = effects_.check()) return alight::Status::error(*problem);

    Scene scene;
    scene.ground = *parse_ground(ground_);
    scene.ground_seed = ground_seed_ > 0 ? static_cast<uint64_t>(ground_seed_)
                                         : hash64(ctx.seed(), 0x67726f756e64ull);
    scene.white_reflectance = white_;
    scene.black_reflectance = black_;
    scene.lighting.sun_azimuth = sun_azimuth_ * landing::kDeg;
    scene.lighting.sun_elevation = sun_elevation_ * landing::kDeg;
    scene.lighting.sun_irradiance = sun_irradiance_;
    scene.lighting.sky_irradiance = sky_irradiance_;
    renderer_ = std::make_unique<PadRenderer>(*camera, *pad, scene);
    if (const int bad = RayTable::for_camera(*camera)->invalid_pixels())
      ctx.warn(camera_path + ": the lens model cannot be inverted at " + std::to_string(bad) +
               " pixels; they stay black");
    radiance_.assign(static_cast<size_t>(camera->width()) * camera->height(), 0.0f);
    mount_b_ = Eigen::Vector3d(mount_[0], mount_[1], mount_[2]);
    silhouette_ = Silhouette::helicopter();
    return alight::Status::ok();
  }

  alight::Status process(alight::Context& ctx) override {
    const landing::VehicleTruth* truth = truth_.latest();
    if (!truth) {
      ++skipped_;  // nothing to see before the world's first state
      return alight::Status::ok();
    }
    if (!finite(*truth)) return alight::Status::error("vehicle truth is not finite");
    const landing::PtuState* ptu = ptu_.connected() ? ptu_.latest() : nullptr;
    if (ptu && !(std::isfinite(ptu->pan_rad) && std::isfinite(ptu->tilt_rad) &&
                 std::isfinite(ptu->pan_rate_rad_s) && std::isfinite(ptu->tilt_rate_rad_s)))
      return alight::Status::error("PTU state is not finite");
    Exposure exposure{shutter_ms_ * 1e-3, gain_};
    if (const landing::ExposureCommand* cmd =
            exposure_.connected() ? exposure_.latest() : nullptr) {
      if (!(std::isfinite(cmd->shutter_s) && cmd->shutter_s > 0 && std::isfinite(cmd->gain) &&
            cmd->gain > 0))
        return alight::Status::error("exposure command out of range (shutter " +
                                     std::to_string(cmd->shutter_s) + " s, gain " +
                                     std::to_string(cmd->gain) + ")");
      exposure = {cmd->shutter_s, cmd->gain};
    }

    // The exposure ends at this release; the image is stamped with its middle.
    const alight::Time t_end = ctx.release_time();
    if (frozen(t_end) && !last_pixels_.empty()) return send_frozen(t_end);
    const double t_open = t_end.seconds() - exposure.shutter_s;
    const Eigen::Quaterniond q0 = truth->q_n_b.normalized();
    auto vehicle_at = [&](double t, Eigen::Vector3d& p_n, Eigen::Quaterniond& q_n_b) {
      const double dt = t - truth->header.stamp.seconds();
      p_n = truth->p_n + truth->v_n * dt;
      const Eigen::Vector3d turn = truth->omega_b * dt;
      const double angle = turn.norm();
      q_n_b = angle > 0 ? q0 * Eigen::Quaterniond(Eigen::AngleAxisd(angle, turn / angle)) : q0;
    };
    auto pose_at = [&](double fraction) {
      const double t = t_open + fraction * exposure.shutter_s;
      Eigen::Vector3d p_n;
      Eigen::Quaterniond q_n_b;
      vehicle_at(t, p_n, q_n_b);
      double pan = 0, tilt = std::numbers::pi / 2;
      if (ptu) {
        const double dt = t - ptu->header.stamp.seconds();
        pan = ptu->pan_rad + ptu->pan_rate_rad_s * dt;
        tilt = ptu->tilt_rad + ptu->tilt_rate_rad_s * dt;
      }
      return camera_pose_from_vehicle(p_n, q_n_b, pan, tilt, mount_b_);
    };
    const ExposurePlan plan = plan_exposure(
        pose_at, renderer_->camera(), BlurOptions{blur_samples_, blur_px_, streak_tolerance_});
    const std::vector<CameraPose>& poses = plan.poses;

    std::optional<ShadowCaster> caster;
    if (shadow_ && sun_elevation_ > 0 && sun_irradiance_ > 0) {
      Eigen::Vector3d p_n;
      Eigen::Quaterniond q_n_b;
      vehicle_at(t_open + 0.5 * exposure.shutter_s, p_n, q_n_b);
      const Eigen::Matrix3d R_p_n = landing::R_n_p().transpose();
      caster.emplace(silhouette_, R_p_n * q_n_b.toRotationMatrix(), R_p_n * p_n,
                     renderer_->scene().lighting.to_sun_p());
    }
    renderer_->render(poses, caster ? &*caster : nullptr, radiance_);
    blur_streaks(radiance_, renderer_->width(), renderer_->height(), plan, scratch_);
    const landing::CameraModel& camera = renderer_->camera();
    if (effects_.optics())
      apply_optics(effects_, camera.width(), camera.height(), camera.cx(), camera.cy(), radiance_,
                   scratch_);

    landing::Image image;
    image.header.stamp = t_end - alight::from_seconds(0.5 * exposure.shutter_s);
    // A zero stamp means "unset" to Output::send (it would become the release
    // time): a mid-exposure exactly at 0 is stamped 1 ns earlier.
    if (image.header.stamp.ns == 0) image.header.stamp.ns = -1;
    image.width = renderer_->width();
    image.height = renderer_->height();
    image.pixels.resize(radiance_.size());
    expose(radiance_, sensor_, exposure, hash64(ctx.seed(), frame_), image.pixels);
    if (effects_.encoding())
      if (auto problem = apply_encoding(effects_, image.width, image.height, image.pixels))
        return alight::Status::error(*problem);
    image.shutter_s = exposure.shutter_s;
    image.gain = exposure.gain;
    image.frame = frame_++;
    if (freeze_[1] > 0) {
      last_pixels_ = image.pixels;
      last_exposure_ = exposure;
    }
    sub_exposures_ += poses.size();
    if (poses.size() > 1) ++blurred_;
    if (plan.streaked()) ++streaked_;
    image_.send(std::move(image));
    return alight::Status::ok();
  }

  void report(alight::Report& r) const override {
    r.add_json(name_, nlohmann::ordered_json{{"frames", frame_},
                                             {"skipped_no_truth", skipped_},
                                             {"blurred", blurred_},
                                             {"streaked", streaked_},
                                             {"sub_exposures", sub_exposures_},
                                             {"frozen", frozen_}}
                          .dump());
  }

 private:
  bool frozen(alight::Time t) const {
    const double from = freeze_[0], length = freeze_[1];
    return length > 0 && t.seconds() >= from && t.seconds() < from + length;
  }

  /// The last frame's pixels again, stamped as a new one.
  alight::Status send_frozen(alight::Time t_end) {
    landing::Image image;
    image.header.stamp = t_end - alight::from_seconds(0.5 * last_exposure_.shutter_s);
    if (image.header.stamp.ns == 0) image.header.stamp.ns = -1;
    image.width = renderer_->width();
    image.height = renderer_->height();
    image.pixels = last_pixels_;
    image.shutter_s = last_exposure_.shutter_s;
    image.gain = last_exposure_.gain;
    image.frame = frame_++;
    ++frozen_;
    image_.send(std::move(image));
    return alight::Status::ok();
  }

  alight::Input<landing::VehicleTruth> truth_;
  alight::Input<landing::PtuState> ptu_;
  alight::Input<landing::ExposureCommand> exposure_;
  alight::Output<landing::Image> image_;
  std::string camera_file_;
  std::string pad_file_;
  std::string ground_ = "grass";
  std::vector<double> mount_{0.3, 0.0, 0.5};
  std::vector<double> freeze_{0, 0};
  double sun_azimuth_ = 135.0;
  double sun_elevation_ = 45.0;
  double sun_irradiance_ = 1000.0;
  double sky_irradiance_ = 100.0;
  double shutter_ms_ = 4.0;
  double gain_ = 1.0;
  double response_ = 50.0;
  double full_well_ = 10000.0;
  double read_noise_ = 15.0;
  double blur_px_ = 1.0;
  double streak_tolerance_ = 0.5;
  double white_ = 0.8;
  double black_ = 0.05;
  double defocus_ = 0.0;
  double vignetting_ = 0.0;
  double gamma_ = 1.0;
  bool shadow_ = true;
  bool noise_ = true;
  int blur_samples_ = 8;
  int jpeg_quality_ = 0;
  int64_t ground_seed_ = 0;

  std::string name_;
  std::unique_ptr<PadRenderer> renderer_;
  SensorModel sensor_;
  ImageEffects effects_;
  Silhouette silhouette_;
  Eigen::Vector3d mount_b_ = Eigen::Vector3d::Zero();
  std::vector<float> radiance_, scratch_;
  uint64_t frame_ = 0, skipped_ = 0, blurred_ = 0, streaked_ = 0, sub_exposures_ = 0, frozen_ = 0;
  std::vector<uint8_t> last_pixels_;  // kept while a freeze is configured
  Exposure last_exposure_{};
};

}  // namespace sim_camera

ALIGHT_PLUGIN(
    "sim_camera", "1.0",
    ALIGHT_STAGE(sim_camera::CameraStage, "sim.camera",
                 "Simulated pan/tilt camera: renders the landing pad from the vehicle's pose"))
