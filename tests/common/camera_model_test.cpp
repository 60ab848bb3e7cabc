#include <landing/camera_model.hpp>

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include <fstream>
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
  EXPECT_NEAR(cam.horizontal_fov() * 180 / M_PI, 45.0, 0.05);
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
  EXPECT_EQ(error, "/nonexistent.yaml: cannot read camera calibration file");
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

}  // namespace
