#pragma once
/// @file
/// The reusable steps of one planning cycle (docs/method.md sec. 4-6), shared by `sketchnav plan`
/// (one shot on the static map) and lib/agent's Agent::Step (every cycle):
///   PlanGuide        start, goal (metres) on a C_plan grid -> A* cells -> pruned and smoothed
///                    2D guide (portal crossings kept), with search statistics, or a reason;
///   PlanTrajectory   the guide lifted to flight height + boundary states + a distance field ->
///                    the optimised MINCO trajectory, the optimiser result and the safety verdict;
///   SampleTrajectory positions, speed, acceleration and clearance at a fixed time step.
/// Plus the distance field of the static plan: the 2D distance transform of the lethal cells,
/// extruded between floor and ceiling. Everything is in the world frame of the cost grid, metres
/// and seconds, and deterministic (single-threaded; no clock).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/map/grid2d.hpp"
#include "sketchnav/plan/astar.hpp"
#include "sketchnav/plan/guide.hpp"
#include "sketchnav/plan/minco.hpp"
#include "sketchnav/plan/optimizer.hpp"
#include "sketchnav/plan/safety.hpp"
#include "sketchnav/plan/velocity.hpp"

namespace sketchnav::plan {

// ---------------------------------------------------------------------------------------------
// PlanGuide

/// A segment the guide must keep where it crosses it (a door or opening), world frame, metres.
struct GuideCrossing {
  std::string id;
  core::Vec2 p0_m = core::Vec2::Zero();
  core::Vec2 p1_m = core::Vec2::Zero();
};

/// Options of PlanGuide: the three stages and whether the last one runs.
struct GuideOptions {
  /// Weighted A* (eps, c_lethal, expansion limit). Defaults: AStarOptions'.
  AStarOptions astar;
  /// Line-of-sight pruning. Defaults: PruneOptions'.
  PruneOptions prune;
  /// Smoothing of the pruned path. Defaults: SmoothOptions'.
  SmoothOptions smooth;
  /// Run SmoothPath after pruning; false returns the pruned polyline as the guide. Default true.
  bool smooth_enabled = true;

  /// Ok, or the first violated rule, prefixed by the stage ("astar.eps = 0.5: must be >= 1"), or
  /// "c_lethal: astar, prune and smooth must agree (254 / 254 / 100)".
  core::Status Validate() const;
};

/// How PlanGuide ended.
enum class GuideTermination {
  kFound,           ///< A guide exists.
  kStartOutside,    ///< The start lies outside the grid.
  kStartBlocked,    ///< The start cell is lethal (e.g. inside a wall).
  kGoalOutside,     ///< The goal lies outside the grid.
  kGoalBlocked,     ///< The goal cell is lethal.
  kUnreachable,     ///< No path joins the two cells.
  kExpansionLimit,  ///< A* hit astar.max_expansions.
  kEmptyGuide,      ///< Pruning or smoothing left fewer than two points (a bug upstream).
};

/// "found", "start_outside", "start_blocked", "goal_outside", "goal_blocked", "unreachable",
/// "expansion_limit", "empty_guide".
const char* ToString(GuideTermination termination);

/// What PlanGuide returns. The polylines are empty unless found().
struct GuideResult {
  GuideTermination termination = GuideTermination::kUnreachable;
  /// One sentence: what was planned, or why nothing was (names the point, cell and cost).
  std::string message;
  /// A* cells, start to goal inclusive.
  std::vector<map::Cell> cells;
  /// After pruning: start_m, the kept cell centres, goal_m.
  std::vector<core::Vec2> pruned_m;
  /// The guide P_2D: starts exactly at start_m and ends exactly at goal_m (when the segments to
  /// the first / last cell centre are clear, else at those centres), passes the crossing points.
  std::vector<core::Vec2> guide_m;
  /// Where the guide crosses each GuideCrossing it crosses, in path order (ids and points).
  std::vector<std::string> crossing_ids;
  std::vector<core::Vec2> crossings_m;
  /// A*'s c_acc of the goal (cost units x metres) and its expansions.
  double astar_cost = 0.0;
  std::int64_t expansions = 0;
  /// Length of guide_m, metres.
  double length_m = 0.0;

