// Stages for the sim_camera tests: a vehicle truth source, PTU and exposure
// sources, and an image sink that reports what it saw and saves a frame.

#include <landing/frames.hpp>
#include <landing/messages.hpp>

#include <alight/alight.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

namespace camtest {

Eigen::Vector3d vec3(const std::vector<double>& v) {
  return {v[0], v[1], v[2]};
}

/// A vehicle in uniform motion: position p0 + v t, fixed attitude and body rates.
class TruthSource final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    out_ = spec.output<landing::VehicleTruth>("truth");
    position_ = spec.param<std::vector<double>>("position_n_m", std::vector<double>{0, 0, -5.5})
                    .size(3)
                    .unit("m");
    velocity_ = spec.param<std::vector<double>>("velocity_n_m_s", std::vector<double>{0, 0, 0})
                    .size(3)
                    .unit("m/s");
    euler_ = spec.param<std::vector<double>>("euler_deg", std::vector<double>{0, 0, 0})
                 .size(3)
                 .unit("deg")
                 .doc("roll, pitch, yaw");
    omega_ = spec.param<std::vector<double>>("omega_b_deg_s", std::vector<double>{0, 0, 0})
                 .size(3)
                 .unit("deg/s");
    nan_at_ = spec.param<int>("nan_at", -1).doc("send a NaN position on this run");
  }
  alight::Status process(alight::Context& ctx) override {
    landing::VehicleTruth t;
    t.header.stamp = ctx.release_time();
    const double s = ctx.release_time().seconds();
    t.v_n = vec3(*velocity_);
    t.p_n = vec3(*position_) + t.v_n * s;
    const auto& e = *euler_;
    t.q_n_b = landing::q_from_euler({e[0] * std::numbers::pi / 180, e[1] * std::numbers::pi / 180,
                                     e[2] * std::numbers::pi / 180});
    t.omega_b = vec3(*omega_) * std::numbers::pi / 180;
    if (static_cast<int64_t>(ctx.run_index()) == *nan_at_) t.p_n.x() = NAN;
    out_.send(std::move(t));
    return alight::Status::ok();
  }

 private:
  alight::Output<landing::VehicleTruth> out_;
  alight::Param<std::vector<double>> position_, velocity_, euler_, omega_;
  alight::Param<int> nan_at_;
};

class PtuSource final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    out_ = spec.output<landing::PtuState>("ptu");
    pan_ = spec.param<double>("pan_deg", 0.0).unit("deg");
    tilt_ = spec.param<double>("tilt_deg", 90.0).unit("deg");
  }
  alight::Status process(alight::Context& ctx) override {
    landing::PtuState p;
    p.header.stamp = ctx.release_time();
    p.pan_rad = *pan_ * std::numbers::pi / 180;
    p.tilt_rad = *tilt_ * std::numbers::pi / 180;
    out_.send(std::move(p));
    return alight::Status::ok();
  }

 private:
  alight::Output<landing::PtuState> out_;
  alight::Param<double> pan_, tilt_;
};

class ExposureSource final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    out_ = spec.output<landing::ExposureCommand>("exposure");
    shutter_ = spec.param<double>("shutter_ms", 2.0).unit("ms");
    gain_ = spec.param<double>("gain", 1.5);
  }
  alight::Status process(alight::Context&) override {
    landing::ExposureCommand c;
    c.shutter_s = *shutter_ * 1e-3;
    c.gain = *gain_;
    out_.send(std::move(c));
    return alight::Status::ok();
  }

 private:
  alight::Output<landing::ExposureCommand> out_;
  alight::Param<double> shutter_, gain_;
};

/// Reports every image's stamp, frame, shutter and gain and a hash of all
/// pixels; saves the last image as a PGM file.
class ImageSink final : public alight::Stage {
 public:
  void declare(alight::StageSpec& spec) override {
    in_ = spec.input<landing::Image>("image");
    save_ = spec.param<std::string>("save_file", "").doc("PGM file for the last image");
  }
  alight::Status start(alight::Context& ctx) override {
    name_ = ctx.stage_name();
    path_ = save_->empty() ? "" : ctx.resolve_path(*save_);
    return alight::Status::ok();
  }
  alight::Status process(alight::Context&) override {
    while (alight::Ref<landing::Image> img = in_.pop()) {
      if (img->pixels.size() != static_cast<size_t>(img->width) * img->height)
        return alight::Status::error("image size does not match its pixels");
      for (uint8_t p : img->pixels) hash_ = (hash_ ^ p) * 0x100000001b3ull;  // FNV-1a
      char entry[160];
      std::snprintf(
          entry, sizeof entry,
          R"(%s{"stamp_ns":%lld,"frame":%llu,"shutter_s":%.9g,"gain":%.9g,"w":%d,"h":%d})",
          frames_.empty() ? "" : ",", static_cast<long long>(img->header.stamp.ns),
          static_cast<unsigned long long>(img->frame), img->shutter_s, img->gain, img->width,
          img->height);
      frames_ += entry;
      ++count_;
      last_ = img;
    }
    return alight::Status::ok();
  }
  void stop(alight::Context&) override {
    if (path_.empty() || !last_) return;
    if (FILE* f = std::fopen(path_.c_str(), "wb")) {
      std::fprintf(f, "P5\n%d %d\n255\n", last_->width, last_->height);
      std::fwrite(last_->pixels.data(), 1, last_->pixels.size(), f);
      std::fclose(f);
    }
  }
  void report(alight::Report& r) const override {
    char hash[32];
    std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(hash_));
    r.add_json(name_, R"({"count":)" + std::to_string(count_) + R"(,"hash":")" + hash +
                          R"(","frames":[)" + frames_ + "]}");
  }

 private:
  alight::Input<landing::Image> in_;
  alight::Param<std::string> save_;
  std::string name_, path_, frames_;
  alight::Ref<landing::Image> last_;
  uint64_t hash_ = 0xcbf29ce484222325ull;
  int count_ = 0;
};

}  // namespace camtest

ALIGHT_PLUGIN("camtest", "1.0",
              ALIGHT_STAGE(camtest::TruthSource, "camtest.truth", "vehicle in uniform motion"),
              ALIGHT_STAGE(camtest::PtuSource, "camtest.ptu", "fixed pan/tilt angles"),
              ALIGHT_STAGE(camtest::ExposureSource, "camtest.exposure", "fixed exposure command"),
              ALIGHT_STAGE(camtest::ImageSink, "camtest.image_sink", "reports and saves images"))
