#pragma once
/// @file
/// Feeding the dynamic layer (docs/method.md sec. 2) from point clouds and neighbour positions, the
/// nav2 way: each update first computes the bounds its data affects, then recomputes costs only
/// inside them. Points are world-frame (metres, z up); only those in a height band around the
/// flight height count. Stale obstacles clear by ray casting from the sensor origin through the
/// free space up to each hit (Amanatides-Woo grid traversal), and optionally by decay. Neighbour
/// UAVs (when the radio works) are written as occupied discs that are replaced every update.
/// Deterministic: no clock, ordered containers only.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/map/grid2d.hpp"
#include "sketchnav/map/inflation.hpp"

namespace sketchnav::map {

/// Parameters of DynamicMapUpdater.
struct DynamicUpdateOptions {
  /// World z of the flight plane, metres; finite. Default 1.5 m.
  double flight_height_m = 1.5;
  /// A point counts when flight_height_m - band_below_m <= z <= flight_height_m + band_above_m;
  /// metres, each >= 0. Defaults 0.3 m: obstacles a UAV at flight height could touch.
  double band_below_m = 0.3;
  double band_above_m = 0.3;
  /// Points farther than this from the sensor origin (in the plane) are ignored, metres; > 0.
  /// Default 8 m.
  double max_range_m = 8.0;
  /// Clear the cells that rays from the sensor origin pass through before their hit. Default on.
  bool clear_by_raycast = true;
  /// An obstacle not re-observed for longer than this is cleared, seconds; 0 disables decay,
  /// else > 0. Default 0.
  double decay_s = 0.0;
  /// Radius of the occupied disc written at each neighbour UAV, metres; >= 0. Default 0.3 m.
  double neighbour_radius_m = 0.3;

  /// Ok, or the first violated rule: "<field> = <value>: <rule>".
  core::Status Validate() const;
};

/// One update's input. Points and positions are in the world frame of the grid.
struct DynamicObservation {
  /// Time of the observation, seconds; not earlier than the previous update's.
  double t_s = 0.0;
  /// Sensor origin, metres (world frame; only x, y are used for ray casting).
  Eigen::Vector3d sensor_origin_m = Eigen::Vector3d::Zero();
  /// Point cloud, metres (world frame).
  std::vector<Eigen::Vector3d> points_m;
  /// When not null, the point cloud is read from here and `points_m` is ignored: a caller's cloud
  /// without a copy. Not owned; read only during the Update call.
  const std::vector<Eigen::Vector3d>* points_view = nullptr;
  /// Neighbour UAV positions received over the radio (x, y), metres; empty when the radio is
  /// down (the neighbours are then seen, if at all, in the point cloud).
  std::vector<core::Vec2> neighbours_m;
};

/// What an update did.
struct DynamicUpdateStats {
  /// The update's bounds (clipped): the bounding box of the sensor origin and every used point
  /// (the cells the rays observed, as nav2's obstacle layer), of the decayed cells and of the old
  /// and new neighbour discs. Every cell whose occupancy changed lies inside. Empty when the
  /// update observed nothing and changed nothing.
  CellWindow bounds;
  /// `bounds` grown by the inflation margin, clipped: the cells that took a time step of the
  /// dynamic layer (C_trend, C_dyn).
  CellWindow cost_window;
  /// The bounding box of the cells whose occupancy changed (its value after the update differs
  /// from the value before: a cell cleared by a ray and marked again by a hit of the same update
  /// did not change); empty when nothing changed. C_base was
  /// recomputed only within the inflation margin of it (inside cost_window): elsewhere it cannot
  /// have changed.
  CellWindow changed;
  int points_used = 0;    ///< Points in the band, range and grid that marked a cell.
  int cells_marked = 0;   ///< Free cells that became occupied.
  int cells_cleared = 0;  ///< Occupied cells freed by ray casting.
  int cells_decayed = 0;  ///< Occupied cells freed by decay.
};

/// Cells traversed by the segment a -> b (world, metres) in order, from a's cell to b's cell
/// inclusive (Amanatides and Woo 1987), clipped to the grid: out-of-grid cells are skipped.
/// O(|b - a|_1 / resolution) steps; both points must be finite.
void TraverseCells(const GridGeometry& geometry, const core::Vec2& a, const core::Vec2& b,
                   std::vector<Cell>* cells);

namespace internal {
/// Implementation detail of DynamicMapUpdater: the walk state of one ray in grid cells.
struct RayLane {
  double t_x, t_y, dt_x, dt_y;
  std::int64_t idx, step_x, step_y;
  int rem_x, rem_y, left;
};
}  // namespace internal

/// Sensed occupancy + neighbour discs + the DynamicLayer over one grid.
class DynamicMapUpdater {
 public:
  /// Validates geometry and both option sets.
  static core::Result<DynamicMapUpdater> Create(const GridGeometry& geometry,
                                                const DynamicLayerOptions& layer_options,
                                                const DynamicUpdateOptions& options);

