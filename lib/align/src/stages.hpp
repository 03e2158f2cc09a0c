#pragma once
/// @file
/// The stages of Align, one by one, for lib/align's sources, its tests and the benchmarks that
/// compare them side by side (plain PCL ICP from identity, ICP from the global search, ICP +
/// Ceres). Private: not installed, not part of the API (that is align.hpp). Align() is
/// PreprocessCloud -> BuildWallModel -> GlobalSearch (or options.init) -> RunIcp -> RefineCeres ->
/// scoring. Every stage is deterministic (single thread, ties broken by index); no PCL or Ceres
/// type appears here.
///
/// Frames: `T_sketch_cloud` maps cloud points into the sketch (graph) frame of one floor. 2D
/// stages work on points projected to the floor plane (x, y of the cloud frame).

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sketchnav/align/align.hpp"
#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"
#include "sketchnav/graph/walls.hpp"
#include "sketchnav/io/cloud.hpp"

namespace sketchnav::align {

using core::Vec2;

/// The cloud after the height band and the voxel grid, projected to the floor plane.
struct PreprocessedCloud {
  /// Voxel centroids (x, y), cloud frame, metres; sorted by voxel index (deterministic).
  std::vector<Vec2> points;
  /// Unit normals of `points` from a PCA of their neighbours within 3 voxels (sign: towards the
  /// cloud origin); (0, 0) where too few neighbours.
  std::vector<Vec2> normals;
  std::size_t points_input = 0;    ///< Finite points given.
  std::size_t points_in_band = 0;  ///< After the height band.
  /// Band points kept because their xy column is a wall's (AlignOptions::wall_column_margin_m);
  /// 0 when the selection did not run or was dropped (too few points: the whole band is used).
  std::size_t points_on_wall_columns = 0;
  /// Heights (cloud z, metres) of the floor and ceiling planes when the cloud shows them (a
  /// 5 cm slab holding >= 5 % of the cloud's points, fewer than half of them in 0.1 m xy columns
  /// with other points 0.1 to 0.5 m above or below the slab (walls), the lowest / highest
  /// such); valid only when has_floor / has_ceiling.
  double floor_z_m = 0.0;
  double ceiling_z_m = 0.0;
  bool has_floor = false;
  bool has_ceiling = false;
  /// Cloud points on the floor / ceiling slab (z values), for the z residuals of xyz-yaw.
  std::vector<double> floor_z_samples;
  std::vector<double> ceiling_z_samples;
  /// xyz-yaw with a height band: the cloud z taken as the floor for the band (the floor plane,
  /// else the ceiling plane minus the ceiling height, else -flight_height: the cloud's origin is
  /// the sensor at the flight height); the refinement's z starts there. Unset otherwise.
  std::optional<double> band_floor_z_m;
};

/// Height band, voxel grid (options.voxel_m) and 2D normals. In xyz-yaw mode the band is taken
/// relative to the detected floor plane (the cloud's z offset is unknown) when there is one.
/// 3D clouds with a band keep only band points on wall columns: 0.1 m xy columns whose highest
/// point (floor / ceiling slabs left out) comes within options.wall_column_margin_m of the
/// highest column top at the same or a smaller xy range from the cloud's origin (walls reach as
/// high as the sensor sees there; furniture and people stop lower). When fewer than 10 % of the
/// band (or fewer than 50 points) lie on wall columns, the whole band is kept.
/// Errors (BadInput): no finite points ("empty cloud"), no points in the height band (names the
/// band).
core::Result<PreprocessedCloud> PreprocessCloud(const Cloud& cloud, const graph::Floor& floor,
                                                const AlignOptions& options);

/// Opaque PCL search structure over the model points (defined in src/icp_pcl.cpp).
struct IcpTarget;

/// The nearest-wall field of a WallModel, stored sparsely: the grid of width x height cells is
/// cut into tiles of kTile x kTile cells, and only tiles with a cell centre nearer than the
/// field's range to some wall hold cells (4 bytes each); every cell of another tile is "no wall
/// within range" (-1), which is what a dense grid would hold there. So a building whose bounding
/// box is mostly far from walls (courtyards, halls, an L's empty corner) costs only its walls'
/// bands, and every lookup answers as the dense grid would.
struct NearestField {
  static constexpr int kTileBits = 6;
  static constexpr int kTile = 1 << kTileBits;  ///< 64 cells: 3.2 m at 5 cm.
  int width = 0;                                ///< Cells along x.
  int height = 0;                               ///< Cells along y.
  int tiles_x = 0;                              ///< ceil(width / kTile).
  int tiles_y = 0;                              ///< ceil(height / kTile).
  /// Per tile (row-major, ty * tiles_x + tx) the index of its first cell in `cells`, or -1 for a
  /// tile without cells. Tiles hold their kTile x kTile cells row-major (partial edge tiles too).
  std::vector<std::int64_t> tile_first;
  /// Segment index per cell of the allocated tiles (see WallModel::nearest).
  std::vector<std::int32_t> cells;

