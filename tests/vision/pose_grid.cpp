#include "pose_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace synth {

std::vector<Viewpoint> grid(const std::vector<double>& distances,
                            const std::vector<double>& elevations,
                            const std::vector<double>& azimuths) {
  std::vector<Viewpoint> v;
  for (double d : distances)
    for (double e : elevations)
      for (double a : azimuths) v.push_back(Viewpoint{d, e, a, 0});
  return v;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (pos - i) * (v[j] - v[i]);
}

Summary evaluate(const landing::CameraModel& camera, const landing::Pad& pad,
                 const std::vector<Viewpoint>& views,
                 const landing::vision::DetectorOptions& options, const Scene& base,
                 std::vector<Outcome>* outcomes) {
  Summary s;
  std::vector<double> pos, att;
  landing::vision::PadDetector detector(camera, pad, options);
  for (size_t i = 0; i < views.size(); ++i) {
    const Viewpoint& v = views[i];
    const PadPose truth = look_at(v.distance, v.elevation, v.azimuth, v.roll);
    Scene scene = base;
    scene.seed = base.seed + i;
    const cv::Mat img = render(camera, pad, truth, scene);
    detector.reset();
    const auto r =
        detector.detect({img.data, img.cols, img.rows, static_cast<ptrdiff_t>(img.step)});
    Outcome o;
    o.view = v;
    for (int k = 0; k < static_cast<int>(pad.triplets().size()); ++k)
      o.triplet_in_view = o.triplet_in_view || triplet_in_view(camera, pad, truth, k);
    o.found = r.found;
    if (!r.found && r.refused) ++s.refused[r.refused];
    ++s.cases;
    if (o.triplet_in_view) ++s.in_view;
    if (r.found) {
      ++s.found;
      if (o.triplet_in_view) ++s.found_in_view;
      o.triplet = r.triplet;
      o.rms_px = r.pose.rms_px;
      o.position_error =
          (r.pose.pose.camera_position() - truth.camera_position()).norm() / v.distance;
      o.attitude_error = rotation_error(r.pose.pose.R(), truth.R());
      o.wrong = o.position_error > 0.1 || o.attitude_error > 5 * std::numbers::pi / 180;
      if (o.wrong) ++s.wrong;
      pos.push_back(o.position_error);
      att.push_back(o.attitude_error);
    }
    if (outcomes) outcomes->push_back(o);
  }
  s.median_position = quantile(pos, 0.5);
  s.p95_position = quantile(pos, 0.95);
  s.median_attitude = quantile(att, 0.5);
  s.p95_attitude = quantile(att, 0.95);
  return s;
}

}  // namespace synth