  bool found() const { return termination == GuideTermination::kFound; }
};

/// Plans the 2D guide on `c_plan` (Cbar of docs/method.md sec. 4) from `start_m` to `goal_m`. The
/// A* cells are turned into a polyline (start_m, inner cell centres, goal_m); for each crossing in
/// `crossings` that the cell path crosses (consecutive cell centres on opposite sides, first time
/// only), the vertex nearest to the crossing point is kept by the pruning and is a must-pass
/// point of the smoothing. Blocked or outside endpoints, no path and the expansion limit are
/// terminations with a message, not errors. BadInput for invalid options or non-finite points.
/// Time O(cells log cells) for A*, O(path) for the rest.
core::Result<GuideResult> PlanGuide(const map::CostGrid& c_plan, const core::Vec2& start_m,
                                    const core::Vec2& goal_m,
                                    const std::vector<GuideCrossing>& crossings,
                                    const GuideOptions& options = {});
/// As above, with A* run by `planner` (its buffers reused between calls: no O(cells) allocation
/// per guide in a replanning loop); the same result. `planner` may be null (PlanAStar is used).
core::Result<GuideResult> PlanGuide(const map::CostGrid& c_plan, const core::Vec2& start_m,
                                    const core::Vec2& goal_m,
                                    const std::vector<GuideCrossing>& crossings,
                                    const GuideOptions& options, AStarPlanner* planner);

/// Length of a polyline, metres (0 for fewer than two points).
double PolylineLength(const std::vector<core::Vec2>& polyline_m);

// ---------------------------------------------------------------------------------------------
// Distance field of the static plan

/// Distance (metres) from every cell centre to the nearest cell of `costs` with cost >= c_lethal
/// minus half a cell (so roughly the distance to the obstacle cell's edge), clamped at 0; cells
/// outside the grid count as free. +infinity when nothing is lethal. map::DistanceTransform.
map::Grid2D<float> LethalDistance(const map::CostGrid& costs, double c_lethal);

/// A DistanceField for the optimiser and the safety check: the 2D distances of `distance_m`
/// (bilinear between cell centres; the border value outside the grid) extruded between the floor
/// z = floor_z_m and the ceiling z = ceiling_z_m, i.e. d(p) = min(d_2d(x, y), z - floor_z_m,
/// ceiling_z_m - z); the gradient is that of the smallest term. Precondition: distance_m not
/// null, floor_z_m < ceiling_z_m (checked). The field holds a shared reference to the grid.
DistanceField MakeExtrudedDistanceField(std::shared_ptr<const map::Grid2D<float>> distance_m,
                                        double floor_z_m, double ceiling_z_m);

/// One sample of MakeExtrudedDistanceField's field at `p` (world, metres), computed in place: the
/// same value and gradient bit for bit, without the std::function call (for callers that sample
/// it inside their own field). A point that is not finite has no distance: NaN, gradient 0 (the
/// safety check rejects it). Precondition: floor_z_m < ceiling_z_m (not re-checked).
DistanceSample SampleExtrudedDistance(const map::Grid2D<float>& distance_m, double floor_z_m,
                                      double ceiling_z_m, const core::Vec3& p);

// ---------------------------------------------------------------------------------------------
// PlanTrajectory

/// Options of PlanTrajectory.
struct TrajectoryOptions {
  /// Spacing of the intermediate MINCO points along the guide, metres; > 0 and finite. The guide
  /// of length L gets M = max(1, round(L / waypoint_spacing_m)) pieces of equal arc length.
  /// Default 0.5 m (a door of 0.8 m is crossed by at least one point).
  double waypoint_spacing_m = 0.5;
  /// Cruise speed of the initial trapezoidal profile (TrapezoidalDurations) as a share of the
  /// speed limit; in (0, 1]. Default 1.0 (the optimum cruises at the limit).
  double initial_speed_ratio = 1.0;
  /// Acceleration of the initial trapezoidal profile as a share of the acceleration limit; in
  /// (0, 1]. Default 0.5 (a smooth minimum-jerk speed change peaks at about twice its mean
  /// acceleration, so the initial guess then stays within the limit).
  double initial_accel_ratio = 0.5;
  /// Weights and solver settings. Its v_max_mps, a_max_mps2, initial_speed_mps and
  /// initial_accel_mps2 are replaced by the limits passed to PlanTrajectory (and the ratios);
  /// the rest is used as given (enforce_limits: the published trajectory respects the limits).
  OptimizerOptions optimizer;
  /// The safety check run on the optimised trajectory.
  SafetyOptions safety;

