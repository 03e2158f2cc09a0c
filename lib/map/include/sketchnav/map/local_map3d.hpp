#pragma once
/// @file
/// The local 3D occupancy map of docs/method.md sec. 6: a fixed-size rolling window of
/// voxels around the UAV, filled from world-frame point clouds, with an exact Euclidean distance
/// field (three separable 1D passes, Felzenszwalb-Huttenlocher) and trilinear distance + gradient
/// queries for trajectory costs (J_obs, J_soft) and the pre-publication clearance check.
///
/// Voxels are anchored to the world: world voxel index i = floor(p / resolution) per axis covers
/// [i * res, (i + 1) * res) metres, so moving the window never shifts an obstacle. Inflation by
/// the UAV radius is read off the distance field: a point is in the inflated map when its distance
/// to the nearest occupied voxel centre is <= uav_radius_m. Deterministic.
///
/// The field is evaluated lazily, one z-slice at a time: UpdateDistanceField runs the pass along z
/// for the whole window, and the passes along x and y of a slice run when a query first reads that
/// slice (a trajectory at a near-constant height reads two or three of them). The squared
/// distances are integers, so the order of the passes does not change a bit of the result.
/// @note The queries (Distance, VoxelDistance, IsInflatedOccupied, CheckClearance) are const but
/// fill that cache: do not call them concurrently on one map.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"

namespace sketchnav::map {

/// Parameters of LocalMap3D.
struct LocalMap3DOptions {
  /// Voxel edge length, metres; > 0. Default 0.1 m.
  double resolution_m = 0.1;
  /// Window size in voxels along x and y (each in [2, 1024]); default 80 (8 m at 0.1 m).
  int size_xy = 80;
  /// Window size in voxels along z, in [2, 1024]; default 40 (4 m).
  int size_z = 40;
  /// UAV radius used for inflation and clearance, metres; >= 0. Default 0.25 m.
  double uav_radius_m = 0.25;
  /// Distances are capped here, and queries outside the window (or with no obstacle in it)
  /// return it, metres; > 0. Default 3 m.
  double max_distance_m = 3.0;

  /// Ok, or the first violated rule: "<field> = <value>: <rule>".
  core::Status Validate() const;
};

/// Result of a clearance check of a polyline.
struct ClearanceResult {
  /// Smallest interpolated distance to an occupied voxel centre over the samples, metres
  /// (capped at max_distance_m).
  double min_distance_m = 0.0;
  /// min_distance_m - uav_radius_m: the margin left outside the inflated map, metres.
  double clearance_m = 0.0;
  /// Where the minimum was found (world, metres) and the index of its segment.
  Eigen::Vector3d at_m = Eigen::Vector3d::Zero();
  int segment = 0;
  /// Number of points sampled.
  int samples = 0;
};

/// A rolling voxel window with an Euclidean distance field. Not thread-safe, not even for const
/// calls: the distance queries (Distance, VoxelDistance, IsInflatedOccupied, CheckClearance) fill
/// z-slices of the field on first use, in mutable members. Use one map per thread, or call the
/// queries from one thread at a time.
class LocalMap3D {
 public:
  /// Validates the options; the window starts with its origin voxel at world index (0, 0, 0),
  /// empty, with an up-to-date (empty) distance field.
  static core::Result<LocalMap3D> Create(const LocalMap3DOptions& options);

  /// Moves the window so that `center_m` (world) falls in its centre voxel: the new origin index
  /// is floor(center / res) - size / 2 per axis. Voxels in both windows keep their state; voxels
  /// new to the window are free. Invalidates the distance field (call UpdateDistanceField).
  void Recenter(const Eigen::Vector3d& center_m);
  /// Frees every voxel (invalidates the distance field).
  void Clear();
  /// Marks the voxels of the world points inside the window; returns how many points did.
  /// Invalidates the distance field.
  int InsertPoints(const std::vector<Eigen::Vector3d>& points_m);
  /// Makes the exact distance field valid: for every voxel centre the distance to the nearest
  /// occupied voxel centre of the window (0 on occupied voxels), capped at max_distance_m. The
  /// work of a z-slice is done when a query first reads it (see the file comment).
  void UpdateDistanceField();
  bool distance_field_valid() const { return field_valid_; }

