// The plugin `camera`: camera.gstreamer (frames from any GStreamer pipeline)
// and replay.video (a video file played as a camera), both over GstCapture;
// camera.stream (frames out to a pipeline) over GstPublisher.

#include <camera/exposure_writer.hpp>
#include <camera/gst_capture.hpp>
#include <camera/gst_publisher.hpp>
#include <camera/v4l2_controls.hpp>

#include <landing/camera_model.hpp>
#include <landing/messages.hpp>

#include <alight/alight.hpp>
#include <alight/checks.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

namespace camera {
namespace {

/// Samples of the offset between the graph's clock and the pipeline's at
/// start and at stop; the narrowest bracket is kept (measure_clock_offset).
constexpr int kOffsetSamples = 64;

std::string size_text(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

/// What a frame source did, for the report.
struct SourceCounts {
  uint64_t received = 0;        ///< frames pulled from the pipeline
  uint64_t sent = 0;            ///< frames sent as images
  uint64_t dropped_gaps = 0;    ///< missing from the buffers' numbers: lost before the appsink
  uint64_t late = 0;            ///< sent more than late_ms after their stamp (realtime)
  uint64_t refused_size = 0;    ///< frames of another size than the camera file's
  uint64_t refused_format = 0;  ///< frames that are not GRAY8
  uint64_t unstamped = 0;       ///< frames without a timestamp, stamped on arrival
  uint64_t timeouts = 0;        ///< runs that ended in an error for want of frames
};

/// Frames of a GStreamer pipeline as landing::Image messages: what
/// camera.gstreamer and replay.video share. Under the realtime clock the
/// pipeline runs on its own (a capture thread fills a bounded queue, the
/// oldest dropped when the graph falls behind) and each run sends every
/// frame queued, stamped on the graph's clock from its buffer timestamp.
/// Under the sim clock the pipeline runs in lockstep: each run takes the
/// next frame (waiting up to timeout_s of wall-clock time), stamped from its
/// timestamp relative to the first frame.
class FrameSourceStage : public alight::Stage {
 protected:
  /// The image output and the parameters both stage types have.
  /// `shutter_ms`: the shutter parameter's default; `until`: when the shutter
  /// and gain parameters stop applying ("": never).
  void declare_source(alight::StageSpec& spec, double shutter_ms, const std::string& until) {
    shutter_ms_ = shutter_ms;
    spec.param("shutter_ms", &shutter_ms_)
        .range(0, 1000)
        .unit("ms")
        .doc("exposure time the frames carry" + until + "; 0: unknown");
    spec.param("gain", &gain_).range(0.001, 1000).doc("gain the frames carry" + until);
    image_ = spec.output<landing::Image>("image").doc(
        "8-bit grey frame, stamped with its time on the graph's clock");
    spec.param("camera_file", &camera_file_)
        .doc(
            "calibration the frames belong to, OpenCV YAML; frames of another size "
            "are refused; empty: "
            "<prefix>/share/alight/cameras/default_384x288.yaml");
    spec.param("queue_frames", &queue_frames_)
        .range(1, 64)
        .doc("frames held between the capture thread and the graph (oldest dropped when full)");
    spec.param("timeout_s", &timeout_s_)
        .range(0.01, 3600)
        .unit("s")
        .doc("no frame for this long: a stage error each run while it lasts");
    spec.param("start_timeout_s", &start_timeout_s_)
        .range(0.1, 600)
        .unit("s")
        .doc("the longest the pipeline may take to start");
    spec.param("late_ms", &late_ms_)
        .range(0.1, 1e5)
        .unit("ms")
        .doc("a frame sent later than this after its stamp counts as late (realtime)");
  }

  /// Opens and plays the pipeline; reads the camera file first.
  alight::Status start_source(alight::Context& ctx, CaptureOptions options) {
    name_ = ctx.stage_name();
    lockstep_ = ctx.clock() == alight::ClockKind::kSim;
    const std::string path = camera_file_.empty() ? landing::CameraModel::default_path()
                                                  : ctx.resolve_path(camera_file_);
    std::string error;
    auto model = landing::CameraModel::load(path, error);
    if (!model) return alight::Status::error("camera_file: " + error);
    camera_path_ = path;
    width_ = model->width();
    height_ = model->height();

    options.queue_frames = static_cast<size_t>(queue_frames_);
    options.lockstep = lockstep_;
    options.start_timeout_s = start_timeout_s_;
    capture_ = GstCapture::open(options, error);
    if (!capture_) return alight::Status::error(error);
    if (auto size = capture_->negotiated_size();
        size && (size->first != width_ || size->second != height_)) {
      return alight::Status::error("pipeline '" + capture_->description() + "': frames of " +
                                   size_text(size->first, size->second) + ", but camera file '" +
                                   camera_path_ + "' is " + size_text(width_, height_));
    }
    if (!capture_->play(error)) return alight::Status::error(error);
    if (!lockstep_) offset_at_start_ = measure_offset(ctx);
    last_frame_ = ctx.now();
    return alight::Status::ok();
  }

  /// This run's frames: every frame queued (realtime), or the next (sim).
  alight::Status process_source(alight::Context& ctx) {
    if (std::optional<std::string> error = capture_->take_new_error())
      return alight::Status::error("pipeline error: " + *error);
    return lockstep_ ? next_in_lockstep(ctx) : queued_frames(ctx);
  }

  void stop_source(alight::Context& ctx) {
    if (!capture_) return;
    if (!lockstep_) offset_at_stop_ = measure_offset(ctx);
    capture_->stop();
  }

  /// The report's object for this stage: counts, the clocks' offsets.
  nlohmann::json source_report() const {
    nlohmann::json j;
    j["received"] = counts_.received;
    j["sent"] = counts_.sent;
    j["dropped"] = {{"queue", capture_ ? capture_->queue().dropped() : 0},
                    {"gaps", counts_.dropped_gaps}};
    j["late"] = counts_.late;
    j["refused"] = {{"size", counts_.refused_size}, {"format", counts_.refused_format}};
    j["unstamped"] = counts_.unstamped;
    j["timeouts"] = counts_.timeouts;
    if (!capture_) return j;
    j["pipeline"] = capture_->description();
    j["sink_appended"] = capture_->sink_appended();
    j["live"] = capture_->live();
    j["lockstep"] = lockstep_;
    j["passes"] = capture_->passes() + 1;
    j["pipeline_errors"] = capture_->error_count();
    if (!capture_->last_error().empty()) j["last_pipeline_error"] = capture_->last_error();
    if (offset_at_start_) {
      j["clock"] = {{"offset_ns", offset_at_start_->offset_ns},
                    {"uncertainty_ns", offset_at_start_->uncertainty_ns}};
      if (offset_at_stop_) {
        j["clock"]["drift_ns"] = offset_at_stop_->offset_ns - offset_at_start_->offset_ns;
        j["clock"]["uncertainty_at_stop_ns"] = offset_at_stop_->uncertainty_ns;
      }
    }
    return j;
  }

  /// No frame will come again (the end of the stream was reached).
  virtual alight::Status at_end(alight::Context& ctx) = 0;
  /// The number the frame's image carries.
  virtual uint64_t frame_number(const CapturedFrame& frame) const = 0;
  /// What is added to the frame's time: half the exposure, a device's delay [ns].
  virtual int64_t stamp_correction_ns() const = 0;
  /// Shutter and gain the frame's image carries: the parameters'.
  virtual void exposure_of(landing::Image& image) const {
    image.shutter_s = shutter_param_s();
    image.gain = gain_param();
  }
  double shutter_param_s() const { return shutter_ms_ * 1e-3; }
  double gain_param() const { return gain_; }

  const std::string& stage_name() const { return name_; }
  const GstCapture* capture() const { return capture_.get(); }
  SourceCounts& counts() { return counts_; }

 private:
  std::optional<ClockOffset> measure_offset(alight::Context& ctx) const {
    return capture_->measure_offset([&ctx] { return ctx.now().ns; }, kOffsetSamples);
  }

  alight::Status next_in_lockstep(alight::Context& ctx) {
    const auto wait = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(timeout_s_));
    if (std::optional<CapturedFrame> frame = capture_->queue().pop_wait(wait))
      return take(ctx, std::move(*frame));
    // The end may have been reached while waiting; a frame queued before it still counts.
    if (capture_->ended() && capture_->queue().size() == 0) return at_end(ctx);
    return no_frame(ctx, timeout_s_);
  }

  alight::Status queued_frames(alight::Context& ctx) {
    // Read before the queue: the capture thread says "ended" only after its last frame is queued.
    const bool ended = capture_->ended();
    std::optional<alight::Status> refused;
    bool any = false;
    while (std::optional<CapturedFrame> frame = capture_->queue().pop()) {
      any = true;
      alight::Status status = take(ctx, std::move(*frame));
      if (!status.is_ok() && !refused) refused = std::move(status);
    }
    if (refused) return std::move(*refused);
    if (any) return alight::Status::ok();
    if (ended && at_end_finishes()) return at_end(ctx);
    const double silent_s = alight::seconds(ctx.now() - last_frame_);
    if (silent_s > timeout_s_) return no_frame(ctx, silent_s);
    return alight::Status::ok();
  }

  /// Whether the end of the stream ends the run at once (a file), rather than
  /// after timeout_s like a camera that went silent.
  virtual bool at_end_finishes() const = 0;

  alight::Status no_frame(alight::Context&, double silent_s) {
    ++counts_.timeouts;
    char text[96];
    std::snprintf(text, sizeof text, "no frame for %.3g s (timeout_s %g)", silent_s, timeout_s_);
    std::string message = text;
    if (capture_->ended()) message += ": the pipeline reached the end of its stream";
    if (!capture_->last_error().empty())
      message += "; last pipeline error: " + capture_->last_error();
    return alight::Status::error(message + "; pipeline '" + capture_->description() + "'");
  }

  /// One frame checked, stamped and sent.
  alight::Status take(alight::Context& ctx, CapturedFrame frame) {
    ++counts_.received;
    last_frame_ = ctx.now();
    if (!frame.grey) {
      ++counts_.refused_format;
      return alight::Status::error("frame " + std::to_string(frame.index) + " is " + frame.format +
                                   ", the stage reads GRAY8: end the pipeline in 'videoconvert ! "
                                   "video/x-raw,format=GRAY8 ! appsink'");
    }
    if (frame.width != width_ || frame.height != height_) {
      ++counts_.refused_size;
      return alight::Status::error("frame " + std::to_string(frame.index) + " is " +
                                   size_text(frame.width, frame.height) + ", but camera file '" +
                                   camera_path_ + "' is " + size_text(width_, height_));
    }
    count_gap(frame);
    landing::Image image;
    image.header.stamp = stamp(ctx, frame);
    if (image.header.stamp.ns == 0) image.header.stamp.ns = -1;  // 0 is "unset" to send()
    if (!lockstep_ && alight::seconds(ctx.now() - image.header.stamp) * 1e3 > late_ms_)
      ++counts_.late;
    image.width = frame.width;
    image.height = frame.height;
    image.pixels = std::move(frame.pixels);
    image.frame = frame_number(frame);
    exposure_of(image);
    image_.send(std::move(image));
    ++counts_.sent;
    return alight::Status::ok();
  }

  /// Frames missing between two buffer numbers, where the source numbers them.
  void count_gap(const CapturedFrame& frame) {
    if (frame.offset == CapturedFrame::kNoOffset) return;
    if (last_offset_ != CapturedFrame::kNoOffset && frame.offset > last_offset_ + 1)
      counts_.dropped_gaps += frame.offset - last_offset_ - 1;
    last_offset_ = frame.offset;
  }

  /// The frame's time on the graph's clock.
  alight::Time stamp(alight::Context& ctx, const CapturedFrame& frame) {
    const alight::Duration correction{stamp_correction_ns()};
    if (lockstep_) {
      if (!epoch_) epoch_ = ctx.release_time();
      if (frame.pts_ns < 0) {
        ++counts_.unstamped;
        return ctx.release_time() + correction;
      }
      return *epoch_ + alight::Duration{relative_pts(frame)} + correction;
    }
    if (frame.clock_ns < 0 || !offset_at_start_) {
      ++counts_.unstamped;
      return ctx.now();
    }
    return alight::Time{frame.clock_ns + offset_at_start_->offset_ns} + correction;
  }

  /// The frame's PTS after the first frame's, each pass of a looped file
  /// following the last frame of the pass before it [ns].
  int64_t relative_pts(const CapturedFrame& frame) {
    if (!pass_first_pts_ || frame.pass != pass_) {
      if (pass_first_pts_) pass_start_ = last_relative_ + last_interval_;
      pass_ = frame.pass;
      pass_first_pts_ = frame.pts_ns;
    }
    const int64_t relative = pass_start_ + (frame.pts_ns - *pass_first_pts_);
    last_interval_ = frame.duration_ns >= 0 ? frame.duration_ns : relative - last_relative_;
    last_relative_ = relative;
    return relative;
  }

  alight::Output<landing::Image> image_;
  std::string camera_file_;
  int64_t queue_frames_ = 4;
  double timeout_s_ = 1.0;
  double start_timeout_s_ = 5.0;
  double late_ms_ = 100.0;
  double shutter_ms_ = 0;
  double gain_ = 1.0;

  std::string name_, camera_path_;
  int width_ = 0, height_ = 0;
  bool lockstep_ = false;
  std::unique_ptr<GstCapture> capture_;
  std::optional<ClockOffset> offset_at_start_, offset_at_stop_;
  alight::Time last_frame_;
  SourceCounts counts_;
  uint64_t last_offset_ = CapturedFrame::kNoOffset;
  // Lockstep stamps.
  std::optional<alight::Time> epoch_;
  std::optional<int64_t> pass_first_pts_;
  uint32_t pass_ = 0;
  int64_t pass_start_ = 0, last_relative_ = 0, last_interval_ = 0;
};

/// Frames from any GStreamer pipeline ending in an appsink (docs/camera-capture.md):
/// a V4L2 camera, a CSI camera (nvarguscamerasrc, libcamerasrc), RTSP, a file.
/// A pipeline without an appsink gets " ! videoconvert !
/// video/x-raw,format=GRAY8 ! appsink" appended. Each image is stamped with
/// the middle of its exposure: the buffer's timestamp on the pipeline's clock
/// (base time + running time), moved onto the graph's clock by the offset
/// measured at start, plus half the shutter and stamp_offset_ms.
/// Inputs:  exposure (ExposureCommand, optional): shutter and gain, set on the
///          pipeline's v4l2src device through libv4l2.
/// Outputs: image (Image).
/// Graph:   <stage name="camera" type="camera.gstreamer" rate_hz="100">
///            <param name="pipeline" value="v4l2src ! video/x-raw,width=640,height=480"/>
///            <param name="camera_file" value="cameras/usb_640x480.yaml"/>
///          </stage>
class GstreamerStage final : public FrameSourceStage {
 public:
  void declare(alight::StageSpec& spec) override {
    declare_source(spec, 0.0, " until a command is applied");
    exposure_ = spec.input<landing::ExposureCommand>("exposure")
                    .optional()
                    .doc("shutter and gain for the camera (a V4L2 device's controls)");
    spec.param("pipeline", &pipeline_)
        .doc(
            "GStreamer pipeline (gst-launch-1.0 syntax) ending in an appsink; without one, "
            "' ! videoconvert ! video/x-raw,format=GRAY8 ! appsink name=sink' is appended");
    spec.param("stamp_offset_ms", &stamp_offset_ms_)
        .range(-1000, 1000)
        .unit("ms")
        .doc("added to every stamp: where the source's timestamps are not the exposure's start");
    spec.param("v4l2_unity_gain", &unity_gain_)
        .range(0, 1e6)
        .doc("the device's V4L2_CID_GAIN value for a gain of 1; 0: the control's default");
  }

