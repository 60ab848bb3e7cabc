#pragma once
// Finds, loads and checks plugin shared libraries. Plugins stay loaded for the
// life of the process: their stages' code lives there.

#include <alight/plugin.hpp>
#include <alight/record.hpp>
#include <alight/tap.hpp>

#include <deque>
#include <optional>
#include <string>
#include <vector>

namespace alight::detail {

struct LoadedPlugin {
  std::string path;  // canonical
  std::string name;
  std::string version;
  const alight_plugin_descriptor* descriptor = nullptr;  // nullptr for a plugin of tap codecs only
};

struct CommandEntry {
  const alight_command* command = nullptr;
  const LoadedPlugin* plugin = nullptr;
};

struct TapCodecEntry {
  const alight_tap_codec* codec = nullptr;
  const LoadedPlugin* plugin = nullptr;
};

struct RecordCodecEntry {
  const alight_record_codec* codec = nullptr;
  const LoadedPlugin* plugin = nullptr;
};

struct StageTypeEntry {
  const alight_stage_type* type = nullptr;
  const LoadedPlugin* plugin = nullptr;
};

class PluginRegistry {
 public:
  /// The process-wide registry.
  static PluginRegistry& instance();

  /// Loads one plugin file. Returns what is wrong, or nothing. Loading the same
  /// file twice is not an error.
  std::optional<std::string> load_file(const std::string& path);
  /// Loads `<dir>/<name>.so` from the first of `dirs` that has it; `name` is a
  /// file name, never a path.
  std::optional<std::string> load_named(const std::string& name, const std::vector<std::string>& dirs);
  /// Loads every `*.so` in `dirs`; problems are appended to `errors`.
  void load_all(const std::vector<std::string>& dirs, std::vector<std::string>& errors);

  std::optional<StageTypeEntry> find(std::string_view type_name) const;
  std::vector<StageTypeEntry> types() const;
  std::optional<CommandEntry> find_command(std::string_view name) const;
  const std::vector<CommandEntry>& commands() const { return commands_; }
  /// The tap codec for message type `message_type` (its kType), if a loaded plugin has one.
  std::optional<TapCodecEntry> find_codec(std::string_view message_type) const;
  const std::vector<TapCodecEntry>& codecs() const { return codecs_; }
  /// The record codec (lossless, alight/record.hpp) for `message_type`, if a loaded plugin has one.
  std::optional<RecordCodecEntry> find_record_codec(std::string_view message_type) const;
  const std::deque<LoadedPlugin>& plugins() const { return plugins_; }

  /// The plugin folder of this installation or build tree: `<exe>/../<libdir>/alight/plugins`,
  /// <libdir> as the build was configured (lib/x86_64-linux-gnu on Debian).
  static std::string builtin_dir();
  /// Folders from ALIGHT_PLUGIN_PATH (colon-separated), then the built-in folder.
  static std::vector<std::string> default_dirs();

 private:
  PluginRegistry() = default;
  std::optional<std::string> check_codecs(const std::string& path, const alight_tap_codec_table* table) const;
  std::optional<std::string> check_record_codecs(const std::string& path,
                                                 const alight_record_codec_table* table) const;
  std::optional<std::string> load_codecs_only(const std::string& canonical, const std::string& path,
                                              const alight_tap_codec_table* table,
                                              const alight_record_codec_table* records);
  void add_record_codecs(const alight_record_codec_table* table);
  std::deque<LoadedPlugin> plugins_;  // stable addresses: entries point back here
  std::vector<StageTypeEntry> types_;
  std::vector<CommandEntry> commands_;
  std::vector<TapCodecEntry> codecs_;
  std::vector<RecordCodecEntry> record_codecs_;
};

}  // namespace alight::detail
