#pragma once
/// One frame as it left a GStreamer pipeline's appsink: grey pixels and the
/// buffer's timing, before it is stamped on a graph's clock.

#include <cstdint>
#include <limits>
#include <vector>

namespace camera {

struct CapturedFrame {
  /// GStreamer's "no offset" (GST_BUFFER_OFFSET_NONE).
  static constexpr uint64_t kNoOffset = std::numeric_limits<uint64_t>::max();

  int width = 0, height = 0;    ///< [px]
  bool grey = false;            ///< the appsink's format was GRAY8 (else `pixels` is empty)
  std::vector<uint8_t> pixels;  ///< width * height grey levels, rows packed (no stride)
  int64_t pts_ns = -1;          ///< the buffer's presentation timestamp [ns]; -1: none
  int64_t duration_ns = -1;     ///< the buffer's duration [ns]; -1: none
  /// The pipeline clock's time at the PTS: base time + running time of the
  /// PTS in the sample's segment [ns]; -1 where PTS or clock are unknown.
  int64_t clock_ns = -1;
  uint64_t offset =
      kNoOffset;         ///< the buffer's offset: the source's frame number where it sets one
  uint64_t index = 0;    ///< frames pulled from the appsink before this one
  uint32_t pass = 0;     ///< times the file was played before this frame (looping)
  char format[16] = {};  ///< the appsink's video format ("GRAY8", ...)
};

}  // namespace camera
