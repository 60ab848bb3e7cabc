#pragma once
/// Stage parameters: declared in code with type, default, range, unit and a
/// one-line doc; given values in the graph file (`<param name= value=>`) or on the
/// command line (`--set stage.param=value`). Supported types: bool, int, int64_t,
/// double, std::string, std::vector<double> (written "1.5, 2, 3").
///
/// A parameter is best bound to the member it sets, so that its name, range and
/// doc are written once and nothing is copied in start():
///
///     spec.param("h_d1_m", &options_.h_d1).range(1, 50).unit("m").doc("approach height");
///
/// The member's value when declared is the default; the graph's value is written
/// to it before validate() and start().

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace alight {

namespace detail {

/// A declared parameter, type-erased for the graph loader.
class ParamBase {
 public:
  virtual ~ParamBase() = default;
  virtual std::string_view type_name() const = 0;
  /// Parses and range-checks `text`; on success stores it and returns nothing,
  /// otherwise returns what is wrong (the value is left unchanged).
  virtual std::optional<std::string> set(std::string_view text) = 0;
  virtual std::string value_string() const = 0;
  virtual std::string default_string() const = 0;
  /// "[lo, hi]", "one of a|b|c", "" when unbounded.
  virtual std::string range_string() const = 0;
  /// Whether the declared default satisfies the declared range (a plugin bug if not).
  virtual std::optional<std::string> check_default() const = 0;

  std::string name;
  std::string unit;
  std::string doc;
};

std::optional<std::string> parse_value(std::string_view text, bool& out);
std::optional<std::string> parse_value(std::string_view text, int64_t& out);
std::optional<std::string> parse_value(std::string_view text, double& out);
std::optional<std::string> parse_value(std::string_view text, std::string& out);
std::optional<std::string> parse_value(std::string_view text, std::vector<double>& out);
std::string format_value(bool v);
std::string format_value(int64_t v);
std::string format_value(double v);
std::string format_value(const std::string& v);
std::string format_value(const std::vector<double>& v);

template <class T>
struct ParamStorage {
  using type = T;
};
template <>
struct ParamStorage<int> {
  using type = int64_t;
};

template <class T>
constexpr std::string_view param_type_name() {
  if constexpr (std::is_same_v<T, bool>) return "bool";
  else if constexpr (std::is_same_v<T, int>) return "int";
  else if constexpr (std::is_same_v<T, int64_t>) return "int64";
  else if constexpr (std::is_same_v<T, double>) return "double";
  else if constexpr (std::is_same_v<T, std::string>) return "string";
  else return "double[]";
}

/// The types a parameter may have.
template <class T>
concept ParamType = std::is_same_v<T, bool> || std::is_same_v<T, int> ||
    std::is_same_v<T, int64_t> || std::is_same_v<T, double> || std::is_same_v<T, std::string> ||
    std::is_same_v<T, std::vector<double>>;

/// A pointer to a member a parameter can be bound to.
template <class P>
concept BindablePointer = std::is_pointer_v<P> && ParamType<std::remove_pointer_t<P>>;

template <class T>
class ParamSlot final : public ParamBase {
  static_assert(ParamType<T>,
                "parameter types: bool, int, int64_t, double, std::string, std::vector<double>");
  using Scalar = std::conditional_t<std::is_same_v<T, std::vector<double>>, double, T>;

 public:
  ParamSlot(std::string_view n, T def) : value(def), default_value(std::move(def)) { name = n; }
  /// A parameter bound to `*target`: its default is the target's value now, and
  /// every value set is written there too. (A tag, not an overload on T*: a
  /// default of `0` or `{}` must not become a null target.)
  struct BindTo {
    explicit BindTo(T* t) : target(t) {}
    T* target;
  };
  ParamSlot(std::string_view n, BindTo b) : ParamSlot(n, *b.target) { bound = b.target; }

  std::string_view type_name() const override { return param_type_name<T>(); }

  std::optional<std::string> set(std::string_view text) override {
    typename ParamStorage<T>::type parsed{};
    if (auto err = parse_value(text, parsed)) return err;
    if constexpr (std::is_same_v<T, int>) {
      if (parsed < INT32_MIN || parsed > INT32_MAX) return std::string("does not fit an int");
    }
    T v = static_cast<T>(parsed);
    if (auto err = check(v)) return err;
    value = std::move(v);
    if (bound) *bound = value;
    return std::nullopt;
  }
  std::string value_string() const override { return format(value); }
  std::string default_string() const override { return format(default_value); }
  std::string range_string() const override {
    std::string s = bounds_string();
    if (size) s += (s.empty() ? "" : ", ") + std::to_string(*size) + " values";
    return s;
  }
  std::string bounds_string() const {
    std::string s;
    if (min && max) s = "[" + format_scalar(*min) + ", " + format_scalar(*max) + "]";
    else if (min) s = ">= " + format_scalar(*min);
    else if (max) s = "<= " + format_scalar(*max);
    if (!choices.empty()) {
      s = "one of ";
      for (size_t i = 0; i < choices.size(); ++i) s += (i ? "|" : "") + format_scalar(choices[i]);
    }
    return s;
  }
  std::optional<std::string> check_default() const override { return check(default_value); }

  std::optional<std::string> check(const T& v) const {
    if constexpr (std::is_same_v<T, std::vector<double>>) {
      if (size && v.size() != *size)
        return "needs " + std::to_string(*size) + " values, got " + std::to_string(v.size());
      for (double x : v)
        if (auto err = check_scalar(x)) return err;
      return std::nullopt;
    } else {
      return check_scalar(v);
    }
  }

  T value;
  T default_value;
  T* bound = nullptr;  ///< the stage's member this parameter sets, if any
  std::optional<Scalar> min, max;
  std::vector<Scalar> choices;
  std::optional<size_t> size;

 private:
  std::optional<std::string> check_scalar(const Scalar& x) const {
    if constexpr (!std::is_same_v<Scalar, bool> && !std::is_same_v<Scalar, std::string>) {
      if ((min && x < *min) || (max && x > *max))
        return format_scalar(x) + " is out of range " + bounds_string();
    }
    if (!choices.empty()) {
      for (const Scalar& c : choices)
        if (c == x) return std::nullopt;
      return "'" + format_scalar(x) + "' is not " + bounds_string();
    }
    return std::nullopt;
  }
  static std::string format_scalar(const Scalar& x) {
    return format_value(static_cast<typename ParamStorage<Scalar>::type>(x));
  }
  static std::string format(const T& x) { return format_value(static_cast<typename ParamStorage<T>::type>(x)); }
};

}  // namespace detail

/// A stage's handle on one of its parameters. Read it with `*p` or `p->`; the
/// value is final from start() on.
template <class T>
class Param {
 public:
  Param() = default;
  explicit Param(const detail::ParamSlot<T>* slot) : slot_(slot) {}
  const T& operator*() const { return slot_->value; }
  const T* operator->() const { return &slot_->value; }
  const T& get() const { return slot_->value; }

 private:
  const detail::ParamSlot<T>* slot_ = nullptr;
};

/// Returned by StageSpec::param(): sets range, unit and doc, then converts to Param<T>.
template <class T>
class ParamDecl {
  using Scalar = std::conditional_t<std::is_same_v<T, std::vector<double>>, double, T>;

 public:
  explicit ParamDecl(detail::ParamSlot<T>* slot) : slot_(slot) {}
  ParamDecl& range(Scalar lo, Scalar hi) {
    slot_->min = lo;
    slot_->max = hi;
    return *this;
  }
  ParamDecl& at_least(Scalar lo) {
    slot_->min = lo;
    return *this;
  }
  ParamDecl& at_most(Scalar hi) {
    slot_->max = hi;
    return *this;
  }
  ParamDecl& one_of(std::vector<Scalar> choices) {
    slot_->choices = std::move(choices);
    return *this;
  }
  /// For std::vector<double> parameters: the number of values required.
  ParamDecl& size(size_t n) {
    slot_->size = n;
    return *this;
  }
  ParamDecl& unit(std::string_view u) {
    slot_->unit = u;
    return *this;
  }
  ParamDecl& doc(std::string_view d) {
    slot_->doc = d;
    return *this;
  }
  operator Param<T>() const { return Param<T>(slot_); }

 private:
  detail::ParamSlot<T>* slot_;
};

}  // namespace alight
