#pragma once
// vision.frame_writer: writes camera frames as PNG files, to look at what the
// detector saw (a flight's frames between two times, or every n-th one).

#include <landing/messages.hpp>

#include <alight/alight.hpp>

#include <string>

namespace landing::vision {

/// Inputs: image (Image, triggers). Outputs: none; files
/// `<dir>/frame_<frame number>_t<stamp in s>.png`.
/// Graph:  <stage name="frames" type="vision.frame_writer" trigger="image">
///           <param name="dir" value="frames"/><param name="from_s" value="40"/></stage>
class FrameWriter final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override;
  alight::Status start(alight::Context& ctx) override;
  alight::Status process(alight::Context& ctx) override;
  void report(alight::Report& r) const override;

 private:
  alight::Input<Image> image_;
  std::string dir_ = "frames";
  int every_ = 1;
  int max_frames_ = 1000;
  double from_s_ = -1e9, to_s_ = 1e9;
  std::string name_;
  uint64_t seen_ = 0, written_ = 0;
};

}  // namespace landing::vision
