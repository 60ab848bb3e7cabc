#pragma once
/// Frames out through a GStreamer pipeline that begins with an appsrc: an RTP
/// stream over UDP, a file, a window — the other end of GstCapture. The
/// simulated camera's frames go to a vehicle graph this way in the
/// hardware-in-the-loop rehearsal (docs/vehicle.md).

#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace camera {

struct PublishOptions {
  /// A pipeline that begins with `appsrc name=src`; one without an element
  /// named src gets "appsrc name=src ! " put in front.
  std::string pipeline;
  int width = 0, height = 0;  ///< of every frame [px]
  double rate_hz = 20;        ///< the frames' nominal rate (the caps' framerate)
  /// Frames the appsrc holds when the pipeline falls behind; beyond them the
  /// oldest is dropped, so that a slow stream never holds the graph.
  int queue_frames = 4;
};

/// The two ends of an RTP stream of raw video (RFC 4175, 4:2:0) over UDP to
/// `port` on 127.0.0.1: after the appsrc of a GstPublisher, and a GstCapture's
/// pipeline for frames of `width` × `height` (grey out again; the luma survives
/// the round trip to ±1 grey level).
std::string rtp_raw_sender(int port);
std::string rtp_raw_receiver(int port, int width, int height);

class GstPublisher {
 public:
  /// The pipeline parsed and playing; null with `error` naming the pipeline
  /// and GStreamer's own message when it does not parse or start.
  static std::unique_ptr<GstPublisher> open(const PublishOptions& options, std::string& error);
  ~GstPublisher();
  GstPublisher(const GstPublisher&) = delete;
  GstPublisher& operator=(const GstPublisher&) = delete;

  /// One grey frame, rows packed (width × height bytes), taken at `stamp_ns`
  /// (any clock): presented at the pipeline's running time of the first frame's
  /// push plus the time since the first frame's stamp, so that the stream's
  /// timestamps (an RTP stream's) space the frames as they were taken, not as
  /// they were pushed. Never waits. False with `error` for a frame of another
  /// size or a pipeline that has failed (the first error GStreamer posted).
  bool push(std::span<const uint8_t> pixels, int64_t stamp_ns, std::string& error);
  uint64_t pushed() const { return pushed_; }

 private:
  GstPublisher() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  uint64_t pushed_ = 0;
};

}  // namespace camera
