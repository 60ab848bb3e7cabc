#include <sim_camera/data_paths.hpp>

#include <filesystem>

namespace fs = std::filesystem;

namespace sim_camera {

std::string default_camera_path() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  for (fs::path base = exe.parent_path(); !base.empty() && base != base.root_path();
       base = base.parent_path()) {
    const fs::path candidate = base / "share" / "alight" / "cameras" / "default_384x288.yaml";
    if (fs::exists(candidate, ec)) return candidate.string();
  }
  return ALIGHT_SOURCE_CAMERAS_DIR "/default_384x288.yaml";
}

}  // namespace sim_camera
