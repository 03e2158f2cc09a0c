#pragma once
/// @file
/// A whole flight on the static maps, as `sketchnav plan` flies it and the simulator and replay
/// will: the region route across floors (PlanRoute), one optimised MINCO trajectory per floor leg
/// (rest to rest, PlanTrajectory with the forward risk at its start), a rest-to-rest vertical
/// piece per floor change, and the velocity profile over all legs with both clearances: the
/// planning grid's distance field and the exact distance to the graph's drawn walls
/// (FloorMap::wall_clearance). Deterministic.

#include <string>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"
#include "sketchnav/plan/minco.hpp"
#include "sketchnav/plan/multi_floor.hpp"
#include "sketchnav/plan/pipeline.hpp"
#include "sketchnav/plan/static_map.hpp"
#include "sketchnav/plan/velocity.hpp"

namespace sketchnav::plan {

/// Parameters of PlanMission. Every default is the nested structs' own.
struct MissionOptions {
  /// Route and goal selection.
  RouteOptions route;
  /// Nominal limits (v_max, a_max) and the thresholds of the forward risk.
  VelocityOptions velocity;
  /// Trajectory optimisation and the safety check; its safety.velocity is replaced by `velocity`.
  TrajectoryOptions trajectory;
  /// Time step of the profile.
  SampleOptions sample;

  /// Ok, or the first violated rule prefixed by the part ("velocity.v_max_mps = 0: ...").
  core::Status Validate() const;
};

/// One leg as flown.
struct FlownLeg {
  /// The route's leg (guide or vertical, floors, end points, guide).
  RouteLeg route;
  /// Its trajectory, starting at time 0 (the profile places it at start_time_s).
  MincoS3 trajectory;
  double start_time_s = 0.0;
  /// Guide legs: the optimiser's outcome, the safety verdict and the forward risk C_front at
  /// the leg's start (vertical legs leave them default).
  OptimizerResult optimizer;
  SafetyCheckResult safety;
  double forward_risk = 0.0;
};

/// How PlanMission ended.
enum class MissionTermination {
  kPlanned,             ///< Every leg has an accepted trajectory.
  kStartBlocked,        ///< The start is outside the map or in a wall or obstacle.
  kNoRoute,             ///< PlanRoute found no route (any other RouteTermination).
  kTrajectoryRejected,  ///< A floor leg's optimised trajectory failed the safety check.
};

/// "planned", "start_blocked", "no_route", "trajectory_rejected".
const char* ToString(MissionTermination t);

/// What PlanMission returns.
struct MissionPlan {
  MissionTermination termination = MissionTermination::kNoRoute;
  /// One sentence: the route, or why there is no flight (the route's message, or the floor and
  /// the safety check's message of the rejected leg).
  std::string message;
  /// The route (also when no flight was planned).
  RoutePlan route;
  /// Legs in flying order (kPlanned only).
  std::vector<FlownLeg> legs;
  /// The profile over all legs at options.sample.dt_s (each leg's end included once), its floor
  /// per sample, and the clearance to the drawn walls per sample (between floors the horizontal
  /// one; +infinity on a floor without walls or obstacles).
  std::vector<TrajectorySample> profile;
  std::vector<std::string> profile_floor;
  std::vector<double> wall_clearance_m;
  /// SummariseSamples(profile); the minimum of wall_clearance_m; the optimiser iterations summed
  /// over the legs.
  TrajectoryStats stats;
  double min_wall_clearance_m = 0.0;
  int optimizer_iterations = 0;

  bool planned() const { return termination == MissionTermination::kPlanned; }
};

/// Flies from `start_m` (world frame) on `start_floor` to region `goal_region` on `maps` (one
/// FloorMap per floor the route may visit, as PlanRoute). BadInput for invalid options and for
/// PlanRoute's errors (unknown floor or region, a non-finite start); everything else is a
/// termination.
core::Result<MissionPlan> PlanMission(const graph::RegionGraph& graph,
                                      const std::vector<FloorMap>& maps, const core::Vec2& start_m,
                                      const std::string& start_floor,
                                      const std::string& goal_region,
                                      const MissionOptions& options = {});

}  // namespace sketchnav::plan
