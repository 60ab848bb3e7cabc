// alight::testing::StageHarness on a stage of this file: parameters, inputs
// pushed at times, process(), outputs taken, the report, and the errors of a
// test that asks for what the stage does not have.

#include <alight/alight.hpp>
#include <alight/testing/stage_harness.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>
#include <string_view>

namespace {

struct Reading {
  static constexpr std::string_view kType = "harness_test.Reading";
  alight::Header header;
  double value = 0;
};

struct Other {
  static constexpr std::string_view kType = "harness_test.Other";
  alight::Header header;
};

/// Sums what arrived on `in` since the last run, times `gain`, when the
/// optional `enable` input (if connected) last said so.
class Summer final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    in_ = spec.input<Reading>("in");
    enable_ = spec.input<Reading>("enable").optional();
    out_ = spec.output<Reading>("sum");
    spec.param("gain", &gain_).range(-10, 10);
    spec.param("limit", &limit_).at_least(0);
  }
  alight::Status validate() const override {
    if (gain_ * 100 > limit_ && limit_ > 0)
      return alight::Status::error("gain × 100 exceeds limit");
    return alight::Status::ok();
  }
  alight::Status start(alight::Context& ctx) override {
    name_ = ctx.stage_name();
    return alight::Status::ok();
  }
  alight::Status process(alight::Context& ctx) override {
    if (enable_.connected() && (!enable_.latest() || enable_.latest()->value == 0))
      return alight::Status::ok();
    Reading sum;
    int n = 0;
    while (alight::Ref<Reading> r = in_.pop()) sum.value += r->value * gain_, ++n;
    if (n == 0) return alight::Status::error("nothing arrived");
    sum.header.stamp = ctx.now();
    out_.send(std::move(sum));
    ++runs_;
    return alight::Status::ok();
  }
  void report(alight::Report& r) const override {
    r.add_json(name_, nlohmann::json{{"runs", runs_}}.dump());
  }

 private:
  alight::Input<Reading> in_, enable_;
  alight::Output<Reading> out_;
  double gain_ = 1, limit_ = 0;
  std::string name_;
  int runs_ = 0;
};

Reading reading(double v) {
  Reading r;
  r.value = v;
  return r;
}

TEST(StageHarness, PushesRunsAndTakesAsAGraphWould) {
  alight::testing::StageHarness<Summer> h("summer");
  h.set("gain", "2").leave_open("enable");
  ASSERT_TRUE(h.start().is_ok());
  h.push("in", reading(1), alight::Time::from_seconds(0.1));
  h.push("in", reading(2), alight::Time::from_seconds(0.2));
  ASSERT_TRUE(h.process_at(0.25).is_ok());
  EXPECT_EQ(h.process_at(0.5).message(), "nothing arrived") << "the queue was emptied";
  h.push("in", reading(5), alight::Time::from_seconds(0.6));
  ASSERT_TRUE(h.process_at(0.75).is_ok());

  const std::vector<Reading> sums = h.take<Reading>("sum");
  ASSERT_EQ(sums.size(), 2u);
  EXPECT_DOUBLE_EQ(sums[0].value, 6.0);
  EXPECT_DOUBLE_EQ(sums[0].header.stamp.seconds(), 0.25) << "ctx.now() is the release";
  EXPECT_EQ(sums[0].header.seq, 1u);
  EXPECT_DOUBLE_EQ(sums[1].value, 10.0);
  EXPECT_EQ(sums[1].header.seq, 2u);
  EXPECT_TRUE(h.take<Reading>("sum").empty()) << "taken once";
  EXPECT_EQ(nlohmann::json::parse(h.report_json()),
            nlohmann::json::parse(R"({"summer":{"runs":2}})"));
}

TEST(StageHarness, AnOptionalInputIsConnectedUnlessLeftOpen) {
  alight::testing::StageHarness<Summer> h;
  ASSERT_TRUE(h.start().is_ok());
  h.push("in", reading(1), alight::Time::from_seconds(0));
  ASSERT_TRUE(h.process_at(0).is_ok());
  EXPECT_TRUE(h.take<Reading>("sum").empty()) << "enable is connected and has said nothing";
  h.push("enable", reading(1), alight::Time::from_seconds(0.1));
  ASSERT_TRUE(h.process_at(0.1).is_ok());
  EXPECT_EQ(h.take<Reading>("sum").size(), 1u);
}

TEST(StageHarness, ParametersAreCheckedAsInAGraph) {
  alight::testing::StageHarness<Summer> h;
  EXPECT_THROW(h.set("gain", "20"), std::invalid_argument) << "out of range";
  EXPECT_THROW(h.set("gian", "2"), std::invalid_argument) << "unknown";
  h.set("gain", "3").set("limit", "100");
  const alight::Status s = h.start();
  EXPECT_EQ(s.message(), "gain × 100 exceeds limit") << "validate() runs first";
}

TEST(StageHarness, WrongPortsAndTypesAreNamed) {
  alight::testing::StageHarness<Summer> h("summer");
  EXPECT_THROW(h.leave_open("in"), std::invalid_argument) << "a required input";
  ASSERT_TRUE(h.start().is_ok());
  EXPECT_THROW(h.push("nope", reading(1), {}), std::invalid_argument);
  try {
    h.push("in", Other{}, {});
    FAIL() << "a message of another type was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("input 'in' carries harness_test.Reading"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(h.take<Other>("sum"), std::invalid_argument);
  EXPECT_THROW(h.take<Reading>("in"), std::invalid_argument) << "an input is not an output";
}

}  // namespace
