#pragma once
/// A read-only view of an 8-bit grey image: what the vision algorithms take,
/// so that they depend on neither the framework's messages nor OpenCV.

#include <cstddef>
#include <cstdint>

namespace landing::vision {

/// Row-major 8-bit grey levels; pixel (x, y) is at data[y * stride + x]. Pixel
/// centres are at integer coordinates (OpenCV's convention): pixel (x, y)
/// covers [x − ½, x + ½] × [y − ½, y + ½].
struct GreyView {
  const uint8_t* data = nullptr;
  int width = 0, height = 0;  ///< [px]
  ptrdiff_t stride = 0;       ///< bytes from one row to the next

  uint8_t at(int x, int y) const { return data[y * stride + x]; }
  const uint8_t* row(int y) const { return data + y * stride; }
  bool empty() const { return data == nullptr || width <= 0 || height <= 0; }
};

}  // namespace landing::vision
