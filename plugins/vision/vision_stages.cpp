// The vision stages: thin adapters over the vision library.

#include <landing/camera_model.hpp>
#include <landing/messages.hpp>
#include <landing/pad.hpp>
#include <vision/pad_detector.hpp>
#include <vision/vehicle_pose.hpp>

#include "frame_writer.hpp"

#include <alight/alight.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <optional>
#include <vector>


namespace landing::vision {

namespace {
/// FNV-1a over the pixels, eight at a time: equal for equal frames.
uint64_t pixel_digest(const std::vector<uint8_t>& pixels) {
  uint64_t h = 0xcbf29ce484222325ull;
  size_t i = 0;
  for (; i + 8 <= pixels.size(); i += 8) {
    uint64_t word;
    std::memcpy(&word, pixels.data() + i, 8);
    h = (h ^ word) * 0x100000001b3ull;
  }
  for (; i < pixels.size(); ++i) h = (h ^ pixels[i]) * 0x100000001b3ull;
  return h ^ pixels.size();
}
}  // namespace

/// Finds the pad in each image and measures its pose (paper section 2, figure 3).
/// Inputs: image (Image, triggers). Outputs: detection (PadDetection).
/// Graph:  <stage name="vision" type="vision.detector" trigger="image">
///           <param name="camera_file" value="../cameras/default_384x288.yaml"/></stage>
class Detector final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    image_ = spec.input<Image>("image").doc("8-bit grey frames");
    detection_ = spec.output<PadDetection>("detection")
                     .doc("found, triplet, pose of the pad in the camera, levels");
    DetectorOptions& o = options_;  // the library's defaults are the stage's
    spec.param("camera_file", &camera_file_)
        .doc("camera calibration (OpenCV YAML); empty: the default camera");
    spec.param("pad_file", &pad_file_).doc("pad file; empty: the project's default pad");
    spec.param("mode", &mode_)
        .one_of({"paper", "full"})
        .doc(
            "paper: 3 ellipses, 12 residuals (eq. 3); full: every matched circle, shapes, Huber "
            "loss");
    spec.param("min_edge_strength", &o.contours.min_edge_strength)
        .range(1, 255)
        .doc("least contrast across a contour [grey levels]");
    spec.param("fixed_threshold", &o.fixed_threshold)
        .range(0, 255)
        .doc("binarise at this level always; 0: from the pad's intensities [grey levels]");
    spec.param("search_threshold_ratio", &o.surface.threshold_ratio)
        .range(0.05, 0.95)
        .doc("threshold as a fraction of the brightest surface before the pad is found");
    spec.param("min_contour_length", &min_length_)
        .range(4, 100000)
        .doc("shortest contour kept [cracks]");
    spec.param("max_contour_length", &max_length_)
        .range(4, 10000000)
        .doc("longest contour kept [cracks]");
    spec.param("huber", &o.huber).range(0, 100).doc("Huber loss scale in full mode [σ]; 0: none");
    spec.param("hold_frames", &o.hold_frames)
        .range(0, 100000)
        .doc("keep the pattern's threshold this many frames after losing the pad");
    spec.param("window_margin", &o.window_margin)
        .range(0, 100)
        .doc(
            "search a frame first around the last frame's pad, this fraction of its size beyond it "
            "on every "
            "side; 0: the whole frame always");
  }

  alight::Status validate() const override {
    if (min_length_ > max_length_)
      return alight::Status::error("min_contour_length exceeds max_contour_length");
    return alight::Status::ok();
  }

  alight::Status start(alight::Context& ctx) override {
    name_ = ctx.stage_name();
    std::string error;
    auto cam = CameraModel::load(
        camera_file_.empty() ? CameraModel::default_path() : ctx.resolve_path(camera_file_), error);
    if (!cam) return alight::Status::error(error);
    auto pad =
        Pad::load(pad_file_.empty() ? Pad::default_path() : ctx.resolve_path(pad_file_), error);
    if (!pad) return alight::Status::error(error);
    DetectorOptions o = options_;
    o.mode = mode_ == "paper" ? DetectorMode::kPaper : DetectorMode::kFull;
    o.contours.min_length = static_cast<uint32_t>(min_length_);
    o.contours.max_length = static_cast<uint32_t>(max_length_);
    detector_.emplace(*cam, *pad, o);
    return alight::Status::ok();
  }

  alight::Status process(alight::Context&) override {
    const Image& img = image_.get();
    const CameraModel& cam = detector_->camera();
    PadDetection out;
    out.header.stamp = img.header.stamp;
    out.shutter_s = img.shutter_s;
    out.gain = img.gain;
    if (img.width != cam.width() || img.height != cam.height() ||
        img.pixels.size() != static_cast<size_t>(img.width) * static_cast<size_t>(img.height)) {
      detection_.send(std::move(out));
      return alight::Status::error(
          "image of " + std::to_string(img.width) + "x" + std::to_string(img.height) + " px (" +
          std::to_string(img.pixels.size()) + " bytes) for a camera of " +
          std::to_string(cam.width()) + "x" + std::to_string(cam.height()));
    }
    // A frame identical to the last one to the bit is a frozen camera re-sending
    // its last buffer (a sensor's noise never repeats): its pose would be old
    // with a new stamp, so it says nothing.
    const uint64_t digest = pixel_digest(img.pixels);
    const bool repeated = last_digest_ && digest == *last_digest_;
    last_digest_ = digest;
    if (repeated) {
      ++frozen_;
      detection_.send(std::move(out));
      return alight::Status::ok();
    }
    const DetectionResult r =
        detector_->detect(GreyView{img.pixels.data(), img.width, img.height, img.width});
    ++frames_;
    found_ += r.found;
    windowed_ += r.windowed;
    out.found = r.found;
    out.background = r.background;
    out.threshold = r.threshold;
    if (r.found) {
      out.triplet = r.triplet;
      out.ellipses = r.ellipses_used;
      out.rvec_c_p = r.pose.pose.rvec;
      out.t_c_p = r.pose.pose.t;
      out.covariance = r.pose.covariance;
      out.rms_px = r.pose.rms_px;
      out.center_px = r.center_px;
    }
    detection_.send(std::move(out));
    return alight::Status::ok();
  }

  void report(alight::Report& r) const override {
    r.add_json(name_, nlohmann::ordered_json{
                          {"frames", frames_}, {"frozen", frozen_}, {"found", found_}, {"windowed", windowed_}}
                          .dump());
  }

 private:
  alight::Input<Image> image_;
  alight::Output<PadDetection> detection_;
  DetectorOptions options_;
  std::string camera_file_, pad_file_, mode_ = "full";
  int min_length_ =
      static_cast<int>(options_.contours.min_length);  // an int parameter for a uint32_t
  int max_length_ = static_cast<int>(options_.contours.max_length);
  std::optional<PadDetector> detector_;
  std::string name_;
  uint64_t frames_ = 0, found_ = 0, windowed_ = 0;  // frames, with the pad, found in the window
  uint64_t frozen_ = 0;                              // frames repeating the last one (not looked at)
  std::optional<uint64_t> last_digest_;
};

