#pragma once
/// The autopilot's recent positions and attitudes, stamped on arrival, to
/// ask where the vehicle was at an earlier time (a camera frame's exposure,
/// which vision reports ~0.1 s later).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <deque>
#include <optional>

namespace mavlink {

class VehicleTrack {
 public:
  /// Samples older than this behind the newest are forgotten [s].
  explicit VehicleTrack(double keep_s = 2.0) : keep_ns_(static_cast<int64_t>(keep_s * 1e9)) {}

  /// Samples in time order (an older one than the newest is ignored).
  void add_position(int64_t t_ns, const Eigen::Vector3d& p);
  void add_attitude(int64_t t_ns, const Eigen::Quaterniond& q);

  struct Pose {
    Eigen::Vector3d p;
    Eigen::Quaterniond q;  ///< body → local NED
  };
  /// The pose at t: positions interpolated linearly, attitudes spherically,
  /// between the samples around t; up to `reach_ns` past the newest the
  /// newest. Nullopt before the oldest, beyond the reach, or with no samples.
  std::optional<Pose> at(int64_t t_ns, int64_t reach_ns = 50'000'000) const;

 private:
  template <typename T>
  struct Sample {
    int64_t t;
    T value;
  };
  int64_t keep_ns_;
  std::deque<Sample<Eigen::Vector3d>> positions_;
  std::deque<Sample<Eigen::Quaterniond>> attitudes_;
};

}  // namespace mavlink