  /// World voxel index of a world point: floor(p / resolution_m) per axis.
  Eigen::Vector3i WorldToVoxel(const Eigen::Vector3d& p_m) const;
  /// World position of the centre of world voxel `v`, metres.
  Eigen::Vector3d VoxelCenter(const Eigen::Vector3i& v) const;
  /// World voxel index of the window's first voxel.
  const Eigen::Vector3i& origin_index() const { return origin_; }
  /// True when world voxel `v` lies in the window.
  bool InWindow(const Eigen::Vector3i& v) const;
  /// Occupancy of the voxel containing `p_m` (false outside the window).
  bool IsOccupied(const Eigen::Vector3d& p_m) const;
  /// True when the interpolated distance at `p_m` is <= uav_radius_m (inflated occupancy).
  /// Precondition: distance field valid (checked).
  bool IsInflatedOccupied(const Eigen::Vector3d& p_m) const;

  /// Trilinear interpolation of the distance field at `p_m` (world), metres, between the 8
  /// surrounding voxel centres (clamped to the window's outermost centres); `gradient` (if not
  /// null) gets its analytic gradient, 1 (unitless). Outside the window: max_distance_m and a zero
  /// gradient. Precondition: distance field valid (checked).
  double Distance(const Eigen::Vector3d& p_m, Eigen::Vector3d* gradient = nullptr) const;
  /// The distance field value stored at world voxel `v` (max_distance_m outside the window).
  double VoxelDistance(const Eigen::Vector3i& v) const;

  /// Clearance of a polyline (a path or a sampled trajectory, world metres): every segment is
  /// sampled at spacing <= step_m (endpoints included) and Distance taken at each sample.
  /// BadInput if the polyline is empty or step_m is not > 0. Precondition: field valid (checked).
  core::Result<ClearanceResult> CheckClearance(const std::vector<Eigen::Vector3d>& polyline,
                                               double step_m) const;

  const LocalMap3DOptions& options() const { return options_; }
  /// Number of occupied voxels in the window.
  int OccupiedCount() const;

 private:
  explicit LocalMap3D(const LocalMap3DOptions& options);
  std::size_t LocalIndex(int x, int y, int z) const {
    return (static_cast<std::size_t>(z) * static_cast<std::size_t>(ny_) +
            static_cast<std::size_t>(y)) *
               static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(x);
  }

  // Makes z-slice k of distance_m_ current (the passes along x and y); a no-op when it is.
  void EnsureSlice(int k) const {
    if (slice_ready_[static_cast<std::size_t>(k)] == 0) ComputeSlice(k);
  }
  void ComputeSlice(int k) const;

  LocalMap3DOptions options_;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  Eigen::Vector3i origin_ = Eigen::Vector3i::Zero();
  std::vector<std::uint8_t> occupied_;
  // The field, valid in the slices whose slice_ready_ is 1 (filled lazily by the const queries).
  mutable std::vector<float> distance_m_;
  mutable std::vector<std::uint8_t> slice_ready_;
  bool field_valid_ = true;
  // True when no voxel is occupied (Recenter and UpdateDistanceField then skip their work).
  bool empty_ = true;
  // Squared distance along z to the nearest occupied voxel of the column, in voxels, or kFarZ
  // (none, or above the cut-off): the pass along z, per voxel. zslice_any_[k]: slice k holds a
  // value below kFarZ.
  std::vector<std::int32_t> zsq_;
  std::vector<std::uint8_t> zslice_any_;
  // Scratch buffers of Recenter, UpdateDistanceField and ComputeSlice, kept between calls (no
  // allocation in a steady replanning loop).
  std::vector<std::uint8_t> moved_;
  std::vector<std::int32_t> run_;
  mutable std::vector<double> plane_, f_, d_, z_;
  mutable std::vector<int> v_;
};

}  // namespace sketchnav::map
