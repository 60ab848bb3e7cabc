// Image file headers (landing/src/image_header.cpp): the size of a PNG,
// JPEG, BMP or PGM/PPM read before anything is decoded. Input: the file's bytes.
// Checked beyond "no crash": a size given is positive.

#include <landing/image_header.hpp>

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string error;
  const auto s = landing::image_size(std::string_view(reinterpret_cast<const char*>(data), size), error);
  if (s && (s->width <= 0 || s->height <= 0)) std::abort();
  if (!s && error.empty()) std::abort();
  return 0;
}
