#include <landing/data_paths.hpp>

#include <filesystem>

namespace fs = std::filesystem;

namespace landing {

std::string data_file(const std::string& folder, const std::string& file) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  for (fs::path base = exe.parent_path(); !base.empty() && base != base.root_path(); base = base.parent_path()) {
    const fs::path candidate = base / "share" / "alight" / folder / file;
    if (fs::exists(candidate, ec)) return candidate.string();
  }
  return (fs::path(ALIGHT_SOURCE_DIR) / folder / file).string();
}

}  // namespace landing
