#include "plugin_registry.hpp"

#include <alight/version.hpp>

#include <dlfcn.h>
#include <elf.h>
#include <fcntl.h>
#include <link.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <algorithm>
#include <deque>
#include <filesystem>
#include <system_error>

namespace fs = std::filesystem;

namespace alight::detail {

namespace {

/// What keeps the file at `path` from being a whole shared library of this
/// machine, read from its ELF headers; nothing when it looks whole. dlopen
/// maps a library's segments without reading them: one cut short (a copy
/// interrupted) would kill the process with SIGBUS at the first touch past
/// its end, so every header, segment and section must lie within the file.
std::optional<std::string> elf_problem(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return std::string("cannot open it: ") + std::strerror(errno);
  struct stat st {};
  const bool stat_ok = ::fstat(fd, &st) == 0;
  const uint64_t size = stat_ok ? static_cast<uint64_t>(st.st_size) : 0;
  auto read_at = [&](void* out, size_t n, uint64_t offset) {
    return offset <= size && n <= size - offset && ::pread(fd, out, n, static_cast<off_t>(offset)) == static_cast<ssize_t>(n);
  };
  auto reaches = [&](uint64_t offset, uint64_t length) { return offset > size || length > size - offset; };
  auto truncated = [&](const std::string& what, uint64_t end) {
    return "truncated: the file has " + std::to_string(size) + " bytes, " + what + " end at byte " + std::to_string(end);
  };
  std::optional<std::string> problem;
  ElfW(Ehdr) h{};
  if (!stat_ok) {
    problem = std::string("cannot read it: ") + std::strerror(errno);
  } else if (!read_at(&h, sizeof h, 0) || std::memcmp(h.e_ident, ELFMAG, SELFMAG) != 0) {
    problem = "not an ELF file";
  } else if (h.e_ident[EI_CLASS] != (sizeof(void*) == 8 ? ELFCLASS64 : ELFCLASS32) || h.e_type != ET_DYN) {
    problem = "not a shared library of this machine's kind";
  } else if (h.e_phentsize != sizeof(ElfW(Phdr)) || (h.e_shnum && h.e_shentsize != sizeof(ElfW(Shdr)))) {
    problem = "its ELF headers are damaged";
  } else if (reaches(h.e_phoff, uint64_t{h.e_phnum} * h.e_phentsize)) {
    problem = truncated("its program headers", h.e_phoff + uint64_t{h.e_phnum} * h.e_phentsize);
  } else if (reaches(h.e_shoff, uint64_t{h.e_shnum} * h.e_shentsize)) {
    problem = truncated("its section headers", h.e_shoff + uint64_t{h.e_shnum} * h.e_shentsize);
  }
  for (unsigned i = 0; !problem && i < h.e_phnum; ++i) {
    ElfW(Phdr) ph{};
    if (!read_at(&ph, sizeof ph, h.e_phoff + uint64_t{i} * sizeof ph)) problem = "cannot read its program headers";
    else if (reaches(ph.p_offset, ph.p_filesz)) problem = truncated("its segment " + std::to_string(i) + " would", ph.p_offset + ph.p_filesz);
  }
  for (unsigned i = 0; !problem && i < h.e_shnum; ++i) {
    ElfW(Shdr) sh{};
    if (!read_at(&sh, sizeof sh, h.e_shoff + uint64_t{i} * sizeof sh)) problem = "cannot read its section headers";
    else if (sh.sh_type != SHT_NOBITS && reaches(sh.sh_offset, sh.sh_size))
      problem = truncated("its section " + std::to_string(i) + " would", sh.sh_offset + sh.sh_size);
  }
  ::close(fd);
  return problem;
}

}  // namespace

PluginRegistry& PluginRegistry::instance() {
  static PluginRegistry registry;
  return registry;
}

std::optional<std::string> PluginRegistry::load_file(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return "plugin file '" + path + "' not found";
  if (!fs::is_regular_file(path, ec)) return "plugin '" + path + "' is not a file";
  std::string canonical = fs::canonical(path, ec).string();
  for (const LoadedPlugin& p : plugins_)
    if (p.path == canonical) return std::nullopt;

  if (auto problem = elf_problem(canonical)) return "'" + path + "' is not a shared library (" + *problem + ")";
  void* handle = dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    std::string err = dlerror();
    if (size_t at = err.find("undefined symbol: "); at != std::string::npos) {
      std::string symbol = err.substr(at + 18);
      return "plugin '" + path + "' cannot load: missing symbol " + symbol +
             " (built against another alight, or a library it needs is not linked)";
    }
    if (err.find("invalid ELF header") != std::string::npos || err.find("file too short") != std::string::npos)
      return "'" + path + "' is not a shared library";
    return "plugin '" + path + "' cannot load: " + err;
  }
  // A library that fails a check below stays loaded but unregistered: the
  // messages read its descriptor, and unloading code that may have run
  // constructors is not worth the risk.
  using Entry = const alight_plugin_descriptor* (*)();
  auto entry = reinterpret_cast<Entry>(dlsym(handle, ALIGHT_PLUGIN_SYMBOL));
  using CodecsEntry = const alight_tap_codec_table* (*)();
  auto codecs_entry = reinterpret_cast<CodecsEntry>(dlsym(handle, ALIGHT_TAP_CODECS_SYMBOL));
  using RecordsEntry = const alight_record_codec_table* (*)();
  auto records_entry = reinterpret_cast<RecordsEntry>(dlsym(handle, ALIGHT_RECORD_CODECS_SYMBOL));
  const alight_record_codec_table* records = records_entry ? records_entry() : nullptr;
  if (!entry && (codecs_entry || records_entry))
    return load_codecs_only(canonical, path, codecs_entry ? codecs_entry() : nullptr, records);
  if (!entry) {
    return "'" + path + "' is not an alight plugin (it does not export " ALIGHT_PLUGIN_SYMBOL
           "; use ALIGHT_PLUGIN in one of its sources)";
  }
  const alight_plugin_descriptor* d = entry();
  if (!d || d->magic != ALIGHT_PLUGIN_MAGIC) {
    return "'" + path + "' is not an alight plugin (bad descriptor)";
  }
  if (d->abi_version != ALIGHT_ABI_VERSION) {
    return "plugin '" + path + "' was built for alight ABI " + std::to_string(d->abi_version) +
           ", this alight (" ALIGHT_VERSION ") has ABI " + std::to_string(ALIGHT_ABI_VERSION) + ": rebuild the plugin";
  }
  std::string plugin_name = d->name ? d->name : "?";
  for (size_t i = 0; i < d->stage_count; ++i) {
    const alight_stage_type& t = d->stages[i];
    std::string type = t.type_name ? t.type_name : "";
    if (type.empty() || !t.create || !t.destroy) {
        return "plugin '" + path + "': stage entry " + std::to_string(i) + " is incomplete";
    }
    for (size_t j = 0; j < i; ++j)
      if (type == d->stages[j].type_name)
        return "plugin '" + path + "' defines stage type '" + type + "' twice";
    if (auto existing = find(type)) {
      return "plugin '" + path + "' defines stage type '" + type + "', already defined by plugin '" +
             existing->plugin->name + "' (" + existing->plugin->path + ")";
    }
  }
  using CommandsEntry = const alight_command_table* (*)();
  const alight_command_table* commands = nullptr;
  if (auto c = reinterpret_cast<CommandsEntry>(dlsym(handle, ALIGHT_COMMANDS_SYMBOL))) {
    commands = c();
    if (commands && commands->abi_version != ALIGHT_ABI_VERSION)
      return "plugin '" + path + "': its commands were built for alight ABI " + std::to_string(commands->abi_version);
    for (size_t i = 0; commands && i < commands->count; ++i)
      if (auto existing = find_command(commands->commands[i].name))
        return "plugin '" + path + "' defines command '" + commands->commands[i].name + "', already defined by plugin '" +
               existing->plugin->name + "'";
  }
  const alight_tap_codec_table* codecs = codecs_entry ? codecs_entry() : nullptr;
  if (auto err = check_codecs(path, codecs)) return err;
  if (auto err = check_record_codecs(path, records)) return err;
  plugins_.push_back(LoadedPlugin{canonical, plugin_name, d->version ? d->version : "", d});
  add_record_codecs(records);
  for (size_t i = 0; i < d->stage_count; ++i) types_.push_back(StageTypeEntry{&d->stages[i], &plugins_.back()});
  for (size_t i = 0; commands && i < commands->count; ++i)
    commands_.push_back(CommandEntry{&commands->commands[i], &plugins_.back()});
  for (size_t i = 0; codecs && i < codecs->count; ++i) codecs_.push_back(TapCodecEntry{&codecs->codecs[i], &plugins_.back()});
  return std::nullopt;
}

