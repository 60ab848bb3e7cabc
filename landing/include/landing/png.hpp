#pragma once
/// Grey frames to PNG files, without an image library: the stages and commands
/// that write what the camera saw (vision.frame_writer, alight render) stay
/// light to load.

#include <cstdint>
#include <optional>
#include <string>

namespace landing {

/// Writes width × height 8-bit grey pixels (row-major) as a PNG file (colour
/// type 0, bit depth 8, each row filtered with PNG's "Up" filter, deflated by
/// zlib). Returns the problem, naming the file, or nothing on success.
std::optional<std::string> write_grey_png(const std::string& path, int width, int height,
                                          const uint8_t* pixels);

}  // namespace landing
