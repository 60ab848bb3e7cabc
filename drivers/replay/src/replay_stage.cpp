// The plugin `replay`: the stage replay.images, image files as camera frames.

#include <landing/messages.hpp>

#include <alight/alight.hpp>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace replay {
namespace {

namespace fs = std::filesystem;

bool is_image(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const char* known : {".png", ".pgm", ".pnm", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff"})
    if (ext == known) return true;
  return false;
}

/// The frame number in a name of vision.frame_writer's form (frame_000123_t…), else −1.
long long frame_number(const std::string& name) {
  if (name.rfind("frame_", 0) != 0) return -1;
  long long number = -1;
  const auto [end, ec] = std::from_chars(name.data() + 6, name.data() + name.size(), number);
  return ec == std::errc() && number >= 0 ? number : -1;  // (too many digits: none)
}

}  // namespace

/// Image files as camera frames: every image file of a folder, in the order of
/// their names, one a run (at the stage's rate), converted to 8-bit grey and
/// stamped with the run's release time (so that latencies and the filter's
/// timing work as in flight). vision.frame_writer's files (frame_NNNNNN_t…png)
/// keep their frame numbers. After the last: the graph stops ("finished"), or
/// the folder plays again with `loop`.
/// Outputs: image (Image): shutter_s and gain from the parameters (a file does
///          not say them).
/// Graph:   <stage name="camera" type="replay.images" rate_hz="20"><param name="dir" value="frames"/></stage>
class ImagesStage final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    image_ = spec.output<landing::Image>("image").doc("the next file's frame, grey");
    spec.param("dir", &dir_)
        .doc(
            "folder of image files (PNG, PGM, JPEG, BMP, TIFF), played in name order; relative to "
            "the "
            "graph file");
    spec.param("loop", &loop_).doc("play the folder again after its last file");
    spec.param("shutter_ms", &shutter_ms_)
        .range(0.001, 1000)
        .unit("ms")
        .doc("exposure time the frames carry");
    spec.param("gain", &gain_).range(0.001, 1000).doc("gain the frames carry");
  }

  alight::Status start(alight::Context& ctx) override {
    name_ = ctx.stage_name();
    if (dir_.empty()) return alight::Status::error("dir: no folder given");
    const fs::path dir = ctx.resolve_path(dir_);
    std::error_code ec;
    fs::directory_iterator it(dir, ec);
    if (ec) return alight::Status::error("dir '" + dir.string() + "': " + ec.message());
    for (const fs::directory_entry& e : it)
      if (e.is_regular_file(ec) && is_image(e.path())) files_.push_back(e.path());
    if (files_.empty()) return alight::Status::error("dir '" + dir.string() + "': no image files");
    std::sort(files_.begin(), files_.end());
    return alight::Status::ok();
  }

  alight::Status process(alight::Context& ctx) override {
    if (next_ == files_.size()) {
      if (!loop_) return alight::Status::finished("replayed " + std::to_string(sent_) + " frames");
      next_ = 0;
    }
    const fs::path& file = files_[next_++];
    // IMREAD_GRAYSCALE: colour to grey, 16 bits to 8.
    const cv::Mat grey = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
    if (grey.empty() || grey.type() != CV_8UC1) return skip(ctx, file.string() + ": not a readable image");
    if (width_ == 0) {
      width_ = grey.cols;
      height_ = grey.rows;
    } else if (grey.cols != width_ || grey.rows != height_) {
      return skip(ctx, file.string() + ": " + std::to_string(grey.cols) + "x" +
                           std::to_string(grey.rows) + ", the frames before it " +
                           std::to_string(width_) + "x" + std::to_string(height_));
    }
    landing::Image image;
    image.header.stamp = ctx.release_time();
    if (image.header.stamp.ns == 0) image.header.stamp.ns = -1;  // 0 is "unset" to send()
    image.width = width_;
    image.height = height_;
    image.pixels.resize(static_cast<size_t>(width_) * height_);
    for (int y = 0; y < height_; ++y)
      std::copy_n(grey.ptr<uint8_t>(y), width_, image.pixels.data() + static_cast<size_t>(y) * width_);
    image.shutter_s = shutter_ms_ * 1e-3;
    image.gain = gain_;
    const long long number = frame_number(file.filename().string());
    image.frame = number >= 0 ? static_cast<uint64_t>(number) : sent_;
    image_.send(std::move(image));
    ++sent_;
    return alight::Status::ok();
  }

  /// A file that cannot be a frame: told (the operator sees which) and
  /// returned as this run's error (counted; the next run plays the next file).
  static alight::Status skip(alight::Context& ctx, const std::string& problem) {
    ctx.warn(problem);
    return alight::Status::error(problem);
  }

  void report(alight::Report& r) const override {
    r.add_json(name_, nlohmann::ordered_json{{"files", files_.size()}, {"sent", sent_}}.dump());
  }

 private:
  alight::Output<landing::Image> image_;
  std::string dir_;
  bool loop_ = false;
  double shutter_ms_ = 4.0;
  double gain_ = 1.0;

  std::string name_;
  std::vector<fs::path> files_;
  size_t next_ = 0;
  uint64_t sent_ = 0;
  int width_ = 0, height_ = 0;
};

}  // namespace replay

ALIGHT_PLUGIN("replay", "1.0",
              ALIGHT_STAGE(replay::ImagesStage, "replay.images",
                           "image files as camera frames (a recorded flight, a real camera's)"))
