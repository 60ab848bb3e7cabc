#pragma once
/// Number checks for command-line options read with CLI11 (the `alight`
/// command and the subcommands plugins provide):
///
///     app.add_option("--duration", duration, "Seconds to run")->check(alight::within(alight::Bounds::above(0, 1e9)));
///
/// A value that is not finite or outside the bounds is refused before any work
/// starts, the option named: "--duration: 1e+10 is out of range (0, 1e+09]".

#include <alight/checks.hpp>

#include <CLI/CLI.hpp>

#include <string>

namespace alight {

/// A CLI11 validator: the option's value is a finite number within `bounds`.
inline CLI::Validator within(const Bounds& bounds) {
  return CLI::Validator(
      [bounds](std::string& text) {
        const std::optional<std::string> err = check_number_text(text, bounds);
        return err ? *err : std::string();
      },
      "in " + bounds.text());
}

}  // namespace alight
