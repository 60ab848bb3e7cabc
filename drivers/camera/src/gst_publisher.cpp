#include <camera/gst_publisher.hpp>

#include "gst_common.hpp"

#include <gst/app/gstappsrc.h>

#include <algorithm>
#include <optional>

namespace camera {
namespace {

/// GstAppLeakyType's "downstream": the oldest queued buffer is dropped.
constexpr int kLeakDownstream = 2;

}  // namespace

std::string rtp_raw_sender(int port) {
  return "videoconvert ! video/x-raw,format=I420 ! rtpvrawpay mtu=1400 ! udpsink host=127.0.0.1 "
         "port=" +
         std::to_string(port) + " sync=false async=false";
}

std::string rtp_raw_receiver(int port, int width, int height) {
  // A receive buffer of several frames (166 kB each at 384x288), so that a burst
  // of a frame's packets is not dropped while the capture thread is busy.
  // Each frame is stamped at its arrival (udpsrc's timestamps): a frame sent late
  // arrives with a late stamp (docs/vehicle.md).
  const std::string w = std::to_string(width), h = std::to_string(height);
  return "udpsrc address=127.0.0.1 port=" + std::to_string(port) +
         " buffer-size=4194304 "
         "caps=\"application/x-rtp,media=video,clock-rate=90000,encoding-name=RAW,"
         "sampling=YCbCr-4:2:0,depth=(string)8,width=(string)" +
         w + ",height=(string)" + h +
         ",colorimetry=(string)BT601-5,payload=(int)96\" ! "
         "rtpvrawdepay ! videoconvert ! "
         "video/x-raw,format=GRAY8 ! "
         "appsink name=sink";
}

struct GstPublisher::Impl {
  GstElement* pipeline = nullptr;
  GstAppSrc* source = nullptr;
  GstBus* bus = nullptr;
  std::string description, failure;
  size_t frame_bytes = 0;
  // The first frame's stamp and running time: later frames are presented as far
  // after it as their stamps say.
  std::optional<int64_t> first_stamp_ns;
  GstClockTime first_running = 0, last_pts = 0;

  /// The pipeline's running time now [ns].
  GstClockTime running_time() const {
    GstClock* clock = gst_element_get_clock(pipeline);
    if (!clock) return 0;
    const GstClockTime now = gst_clock_get_time(clock);
    gst_object_unref(clock);
    const GstClockTime base = gst_element_get_base_time(pipeline);
    return now > base ? now - base : 0;
  }

  /// The presentation time of a frame stamped `stamp_ns`, never before the last one's.
  GstClockTime pts_of(int64_t stamp_ns) {
    if (!first_stamp_ns) {
      first_stamp_ns = stamp_ns;
      first_running = running_time();
      return last_pts = first_running;
    }
    const int64_t since = stamp_ns - *first_stamp_ns;
    const GstClockTime pts =
        since > 0 ? first_running + static_cast<GstClockTime>(since) : first_running;
    return last_pts = std::max(pts, last_pts + 1);
  }

  ~Impl() {
    if (pipeline) {
      if (source) gst_app_src_end_of_stream(source);
      gst_element_set_state(pipeline, GST_STATE_NULL);
    }
    if (source) gst_object_unref(source);
    if (bus) gst_object_unref(bus);
    if (pipeline) gst_object_unref(pipeline);
  }

  /// The description parsed, with an appsrc named src (put in front when it has none).
  bool parse(const std::string& wanted, std::string& error) {
    description = wanted;
    pipeline = parse_pipeline(description, error);
    if (pipeline && GST_IS_BIN(pipeline))
      source = GST_APP_SRC(gst_bin_get_by_name(GST_BIN(pipeline), "src"));
    if (pipeline && source && GST_IS_APP_SRC(source)) return true;
    if (pipeline) gst_object_unref(pipeline);
    if (source) gst_object_unref(source);
    pipeline = nullptr;
    source = nullptr;
    description = "appsrc name=src ! " + wanted;
    pipeline = parse_pipeline(description, error);
    if (pipeline) source = GST_APP_SRC(gst_bin_get_by_name(GST_BIN(pipeline), "src"));
    return pipeline && source;
  }

