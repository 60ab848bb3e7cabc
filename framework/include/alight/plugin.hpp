#pragma once
/// The plugin entry point: an explicit `extern "C"` descriptor that the loader
/// finds with dlsym and checks. Nothing depends on static initialisers, so no
/// linker can silently drop a stage.
///
///     ALIGHT_PLUGIN("tutorial", "1.0",
///                   ALIGHT_STAGE(NoisySource, "tutorial.noisy_source", "sine plus noise"),
///                   ALIGHT_STAGE(Lowpass, "tutorial.lowpass", "first-order low-pass"))
///
/// and, optionally, subcommands of `alight` (the modules of tools/ have commands
/// and no stages: `ALIGHT_PLUGIN("detect", "1.0")`):
///
///     ALIGHT_PLUGIN_COMMANDS(ALIGHT_COMMAND("detect", "find the pad in images", &detect_main))

#include <alight/stage.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>

/// Bumped whenever a change to the public headers breaks binary compatibility.
#define ALIGHT_ABI_VERSION 1u
#define ALIGHT_PLUGIN_MAGIC 0x414c4754u /* "ALGT" */
#define ALIGHT_PLUGIN_SYMBOL "alight_plugin_v1"
#define ALIGHT_COMMANDS_SYMBOL "alight_plugin_commands_v1"

extern "C" {

/// One stage type a plugin provides.
struct alight_stage_type {
  const char* type_name;  ///< "plugin.stage", unique across all loaded plugins
  const char* doc;        ///< one line
  /// Creates a stage; on failure returns nullptr with a message in `error`. Never throws.
  alight::Stage* (*create)(char* error, size_t error_size);
  void (*destroy)(alight::Stage*);
};

struct alight_plugin_descriptor {
  uint32_t magic;        ///< ALIGHT_PLUGIN_MAGIC
  uint32_t abi_version;  ///< ALIGHT_ABI_VERSION the plugin was built with
  const char* name;
  const char* version;
  size_t stage_count;
  const alight_stage_type* stages;
};

/// A subcommand of `alight` that a loaded module provides (`alight detect ...`):
/// the programs of tools/, so that the framework's command line knows nothing
/// of the landing system.
struct alight_command {
  const char* name;  ///< the subcommand, e.g. "detect"
  const char* doc;   ///< one line, for `alight --help`
  /// Runs it; argv[0] is "alight <name>". Returns the process exit code. Must not throw.
  int (*main)(int argc, char** argv);
};

struct alight_command_table {
  uint32_t abi_version;  ///< ALIGHT_ABI_VERSION
  size_t count;
  const alight_command* commands;
};

}  // extern "C"

namespace alight::detail {

template <class S>
Stage* create_stage(char* error, size_t error_size) noexcept {
  try {
    return new S();
  } catch (const std::exception& e) {
    std::snprintf(error, error_size, "%s", e.what());
  } catch (...) {
    std::snprintf(error, error_size, "unknown exception");
  }
  return nullptr;
}

template <class S>
void destroy_stage(Stage* s) noexcept {
  delete static_cast<S*>(s);
}

}  // namespace alight::detail

#define ALIGHT_STAGE(CLASS, TYPE_NAME, DOC) \
  alight_stage_type { TYPE_NAME, DOC, &::alight::detail::create_stage<CLASS>, &::alight::detail::destroy_stage<CLASS> }

#define ALIGHT_PLUGIN(NAME, VERSION, ...)                                                   \
  extern "C" __attribute__((visibility("default"))) const alight_plugin_descriptor*         \
  alight_plugin_v1() {                                                                      \
    static const alight_stage_type kTypes[] = {__VA_ARGS__};                                \
    static const alight_plugin_descriptor kDescriptor{ALIGHT_PLUGIN_MAGIC, ALIGHT_ABI_VERSION, \
                                                      NAME, VERSION,                        \
                                                      sizeof(kTypes) / sizeof(kTypes[0]), kTypes}; \
    return &kDescriptor;                                                                    \
  }

#define ALIGHT_COMMAND(NAME, DOC, MAIN) \
  alight_command { NAME, DOC, MAIN }

#define ALIGHT_PLUGIN_COMMANDS(...)                                                         \
  extern "C" __attribute__((visibility("default"))) const alight_command_table*             \
  alight_plugin_commands_v1() {                                                             \
    static const alight_command kCommands[] = {__VA_ARGS__};                                \
    static const alight_command_table kTable{ALIGHT_ABI_VERSION,                            \
                                             sizeof(kCommands) / sizeof(kCommands[0]), kCommands}; \
    return &kTable;                                                                         \
  }
