#pragma once
/// @file
/// The static map of one floor for a one-shot plan (`sketchnav plan`): the structural layer of
/// the region graph (docs/method.md sec. 1) with optional extra obstacles burnt in, the inflation
/// of every lethal cell as the dynamic layer's C_base (sec. 2; no trend: one time step), the
/// planning cost C_plan (sec. 4), and the distance field for the optimiser and the safety check
/// (the 2D distance to the nearest wall or obstacle, extruded between floor and ceiling), and the
/// exact clearance to the graph's drawn walls that plans report beside it. Also the strict reader of the obstacles file
/// (formats/obstacles.md). Deterministic.

#include <memory>
#include <string>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"
#include "sketchnav/graph/walls.hpp"
#include "sketchnav/map/grid2d.hpp"
#include "sketchnav/map/inflation.hpp"
#include "sketchnav/map/plan_cost.hpp"
#include "sketchnav/map/structural_layer.hpp"
#include "sketchnav/plan/optimizer.hpp"

namespace sketchnav::plan {

/// An obstacle missing from the plan: an axis-aligned box or a disc on one floor, world frame.
struct StaticObstacle {
  enum class Shape { kBox, kCircle };
  Shape shape = Shape::kBox;
  /// Floor id.
  std::string floor;
  /// Box: corners, metres (min < max on both axes).
  core::Vec2 min_m = core::Vec2::Zero();
  core::Vec2 max_m = core::Vec2::Zero();
  /// Circle: centre, metres, and radius, metres (> 0).
  core::Vec2 center_m = core::Vec2::Zero();
  double radius_m = 0.0;
};

/// Reads an obstacles file (formats/obstacles.md): `obstacles:` a list of
/// `{box: {min: [x, y], max: [x, y]}, floor: F}` or `{circle: {center: [x, y], radius: r},
/// floor: F}`; `floor` may be left out when `graph` has one floor. Strict: unknown keys, a missing
/// or unknown floor, min >= max, radius <= 0 are BadInput naming the file and the key's path
/// (`o.yaml: obstacles[1].circle.radius: -0.5 must be > 0`).
core::Result<std::vector<StaticObstacle>> ReadObstaclesFile(const std::string& path,
                                                            const graph::RegionGraph& graph);

/// Parameters of BuildFloorMap.
struct StaticMapOptions {
  /// Rasterisation of the region graph. Defaults: StructuralLayerOptions' (5 cm cells).
  map::StructuralLayerOptions structural;
  /// Inflation of the lethal cells (beta, alpha, r_ins, r_inf; the trend fields are unused).
  /// Defaults: DynamicLayerOptions' (cells within about 0.2 m of a wall become lethal).
  map::DynamicLayerOptions inflation;
  /// C_plan weights. Defaults: PlanCostOptions'.
  map::PlanCostOptions plan_cost;

  /// Ok, or the first violated rule prefixed by the part ("inflation.r_ins_m = -1: ..."), or
  /// "c_lethal: structural, inflation and plan_cost must agree (...)".
  core::Status Validate() const;
};

/// The static map of one floor in the world frame: the graph (sketch) frame placed by
/// T_world_sketch (identity unless given, e.g. from an alignment file).
struct FloorMap {
  std::string floor;
  /// Maps graph-frame points into the world frame: a rotation about z (yaw) and a translation
  /// (x, y, z); z adds to the floor's elevation.
  core::Pose3 T_world_sketch = core::Pose3::Identity();
  /// Floor level, ceiling and flight height as absolute world z, metres (the graph's elevation,
  /// ceiling and flight height plus T_world_sketch's z).
  double floor_z_m = 0.0;
  double ceiling_z_m = 3.0;
  double flight_z_m = 1.5;
  /// The structural layer (region index per cell included).
  map::StructuralLayer structural;
  /// C_struct with the obstacles lethal.
  map::CostGrid occupied;
  /// C_base of the lethal cells of `occupied` (lethal + inflation): the static C_dyn.
  map::CostGrid c_dyn;
  /// Cbar = min(C_lethal, w_s C_struct + w_d C_dyn + c_n).
  map::CostGrid c_plan;
  /// LethalDistance(occupied): metres to the nearest wall or obstacle.
  std::shared_ptr<const map::Grid2D<float>> distance_m;
  /// MakeExtrudedDistanceField(distance_m, floor_z_m, ceiling_z_m).
  DistanceField field;
  /// The floor's wall lines of the graph (a raster plan's obstacle outlines, within a pixel of
  /// its occupied pixels; a DXF's wall lines), world frame; empty when the graph has none.
  std::shared_ptr<const graph::WallSegmentIndex> walls;
  /// BuildFloorMap's obstacles on this floor.
  std::vector<StaticObstacle> floor_obstacles;
  /// The clearance to the drawing: min(distance to `walls` and `floor_obstacles`, z - floor_z_m,
  /// ceiling_z_m - z), exact (off the grid, so true to the drawing at any resolution), +infinity
  /// in the plane with neither; 0 inside an obstacle. The gradient is zero: the optimiser uses
  /// `field`, whose lethal cells include the walls' cells and everything outside the regions.
  DistanceField wall_clearance;
  /// Indices into BuildFloorMap's `obstacles` of those on this floor that cover no cell centre of
  /// the map (they lie outside it, or between cell centres): they change nothing, which is most
  /// often a mistake in the obstacles file (a wrong frame or floor), so callers report them.
  std::vector<std::size_t> obstacles_without_cells;
};

/// Builds the map of `floor` in the graph frame (T_world_sketch = identity). Obstacles of other
/// floors are ignored; a disc fills the cells whose centres lie within its radius, a box those
/// whose centres lie inside it. BadInput for invalid options, an unknown floor or a floor without
/// regions (map::BuildStructuralLayer's errors).
core::Result<FloorMap> BuildFloorMap(const graph::RegionGraph& graph, const std::string& floor,
                                     const std::vector<StaticObstacle>& obstacles,
                                     const StaticMapOptions& options = {});
/// As above, with the graph placed in the world frame by `T_world_sketch` (map::
/// BuildStructuralLayer rasterises the transformed polygons on a world-axis-aligned grid; the
/// obstacles are in the world frame). BadInput also when T_world_sketch is not finite or
/// rotates about another axis than z (roll or pitch above 1e-9 rad): floors stay level.
core::Result<FloorMap> BuildFloorMap(const graph::RegionGraph& graph, const std::string& floor,
                                     const std::vector<StaticObstacle>& obstacles,
                                     const core::Pose3& T_world_sketch,
                                     const StaticMapOptions& options);

/// The exact 2D clearance of FloorMap::clearance at `p` (world, metres): the distance to the
/// nearest of `walls` and `obstacles` (0 inside a box or disc); +infinity with neither.
double ExactPlanarClearance(const graph::WallSegmentIndex& walls,
                            const std::vector<StaticObstacle>& obstacles, const core::Vec2& p);

/// The planar part of a level transform: x, y and yaw of T (its z is the height offset).
/// BadInput when T is not finite or not a rotation about z (tilt above 1e-9 rad), naming the
/// tilt.
core::Result<core::Pose2> LevelPose2(const core::Pose3& T);

}  // namespace sketchnav::plan