  alight::Status start(alight::Context& ctx) override {
    if (pipeline_.empty()) return alight::Status::error("pipeline: no pipeline given");
    shutter_s_ = shutter_param_s();
    gain_factor_ = gain_param();
    alight::Status status = start_source(ctx, {.pipeline = pipeline_});
    if (!status.is_ok()) return status;
    if (exposure_.connected()) open_controls();
    return alight::Status::ok();
  }

  alight::Status process(alight::Context& ctx) override {
    if (exposure_.connected() && exposure_.fresh()) apply(ctx, *exposure_.latest());
    if (writer_) take_applied(ctx);
    return process_source(ctx);
  }

  void stop(alight::Context& ctx) override {
    if (writer_) {
      applied_ = writer_->applied().commands;
      writer_.reset();
    }
    stop_source(ctx);
  }

  void report(alight::Report& r) const override {
    nlohmann::json j = source_report();
    j["exposure"] = {{"commands", commands_}, {"applied", applied_}};
    if (controls_) j["exposure"]["device"] = controls_->device();
    r.add_json(stage_name(), j.dump());
  }

 private:
  alight::Status at_end(alight::Context&) override {
    return alight::Status::error("the pipeline reached the end of its stream; pipeline '" +
                                 capture()->description() + "'");
  }
  /// A camera whose stream ends has stopped delivering: errors after timeout_s.
  bool at_end_finishes() const override { return false; }
  uint64_t frame_number(const CapturedFrame& frame) const override {
    return frame.offset != CapturedFrame::kNoOffset ? frame.offset : frame.index;
  }
  int64_t stamp_correction_ns() const override {
    return std::llround((shutter_s_ / 2 + stamp_offset_ms_ * 1e-3) * 1e9);
  }
  void exposure_of(landing::Image& image) const override {
    image.shutter_s = shutter_s_;
    image.gain = gain_factor_;
  }

