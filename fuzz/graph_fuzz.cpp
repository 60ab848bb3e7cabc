// Graph files with their includes: the XML reader (graph_file.cpp) and the
// builder that creates stages, sets parameters, connects ports and checks it
// all (graph_builder.cpp), as `alight validate` runs them.
//
// Input: the top-level file, then, after each NUL byte, the next of the files
// it may include: a.xml, b.xml, sub/c.xml (in a temporary folder, beside
// top.xml). Stage types: the testkit's and the tutorial's plugins. <plugin> and
// <plugin_dir> elements are dropped before the build: loading a library runs
// its code, by design, and is not what is fuzzed here.

#include "fuzz_util.hpp"

#include "graph_builder.hpp"
#include "graph_file.hpp"

#include <algorithm>
#include <array>
#include <cstdio>

namespace {

const std::array<const char*, 4> kFiles = {"top.xml", "a.xml", "b.xml", "sub/c.xml"};

// Writes `text` to `path` when it differs from what the last call wrote there:
// removed first, since ext4 flushes a file rewritten in place to the disk when
// it is closed (3 ms a file).
void write(const std::filesystem::path& path, std::string_view text, std::string& last) {
  if (text == last) return;
  last = text;
  std::filesystem::remove(path);
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  std::fwrite(text.data(), 1, text.size(), f);
  std::fclose(f);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::filesystem::path dir = [] {
    std::filesystem::create_directories(alight::fuzz::temp_dir() / "sub");
    for (const char* f : kFiles) std::fclose(std::fopen((alight::fuzz::temp_dir() / f).c_str(), "wb"));
    return alight::fuzz::temp_dir();
  }();
  const std::vector<std::string_view> parts = alight::fuzz::split_at_nul(data, size);
  static std::array<std::string, kFiles.size()> written;
  for (size_t i = 0; i < kFiles.size(); ++i) write(dir / kFiles[i], i < parts.size() ? parts[i] : "", written[i]);

  std::vector<alight::Problem> problems;
  alight::detail::GraphDoc doc = alight::detail::parse_graph_text(parts[0], (dir / kFiles[0]).string(), problems);
  std::erase_if(doc.elements, [](const alight::detail::XmlElement& e) { return e.tag == "plugin" || e.tag == "plugin_dir"; });
  alight::LoadOptions options;
  options.default_plugin_dirs = false;
  options.plugin_dirs = {ALIGHT_FUZZ_PLUGIN_DIR, ALIGHT_PLUGIN_DIR};
  auto engine = alight::detail::build_engine(doc, options, problems);
  for (const alight::Problem& p : problems) (void)p.str();
  return 0;
}
