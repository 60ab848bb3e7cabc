#pragma once
/// Renders the landing pad lying on its ground as a calibrated camera sees it.
///
/// Per pixel: the undistorted ray of the pixel centre (RayTable, exact through
/// the calibration's lens distortion) meets the ground plane z_p = 0; the
/// reflectance there is that of a black disc, a white inner code disc, the white
/// pad square or the procedural ground. Edges are area-sampled: near the boundary
/// of a disc, an inner disc or the square, the pixel's coverage of the shape is
/// the exact coverage of a unit pixel square by the edge linearised at the pixel
/// centre (signed distance in pad coordinates over the gradient of that distance
/// in pixels, through the local ray Jacobian); for circles under 3 px radius,
/// where the edge's curve matters, the exact area of the pixel inside the
/// circle, the ray Jacobian constant over the pixel. Light: the sun (azimuth,
/// elevation) and the sky on Lambertian surfaces, optionally minus the
/// helicopter's shadow. The output is E·ρ [W/m²] per pixel; exposure_model.hpp
/// turns it into grey levels. docs/camera.md has the details.

#include <sim_camera/camera_pose.hpp>
#include <sim_camera/ground_texture.hpp>
#include <sim_camera/helicopter_shadow.hpp>
#include <sim_camera/ray_table.hpp>

#include <landing/angles.hpp>
#include <landing/camera_model.hpp>
#include <landing/pad.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace sim_camera {

/// Sun and sky.
struct Lighting {
  double sun_azimuth =
      135 * landing::kDeg;  ///< direction towards the sun, clockwise from north [rad]
  double sun_elevation = 45 * landing::kDeg;  ///< above the horizon [rad]
  double sun_irradiance = 1000;            ///< direct sunlight on a surface facing the sun [W/m²]
  double sky_irradiance = 100;             ///< diffuse skylight on a horizontal surface [W/m²]

  /// Unit vector towards the sun in the pad frame (x east, y north, z up).
  Eigen::Vector3d to_sun_p() const;
  /// Irradiance of a horizontal surface in full light: E_sun max(sin e, 0) + E_sky [W/m²].
  double ground_irradiance() const;
  /// The same in the helicopter's shadow: E_sky [W/m²].
  double shadow_irradiance() const { return sky_irradiance; }
};

struct Scene {
  Ground ground = Ground::kGrass;
  uint64_t ground_seed = 1;         ///< seeds the ground texture
  double white_reflectance = 0.8;   ///< the pad's white (matte) [0..1]
  double black_reflectance = 0.05;  ///< the discs' black [0..1]
  /// Sky radiance, as the E·ρ of a surface of reflectance `sky_factor` in full light.
  double sky_factor = 1.0;
  Lighting lighting;
};

class PadRenderer {
 public:
  /// Precondition: camera and pad valid (as their loaders return them).
  PadRenderer(const landing::CameraModel& camera, const landing::Pad& pad, const Scene& scene);

  /// Renders E·ρ [W/m²] into `out` (width × height floats, row-major): the mean
  /// over `poses`, the sub-exposures of a moving camera (one pose: a still
  /// frame). `shadow` may be null (no shadow). A camera at or below the ground
  /// plane sees black. Precondition: out.size() == width·height, poses not empty.
  void render(std::span<const CameraPose> poses, const ShadowCaster* shadow,
              std::span<float> out) const;
  /// One still frame, no shadow.
  std::vector<float> render(const CameraPose& pose) const;

  const landing::CameraModel& camera() const { return camera_; }
  const landing::Pad& pad() const { return pad_; }
  const Scene& scene() const { return scene_; }
  const GroundTexture& ground() const { return *ground_; }
  int width() const { return camera_.width(); }
  int height() const { return camera_.height(); }

  /// Whether tiles of 8 × 8 pixels that see the ground alone, or one colour of
  /// the pad alone, skip the look pixel by pixel (default on). Off: every pixel
  /// takes the long way, for tests to compare against.
  void set_tile_shortcuts(bool on) { tile_shortcuts_ = on; }

  /// Circles smaller than this radius [px] give each pixel its exact area inside
  /// them (larger ones: the edge linearised at the pixel).
  static constexpr float kExactBelowPx = 3.0f;

  struct PoseConstants;  ///< internal

