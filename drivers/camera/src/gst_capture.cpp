#include <camera/gst_capture.hpp>

#include "gst_common.hpp"

#include <gst/app/gstappsink.h>
#include <gst/gst.h>
#include <gst/video/video.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace camera {
namespace {

/// How long one pull from the appsink waits, so that the capture thread sees
/// a stop request soon [ns].
constexpr GstClockTime kPullWait = 50 * GST_MSECOND;

/// Every element of `bin` and the bins in it.
std::vector<GstElement*> elements_of(GstElement* top) {
  std::vector<GstElement*> found;
  if (!GST_IS_BIN(top)) {
    found.push_back(top);
    return found;
  }
  GstIterator* it = gst_bin_iterate_recurse(GST_BIN(top));
  GValue item = G_VALUE_INIT;
  bool done = false;
  while (!done) {
    switch (gst_iterator_next(it, &item)) {
      case GST_ITERATOR_OK:
        found.push_back(GST_ELEMENT(g_value_get_object(&item)));  // the bin keeps a reference
        g_value_reset(&item);
        break;
      case GST_ITERATOR_RESYNC:
        found.clear();
        gst_iterator_resync(it);
        break;
      default:
        done = true;
    }
  }
  g_value_unset(&item);
  gst_iterator_free(it);
  return found;
}

std::string factory_name(GstElement* element) {
  GstElementFactory* factory = gst_element_get_factory(element);
  const char* name = factory ? gst_plugin_feature_get_name(GST_PLUGIN_FEATURE(factory)) : nullptr;
  return name ? name : "";
}

}  // namespace

std::string file_pipeline(const std::string& path) {
  std::string quoted_path;
  for (char c : path) {
    if (c == '"' || c == '\\') quoted_path += '\\';
    quoted_path += c;
  }
  return "filesrc location=\"" + quoted_path +
         "\" ! decodebin ! videoconvert ! video/x-raw,format=GRAY8 ! appsink name=sink";
}

struct GstCapture::Impl {
  CaptureOptions options;
  GstElement* pipeline = nullptr;
  GstAppSink* sink = nullptr;  // owned by the pipeline
  GstBus* bus = nullptr;

  std::thread thread;
  std::atomic<bool> stopping{false};
  std::atomic<bool> ended{false};
  std::atomic<uint32_t> passes{0};
  std::mutex mutex;  // guards what follows, and wakes the thread at its end
  std::condition_variable wake;
  std::string last_error, new_errors;  // new_errors: those not yet taken, "; " between
  uint64_t errors = 0;

  ~Impl() {
    if (pipeline) {
      gst_element_set_state(pipeline, GST_STATE_NULL);
      gst_object_unref(pipeline);
    }
    if (bus) gst_object_unref(bus);
  }

  void note_error(std::string text) {
    std::lock_guard lock(mutex);
    new_errors += (new_errors.empty() ? "" : "; ") + text;
    last_error = std::move(text);
    ++errors;
  }