std::optional<std::string> PluginRegistry::check_codecs(const std::string& path, const alight_tap_codec_table* t) const {
  if (!t) return std::nullopt;
  if (t->abi_version != ALIGHT_ABI_VERSION)
    return "plugin '" + path + "': its tap codecs were built for alight ABI " + std::to_string(t->abi_version);
  for (size_t i = 0; i < t->count; ++i) {
    const alight_tap_codec& c = t->codecs[i];
    if (!c.message_type || !*c.message_type || !c.schema_name || !c.schema_idl || !c.serialize)
      return "plugin '" + path + "': tap codec " + std::to_string(i) + " is incomplete";
    for (size_t j = 0; j < i; ++j)
      if (std::string_view(c.message_type) == t->codecs[j].message_type)
        return "plugin '" + path + "' has two tap codecs for message type '" + c.message_type + "'";
    if (auto existing = find_codec(c.message_type))
      return "plugin '" + path + "' has a tap codec for message type '" + c.message_type +
             "', already provided by plugin '" + existing->plugin->name + "' (" + existing->plugin->path + ")";
  }
  return std::nullopt;
}

std::optional<std::string> PluginRegistry::load_codecs_only(
    const std::string& canonical, const std::string& path, const alight_tap_codec_table* t,
    const alight_record_codec_table* records) {
  if (!t && !records) return "'" + path + "' is not an alight plugin (its codec tables are empty)";
  if (auto err = check_codecs(path, t)) return err;
  if (auto err = check_record_codecs(path, records)) return err;
  const char* name = t && t->plugin               ? t->plugin
                     : records && records->plugin ? records->plugin
                                                  : "?";
  plugins_.push_back(LoadedPlugin{canonical, name, "", nullptr});
  for (size_t i = 0; t && i < t->count; ++i)
    codecs_.push_back(TapCodecEntry{&t->codecs[i], &plugins_.back()});
  add_record_codecs(records);
  return std::nullopt;
}

