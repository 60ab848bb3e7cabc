#include <mavlink/vehicle_track.hpp>

#include <algorithm>

namespace mavlink {
namespace {

template <typename Samples, typename T>
void add(Samples& samples, int64_t t, const T& value, int64_t keep) {
  if (!samples.empty() && t < samples.back().t) return;
  samples.push_back({t, value});
  while (samples.front().t < t - keep) samples.pop_front();
}

/// The value at t between the samples around it (`mix(a, b, f)`), or the
/// newest within `reach` past it.
template <typename Samples, typename Mix>
auto value_at(const Samples& samples, int64_t t, int64_t reach, Mix mix)
    -> std::optional<decltype(samples.front().value)> {
  using T = decltype(samples.front().value);
  if (samples.empty() || t < samples.front().t) return std::nullopt;
  if (t >= samples.back().t) {
    if (t - samples.back().t > reach) return std::nullopt;
    return samples.back().value;
  }
  const auto after = std::upper_bound(samples.begin(), samples.end(), t,
                                      [](int64_t time, const auto& s) { return time < s.t; });
  const auto before = after - 1;
  const double f = after->t == before->t
                       ? 0.0
                       : static_cast<double>(t - before->t) / static_cast<double>(after->t - before->t);
  return T(mix(before->value, after->value, f));
}

}  // namespace

void VehicleTrack::add_position(int64_t t_ns, const Eigen::Vector3d& p) {
  add(positions_, t_ns, p, keep_ns_);
}

void VehicleTrack::add_attitude(int64_t t_ns, const Eigen::Quaterniond& q) {
  add(attitudes_, t_ns, q.normalized(), keep_ns_);
}

std::optional<VehicleTrack::Pose> VehicleTrack::at(int64_t t_ns, int64_t reach_ns) const {
  const auto p = value_at(positions_, t_ns, reach_ns, [](const Eigen::Vector3d& a,
                                                          const Eigen::Vector3d& b, double f) {
    return Eigen::Vector3d(a + (b - a) * f);
  });
  const auto q = value_at(attitudes_, t_ns, reach_ns, [](const Eigen::Quaterniond& a,
                                                          const Eigen::Quaterniond& b, double f) {
    return a.slerp(f, b);
  });
  if (!p || !q) return std::nullopt;
  return Pose{*p, *q};
}

}  // namespace mavlink
