// The noise model against the extractor's actual errors: fitted ellipses on
// synthetic frames compared with the exact projected conics.

#include "synthetic_image.hpp"

#include <vision/pad_detector.hpp>

#include <gtest/gtest.h>

#include <numbers>

namespace {

using namespace landing::vision;
using synth::default_pad;

TEST(NoiseModel, PredictsTheExtractorsCentreAndAxisErrors) {
  const auto cam = synth::scaled_camera(384, 288, false);
  PadDetector det(cam, default_pad());
  std::vector<double> zc, zl;
  double axis_bias = 0;
  int seed = 1;
  for (double d : {1.5, 4.0, 9.0})
    for (double el : {30.0, 60.0, 90.0})
      for (double az : {10.0, 200.0}) {
        const PadPose truth =
            synth::look_at(d, el * std::numbers::pi / 180, az * std::numbers::pi / 180);
        synth::Scene scene;
        scene.seed = seed++;
        const cv::Mat img = synth::render(cam, default_pad(), truth, scene);
        det.reset();
        det.detect(synth::view(img));
        const auto r = det.detect(synth::view(img));  // at the pattern's threshold
        ASSERT_TRUE(r.found);
        for (const PadMatch& m : r.matches) {
          const MeasuredEllipse& e = det.ellipses()[m.ellipse];
          const landing::PadDisc& pd = default_pad().triplets()[m.triplet].discs[m.disc];
          const auto p =
              predict_ellipse(cam.K(), truth, pd.center, m.inner ? pd.inner_radius : pd.radius);
          ASSERT_TRUE(p);
          zc.push_back((e.fit.ellipse.center.x() - p->center.x()) / e.sigma_center);
          zc.push_back((e.fit.ellipse.center.y() - p->center.y()) / e.sigma_center);
          zl.push_back((e.fit.ellipse.a - p->a) / e.sigma_axis);
          zl.push_back((e.fit.ellipse.b - p->b) / e.sigma_axis);
          axis_bias += (e.fit.ellipse.a - p->a) + (e.fit.ellipse.b - p->b);
        }
      }
  auto rms = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x * x;
    return std::sqrt(s / v.size());
  };
  ASSERT_GT(zc.size(), 300u);
  // Normalised errors of unit spread: σ_c and σ_l are neither optimistic nor
  // pessimistic by more than a third.
  EXPECT_GT(rms(zc), 0.67);
  EXPECT_LT(rms(zc), 1.33);
  EXPECT_GT(rms(zl), 0.67);
  EXPECT_LT(rms(zl), 1.33);
  // No size bias left after the curvature correction [px].
  EXPECT_LT(std::abs(axis_bias / zl.size()), 0.01);
}

}  // namespace
