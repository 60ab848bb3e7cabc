// vision.frame_writer: camera frames to PNG files, for looking at what the
// detector saw.

#include "frame_writer.hpp"

#include <landing/png.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <system_error>

namespace landing::vision {

void FrameWriter::declare(alight::StageSpec& spec) {
  image_ = spec.input<Image>("image").doc("frames to write");
  spec.param("dir", &dir_)
      .doc("folder for the PNG files (created; relative to the working directory)");
  spec.param("every", &every_).at_least(1).doc("write every n-th frame");
  // (The default takes the first frame too: it is stamped before 0, in the
  // middle of its exposure.)
  spec.param("from_s", &from_s_).unit("s").doc("first frame stamp to write");
  spec.param("to_s", &to_s_).unit("s").doc("last frame stamp to write");
  spec.param("max_frames", &max_frames_).at_least(1).doc("stop writing after this many");
}

alight::Status FrameWriter::start(alight::Context& ctx) {
  name_ = ctx.stage_name();
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) return alight::Status::error("dir '" + dir_ + "': " + ec.message());
  return alight::Status::ok();
}

alight::Status FrameWriter::process(alight::Context&) {
  const Image& image = image_.get();
  const double t = image.header.stamp.seconds();
  if (seen_++ % static_cast<uint64_t>(every_) != 0 || t < from_s_ || t > to_s_ ||
      written_ >= static_cast<uint64_t>(max_frames_))
    return alight::Status::ok();
  if (image.pixels.size() != static_cast<size_t>(image.width) * image.height)
    return alight::Status::error("frame " + std::to_string(image.frame) + ": " +
                                 std::to_string(image.pixels.size()) + " pixels for " +
                                 std::to_string(image.width) + "x" + std::to_string(image.height));
  char name[64];
  std::snprintf(name, sizeof name, "frame_%06llu_t%09.3f.png",
                static_cast<unsigned long long>(image.frame), t);
  const std::string path = (std::filesystem::path(dir_) / name).string();
  if (auto problem = write_grey_png(path, image.width, image.height, image.pixels.data()))
    return alight::Status::error(*problem);
  ++written_;
  return alight::Status::ok();
}

void FrameWriter::report(alight::Report& r) const {
  r.add_json(name_, nlohmann::ordered_json{{"written", written_}}.dump());
}

}  // namespace landing::vision