  /// Reads the bus: errors kept for the reader; warnings are not frames' business.
  void poll_bus() {
    while (GstMessage* message = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR)) {
      note_error(message_text(message));
      gst_message_unref(message);
    }
  }

  /// The first ERROR on the bus, waiting at most `timeout`; "" none.
  std::string bus_error(GstClockTime timeout) {
    GstMessage* message = gst_bus_timed_pop_filtered(bus, timeout, GST_MESSAGE_ERROR);
    if (!message) return "";
    std::string text = message_text(message);
    gst_message_unref(message);
    return text;
  }

  /// Waits for a state change to complete; "" on success, else why not.
  std::string wait_for_state(GstStateChangeReturn change, const char* state) {
    const GstClockTime timeout = static_cast<GstClockTime>(options.start_timeout_s * GST_SECOND);
    if (change == GST_STATE_CHANGE_ASYNC)
      change = gst_element_get_state(pipeline, nullptr, nullptr, timeout);
    if (change == GST_STATE_CHANGE_FAILURE) {
      std::string why = bus_error(0);
      return why.empty() ? std::string("failed to reach ") + state : why;
    }
    if (change == GST_STATE_CHANGE_ASYNC)
      return std::string("did not reach ") + state + " within start_timeout_s " +
             std::to_string(options.start_timeout_s) + " s";
    return "";
  }

  CapturedFrame convert(GstSample* sample, uint64_t index) const {
    CapturedFrame f;
    f.index = index;
    f.pass = passes.load();
    GstBuffer* buffer = gst_sample_get_buffer(sample);
    GstCaps* caps = gst_sample_get_caps(sample);
    GstVideoInfo info;
    gst_video_info_init(&info);
    if (!buffer || !caps || !gst_video_info_from_caps(&info, caps)) {
      std::strncpy(f.format, "unknown", sizeof f.format - 1);
      return f;
    }
    f.width = GST_VIDEO_INFO_WIDTH(&info);
    f.height = GST_VIDEO_INFO_HEIGHT(&info);
    std::strncpy(f.format, gst_video_format_to_string(GST_VIDEO_INFO_FORMAT(&info)),
                 sizeof f.format - 1);
    if (GST_BUFFER_PTS_IS_VALID(buffer)) {
      const GstClockTime pts = GST_BUFFER_PTS(buffer);
      f.pts_ns = static_cast<int64_t>(pts);
      const GstSegment* segment = gst_sample_get_segment(sample);
      const GstClockTime running = segment
                                       ? gst_segment_to_running_time(segment, GST_FORMAT_TIME, pts)
                                       : GST_CLOCK_TIME_NONE;
      const GstClockTime base = gst_element_get_base_time(GST_ELEMENT(sink));
      if (GST_CLOCK_TIME_IS_VALID(running) && GST_CLOCK_TIME_IS_VALID(base))
        f.clock_ns = static_cast<int64_t>(base + running);
    }
    if (GST_BUFFER_DURATION_IS_VALID(buffer))
      f.duration_ns = static_cast<int64_t>(GST_BUFFER_DURATION(buffer));
    f.offset = GST_BUFFER_OFFSET(buffer);  // GST_BUFFER_OFFSET_NONE is kNoOffset
    if (GST_VIDEO_INFO_FORMAT(&info) != GST_VIDEO_FORMAT_GRAY8) return f;
    GstVideoFrame frame;
    if (!gst_video_frame_map(&frame, &info, buffer, GST_MAP_READ)) return f;
    const auto* data = static_cast<const uint8_t*>(GST_VIDEO_FRAME_PLANE_DATA(&frame, 0));
    const int stride = GST_VIDEO_FRAME_PLANE_STRIDE(&frame, 0);
    f.pixels.resize(static_cast<size_t>(f.width) * f.height);
    for (int y = 0; y < f.height; ++y)
      std::memcpy(f.pixels.data() + static_cast<size_t>(y) * f.width,
                  data + static_cast<ptrdiff_t>(y) * stride, static_cast<size_t>(f.width));
    gst_video_frame_unmap(&frame);
    f.grey = true;
    return f;
  }
};

