#pragma once
/// @file
/// What the aligned cloud shows that the sketch does not (`sketchnav align --changes`,
/// `formats/changes.md`, `formats/changes.schema.json`):
/// - obstacles: points in free space (inside a region of the floor) farther than
///   `wall_clearance_m` from every wall and not in a portal opening, clustered by PCL Euclidean
///   clustering, kept when they occlude what is behind them (single scans), with 2D / 3D
///   bounding boxes, point count and the region they stand in;
/// - removed walls: wall pieces with no point near them although the scan saw through them
///   (rays from the scan origin to points beyond the piece cross it);
/// - blocked portals: horizontal portals whose opening is covered by points.
/// Also the small cloud helpers the `align` command needs (height band, transform, inlier flags).
/// Deterministic: the same inputs give the same result, whatever PCL's internal order.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "sketchnav/align/alignment_io.hpp"
#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/json_util.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"
#include "sketchnav/graph/walls.hpp"
#include "sketchnav/io/cloud.hpp"

namespace sketchnav::align {

/// The points of `cloud` (cloud frame) with
/// flight_height_m - band_half_m <= z - elevation_m <= flight_height_m + band_half_m of `floor`,
/// in file order; every point when `band_half_m` is absent (the rule of AlignOptions::band_half_m).
Cloud SelectBand(const Cloud& cloud, const graph::Floor& floor,
                 const std::optional<double>& band_half_m);

/// `cloud` mapped through the homogeneous `T_sketch_cloud`, in order.
Cloud TransformCloud(const Cloud& cloud, const Eigen::Matrix4d& T_sketch_cloud);

/// Distance (m) of `p` from the nearest of `walls` in the plane; +inf when there is none.
double DistanceToWalls(const core::Vec2& p, const std::vector<graph::WallSegment>& walls);

/// Per point of `points` (sketch frame, only x and y used): true when it lies within
/// `inlier_dist_m` of a wall (the fitness rule of Align).
std::vector<bool> InlierFlags(const std::vector<Eigen::Vector3d>& points,
                              const std::vector<graph::WallSegment>& walls, double inlier_dist_m);

/// Parameters of DetectChanges. Defaults suit a 2 cm-noise LiDAR scan aligned to within a few cm.
struct ChangeOptions {
  /// Obstacle candidates lie farther than this from every wall, metres; > 0. Default 0.25 m
  /// (well beyond alignment error and wall thickness).
  double wall_clearance_m = 0.25;
  /// Euclidean clustering distance, metres; > 0. Default 0.2 m (2-4 voxels).
  double cluster_tolerance_m = 0.20;
  /// Clusters with fewer points are noise, not obstacles; >= 1. Default 10.
  int min_cluster_points = 10;
  /// Length of the wall pieces examined for removal, metres; >= 0.01. Default 0.5 m. (A wall
  /// longer than 65536 pieces is cut into 65536 longer ones.)
  double wall_piece_m = 0.5;
  /// A point within this distance of a wall piece supports it, if no other wall segment is
  /// nearer to the point (a cross wall's points do not hold up the wall they meet), metres;
  /// >= 0.01. Default 0.15 m.
  double wall_support_m = 0.15;
  /// A piece is "seen" when at least this many rays (scan origin -> point) cross it and end
  /// farther than wall_support_m beyond it; >= 1. Default 5.
  int min_rays_through = 5;
  /// Removed pieces shorter in total than this (merged along their wall) are not reported,
  /// metres; >= 0. Default 0.5 m.
  double min_removed_length_m = 0.5;
  /// A point within this distance of a portal segment stops in the opening there, metres; > 0.
  /// A bin of the opening is covered when more points stop in it than rays pass through it (with
  /// single_scan; formats/changes.md). Default 0.15 m.
  double portal_band_m = 0.15;
  /// Bin width along a portal's opening, metres; >= 0.001. Default 0.05 m. (An opening wider
  /// than 65536 bins gets 65536 wider ones.)
  double portal_bin_m = 0.05;
  /// A portal is blocked when at least this share of its bins is covered; in (0, 1].
  /// Default 0.5.
  double portal_blocked_fraction = 0.5;
  /// The cloud is one scan taken from the scan origin (a LiDAR sweep), so the ray from the origin
  /// to each point crossed free space: the evidence of removed walls and of occlusion. False for
  /// a map merged from several poses: removed walls are then not looked for and clusters are not
  /// tested for occlusion. Default true.
  bool single_scan = true;
  /// With single_scan, a cluster is an obstacle only if its points hide what is behind them: for
  /// each point, the share of the returns beside its ray (bearing within 5 cm at its range, at
  /// most 5 deg; height within cluster_tolerance_m) that lie farther than the point by more than
  /// cluster_tolerance_m; averaged over the cluster, at most this. A real object is the first
  /// return of its neighbours' rays too; a spray of spurious returns in mid-air (dust, rotor wash,
  /// range outliers around the sensor) is not. In (0, 1], 1 = no test. Default 0.5.
  double max_see_through = 0.5;
  /// Ok, or the first violated rule: "<field> = <value>: <rule>".
  core::Status Validate() const;
};

/// An unmodelled object.
struct Obstacle {
  std::size_t points = 0;
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero();  ///< 3D bounding box, sketch frame.
  Eigen::Vector3d max_m = Eigen::Vector3d::Zero();
  Eigen::Vector2d centroid_m = Eigen::Vector2d::Zero();
  std::string region;       ///< Region containing the centroid ("" when none).
  std::size_t first_index;  ///< Smallest index of its points in the analysed cloud (the order).
  /// Mean over its points of the share of returns beside their rays that lie beyond them, [0, 1]
  /// (ChangeOptions::max_see_through; 0 when not tested: single_scan false).
  double see_through = 0.0;
};

/// A stretch of sketch wall that the scan saw through.
struct RemovedWall {
  core::Vec2 a = core::Vec2::Zero();  ///< Sketch frame, metres.
  core::Vec2 b = core::Vec2::Zero();
  double length_m = 0.0;
  std::size_t wall_index = 0;       ///< Index into the wall segments given.
  std::size_t rays_through = 0;     ///< Rays crossing it (summed over its pieces).
};

/// A portal whose opening is covered by points.
struct BlockedPortal {
  std::string portal;
  double covered_fraction = 0.0;  ///< Share of the opening's bins with a point, [0, 1].
  std::size_t points = 0;         ///< Points within portal_band_m of the opening.
};

/// The outcome of DetectChanges.
struct ChangeReport {
  std::vector<Obstacle> obstacles;         ///< By first_index.
  std::vector<RemovedWall> removed_walls;  ///< By wall index, then along the wall.
  std::vector<BlockedPortal> blocked_portals;  ///< Graph order.
  std::size_t points_analysed = 0;
  std::size_t points_free = 0;  ///< Obstacle candidates before clustering.
  core::Vec2 scan_origin_m = core::Vec2::Zero();
};

/// Finds the changes on floor `floor_id` of `graph` shown by `cloud_sketch` (points already in
/// the sketch frame, e.g. SelectBand then TransformCloud). `walls` are that floor's
/// graph::FloorWallSegments; `scan_origin_m` is the sensor position in the sketch frame (for a
/// single scan, T_sketch_cloud applied to the cloud origin): the "seen" rule of removed walls
/// assumes the cloud is one scan from there (an aggregated map cloud gives too few or wrong rays).
/// Points with a non-finite coordinate are not analysed (not counted in points_analysed; the
/// indices reported stay those of `cloud_sketch`).
/// Errors: invalid options (UsageError naming the field), unknown floor (BadInput).
core::Result<ChangeReport> DetectChanges(const graph::RegionGraph& graph,
                                         const std::string& floor_id,
                                         const std::vector<graph::WallSegment>& walls,
                                         const Cloud& cloud_sketch,
                                         const core::Vec2& scan_origin_m,
                                         const ChangeOptions& options);

/// The JSON document (`"format": "sketchnav.changes"`, `"version": 1`) naming the graph, cloud
/// and floor, the options, and the report (rounded to 1e-6 m). Deterministic.
core::Json ChangesToJson(const ChangeReport& report, const SourceFile& graph_file,
                         const SourceFile& cloud_file, const std::string& floor_id,
                         const ChangeOptions& options);

}  // namespace sketchnav::align