std::optional<std::string> PluginRegistry::check_record_codecs(
    const std::string& path, const alight_record_codec_table* t) const {
  if (!t) return std::nullopt;
  if (t->abi_version != ALIGHT_ABI_VERSION)
    return "plugin '" + path + "': its record codecs were built for alight ABI " +
           std::to_string(t->abi_version);
  for (size_t i = 0; i < t->count; ++i) {
    const alight_record_codec& c = t->codecs[i];
    if (!c.message_type || !*c.message_type || !c.layout || !c.encode || !c.decode || !c.send)
      return "plugin '" + path + "': record codec " + std::to_string(i) + " is incomplete";
    for (size_t j = 0; j < i; ++j)
      if (std::string_view(c.message_type) == t->codecs[j].message_type)
        return "plugin '" + path + "' has two record codecs for message type '" + c.message_type +
               "'";
    if (auto existing = find_record_codec(c.message_type))
      return "plugin '" + path + "' has a record codec for message type '" + c.message_type +
             "', already provided by plugin '" + existing->plugin->name + "' (" +
             existing->plugin->path + ")";
  }
  return std::nullopt;
}

void PluginRegistry::add_record_codecs(const alight_record_codec_table* t) {
  for (size_t i = 0; t && i < t->count; ++i)
    record_codecs_.push_back(RecordCodecEntry{&t->codecs[i], &plugins_.back()});
}