  void configure(const PublishOptions& o) {
    const std::string caps_text = "video/x-raw,format=GRAY8,width=" + std::to_string(o.width) +
                                  ",height=" + std::to_string(o.height) + ",framerate=" +
                                  std::to_string(static_cast<int>(o.rate_hz * 1000)) + "/1000";
    GstCaps* caps = gst_caps_from_string(caps_text.c_str());
    gst_app_src_set_caps(source, caps);
    gst_caps_unref(caps);
    // A live source (stamped by push()); it never blocks the graph: a full queue
    // drops its oldest frame.
    g_object_set(source, "format", GST_FORMAT_TIME, "is-live", TRUE, "do-timestamp", TRUE, "block",
                 FALSE, "max-buffers", static_cast<guint64>(o.queue_frames), "leaky-type",
                 kLeakDownstream, nullptr);
    frame_bytes = static_cast<size_t>(o.width) * static_cast<size_t>(o.height);
    bus = gst_element_get_bus(pipeline);
  }

  /// The first ERROR on the bus since the last look, waiting at most `timeout`; "" none.
  std::string bus_error(GstClockTime timeout) {
    GstMessage* message = gst_bus_timed_pop_filtered(bus, timeout, GST_MESSAGE_ERROR);
    if (!message) return {};
    std::string text = message_text(message);
    gst_message_unref(message);
    return text;
  }

  bool play(std::string& error) {
    const GstStateChangeReturn change = gst_element_set_state(pipeline, GST_STATE_PLAYING);
    if (change == GST_STATE_CHANGE_FAILURE) {
      std::string why = bus_error(0);
      error =
          quoted(description) + " does not play: " + (why.empty() ? "state change failed" : why);
      return false;
    }
    // Nothing waits for the pipeline to preroll: a live source's sink completes
    // its state change with the first frame; a later failure is on the bus.
    return true;
  }
};

std::unique_ptr<GstPublisher> GstPublisher::open(const PublishOptions& options,
                                                 std::string& error) {
  if (const std::string& init = init_gstreamer(); !init.empty()) {
    error = init;
    return nullptr;
  }
  if (options.width <= 0 || options.height <= 0 || !(options.rate_hz > 0) ||
      options.queue_frames < 1) {
    error = "frames of " + std::to_string(options.width) + "x" + std::to_string(options.height) +
            " px at a rate that is not positive, or no queue: nothing to publish";
    return nullptr;
  }
  std::unique_ptr<GstPublisher> publisher(new GstPublisher);
  publisher->impl_ = std::make_unique<Impl>();
  Impl& d = *publisher->impl_;
  if (!d.parse(options.pipeline, error)) {
    if (error.empty()) error = quoted(options.pipeline) + " has no appsrc named src";
    return nullptr;
  }
  d.configure(options);
  if (!d.play(error)) return nullptr;
  return publisher;
}

GstPublisher::~GstPublisher() = default;

bool GstPublisher::push(std::span<const uint8_t> pixels, int64_t stamp_ns, std::string& error) {
  Impl& d = *impl_;
  if (d.failure.empty()) d.failure = d.bus_error(0);
  if (!d.failure.empty()) {
    error = quoted(d.description) + " failed: " + d.failure;
    return false;
  }
  if (pixels.size() != d.frame_bytes) {
    error = "a frame of " + std::to_string(pixels.size()) + " bytes where the stream's are " +
            std::to_string(d.frame_bytes);
    return false;
  }
  GstBuffer* buffer = gst_buffer_new_allocate(nullptr, pixels.size(), nullptr);
  gst_buffer_fill(buffer, 0, pixels.data(), pixels.size());
  GST_BUFFER_OFFSET(buffer) = pushed_;
  GST_BUFFER_PTS(buffer) = d.pts_of(stamp_ns);
  if (gst_app_src_push_buffer(d.source, buffer) != GST_FLOW_OK) {  // takes the buffer
    error = quoted(d.description) + " does not take frames (flushing or at its end)";
    return false;
  }
  ++pushed_;
  return true;
}

}  // namespace camera
