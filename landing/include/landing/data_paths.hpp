#pragma once
/// Where the landing system's data files are.

#include <string>

namespace landing {

/// `<prefix>/share/alight/<folder>/<file>`, found relative to the running
/// executable (an install prefix, or the build tree, which has the same layout),
/// else the source tree's `<folder>/<file>`.
std::string data_file(const std::string& folder, const std::string& file);

}  // namespace landing
