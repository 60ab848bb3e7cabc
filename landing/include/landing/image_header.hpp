#pragma once
/// An image's size read from its file's header, without decoding it: a 439 KB
/// PNG may hold 20000 x 20000 pixels (400 MB decoded), so a tool compares the
/// size with its camera's before it decodes. OpenCV (4.6) reads headers only
/// inside imread, which decodes at once.

#include <optional>
#include <string>
#include <string_view>

namespace landing {

struct ImageSize {
  int width = 0, height = 0;  ///< [px]
};

/// The size the header of `file` (an image file's bytes) gives, for PNG,
/// JPEG, BMP and PGM/PPM (binary or text); nullopt with `error` set ("not a
/// PNG, JPEG, BMP or PGM/PPM image", "a JPEG without a frame header") otherwise.
std::optional<ImageSize> image_size(std::string_view file, std::string& error);

}  // namespace landing