  /// The device's controls, written by a thread of their own; where there
  /// is no device, why not.
  void open_controls() {
    if (capture()->v4l2_device().empty()) {
      no_controls_ = "no V4L2 device in the pipeline (no v4l2src)";
      return;
    }
    controls_ = V4l2Controls::open(capture()->v4l2_device(), no_controls_);
    if (!controls_) return;
    writer_ = std::make_unique<ExposureWriter>(
        [this](double shutter_s, std::string& error) {
          return controls_->set_shutter(shutter_s, error);
        },
        [this](double gain, std::string& error) {
          return controls_->set_gain(gain, unity_gain_, error);
        });
  }

  /// Hands the command to the device's writer; says once what cannot be set,
  /// and goes on. The frames carry what the device took.
  void apply(alight::Context& ctx, const landing::ExposureCommand& command) {
    ++commands_;
    if (!writer_)
      return warn_once(ctx, warned_device_, "exposure commands ignored: " + no_controls_);
    writer_->post(command.shutter_s, command.gain);
  }

  /// What the writer met and set since the last run.
  void take_applied(alight::Context& ctx) {
    for (const std::string& warning : writer_->take_warnings()) ctx.warn(warning);
    const ExposureWriter::Applied applied = writer_->applied();
    if (applied.shutter_s) shutter_s_ = *applied.shutter_s;
    if (applied.gain) gain_factor_ = *applied.gain;
  }

