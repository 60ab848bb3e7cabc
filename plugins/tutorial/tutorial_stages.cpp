// The tutorial stages. docs/writing-a-stage.md walks through this file.

#include "lowpass_filter.hpp"
#include "sample.hpp"

#include <alight/alight.hpp>
#include <alight/record.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <deque>
#include <memory>
#include <numbers>
#include <optional>
#include <random>

namespace tutorial {

/// A sine wave with seeded Gaussian noise.
/// Outputs: signal (Sample, sine + noise), truth (Sample, the sine alone).
/// Graph:   <stage name="source" type="tutorial.noisy_source" rate_hz="200"/>
class NoisySource final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    signal_ = spec.output<Sample>("signal").doc("sine plus noise");
    truth_ = spec.output<Sample>("truth").doc("the sine without noise");
    spec.param("amplitude", &amplitude_).range(0, 1e6).unit("V").doc("peak amplitude");
    spec.param("frequency_hz", &frequency_).range(0, 1e6).unit("Hz").doc("sine frequency");
    spec.param("noise_std", &noise_std_)
        .range(0, 1e6)
        .unit("V")
        .doc("standard deviation of the noise");
  }

  alight::Status process(alight::Context& ctx) override {
    const alight::Time t = ctx.release_time();
    const double clean = amplitude_ * std::sin(2.0 * std::numbers::pi * frequency_ * t.seconds());
    Sample truth;
    truth.header.stamp = t;
    truth.value = clean;
    Sample noisy = truth;
    noisy.value += noise_std_ * noise_(ctx.rng());
    signal_.send(std::move(noisy));
    truth_.send(std::move(truth));
    return alight::Status::ok();
  }

 private:
  alight::Output<Sample> signal_, truth_;
  double amplitude_ = 1.0;
  double frequency_ = 0.5;
  double noise_std_ = 0.2;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

/// First-order low-pass filter over the sample stamps.
/// Inputs: in (Sample). Outputs: out (Sample, same stamp).
/// Graph:  <stage name="filter" type="tutorial.lowpass" trigger="in"/>
class Lowpass final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    in_ = spec.input<Sample>("in").doc("signal");
    out_ = spec.output<Sample>("out").doc("filtered signal");
    spec.param("cutoff_hz", &cutoff_).range(1e-6, 1e9).unit("Hz").doc("-3 dB frequency");
  }

  alight::Status start(alight::Context&) override {
    filter_.emplace(cutoff_);
    return alight::Status::ok();
  }

  alight::Status process(alight::Context&) override {
    // A bounded queue may hold several samples; filter them all, in order.
    while (alight::Ref<Sample> s = in_.pop()) {
      const double dt = last_ ? (s->header.stamp - *last_).count() * 1e-9 : 0.0;
      last_ = s->header.stamp;
      Sample y = *s;  // keeps the measurement stamp
      y.value = filter_->step(s->value, dt);
      out_.send(std::move(y));
    }
    return alight::Status::ok();
  }

 private:
  alight::Input<Sample> in_;
  alight::Output<Sample> out_;
  double cutoff_ = 5.0;
  std::optional<LowpassFilter> filter_;
  std::optional<alight::Time> last_;
};

