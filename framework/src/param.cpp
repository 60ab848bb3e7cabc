#include <alight/param.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace alight::detail {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\n')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\n')) s.remove_suffix(1);
  return s;
}

}  // namespace

std::optional<std::string> parse_value(std::string_view text, bool& out) {
  std::string_view t = trim(text);
  if (t == "true" || t == "1" || t == "yes" || t == "on") {
    out = true;
    return std::nullopt;
  }
  if (t == "false" || t == "0" || t == "no" || t == "off") {
    out = false;
    return std::nullopt;
  }
  return "'" + std::string(text) + "' is not a bool (true or false)";
}

std::optional<std::string> parse_value(std::string_view text, int64_t& out) {
  std::string_view t = trim(text);
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size())
    return "'" + std::string(text) + "' is not an integer";
  return std::nullopt;
}

std::optional<std::string> parse_value(std::string_view text, double& out) {
  std::string_view t = trim(text);
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size())
    return "'" + std::string(text) + "' is not a number";
  if (!std::isfinite(out)) return "'" + std::string(text) + "' is not a finite number";
  return std::nullopt;
}

std::optional<std::string> parse_value(std::string_view text, std::string& out) {
  out = std::string(text);
  return std::nullopt;
}

std::optional<std::string> parse_value(std::string_view text, std::vector<double>& out) {
  std::vector<double> values;
  std::string_view rest = trim(text);
  while (!rest.empty()) {
    size_t comma = rest.find(',');
    double v = 0;
    if (auto err = parse_value(rest.substr(0, comma), v))
      return "'" + std::string(text) + "' is not a comma-separated list of numbers";
    values.push_back(v);
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
  }
  out = std::move(values);
  return std::nullopt;
}

std::string format_value(bool v) { return v ? "true" : "false"; }
std::string format_value(int64_t v) { return std::to_string(v); }
std::string format_value(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
std::string format_value(const std::string& v) { return v; }
std::string format_value(const std::vector<double>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + format_value(v[i]);
  return s;
}

}  // namespace alight::detail

namespace alight {
void throw_no_message() {
  throw std::logic_error("input read with get() before any message arrived (use latest() and check)");
}
}  // namespace alight
