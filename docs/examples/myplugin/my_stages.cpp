// docs/writing-a-stage.md, as a plugin of its own.
#include <alight/alight.hpp>

#include <string_view>

/// The tutorial's message type, declared again: ports match by name and layout.
struct Sample {
  static constexpr std::string_view kType = "tutorial.Sample";
  alight::Header header;
  double value = 0;  ///< [V]
};

/// Scales a signal.
/// Inputs: in (Sample). Outputs: out (Sample, same stamp).
/// Graph:  <stage name="gain" type="myplugin.scale" trigger="in"/>
class Scale final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    in_ = spec.input<Sample>("in").doc("signal");
    out_ = spec.output<Sample>("out").doc("signal times gain");
    spec.param("gain", &gain_).range(-10, 10).unit("1").doc("factor");
  }

  alight::Status process(alight::Context&) override {
    while (alight::Ref<Sample> s = in_.pop()) {
      Sample y = *s;
      y.value *= gain_;
      out_.send(std::move(y));
    }
    return alight::Status::ok();
  }

 private:
  alight::Input<Sample> in_;
  alight::Output<Sample> out_;
  double gain_ = 2.0;  // the default; the graph's value is written here before start()
};

ALIGHT_PLUGIN("myplugin", "1.0", ALIGHT_STAGE(Scale, "myplugin.scale", "Scales a signal"))