 private:
  struct Disc {
    float cx, cy, r, ri;  // centre, radius, inner (white) radius [m]; ri = 0: solid
  };
  template <bool kAccumulate, bool kShadow>
  void render_pose(const CameraPose& pose, const ShadowCaster* shadow, float* out) const;
  /// The ground points (x, y) and footprints w [m] of the corner pixels of tiles
  /// of tile × tile pixels (nx × ny = (W / tile + 1) × (H / tile + 1), rounded
  /// up, the last ones the image's last pixels), row-major; NaN where a ray
  /// misses the ground.
  struct TileCorners {
    int nx = 0, ny = 0;
    std::vector<float> x, y, w;
  };
  TileCorners tile_corners(const PoseConstants& k, int tile) const;
  /// Per tile: whether it sees the ground alone, or one colour of the pad
  /// (white or black) alone, or else (mixed) needs a look pixel by pixel.
  /// kTileNear: inside the square, with the edges of a few discs (`near`) within
  /// reach and every other disc's wholly on one side (`black`: inside one's
  /// ring); its pixels ask only those few. kTileBorder: across the square's
  /// edge, no disc within reach: the ground, the white and the edge between.
  static constexpr int kTile = 8;  ///< classification tiles: pixels a side
  static constexpr uint8_t kTileMixed = 0, kTileNear = 1, kTileGround = 2, kTileWhite = 3,
                           kTileBlack = 4, kTileBorder = 5;
  struct NearDiscs {
    uint16_t disc[3];
    uint8_t count = 0;
    uint8_t black = 0;
  };
  struct TileBounds;  ///< a tile's corners' ground points and their bounds
  /// The bounds of every tile of tile × tile pixels from tile_corners(), row-major.
  std::vector<TileBounds> tile_bounds(const TileCorners& corners, int tile) const;
  void classify_tiles(const std::vector<TileBounds>& bounds, int tile, std::vector<uint8_t>& kind,
                      std::vector<NearDiscs>& near) const;
  /// Per tile: the shadow's parts that may reach it, and whether one of them
  /// hides the sun from all of it.
  void shadow_tiles(const std::vector<TileBounds>& bounds, const ShadowCaster& shadow, int tile,
                    std::vector<uint32_t>& parts, std::vector<uint8_t>& full) const;
  /// The reflectance at a ground point (X, Y) [m] within the pad square's reach
  /// (|X|, |Y| < half side + w), for pixel (u, v) of footprint bound w [m], from
  /// the discs in `list` (the others add `base` to the black): first whether
  /// the pixel lies wholly inside or outside each of them and inside the square
  /// (then `rho`, white or black), …
  bool one_colour(float X, float Y, float w, const uint16_t* list, size_t count, float base,
                  float& rho) const;
  /// one_colour() for the n ≤ kTile pixels of a kTileNear tile's row at once
  /// (branch-free: it vectorises), with the tile's discs: the same reflectance
  /// into rho where one colour holds; returns the lanes (bit u) where it does
  /// not, at an edge.
  uint32_t near_one_colour(int n, const float* X, const float* Y, const float* w,
                           const NearDiscs& near, float* rho) const;
  /// edge_reflectance() for pixels u0 … u0 + n − 1 (n ≤ kTile) of row v of a
  /// kTileNear tile at once, vectorised, into rho; returns the lanes (bit u)
  /// it cannot do (circles under 3 w, the square's edge, a pixel beside one
  /// without a ray), which need edge_reflectance().
  uint32_t near_edges(const PoseConstants& k, int u0, int v, int n, const float* X,
                      const float* Y, const float* w, const NearDiscs& near, float* rho) const;
  /// edge_reflectance() for pixels u0 … u0 + n − 1 (n ≤ kTile) of row v of a
  /// kTileBorder tile at once, vectorised: rho holds the ground's reflectance
  /// there and gets the pixels'.
  void border_edges(const PoseConstants& k, int u0, int v, int n, const float* X, const float* Y,
                    const float* w, float* rho) const;
  /// … else its coverage of each edge with the pixel's footprint; beyond the
  /// square's edge the ground's reflectance `ground` (NaN: looked up here).
  float edge_reflectance(float X, float Y, float w, float dither, const PoseConstants& k, int u,
                         int v, const uint16_t* list, size_t count, float base,
                         float ground = NAN) const;

  landing::CameraModel camera_;
  landing::Pad pad_;
  Scene scene_;
  std::shared_ptr<const RayTable> rays_;
  std::shared_ptr<const GroundTexture> ground_;
  std::vector<Disc> discs_;
  std::vector<uint16_t> all_discs_;
  /// A uniform grid over the pad square and one cell of margin. A cell lists the
  /// discs within one cell size of it (CSR: start, discs) and says whether all
  /// within one cell size of it is white, or black, or mixed: valid for pixel
  /// footprints up to a cell.
  struct DiscGrid {
    static constexpr uint8_t kWhite = 0, kBlack = 1, kMixed = 2;
    int n = 0;  // cells a side
    float lo = 0, cell = 1, inv_cell = 1;
    std::vector<uint32_t> start;
    std::vector<uint16_t> discs;
    std::vector<uint8_t> state;
    void build(const std::vector<Disc>& all, float half, int cells);
    size_t index(float X, float Y) const {
      const int i = std::clamp(static_cast<int>((X - lo) * inv_cell), 0, n - 1);
      const int j = std::clamp(static_cast<int>((Y - lo) * inv_cell), 0, n - 1);
      return static_cast<size_t>(j) * n + i;
    }
  };
  /// The finest grid whose cells hold a footprint of w [m], or null.
  const DiscGrid* grid_for(float w) const {
    for (const DiscGrid& g : grids_)
      if (w <= g.cell) return &g;
    return nullptr;
  }
  DiscGrid grids_[3];  // 256, 64 and 16 cells a side
  float half_ = 1;          // half the square's side [m]
  float white_ = 0.8f, black_ = 0.05f;
  bool tile_shortcuts_ = true;
};

}  // namespace sim_camera
