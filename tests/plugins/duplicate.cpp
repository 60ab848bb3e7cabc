// Defines a stage type that testkit already defines.
#include <alight/alight.hpp>
namespace {
struct Msg {
  static constexpr std::string_view kType = "dup.Msg";
  alight::Header header;
};
class Dup final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override { out_ = spec.output<Msg>("out"); }
  alight::Status process(alight::Context&) override { return alight::Status::ok(); }
  alight::Output<Msg> out_;
};
}  // namespace
ALIGHT_PLUGIN("duplicate", "1.0", ALIGHT_STAGE(Dup, "testkit.counter", "clashes with testkit"))
