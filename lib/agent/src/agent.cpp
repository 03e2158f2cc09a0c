#include "sketchnav/agent/agent.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <utility>

#include "sketchnav/core/format.hpp"

namespace sketchnav::agent {
namespace {

using core::Vec2;
using core::Vec3;

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Pt(const Vec2& p) {
  return "(" + core::FormatFixed(p.x(), 2) + ", " + core::FormatFixed(p.y(), 2) + ")";
}

bool Finite(const Vec3& v) { return v.allFinite(); }
// Every component finite and within [-bound, bound].
template <typename Derived>
bool Within(const Eigen::MatrixBase<Derived>& v, double bound) {
  return v.allFinite() && v.cwiseAbs().maxCoeff() <= bound;
}

// The point on `guide` nearest to `q` among segments from index `from` on: segment index and
// parameter. First of equally near ones. Searching forward only keeps the UAV from skipping to
// a later part of the guide that passes near it on the other side of a wall.
std::pair<std::size_t, double> NearestOnGuide(const std::vector<Vec2>& guide, const Vec2& q,
                                              std::size_t from) {
  std::size_t best_i = 0;
  double best_u = 0.0;
  double best_d = kInf;
  if (guide.size() == 1) return {0, 0.0};
  for (std::size_t i = std::min(from, guide.size() - 2); i + 1 < guide.size(); ++i) {
    const Vec2 a = guide[i], b = guide[i + 1];
    const Vec2 ab = b - a;
    const double l2 = ab.squaredNorm();
    const double u = l2 > 0.0 ? std::clamp((q - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
    const double d = (a + u * ab - q).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best_i = i;
      best_u = u;
    }
  }
  return {best_i, best_u};
}

// The sub-polyline of `guide` from the point nearest `q` (segments from `from` on) for
// `length_m` (or to the end). `*matched` (if not null) gets the nearest point's segment.
std::vector<Vec2> LocalSegment(const std::vector<Vec2>& guide, const Vec2& q, double length_m,
                               std::size_t from, std::size_t* matched = nullptr) {
  std::vector<Vec2> out;
  if (guide.empty()) return out;
  if (guide.size() == 1) return {guide[0]};
  const auto [i0, u0] = NearestOnGuide(guide, q, from);
  if (matched != nullptr) *matched = i0;
  Vec2 cur = guide[i0] + u0 * (guide[i0 + 1] - guide[i0]);
  out.push_back(cur);
  double left = length_m;
  for (std::size_t i = i0 + 1; i < guide.size(); ++i) {
    const double l = (guide[i] - cur).norm();
    if (l >= left) {
      if (l > 0.0) out.push_back(cur + (guide[i] - cur) * (left / l));
      return out;
    }
    left -= l;
    cur = guide[i];
    out.push_back(cur);
  }
  return out;
}

bool WindowsIntersect(const map::CellWindow& a, const map::CellWindow& b) {
  return !a.Empty() && !b.Empty() && a.x_min < b.x_max && b.x_min < a.x_max && a.y_min < b.y_max &&
         b.y_min < a.y_max;
}

}  // namespace

const char* ToString(ReplanReason reason) {
  switch (reason) {
    case ReplanReason::kFirstPlan:
      return "first_plan";
    case ReplanReason::kNewData:
      return "new_data";
    case ReplanReason::kTrajectoryUnsafe:
      return "trajectory_unsafe";
    case ReplanReason::kGoalChanged:
      return "goal_changed";
    case ReplanReason::kPeriodElapsed:
      return "period_elapsed";
  }
  return "?";
}

const char* ToString(AgentMode mode) {
  switch (mode) {
    case AgentMode::kFlying:
      return "flying";
    case AgentMode::kHover:
      return "hover";
    case AgentMode::kWaiting:
      return "waiting";
    case AgentMode::kDone:
      return "done";
  }
  return "?";
}

/// Everything an Agent owns; on the heap so that the distance field's captured pointer survives
/// moves of the Agent.
struct Agent::State {
  AgentOptions options;
  AgentMission mission;
  plan::SafetyOptions safety;  // options.safety with the agent's velocity thresholds
  plan::GuideOptions guide_opts;
  plan::TrajectoryOptions traj_opts;
  double flight_z = 1.5;
  std::vector<std::string> region_ids;    // graph order (the structural layer's region index)
  std::vector<core::Polygon> step_polys;  // per mission step, world frame
  map::StructuralLayer structural;
  map::CostGrid struct_cost;  // C_struct + the walls' inflation, saturated
  std::shared_ptr<const map::Grid2D<float>> wall_dist;  // to the nearest wall cell's edge, m
  double floor_z = 0.0;                                 // wall_dist extruded floor_z..ceiling_z
  double ceiling_z = 0.0;
  std::vector<plan::GuideCrossing> crossings;           // the floor's portals, world frame
  std::optional<map::DynamicMapUpdater> updater;
  std::optional<map::LocalMap3D> local;
  plan::AStarPlanner astar;  // the guide's A*, buffers kept between replans
  std::optional<map::RegionStateTracker> tracker;
  map::CostGrid cplan;
  plan::DistanceField field;