GstCapture::GstCapture(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

GstCapture::~GstCapture() {
  stop();
}

std::unique_ptr<GstCapture> GstCapture::open(const CaptureOptions& options, std::string& error) {
  if (const std::string& init = init_gstreamer(); !init.empty()) {
    error = init;
    return nullptr;
  }
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  // A pipeline without an appsink gets one; so does one that parses only
  // with it (a description ending in caps, "v4l2src ! video/x-raw,width=640").
  std::string description = options.pipeline;
  std::string parse_error;
  GstElement* top = parse_pipeline(description, parse_error);
  std::vector<GstElement*> sinks;
  const auto find_sinks = [&] {
    sinks.clear();
    for (GstElement* e : elements_of(top))
      if (GST_IS_APP_SINK(e)) sinks.push_back(e);
  };
  if (top) find_sinks();
  bool appended = false;
  if (sinks.empty()) {
    if (top) gst_object_unref(top);
    std::string ignored;
    top = parse_pipeline(description + kSinkSuffix, ignored);
    if (!top) {
      error = parse_error.empty() ? ignored : parse_error;
      return nullptr;
    }
    description += kSinkSuffix;
    appended = true;
    find_sinks();
  }
  if (!GST_IS_PIPELINE(top)) {  // one element (a bin) described alone
    GstElement* pipeline = gst_pipeline_new(nullptr);
    gst_bin_add(GST_BIN(pipeline), top);
    top = pipeline;
  }
  impl->pipeline = top;
  GstElement* sink = nullptr;
  if (sinks.size() == 1) {
    sink = sinks.front();
  } else {
    for (GstElement* e : sinks)
      if (std::strcmp(GST_ELEMENT_NAME(e), "sink") == 0) sink = e;
    if (!sink) {
      error = quoted(description) + " has " + std::to_string(sinks.size()) +
              " appsinks: name the one to read 'sink' (appsink name=sink)";
      return nullptr;
    }
  }
  impl->sink = GST_APP_SINK(sink);

  auto capture = std::unique_ptr<GstCapture>(new GstCapture(std::move(impl)));
  Impl& d = *capture->impl_;
  capture->description_ = description;
  capture->sink_appended_ = appended;
  for (GstElement* e : elements_of(d.pipeline)) {
    if (factory_name(e) != "v4l2src") continue;
    gchar* device = nullptr;
    g_object_get(e, "device", &device, nullptr);
    capture->v4l2_device_ = device ? device : "/dev/video0";
    g_free(device);
  }
  if (GstCaps* caps = gst_app_sink_get_caps(d.sink)) {
    gst_caps_unref(caps);  // the user's caps stand
  } else {
    GstCaps* grey = gst_caps_from_string("video/x-raw,format=GRAY8");
    gst_app_sink_set_caps(d.sink, grey);
    gst_caps_unref(grey);
  }
  gst_app_sink_set_max_buffers(d.sink, static_cast<guint>(options.queue_frames));
  d.bus = gst_element_get_bus(d.pipeline);

  const GstStateChangeReturn change = gst_element_set_state(d.pipeline, GST_STATE_PAUSED);
  capture->live_ = change == GST_STATE_CHANGE_NO_PREROLL;
  if (std::string why = d.wait_for_state(change, "PAUSED"); !why.empty()) {
    error = quoted(description) + " does not start: " + why;
    return nullptr;
  }
  // A live source's frames are wanted as soon as they are captured, and one
  // that waits for room loses frames in its device: the appsink drops the
  // oldest instead (seen as gaps in the buffers' numbers). A non-live one
  // plays at its rate on the clock unless the reader paces it, and waits for
  // room: it loses nothing by waiting.
  g_object_set(d.sink, "sync", (capture->live_ || options.lockstep) ? FALSE : TRUE, nullptr);
  gst_app_sink_set_drop(d.sink, capture->live_ && !options.lockstep ? TRUE : FALSE);
  // Prerolled, a non-live pipeline has negotiated its caps (a live one may or may not have).
  GstPad* pad = capture->live_ ? nullptr : gst_element_get_static_pad(GST_ELEMENT(d.sink), "sink");
  if (pad) {
    if (GstCaps* caps = gst_pad_get_current_caps(pad)) {
      GstVideoInfo info;
      if (gst_video_info_from_caps(&info, caps))
        capture->negotiated_size_ =
            std::pair(GST_VIDEO_INFO_WIDTH(&info), GST_VIDEO_INFO_HEIGHT(&info));
      gst_caps_unref(caps);
    }
    gst_object_unref(pad);
  }
  capture->queue_ = std::make_unique<FrameQueue>(
      options.queue_frames,
      options.lockstep ? FrameQueue::WhenFull::kWait : FrameQueue::WhenFull::kDropOldest);
  return capture;
}

bool GstCapture::play(std::string& error) {
  Impl& d = *impl_;
  const GstStateChangeReturn change = gst_element_set_state(d.pipeline, GST_STATE_PLAYING);
  if (std::string why = d.wait_for_state(change, "PLAYING"); !why.empty()) {
    error = quoted(description_) + " does not play: " + why;
    return false;
  }
  d.thread = std::thread([this] { run(); });
  return true;
}

void GstCapture::run() {
  Impl& d = *impl_;
  uint64_t index = 0;
  while (!d.stopping) {
    d.poll_bus();
    GstSample* sample = gst_app_sink_try_pull_sample(d.sink, kPullWait);
    if (!sample) {
      if (!gst_app_sink_is_eos(d.sink)) continue;
      if (d.options.loop &&
          gst_element_seek_simple(
              d.pipeline, GST_FORMAT_TIME,
              static_cast<GstSeekFlags>(GST_SEEK_FLAG_FLUSH | GST_SEEK_FLAG_ACCURATE), 0)) {
        ++d.passes;
        continue;
      }
      // An error that ended the stream is posted just before its end: the
      // bus is still read until the capture stops.
      d.ended = true;
      d.poll_bus();
      std::unique_lock lock(d.mutex);
      while (!d.wake.wait_for(lock, std::chrono::nanoseconds(kPullWait),
                              [&] { return d.stopping.load(); })) {
        lock.unlock();
        d.poll_bus();
        lock.lock();
      }
      break;
    }
    CapturedFrame frame = d.convert(sample, index++);
    gst_sample_unref(sample);
    if (!queue_->push(std::move(frame))) break;  // closed: stopping
  }
}

void GstCapture::stop() {
  if (!impl_) return;
  Impl& d = *impl_;
  {
    std::lock_guard lock(d.mutex);
    d.stopping = true;
  }
  d.wake.notify_all();
  if (queue_) queue_->close();
  if (d.thread.joinable()) d.thread.join();
  if (d.pipeline) gst_element_set_state(d.pipeline, GST_STATE_NULL);
}

std::optional<ClockOffset> GstCapture::measure_offset(const std::function<int64_t()>& reference,
                                                      int samples) const {
  GstClock* clock = gst_element_get_clock(impl_->pipeline);
  if (!clock) return std::nullopt;
  const ClockOffset offset = measure_clock_offset(
      reference, [clock] { return static_cast<int64_t>(gst_clock_get_time(clock)); }, samples);
  gst_object_unref(clock);
  return offset;
}

bool GstCapture::ended() const {
  return impl_->ended;
}
uint32_t GstCapture::passes() const {
  return impl_->passes;
}

std::string GstCapture::last_error() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->last_error;
}

uint64_t GstCapture::error_count() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->errors;
}

std::optional<std::string> GstCapture::take_new_error() {
  std::lock_guard lock(impl_->mutex);
  if (impl_->new_errors.empty()) return std::nullopt;
  return std::exchange(impl_->new_errors, std::string());
}

}  // namespace camera
