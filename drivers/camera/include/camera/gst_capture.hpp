#pragma once
/// Frames from a GStreamer pipeline that ends in an appsink, pulled by a
/// capture thread of its own into a bounded FrameQueue. Plain C++ over
/// GStreamer: no framework types, and no GStreamer types in this header.
///
///     std::string error;
///     auto capture = camera::GstCapture::open({.pipeline = "videotestsrc ! appsink"}, error);
///     if (!capture || !capture->play(error)) { /* error names the pipeline */ }
///     while (auto frame = capture->queue().pop_wait(1s)) { ... }

#include <camera/clock_offset.hpp>
#include <camera/frame_queue.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace camera {

struct CaptureOptions {
  /// A gst-launch-1.0 description. Without an appsink, kSinkSuffix is appended;
  /// with several, the one named "sink" is used.
  std::string pipeline;
  size_t queue_frames = 4;  ///< frames held between the capture thread and the reader
  /// false: frames as the pipeline delivers them (a live source: at once; a
  /// file or other non-live source: at its rate on the pipeline's clock), the
  /// oldest dropped when the reader falls behind. true: as fast as the reader
  /// takes them, the pipeline waiting for room (nothing dropped: a file under
  /// a simulated clock).
  bool lockstep = false;
  bool loop = false;           ///< at the end of the stream, seek back to its start
  double start_timeout_s = 5;  ///< the longest the pipeline may take to preroll [s]
};

/// The pipeline that plays a video file as grey frames:
/// `filesrc location="PATH" ! decodebin ! videoconvert ! video/x-raw,format=GRAY8 ! appsink
/// name=sink`, the path quoted for gst-launch syntax.
std::string file_pipeline(const std::string& path);

class GstCapture {
 public:
  /// What is appended to a pipeline that has no appsink.
  static constexpr const char* kSinkSuffix =
      " ! videoconvert ! video/x-raw,format=GRAY8 ! appsink name=sink";

  /// Parses the pipeline and brings it to PAUSED (devices opened, a non-live
  /// pipeline prerolled). nullptr with `error` naming the pipeline and
  /// GStreamer's message when it does not parse or cannot start.
  static std::unique_ptr<GstCapture> open(const CaptureOptions& options, std::string& error);
  ~GstCapture();  ///< stops
  GstCapture(const GstCapture&) = delete;
  GstCapture& operator=(const GstCapture&) = delete;

  /// PLAYING, and the capture thread started. false with `error` as open().
  bool play(std::string& error);
  /// Ends the capture thread and the pipeline (NULL state); idempotent.
  void stop();

  FrameQueue& queue() { return *queue_; }
  /// The description launched: the user's, with kSinkSuffix where appended.
  const std::string& description() const { return description_; }
  bool sink_appended() const { return sink_appended_; }
  bool live() const { return live_; }
  /// The frame size negotiated at the appsink of a prerolled (non-live)
  /// pipeline; nullopt for a live one, whose caps come with its first frames.
  std::optional<std::pair<int, int>> negotiated_size() const { return negotiated_size_; }
  /// The `device` of the pipeline's v4l2src ("/dev/video0" where not set);
  /// empty without a v4l2src.
  const std::string& v4l2_device() const { return v4l2_device_; }

  /// reference − pipeline clock, measured now (see measure_clock_offset);
  /// nullopt when the pipeline has no clock (not PLAYING).
  std::optional<ClockOffset> measure_offset(const std::function<int64_t()>& reference,
                                            int samples) const;

  /// The end of the stream was reached and the pipeline does not loop.
  bool ended() const;
  /// Times the stream was played from its start again (looping).
  uint32_t passes() const;
  /// The newest error GStreamer posted on the pipeline's bus ("" none), and
  /// how many there were; take_new_error() returns those posted since it was
  /// last called ("; " between them), or nullopt.
  std::string last_error() const;
  uint64_t error_count() const;
  std::optional<std::string> take_new_error();

 private:
  struct Impl;
  explicit GstCapture(std::unique_ptr<Impl> impl);
  void run();

  std::unique_ptr<Impl> impl_;
  std::unique_ptr<FrameQueue> queue_;
  std::string description_, v4l2_device_;
  bool sink_appended_ = false, live_ = false;
  std::optional<std::pair<int, int>> negotiated_size_;
};

}  // namespace camera
