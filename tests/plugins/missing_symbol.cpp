// Calls a function that no library defines: dlopen(RTLD_NOW) must refuse it.
#include <alight/alight.hpp>
extern "C" int alight_function_that_does_not_exist(int);
namespace {
struct Msg {
  static constexpr std::string_view kType = "missing.Msg";
  alight::Header header;
};
class UsesMissing final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override { out_ = spec.output<Msg>("out"); }
  alight::Status process(alight::Context&) override {
    return alight_function_that_does_not_exist(1) ? alight::Status::ok() : alight::Status::error("no");
  }
  alight::Output<Msg> out_;
};
}  // namespace
ALIGHT_PLUGIN("missing_symbol", "1.0", ALIGHT_STAGE(UsesMissing, "missing.stage", "links against nothing"))
