#include <landing/png.hpp>

#include <zlib.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string_view>
#include <vector>

namespace landing {

namespace {

void put_u32(std::vector<uint8_t>& out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<uint8_t>(v >> shift));
}

/// A chunk: length, type, data, CRC-32 of type and data (PNG specification, section 5.3).
void put_chunk(std::vector<uint8_t>& out, std::string_view type, const uint8_t* data, size_t size) {
  put_u32(out, static_cast<uint32_t>(size));
  const size_t type_at = out.size();
  out.insert(out.end(), type.begin(), type.end());
  out.insert(out.end(), data, data + size);
  const uLong crc = crc32(0L, out.data() + type_at, static_cast<uInt>(out.size() - type_at));
  put_u32(out, static_cast<uint32_t>(crc));
}

}  // namespace

std::optional<std::string> write_grey_png(const std::string& path, int width, int height,
                                          const uint8_t* pixels) {
  if (width <= 0 || height <= 0) return path + ": no pixels to write";
  const size_t w = static_cast<size_t>(width), h = static_cast<size_t>(height);
  // Filtered rows: a filter byte (2: Up, each byte minus the one above), then the row.
  std::vector<uint8_t> raw((w + 1) * h);
  for (size_t y = 0; y < h; ++y) {
    uint8_t* row = raw.data() + y * (w + 1);
    const uint8_t* in = pixels + y * w;
    row[0] = y == 0 ? 0 : 2;
    if (y == 0)
      std::memcpy(row + 1, in, w);
    else
      for (size_t x = 0; x < w; ++x) row[1 + x] = static_cast<uint8_t>(in[x] - in[x - w]);
  }
  uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
  std::vector<uint8_t> packed(packed_size);
  if (compress2(packed.data(), &packed_size, raw.data(), static_cast<uLong>(raw.size()), 6) != Z_OK)
    return path + ": cannot compress the image";

  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<uint8_t> header;
  put_u32(header, static_cast<uint32_t>(width));
  put_u32(header, static_cast<uint32_t>(height));
  header.insert(header.end(), {8, 0, 0, 0, 0});  // depth 8, grey, deflate, adaptive filters, no interlace
  put_chunk(png, "IHDR", header.data(), header.size());
  put_chunk(png, "IDAT", packed.data(), packed_size);
  put_chunk(png, "IEND", nullptr, 0);

  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!file) return path + ": cannot write (" + std::strerror(errno) + ")";
  if (std::fwrite(png.data(), 1, png.size(), file.get()) != png.size())
    return path + ": cannot write (" + std::strerror(errno) + ")";
  if (std::fclose(file.release()) != 0) return path + ": cannot write (" + std::strerror(errno) + ")";
  return std::nullopt;
}

}  // namespace landing
