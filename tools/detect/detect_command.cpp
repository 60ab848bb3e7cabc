// alight detect --camera CAM.yaml [--pad FILE] [--mode paper|full] [--sequence] IMAGE...
//
// For each image one JSON object on one line of stdout. Unreadable images are
// reported on stderr and skipped; the exit code is 1 if any image or file
// failed, 2 for a wrong command line, 0 otherwise.

#include <alight/alight.hpp>
#include <alight/checks.hpp>
#include <landing/camera_model.hpp>
#include <landing/image_header.hpp>
#include <landing/pad.hpp>
#include <vision/pad_detector.hpp>

#include "debug_overlay.hpp"

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <exception>
#include <optional>
#include <string>
#include <vector>

namespace {

const char* kUsage =
    "usage: alight detect --camera CAM.yaml [--pad FILE] [--mode paper|full] [--sequence]\n"
    "                     [--debug-out DIR] IMAGE...\n"
    "  Finds the landing pad in each image and prints one JSON line per image:\n"
    "  image, found, and when found triplet, rvec, tvec (pad in camera, m),\n"
    "  camera_position_m (camera in the pad frame), rms_px; else why not (reason);\n"
    "  and time_ms.\n"
    "  --debug-out DIR: for each image DIR/NAME.png, what the detector did: the\n"
    "  threshold (dark pixels tinted blue), contours (green), ellipses (yellow),\n"
    "  candidate triples (magenta), the identified triplet (red), the pad where\n"
    "  the pose puts it (cyan), and a line on the result or why nothing was found.\n"
    "  Each image is processed on its own, unless --sequence: the images are\n"
    "  consecutive frames of one camera, and the detector keeps what it learnt\n"
    "  of the pattern's levels from one to the next, as it does in flight.\n"
    "  Exit codes: 0 all processed, 1 a file could not be read, 2 usage.\n";

/// The largest image file read [bytes]: more than a camera of
/// CameraModel::kMaxPixels needs uncompressed.
constexpr size_t kMaxImageFileBytes = size_t{256} << 20;

int usage(const char* problem) {
  if (problem) std::fprintf(stderr, "alight detect: %s\n", problem);
  std::fputs(kUsage, stderr);
  return 2;
}

nlohmann::json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

int run(int argc, char** argv) {
  std::string camera_path, pad_path, mode = "full", debug_dir;
  bool sequence = false;
  std::vector<std::string> images;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= argc) return false;
      out = argv[++i];
      return true;
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--camera") {
      if (!value(camera_path)) return usage("--camera needs a file");
    } else if (a == "--pad") {
      if (!value(pad_path)) return usage("--pad needs a file");
    } else if (a == "--mode") {
      if (!value(mode) || (mode != "paper" && mode != "full"))
        return usage("--mode is paper or full");
    } else if (a == "--debug-out") {
      if (!value(debug_dir)) return usage("--debug-out needs a folder");
    } else if (a == "--sequence") {
      sequence = true;
    } else if (a.size() > 1 && a[0] == '-') {
      return usage(("unknown option " + a).c_str());
    } else {
      images.push_back(a);
    }
  }
  if (camera_path.empty()) return usage("--camera is required");
  if (images.empty()) return usage("no images given");

  std::string error;
  auto camera = landing::CameraModel::load(camera_path, error);
  if (!camera) {
    std::fprintf(stderr, "alight detect: %s\n", error.c_str());
    return 1;
  }
  if (pad_path.empty()) pad_path = landing::Pad::default_path();
  auto pad = landing::Pad::load(pad_path, error);
  if (!pad) {
    std::fprintf(stderr, "alight detect: %s\n", error.c_str());
    return 1;
  }
  landing::vision::DetectorOptions options;
  options.mode = mode == "paper" ? landing::vision::DetectorMode::kPaper
                                 : landing::vision::DetectorMode::kFull;
  landing::vision::PadDetector detector(*camera, *pad, options);
  landing::vision::DetectionTrace trace;
  if (!debug_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(debug_dir, ec);
    if (ec || !std::filesystem::is_directory(debug_dir)) {
      std::fprintf(stderr, "alight detect: --debug-out %s: cannot make the folder (%s)\n",
                   debug_dir.c_str(), ec ? ec.message().c_str() : "not a folder");
      return 1;
    }
    detector.set_trace(&trace);
  }

  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  bool failed = false;
  for (const std::string& path : images) {
    // The size from the file's header first: an image is decoded only when
    // it is the camera's size (a small file may hold a huge image).
    std::string reason;
    const std::optional<std::string> file = alight::read_file(path, kMaxImageFileBytes, reason);
    const std::optional<landing::ImageSize> size = file ? landing::image_size(*file, reason) : std::nullopt;
    if (!size) {
      std::fprintf(stderr, "alight detect: %s: cannot read image: %s\n", path.c_str(), reason.c_str());
      failed = true;
      continue;
    }
    if (size->width != camera->width() || size->height != camera->height()) {
      std::fprintf(stderr, "alight detect: %s: image is %dx%d px, the camera %s is %dx%d\n",
                   path.c_str(), size->width, size->height, camera_path.c_str(), camera->width(),
                   camera->height());
      failed = true;
      continue;
    }
    cv::Mat img;
    try {
      img = cv::imdecode(cv::Mat(1, static_cast<int>(file->size()), CV_8U, const_cast<char*>(file->data())),
                         cv::IMREAD_GRAYSCALE);
    } catch (const cv::Exception&) {
      img.release();
    }
    if (img.empty() || img.depth() != CV_8U || img.cols != size->width || img.rows != size->height) {
      std::fprintf(stderr, "alight detect: %s: cannot read image: it does not decode\n", path.c_str());
      failed = true;
      continue;
    }
    // Each image on its own (results do not depend on the order of the
    // files), unless they are a sequence.
    if (!sequence) detector.reset();
    const auto t0 = std::chrono::steady_clock::now();
    const auto r =
        detector.detect({img.data, img.cols, img.rows, static_cast<ptrdiff_t>(img.step)});
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json j;
    j["image"] = path;
    j["found"] = r.found;
    if (r.found) {
      j["triplet"] = r.triplet;
      j["rvec"] = vec(r.pose.pose.rvec);
      j["tvec"] = vec(r.pose.pose.t);
      j["camera_position_m"] = vec(r.pose.pose.camera_position());
      j["rms_px"] = r.pose.rms_px;
      j["ellipses"] = r.ellipses_used;
      j["verified"] = {{"discs", r.pattern.expected}, {"contrasted", r.pattern.contrasted},
                       {"contradicted", r.pattern.contradicted}};
    } else if (!debug_dir.empty()) {
      j["reason"] = trace.reason;
    }
    j["time_ms"] = ms;
    if (!debug_dir.empty()) {
      const std::filesystem::path out =
          std::filesystem::path(debug_dir) / (std::filesystem::path(path).stem().string() + ".png");
      const cv::Mat overlay = landing::vision::debug_overlay(img, *camera, *pad, r, trace);
      if (!cv::imwrite(out.string(), overlay)) {
        std::fprintf(stderr, "alight detect: %s: cannot write the overlay\n", out.c_str());
        failed = true;
      }
    }
    std::printf("%s\n", j.dump().c_str());
    std::fflush(stdout);
  }
  return failed ? 1 : 0;
}

}  // namespace

int detect_main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "alight detect: %s\n", e.what());
    return 1;
  }
}

// A plugin of its own: reading image files takes OpenCV's image codecs (and
// their hundred-odd libraries), which the stages do not need to load.
ALIGHT_PLUGIN("detect", "1.0")
ALIGHT_PLUGIN_COMMANDS(ALIGHT_COMMAND("detect", "find the pad in image files, one JSON line each",
                                      &detect_main))
