// Identification: which triplet, which disc is disc 0, under every rotation,
// roll and mirror, and never the neighbour that looks alike at twice the range.

#include "synthetic_image.hpp"

#include <vision/pad_detector.hpp>

#include <opencv2/core.hpp>

#include <gtest/gtest.h>

#include <numbers>

namespace {

using namespace landing::vision;
using synth::default_pad;

constexpr double kDeg = std::numbers::pi / 180;
constexpr double kMaxPositionError = 0.05;  // of the range: beyond, the identification was wrong
constexpr double kMaxAttitudeError = 3 * kDeg;

struct Check {
  bool found = false;
  int triplet = -1;
  double position = 0, attitude = 0;
};

Check detect(const landing::CameraModel& cam, const PadPose& truth, const synth::Scene& scene,
             DetectorMode mode = DetectorMode::kFull) {
  DetectorOptions o;
  o.mode = mode;
  PadDetector det(cam, default_pad(), o);
  const cv::Mat img = synth::render(cam, default_pad(), truth, scene);
  const auto r = det.detect(synth::view(img));
  Check c;
  c.found = r.found;
  c.triplet = r.triplet;
  if (r.found) {
    c.position = (r.pose.pose.camera_position() - truth.camera_position()).norm() / truth.t.norm();
    c.attitude = synth::rotation_error(r.pose.pose.R(), truth.R());
  }
  return c;
}

TEST(PadIdentifier, IdentifiesDiscZeroUnderEveryRotationOfThePadAndRollOfTheCamera) {
  const auto cam = synth::scaled_camera(384, 288);
  int seed = 1;
  for (double az = 0; az < 360; az += 30)
    for (double roll : {0.0, 90.0, 180.0, 270.0}) {
      synth::Scene scene;
      scene.seed = seed++;
      const PadPose truth = synth::look_at(6, 55 * kDeg, az * kDeg, roll * kDeg);
      const Check c = detect(cam, truth, scene);
      ASSERT_TRUE(c.found) << "az " << az << " roll " << roll;
      EXPECT_EQ(c.triplet, 4);
      EXPECT_LT(c.position, 0.01) << "az " << az << " roll " << roll;
      EXPECT_LT(c.attitude, 0.5 * kDeg) << "az " << az << " roll " << roll;
    }
}

TEST(PadIdentifier, TheLargestWholeTripletIsIdentifiedAtEveryScale) {
  // Close enough that triplet k is the largest entirely in the image, the
  // bigger ones cut by its border.
  const auto cam = synth::scaled_camera(384, 288);
  const double half_height =
      0.5 * cam.height() / cam.fy();  // tan of half the vertical field of view
  for (int k = 0; k < 5; ++k)
    for (double az : {20.0, 140.0, 260.0}) {
      const landing::PadTriplet& t = default_pad().triplets()[k];
      const double range = 1.35 * (t.circumradius + t.disc_radius) / half_height;
      synth::Scene scene;
      scene.seed = 10 * k + static_cast<int>(az);
      const PadPose truth = synth::look_at(range, 80 * kDeg, az * kDeg);
      ASSERT_TRUE(synth::triplet_in_view(cam, default_pad(), truth, k));
      if (k < 4) {
        ASSERT_FALSE(synth::triplet_in_view(cam, default_pad(), truth, k + 1));
      }
      const Check c = detect(cam, truth, scene);
      ASSERT_TRUE(c.found) << k;
      EXPECT_EQ(c.triplet, k);
      EXPECT_LT(c.position, 0.01) << k;
    }
}

TEST(PadIdentifier, MirroredImagesAreNotTakenForThePad) {
  // A mirror image is no view of the printed face: its codes read backwards.
  // Whatever is reported must be a pose that the mirrored pattern can have;
  // here, with every triplet in view, nothing is.
  const auto cam = synth::scaled_camera(384, 288);
  int seed = 100, found = 0;
  for (double d : {3.0, 6.0, 10.0})
    for (double az : {10.0, 100.0, 220.0})
      for (int flip : {0, 1}) {
        synth::Scene scene;
        scene.seed = seed++;
        cv::Mat img = synth::render(cam, default_pad(), synth::look_at(d, 60 * kDeg, az * kDeg),
                                    scene),
                mirrored;
        cv::flip(img, mirrored, flip);
        PadDetector det(cam, default_pad());
        found += det.detect(synth::view(mirrored)).found;
      }
  EXPECT_EQ(found, 0);
}

TEST(PadIdentifier, NeighbourTripletsAreNotConfusedAtTheImageBorder) {
  // The pad far off, its centre near a corner: the big triplets are cut by
  // the border and the small ones' small holes are unresolved, so triplet 2
  // reads like triplet 4. Either the truth or nothing.
  const auto cam = synth::scaled_camera(384, 288);
  int seed = 300;
  for (double d : {8.0, 11.0, 14.0})
    for (double az : {0.0, 90.0, 180.0, 270.0})
      for (const Eigen::Vector3d& target :
           {Eigen::Vector3d(0.9, 0.7, 0), Eigen::Vector3d(-0.8, 0.9, 0),
            Eigen::Vector3d(1.2, -1.0, 0)}) {
        synth::Scene scene;
        scene.seed = seed++;
        const PadPose truth = synth::look_at(d, 50 * kDeg, az * kDeg, 0, target);
        const Check c = detect(cam, truth, scene);
        if (!c.found) continue;
        EXPECT_LT(c.position, kMaxPositionError) << d << " " << az << " triplet " << c.triplet;
        EXPECT_LT(c.attitude, kMaxAttitudeError) << d << " " << az << " triplet " << c.triplet;
      }
}

TEST(PadIdentifier, TripletCutByTheBorderGivesWayToTheNextOne) {
  // Close enough that triplet 4 cannot be whole: triplet 3 or smaller is used.
  const auto cam = synth::scaled_camera(384, 288);
  synth::Scene scene;
  const PadPose truth = synth::look_at(2.2, 70 * kDeg, 0.4);
  ASSERT_FALSE(synth::triplet_in_view(cam, default_pad(), truth, 4));
  const Check c = detect(cam, truth, scene);
  ASSERT_TRUE(c.found);
  EXPECT_LE(c.triplet, 3);
  EXPECT_LT(c.position, 0.005);
}

}  // namespace
