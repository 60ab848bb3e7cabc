#include <sim_camera/image_effects.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>

#include <jpeglib.h>

namespace sim_camera {
namespace {

/// The normalised Gaussian taps of σ [px], out to 3σ.
std::vector<float> gaussian_taps(double sigma) {
  const int half = std::max(1, static_cast<int>(std::ceil(3 * sigma)));
  std::vector<float> taps(2 * half + 1);
  double sum = 0;
  for (int i = -half; i <= half; ++i) sum += taps[i + half] = static_cast<float>(std::exp(-0.5 * i * i / (sigma * sigma)));
  for (float& t : taps) t = static_cast<float>(t / sum);
  return taps;
}

/// One pass of a separable blur: `in` along rows (`along_rows`) or columns
/// into `out`, the border extended by its edge value (light from beyond the
/// frame is like the light at its edge).
void blur_pass(std::span<const float> in, std::span<float> out, int width, int height,
               const std::vector<float>& taps, bool along_rows) {
  const int half = static_cast<int>(taps.size() / 2);
  const int n = along_rows ? width : height, lines = along_rows ? height : width;
  const size_t step = along_rows ? 1 : static_cast<size_t>(width);
  for (int line = 0; line < lines; ++line) {
    const size_t first = along_rows ? static_cast<size_t>(line) * width : static_cast<size_t>(line);
    for (int i = 0; i < n; ++i) {
      float sum = 0;
      for (int k = -half; k <= half; ++k) {
        const int j = std::clamp(i + k, 0, n - 1);
        sum += taps[k + half] * in[first + j * step];
      }
      out[first + i * step] = sum;
    }
  }
}

/// libjpeg's errors end here, not in its default exit().
struct JpegErrors {
  jpeg_error_mgr manager;
  std::jmp_buf escape;
  char message[JMSG_LENGTH_MAX];
};
void on_jpeg_error(j_common_ptr info) {
  auto* errors = reinterpret_cast<JpegErrors*>(info->err);
  (*info->err->format_message)(info, errors->message);
  std::longjmp(errors->escape, 1);
}

/// `pixels` through libjpeg's baseline codec at `quality` and back. (libjpeg
/// directly: OpenCV's codecs would load their hundred-odd libraries into
/// every graph with a simulated camera.)
std::optional<std::string> jpeg_round_trip(int quality, int width, int height,
                                           std::span<uint8_t> pixels) {
  unsigned char* encoded = nullptr;
  unsigned long encoded_size = 0;
  JpegErrors errors;
  jpeg_compress_struct out;
  jpeg_decompress_struct in;
  out.err = jpeg_std_error(&errors.manager);
  in.err = out.err;
  errors.manager.error_exit = on_jpeg_error;
  bool out_made = false, in_made = false;
  if (setjmp(errors.escape)) {
    if (out_made) jpeg_destroy_compress(&out);
    if (in_made) jpeg_destroy_decompress(&in);
    std::free(encoded);
    return std::string("JPEG: ") + errors.message;
  }
  jpeg_create_compress(&out);
  out_made = true;
  jpeg_mem_dest(&out, &encoded, &encoded_size);
  out.image_width = static_cast<JDIMENSION>(width);
  out.image_height = static_cast<JDIMENSION>(height);
  out.input_components = 1;
  out.in_color_space = JCS_GRAYSCALE;
  jpeg_set_defaults(&out);
  jpeg_set_quality(&out, quality, TRUE);
  jpeg_start_compress(&out, TRUE);
  while (out.next_scanline < out.image_height) {
    JSAMPROW row = pixels.data() + static_cast<size_t>(out.next_scanline) * width;
    jpeg_write_scanlines(&out, &row, 1);
  }
  jpeg_finish_compress(&out);
  jpeg_destroy_compress(&out);
  out_made = false;

  jpeg_create_decompress(&in);
  in_made = true;
  jpeg_mem_src(&in, encoded, encoded_size);
  jpeg_read_header(&in, TRUE);
  in.out_color_space = JCS_GRAYSCALE;
  jpeg_start_decompress(&in);
  if (in.output_width != static_cast<JDIMENSION>(width) ||
      in.output_height != static_cast<JDIMENSION>(height) || in.output_components != 1) {
    jpeg_destroy_decompress(&in);
    std::free(encoded);
    return "JPEG decoding gave another size";
  }
  while (in.output_scanline < in.output_height) {
    JSAMPROW row = pixels.data() + static_cast<size_t>(in.output_scanline) * width;
    jpeg_read_scanlines(&in, &row, 1);
  }
  jpeg_finish_decompress(&in);
  jpeg_destroy_decompress(&in);
  std::free(encoded);
  return std::nullopt;
}

}  // namespace

std::optional<std::string> ImageEffects::check() const {
  if (!(std::isfinite(defocus_px) && defocus_px >= 0 && defocus_px <= 20))
    return "defocus_px must be within [0, 20] px";
  if (!(std::isfinite(vignetting) && vignetting >= 0 && vignetting <= 0.9))
    return "vignetting must be within [0, 0.9]";
  if (!(std::isfinite(gamma) && gamma >= 0.2 && gamma <= 5)) return "gamma must be within [0.2, 5]";
  if (jpeg_quality < 0 || jpeg_quality > 100) return "jpeg_quality must be within [0, 100]";
  return std::nullopt;
}

void apply_optics(const ImageEffects& effects, int width, int height, double cx, double cy,
                  std::span<float> light, std::vector<float>& scratch) {
  if (effects.defocus_px > 0) {
    scratch.resize(light.size());
    const std::vector<float> taps = gaussian_taps(effects.defocus_px);
    blur_pass(light, scratch, width, height, taps, true);
    blur_pass(scratch, light, width, height, taps, false);
  }
  if (effects.vignetting > 0) {
    double corner2 = 0;
    for (const double x : {0.0, width - 1.0})
      for (const double y : {0.0, height - 1.0})
        corner2 = std::max(corner2, (x - cx) * (x - cx) + (y - cy) * (y - cy));
    const double k = effects.vignetting / corner2;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const double r2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
        light[static_cast<size_t>(y) * width + x] *= static_cast<float>(1 - k * r2);
      }
  }
}

std::optional<std::string> apply_encoding(const ImageEffects& effects, int width, int height,
                                          std::span<uint8_t> pixels) {
  if (effects.gamma != 1) {
    std::array<uint8_t, 256> curve;
    for (int v = 0; v < 256; ++v)
      curve[v] = static_cast<uint8_t>(std::lround(255 * std::pow(v / 255.0, 1 / effects.gamma)));
    for (uint8_t& p : pixels) p = curve[p];
  }
  if (effects.jpeg_quality > 0) return jpeg_round_trip(effects.jpeg_quality, width, height, pixels);
  return std::nullopt;
}

}  // namespace sim_camera
