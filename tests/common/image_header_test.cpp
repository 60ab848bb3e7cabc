// Image sizes read from file headers, without decoding, for each format read.

#include <landing/image_header.hpp>
#include <landing/png.hpp>

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <fstream>
#include <sstream>
#include <vector>

namespace {

using landing::image_size;

std::string encoded(const std::string& extension, int width, int height) {
  std::vector<uchar> bytes;
  cv::imencode(extension, cv::Mat(height, width, CV_8U, cv::Scalar(90)), bytes);
  return std::string(bytes.begin(), bytes.end());
}

TEST(ImageHeader, ReadsTheSizeOfEachFormatAsOpenCvWritesIt) {
  for (const char* extension : {".png", ".jpg", ".bmp", ".pgm"}) {
    std::string error;
    const auto size = image_size(encoded(extension, 37, 21), error);
    ASSERT_TRUE(size) << extension << ": " << error;
    EXPECT_EQ(size->width, 37) << extension;
    EXPECT_EQ(size->height, 21) << extension;
  }
}

TEST(ImageHeader, ReadsAHugeSizeFromAFewBytes) {
  // A PNG's signature and IHDR for 20000 x 20000 px, no pixels: what a 439 KB
  // file of 400 MB decoded starts with.
  std::string png = encoded(".png", 1, 1).substr(0, 33);
  const unsigned char big[8] = {0, 0, 0x4e, 0x20, 0, 0, 0x4e, 0x20};
  png.replace(16, 8, reinterpret_cast<const char*>(big), 8);
  std::string error;
  const auto size = image_size(png, error);
  ASSERT_TRUE(size) << error;
  EXPECT_EQ(size->width, 20000);
  EXPECT_EQ(size->height, 20000);
}

TEST(ImageHeader, SaysWhatItCannotRead) {
  std::string error;
  EXPECT_FALSE(image_size("not an image", error));
  EXPECT_EQ(error, "not a PNG, JPEG, BMP or PGM/PPM image");
  EXPECT_FALSE(image_size(encoded(".png", 5, 5).substr(0, 12), error));
  EXPECT_EQ(error, "a PNG without its IHDR header");
  EXPECT_FALSE(image_size(encoded(".jpg", 5, 5).substr(0, 20), error));
  EXPECT_EQ(error, "a JPEG without a frame header");
  EXPECT_FALSE(image_size("P5\n# only a comment\n", error));
  EXPECT_EQ(error, "a PGM/PPM without its size");
}

}  // namespace