  static void warn_once(alight::Context& ctx, bool& warned, const std::string& message) {
    if (warned) return;
    warned = true;
    ctx.warn(message);
  }

  alight::Input<landing::ExposureCommand> exposure_;
  std::string pipeline_;
  double stamp_offset_ms_ = 0.0;
  double unity_gain_ = 0.0;

  std::unique_ptr<V4l2Controls> controls_;
  std::unique_ptr<ExposureWriter> writer_;  // after controls_: gone before them
  std::string no_controls_;
  double shutter_s_ = 0, gain_factor_ = 1;
  uint64_t commands_ = 0, applied_ = 0;
  bool warned_device_ = false;
};

/// A recorded video file played as a camera, through the same capture as
/// camera.gstreamer: `filesrc location=FILE ! decodebin ! videoconvert !
/// video/x-raw,format=GRAY8 ! appsink`. Realtime: at the recorded rate,
/// stamped on the graph's clock as a camera's frames are. Sim: one frame a
/// run, as fast as the graph takes them, stamped with the file's timestamps
/// after the first frame's, from the first run's release: the same file gives
/// the same stamps and pixels every time. At the end of the file the graph
/// stops ("finished"), or the file plays again with `loop`.
/// Outputs: image (Image): frame = the frame's index in the replay; shutter
///          and gain from the parameters (a file does not say them).
/// Graph:   <stage name="camera" type="replay.video" rate_hz="100">
///            <param name="file" value="flight.mkv"/>
///          </stage>
class VideoReplayStage final : public FrameSourceStage {
 public:
  void declare(alight::StageSpec& spec) override {
    declare_source(spec, 4.0, "");
    spec.param("file", &file_)
        .doc(
            "video file, any container and codec GStreamer decodes; relative to the graph "
            "file");
    spec.param("loop", &loop_).doc("play the file again after its end");
  }