std::optional<RecordCodecEntry> PluginRegistry::find_record_codec(
    std::string_view message_type) const {
  for (const RecordCodecEntry& c : record_codecs_)
    if (message_type == c.codec->message_type) return c;
  return std::nullopt;
}

std::optional<TapCodecEntry> PluginRegistry::find_codec(std::string_view message_type) const {
  for (const TapCodecEntry& c : codecs_)
    if (message_type == c.codec->message_type) return c;
  return std::nullopt;
}

std::optional<std::string> PluginRegistry::load_named(const std::string& name,
                                                      const std::vector<std::string>& dirs) {
  // A name, not a path: a stage type "../../lib/libz.x" guessed its plugin as a
  // library outside the plugin folders, and loaded it.
  if (name.empty() || name.find('/') != std::string::npos)
    return "plugin name '" + name + "' is not a file name (a path goes in <plugin path=\"...\"/>)";
  for (const std::string& dir : dirs) {
    fs::path candidate = fs::path(dir) / (name + ".so");
    std::error_code ec;
    if (fs::exists(candidate, ec)) return load_file(candidate.string());
  }
  std::string searched;
  for (const std::string& dir : dirs) searched += (searched.empty() ? "" : ", ") + dir;
  return "plugin '" + name + "' not found (looked for " + name + ".so in: " + searched + ")";
}

void PluginRegistry::load_all(const std::vector<std::string>& dirs, std::vector<std::string>& errors) {
  for (const std::string& dir : dirs) {
    std::error_code ec;
    std::vector<fs::path> files;
    for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec))
      if (it->path().extension() == ".so") files.push_back(it->path());
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files)
      if (auto err = load_file(f.string())) errors.push_back(*err);
  }
}

std::optional<StageTypeEntry> PluginRegistry::find(std::string_view type_name) const {
  for (const StageTypeEntry& e : types_)
    if (type_name == e.type->type_name) return e;
  return std::nullopt;
}

std::optional<CommandEntry> PluginRegistry::find_command(std::string_view name) const {
  for (const CommandEntry& c : commands_)
    if (name == c.command->name) return c;
  return std::nullopt;
}

std::vector<StageTypeEntry> PluginRegistry::types() const {
  std::vector<StageTypeEntry> v = types_;
  std::sort(v.begin(), v.end(), [](const StageTypeEntry& a, const StageTypeEntry& b) {
    return std::string_view(a.type->type_name) < b.type->type_name;
  });
  return v;
}

std::string PluginRegistry::builtin_dir() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  // ALIGHT_PLUGIN_DIR_FROM_BIN: set by CMake from GNUInstallDirs (e.g.
  // "../lib/x86_64-linux-gnu/alight/plugins"), the same in the build tree and an install.
  return (exe.parent_path() / ALIGHT_PLUGIN_DIR_FROM_BIN).lexically_normal().string();
}

std::vector<std::string> PluginRegistry::default_dirs() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("ALIGHT_PLUGIN_PATH")) {
    std::string_view rest = env;
    while (!rest.empty()) {
      size_t colon = rest.find(':');
      std::string_view d = rest.substr(0, colon);
      if (!d.empty()) dirs.emplace_back(d);
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  std::string builtin = builtin_dir();
  if (!builtin.empty()) dirs.push_back(builtin);
  return dirs;
}

}  // namespace alight::detail
