#pragma once
/// @file
/// Aligning a sketch (one floor of a region graph) to a recorded point cloud: preprocessing
/// (height band, voxel grid, normals, projection to the floor plane), the wall model sampled from
/// the sketch, global initialisation (dominant wall directions + correlative search), PCL ICP
/// from each hypothesis, and a Ceres refinement with point-to-line residuals and a robust loss.
/// The result maps cloud points into the sketch frame. Deterministic at any thread count.
///
/// Owner of the implementation: src/align.cpp (+ src/icp_pcl.cpp, the one TU with PCL
/// registration headers, and src/refine.cpp with Ceres).

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"
#include "sketchnav/graph/walls.hpp"
#include "sketchnav/io/cloud.hpp"

namespace sketchnav::align {

/// The points the alignment takes, metres: read from a file by io::ReadCloud, or from a sensor.
using io::Cloud;

/// Degrees of freedom of the refinement.
enum class AlignMode {
  kSe2,     ///< x, y, yaw.
  kSim2,    ///< x, y, yaw and a uniform scale (sketches not drawn to scale).
  kXyzYaw,  ///< x, y, z, yaw (3D clouds; roll and pitch assumed level).
};
/// "se2", "sim2", "xyz-yaw".
const char* ToString(AlignMode mode);
std::optional<AlignMode> ParseAlignMode(const std::string& s);

/// Robust loss of the Ceres refinement.
enum class RobustLoss {
  kHuber,   ///< Quadratic within refine_loss_scale_m, linear beyond.
  kCauchy,  ///< log(1 + (r / scale)^2): stronger down-weighting of far outliers.
};

/// The distance field's cell size when AlignOptions::field_resolution_m is unset, metres.
inline constexpr double kDefaultFieldResolutionM = 0.05;

/// Parameters of Align. Defaults suit a 2D or 3D indoor LiDAR scan against a metric floor plan.
struct AlignOptions {
  AlignMode mode = AlignMode::kSe2;
  /// Initial guess of T_sketch_cloud (x, y, yaw); when absent the pose is searched globally.
  std::optional<core::Pose2> init;
  /// Height band of wall points, metres above the floor's elevation: points with
  /// flight_height - band_half <= z - elevation <= flight_height + band_half are kept. When
  /// absent every point is used (2D scans). > 0 when set.
  std::optional<double> band_half_m;
  /// 3D clouds with a band: band points are kept only on wall columns, xy columns whose highest
  /// point comes within this distance of the highest column top at the same or smaller range
  /// from the cloud's origin (see PreprocessCloud), metres; >= 0, 0 turns the selection off.
  /// Default 0.2 m (a VLP-16 ring spacing is 2 deg: 0.07 m at 2 m). Raise it for clouds whose
  /// walls are partly hidden at the top (shelves up to the ceiling).
  double wall_column_margin_m = 0.2;
  /// Voxel grid leaf, metres; > 0. Default 0.05 m.
  double voxel_m = 0.05;
  /// A cloud point within this distance of a sketch wall is an inlier, metres; > 0. Default 0.1 m.
  double inlier_dist_m = 0.10;
  /// Spacing of the points sampled along sketch walls, metres; > 0. Default 0.05 m.
  double model_spacing_m = 0.05;
  /// Hypotheses kept from the global search and refined; >= 1. Default 5.
  int max_hypotheses = 5;
  /// Rivals tested for ambiguity: a distinct refined pose (apart by more than
  /// ambiguity_min_distance_m or ambiguity_min_angle_rad) whose ranking score is at least
  /// (1 - ambiguity_score_margin) x the best's makes the result ambiguous unless the points that
  /// tell the two apart favour the best clearly (AlignmentResult::evidence_z); in [0, 1).
  /// Default 0.5: the paired test decides, the margin only skips rivals too poor to matter. (A
  /// narrow margin trusts a small score gap, and a score gap can come from clutter or shut doors
  /// rather than from the walls: a wrong pose that lays more sketch walls through a cluttered
  /// part of the scan collects more clutter points as inliers.) The score is the ranking's: the
  /// mean over the points of u = max(0, 1 - (d / inlier_dist_m)^2), d the distance to the
  /// nearest wall (a point in a doorway counts half: its door may be shut), less, after
  /// a global search, the share of points whose line of sight from the cloud's origin (the
  /// sensor) crosses a sketch wall. With that line-of-sight evidence, a point up to 0.2 m behind
  /// a sketch wall its line of sight crosses takes d at least its depth behind that face (a
  /// return lies on the first surface its ray meets: a wall line behind the face, such as the
  /// far face of a thick wall or a window's glazing, does not explain it; a doorway is open, so
  /// a door recessed in its frame does not count as behind a face). A global search keeps up
  /// to 4 x max_hypotheses when the scan's bounding box is small against the building's.
  double ambiguity_score_margin = 0.5;
  double ambiguity_min_distance_m = 0.5;
  double ambiguity_min_angle_rad = 0.1745;  // 10 degrees
  /// Scale bounds for sim2; a refinement that leaves them has diverged (Infeasible).
  double min_scale = 0.5;
  double max_scale = 2.0;
  /// Seed of the only randomness (sample subsets); same seed, same result.
  std::uint64_t seed = 1;

