// landing::write_grey_png against OpenCV's PNG decoder.

#include <landing/png.hpp>

#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <vector>

namespace {

namespace fs = std::filesystem;

TEST(Png, OpenCvReadsBackEveryPixel) {
  // Odd sizes, every grey level, rows that differ (the Up filter) and repeat.
  for (auto [w, h] : {std::pair{1, 1}, {7, 3}, {384, 288}, {1001, 17}}) {
    std::vector<uint8_t> pixels(static_cast<size_t>(w) * h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) pixels[static_cast<size_t>(y) * w + x] = static_cast<uint8_t>(x * 7 + y * y * 3);
    const fs::path path = fs::temp_directory_path() / ("alight_png_test_" + std::to_string(w) + ".png");
    ASSERT_FALSE(landing::write_grey_png(path.string(), w, h, pixels.data()));
    const cv::Mat back = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(back.empty()) << path;
    EXPECT_EQ(back.type(), CV_8UC1);
    ASSERT_EQ(back.cols, w);
    ASSERT_EQ(back.rows, h);
    int differ = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) differ += back.at<uint8_t>(y, x) != pixels[static_cast<size_t>(y) * w + x];
    EXPECT_EQ(differ, 0) << w << "x" << h;
    fs::remove(path);
  }
}

TEST(Png, AnUnwritablePathIsAnErrorNamingIt) {
  const uint8_t pixel = 0;
  const auto problem = landing::write_grey_png("/nonexistent-dir/x.png", 1, 1, &pixel);
  ASSERT_TRUE(problem);
  EXPECT_NE(problem->find("/nonexistent-dir/x.png"), std::string::npos) << *problem;
  EXPECT_TRUE(landing::write_grey_png("/tmp/empty.png", 0, 5, &pixel));
}

}  // namespace
