#pragma once
/// @file
/// A simulated 2D / 3D LiDAR in a world of vertical walls (one floor of a region graph), a floor,
/// a ceiling and obstacles (axis-aligned boxes, vertical cylinders for people). Rays are cast
/// exactly against the geometry through a uniform grid of wall segments; range noise, outliers
/// and misses come from a seeded core::Rng, so the same world, pose and options give the same
/// scan, bit for bit. The sensor sees only what its rays reach within max_range_m (walls occlude,
/// obstacles occlude): partial views come from where the sensor stands and which walls exist.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"
#include "sketchnav/graph/walls.hpp"

namespace sketchnav::sim {

/// An axis-aligned box obstacle (furniture, a cabinet), world frame, metres; min < max.
struct BoxObstacle {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
};

/// A vertical cylinder (a person), world frame, metres; radius > 0, z_min < z_max.
struct CylinderObstacle {
  core::Vec2 center = core::Vec2::Zero();
  double radius_m = 0.25;
  double z_min_m = 0.0;
  double z_max_m = 1.8;
};

/// What a ray can hit. Walls span floor_z_m .. ceiling_z_m.
struct World {
  std::vector<graph::WallSegment> walls;  ///< Vertical wall pieces, world frame, metres.
  double floor_z_m = 0.0;                 ///< Absolute z of the floor plane, metres.
  double ceiling_z_m = 3.0;               ///< Absolute z of the ceiling plane; > floor_z_m.
  std::vector<BoxObstacle> boxes;
  std::vector<CylinderObstacle> cylinders;
};

/// The world of floor `floor_id` of `graph`: its FloorWallSegments, floor at elevation_m and
/// ceiling at elevation_m + ceiling_m, no obstacles. Errors: those of FloorWallSegments (unknown
/// floor) and a floor without walls.
core::Result<World> WorldFromGraph(const graph::RegionGraph& graph, const std::string& floor_id,
                                   const graph::WallSegmentOptions& wall_options = {});

/// Parameters of a LiDAR. Defaults: a 2D scanner (one channel, 1440 beams over 360 deg,
/// 0.1 .. 30 m, 2 cm noise, no outliers). Vlp16Options() gives a 16 x 1800 3D sensor.
struct LidarOptions {
  /// Beams per channel over the horizontal field of view; >= 1. Default 1440 (0.25 deg).
  int beams = 1440;
  /// Horizontal field of view, rad, centred on the sensor's +x axis; in (0, 2 pi]. With 2 pi the
  /// first beam points along -x and the beams are spaced 2 pi / beams.
  double fov_rad = 2.0 * 3.14159265358979323846;
  /// Elevation of each channel above the sensor's xy plane, rad, each in (-pi/2, pi/2); non-empty.
  /// {0} is a 2D scanner.
  std::vector<double> vertical_angles_rad = {0.0};
  /// Returns nearer than this are discarded (the sensor's blind zone), metres; >= 0. Default 0.1.
  double min_range_m = 0.1;
  /// No return beyond this (the beam is lost), metres; > min_range_m. Default 30 m.
  double max_range_m = 30.0;
  /// Standard deviation of the range noise along the ray, metres; >= 0. Default 0.02.
  double noise_sigma_m = 0.02;
  /// Share of returns replaced by outliers (a range uniform in [min_range_m, true range] along
  /// the same beam: dust, glass, multipath); in [0, 1). Default 0.
  double outlier_fraction = 0.0;
  /// Share of returns dropped at random (dark or specular surfaces); in [0, 1). Default 0.
  double dropout_fraction = 0.0;
  /// Cell size of the uniform grid over the wall segments, metres; > 0. Default 1 m.
  double grid_cell_m = 1.0;
  /// Seed of the noise, outliers and dropouts.
  std::uint64_t seed = 1;
  /// Ok, or the first violated rule: "<field> = <value>: <rule>".
  core::Status Validate() const;
};

/// A Velodyne VLP-16-like sensor: 16 channels from -15 to +15 deg in 2 deg steps, 1800 beams,
/// 100 m range; the other fields default.
LidarOptions Vlp16Options();

/// What a return hit.
enum class HitKind : std::uint8_t { kWall, kFloor, kCeiling, kBox, kCylinder, kOutlier };

/// One simulated scan.
struct Scan {
  /// Returns in the sensor frame (x forward, z up), metres, in firing order (channel-major:
  /// all beams of channel 0, then channel 1, ...).
  std::vector<Eigen::Vector3d> points_sensor;
  /// What each return hit (kOutlier for a replaced return), parallel to points_sensor.
  std::vector<HitKind> kinds;
  std::size_t rays = 0;     ///< Rays cast.
  std::size_t misses = 0;   ///< Rays with nothing within [min_range_m, max_range_m].
  std::size_t dropped = 0;  ///< Returns removed by dropout_fraction.
};

/// A ray caster over a fixed world (the grid is built once; Cast is const and reentrant).
class Lidar {
 public:
  /// Builds the grid index. Errors: options.Validate(), a world with ceiling <= floor, or a
  /// non-finite / degenerate obstacle.
  static core::Result<Lidar> Create(World world, const LidarOptions& options);

  /// The distance along the unit direction `dir` from `origin` to the first surface, or a
  /// negative value when nothing is hit within max_range_m. Exact (no noise). `kind` receives
  /// what was hit when not null.
  double Raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                 HitKind* kind = nullptr) const;

  /// One scan from `T_world_sensor` (the sensor's pose in the world). Deterministic: the noise
  /// stream is derived from options.seed and `scan_index`, so scan k of a sequence is the same
  /// whatever scans were taken before it.
  Scan Cast(const core::Pose3& T_world_sensor, std::uint64_t scan_index = 0) const;

  const World& world() const { return world_; }
  const LidarOptions& options() const { return options_; }

 private:
  Lidar() = default;
  /// Nearest wall crossing of the ray (t in metres along the 3D unit ray), or +inf.
  double CastWalls(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max) const;

  World world_;
  LidarOptions options_;
  // Uniform grid over the walls' bounding box: cell (i, j) lists indices into world_.walls.
  core::Vec2 grid_origin_ = core::Vec2::Zero();
  int grid_nx_ = 0;
  int grid_ny_ = 0;
  std::vector<std::vector<int>> cells_;
};

}  // namespace sketchnav::sim
