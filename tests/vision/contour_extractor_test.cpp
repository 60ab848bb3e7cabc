#include <vision/contour_extractor.hpp>

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <random>

namespace {

using namespace landing::vision;

GreyView view(const cv::Mat& m) {
  return GreyView{m.data, m.cols, m.rows, static_cast<ptrdiff_t>(m.step)};
}

ContourExtractorOptions permissive() {
  ContourExtractorOptions o;
  o.min_length = 1;
  o.min_edge_strength = 1;
  o.keep_border_contours = true;
  return o;
}

TEST(ContourExtractor, TracesASinglePixelAndARingWithItsHole) {
  cv::Mat img(20, 20, CV_8U, cv::Scalar(200));
  img.at<uint8_t>(3, 4) = 10;
  img(cv::Rect(8, 8, 5, 5)).setTo(10);
  img.at<uint8_t>(10, 10) = 200;  // a one-pixel hole
  ContourExtractor ex(permissive());
  ContourSet set;
  ex.extract(view(img), 100, set);
  ASSERT_EQ(set.contours.size(), 3u);
  std::vector<double> areas;
  for (const Contour& c : set.contours) areas.push_back(c.area);
  std::sort(areas.begin(), areas.end());
  EXPECT_EQ(areas, (std::vector<double>{-1, 1, 25}));
  for (const Contour& c : set.contours) {
    EXPECT_FALSE(c.touches_border);
    if (c.area == 1) {
      EXPECT_EQ(c.length(), 4u);
      EXPECT_EQ(c.min_x, 4);
      EXPECT_EQ(c.min_y, 3);
    }
    if (c.area == 25) {
      EXPECT_EQ(c.length(), 20u);
    }
    if (c.area == -1) {
      EXPECT_TRUE(c.is_hole());
    }
  }
}

TEST(ContourExtractor, FindsAsManyBoundariesAsOpenCvOnRandomBlobs) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    cv::Mat img(120, 150, CV_8U, cv::Scalar(220));
    std::uniform_int_distribution<int> x(0, 149), y(0, 119), r(1, 9);
    for (int i = 0; i < 40; ++i) cv::circle(img, {x(rng), y(rng)}, r(rng), cv::Scalar(20), -1);
    for (int i = 0; i < 25; ++i) cv::circle(img, {x(rng), y(rng)}, r(rng) / 2, cv::Scalar(220), -1);
    // Speckle, to exercise diagonal connections.
    for (int i = 0; i < 300; ++i) img.at<uint8_t>(y(rng), x(rng)) = (i % 2) ? 20 : 220;
    ContourExtractor ex(permissive());
    ContourSet set;
    ex.extract(view(img), 128, set);
    size_t outer = 0, holes = 0;
    for (const Contour& c : set.contours) (c.is_hole() ? holes : outer)++;

    cv::Mat bin = img < 128;
    std::vector<std::vector<cv::Point>> cs;
    std::vector<cv::Vec4i> hierarchy;
    cv::findContours(bin, cs, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
    size_t cv_outer = 0, cv_holes = 0;
    for (const auto& h : hierarchy) (h[3] < 0 ? cv_outer : cv_holes)++;
    EXPECT_EQ(outer, cv_outer) << "trial " << trial;
    EXPECT_EQ(holes, cv_holes) << "trial " << trial;
    // The enclosed areas add up to the dark pixel count.
    double area = 0;
    for (const Contour& c : set.contours) area += c.area;
    EXPECT_EQ(area, cv::countNonZero(bin)) << "trial " << trial;
  }
}

TEST(ContourExtractor, DropsBorderWeakShortAndLongContours) {
  cv::Mat img(40, 60, CV_8U, cv::Scalar(200));
  img(cv::Rect(0, 10, 6, 6)).setTo(10);    // touches the border
  img(cv::Rect(20, 10, 6, 6)).setTo(190);  // weak: 10 levels below the background
  img(cv::Rect(40, 10, 2, 2)).setTo(10);   // short: 8 cracks
  img(cv::Rect(30, 25, 8, 8)).setTo(10);   // kept: 32 cracks
  ContourExtractorOptions o;
  o.min_edge_strength = 16;
  o.min_length = 12;
  o.max_length = 100;
  ContourExtractor ex(o);
  ContourSet set;
  ex.extract(view(img), 195, set);
  ASSERT_EQ(set.contours.size(), 1u);
  EXPECT_EQ(set.contours[0].area, 64);
  o.max_length = 31;
  ContourExtractor ex2(o);
  ex2.extract(view(img), 195, set);
  EXPECT_TRUE(set.contours.empty());
  o.keep_border_contours = true;
  o.max_length = 100;
  ContourExtractor ex3(o);
  ex3.extract(view(img), 195, set);
  ASSERT_EQ(set.contours.size(), 2u);
  EXPECT_TRUE(set.contours[0].touches_border);
}

TEST(ContourExtractor, SubpixelPointsLieOnASmoothDiscEdge) {
  // A disc of radius 12.3 px at (40.37, 31.81), area-sampled 16× (exact coverage).
  const double cx = 40.37, cy = 31.81, r = 12.3;
  const int S = 16;
  cv::Mat big(64 * S, 80 * S, CV_8U, cv::Scalar(200)), img;
  cv::circle(big,
             cv::Point(static_cast<int>(std::lround(((cx + 0.5) * S - 0.5) * 256)),
                       static_cast<int>(std::lround(((cy + 0.5) * S - 0.5) * 256))),
             static_cast<int>(std::lround(r * S * 256)), cv::Scalar(20), -1, cv::LINE_8, 8);
  cv::resize(big, img, cv::Size(80, 64), 0, 0, cv::INTER_AREA);
  ContourExtractor ex;
  ContourSet set;
  ex.extract(view(img), 110, set);
  ASSERT_EQ(set.contours.size(), 1u);
  std::vector<Eigen::Vector2d> pts;
  edge_points(view(img), set, set.contours[0], 110, pts);
  EXPECT_EQ(pts.size(), set.contours[0].length());
  double max_err = 0, mean_err = 0;
  for (const auto& p : pts) {
    const double e = (p - Eigen::Vector2d(cx, cy)).norm() - r;
    max_err = std::max(max_err, std::abs(e));
    mean_err += e / pts.size();
  }
  EXPECT_LT(max_err, 0.12);
  EXPECT_LT(std::abs(mean_err), 0.02);
}

TEST(ContourExtractor, ReusesBuffersAcrossImagesOfOneSize) {
  cv::Mat img(30, 30, CV_8U, cv::Scalar(200));
  img(cv::Rect(10, 10, 5, 5)).setTo(10);
  ContourExtractor ex;
  ContourSet set;
  for (int i = 0; i < 70000; i += 1000) {  // crosses the 16-bit stamp wrap-around on the way
    for (int k = 0; k < 1000; ++k) ex.extract(view(img), 100, set);
    ASSERT_EQ(set.contours.size(), 1u) << i;
  }
}

}  // namespace
