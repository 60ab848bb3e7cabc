#pragma once
/// Number checks for command-line options read with CLI11 (the `alight`
/// command and the subcommands of tools/), and their parse:
///
///     app.add_option("--duration", duration, "Seconds to run")
///         ->check(alight::within(alight::Bounds::above(0, 1e9)));
///
/// A value that is not finite or outside the bounds is refused before any work
/// starts, the option named: "--duration: 1e+10 is out of range (0, 1e+09]".

#include <alight/checks.hpp>
#include <alight/runtime.hpp>

#include <CLI/CLI.hpp>

#include <optional>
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

/// Parses a command's arguments. Nothing when the command goes on; else what
/// it returns: kExitOk after --help (printed), kExitUsage for a bad command
/// line (said on stderr).
///
///     if (auto code = alight::parse_arguments(app, argc, argv)) return *code;
inline std::optional<int> parse_arguments(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  return std::nullopt;
}

}  // namespace alight
