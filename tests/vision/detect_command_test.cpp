// `alight detect`: one JSON line per image, errors per file, exit codes.

#include "synthetic_image.hpp"

#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Result alight(const std::string& args, const fs::path& dir) {
  const fs::path out = dir / "out", err = dir / "err";
  const int status = std::system(
      (std::string(ALIGHT_BIN) + " " + args + " >" + out.string() + " 2>" + err.string()).c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

std::vector<nlohmann::json> lines(const std::string& text) {
  std::vector<nlohmann::json> v;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) v.push_back(nlohmann::json::parse(line));
  return v;
}

class DetectCommand : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("alight-detect-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

const std::string kCamera = ALIGHT_SOURCE_DIR "/cameras/default_384x288.yaml";

TEST_F(DetectCommand, PrintsOneJsonLinePerImage) {
  const auto cam = synth::scaled_camera(384, 288);
  const synth::PadPose truth = synth::look_at(6, 1.0, 0.4);
  cv::imwrite((dir_ / "pad.png").string(),
              synth::render(cam, synth::default_pad(), truth, synth::Scene{}));
  synth::Scene empty;
  empty.draw_pad = false;
  cv::imwrite((dir_ / "ground.png").string(),
              synth::render(cam, synth::default_pad(), truth, empty));
  const std::string pad = (dir_ / "pad.png").string(), ground = (dir_ / "ground.png").string();
  const Result r = alight("detect --camera " + kCamera + " " + pad + " " + ground, dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto v = lines(r.out);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0]["image"], pad);
  EXPECT_EQ(v[0]["found"], true);
  EXPECT_EQ(v[0]["triplet"], 4);
  ASSERT_EQ(v[0]["tvec"].size(), 3u);
  ASSERT_EQ(v[0]["rvec"].size(), 3u);
  const Eigen::Vector3d c(v[0]["camera_position_m"][0], v[0]["camera_position_m"][1],
                          v[0]["camera_position_m"][2]);
  EXPECT_LT((c - truth.camera_position()).norm(), 0.03);
  const Eigen::Vector3d t(v[0]["tvec"][0], v[0]["tvec"][1], v[0]["tvec"][2]);
  EXPECT_LT((t - truth.t).norm(), 0.03);
  EXPECT_LT(v[0]["rms_px"].get<double>(), 0.2);
  EXPECT_GT(v[0]["time_ms"].get<double>(), 0);
  EXPECT_EQ(v[1]["image"], ground);
  EXPECT_EQ(v[1]["found"], false);
  EXPECT_FALSE(v[1].contains("tvec"));
  // The paper's formulation gives the same answer within its noise.
  const Result p = alight("detect --mode paper --camera " + kCamera + " " + pad, dir_);
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_EQ(lines(p.out)[0]["triplet"], 4);
}