  // --- Model (the sketch's walls as a distance field). ---
  /// Cell size of the distance / nearest-wall field used for association and scoring, metres;
  /// >= 0.001 when set. Unset (the default): kDefaultFieldResolutionM (0.05 m), or for a floor
  /// whose field would not fit the field's cell budget at 5 cm, the finest resolution that does
  /// (up to 0.2 m; AlignmentResult::notes says so). Set, that resolution or an error naming this
  /// field. Smaller is more exact in association (the residuals are exact point-to-wall
  /// distances at any resolution) and uses memory quadratically.
  std::optional<double> field_resolution_m;
  /// Distances are computed up to this range (beyond: "far from every wall"), metres;
  /// >= inlier_dist_m. Default 1.0 m.
  double field_max_distance_m = 1.0;
  /// Cells the field may hold (4 bytes each; only tiles of 64 x 64 cells with a wall within
  /// field_max_distance_m hold cells); >= 4096 (one tile). Default 2^25 = 33.5 million, 128 MiB:
  /// a 250 m x 250 m floor full of rooms at 5 cm (25 million cells in all). Larger floors get a
  /// coarser field (see field_resolution_m).
  std::size_t max_field_cells = std::size_t{1} << 25;

  // --- Global search (used when init is absent). ---
  /// Translation step of the correlative search (finest level), metres; >= 0.01 and >=
  /// field_resolution_m (or kDefaultFieldResolutionM when that is unset: the search scores field
  /// cells). Default 0.1 m. The search uses a coarser step when the field's is coarser, or when
  /// its grids would exceed their cell budget at this step (AlignmentResult::notes says so).
  double search_resolution_m = 0.10;
  /// Width of the Gaussian likelihood exp(-d^2 / 2 sigma^2) of a point at distance d from a wall,
  /// metres; > 0. Default 0.15 m (tolerates the search's translation and rotation steps).
  double search_sigma_m = 0.15;
  /// Cells per level of the search's precomputation grids (8 levels of 4 bytes per cell, over the
  /// walls' bounding box); >= 65536. Default 2^23 = 8.4 million, 256 MiB in all: a 250 m x 250 m
  /// floor at 0.1 m needs 6.9 million. Larger floors are searched at a coarser step.
  std::size_t max_search_cells = std::size_t{1} << 23;
  /// Points used by the search (an evenly spaced subset of the voxelised scan); >= 10.
  /// Default 1500.
  int search_max_points = 1500;
  /// Bin width of the wall-direction histograms that propose rotations, radians; in
  /// (0, 0.1]. Default 0.5 deg.
  double search_angle_bin_rad = 0.00872664626;
  /// Direction peaks tried (each gives the rotation and the rotation + 180 deg); >= 1. Default 4.
  int search_max_rotation_peaks = 4;

  // --- ICP (PCL, point-to-point, planar). ---
  int icp_max_iterations = 30;  ///< >= 1. Default 30.
  /// Pairs farther apart than this are rejected, metres; > 0. Default 0.5 m.
  double icp_max_correspondence_m = 0.5;
  /// Points used by ICP (evenly spaced subset; ICP is the coarse stage, Ceres the fine one);
  /// >= 10. Default 500 (ICP runs from every hypothesis: its cost is most of Align's).
  int icp_max_points = 500;