/// The vehicle's pose in the navigation frame from a detection: the pad's pose
/// in the camera, the PTU angles interpolated at the image's exposure stamp and
/// the camera's mount offset (see vision/vehicle_pose.hpp for the equations).
/// Inputs: detection (PadDetection, triggers), ptu (PtuState; connect with a
/// queue, e.g. queue="32", so that the history around each exposure is kept).
/// Outputs: pose (VisionPose; valid = false when the pad was not found or no
/// PTU angles cover the exposure).
/// Graph:  <stage name="to_body" type="vision.to_body" trigger="detection"/>
class ToBody final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    detection_ =
        spec.input<PadDetection>("detection").doc("pad in camera, stamped with the exposure");
    ptu_ = spec.input<PtuState>("ptu").doc("measured pan/tilt angles (queue)");
    pose_ =
        spec.output<VisionPose>("pose").doc("body position and attitude in n, with covariances");
    spec.param("camera_offset_m", &offset_m_)
        .size(3)
        .unit("m")
        .doc("camera (PTU centre) in the body frame, FRD");
    spec.param("ptu_sigma_rad", &ptu_sigma_rad_)
        .range(0, 1)
        .unit("rad")
        .doc("noise of each PTU angle (1σ)");
    spec.param("max_extrapolation_s", &max_extrapolation_s_)
        .range(0, 10)
        .unit("s")
        .doc("use the newest PTU angles and rates this far beyond them");
    spec.param("history", &history_size_).range(2, 100000).doc("PTU samples kept");
  }

  alight::Status process(alight::Context&) override {
    while (alight::Ref<PtuState> s = ptu_.pop()) {
      if (!std::isfinite(s->pan_rad) || !std::isfinite(s->tilt_rad) || !std::isfinite(s->pan_rate_rad_s) ||
          !std::isfinite(s->tilt_rate_rad_s)) {
        ++bad_ptu_;
        continue;
      }
      if (!history_.empty() && s->header.stamp.seconds() <= history_.back().stamp_s) continue;  // out of order
      history_.push_back({s->header.stamp.seconds(), s->pan_rad, s->tilt_rad, s->pan_rate_rad_s,
                          s->tilt_rate_rad_s});
      while (static_cast<int>(history_.size()) > history_size_) history_.pop_front();
    }
    const PadDetection& d = detection_.get();
    VisionPose out;
    out.header.stamp = d.header.stamp;
    if (!d.found) {
      pose_.send(std::move(out));
      return alight::Status::ok();
    }
    samples_.assign(history_.begin(), history_.end());
    const auto at = ptu_angles_at(samples_, d.header.stamp.seconds(), max_extrapolation_s_);
    if (!at) {
      pose_.send(std::move(out));
      return alight::Status::error("no PTU angles around the exposure at " +
                                   std::to_string(d.header.stamp.seconds()) + " s (" +
                                   std::to_string(history_.size()) + " samples kept)");
    }
    const Eigen::Vector3d offset(offset_m_[0], offset_m_[1], offset_m_[2]);
    const VehiclePose v =
        vehicle_pose(d.rvec_c_p, d.t_c_p, d.covariance, *at, ptu_sigma_rad_, offset);
    out.valid = v.p_n.allFinite() && v.cov_p.allFinite();
    out.p_n = v.p_n;
    out.q_n_b = v.q_n_b;
    out.cov_p = v.cov_p;
    out.cov_att = v.cov_att;
    pose_.send(std::move(out));
    if (bad_ptu_ > bad_ptu_reported_) {
      bad_ptu_reported_ = bad_ptu_;
      return alight::Status::error("ignored non-finite PTU states (" + std::to_string(bad_ptu_) + " so far)");
    }
    return alight::Status::ok();
  }

 private:
  alight::Input<PadDetection> detection_;
  alight::Input<PtuState> ptu_;
  alight::Output<VisionPose> pose_;
  std::vector<double> offset_m_{0.3, 0.0, 0.5};
  double ptu_sigma_rad_ = 5e-4;
  double max_extrapolation_s_ = 0.05;
  int history_size_ = 256;
  std::deque<PtuSample> history_;
  uint64_t bad_ptu_ = 0, bad_ptu_reported_ = 0;
  std::vector<PtuSample> samples_;
};

}  // namespace landing::vision

ALIGHT_PLUGIN(
    "vision", "1.0",
    ALIGHT_STAGE(landing::vision::Detector, "vision.detector",
                 "Finds the pad in each image: triplet, pose in the camera, covariance"),
    ALIGHT_STAGE(landing::vision::ToBody, "vision.to_body",
                 "Vehicle pose in n from the pad's pose, the PTU angles at exposure and the mount"),
    ALIGHT_STAGE(landing::vision::FrameWriter, "vision.frame_writer",
                 "Writes camera frames as PNG files (every n-th, between two times)"))
