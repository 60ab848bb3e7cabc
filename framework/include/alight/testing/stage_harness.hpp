#pragma once
/// One stage under test, without a graph file: set its parameters, push
/// messages into its inputs at given times, run process(), read what it sent
/// and what it reports.
///
///     alight::testing::StageHarness<control::LandingStage> h;
///     h.set("h_d1_m", "6");
///     ASSERT_TRUE(h.start().is_ok());
///     h.push("nav", nav_state, alight::Time::from_seconds(1.0));
///     h.process(alight::Time::from_seconds(1.0));
///     std::vector<landing::ControlCommand> commands = h.take<landing::ControlCommand>("command");
///
/// The stage runs as under the `sim` clock: `ctx.now()` is the time given to
/// process(), its random generator is seeded from `seed` and its name as in a
/// graph. Every input is connected (a deep queue the test fills with push())
/// unless leave_open() says otherwise before start(); every output is
/// connected to a queue that take() empties. Errors in what the test asks
/// (an unknown port or parameter, a message of the wrong type) throw
/// std::invalid_argument naming it.

#include <alight/plugin.hpp>
#include <alight/port.hpp>
#include <alight/stage.hpp>
#include <alight/status.hpp>
#include <alight/time.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace alight::testing {

namespace detail {

/// The part of the harness that does not depend on the stage's type (in the framework library).
class HarnessCore {
 public:
  HarnessCore(const alight_stage_type& type, std::string_view name, uint64_t seed);
  ~HarnessCore();
  HarnessCore(const HarnessCore&) = delete;
  HarnessCore& operator=(const HarnessCore&) = delete;

  Stage& stage();
  void set(std::string_view param, std::string_view value);
  void leave_open(std::string_view input);
  void set_base_dir(std::string_view dir);
  Status start();
  Status process(Time release);
  void stop();
  /// The output port that feeds `input`, ready to send at time `at`.
  alight::detail::OutputPort& feeder(std::string_view input, const alight::detail::TypeInfo& type,
                                     Time at);
  /// The oldest message `output` sent that the test has not taken (one reference), or nullptr.
  alight::detail::EnvelopeBase* next(std::string_view output, const alight::detail::TypeInfo& type);
  std::string report_json();
  std::string report_text();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace detail

template <class S>
class StageHarness {
 public:
  /// Creates the stage (named `name`, as in a graph) and calls its declare().
  explicit StageHarness(std::string_view name = "stage", uint64_t seed = 1)
      : core_(kType, name, seed) {}

  /// Sets a parameter as the graph file would (`<param name= value=>`).
  StageHarness& set(std::string_view param, std::string_view value) {
    core_.set(param, value);
    return *this;
  }
  /// Leaves an optional input unconnected (before start()).
  StageHarness& leave_open(std::string_view input) {
    core_.leave_open(input);
    return *this;
  }
  /// The folder relative paths resolve against (ctx.resolve_path); default: the working folder.
  StageHarness& base_dir(std::string_view dir) {
    core_.set_base_dir(dir);
    return *this;
  }
  /// validate(), then start(); the first error is returned.
  Status start() { return core_.start(); }
  /// Delivers `message` to `input` at time `at` (its header.stamp, if zero, becomes `at`).
  template <Message T>
  void push(std::string_view input, T message, Time at) {
    Output<T>(&core_.feeder(input, alight::detail::type_info_of<T>(), at)).send(std::move(message));
  }
  /// One run of process() released at `release`. start() must have succeeded.
  Status process(Time release) { return core_.process(release); }
  Status process_at(double seconds) { return process(Time::from_seconds(seconds)); }
  /// Every message `output` sent since the last take, oldest first.
  template <Message T>
  std::vector<T> take(std::string_view output) {
    std::vector<T> out;
    const alight::detail::TypeInfo type = alight::detail::type_info_of<T>();
    while (Ref<T> m = Ref<T>::adopt(core_.next(output, type))) out.push_back(*m);
    return out;
  }
  /// stop(), if started; then what report() adds, as one JSON object {key: value, ...}.
  std::string report_json() { return core_.report_json(); }
  /// What report() adds to the text summary.
  std::string report_text() { return core_.report_text(); }
  S& stage() { return static_cast<S&>(core_.stage()); }

 private:
  static inline const alight_stage_type kType{"testing.harness", "stage under test",
                                              &alight::detail::create_stage<S>,
                                              &alight::detail::destroy_stage<S>};
  detail::HarnessCore core_;
};

}  // namespace alight::testing