  // --- Ceres refinement (point-to-line residuals). ---
  RobustLoss refine_loss = RobustLoss::kHuber;
  /// Scale of the robust loss, metres; > 0. Default 0.05 m.
  double refine_loss_scale_m = 0.05;
  /// Points farther than this from every wall get no residual, metres; > 0. Default 0.3 m.
  double refine_gate_m = 0.30;
  /// Points used by the refinement (evenly spaced subset); >= 10. Default 3000.
  int refine_max_points = 3000;
  /// Re-association rounds at most (nearest wall recomputed at the current pose; stops once a
  /// round moves the scan by less than 0.1 mm); >= 1. Default 5.
  int refine_rounds = 5;
  /// Ceres iterations per round; >= 1. Default 15.
  int refine_max_iterations = 15;
  /// The result is degenerate when the smallest eigenvalue of the translation information is
  /// below this fraction of the largest; in [0, 1). Default 0.02.
  double degeneracy_ratio = 0.02;
  /// Ok, or the first violated rule: "<field> = <value>: <rule>".
  core::Status Validate() const;
};

/// One pose estimate of the cloud in the sketch.
struct AlignmentEstimate {
  /// Maps cloud points into the sketch frame (homogeneous; the upper-left 3x3 block is
  /// scale * R_z(yaw), z translation only in xyz-yaw mode).
  Eigen::Matrix4d T_sketch_cloud = Eigen::Matrix4d::Identity();
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  double yaw_rad = 0.0;
  double scale = 1.0;
  /// Share of used points within inlier_dist_m of a sketch wall, in [0, 1].
  double fitness = 0.0;
  /// RMS point-to-wall distance of the inliers, metres.
  double inlier_rmse_m = 0.0;
  /// Covariance of the refined parameters from Ceres, in the order x, y, yaw (se2), x, y, yaw,
  /// scale (sim2) or x, y, z, yaw (xyz-yaw); metres and radians.
  Eigen::MatrixXd covariance;
};

/// The outcome of Align.
struct AlignmentResult {
  AlignMode mode = AlignMode::kSe2;
  std::string floor;
  AlignmentEstimate best;
  /// The other refined hypotheses, best first (the runner-up first).
  std::vector<AlignmentEstimate> alternatives;
  /// True when the runner-up is nearly as good as the best but far from it in pose (a symmetric
  /// building): the caller must not trust `best` alone.
  bool ambiguous = false;
  /// Evidence for `best` over the closest rival (a distinct pose whose score is within
  /// ambiguity_score_margin): on up to 1000 scan points, D = the point's ranking score under
  /// best minus under the rival (u = max(0, 1 - (d / inlier_dist_m)^2), d to the nearest wall,
  /// or at least the point's depth behind a wall face its line of sight crosses; a point in a
  /// doorway counts half; less 1 when seen through a wall), z = sum D /
  /// sqrt(sum D^2). The result is ambiguous when z < 4 (under a symmetry of the building the D
  /// split evenly about 0). Unset when no rival came within the margin.
  std::optional<double> evidence_z;
  /// True when the refinement is weakly constrained along one direction (a long corridor).
  bool degenerate = false;
  /// Unit direction (sketch frame, x y [z]) of the weakest constraint when degenerate.
  Eigen::Vector3d weak_direction = Eigen::Vector3d::Zero();
  bool global_search = false;  ///< False when options.init was used.
  int hypotheses_tried = 0;
  int icp_iterations = 0;      ///< Of the best hypothesis.
  int refine_iterations = 0;   ///< Of the best hypothesis.
  std::size_t points_input = 0;    ///< Finite points given.
  std::size_t points_in_band = 0;  ///< After the height band.
  std::size_t points_used = 0;     ///< After the voxel grid.
  /// The grids Align built, for the memory report.
  struct Grids {
    double field_resolution_m = 0.0;  ///< Nearest-wall field cell, metres.
    int field_width = 0;              ///< Field cells along x (its bounding box).
    int field_height = 0;             ///< Field cells along y.
    std::size_t field_cells = 0;      ///< Cells held: the tiles near walls (NearestField).
    std::size_t field_bytes = 0;
    double search_resolution_m = 0.0;  ///< Global search step, metres; 0 with options.init.
    std::size_t search_cells = 0;      ///< Per level of the search's grids; 0 with options.init.
    int search_levels = 0;
    std::size_t search_bytes = 0;
  };
  Grids grids;
  /// Choices Align made that the options did not fix, one sentence each: a field or search grid
  /// coarser than the default because the floor is large. Empty for most floors.
  std::vector<std::string> notes;
};

/// Fewest cloud points Align works with, after the height band and the voxel grid: a pose fitted
/// to fewer is not determined by the cloud (4 points, all on one wall, "fit" a dozen poses
/// perfectly).
inline constexpr std::size_t kMinAlignPoints = 10;

/// Aligns `cloud` to floor `floor_id` of `graph` (which must be valid).
/// Errors: BadInput for an unknown floor, no points in the band, fewer than kMinAlignPoints after
/// the band and the voxel grid, or a sketch without walls; Infeasible when sim2's scale leaves
/// [min_scale, max_scale] or no hypothesis converges.
core::Result<AlignmentResult> Align(const graph::RegionGraph& graph, const std::string& floor_id,
                                    const Cloud& cloud, const AlignOptions& options);

}  // namespace sketchnav::align