  alight::Status start(alight::Context& ctx) override {
    if (file_.empty()) return alight::Status::error("file: no video file given");
    const std::string path = ctx.resolve_path(file_);
    if (std::optional<std::string> problem = alight::regular_file_problem(path))
      return alight::Status::error("file '" + path + "': " + *problem);
    return start_source(ctx, {.pipeline = file_pipeline(path), .loop = loop_});
  }

  alight::Status process(alight::Context& ctx) override { return process_source(ctx); }
  void stop(alight::Context& ctx) override { stop_source(ctx); }
  void report(alight::Report& r) const override {
    r.add_json(stage_name(), source_report().dump());
  }

 private:
  alight::Status at_end(alight::Context&) override {
    return alight::Status::finished("replayed " + std::to_string(counts().sent) + " frames");
  }
  bool at_end_finishes() const override { return true; }
  uint64_t frame_number(const CapturedFrame& frame) const override { return frame.index; }
  int64_t stamp_correction_ns() const override { return 0; }

  std::string file_;
  bool loop_ = false;
};

/// A graph's frames out through a GStreamer pipeline that begins with an
/// appsrc (docs/vehicle.md): the simulated camera's frames as an RTP stream
/// over UDP to a vehicle graph's camera.gstreamer, for the hardware-in-the-loop
/// rehearsal; or to a file, a window. The pipeline starts at the first frame
/// (its size sets the caps); a frame of another size, or a pipeline that
/// failed, is a stage error. Pushing never waits: a pipeline that falls behind
/// drops its oldest frames.
/// Inputs:  image (Image, each).
/// Graph:   <stage name="video" type="camera.stream" trigger="image">
///            <param name="pipeline" value="videoconvert ! rtpvrawpay ! udpsink port=5600"/>
///          </stage>
class StreamStage final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    image_ = spec.input<landing::Image>("image").doc("the frames to send out");
    spec.param("pipeline", &pipeline_)
        .doc(
            "GStreamer pipeline (gst-launch-1.0 syntax) beginning with 'appsrc "
            "name=src', which is put in front "
            "where there is none; it gets 8-bit grey frames");
    spec.param("rate_hz", &rate_).range(0.1, 1000).unit("Hz").doc("the frames' nominal rate");
  }