  // Dynamic state.
  double last_t = -kInf;
  bool first_step = true;
  int last_target = -1;
  plan::GoalKind last_kind = plan::GoalKind::kTask;
  std::vector<Vec2> guide;
  double guide_t = -kInf;            // when the guide was planned
  double guide_cost_per_m = 0.0;     // mean C_plan of the guide ahead when it was planned
  bool guide_for_target = false;     // the guide leads to the current target's goal
  std::size_t guide_from = 0;        // guide segment the UAV has reached (progress, monotone)
  std::vector<Vec3> reference;
  plan::MincoS3 traj;
  double traj_t0 = 0.0;
  bool have_traj = false;
  double last_replan_t = -kInf;
  bool hovering = false;
  bool hover_latched = false;  // the hover_min_s rule applies to the current hover
  double hover_since = 0.0;
  Vec3 hover_p = Vec3::Zero();
  double yaw = 0.0;
  std::map<int, std::pair<double, Vec2>> neighbours;  // uav -> (t received, position)
  double c_front = 0.0;
  plan::VelocityLimits limits;

  // The field of the optimiser and the safety check: the nearer of the walls (2D, extruded
  // between floor and ceiling) and the local 3D map's obstacles, minus the UAV radius (so 0 is
  // contact).
  plan::DistanceSample SampleField(const Vec3& p) const {
    plan::DistanceSample d = plan::SampleExtrudedDistance(*wall_dist, floor_z, ceiling_z, p);
    Eigen::Vector3d g3;
    const double d3 = local->Distance(p, &g3);
    if (d3 < d.distance_m) d = {d3, g3};
    d.distance_m -= options.local_map.uav_radius_m;
    return d;
  }

  // Mean C_plan per metre of `path` (+infinity when blocked or shorter than a cell).
  double CostPerMetre(const std::vector<Vec2>& path) const {
    const double length = plan::PolylineLength(path);
    if (length < cplan.resolution_m()) return 0.0;
    const plan::PathCost c = plan::PolylineCost(cplan, path, options.plan_cost.c_lethal);
    return c.clear ? c.cost / length : kInf;
  }

  void StartHover(const Vec3& p, double t, bool latch) {
    if (!hovering) {
      hovering = true;
      hover_since = t;
      hover_p = p;
    }
    hover_latched = hover_latched || latch;
    have_traj = false;
    traj = plan::MincoS3();
  }

  // Goal cell of mission step `step`: the task point's cell when non-lethal in C_plan, else the
  // nearest non-lethal cell inside the region within goal.task_search_radius_m (then smaller
  // index). nullopt when none.
  std::optional<map::Cell> TaskGoal(int step) const {
    const map::GridGeometry& g = cplan.geometry();
    const double lethal = options.plan_cost.c_lethal;
    const Vec2 tp = tracker->TaskPoint(step);
    const map::Cell c = g.WorldToCell(tp);
    if (g.InBounds(c) && cplan.at(c) < lethal) return c;
    const double r = options.goal.task_search_radius_m;
    const map::CellWindow w = g.WindowOf(tp - Vec2(r, r), tp + Vec2(r, r));
    std::optional<map::Cell> best;
    double best_d = kInf;
    for (int y = w.y_min; y < w.y_max; ++y) {
      for (int x = w.x_min; x < w.x_max; ++x) {
        if (cplan.at(x, y) >= lethal) continue;
        const Vec2 centre = g.CellCenter({x, y});
        const double d = (centre - tp).norm();
        if (d > r || d >= best_d - 1e-9) continue;
        if (!core::PolygonContains(step_polys[static_cast<std::size_t>(step)], centre)) continue;
        best_d = d;
        best = map::Cell{x, y};
      }
    }
    return best;
  }