  /// Ok, or the first violated rule ("optimizer." / "safety." prefixes for the nested ones).
  core::Status Validate() const;
};

/// What PlanTrajectory returns.
struct TrajectoryResult {
  /// The reference points q_ref (3 x (M - 1)): the guide at z_m, at equal arc lengths.
  Eigen::Matrix3Xd reference;
  /// The optimiser's outcome; its trajectory is the planned one (time-stretched to the limits
  /// when optimizer.time_scaled; the safety verdict is on that trajectory).
  OptimizerResult optimizer;
  /// The safety verdict on optimizer.trajectory.
  SafetyCheckResult safety;

  const MincoS3& trajectory() const { return optimizer.trajectory; }
  /// Optimised and safe to publish.
  bool accepted() const { return safety.accepted(); }
};

/// Lifts `guide_m` to height `z_m` (world frame), resamples it into M - 1 reference points (see
/// waypoint_spacing_m; the guide's ends are replaced by head.p_m and tail.p_m), optimises the
/// MINCO trajectory from `head` to `tail` with the speed and acceleration limits `limits`
/// (docs/method.md sec. 5; AdaptLimits) and checks it with CheckTrajectoryClearance (`c_front`: the
/// forward risk that decides replan vs hover on a rejection). A rejected trajectory is an
/// outcome (safety.verdict), not an error. BadInput for invalid options, a guide with fewer than
/// two points or non-finite values, limits with v_max_mps or a_max_mps2 not > 0 (a hovering UAV
/// has nothing to optimise), or an unset field.
core::Result<TrajectoryResult> PlanTrajectory(const std::vector<core::Vec2>& guide_m, double z_m,
                                              const BoundaryState& head,
                                              const BoundaryState& tail,
                                              const DistanceField& field,
                                              const VelocityLimits& limits, double c_front,
                                              const TrajectoryOptions& options = {});

/// The most pieces PlanTrajectory gives a trajectory: 1e5, a 50 km guide at the default 0.5 m
/// waypoint spacing (a guide that would need more is BadInput).
inline constexpr int kMaxTrajectoryPieces = 100000;

/// The reference points of PlanTrajectory: M - 1 points of `guide_m` at arc lengths k L / M,
/// k = 1..M-1, lifted to z_m, with M = round(L / waypoint_spacing_m) clamped to
/// [1, kMaxTrajectoryPieces]. Precondition: guide_m has >= 2 points, spacing > 0 (checked).
Eigen::Matrix3Xd ResampleGuide(const std::vector<core::Vec2>& guide_m, double z_m,
                               double waypoint_spacing_m);

// ---------------------------------------------------------------------------------------------
// SampleTrajectory

/// Options of SampleTrajectory.
struct SampleOptions {
  /// Time step, seconds; > 0 and finite. Default 0.1 s.
  double dt_s = 0.1;
  /// Upper bound on the number of samples (a guard against absurd durations); in [2, 1e8].
  /// Default 1e6.
  std::int64_t max_samples = 1000000;

  /// Ok, or the first violated rule: "<field> = <value>: <rule>".
  core::Status Validate() const;
};

/// One sample of a trajectory.
struct TrajectorySample {
  /// Global time, seconds.
  double t_s = 0.0;
  /// Position (m), velocity (m/s), acceleration (m/s^2), world frame.
  core::Vec3 p_m = core::Vec3::Zero();
  core::Vec3 v_mps = core::Vec3::Zero();
  core::Vec3 a_mps2 = core::Vec3::Zero();
  /// |v|, m/s, and |a|, m/s^2.
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;
  /// The distance field at p_m, metres (NaN when no field was given).
  double clearance_m = 0.0;
};

/// Summary of a sampled trajectory.
struct TrajectoryStats {
  /// Sum of the distances between consecutive sample positions, metres.
  double length_m = 0.0;
  /// Total duration, seconds.
  double duration_s = 0.0;
  double max_speed_mps = 0.0;
  double max_accel_mps2 = 0.0;
  /// Smallest clearance over the samples, metres (NaN without a field).
  double min_clearance_m = 0.0;
};

/// Samples at t = 0, dt, 2 dt, ... and always at the end time (so a trajectory of duration D
/// gives floor(D / dt) + 1 samples, plus the end when D is not a multiple of dt, within 1e-9 s).
/// `field` may be empty (clearance NaN). BadInput for invalid options, an empty trajectory, or
/// more samples than max_samples.
core::Result<std::vector<TrajectorySample>> SampleTrajectory(const MincoS3& trajectory,
                                                             const DistanceField& field,
                                                             const SampleOptions& options = {});

/// Length, duration, maxima and minimum clearance of `samples` (all zero for none).
TrajectoryStats SummariseSamples(const std::vector<TrajectorySample>& samples);

}  // namespace sketchnav::plan
