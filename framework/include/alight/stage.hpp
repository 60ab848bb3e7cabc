#pragma once
/// The unit of work: a Stage declares its ports and parameters in one place,
/// then is started, run (periodically or when an input receives a message) and
/// stopped by the runtime.
///
///     class Scale final : public alight::Stage {
///      public:
///       void declare(alight::StageSpec& spec) override {
///         in_ = spec.input<Sample>("in").doc("signal");
///         out_ = spec.output<Sample>("out").doc("signal times gain");
///         spec.param("gain", &gain_).range(-10, 10).doc("factor");
///       }
///       alight::Status process(alight::Context&) override {
///         Sample s = in_.get();
///         s.value *= gain_;
///         out_.send(std::move(s));
///         return alight::Status::ok();
///       }
///      private:
///       alight::Input<Sample> in_;
///       alight::Output<Sample> out_;
///       double gain_ = 2.0;  // the default
///     };

#include <alight/context.hpp>
#include <alight/param.hpp>
#include <alight/port.hpp>
#include <alight/status.hpp>

#include <memory>
#include <string_view>

namespace alight {

namespace detail {

/// What a stage declared (defined in the framework library).
class StageSpecImpl {
 public:
  InputPort* add_input(std::string_view name, TypeInfo type);
  OutputPort* add_output(std::string_view name, TypeInfo type);
  void set_input_optional(InputPort* port);
  void set_input_doc(InputPort* port, std::string_view doc);
  void set_output_doc(OutputPort* port, std::string_view doc);
  void add_param(std::unique_ptr<ParamBase> param);

 protected:
  StageSpecImpl() = default;
  ~StageSpecImpl() = default;
};

}  // namespace detail

template <Message T>
class InputDecl {
 public:
  InputDecl(detail::StageSpecImpl* spec, detail::InputPort* port) : spec_(spec), port_(port) {}
  /// The graph may leave this input unconnected (it is required by default).
  InputDecl& optional() {
    spec_->set_input_optional(port_);
    return *this;
  }
  InputDecl& doc(std::string_view d) {
    spec_->set_input_doc(port_, d);
    return *this;
  }
  operator Input<T>() const { return Input<T>(port_); }

 private:
  detail::StageSpecImpl* spec_;
  detail::InputPort* port_;
};

template <Message T>
class OutputDecl {
 public:
  OutputDecl(detail::StageSpecImpl* spec, detail::OutputPort* port) : spec_(spec), port_(port) {}
  OutputDecl& doc(std::string_view d) {
    spec_->set_output_doc(port_, d);
    return *this;
  }
  operator Output<T>() const { return Output<T>(port_); }

 private:
  detail::StageSpecImpl* spec_;
  detail::OutputPort* port_;
};

/// Where a stage declares its ports and parameters, in declare().
class StageSpec {
 public:
  explicit StageSpec(detail::StageSpecImpl* impl) : impl_(impl) {}

  template <Message T>
  InputDecl<T> input(std::string_view name) {
    return InputDecl<T>(impl_, impl_->add_input(name, detail::type_info_of<T>()));
  }
  template <Message T>
  OutputDecl<T> output(std::string_view name) {
    return OutputDecl<T>(impl_, impl_->add_output(name, detail::type_info_of<T>()));
  }
  /// Declares a parameter with its default. `const char*` defaults make strings.
  template <class T>
  requires(!detail::BindablePointer<T>) auto param(std::string_view name, T default_value) {
    using V = std::conditional_t<std::is_convertible_v<T, std::string_view> && !std::is_same_v<T, bool>,
                                 std::string, T>;
    auto slot = std::make_unique<detail::ParamSlot<V>>(name, V(std::move(default_value)));
    auto* raw = slot.get();
    impl_->add_param(std::move(slot));
    return ParamDecl<V>(raw);
  }
  /// Declares a parameter bound to `*target` (a member of the stage, or of its
  /// options): the member's value now is the default, and the graph's value is
  /// written to it before validate(). The member must outlive the stage's runs.
  /// (P is deduced from the argument, never given: `param<double>("x", 0)` is a
  /// default of 0, not a null member.)
  template <detail::BindablePointer P, class T = std::remove_pointer_t<P>>
  ParamDecl<T> param(std::string_view name, P target) {
    auto slot =
        std::make_unique<detail::ParamSlot<T>>(name, typename detail::ParamSlot<T>::BindTo{target});
    auto* raw = slot.get();
    impl_->add_param(std::move(slot));
    return ParamDecl<T>(raw);
  }

 private:
  detail::StageSpecImpl* impl_;
};

/// Base class of every stage. The runtime calls, in order: declare() once when
/// the stage is created (also by `alight plugins` and `alight validate`);
/// validate() once the graph's parameters are set (also by `alight validate`);
/// start() once before the first run, with parameters final; process() for each
/// run; stop() once after the last; report() when the run's report is written.
/// A stage never runs on two threads at once.
class Stage {
 public:
  virtual ~Stage() = default;
  virtual void declare(StageSpec& spec) = 0;
  /// Checks the parameters against each other (each one's range is checked
  /// already). An error here is a graph validation error naming the stage, so
  /// `alight validate` finds it; it must not open files or devices.
  virtual Status validate() const { return Status::ok(); }
  /// Opens files and devices, checks what needs them. An error
  /// here stops the graph before its first tick, with the message reported.
  virtual Status start(Context&) { return Status::ok(); }
  virtual Status process(Context& ctx) = 0;
  virtual void stop(Context&) {}
  virtual void report(Report&) const {}
};

}  // namespace alight
