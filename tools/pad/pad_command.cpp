// `alight pad`: the landing pad as a printable drawing at 1:1.

#include <sim_camera/pad_svg.hpp>

#include <landing/pad.hpp>

#include <alight/cli_checks.hpp>
#include <alight/plugin.hpp>

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <string>

namespace sim_camera {
namespace {

using alight::kExitOk;
constexpr int kExitBadInput = 1;

int pad_main(int argc, char** argv) try {
  CLI::App app{"Write the landing pad as a printable SVG drawing at 1:1, in millimetres.",
               "alight pad"};
  std::string pad_file = landing::Pad::default_path(), out_file;
  app.add_option("--pad", pad_file, "Pad file (default: the project's default pad)");
  app.add_option("--out", out_file, "SVG file to write, e.g. pad.svg")->required();
  app.footer(
      "Exit codes: 0 written, 1 bad input (unreadable or invalid pad file, cannot write), 2 "
      "usage.");
  if (auto code = alight::parse_arguments(app, argc, argv)) return *code;
  std::string error;
  const auto pad = landing::Pad::load(pad_file, error);
  if (!pad) {
    std::fprintf(stderr, "alight pad: %s\n", error.c_str());
    return kExitBadInput;
  }
  std::ofstream out(out_file, std::ios::binary);
  out << pad_svg(*pad);
  out.close();
  if (!out) {
    std::fprintf(stderr, "alight pad: %s: cannot write the drawing: %s\n", out_file.c_str(),
                 std::strerror(errno));
    return kExitBadInput;
  }
  return kExitOk;
} catch (const std::exception& e) {
  std::fprintf(stderr, "alight pad: %s\n", e.what());
  return kExitBadInput;
}

}  // namespace
}  // namespace sim_camera

ALIGHT_PLUGIN("pad", "1.0")
ALIGHT_PLUGIN_COMMANDS(ALIGHT_COMMAND("pad", "write the pad as a printable 1:1 SVG drawing",
                                      &sim_camera::pad_main))