  /// The segment index of cell (i, j); precondition 0 <= i < width, 0 <= j < height.
  int At(int i, int j) const {
    const std::int64_t first = tile_first[static_cast<std::size_t>(j >> kTileBits) * tiles_x +
                                          static_cast<std::size_t>(i >> kTileBits)];
    if (first < 0) return -1;
    return cells[static_cast<std::size_t>(first) +
                 static_cast<std::size_t>(((j & (kTile - 1)) << kTileBits) | (i & (kTile - 1)))];
  }
  /// Cells held (allocated tiles x kTile^2).
  std::size_t CellsHeld() const { return cells.size(); }
  /// Bytes of the two arrays.
  std::size_t Bytes() const { return cells.size() * 4 + tile_first.size() * 8; }
};

/// The sketch's walls of one floor as sampled points, normals and a distance field.
struct WallModel {
  std::vector<graph::WallSegment> segments;
  /// Points every options.model_spacing_m along each segment (both end points included), sketch
  /// frame, metres; `normals[i]` is the unit left normal of `segments[segment_of[i]]`.
  std::vector<Vec2> points;
  std::vector<Vec2> normals;
  std::vector<int> segment_of;
  core::Box2 bounds;  ///< Of the segments.
  /// Nearest-wall field over bounds inflated by field_max_distance_m + resolution_m: cell
  /// (i, j) has centre origin + (i + 0.5, j + 0.5) * resolution_m (sketch frame, metres).
  Vec2 origin = Vec2::Zero();
  /// The field's cell size, metres: options.field_resolution_m when set, else the finest of
  /// kDefaultFieldResolutionM and coarser steps that keeps the field within options.max_field_cells
  /// (see BuildWallModel).
  double resolution_m = 0.05;
  double max_distance_m = 1.0;
  int width = 0;   ///< Cells along x.
  int height = 0;  ///< Cells along y.
  /// Per cell the index into `segments` of the segment nearest to the cell's centre, or -1 when
  /// none is nearer than max_distance_m; ties -> lowest index. Built once and never changed:
  /// copies of the model and RunIcp's correspondence search share it. Null only in a
  /// default-constructed model.
  std::shared_ptr<const NearestField> nearest;
  /// Set when resolution_m was chosen coarser than kDefaultFieldResolutionM to fit the field
  /// within options.max_field_cells: says so, with the sizes (for AlignmentResult::notes).
  std::string resolution_note;
  /// Floor elevation and ceiling height of the sketch's floor (for xyz-yaw), metres.
  double elevation_m = 0.0;
  double ceiling_m = 3.0;
  /// PCL k-d tree over `points` for RunIcp, built once.
  std::shared_ptr<const IcpTarget> icp_target;

  /// Distance (metres) from the centre of `p`'s cell (sketch frame) to the cell's nearest wall,
  /// rounded to float; float(max_distance_m) in cells without one, max_distance_m outside the
  /// field.
  double Distance(const Vec2& p) const;
  /// Index into `segments` of the nearest wall of `p`'s cell, or -1 (beyond max_distance_m or
  /// outside the field). Inline: the refinement and the scoring ask once per point.
  int Nearest(const Vec2& p) const {
    const double fx = (p.x() - origin.x()) / resolution_m;
    const double fy = (p.y() - origin.y()) / resolution_m;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < width && fy < height)) return -1;
    return nearest->At(static_cast<int>(fx), static_cast<int>(fy));
  }
};

