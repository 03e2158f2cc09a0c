#include "sketchnav/plan/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "sketchnav/core/check.hpp"
#include "sketchnav/core/format.hpp"
#include "sketchnav/core/internal/option_format.hpp"
#include "sketchnav/core/numeric.hpp"
#include "sketchnav/map/inflation.hpp"

namespace sketchnav::plan {
namespace {

using core::internal::FieldMessage;
using core::internal::Num;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string PointText(const core::Vec2& p) { return "(" + Num(p.x()) + ", " + Num(p.y()) + ")"; }
std::string CellText(const map::Cell& c) {
  return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")";
}

GuideResult Outcome(GuideTermination termination, std::string message) {
  GuideResult r;
  r.termination = termination;
  r.message = std::move(message);
  return r;
}

// The polyline A* stands for: the exact start, the cell centres, the exact goal, without
// repeated points.
std::vector<core::Vec2> CellPolyline(const map::CostGrid& c_plan,
                                     const std::vector<map::Cell>& cells, const core::Vec2& start_m,
                                     const core::Vec2& goal_m) {
  std::vector<core::Vec2> poly;
  poly.reserve(cells.size() + 2);
  auto push = [&poly](const core::Vec2& p) {
    if (poly.empty() || poly.back() != p) poly.push_back(p);
  };
  push(start_m);
  for (const map::Cell& c : cells) push(c_plan.geometry().CellCenter(c));
  push(goal_m);
  return poly;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

core::Status GuideOptions::Validate() const {
  if (core::Status s = astar.Validate(); !s.ok()) return core::BadInput("astar." + s.message());
  if (core::Status s = prune.Validate(); !s.ok()) return core::BadInput("prune." + s.message());
  if (core::Status s = smooth.Validate(); !s.ok()) return core::BadInput("smooth." + s.message());
  if (astar.c_lethal != prune.c_lethal || astar.c_lethal != smooth.c_lethal) {
    return core::BadInput("c_lethal: astar, prune and smooth must agree (" + Num(astar.c_lethal) +
                          " / " + Num(prune.c_lethal) + " / " + Num(smooth.c_lethal) + ")");
  }
  return core::Status::Ok();
}

const char* ToString(GuideTermination termination) {
  switch (termination) {
    case GuideTermination::kFound:
      return "found";
    case GuideTermination::kStartOutside:
      return "start_outside";
    case GuideTermination::kStartBlocked:
      return "start_blocked";
    case GuideTermination::kGoalOutside:
      return "goal_outside";
    case GuideTermination::kGoalBlocked:
      return "goal_blocked";
    case GuideTermination::kUnreachable:
      return "unreachable";
    case GuideTermination::kExpansionLimit:
      return "expansion_limit";
    case GuideTermination::kEmptyGuide:
      return "empty_guide";
  }
  return "?";
}

double PolylineLength(const std::vector<core::Vec2>& polyline_m) {
  double length = 0.0;
  for (std::size_t i = 1; i < polyline_m.size(); ++i) {
    length += (polyline_m[i] - polyline_m[i - 1]).norm();
  }
  return length;
}

core::Result<GuideResult> PlanGuide(const map::CostGrid& c_plan, const core::Vec2& start_m,
                                    const core::Vec2& goal_m,
                                    const std::vector<GuideCrossing>& crossings,
                                    const GuideOptions& options) {
  return PlanGuide(c_plan, start_m, goal_m, crossings, options, nullptr);
}

core::Result<GuideResult> PlanGuide(const map::CostGrid& c_plan, const core::Vec2& start_m,
                                    const core::Vec2& goal_m,
                                    const std::vector<GuideCrossing>& crossings,
                                    const GuideOptions& options, AStarPlanner* planner) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  if (!start_m.allFinite()) return core::BadInput("start " + PointText(start_m) + ": not finite");
  if (!goal_m.allFinite()) return core::BadInput("goal " + PointText(goal_m) + ": not finite");
  for (const GuideCrossing& c : crossings) {
    if (!c.p0_m.allFinite() || !c.p1_m.allFinite()) {
      return core::BadInput("crossing " + c.id + ": not finite");
    }
  }
  const map::GridGeometry& geo = c_plan.geometry();
  const double lethal = options.astar.c_lethal;
  const map::Cell start = geo.WorldToCell(start_m);
  const map::Cell goal = geo.WorldToCell(goal_m);
  if (!geo.InBounds(start)) {
    return Outcome(GuideTermination::kStartOutside,
                   "start " + PointText(start_m) + " is outside the map " + geo.ExtentText());
  }
  if (c_plan.at(start) >= lethal) {
    return Outcome(GuideTermination::kStartBlocked,
                   "start " + PointText(start_m) + " is in a wall or obstacle (cell " +
                       CellText(start) + " has cost " + Num(c_plan.at(start)) + " >= c_lethal " +
                       Num(lethal) + ")");
  }
  if (!geo.InBounds(goal)) {
    return Outcome(GuideTermination::kGoalOutside,
                   "goal " + PointText(goal_m) + " is outside the map " + geo.ExtentText());
  }
  if (c_plan.at(goal) >= lethal) {
    return Outcome(GuideTermination::kGoalBlocked,
                   "goal " + PointText(goal_m) + " is in a wall or obstacle (cell " +
                       CellText(goal) + " has cost " + Num(c_plan.at(goal)) + " >= c_lethal " +
                       Num(lethal) + ")");
  }
  SKETCHNAV_ASSIGN_OR_RETURN(AStarResult astar,
                             planner != nullptr ? planner->Plan(c_plan, start, goal, options.astar)
                                                : PlanAStar(c_plan, start, goal, options.astar));
  if (!astar.found()) {
    GuideResult r = Outcome(
        astar.termination == AStarTermination::kExpansionLimit ? GuideTermination::kExpansionLimit
                                                               : GuideTermination::kUnreachable,
        astar.termination == AStarTermination::kExpansionLimit
            ? "A* stopped after " + std::to_string(astar.expansions) +
                  " expansions (astar.max_expansions) before reaching goal " + PointText(goal_m)
            : "goal " + PointText(goal_m) + " is not reachable from start " + PointText(start_m) +
                  " (" + std::to_string(astar.expansions) + " cells searched)");
    r.expansions = astar.expansions;
    return r;
  }

  GuideResult r;
  r.cells = std::move(astar.path_cells);
  r.astar_cost = astar.cost;
  r.expansions = astar.expansions;
  const std::vector<core::Vec2> poly = CellPolyline(c_plan, r.cells, start_m, goal_m);

  // Portal crossings: the vertex nearest to where the polyline first crosses each segment.
  std::vector<std::pair<std::size_t, std::string>> kept;  // (vertex, crossing id)
  for (const GuideCrossing& c : crossings) {
    for (std::size_t i = 0; i + 1 < poly.size(); ++i) {
      if (!core::SegmentsIntersect(poly[i], poly[i + 1], c.p0_m, c.p1_m)) continue;
      const double d0 = core::PointSegmentDistance(poly[i], c.p0_m, c.p1_m);
      const double d1 = core::PointSegmentDistance(poly[i + 1], c.p0_m, c.p1_m);
      const std::size_t k = d1 < d0 ? i + 1 : i;
      kept.emplace_back(k, c.id);
      break;
    }
  }
  std::sort(kept.begin(), kept.end());
  std::vector<std::size_t> keep;
  for (const auto& [k, id] : kept) {
    if (!keep.empty() && keep.back() == k) continue;
    keep.push_back(k);
    r.crossing_ids.push_back(id);
    r.crossings_m.push_back(poly[k]);
  }
  SKETCHNAV_ASSIGN_OR_RETURN(r.pruned_m, PruneByLineOfSight(c_plan, poly, keep, options.prune));
  if (options.smooth_enabled && r.pruned_m.size() >= 2) {
    SKETCHNAV_ASSIGN_OR_RETURN(r.guide_m,
                               SmoothPath(c_plan, r.pruned_m, r.crossings_m, options.smooth));
  } else {
    r.guide_m = r.pruned_m;
  }
  if (r.guide_m.size() == 1) r.guide_m.push_back(r.guide_m.front());  // start == goal
  if (r.guide_m.size() < 2) {
    return Outcome(GuideTermination::kEmptyGuide,
                   "the guide from " + PointText(start_m) + " to " + PointText(goal_m) +
                       " has fewer than two points after pruning and smoothing");
  }
  r.length_m = PolylineLength(r.guide_m);
  r.termination = GuideTermination::kFound;
  r.message = "guide of " + std::to_string(r.guide_m.size()) + " points, " +
              core::FormatFixed(r.length_m, 2) + " m, " + std::to_string(r.expansions) +
              " cells expanded";
  return r;
}

// ---------------------------------------------------------------------------------------------

map::Grid2D<float> LethalDistance(const map::CostGrid& costs, double c_lethal) {
  map::OccupancyGrid occupancy(costs.geometry(), 0);
  const float lethal = static_cast<float>(c_lethal);
  for (std::size_t i = 0; i < costs.size(); ++i) occupancy[i] = costs[i] >= lethal ? 1 : 0;
  map::Grid2D<float> d = map::DistanceTransform(occupancy);
  const float half = static_cast<float>(0.5 * costs.resolution_m());
  for (float& v : d.data()) v = std::max(0.0f, v - half);
  return d;
}

DistanceSample SampleExtrudedDistance(const map::Grid2D<float>& distance_m, double floor_z_m,
                                      double ceiling_z_m, const core::Vec3& p) {
  if (!p.allFinite()) {
    DistanceSample unknown;
    unknown.distance_m = std::numeric_limits<double>::quiet_NaN();
    unknown.gradient = core::Vec3::Zero();
    return unknown;
  }
  const map::GridGeometry& geo = distance_m.geometry();
  const double res = geo.resolution_m;
  // Bilinear between cell centres; coordinates clamped to the centres of the border cells.
  const double fx = std::clamp((p.x() - geo.origin_m.x()) / res - 0.5, 0.0, geo.width - 1.0);
  const double fy = std::clamp((p.y() - geo.origin_m.y()) / res - 0.5, 0.0, geo.height - 1.0);
  const bool inside_x = (p.x() - geo.origin_m.x()) / res - 0.5 == fx;
  const bool inside_y = (p.y() - geo.origin_m.y()) / res - 0.5 == fy;
  const int x0 = std::min(static_cast<int>(fx), std::max(0, geo.width - 2));
  const int y0 = std::min(static_cast<int>(fy), std::max(0, geo.height - 2));
  const int x1 = std::min(x0 + 1, geo.width - 1);
  const int y1 = std::min(y0 + 1, geo.height - 1);
  const double tx = fx - x0;
  const double ty = fy - y0;
  const double d00 = distance_m.at(x0, y0);
  const double d10 = distance_m.at(x1, y0);
  const double d01 = distance_m.at(x0, y1);
  const double d11 = distance_m.at(x1, y1);
  DistanceSample s;
  if (std::isfinite(d00) && std::isfinite(d10) && std::isfinite(d01) && std::isfinite(d11)) {
    s.distance_m =
        (1 - tx) * (1 - ty) * d00 + tx * (1 - ty) * d10 + (1 - tx) * ty * d01 + tx * ty * d11;
    const double gx = ((1 - ty) * (d10 - d00) + ty * (d11 - d01)) / res;
    const double gy = ((1 - tx) * (d01 - d00) + tx * (d11 - d10)) / res;
    s.gradient = core::Vec3(inside_x ? gx : 0.0, inside_y ? gy : 0.0, 0.0);
  } else {
    s.distance_m = std::numeric_limits<double>::infinity();
  }
  const double below = p.z() - floor_z_m;
  const double above = ceiling_z_m - p.z();
  if (below < s.distance_m && below <= above) {
    s.distance_m = below;
    s.gradient = core::Vec3(0.0, 0.0, 1.0);
  } else if (above < s.distance_m) {
    s.distance_m = above;
    s.gradient = core::Vec3(0.0, 0.0, -1.0);
  }
  return s;
}

DistanceField MakeExtrudedDistanceField(std::shared_ptr<const map::Grid2D<float>> distance_m,
                                        double floor_z_m, double ceiling_z_m) {
  SKETCHNAV_CHECK(distance_m != nullptr);
  SKETCHNAV_CHECK(floor_z_m < ceiling_z_m);
  return [grid = std::move(distance_m), floor_z_m, ceiling_z_m](const core::Vec3& p) {
    return SampleExtrudedDistance(*grid, floor_z_m, ceiling_z_m, p);
  };
}

// ---------------------------------------------------------------------------------------------

core::Status TrajectoryOptions::Validate() const {
  if (!(waypoint_spacing_m > 0.0) || !std::isfinite(waypoint_spacing_m)) {
    return core::BadInput(
        FieldMessage("waypoint_spacing_m", waypoint_spacing_m, "must be > 0 and finite"));
  }
  if (!(initial_speed_ratio > 0.0 && initial_speed_ratio <= 1.0)) {
    return core::BadInput(
        FieldMessage("initial_speed_ratio", initial_speed_ratio, "must be in (0, 1]"));
  }
  if (!(initial_accel_ratio > 0.0 && initial_accel_ratio <= 1.0)) {
    return core::BadInput(
        FieldMessage("initial_accel_ratio", initial_accel_ratio, "must be in (0, 1]"));
  }
  if (core::Status s = optimizer.Validate(); !s.ok()) {
    return core::BadInput("optimizer." + s.message());
  }
  if (core::Status s = safety.Validate(); !s.ok()) return core::BadInput("safety." + s.message());
  return core::Status::Ok();
}

Eigen::Matrix3Xd ResampleGuide(const std::vector<core::Vec2>& guide_m, double z_m,
                               double waypoint_spacing_m) {
  SKETCHNAV_CHECK(guide_m.size() >= 2);
  SKETCHNAV_CHECK(waypoint_spacing_m > 0.0);
  const double length = PolylineLength(guide_m);
  const int pieces =
      core::SaturatingCast<int>(std::round(length / waypoint_spacing_m), 1, kMaxTrajectoryPieces);
  Eigen::Matrix3Xd ref(3, pieces - 1);
  std::size_t seg = 0;
  double seg_start = 0.0;  // arc length at guide_m[seg]
  for (int k = 1; k < pieces; ++k) {
    const double s = length * k / pieces;
    while (seg + 2 < guide_m.size() && seg_start + (guide_m[seg + 1] - guide_m[seg]).norm() < s) {
      seg_start += (guide_m[seg + 1] - guide_m[seg]).norm();
      ++seg;
    }
    const double seg_len = (guide_m[seg + 1] - guide_m[seg]).norm();
    const double t = seg_len > 0.0 ? std::clamp((s - seg_start) / seg_len, 0.0, 1.0) : 0.0;
    const core::Vec2 q = guide_m[seg] + t * (guide_m[seg + 1] - guide_m[seg]);
    ref.col(k - 1) = core::Vec3(q.x(), q.y(), z_m);
  }
  return ref;
}

core::Result<TrajectoryResult> PlanTrajectory(const std::vector<core::Vec2>& guide_m, double z_m,
                                              const BoundaryState& head, const BoundaryState& tail,
                                              const DistanceField& field,
                                              const VelocityLimits& limits, double c_front,
                                              const TrajectoryOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  if (guide_m.size() < 2) {
    return core::BadInput("guide: " + std::to_string(guide_m.size()) +
                          " points; a trajectory needs at least 2");
  }
  for (std::size_t i = 0; i < guide_m.size(); ++i) {
    if (!guide_m[i].allFinite()) {
      return core::BadInput("guide[" + std::to_string(i) + "] = " + PointText(guide_m[i]) +
                            ": not finite");
    }
  }
  if (!std::isfinite(z_m)) return core::BadInput(FieldMessage("z_m", z_m, "must be finite"));
  if (!(limits.v_max_mps > 0.0) || !std::isfinite(limits.v_max_mps)) {
    return core::BadInput(
        FieldMessage("limits.v_max_mps", limits.v_max_mps,
                     "must be > 0 and finite (a hovering UAV has no trajectory)"));
  }
  if (!(limits.a_max_mps2 > 0.0) || !std::isfinite(limits.a_max_mps2)) {
    return core::BadInput(
        FieldMessage("limits.a_max_mps2", limits.a_max_mps2, "must be > 0 and finite"));
  }
  if (!field) return core::BadInput("field: not set");
  OptimizerOptions opt = options.optimizer;
  opt.v_max_mps = limits.v_max_mps;
  opt.a_max_mps2 = limits.a_max_mps2;
  opt.initial_speed_mps = options.initial_speed_ratio * limits.v_max_mps;
  opt.initial_accel_mps2 = options.initial_accel_ratio * limits.a_max_mps2;
  const double length = PolylineLength(guide_m);
  if (!(std::round(length / options.waypoint_spacing_m) <= kMaxTrajectoryPieces)) {
    return core::BadInput(FieldMessage("waypoint_spacing_m", options.waypoint_spacing_m,
                                       "gives the " + Num(length) + " m guide more than " +
                                           std::to_string(kMaxTrajectoryPieces) +
                                           " trajectory pieces"));
  }
  TrajectoryResult r;
  r.reference = ResampleGuide(guide_m, z_m, options.waypoint_spacing_m);
  SKETCHNAV_ASSIGN_OR_RETURN(r.optimizer, OptimizeTrajectory(head, tail, r.reference, field, opt));
  SKETCHNAV_ASSIGN_OR_RETURN(
      r.safety, CheckTrajectoryClearance(r.optimizer.trajectory, field, options.safety, c_front));
  return r;
}

// ---------------------------------------------------------------------------------------------

core::Status SampleOptions::Validate() const {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    return core::BadInput(FieldMessage("dt_s", dt_s, "must be > 0 and finite"));
  }
  if (max_samples < 2 || max_samples > 100000000) {
    return core::BadInput(
        FieldMessage("max_samples", static_cast<double>(max_samples), "must be in [2, 1e8]"));
  }
  return core::Status::Ok();
}

core::Result<std::vector<TrajectorySample>> SampleTrajectory(const MincoS3& trajectory,
                                                             const DistanceField& field,
                                                             const SampleOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  if (trajectory.num_pieces() == 0) return core::BadInput("trajectory: no pieces");
  const double duration = trajectory.total_duration();
  const double steps = std::floor(duration / options.dt_s + 1e-9);
  if (!(steps + 2 <= static_cast<double>(options.max_samples))) {
    return core::BadInput("trajectory of " + Num(duration) + " s at dt_s = " + Num(options.dt_s) +
                          " needs more than max_samples = " + std::to_string(options.max_samples) +
                          " samples");
  }
  std::vector<double> times;
  const auto n = static_cast<std::int64_t>(steps);
  for (std::int64_t i = 0; i <= n; ++i) times.push_back(static_cast<double>(i) * options.dt_s);
  if (duration - times.back() > 1e-9) times.push_back(duration);
  std::vector<TrajectorySample> out;
  out.reserve(times.size());
  for (double t : times) {
    TrajectorySample s;
    s.t_s = t;
    s.p_m = trajectory.Evaluate(t, 0);
    s.v_mps = trajectory.Evaluate(t, 1);
    s.a_mps2 = trajectory.Evaluate(t, 2);
    s.speed_mps = s.v_mps.norm();
    s.accel_mps2 = s.a_mps2.norm();
    s.clearance_m = field ? field(s.p_m).distance_m : kNaN;
    out.push_back(s);
  }
  return out;
}

TrajectoryStats SummariseSamples(const std::vector<TrajectorySample>& samples) {
  TrajectoryStats st;
  if (samples.empty()) return st;
  st.duration_s = samples.back().t_s - samples.front().t_s;
  st.min_clearance_m = samples.front().clearance_m;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const TrajectorySample& s = samples[i];
    if (i > 0) st.length_m += (s.p_m - samples[i - 1].p_m).norm();
    st.max_speed_mps = std::max(st.max_speed_mps, s.speed_mps);
    st.max_accel_mps2 = std::max(st.max_accel_mps2, s.accel_mps2);
    if (s.clearance_m < st.min_clearance_m) st.min_clearance_m = s.clearance_m;
  }
  return st;
}

}  // namespace sketchnav::plan
