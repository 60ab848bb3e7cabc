#include <landing/camera_model.hpp>

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include <fstream>
#include <numbers>
#include <random>

namespace {

using landing::CameraModel;

CameraModel default_camera() {
  std::string error;
  auto cam = CameraModel::load(ALIGHT_SOURCE_DIR "/cameras/default_384x288.yaml", error);
  EXPECT_TRUE(cam) << error;
  return *cam;
}

TEST(CameraModel, LoadsTheDefaultCalibration) {
  CameraModel cam = default_camera();
  EXPECT_EQ(cam.width(), 384);
  EXPECT_EQ(cam.height(), 288);
  EXPECT_NEAR(cam.horizontal_fov() * 180 / std::numbers::pi, 45.0, 0.05);
  EXPECT_TRUE(cam.has_distortion());
}

TEST(CameraModel, ProjectsAsOpenCvDoes) {
  CameraModel cam = default_camera();
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<cv::Point3d> points;
  for (int i = 0; i < 200; ++i) points.emplace_back(3 * u(rng), 2 * u(rng), 6 + 4 * u(rng));
  cv::Mat K = (cv::Mat_<double>(3, 3) << cam.fx(), 0, cam.cx(), 0, cam.fy(), cam.cy(), 0, 0, 1);
  cv::Mat D(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) D.at<double>(i) = cam.distortion()[i];
  std::vector<cv::Point2d> expected;
  cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, expected);
  for (size_t i = 0; i < points.size(); ++i) {
    auto px = cam.project({points[i].x, points[i].y, points[i].z});
    ASSERT_TRUE(px);
    EXPECT_NEAR(px->x(), expected[i].x, 1e-9);
    EXPECT_NEAR(px->y(), expected[i].y, 1e-9);
  }
  EXPECT_FALSE(cam.project({0, 0, -1}));
}

TEST(CameraModel, UndistortInvertsDistortAcrossTheImage) {
  CameraModel cam = default_camera();
  for (double u = 0; u <= cam.width(); u += 16)
    for (double v = 0; v <= cam.height(); v += 16) {
      Eigen::Vector2d n = cam.unproject({u, v});
      Eigen::Vector2d back = cam.to_pixel(cam.distort(n));
      EXPECT_NEAR(back.x(), u, 1e-8);
      EXPECT_NEAR(back.y(), v, 1e-8);
    }
}

TEST(CameraModel, BadCalibrationFilesNameTheFileAndTheProblem) {
  std::string error;
  EXPECT_FALSE(CameraModel::load("/nonexistent.yaml", error));
  EXPECT_EQ(error, "/nonexistent.yaml: cannot read camera calibration file: No such file or directory");
  std::string path = testing::TempDir() + "cam.yaml";
  std::ofstream(path) << "%YAML:1.0\n---\nimage_width: 384\nimage_height: 288\n";
  EXPECT_FALSE(CameraModel::load(path, error));
  EXPECT_EQ(error, path + ": missing 'camera_matrix'");
  std::ofstream(path) << "this: [is not\n";
  EXPECT_FALSE(CameraModel::load(path, error));
  EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << error;
  std::ofstream(path) << "%YAML:1.0\n---\nimage_width: 384\nimage_height: 288\n"
                         "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ -1, 0, 1, 0, 1, 1, 0, 0, 1 ]\n"
                         "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 3\n   dt: d\n   data: [ 0, 0, 0 ]\n";
  EXPECT_FALSE(CameraModel::load(path, error));
  EXPECT_EQ(error, path + ": distortion_coefficients must hold 4 (k1 k2 p1 p2) or 5 (… k3) values, not 3");
}

// OpenCV's XML reader read past the end of a malformed document and died of
// SIGSEGV (found by fuzz/camera_fuzz.cpp): XML and JSON are checked first, and
// well-formed ones still read.
TEST(CameraModel, MalformedXmlOrJsonIsRefusedAndWellFormedOnesRead) {
  std::string error;
  EXPECT_FALSE(CameraModel::parse("<?xml s=", "cam.xml", error));
  EXPECT_EQ(error.rfind("cam.xml: not a readable calibration file (malformed XML (line 1: ", 0), 0u) << error;
  EXPECT_FALSE(CameraModel::parse("\xef\xbb\xbf <?xml s=", "cam.xml", error));
  EXPECT_FALSE(CameraModel::parse("{\"image_width\": 9", "cam.json", error));
  EXPECT_EQ(error, "cam.json: not a readable calibration file (malformed JSON)");
  const std::string matrices = "<camera_matrix type_id=\"opencv-matrix\"><rows>3</rows><cols>3</cols><dt>d</dt>"
                               "<data>90. 0. 47.5 0. 90. 35.5 0. 0. 1.</data></camera_matrix>"
                               "<distortion_coefficients type_id=\"opencv-matrix\"><rows>1</rows><cols>4</cols><dt>d</dt>"
                               "<data>-0.1 0.01 0 0</data></distortion_coefficients>";
  auto xml = CameraModel::parse("<?xml version=\"1.0\"?>\n<opencv_storage><image_width>96</image_width>"
                                "<image_height>72</image_height>" + matrices + "</opencv_storage>\n",
                                "cam.xml", error);
  ASSERT_TRUE(xml) << error;
  EXPECT_EQ(xml->width(), 96);
  EXPECT_EQ(xml->distortion()[0], -0.1);
  auto json = CameraModel::parse(
      "{\"image_width\": 96, \"image_height\": 72, \"camera_matrix\": {\"type_id\": \"opencv-matrix\", \"rows\": 3, "
      "\"cols\": 3, \"dt\": \"d\", \"data\": [90, 0, 47.5, 0, 90, 35.5, 0, 0, 1]}, \"distortion_coefficients\": "
      "{\"type_id\": \"opencv-matrix\", \"rows\": 1, \"cols\": 4, \"dt\": \"d\", \"data\": [0, 0, 0, 0]}}",
      "cam.json", error);
  ASSERT_TRUE(json) << error;
  EXPECT_EQ(json->cx(), 47.5);
}

