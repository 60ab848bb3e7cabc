// The exposure control stage.

#include <exposure/exposure_controller.hpp>
#include <landing/messages.hpp>

#include <alight/alight.hpp>

#include <cmath>

namespace exposure {

/// Sets shutter and gain so that the pad's background stays in range: the
/// pattern's white once the pad is found, the brightest large surface before
/// (PadDetection.background carries whichever the detector measured).
/// Inputs: detection (PadDetection, triggers). Outputs: command (ExposureCommand).
/// Graph:  <stage name="exposure" type="exposure.control" trigger="detection"/>
class ExposureControl final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    detection_ = spec.input<landing::PadDetection>("detection")
                     .doc("background level and the image's exposure");
    command_ = spec.output<landing::ExposureCommand>("command").doc(
        "shutter and gain for the next frames");
    ExposureOptions& o = options_;  // the library's defaults are the stage's
    spec.param("target", &o.target).range(1, 254).doc("background level aimed at [grey levels]");
    spec.param("low", &o.low).range(1, 254).doc("dead band: no change from here …");
    spec.param("high", &o.high).range(1, 254).doc("… to here [grey levels]");
    spec.param("k", &o.k).range(0.01, 1).doc("fraction of the log error corrected per frame");
    spec.param("max_step", &o.max_step)
        .range(1.01, 100)
        .doc("largest exposure change per frame [factor]");
    spec.param("min_shutter_s", &o.min_shutter_s).range(1e-7, 1).unit("s").doc("shortest shutter");
    spec.param("max_shutter_s", &o.max_shutter_s)
        .range(1e-7, 1)
        .unit("s")
        .doc("longest shutter (motion blur)");
    spec.param("min_gain", &o.min_gain).range(0.01, 1000).doc("least gain");
    spec.param("max_gain", &o.max_gain).range(0.01, 1000).doc("largest gain");
  }

  alight::Status validate() const override {
    if (auto problem = options_.validate()) return alight::Status::error(*problem);
    return alight::Status::ok();
  }

  alight::Status start(alight::Context&) override {
    controller_ = ExposureController(options_);
    return alight::Status::ok();
  }

  alight::Status process(alight::Context&) override {
    const landing::PadDetection& d = detection_.get();
    ExposureSettings current{d.shutter_s, d.gain};
    // A camera that does not report its exposure: assume the commanded default.
    if (!(current.shutter_s > 0) || !(current.gain > 0)) {
      const landing::ExposureCommand nominal;
      current = ExposureSettings{nominal.shutter_s, nominal.gain};
    }
    if (!std::isfinite(d.background))
      return alight::Status::error("background level is not finite");
    const ExposureSettings next = controller_.update(d.background, current);
    landing::ExposureCommand c;
    c.header.stamp = d.header.stamp;
    c.shutter_s = next.shutter_s;
    c.gain = next.gain;
    command_.send(std::move(c));
    return alight::Status::ok();
  }

 private:
  alight::Input<landing::PadDetection> detection_;
  alight::Output<landing::ExposureCommand> command_;
  ExposureOptions options_;
  ExposureController controller_;
};

}  // namespace exposure

ALIGHT_PLUGIN("exposure", "1.0",
              ALIGHT_STAGE(exposure::ExposureControl, "exposure.control",
                           "Shutter then gain, keeping the pad's background in range"))
