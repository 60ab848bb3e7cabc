// The pan/tilt control stage.

#include <landing/camera_model.hpp>
#include <landing/messages.hpp>
#include <ptu/ptu_controller.hpp>
#include <vision/vehicle_pose.hpp>

#include <alight/alight.hpp>

#include <cmath>
#include <deque>
#include <numbers>
#include <vector>

namespace ptu {

/// Keeps the pad centred: from the pad centre's pixel and the PTU angles at
/// the image's exposure (interpolated in the PTU history), the angles for the
/// unit; holds, then searches, when the pad is lost.
/// Inputs: detection (PadDetection, triggers), ptu (PtuState; connect with a
/// queue, e.g. queue="32", so that the angles around each exposure are kept).
/// Outputs: command (PtuCommand).
/// Graph:  <stage name="ptu_control" type="ptu.control" trigger="detection">
///           <param name="camera_file" value="../cameras/default_384x288.yaml"/></stage>
class PtuControl final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    detection_ =
        spec.input<landing::PadDetection>("detection").doc("pad centre in pixels, when found");
    ptu_ = spec.input<landing::PtuState>("ptu").doc("measured pan/tilt angles (queue)");
    command_ = spec.output<landing::PtuCommand>("command").doc("where to point");
    spec.param("camera_file", &camera_file_)
        .doc("camera calibration (OpenCV YAML); empty: the default camera");
    PtuOptions& o = options_;  // the library's defaults are the stage's
    spec.param("gain", &o.gain)
        .range(0.01, 1)
        .doc("fraction of the pointing error corrected per image");
    spec.param("min_pan", &o.min_pan)
        .range(-std::numbers::pi, std::numbers::pi)
        .unit("rad")
        .doc("pan limit");
    spec.param("max_pan", &o.max_pan)
        .range(-std::numbers::pi, std::numbers::pi)
        .unit("rad")
        .doc("pan limit");
    spec.param("min_tilt", &o.min_tilt)
        .range(-std::numbers::pi, std::numbers::pi)
        .unit("rad")
        .doc("tilt limit");
    spec.param("max_tilt", &o.max_tilt)
        .range(-std::numbers::pi, std::numbers::pi)
        .unit("rad")
        .doc("tilt limit");
    spec.param("hold_s", &o.hold_s)
        .range(0, 1e6)
        .unit("s")
        .doc("hold after losing the pad, then search");
    spec.param("search_tilt", &o.search_tilt)
        .range(-std::numbers::pi, std::numbers::pi)
        .unit("rad")
        .doc("tilt while searching");
    spec.param("search_amplitude", &o.search_amplitude)
        .range(0, std::numbers::pi)
        .unit("rad")
        .doc("pan sweep about the last pan");
    spec.param("search_rate", &o.search_rate).range(0, 10).unit("rad/s").doc("speed of the sweep");
    spec.param("nadir_zone", &o.nadir_zone)
        .range(0, 1.5)
        .unit("rad")
        .doc("within this of the nadir the pan holds and the tilt alone follows");
    spec.param("max_extrapolation_s", &max_extrapolation_s_)
        .range(0, 10)
        .unit("s")
        .doc("use the newest PTU angles and rates this far beyond them");
  }

  alight::Status validate() const override {
    if (auto problem = options_.validate()) return alight::Status::error(*problem);
    return alight::Status::ok();
  }

  alight::Status start(alight::Context& ctx) override {
    std::string error;
    auto cam =
        landing::CameraModel::load(camera_file_.empty() ? landing::CameraModel::default_path()
                                                        : ctx.resolve_path(camera_file_),
                                   error);
    if (!cam) return alight::Status::error(error);
    controller_.emplace(*cam, options_);
    return alight::Status::ok();
  }

  alight::Status process(alight::Context&) override {
    while (alight::Ref<landing::PtuState> s = ptu_.pop()) {
      if (!std::isfinite(s->pan_rad) || !std::isfinite(s->tilt_rad) || !std::isfinite(s->pan_rate_rad_s) ||
          !std::isfinite(s->tilt_rate_rad_s)) {
        ++bad_ptu_;
        continue;
      }
      if (!history_.empty() && s->header.stamp.seconds() <= history_.back().stamp_s)
        continue;  // out of order
      history_.push_back({s->header.stamp.seconds(), s->pan_rad, s->tilt_rad, s->pan_rate_rad_s,
                          s->tilt_rate_rad_s});
      if (history_.size() > 256) history_.pop_front();
    }
    if (history_.empty()) return alight::Status::error("no PTU angles received yet");
    const landing::PadDetection& d = detection_.get();
    const double t = d.header.stamp.seconds();
    samples_.assign(history_.begin(), history_.end());
    const auto at = landing::vision::ptu_angles_at(samples_, t, max_extrapolation_s_);
    const PanTilt current{history_.back().pan, history_.back().tilt};
    PanTilt next;
    if (d.found && at)
      next = controller_->found(t, d.center_px, PanTilt{at->pan, at->tilt});
    else
      next = controller_->lost(t, current);
    landing::PtuCommand c;
    c.header.stamp = d.header.stamp;
    c.pan_rad = next.pan;
    c.tilt_rad = next.tilt;
    command_.send(std::move(c));
    if (d.found && !at) return alight::Status::error("no PTU angles at the image's exposure");
    if (bad_ptu_ > bad_ptu_reported_) {
      bad_ptu_reported_ = bad_ptu_;
      return alight::Status::error("ignored non-finite PTU states (" + std::to_string(bad_ptu_) + " so far)");
    }
    return alight::Status::ok();
  }

 private:
  alight::Input<landing::PadDetection> detection_;
  alight::Input<landing::PtuState> ptu_;
  alight::Output<landing::PtuCommand> command_;
  std::string camera_file_;
  PtuOptions options_;
  double max_extrapolation_s_ = 0.1;
  std::optional<PtuController> controller_;
  std::deque<landing::vision::PtuSample> history_;
  uint64_t bad_ptu_ = 0, bad_ptu_reported_ = 0;
  std::vector<landing::vision::PtuSample> samples_;
};

}  // namespace ptu

ALIGHT_PLUGIN("ptu", "1.0",
              ALIGHT_STAGE(ptu::PtuControl, "ptu.control",
                           "Points the pan/tilt unit at the pad; holds, then searches"))