TEST_F(DetectCommand, ReportsBadFilesAndGoesOn) {
  const auto cam = synth::scaled_camera(384, 288);
  cv::imwrite(
      (dir_ / "pad.png").string(),
      synth::render(cam, synth::default_pad(), synth::look_at(4, 1.2, 2.0), synth::Scene{}));
  std::ofstream((dir_ / "junk.png").string()) << "not an image";
  cv::imwrite((dir_ / "small.png").string(), cv::Mat(100, 100, CV_8U, cv::Scalar(128)));
  const std::string junk = (dir_ / "junk.png").string(), missing = (dir_ / "missing.png").string();
  const Result r = alight("detect --camera " + kCamera + " " + junk + " " + missing + " " +
                              (dir_ / "small.png").string() + " " + (dir_ / "pad.png").string(),
                          dir_);
  EXPECT_EQ(r.exit_code, 1);
  const auto v = lines(r.out);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0]["found"], true);
  EXPECT_NE(r.err.find(junk + ": cannot read image: not a PNG, JPEG, BMP or PGM/PPM image"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(missing + ": cannot read image: No such file or directory"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("small.png: image is 100x100 px"), std::string::npos) << r.err;
}

TEST_F(DetectCommand, BadCalibrationOrPadFileIsAnErrorNamingIt) {
  std::ofstream((dir_ / "cam.yaml").string()) << "%YAML:1.0\n---\nimage_width: 384\n";
  const Result r = alight("detect --camera " + (dir_ / "cam.yaml").string() + " x.png", dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("cam.yaml: missing 'image_height'"), std::string::npos) << r.err;
  std::ofstream((dir_ / "pad.xml").string()) << "<pad name=\"x\"/>";
  const Result p = alight(
      "detect --camera " + kCamera + " --pad " + (dir_ / "pad.xml").string() + " x.png", dir_);
  EXPECT_EQ(p.exit_code, 1);
  EXPECT_NE(p.err.find("pad.xml"), std::string::npos) << p.err;
}

TEST_F(DetectCommand, UsageErrorsExitTwo) {
  EXPECT_EQ(alight("detect", dir_).exit_code, 2);
  EXPECT_EQ(alight("detect --camera " + kCamera, dir_).exit_code, 2);
  EXPECT_EQ(alight("detect x.png", dir_).exit_code, 2);
  EXPECT_EQ(alight("detect --camera " + kCamera + " --frobnicate x.png", dir_).exit_code, 2);
  EXPECT_EQ(alight("detect --camera " + kCamera + " --mode fast x.png", dir_).exit_code, 2);
  const Result h = alight("detect --help", dir_);
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("usage: alight detect"), std::string::npos);
}

// Sizes are checked before anything is decoded or allocated for them: a small
// file of a huge image, a camera of 100000 x 100000 px, endless files.
TEST_F(DetectCommand, HugeImagesAndCamerasAreRefusedAtOnce) {
  std::vector<uchar> png;
  cv::imencode(".png", cv::Mat(1, 1, CV_8U, cv::Scalar(0)), png);
  const unsigned char big[8] = {0, 0, 0x4e, 0x20, 0, 0, 0x4e, 0x20};  // 20000 x 20000
  std::copy(big, big + 8, png.begin() + 16);
  std::ofstream((dir_ / "huge.png").string(), std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  const auto t0 = std::chrono::steady_clock::now();
  const Result r = alight("detect --camera " + kCamera + " " + (dir_ / "huge.png").string() + " /dev/zero " +
                              dir_.string(),
                          dir_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("huge.png: image is 20000x20000 px, the camera"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/dev/zero: cannot read image: a character device, not a file"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(dir_.string() + ": cannot read image: a folder, not a file"), std::string::npos) << r.err;

  std::ofstream((dir_ / "cam.yaml").string())
      << "%YAML:1.0\n---\nimage_width: 100000\nimage_height: 100000\ncamera_matrix: !!opencv-matrix\n"
         "   rows: 3\n   cols: 3\n   dt: d\n   data: [ 463.52, 0., 191.5, 0., 463.52, 143.5, 0., 0., 1. ]\n"
         "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0, 0, 0, 0, 0 ]\n";
  const Result c = alight("detect --camera " + (dir_ / "cam.yaml").string() + " x.png", dir_);
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("cam.yaml: image_width: 100000 is out of range [1, 8192] px"), std::string::npos) << c.err;
  std::ofstream((dir_ / "abc.yaml").string()) << "%YAML:1.0\n---\nimage_width: abc\nimage_height: 288\n"
                                                   "camera_matrix: 1\ndistortion_coefficients: 1\n";
  const Result a = alight("detect --camera " + (dir_ / "abc.yaml").string() + " x.png", dir_);
  EXPECT_EQ(a.exit_code, 1);
  EXPECT_NE(a.err.find("abc.yaml: image_width must be a number of pixels, not 'abc'"), std::string::npos) << a.err;
  const Result z = alight("detect --camera " + kCamera + " --pad /dev/zero x.png", dir_);
  EXPECT_EQ(z.exit_code, 1);
  EXPECT_NE(z.err.find("/dev/zero: cannot read pad file: a character device, not a file"), std::string::npos) << z.err;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
}

}  // namespace
