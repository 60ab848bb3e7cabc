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
    const ExposureOptions d;
    target_ = spec.param<double>("target", d.target)
                  .range(1, 254)
                  .doc("background level aimed at [grey levels]");
    low_ = spec.param<double>("low", d.low).range(1, 254).doc("dead band: no change from here …");
    high_ = spec.param<double>("high", d.high).range(1, 254).doc("… to here [grey levels]");
    k_ = spec.param<double>("k", d.k).range(0.01, 1).doc(
        "fraction of the log error corrected per frame");
    max_step_ = spec.param<double>("max_step", d.max_step)
                    .range(1.01, 100)
                    .doc("largest exposure change per frame [factor]");
    min_shutter_ = spec.param<double>("min_shutter_s", d.min_shutter_s)
                       .range(1e-7, 1)
                       .unit("s")
                       .doc("shortest shutter");
    max_shutter_ = spec.param<double>("max_shutter_s", d.max_shutter_s)
                       .range(1e-7, 1)
                       .unit("s")
                       .doc("longest shutter (motion blur)");
    min_gain_ = spec.param<double>("min_gain", d.min_gain).range(0.01, 1000).doc("least gain");
    max_gain_ = spec.param<double>("max_gain", d.max_gain).range(0.01, 1000).doc("largest gain");
  }

  alight::Status start(alight::Context&) override {
    ExposureOptions o;
    o.target = *target_;
    o.low = *low_;
    o.high = *high_;
    o.k = *k_;
    o.max_step = *max_step_;
    o.min_shutter_s = *min_shutter_;
    o.max_shutter_s = *max_shutter_;
    o.min_gain = *min_gain_;
    o.max_gain = *max_gain_;
    if (auto problem = o.validate())
      return alight::Status::error(std::string("exposure options: ") + *problem);
    controller_ = ExposureController(o);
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
  alight::Param<double> target_, low_, high_, k_, max_step_, min_shutter_, max_shutter_, min_gain_,
      max_gain_;
  ExposureController controller_;
};

}  // namespace exposure

ALIGHT_PLUGIN("exposure", "1.0",
              ALIGHT_STAGE(exposure::ExposureControl, "exposure.control",
                           "Shutter then gain, keeping the pad's background in range"))