  // A* start: the UAV's cell, or, when only the walls' inflation makes it lethal (the UAV drifted
  // close to a wall), the nearest non-lethal cell within r_ins + 2 cells.
  std::optional<map::Cell> StartCell(const Vec2& p, std::string* why) const {
    const map::GridGeometry& g = cplan.geometry();
    const double lethal = options.plan_cost.c_lethal;
    const map::Cell c = g.WorldToCell(p);
    if (!g.InBounds(c)) {
      *why = "start " + Pt(p) + " is outside the map of floor " + mission.floor;
      return std::nullopt;
    }
    if (cplan.at(c) < lethal) return c;
    if (structural.cost.at(c) >= lethal) {
      *why = "start " + Pt(p) + " is in a wall or outside every region (cell (" +
             std::to_string(c.x) + ", " + std::to_string(c.y) + "))";
      return std::nullopt;
    }
    const int r = static_cast<int>(std::ceil(options.dynamic_layer.r_ins_m / g.resolution_m)) + 2;
    std::optional<map::Cell> best;
    double best_d = kInf;
    for (int y = c.y - r; y <= c.y + r; ++y) {
      for (int x = c.x - r; x <= c.x + r; ++x) {
        const map::Cell q{x, y};
        if (!g.InBounds(q) || cplan.at(q) >= lethal) continue;
        const double d = (g.CellCenter(q) - p).norm();
        if (d < best_d - 1e-9) {
          best_d = d;
          best = q;
        }
      }
    }
    if (!best) {
      *why = "start " + Pt(p) + " is lethal in C_plan (an obstacle or a wall within r_ins) and "
             "no free cell is near";
    }
    return best;
  }