/// Compares a signal with the truth of the same stamp; reports the RMS error.
/// Inputs: measured (Sample, triggers), truth (Sample; connect with a queue so
/// that the sample of each stamp is still there when the measurement arrives).
/// Graph:  <stage name="check" type="tutorial.checker" trigger="measured"/>
class Checker final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    measured_ = spec.input<Sample>("measured").doc("the signal to check");
    truth_ = spec.input<Sample>("truth").doc("the true signal");
    spec.param("max_rms", &max_rms_)
        .at_least(0)
        .unit("V")
        .doc("fail the check above this RMS error (0: no limit)");
    spec.param("stop_after", &stop_after_)
        .at_least(0)
        .doc("finish the run after this many samples (0: never)");
    spec.param("record_file", &record_).doc("write every compared sample to this CSV file");
  }

  alight::Status start(alight::Context& ctx) override {
    name_ = ctx.stage_name();
    if (!record_.empty()) {
      std::string path = ctx.resolve_path(record_);
      file_.reset(std::fopen(path.c_str(), "w"));
      if (!file_) return alight::Status::error("cannot write record_file '" + path + "'");
      std::fprintf(file_.get(), "seq,stamp_ns,measured,truth\n");
    }
    return alight::Status::ok();
  }

  alight::Status process(alight::Context&) override {
    while (alight::Ref<Sample> t = truth_.pop()) {
      truths_.push_back(t);
      if (truths_.size() > 64) truths_.pop_front();
    }
    while (alight::Ref<Sample> m = measured_.pop()) {
      const Sample* truth = nullptr;
      for (const auto& t : truths_)
        if (t->header.stamp == m->header.stamp) truth = t.get();
      if (!truth) {
        ++unmatched_;
        continue;
      }
      const double e = m->value - truth->value;
      sum_sq_ += e * e;
      ++samples_;
      if (file_)
        std::fprintf(file_.get(), "%llu,%lld,%a,%a\n", static_cast<unsigned long long>(m->header.seq),
                     static_cast<long long>(m->header.stamp.ns), m->value, truth->value);
    }
    if (stop_after_ > 0 && samples_ >= static_cast<uint64_t>(stop_after_))
      return alight::Status::finished(std::to_string(samples_) + " samples checked");
    return alight::Status::ok();
  }

  void stop(alight::Context&) override {
    if (file_) std::fflush(file_.get());
  }

  void report(alight::Report& r) const override {
    const double rms = samples_ ? std::sqrt(sum_sq_ / static_cast<double>(samples_)) : 0.0;
    const bool pass = samples_ > 0 && (max_rms_ == 0 || rms <= max_rms_);
    const nlohmann::ordered_json json{{"samples", samples_},
                                      {"unmatched", unmatched_},
                                      {"rms_error", rms},
                                      {"max_rms", max_rms_},
                                      {"pass", pass}};
    r.add_json(name_, json.dump());  // the report gains "<stage name>": {...}
    char text[160];
    std::snprintf(text, sizeof text, "%s: %llu samples, RMS error %.4f V%s", name_.c_str(),
                  static_cast<unsigned long long>(samples_), rms,
                  max_rms_ > 0 ? (pass ? " (pass)" : " (FAIL: above max_rms)") : "");
    r.add_text(text);
  }

 private:
  struct FileCloser {
    void operator()(FILE* f) const { std::fclose(f); }
  };
  alight::Input<Sample> measured_, truth_;
  double max_rms_ = 0.0;
  int stop_after_ = 0;
  std::string record_;
  std::deque<alight::Ref<Sample>> truths_;
  std::unique_ptr<FILE, FileCloser> file_;
  uint64_t samples_ = 0, unmatched_ = 0;
  double sum_sq_ = 0;
  std::string name_;
};

}  // namespace tutorial

ALIGHT_PLUGIN("tutorial", "1.0",
              ALIGHT_STAGE(tutorial::NoisySource, "tutorial.noisy_source", "A sine wave with seeded Gaussian noise"),
              ALIGHT_STAGE(tutorial::Lowpass, "tutorial.lowpass", "First-order low-pass filter"),
              ALIGHT_STAGE(tutorial::Checker, "tutorial.checker", "RMS error of a signal against the truth"))

namespace tutorial {

template <class Io>
void record_fields(Io& io, Sample& m) {
  io(m.value, "value");
}

}  // namespace tutorial

// Samples in flight recordings (alight/record.hpp).
ALIGHT_PLUGIN_RECORD_CODECS("tutorial", ALIGHT_RECORD_CODEC(tutorial::Sample))
