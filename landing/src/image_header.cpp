#include <landing/image_header.hpp>

#include <cctype>
#include <cstdint>

namespace landing {
namespace {

uint32_t big_endian(std::string_view b, size_t at, int bytes) {
  uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v = v << 8 | static_cast<unsigned char>(b[at + i]);
  return v;
}

int32_t little_endian32(std::string_view b, size_t at) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = v << 8 | static_cast<unsigned char>(b[at + i]);
  return static_cast<int32_t>(v);
}

std::optional<ImageSize> sized(int64_t width, int64_t height, std::string_view format, std::string& error) {
  if (width <= 0 || height <= 0 || width > INT32_MAX || height > INT32_MAX) {
    error = "a " + std::string(format) + " header with a size of " + std::to_string(width) + " x " +
            std::to_string(height) + " px";
    return std::nullopt;
  }
  return ImageSize{static_cast<int>(width), static_cast<int>(height)};
}

// PNG: the signature, then the IHDR chunk: length, "IHDR", width, height (big-endian).
std::optional<ImageSize> png(std::string_view f, std::string& error) {
  if (f.size() < 24 || f.substr(12, 4) != "IHDR") {
    error = "a PNG without its IHDR header";
    return std::nullopt;
  }
  return sized(big_endian(f, 16, 4), big_endian(f, 20, 4), "PNG", error);
}

// JPEG: segments after SOI (FF D8), each FF, a marker, a big-endian length;
// a start of frame (C0-CF but C4, C8, CC) holds precision, height, width.
std::optional<ImageSize> jpeg(std::string_view f, std::string& error) {
  size_t at = 2;
  while (at + 4 <= f.size()) {
    if (static_cast<unsigned char>(f[at]) != 0xff) break;
    const unsigned marker = static_cast<unsigned char>(f[at + 1]);
    if (marker == 0xff) {  // fill byte
      ++at;
      continue;
    }
    const size_t length = big_endian(f, at + 2, 2);
    const bool frame = marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc;
    if (frame) {
      if (at + 9 > f.size()) break;
      return sized(big_endian(f, at + 7, 2), big_endian(f, at + 5, 2), "JPEG", error);
    }
    if (marker == 0xd9 || marker == 0xda || length < 2) break;  // end of image, scan data, or damage
    at += 2 + length;
  }
  error = "a JPEG without a frame header";
  return std::nullopt;
}

// BMP: "BM", then at 18 the width and at 22 the height (negative: top-down), little-endian.
std::optional<ImageSize> bmp(std::string_view f, std::string& error) {
  if (f.size() < 26) {
    error = "a BMP without its header";
    return std::nullopt;
  }
  const int64_t height = little_endian32(f, 22);
  return sized(little_endian32(f, 18), height < 0 ? -height : height, "BMP", error);
}

// PGM/PPM: "P2".."P6", then width and height as decimal text, with # comments.
std::optional<ImageSize> pnm(std::string_view f, std::string& error) {
  size_t at = 2;
  int64_t values[2] = {0, 0};
  for (int64_t& v : values) {
    for (;;) {
      while (at < f.size() && std::isspace(static_cast<unsigned char>(f[at]))) ++at;
      if (at < f.size() && f[at] == '#') {
        while (at < f.size() && f[at] != '\n') ++at;
        continue;
      }
      break;
    }
    if (at >= f.size() || !std::isdigit(static_cast<unsigned char>(f[at]))) {
      error = "a PGM/PPM without its size";
      return std::nullopt;
    }
    for (; at < f.size() && std::isdigit(static_cast<unsigned char>(f[at])) && v <= INT32_MAX; ++at)
      v = v * 10 + (f[at] - '0');
  }
  return sized(values[0], values[1], "PGM/PPM", error);
}

}  // namespace

std::optional<ImageSize> image_size(std::string_view f, std::string& error) {
  if (f.substr(0, 8) == "\x89PNG\r\n\x1a\n") return png(f, error);
  if (f.size() >= 3 && f.substr(0, 2) == "\xff\xd8") return jpeg(f, error);
  if (f.substr(0, 2) == "BM") return bmp(f, error);
  if (f.size() >= 2 && f[0] == 'P' && f[1] >= '2' && f[1] <= '6' && f[1] != '4') return pnm(f, error);
  error = "not a PNG, JPEG, BMP or PGM/PPM image";
  return std::nullopt;
}

}  // namespace landing
