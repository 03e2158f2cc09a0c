#pragma once
/// @file
/// Goal selection for the 2D guide (docs/method.md sec. 4): "the goal cell is the valid entrance,
/// exit or task location of the active region". Which of the three is wanted follows from where the
/// UAV is and what it has done:
///   start outside the active region's polygon          -> an entrance portal;
///   start inside, the region's task not yet done       -> the task point;
///   start inside, task done (leaving for the next one) -> an exit portal.
/// A candidate is valid when its cell is non-lethal and reachable from the start cell under
/// PlanAStar's connectivity (8-connected, lethal cells never entered, no corner cutting), found by
/// one flood fill from the start. Everything is in the world frame of the cost grid, metres.
/// Deterministic.

#include <string>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/map/grid2d.hpp"

namespace sketchnav::plan {

/// A portal of the active region: the segment across the opening, world frame, metres.
struct GoalPortal {
  std::string id;
  core::Vec2 p0_m = core::Vec2::Zero();
  core::Vec2 p1_m = core::Vec2::Zero();
};

/// The active region as goal selection needs it (e.g. from graph::Region and graph::Portal,
/// transformed to the world frame by the caller).
struct GoalRegion {
  std::string id;
  /// Outline, world frame, metres; the outer ring must have >= 3 vertices.
  core::Polygon polygon;
  /// The region's task point (graph::Region::task_point), world frame, metres.
  core::Vec2 task_point_m = core::Vec2::Zero();
  /// Portals into the region from the UAV's side, in order of preference (e.g. the route's
  /// portal first). The first one with a valid cell is chosen.
  std::vector<GoalPortal> entrances;
  /// Portals towards the next region of the mission, in order of preference.
  std::vector<GoalPortal> exits;
};

/// Parameters of SelectGoal.
struct GoalOptions {
  /// Cells with cost >= c_lethal are obstacles; > 0 and finite. Default 254.
  double c_lethal = map::kDefaultLethalCost;
  /// Spacing of the candidate points along a portal segment, metres; > 0 and finite. Default
  /// 0.025 m (half a default 5 cm cell: every cell the segment crosses is sampled).
  double portal_sample_step_m = 0.025;
  /// When the task point's cell is not valid, the nearest valid cell inside the region polygon
  /// within this distance of the task point is taken instead, metres; >= 0 and finite. Default
  /// 1.0 m (a piece of furniture on the task point does not make the region unreachable).
  double task_search_radius_m = 1.0;

  /// Ok, or the first violated rule: "<field> = <value>: <rule>".
  core::Status Validate() const;
};

/// Which goal was wanted.
enum class GoalKind {
  kEntrance,  ///< The start is outside the region.
  kTask,      ///< The start is inside, task not done.
  kExit,      ///< The start is inside, task done.
};

/// "entrance", "task", "exit".
const char* ToString(GoalKind kind);

/// What SelectGoal returns. `cell` and `point_m` are meaningful only when found.
struct GoalResult {
  bool found = false;
  GoalKind kind = GoalKind::kTask;
  /// The chosen portal's id (entrance or exit), empty for the task point.
  std::string portal_id;
  /// The goal cell, valid (non-lethal, reachable).
  map::Cell cell;
  /// Its centre, world frame, metres.
  core::Vec2 point_m = core::Vec2::Zero();
  /// One sentence: what was chosen, or why nothing was (every candidate's reason).
  std::string reason;
};

/// Chooses the goal cell. On a portal: among the segment's sample cells that are valid, the one
/// of smallest cost, then nearest the portal's midpoint, then smallest index (clearance first:
/// inflation makes cells near the jambs dearer). At the task point: its cell if valid, else the
/// valid cell inside the polygon (cell centre) within task_search_radius_m that is nearest to
/// it, then smallest index. Distances within 1e-9 m of each other count as equal. A start cell
/// outside the grid or lethal, no portal of the wanted kind, or no valid candidate give found =
/// false with the reason. BadInput for invalid options or a polygon with fewer than 3 outer
/// vertices. Memory and time O(cells) (the flood fill).
core::Result<GoalResult> SelectGoal(const map::CostGrid& costs, const map::Cell& start,
                                    const GoalRegion& region, bool task_done,
                                    const GoalOptions& options = {});

}  // namespace sketchnav::plan
