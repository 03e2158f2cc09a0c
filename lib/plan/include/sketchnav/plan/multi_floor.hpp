#pragma once
/// @file
/// Routes across floors (docs/method.md "Problem": vertical motion
/// happens only at transition regions). The region route from the start's region to the goal region
/// (graph::ShortestRoute, Dijkstra over portals) is cut at its vertical portals (stair, elevator,
/// shaft); each floor's part becomes a 2D guide (PlanGuide on that floor's C_plan, every door of
/// the floor a kept crossing), and consecutive floors are joined by a vertical segment at the
/// transition point of the portal: the footprint's midpoint, or the cell nearest to it that is
/// free on both floors. The result is one ordered list of legs. The goal on the last floor comes
/// from goal selection (plan::SelectGoal): the target region's task point, or its entrance.
/// The world frame is the maps' (FloorMap::T_world_sketch places the graph in it; identity: the
/// graph frame): start, legs and goal are in the world frame. Deterministic.

#include <string>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"
#include "sketchnav/plan/goal.hpp"
#include "sketchnav/plan/minco.hpp"
#include "sketchnav/plan/pipeline.hpp"
#include "sketchnav/plan/static_map.hpp"

namespace sketchnav::plan {

/// What the route aims at in the goal region.
enum class RouteGoal {
  kTask,      ///< The region's task point (or the nearest valid cell; GoalOptions).
  kEntrance,  ///< The entrance portal chosen by SelectGoal (the task point if already inside).
};

/// Parameters of PlanRoute.
struct RouteOptions {
  /// The 2D guide of each floor. Defaults: GuideOptions'.
  GuideOptions guide;
  /// Goal selection in the goal region. Defaults: GoalOptions'.
  GoalOptions goal;
  /// Task point or entrance. Default task point.
  RouteGoal aim = RouteGoal::kTask;
  /// Keep each floor's guide inside the regions of the region route (cells of other regions are
  /// made lethal for the search), so that the guide crosses exactly the route's portals. false
  /// lets A* take any cheaper way on the floor; so does a floor whose route regions do not
  /// connect the leg's ends (e.g. an obstacle in the route's door). Default true.
  bool follow_route = true;
  /// How far from a vertical portal's footprint midpoint a transition point may be moved to find
  /// a cell free on both floors, metres; >= 0 and finite. Default 1.0 m.
  double transition_search_radius_m = 1.0;

  /// Ok, or the first violated rule ("guide." / "goal." prefixes for the nested ones).
  core::Status Validate() const;
};

/// One leg of a route: a 2D guide on a floor, or a vertical segment between floors.
struct RouteLeg {
  enum class Kind { kGuide, kVertical };
  Kind kind = Kind::kGuide;
  /// kGuide: the floor. kVertical: the floor left.
  std::string floor;
  /// kVertical: the floor reached and the portal taken.
  std::string to_floor;
  std::string portal_id;
  /// kGuide: the guide (GuideResult::guide_m at the floor's flight height).
  GuideResult guide;
  /// Start and end of the leg at flight height (absolute z), metres.
  core::Vec3 from_m = core::Vec3::Zero();
  core::Vec3 to_m = core::Vec3::Zero();
};

/// How PlanRoute ended.
enum class RouteTermination {
  kFound,         ///< Every leg was planned.
  kStartBlocked,  ///< The start is outside the map or in a wall / obstacle.
  kNoRoute,       ///< No region route joins the start's region and the goal region.
  kNoGoal,        ///< Goal selection found no valid goal in the goal region.
  kNoTransition,  ///< No cell near a vertical portal is free on both floors.
  kUnreachable,   ///< A floor's guide failed (unreachable, blocked, expansion limit).
};

/// "found", "start_blocked", "no_route", "no_goal", "no_transition", "unreachable".
const char* ToString(RouteTermination termination);

/// What PlanRoute returns. `legs` is complete only when found().
struct RoutePlan {
  RouteTermination termination = RouteTermination::kNoRoute;
  /// One sentence: the route, or why there is none (names the floor, region or portal).
  std::string message;
  /// The region of the start, the regions visited (ids) and the portals crossed: the graph route,
  /// or, when found(), the walk along the guides' crossings if it ends in the goal region (they
  /// differ when an obstacle made a floor leave the route). goal.portal_id follows the walk.
  std::string start_region;
  std::vector<std::string> regions;
  std::vector<std::string> portals;
  /// The goal chosen in the goal region.
  GoalResult goal;
  /// Guide and vertical legs in flying order; guides of consecutive floors are joined by a
  /// vertical leg whose ends coincide with theirs.
  std::vector<RouteLeg> legs;
  /// Sum of the guide lengths and the vertical distances, metres.
  double length_m = 0.0;

  bool found() const { return termination == RouteTermination::kFound; }
};

/// The graph with every point mapped into the world frame by `T_world_sketch` (a level
/// transform, LevelPose2): region polygons (outer rings and holes), task points, portal
/// segments and walls; floor elevations raised by its z. Ids, areas and widths unchanged.
/// BadInput for a tilted or non-finite transform.
core::Result<graph::RegionGraph> GraphInWorld(const graph::RegionGraph& graph,
                                              const core::Pose3& T_world_sketch);

/// Plans from `start_m` (world frame) on `start_floor` to region `goal_region`. `maps` holds a
/// FloorMap for every floor the route may visit (e.g. one per floor of the graph; a floor the
/// route needs but `maps` lacks is BadInput), all placed by the same T_world_sketch (else
/// BadInput); the graph is taken into that frame (GraphInWorld). The start's region is the region containing it, or, in a door gap,
/// the nearest region of its floor. BadInput for invalid options, an unknown floor or region
/// (naming the valid ids), or a non-finite start. Everything else is a termination.
core::Result<RoutePlan> PlanRoute(const graph::RegionGraph& graph,
                                  const std::vector<FloorMap>& maps, const core::Vec2& start_m,
                                  const std::string& start_floor, const std::string& goal_region,
                                  const RouteOptions& options = {});

/// A single-piece minimum-jerk trajectory from rest at `from_m` to rest at `to_m` (a vertical
/// leg), with the shortest duration whose peak speed (1.875 L / T) and peak acceleration
/// (5.7735 L / T^2) stay within the limits; at least 0.1 s. Precondition: limits > 0 (checked).
MincoS3 RestToRestTrajectory(const core::Vec3& from_m, const core::Vec3& to_m, double v_max_mps,
                             double a_max_mps2);

}  // namespace sketchnav::plan