  void UpdatePlanCost(const map::CellWindow& window) {
    const map::CellWindow w = cplan.geometry().Clip(window);
    if (w.Empty()) return;
    const map::CostGrid& dyn = updater->layer().dyn();
    // map::PlanCost (docs/method.md sec. 4) cell by cell, written out here on row pointers so the
    // loop over the window (about 10^5 cells per update) is inlined; the same operations in the
    // same order, so the same bits (agent_test checks against map::PlanCost).
    const map::PlanCostOptions& pc = options.plan_cost;
    const double lethal = pc.c_lethal;
    const int n = w.x_max - w.x_min;
    for (int y = w.y_min; y < w.y_max; ++y) {
      const float* cs = &struct_cost.at(w.x_min, y);
      const float* cd = &dyn.at(w.x_min, y);
      float* out = &cplan.at(w.x_min, y);
      for (int i = 0; i < n; ++i) {
        const double a = cs[i];
        const double b = cd[i];
        out[i] = static_cast<float>(a >= lethal || b >= lethal
                                        ? lethal
                                        : std::min(pc.w_s * a + pc.w_d * b + pc.c_n, lethal));
      }
    }
  }
};

Agent::Agent(std::unique_ptr<State> state) : s_(std::move(state)) {}
Agent::Agent(Agent&&) noexcept = default;
Agent& Agent::operator=(Agent&&) noexcept = default;
Agent::~Agent() = default;

double Agent::flight_height_m() const { return s_->flight_z; }
const map::CostGrid& Agent::structural_cost() const { return s_->struct_cost; }
const map::CostGrid& Agent::plan_cost() const { return s_->cplan; }
const map::DynamicMapUpdater& Agent::dynamic_map() const { return *s_->updater; }
const map::RegionStateTracker& Agent::tracker() const { return *s_->tracker; }

core::Result<Agent> Agent::Create(const graph::RegionGraph& graph,
                                  const core::Pose2& T_world_sketch, const AgentMission& mission,
                                  const AgentOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  if (mission.num_uavs < 1) {
    return core::BadInput("mission.num_uavs = " + std::to_string(mission.num_uavs) +
                          ": must be >= 1");
  }
  if (mission.uav < 0 || mission.uav >= mission.num_uavs) {
    return core::BadInput("mission.uav = " + std::to_string(mission.uav) + ": must be in [0, " +
                          std::to_string(mission.num_uavs) + ")");
  }
  if (graph.floors.empty()) return core::BadInput("graph: has no floor");
  if (mission.sequence.empty()) return core::BadInput("mission.sequence: must not be empty");
  auto s = std::make_unique<State>();
  s->options = options;
  s->mission = mission;
  if (s->mission.floor.empty()) s->mission.floor = graph.floors.front().id;
  const graph::Floor* floor = graph.FindFloor(s->mission.floor);
  if (floor == nullptr) {
    std::string ids;
    for (const graph::Floor& f : graph.floors) ids += (ids.empty() ? "" : ", ") + f.id;
    return core::BadInput("mission.floor = \"" + s->mission.floor + "\": no such floor; floors are " +
                          ids);
  }
  for (std::size_t k = 0; k < mission.sequence.size(); ++k) {
    const graph::Region* r = graph.FindRegion(mission.sequence[k]);
    if (r == nullptr || r->floor != s->mission.floor) {
      std::string ids;
      for (const graph::Region& q : graph.regions) {
        if (q.floor == s->mission.floor) ids += (ids.empty() ? "" : ", ") + q.id;
      }
      return core::BadInput("mission.sequence[" + std::to_string(k) + "] = \"" +
                            mission.sequence[k] + "\": no such region on floor " +
                            s->mission.floor + "; regions are " + ids);
    }
  }
  s->flight_z = floor->elevation_m + floor->flight_height_m;
  s->safety = options.safety;
  s->safety.velocity = options.velocity;
  s->guide_opts.astar = options.astar;
  // Every C_plan cell is float(w_s C_struct + w_d C_dyn + c_n) with both layers >= 0, so none is
  // below float(c_n) (rounding to float is monotone): a floor of the cell costs that spares A*
  // its scan of the grid for the minimum. Where some cell costs just c_n (free space away from
  // everything) the heuristic, and so the search, is the same as with the scan.
  if (s->guide_opts.astar.cost_lower_bound < 0.0 && options.plan_cost.c_n > 0.0) {
    s->guide_opts.astar.cost_lower_bound =
        static_cast<double>(static_cast<float>(options.plan_cost.c_n));
  }
  s->guide_opts.prune = options.prune;
  s->guide_opts.smooth = options.smooth;
  s->traj_opts.waypoint_spacing_m = options.waypoint_spacing_m;
  s->traj_opts.optimizer = options.optimizer;
  s->traj_opts.safety = s->safety;
  for (const graph::Region& r : graph.regions) s->region_ids.push_back(r.id);

  SKETCHNAV_ASSIGN_OR_RETURN(
      s->structural,
      map::BuildStructuralLayer(graph, s->mission.floor, T_world_sketch, options.structural));
  const map::GridGeometry& geo = s->structural.cost.geometry();
  const double lethal = options.plan_cost.c_lethal;

  // The walls' inflation, computed once: nav2's inflation layer over the static map.
  auto wall_dist = std::make_shared<map::Grid2D<float>>(
      plan::LethalDistance(s->structural.cost, lethal));
  s->struct_cost = map::CostGrid(geo, 0.0f);
  const double r_ins = options.dynamic_layer.r_ins_m;
  for (std::size_t i = 0; i < s->struct_cost.size(); ++i) {
    const double c0 = s->structural.cost[i];
    const double d = (*wall_dist)[i];
    double c = lethal;
    if (c0 < lethal && d >= r_ins) {
      c = c0 + (d <= options.wall_r_inf_m
                    ? options.wall_beta * std::exp(-options.wall_alpha * (d - r_ins))
                    : 0.0);
    }
    s->struct_cost[i] = static_cast<float>(std::min(c, lethal));
  }
  s->wall_dist = wall_dist;
  // plan::MakeExtrudedDistanceField's field, sampled in place by SampleField.
  s->floor_z = floor->elevation_m;
  s->ceiling_z = floor->elevation_m + floor->ceiling_m;
  SKETCHNAV_CHECK(s->floor_z < s->ceiling_z);
  for (const graph::Portal& portal : graph.portals) {
    if (portal.kind == graph::PortalKind::kStair || portal.kind == graph::PortalKind::kElevator ||
        portal.kind == graph::PortalKind::kShaft) {
      continue;
    }
    const graph::Region* a = graph.FindRegion(portal.a);
    const graph::Region* b = graph.FindRegion(portal.b);
    if (a == nullptr || b == nullptr || a->floor != s->mission.floor ||
        b->floor != s->mission.floor) {
      continue;
    }
    s->crossings.push_back({portal.id, T_world_sketch * portal.p0, T_world_sketch * portal.p1});
  }

  map::DynamicUpdateOptions du = options.dynamic_update;
  du.flight_height_m = s->flight_z;
  SKETCHNAV_ASSIGN_OR_RETURN(auto updater,
                             map::DynamicMapUpdater::Create(geo, options.dynamic_layer, du));
  s->updater.emplace(std::move(updater));
  SKETCHNAV_ASSIGN_OR_RETURN(auto local, map::LocalMap3D::Create(options.local_map));
  s->local.emplace(std::move(local));

  std::vector<Vec2> task_points;
  for (const std::string& id : mission.sequence) {
    const graph::Region* r = graph.FindRegion(id);
    task_points.push_back(T_world_sketch * r->task_point);
    core::Polygon poly;
    for (const Vec2& p : r->polygon.outer) poly.outer.push_back(T_world_sketch * p);
    for (const core::Ring& h : r->polygon.holes) {
      core::Ring ring;
      for (const Vec2& p : h) ring.push_back(T_world_sketch * p);
      poly.holes.push_back(ring);
    }
    s->step_polys.push_back(std::move(poly));
  }
  SKETCHNAV_ASSIGN_OR_RETURN(auto tracker,
                             map::RegionStateTracker::Create(mission.sequence, task_points,
                                                             mission.num_uavs,
                                                             options.region_state));
  s->tracker.emplace(std::move(tracker));
  s->cplan = map::CostGrid(geo, 0.0f);
  s->UpdatePlanCost(geo.Full());
  const State* raw = s.get();
  s->field = [raw](const Vec3& p) { return raw->SampleField(p); };
  return Agent(std::move(s));
}

core::Result<AgentOutputs> Agent::Step(const AgentInputs& in) {
  State& s = *s_;
  const AgentOptions& o = s.options;
  // ---- Inputs.
  if (!(std::abs(in.t_s) <= kMaxInputTimeS)) {
    return core::BadInput("inputs.t_s = " + core::FormatNumber(in.t_s) +
                          ": must be finite, at most 1e9 s in magnitude");
  }
  if (in.t_s < s.last_t) {
    return core::BadInput("inputs.t_s = " + core::FormatNumber(in.t_s) +
                          ": goes back in time (last step at " + core::FormatNumber(s.last_t) +
                          ")");
  }
  if (!Finite(in.odometry.p_m) || !Finite(in.odometry.v_mps) || !Finite(in.odometry.a_mps2) ||
      !std::isfinite(in.odometry.yaw_rad)) {
    return core::BadInput("inputs.odometry: must be finite");
  }
  // Finite but beyond any UAV: such values would overflow the trajectory arithmetic.
  if (!Within(in.odometry.p_m, kMaxInputPositionM) ||
      !Within(in.odometry.v_mps, kMaxInputSpeedMps) ||
      !Within(in.odometry.a_mps2, kMaxInputAccelerationMps2) ||
      !(std::abs(in.odometry.yaw_rad) <= kMaxInputPositionM)) {
    return core::BadInput(
        "inputs.odometry: beyond the bounds of a UAV's state (|x|, |y|, |z| and |yaw| <= 1e6, "
        "speeds <= 1e3 m/s, accelerations <= 1e4 m/s^2 per axis)");
  }
  if (in.cloud && !Within(in.cloud->origin_m, kMaxInputPositionM)) {
    return core::BadInput("inputs.cloud.origin_m: must be finite, within 1e6 m per axis");
  }
  for (std::size_t i = 0; i < in.messages.size(); ++i) {
    const NeighbourMessage& m = in.messages[i];
    if (m.uav < 0 || m.uav >= s.mission.num_uavs || m.uav == s.mission.uav) {
      return core::BadInput("inputs.messages[" + std::to_string(i) + "].uav = " +
                            std::to_string(m.uav) + ": must be another UAV of the team [0, " +
                            std::to_string(s.mission.num_uavs) + ")");
    }
    if (m.position_m && !Within(*m.position_m, kMaxInputPositionM)) {
      return core::BadInput("inputs.messages[" + std::to_string(i) +
                            "].position_m: must be finite, within 1e6 m per axis");
    }
  }
  const double t = in.t_s;
  const Vec3 p3 = in.odometry.p_m;
  const Vec2 p2 = p3.head<2>();
  if (s.first_step) s.yaw = in.odometry.yaw_rad;

  AgentOutputs out;
  AgentTrace& tr = out.trace;

  // ---- 1. Messages (radio up only), then the map update (docs/method.md sec. 2).
  const map::MissionState before = s.tracker->state();
  if (in.radio_up) {
    for (std::size_t i = 0; i < in.messages.size(); ++i) {
      const NeighbourMessage& m = in.messages[i];
      if (m.position_m) s.neighbours[m.uav] = {t, *m.position_m};
      if (m.mission_state) {
        core::Status st = s.tracker->Merge(*m.mission_state, t);
        if (!st.ok()) {
          return core::Status(st.code(), "inputs.messages[" + std::to_string(i) +
                                             "].mission_state: " + st.message());
        }
      }
    }
  }
  map::DynamicObservation obs;
  obs.t_s = t;
  obs.sensor_origin_m = in.cloud ? in.cloud->origin_m : p3;
  // The cloud is read in place (both map updates skip points that are not finite).
  if (in.cloud) obs.points_view = &in.cloud->points_m;
  if (in.radio_up) {
    for (const auto& [uav, tp] : s.neighbours) {
      if (t - tp.first <= o.neighbour_timeout_s) obs.neighbours_m.push_back(tp.second);
    }
  }
  SKETCHNAV_ASSIGN_OR_RETURN(tr.map_update, s.updater->Update(obs));
  // C_plan changes only where C_dyn may have changed: the rows the layer wrote.
  for (const map::CellWindow& row : s.updater->layer().written_rows()) s.UpdatePlanCost(row);
  if (in.cloud) {
    s.local->Clear();  // before Recenter, which then has nothing to carry over
    s.local->Recenter(p3);
    s.local->InsertPoints(in.cloud->points_m);
    s.local->UpdateDistanceField();
  }

  // ---- 2. Region states (docs/method.md sec. 3).
  const map::GridGeometry& geo = s.cplan.geometry();
  const map::Cell here = geo.WorldToCell(p2);
  if (geo.InBounds(here) && s.structural.region.at(here) >= 0) {
    tr.current_region = s.region_ids[static_cast<std::size_t>(s.structural.region.at(here))];
  }
  SKETCHNAV_ASSIGN_OR_RETURN(bool changed,
                             s.tracker->Update(s.mission.uav, p2, tr.current_region, t));
  (void)changed;
  const int num_steps = static_cast<int>(s.tracker->state().steps.size());
  int target = s.tracker->TargetStep(s.mission.uav);
  if (target < num_steps) {
    tr.comm = s.tracker->ResolveCommWait(s.mission.uav, t);
    if (tr.comm == map::CommDecision::kContinue) target = s.tracker->TargetStep(s.mission.uav);
  }
  out.region_states = s.tracker->state();
  out.region_states_changed = !(out.region_states == before);
  tr.target_step = target;
  out.mission_done = target >= num_steps;

  auto finish = [&](AgentMode mode, std::string reason) -> AgentOutputs {
    tr.mode = mode;
    tr.reason = std::move(reason);
    tr.c_front = s.c_front;
    tr.limits = s.limits;
    out.hover = mode != AgentMode::kFlying;
    out.guide_m = s.guide;
    out.reference_m = s.reference;
    if (mode == AgentMode::kFlying) {
      out.trajectory = s.traj;
      out.trajectory_t0_s = s.traj_t0;
      const double tl = t - s.traj_t0;
      out.command.p_m = s.traj.Evaluate(tl, 0);
      out.command.v_mps = s.traj.Evaluate(tl, 1);
      out.command.a_mps2 = s.traj.Evaluate(tl, 2);
      out.velocity_ratio = s.limits.gamma;
    } else {
      out.command.p_m = s.hover_p;
      out.velocity_ratio = 0.0;
    }
    const Vec2 v2 = out.command.v_mps.head<2>();
    if (v2.norm() >= o.yaw_min_speed_mps && v2.norm() > 0.0) s.yaw = std::atan2(v2.y(), v2.x());
    out.command.yaw_rad = s.yaw;
    s.last_t = t;
    s.first_step = false;
    return out;
  };

  if (out.mission_done) {
    tr.target_step = num_steps;
    s.StartHover(p3, t, false);
    return finish(AgentMode::kDone, "mission complete: every step completed or skipped");
  }
  tr.target_region = s.mission.sequence[static_cast<std::size_t>(target)];
  if (tr.comm == map::CommDecision::kWait) {
    s.StartHover(p3, t, false);
    s.guide.clear();
    s.reference.clear();
    return finish(AgentMode::kWaiting,
                  "visited " + tr.target_region + "; waiting for the team (last message " +
                      core::FormatNumber(t - s.tracker->last_message_s()) + " s ago, max_comm_wait " +
                      core::FormatNumber(o.region_state.max_comm_wait_s) + " s)");
  }

  // ---- 3. Goal of the active region (docs/method.md sec. 4). The guide always ends at the task
  // location: planned from outside, it enters the region through the portal A* finds cheapest
  // (the entrance), so the UAV does not stop in the door as it would with the entrance as goal.
  const bool inside =
      core::PolygonContains(s.step_polys[static_cast<std::size_t>(target)], p2);
  tr.goal_kind = inside ? plan::GoalKind::kTask : plan::GoalKind::kEntrance;
  const std::optional<map::Cell> goal_cell = s.TaskGoal(target);
  Vec2 goal_m = Vec2::Zero();
  if (goal_cell) {
    const Vec2 tp = s.tracker->TaskPoint(target);
    goal_m = geo.WorldToCell(tp) == *goal_cell ? tp : geo.CellCenter(*goal_cell);
    tr.goal_m = goal_m;
  }
  const bool goal_changed = target != s.last_target;
  s.last_target = target;
  s.last_kind = tr.goal_kind;

  // ---- 4. Replanning decision.
  const bool hover_hold = s.hovering && s.hover_latched && t - s.hover_since < o.hover_min_s;
  std::vector<ReplanReason>& why = tr.replan_reasons;
  if (!s.have_traj) why.push_back(ReplanReason::kFirstPlan);
  const map::DynamicUpdateStats& mu = tr.map_update;
  bool new_data = false;
  if (mu.cells_marked + mu.cells_cleared + mu.cells_decayed > 0 && !s.guide.empty()) {
    const std::vector<Vec2> ahead =
        LocalSegment(s.guide, p2, o.velocity.lookahead_m + o.horizon_m, s.guide_from);
    core::Box2 box;
    for (const Vec2& q : ahead) box.Extend(q);
    const Vec2 m(o.new_data_margin_m, o.new_data_margin_m);
    if (WindowsIntersect(geo.WindowOf(box.min - m, box.max + m), mu.cost_window)) {
      const double c = s.CostPerMetre(ahead);
      new_data = c > (1.0 + o.new_data_cost_increase) * s.guide_cost_per_m;
    }
  }
  if (new_data) why.push_back(ReplanReason::kNewData);
  if (s.have_traj && in.cloud) {
    SKETCHNAV_ASSIGN_OR_RETURN(plan::SafetyCheckResult check,
                               plan::CheckTrajectoryClearance(s.traj, s.field, s.safety,
                                                              s.c_front));
    tr.safety_checked = true;
    tr.safety_verdict = check.verdict;
    tr.safety_action = check.action;
    tr.min_clearance_m = check.min_clearance_m;
    tr.safety_samples += check.samples;
    if (!check.accepted()) why.push_back(ReplanReason::kTrajectoryUnsafe);
  }
  if (goal_changed) why.push_back(ReplanReason::kGoalChanged);
  if (t - s.last_replan_t >= o.replan_period_s) why.push_back(ReplanReason::kPeriodElapsed);

  if (hover_hold) {
    tr.replan_reasons.clear();
    return finish(AgentMode::kHover, "holding the hover for hover_min_s (" +
                                         core::FormatNumber(o.hover_min_s) + " s) since t = " +
                                         core::FormatNumber(s.hover_since) + " s");
  }
  if (why.empty()) {
    if (s.have_traj) return finish(AgentMode::kFlying, "tracking the trajectory");
    return finish(AgentMode::kHover, "hovering");
  }

  // ---- 5. Replan: guide, forward risk, limits, local segment, optimisation, safety.
  tr.replanned = true;
  s.last_replan_t = t;
  auto hover = [&](bool latch, std::string reason) {
    s.StartHover(p3, t, latch);
    s.reference.clear();
    return finish(AgentMode::kHover, std::move(reason));
  };
  if (!goal_cell) {
    s.guide.clear();
    return hover(false, "region " + tr.target_region + ": no free cell at its task point " +
                            Pt(s.tracker->TaskPoint(target)) + " within " +
                            core::FormatNumber(o.goal.task_search_radius_m) + " m");
  }
  // Planning start: on the active trajectory when tracking well, else the measured state.
  plan::BoundaryState head;
  head.p_m = p3;
  head.v_mps = in.odometry.v_mps;
  head.a_mps2 = in.odometry.a_mps2;
  if (s.have_traj) {
    const double tl = t - s.traj_t0;
    const Vec3 pt = s.traj.Evaluate(tl, 0);
    if ((pt - p3).norm() <= o.max_tracking_error_m) {
      head.p_m = pt;
      head.v_mps = s.traj.Evaluate(tl, 1);
      head.a_mps2 = s.traj.Evaluate(tl, 2);
    }
  }
  const Vec2 start2 = head.p_m.head<2>();

  // The guide (docs/method.md sec. 4) by plan::PlanGuide: A*, pruning, smoothing through the portal
  // crossings. Replanned when due or when something invalidated it; otherwise the local
  // trajectory is re-optimised on the current guide.
  const bool guide_due = s.guide.empty() || !s.have_traj || goal_changed || new_data ||
                         !s.guide_for_target || t - s.guide_t >= o.guide_period_s ||
                         std::find(why.begin(), why.end(), ReplanReason::kTrajectoryUnsafe) !=
                             why.end();
  if (guide_due) {
    tr.guide_replanned = true;
    std::string start_why;
    const std::optional<map::Cell> start_cell = s.StartCell(start2, &start_why);
    if (!start_cell) {
      s.guide.clear();
      tr.guide_termination = plan::GuideTermination::kStartBlocked;
      return hover(false, start_why);
    }
    const bool shifted = geo.WorldToCell(start2) != *start_cell;
    const Vec2 from = shifted ? geo.CellCenter(*start_cell) : start2;
    SKETCHNAV_ASSIGN_OR_RETURN(
        plan::GuideResult g,
        plan::PlanGuide(s.cplan, from, goal_m, s.crossings, s.guide_opts, &s.astar));
    tr.guide_termination = g.termination;
    tr.astar_expansions = g.expansions;
    tr.astar_cost = g.astar_cost;
    if (!g.found()) {
      s.guide.clear();
      s.guide_for_target = false;
      const std::string what =
          g.termination == plan::GuideTermination::kUnreachable ? " unreachable from " : " from ";
      return hover(false, "region " + tr.target_region + what + Pt(start2) + ": " + g.message);
    }
    s.guide = std::move(g.guide_m);
    if (shifted) s.guide.insert(s.guide.begin(), start2);
    s.guide_t = t;
    s.guide_from = 0;
    s.guide_for_target = true;
    s.guide_cost_per_m =
        s.CostPerMetre(LocalSegment(s.guide, start2, o.velocity.lookahead_m + o.horizon_m, 0));
  }

  // Forward risk -> adaptive limits and the hover condition (docs/method.md sec. 5), on the guide
  // ahead (from the segment the UAV has reached).
  const std::size_t from = std::min(s.guide_from, s.guide.size() - 1);
  const std::vector<Vec2> guide_ahead(s.guide.begin() + static_cast<std::ptrdiff_t>(from),
                                      s.guide.end());
  SKETCHNAV_ASSIGN_OR_RETURN(plan::ForwardRisk risk,
                             plan::ForwardCost(s.updater->layer().dyn(), guide_ahead, start2,
                                               o.velocity));
  s.c_front = risk.c_front;
  s.limits = plan::AdaptLimits(risk.c_front, o.velocity);
  if (s.limits.hover) {
    return hover(true, "forward risk C_front = " + core::FormatNumber(risk.c_front) +
                           " >= C_stop = " + core::FormatNumber(o.velocity.c_stop) + " at " +
                           Pt(risk.worst_m));
  }

  // The local guide segment lifted to flight height -> optimised MINCO (docs/method.md sec. 6).
  const std::vector<Vec2> segment =
      LocalSegment(s.guide, start2, o.horizon_m, s.guide_from, &s.guide_from);
  if (segment.size() < 2 || plan::PolylineLength(segment) < 0.5 * geo.resolution_m) {
    // At the goal already: hold here until the visit rule or the team moves the target on.
    return hover(false, "at the goal of " + tr.target_region);
  }
  plan::BoundaryState tail;
  tail.p_m = Vec3(segment.back().x(), segment.back().y(), s.flight_z);
  SKETCHNAV_ASSIGN_OR_RETURN(plan::TrajectoryResult planned,
                             plan::PlanTrajectory(segment, s.flight_z, head, tail, s.field,
                                                  s.limits, s.c_front, s.traj_opts));
  s.reference.clear();
  s.reference.push_back(head.p_m);
  for (Eigen::Index k = 0; k < planned.reference.cols(); ++k) {
    s.reference.push_back(planned.reference.col(k));
  }
  s.reference.push_back(tail.p_m);
  const plan::OptimizerResult& opt = planned.optimizer;
  tr.optimized = true;
  tr.optimizer_termination = opt.termination;
  tr.optimizer_iterations = opt.iterations;
  tr.optimizer_evaluations = opt.evaluations;
  tr.optimizer_costs = opt.final;
  const plan::SafetyCheckResult& check = planned.safety;
  tr.safety_checked = true;
  tr.safety_verdict = check.verdict;
  tr.safety_action = check.action;
  tr.min_clearance_m = check.min_clearance_m;
  tr.safety_samples += check.samples;
  if (check.accepted()) {
    s.traj = opt.trajectory;
    s.traj_t0 = t;
    s.have_traj = true;
    s.hovering = false;
    s.hover_latched = false;
    return finish(AgentMode::kFlying, "published a trajectory: " + check.message);
  }
  // Rejected (docs/method.md sec. 6): replan next step, or hover on high forward risk. Until then
  // the UAV keeps the active trajectory if it is still safe (not unsafe on this step's map), else
  // holds where it is. The next replan plans a new guide.
  s.guide_for_target = false;
  const bool old_ok =
      s.have_traj && std::find(why.begin(), why.end(), ReplanReason::kTrajectoryUnsafe) == why.end();
  if (old_ok && check.action == plan::SafetyAction::kReplan) {
    return finish(AgentMode::kFlying,
                  "new trajectory rejected, keeping the active one: " + check.message);
  }
  return hover(check.action == plan::SafetyAction::kHover,
               std::string("trajectory rejected (") + plan::ToString(check.action) +
                   "): " + check.message);
}

}  // namespace sketchnav::agent