/// Tiles of the field's bounding box at most (8 bytes each, 8 MiB): at 5 cm a box of 3.3 km x
/// 3.3 km.
inline constexpr std::size_t kMaxFieldTiles = std::size_t{1} << 20;
/// The coarsest cell size BuildWallModel chooses by itself, metres: the field associates points
/// with walls cell by cell, and beyond 0.2 m a cell spans two inlier distances.
inline constexpr double kMaxAutoFieldResolutionM = 0.2;

/// Builds the model of floor `floor_id`. The field's resolution is options.field_resolution_m
/// when set; unset, it is kDefaultFieldResolutionM, or for a floor whose field would hold more
/// than options.max_field_cells cells (or span more than kMaxFieldTiles tiles) there, the finest
/// resolution in 1 mm steps up to kMaxAutoFieldResolutionM that fits, said in
/// WallModel::resolution_note. Errors (BadInput): unknown floor, a floor without walls, a field
/// over options.max_field_cells cells or kMaxFieldTiles tiles at the resolution set (or at
/// kMaxAutoFieldResolutionM; names the size and field_resolution_m), more than 16 million wall
/// samples (names model_spacing_m).
core::Result<WallModel> BuildWallModel(const graph::RegionGraph& graph, const std::string& floor_id,
                                       const AlignOptions& options);

/// A planar pose hypothesis with its score.
struct PoseHypothesis {
  core::Pose2 T_sketch_cloud;
  /// Search: mean Gaussian likelihood of the points, in [0, 1]. After refinement: fitness.
  double score = 0.0;
};

/// Global initialisation: rotations from the correlation of the wall-direction histograms (mod
/// 180 deg) of cloud normals and model segments, each with its 180 deg twin; then, per rotation,
/// a branch-and-bound correlative search over translation against the Gaussian likelihood field
/// (Olson 2009; Hess et al. 2016), the scan's centroid anywhere inside the model's bounds.
/// Returns up to options.max_hypotheses, best first, mutually apart by more than
/// ambiguity_min_distance_m or ambiguity_min_angle_rad. Deterministic (ties by index).
std::vector<PoseHypothesis> GlobalSearch(const WallModel& model, const PreprocessedCloud& cloud,
                                         const AlignOptions& options);

/// The translation grid of GlobalSearch (its precomputation grids: kSearchLevels levels over the
/// model's bounds inflated by 2 steps, plus a pad of 2^(kSearchLevels - 1) cells on one side).
struct SearchGrid {
  /// Translation step, metres: max(options.search_resolution_m, model.resolution_m) (the search
  /// scores field cells: a finer step sees nothing more), or for a floor whose grids would hold
  /// more than options.max_search_cells cells per level at that step, the finest step in 1 mm steps
  /// that fits.
  double resolution_m = 0.1;
  int width = 0;                    ///< Cells along x, without the pad.
  int height = 0;                   ///< Cells along y, without the pad.
  std::size_t cells_per_level = 0;  ///< With the pad.
  int levels = 0;
  /// Set when resolution_m is coarser than options.search_resolution_m: says why.
  std::string note;
  std::size_t Bytes() const { return cells_per_level * static_cast<std::size_t>(levels) * 4; }
};

/// The grid GlobalSearch uses for `model` (computed, not allocated). Deterministic.
SearchGrid PlanSearchGrid(const WallModel& model, const AlignOptions& options);

/// What RunIcp did.
struct IcpResult {
  core::Pose2 T_sketch_cloud;
  int iterations = 0;
  bool converged = false;
  /// PCL's fitness score: mean squared distance of the final correspondences, m^2.
  double mean_squared_distance_m2 = 0.0;
  /// True when ICP stopped because fewer than 3 pairs lay within icp_max_correspondence_m (or
  /// fewer than 3 points were given); T_sketch_cloud is then `initial`, converged false. PCL's
  /// console is silenced: this flag is the only report of the condition.
  bool too_few_correspondences = false;
};