// OpenCV's YAML reader throws a std::length_error (not a cv::Exception) on an
// empty key after a nested one: it ended alight in std::terminate (found by
// fuzz/camera_fuzz.cpp).
TEST(CameraModel, AnyExceptionOfOpenCvIsAnError) {
  std::string error;
  EXPECT_FALSE(CameraModel::parse("%YAML:1.0\n---\nm:\n   rows: 1\n   :x\n", "cam.yaml", error));
  EXPECT_EQ(error.rfind("cam.yaml: not a readable calibration file (", 0), 0u) << error;
}

/// A calibration file of the default camera's form with the given size and K.
std::string calibration(const std::string& width, const std::string& height, const std::string& K) {
  return "%YAML:1.0\n---\nimage_width: " + width + "\nimage_height: " + height +
         "\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ " + K +
         " ]\ndistortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0, 0, 0, 0, 0 ]\n";
}

TEST(CameraModel, RefusesCalibrationsItCannotUseBeforeAllocatingForThem) {
  const std::string path = testing::TempDir() + "cam_bad.yaml";
  const std::string good_K = "463.52, 0., 191.5, 0., 463.52, 143.5, 0., 0., 1.";
  auto load_error = [&](const std::string& text) {
    std::ofstream(path) << text;
    std::string error;
    EXPECT_FALSE(CameraModel::load(path, error)) << text;
    return error.substr(std::min(error.size(), path.size() + 2));
  };
  std::ofstream(path) << calibration("384", "288", good_K);
  std::string error;
  ASSERT_TRUE(CameraModel::load(path, error)) << error;

  EXPECT_EQ(load_error(calibration("384", "288", "463.52, 0.5, 191.5, 0., 463.52, 143.5, 0., 0., 1.")),
            "camera_matrix must read [fx 0 cx; 0 fy cy; 0 0 1] (skew is not modelled): its element (0, 1) is 0.5, not 0");
  EXPECT_EQ(load_error(calibration("384", "288", "463.52, 0., 191.5, 0., 463.52, 143.5, 0., 0., 0.")),
            "camera_matrix must read [fx 0 cx; 0 fy cy; 0 0 1] (skew is not modelled): its element (2, 2) is 0, not 1");
  EXPECT_EQ(load_error(calibration("384", "288", "1e-300, 0., 191.5, 0., 463.52, 143.5, 0., 0., 1.")),
            "camera_matrix: fx: 1e-300 is out of range [1, 1e+06] px");
  EXPECT_EQ(load_error(calibration("384", "288", "463.52, 0., -1e9, 0., 463.52, 143.5, 0., 0., 1.")),
            "camera_matrix: cx: -1e+09 is out of range [0, 384] px");
  EXPECT_EQ(load_error(calibration("384.7", "288", good_K)), "image_width must be a whole number of pixels, not 384.7");
  EXPECT_EQ(load_error(calibration("abc", "288", good_K)), "image_width must be a number of pixels, not 'abc'");
  EXPECT_EQ(load_error(calibration("100000", "100000", good_K)), "image_width: 100000 is out of range [1, 8192] px");
  EXPECT_EQ(load_error(calibration("8192", "8192", good_K)),
            "8192 x 8192 px is more than the 16777216 px of the largest image this reads");
  // Two numbers an element (dt "2d"): K's checks read every other one, and the
  // NaNs between them were taken.
  EXPECT_EQ(load_error("%YAML:1.0\n---\nimage_width: 96\nimage_height: 72\ncamera_matrix: !!opencv-matrix\n   rows: 3\n"
                       "   cols: 3\n   dt: \"2d\"\n   data: [ 90., 0., 47.5, .NaN, .NaN, .NaN, 0., 90., 35.5, .NaN, .NaN, .NaN,"
                       " 0., 0., 1., .NaN, .NaN, .NaN ]\ndistortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 4\n"
                       "   dt: d\n   data: [ 0., 0., 0., 0. ]\n"),
            "camera_matrix and distortion_coefficients must hold one number an element (dt: d)");
  // A matrix's declared size is bounded before OpenCV allocates it (cols
  // 2147483647 asked for 48 GB; found by fuzz/camera_fuzz.cpp).
  std::string huge = calibration("384", "288", good_K);
  huge.replace(huge.find("cols: 3"), 7, "cols: 2147483647");
  EXPECT_EQ(load_error(huge), "camera_matrix must give its rows and cols, 9 values at most");
  EXPECT_FALSE(CameraModel::load("/dev/zero", error));
  EXPECT_EQ(error, "/dev/zero: cannot read camera calibration file: a character device, not a file");
}

}  // namespace
