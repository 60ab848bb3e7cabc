#pragma once
/// The helicopter's own shadow on the ground and the pad: a simple silhouette
/// (ellipsoids and capsules in the body frame) cast along the sun direction onto
/// the ground plane z_p = 0.

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

namespace sim_camera {

/// Solid parts of the vehicle in the body frame (FRD) [m].
struct Silhouette {
  struct Ellipsoid {
    Eigen::Vector3d center_b;
    Eigen::Vector3d semi_axes;  ///< along body x, y, z [m]
  };
  /// All points within `radius` of the segment a–b.
  struct Capsule {
    Eigen::Vector3d a_b, b_b;
    double radius = 0;
  };
  std::vector<Ellipsoid> ellipsoids;
  std::vector<Capsule> capsules;

  /// A Yamaha RMAX-like outline: fuselage (2.7 × 0.7 × 0.9 m), tail boom and
  /// fin, two skids 0.70 m below the body origin and 0.76 m apart on struts (the
  /// contact geometry of docs/sim.md). The rotor disc casts no shadow here.
  static Silhouette helicopter();
};

/// A silhouette at a pose, lit by the sun: what fraction of the sun's disc each
/// ground point sees hidden. The edge is softened over the penumbra (the sun's
/// angular radius times the distance to the occluder) plus half the pixel
/// footprint, which also keeps the shadow's outline free of aliasing.
class ShadowCaster {
 public:
  /// \param R_p_b, p_p_b  the vehicle pose: body → pad rotation, body origin in the pad frame [m]
  /// \param to_sun_p      unit vector towards the sun, pad frame (z > 0: above the horizon)
  ShadowCaster(const Silhouette& silhouette, const Eigen::Matrix3d& R_p_b,
               const Eigen::Vector3d& p_p_b, const Eigen::Vector3d& to_sun_p);

  /// Whether ground point (x, y) [m] may lie in the shadow at all (a bounding box).
  bool may_shadow(float x, float y) const {
    return x >= lo_x_ && x <= hi_x_ && y >= lo_y_ && y <= hi_y_;
  }
  /// Hidden fraction of the sun [0..1] at ground point (x, y) [m]; `footprint` is
  /// the pixel's footprint there [m].
  float fraction(float x, float y, float footprint) const { return fraction(x, y, footprint, kAll); }
  /// The same from the parts in `parts` alone (bit i: part i, ellipsoids first).
  float fraction(float x, float y, float footprint, uint32_t parts) const;
  /// fraction() for n ≤ kRow ground points at once (vectorised), into `hidden`.
  void fraction_row(const float* x, const float* y, const float* footprint, int n, uint32_t parts,
                    float* hidden) const;
  static constexpr int kRow = 8;
  /// The parts whose shadows may reach into the ground rectangle [m].
  uint32_t parts_near(float lo_x, float hi_x, float lo_y, float hi_y) const;
  /// Whether one part (a single bit) hides the whole sun at every point of the
  /// convex ground polygon with these corners, footprints up to `footprint`
  /// [m]: it does at the corners (each part's shadow is convex).
  bool hides_all(uint32_t part, std::span<const Eigen::Vector2f> corners, float footprint) const;
  /// Whether one part (a single bit) leaves the whole sun to every ground
  /// point within `radius` of `centre` [m], footprints up to `footprint` [m]:
  /// its clearance at the centre exceeds the radius (a ground point that moves
  /// by δ moves its sun ray by δ).
  bool lights_all(uint32_t part, const Eigen::Vector2f& centre, float radius, float footprint) const;
  static constexpr uint32_t kAll = ~0u;

  /// The sun's angular radius [rad].
  static constexpr float kSunAngularRadius = 0.00465f;

 private:
  /// A part's shadow's bounding box on the ground [m].
  struct Box {
    float lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
    bool contains(float x, float y) const {
      return x >= lo_x && x <= hi_x && y >= lo_y && y <= hi_y;
    }
    /// contains() without branches.
    bool holds(float x, float y) const {
      return (x >= lo_x) & (x <= hi_x) & (y >= lo_y) & (y <= hi_y);
    }
  };
  struct PlacedEllipsoid {
    Eigen::Matrix3f M;   // pad → unit-sphere coordinates: A⁻¹ R_b_p
    Eigen::Vector3f A;   // semi axes
    Eigen::Vector3f c;   // centre, pad frame
    Eigen::Vector3f dq;  // M · to_sun
    float dq2 = 1;
    float min_axis = 1;  // smallest semi-axis [m]
    Box box;
  };
  struct PlacedCapsule {
    Eigen::Vector3f a, v;  // a, b − a in the pad frame
    float vv = 0, uv = 0, radius = 0;
    Box box;
  };
  /// Where the sun ray from ground point (x, y) (P + λ s, λ ≥ 0) passes a
  /// part closest: λ there [m], and for an ellipsoid the point q in its
  /// unit-sphere coordinates, for a capsule the distance from its axis segment
  /// [m]. Branch-free, so that loops over ground points vectorise.
  struct EllipsoidPass {
    float lambda, qx, qy, qz;
  };
  struct CapsulePass {
    float lambda, distance;
  };
  static EllipsoidPass pass(const PlacedEllipsoid& e, float x, float y);
  static CapsulePass pass(const PlacedCapsule& c, const Eigen::Vector3f& sun, float x, float y);
  /// The hidden fraction of the sun at ground point (x, y) from one part.
  static float ellipsoid_hidden(const PlacedEllipsoid& e, float x, float y, float footprint);
  static float capsule_hidden(const PlacedCapsule& c, const Eigen::Vector3f& sun, float x, float y,
                              float footprint);

  Eigen::Vector3f sun_;
  std::vector<PlacedEllipsoid> ellipsoids_;
  std::vector<PlacedCapsule> capsules_;
  float lo_x_ = 1, hi_x_ = -1, lo_y_ = 1, hi_y_ = -1;
};

}  // namespace sim_camera