  alight::Status start(alight::Context& ctx) override {
    name_ = ctx.stage_name();
    if (pipeline_.empty()) return alight::Status::error("pipeline: no pipeline given");
    return alight::Status::ok();
  }

  alight::Status process(alight::Context&) override {
    while (alight::Ref<landing::Image> image = image_.pop()) {
      std::string error;
      if (!publisher_) {
        publisher_ = GstPublisher::open({.pipeline = pipeline_,
                                         .width = image->width,
                                         .height = image->height,
                                         .rate_hz = rate_},
                                        error);
        if (!publisher_) return alight::Status::error(error);
      }
      if (!publisher_->push(image->pixels, image->header.stamp.ns, error)) {
        ++refused_;
        return alight::Status::error(error);
      }
    }
    return alight::Status::ok();
  }

  void stop(alight::Context&) override {
    if (publisher_) pushed_at_stop_ = publisher_->pushed();
    publisher_.reset();  // its end of stream sent, the pipeline stopped
  }

  void report(alight::Report& r) const override {
    r.add_json(name_,
               nlohmann::json{{"pushed", publisher_ ? publisher_->pushed() : pushed_at_stop_},
                              {"refused", refused_}}
                   .dump());
  }

 private:
  alight::Input<landing::Image> image_;
  std::string pipeline_;
  double rate_ = 20.0;
  std::string name_;
  std::unique_ptr<GstPublisher> publisher_;
  uint64_t refused_ = 0, pushed_at_stop_ = 0;
};

}  // namespace
}  // namespace camera

ALIGHT_PLUGIN(
    "camera", "1.0",
    ALIGHT_STAGE(camera::GstreamerStage, "camera.gstreamer",
                 "frames from a GStreamer pipeline: a V4L2 or CSI camera, RTSP, a file"),
    ALIGHT_STAGE(camera::VideoReplayStage, "replay.video",
                 "a video file played as a camera, at its rate or in lockstep with the sim clock"),
    ALIGHT_STAGE(
        camera::StreamStage, "camera.stream",
        "frames out through a GStreamer pipeline beginning with an appsrc (RTP over UDP, a file)"))