/// Plain PCL ICP (point-to-point, TransformationEstimation2D, correspondences farther than
/// options.icp_max_correspondence_m and beyond 3 median distances rejected) of `points_cloud`
/// (cloud frame) onto the model points from `initial`. Uses at most options.icp_max_points
/// evenly spaced points. From Pose2::Identity() it is the baseline "ICP from identity".
IcpResult RunIcp(const WallModel& model, const std::vector<Vec2>& points_cloud,
                 const core::Pose2& initial, const AlignOptions& options);

/// Parameters of one refinement (the layout of the estimate follows options.mode).
struct RefineResult {
  AlignmentEstimate estimate;  ///< Pose, scale, z, covariance; fitness / rmse filled by Score.
  int iterations = 0;          ///< Ceres iterations over all rounds.
  bool converged = false;
  /// Information matrix (1 / m^2, unscaled by the residual variance) of the scan centroid's
  /// position x, y in the sketch frame, other parameters marginalised; for degeneracy.
  Eigen::Matrix2d translation_information = Eigen::Matrix2d::Zero();
  int residuals = 0;  ///< Point-to-line residuals in the last round.
};

/// Ceres refinement from `initial` (x, y, yaw; scale 1; z from the floor / ceiling planes in
/// xyz-yaw, else 0): point-to-line residuals n . (s R p + t - a) against the nearest model
/// segment (re-associated options.refine_rounds times), robust loss options.refine_loss folded
/// into the residuals (EvaluateRefineResidual; one Ceres residual block per round), one
/// thread. Covariance = sigma^2 (J^T W J)^-1 with W the robust (IRLS) weights and sigma^2 the
/// weighted residual variance.
/// `initial_scale` (sim2 only; > 0) starts the scale there, applied about the scan's centroid so
/// that the centroid stays where `initial` puts it.
RefineResult RefineCeres(const WallModel& model, const PreprocessedCloud& cloud,
                         const core::Pose2& initial, const AlignOptions& options,
                         double initial_scale = 1.0);

/// One residual of RefineCeres with its derivatives (for finite-difference tests): the signed
/// distance r = n . (s R(yaw) p + (x, y)) - n . a of `p` (cloud frame, less the scan's centroid)
/// to the wall line through `a` with unit normal `n` (sketch frame), metres, with the robust loss
/// folded in: value = sign(r) sqrt(rho(r^2)), rho as Ceres' HuberLoss / CauchyLoss of scale
/// options.refine_loss_scale_m, so that RefineCeres' sum of squares is the robust cost.
struct RefineResidual {
  double value = 0.0;  ///< Metres.
  /// d value / d (x, y, yaw, s): (1, 1, m / rad, m).
  Eigen::Vector4d jacobian = Eigen::Vector4d::Zero();
};

/// Evaluates one RefineResidual at x_y_yaw_s = (x m, y m, yaw rad, scale).
RefineResidual EvaluateRefineResidual(const Vec2& p, const Vec2& n, const Vec2& a,
                                      const Eigen::Vector4d& x_y_yaw_s,
                                      const AlignOptions& options);

/// How well a pose explains the points.
struct FitScore {
  double fitness = 0.0;        ///< Share of points within inlier_dist_m of a wall, in [0, 1].
  double inlier_rmse_m = 0.0;  ///< RMS wall distance of those inliers, metres.
  /// Mean of max(0, 1 - (d / inlier_dist_m)^2) over all points, in [0, 1]: like fitness, but it
  /// also rewards accuracy within the inlier distance; Align ranks refined hypotheses by it.
  double score = 0.0;
};

/// Scores `points_cloud` (cloud frame, 2D) mapped by `estimate` (its x, y, yaw and scale).
FitScore ScoreEstimate(const WallModel& model, const std::vector<Vec2>& points_cloud,
                       const AlignmentEstimate& estimate, const AlignOptions& options);

/// An evenly spaced subset of at most `max_points` of `points` (indices floor(i n / max_points)),
/// in order; all of them when there are no more than max_points. Deterministic.
std::vector<Vec2> Subsample(const std::vector<Vec2>& points, int max_points);

}  // namespace sketchnav::align