  /// One update: (1) bounds: decayed cells, the previous and new neighbour discs, and the cells
  /// of every ray (origin to hit) of the band points; (2) occupancy: clear decayed cells, clear
  /// the ray cells before their hits (one ray per hit cell, to its first point in input order),
  /// then mark the hits and rewrite the neighbour discs; (3) costs: one DynamicLayer::Update over
  /// `bounds` grown by ceil(r_inf / resolution) + 1 cells. Cells outside that window are not
  /// touched. C_base is recomputed only near `changed` (DynamicLayer::Update with a change
  /// window), which gives the same layer as recomputing it over the whole cost window. Buffers are
  /// reused across updates: no grid-sized allocation per update. BadInput when t_s is not finite
  /// or goes back in time, or the origin is not finite.
  core::Result<DynamicUpdateStats> Update(const DynamicObservation& observation);

  /// Sensed obstacles (1) and neighbour discs (2); 0 free.
  const OccupancyGrid& occupancy() const { return occupancy_; }
  const DynamicLayer& layer() const { return layer_; }
  const DynamicUpdateOptions& options() const { return options_; }

 private:
  DynamicMapUpdater(const GridGeometry& geometry, DynamicLayer layer,
                    const DynamicUpdateOptions& options);

  DynamicUpdateOptions options_;
  OccupancyGrid sensed_;     // 1 where a point was last seen
  OccupancyGrid occupancy_;  // sensed | neighbour discs (value 2)
  std::vector<double> last_seen_s_;  // per cell; only kept (and read) when decay is on
  // Cells marked since the last decay pass (a superset of the sensed cells; only kept when decay
  // is on), and a per-cell flag saying a cell is in that list.
  std::vector<std::uint32_t> sensed_list_;
  std::vector<std::uint8_t> listed_;
  // Per-cell stamp of the update in which a point hit the cell (one ray per hit cell, the hits
  // marked once per cell); one byte, so the random accesses stay in cache (cleared on wrap).
  std::vector<std::uint8_t> ray_stamp_;
  std::uint8_t stamp_ = 0;
  std::vector<std::size_t> neighbour_cells_;
  // Scratch reused across updates.
  std::vector<core::Vec2> used_;
  std::vector<Cell> used_cells_;
  std::vector<std::size_t> discs_;
  std::vector<std::size_t> decayed_;
  std::vector<std::size_t> ray_ends_;
  std::vector<std::size_t> rays_;  // first point of each in-grid hit cell, input order
  std::vector<internal::RayLane> lanes_;      // the in-grid rays' walk states
  std::vector<std::size_t> touched_;          // cells whose occupancy may change in an update
  std::vector<std::uint8_t> touched_before_;  // their occupancy before it
  DynamicLayer layer_;
  double last_t_s_ = -1e300;
};

}  // namespace sketchnav::map
