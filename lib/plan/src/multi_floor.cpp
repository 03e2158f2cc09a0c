#include "sketchnav/plan/multi_floor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "sketchnav/core/check.hpp"
#include "sketchnav/core/internal/option_format.hpp"
#include "sketchnav/graph/query.hpp"

namespace sketchnav::plan {
namespace {

using core::internal::FieldMessage;
using core::internal::Num;

std::string PointText(const core::Vec2& p) { return "(" + Num(p.x()) + ", " + Num(p.y()) + ")"; }

const FloorMap* FindMap(const std::vector<FloorMap>& maps, const std::string& floor) {
  for (const FloorMap& m : maps) {
    if (m.floor == floor) return &m;
  }
  return nullptr;
}

std::string IdList(const std::vector<std::string>& ids) {
  std::string s;
  for (std::size_t i = 0; i < ids.size() && i < 30; ++i) s += (i ? ", " : "") + ids[i];
  if (ids.size() > 30) s += ", ...";
  return s;
}

bool Free(const FloorMap& m, const core::Vec2& p, double lethal) {
  const map::Cell c = m.c_plan.geometry().WorldToCell(p);
  return m.c_plan.InBounds(c) && m.c_plan.at(c) < lethal;
}

// The horizontal portals of `floor`, as crossings the guide keeps.
std::vector<GuideCrossing> FloorCrossings(const graph::RegionGraph& graph,
                                          const std::string& floor) {
  std::vector<GuideCrossing> out;
  for (const graph::Portal& p : graph.portals) {
    if (graph::IsVertical(p.kind)) continue;
    const graph::Region* a = graph.FindRegion(p.a);
    const bool on_floor = std::find(p.floors.begin(), p.floors.end(), floor) != p.floors.end() ||
                          (a != nullptr && a->floor == floor);
    if (on_floor) out.push_back({p.id, p.p0, p.p1});
  }
  return out;
}

// The point nearest to `target` (the target itself if free) free on every map of `maps`, among
// the cell centres of the first map within `radius_m`; ties by cell index.
std::optional<core::Vec2> NearestFree(const std::vector<const FloorMap*>& maps,
                                      const core::Vec2& target, double radius_m, double lethal,
                                      const core::Polygon* inside) {
  auto ok = [&](const core::Vec2& p) {
    for (const FloorMap* m : maps) {
      if (!Free(*m, p, lethal)) return false;
    }
    return inside == nullptr || core::PolygonContains(*inside, p);
  };
  if (ok(target)) return target;
  const map::GridGeometry& geo = maps.front()->c_plan.geometry();
  const core::Vec2 r(radius_m, radius_m);
  const map::CellWindow w = geo.WindowOf(target - r, target + r);
  std::optional<core::Vec2> best;
  double best_d = std::numeric_limits<double>::infinity();
  for (int y = w.y_min; y < w.y_max; ++y) {
    for (int x = w.x_min; x < w.x_max; ++x) {
      const core::Vec2 c = geo.CellCenter({x, y});
      const double d = (c - target).norm();
      if (d > radius_m || !(d < best_d - 1e-9) || !ok(c)) continue;
      best = c;
      best_d = d;
    }
  }
  return best;
}

RoutePlan Fail(RoutePlan plan, RouteTermination t, std::string message) {
  plan.termination = t;
  plan.message = std::move(message);
  plan.legs.clear();
  return plan;
}

}  // namespace

core::Status RouteOptions::Validate() const {
  if (core::Status s = guide.Validate(); !s.ok()) return core::BadInput("guide." + s.message());
  if (core::Status s = goal.Validate(); !s.ok()) return core::BadInput("goal." + s.message());
  if (!(transition_search_radius_m >= 0.0) || !std::isfinite(transition_search_radius_m)) {
    return core::BadInput(FieldMessage("transition_search_radius_m", transition_search_radius_m,
                                       "must be >= 0 and finite"));
  }
  return core::Status::Ok();
}

const char* ToString(RouteTermination termination) {
  switch (termination) {
    case RouteTermination::kFound:
      return "found";
    case RouteTermination::kStartBlocked:
      return "start_blocked";
    case RouteTermination::kNoRoute:
      return "no_route";
    case RouteTermination::kNoGoal:
      return "no_goal";
    case RouteTermination::kNoTransition:
      return "no_transition";
    case RouteTermination::kUnreachable:
      return "unreachable";
  }
  return "?";
}

core::Result<graph::RegionGraph> GraphInWorld(const graph::RegionGraph& graph,
                                              const core::Pose3& T_world_sketch) {
  SKETCHNAV_ASSIGN_OR_RETURN(const core::Pose2 T, LevelPose2(T_world_sketch));
  graph::RegionGraph g = graph;
  const double dz = T_world_sketch.translation_m.z();
  for (graph::Floor& f : g.floors) f.elevation_m += dz;
  for (graph::Region& r : g.regions) {
    for (core::Vec2& p : r.polygon.outer) p = T * p;
    for (core::Ring& hole : r.polygon.holes) {
      for (core::Vec2& p : hole) p = T * p;
    }
    r.task_point = T * r.task_point;
  }
  for (graph::Portal& p : g.portals) {
    p.p0 = T * p.p0;
    p.p1 = T * p.p1;
  }
  for (graph::Wall& w : g.walls) {
    for (core::Vec2& p : w.points) p = T * p;
  }
  return g;
}

core::Result<RoutePlan> PlanRoute(const graph::RegionGraph& graph_in,
                                  const std::vector<FloorMap>& maps, const core::Vec2& start_m,
                                  const std::string& start_floor, const std::string& goal_region,
                                  const RouteOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  // The maps say where the graph lies in the world; plan on the graph in that frame.
  const core::Pose3 T_world_sketch =
      maps.empty() ? core::Pose3::Identity() : maps.front().T_world_sketch;
  for (const FloorMap& m : maps) {
    if (m.T_world_sketch.Matrix() != T_world_sketch.Matrix()) {
      return core::BadInput("maps: floor " + m.floor +
                            " is placed by another T_world_sketch than floor " +
                            maps.front().floor);
    }
  }
  graph::RegionGraph world;
  const bool identity = T_world_sketch.Matrix() == Eigen::Matrix4d::Identity();
  if (!identity) {
    SKETCHNAV_ASSIGN_OR_RETURN(world, GraphInWorld(graph_in, T_world_sketch));
  }
  const graph::RegionGraph& graph = identity ? graph_in : world;
  if (!start_m.allFinite()) return core::BadInput("start " + PointText(start_m) + ": not finite");
  if (graph.FindFloor(start_floor) == nullptr) {
    std::vector<std::string> ids;
    for (const graph::Floor& f : graph.floors) ids.push_back(f.id);
    return core::BadInput("floor \"" + start_floor + "\": no such floor; floors are " +
                          IdList(ids));
  }
  const graph::Region* target = graph.FindRegion(goal_region);
  if (target == nullptr) {
    std::vector<std::string> ids;
    for (const graph::Region& r : graph.regions) ids.push_back(r.id);
    return core::BadInput("region \"" + goal_region + "\": no such region; regions are " +
                          IdList(ids));
  }
  auto map_of = [&maps](const std::string& floor) -> core::Result<const FloorMap*> {
    const FloorMap* m = FindMap(maps, floor);
    if (m == nullptr) return core::BadInput("floor " + floor + ": no map was given for it");
    return m;
  };
  const double lethal = options.guide.astar.c_lethal;
  RoutePlan plan;
  SKETCHNAV_ASSIGN_OR_RETURN(const FloorMap* start_map, map_of(start_floor));
  {
    const map::GridGeometry& geo = start_map->c_plan.geometry();
    const map::Cell c = geo.WorldToCell(start_m);
    if (!geo.InBounds(c)) {
      return Fail(plan, RouteTermination::kStartBlocked,
                  "start " + PointText(start_m) + " is outside the map of floor " + start_floor);
    }
    if (start_map->c_plan.at(c) >= lethal) {
      return Fail(plan, RouteTermination::kStartBlocked,
                  "start " + PointText(start_m) + " on floor " + start_floor +
                      " is in a wall or obstacle, or closer to one than the UAV's radius");
    }
  }
  // The start's region: the one containing it, else (a door gap) the nearest of its floor.
  const graph::GraphIndex index(graph);
  const graph::Region* here = index.RegionAt(start_m, start_floor);
  if (here == nullptr) {
    double best = std::numeric_limits<double>::infinity();
    for (const graph::Region& r : graph.regions) {
      if (r.floor != start_floor) continue;
      const double d = core::PolygonBoundaryDistance(r.polygon, start_m);
      if (d < best) {
        best = d;
        here = &r;
      }
    }
  }
  SKETCHNAV_CHECK(here != nullptr);  // the structural layer exists, so the floor has regions
  plan.start_region = here->id;
  const graph::RouteResult route = graph::ShortestRoute(graph, here->id, goal_region);
  if (!route.found) return Fail(plan, RouteTermination::kNoRoute, route.message);
  plan.regions = route.regions;
  plan.portals = route.portals;

  core::Vec2 cur = start_m;
  std::string floor = start_floor;
  // The route's regions, by index into graph.regions (for follow_route).
  std::vector<char> on_route(graph.regions.size(), 0);
  for (const std::string& id : route.regions) on_route[graph.RegionIndex(id)] = 1;
  auto add_guide = [&](const FloorMap& m, const core::Vec2& to) -> core::Result<bool> {
    map::CostGrid masked;
    const map::CostGrid* costs = &m.c_plan;
    if (options.follow_route) {
      masked = m.c_plan;
      const auto lethal_f = static_cast<float>(lethal);
      for (std::size_t i = 0; i < masked.size(); ++i) {
        const std::int32_t r = m.structural.region[i];
        if (r >= 0 && !on_route[static_cast<std::size_t>(r)]) masked[i] = lethal_f;
      }
      costs = &masked;
    }
    SKETCHNAV_ASSIGN_OR_RETURN(
        GuideResult g, PlanGuide(*costs, cur, to, FloorCrossings(graph, m.floor), options.guide));
    if (!g.found() && costs != &m.c_plan) {
      // The route's regions are blocked (an obstacle in a door): any way on the floor will do.
      SKETCHNAV_ASSIGN_OR_RETURN(
          g, PlanGuide(m.c_plan, cur, to, FloorCrossings(graph, m.floor), options.guide));
    }
    if (!g.found()) {
      plan = Fail(plan, RouteTermination::kUnreachable, "floor " + m.floor + ": " + g.message);
      return false;
    }
    RouteLeg leg;
    leg.kind = RouteLeg::Kind::kGuide;
    leg.floor = m.floor;
    leg.from_m = core::Vec3(cur.x(), cur.y(), m.flight_z_m);
    leg.to_m = core::Vec3(to.x(), to.y(), m.flight_z_m);
    plan.length_m += g.length_m;
    leg.guide = std::move(g);
    plan.legs.push_back(std::move(leg));
    return true;
  };

  for (std::size_t i = 0; i < route.portals.size(); ++i) {
    const graph::Portal* p = graph.FindPortal(route.portals[i]);
    SKETCHNAV_CHECK(p != nullptr);
    if (!graph::IsVertical(p->kind)) continue;
    const graph::Region* next = graph.FindRegion(route.regions[i + 1]);
    SKETCHNAV_CHECK(next != nullptr);
    if (next->floor == floor) continue;  // a vertical portal within one floor: nothing to join
    SKETCHNAV_ASSIGN_OR_RETURN(const FloorMap* a, map_of(floor));
    SKETCHNAV_ASSIGN_OR_RETURN(const FloorMap* b, map_of(next->floor));
    const std::optional<core::Vec2> tp =
        NearestFree({a, b}, p->Midpoint(), options.transition_search_radius_m, lethal, nullptr);
    if (!tp) {
      return Fail(plan, RouteTermination::kNoTransition,
                  "portal " + p->id + ": no point within " +
                      Num(options.transition_search_radius_m) + " m of its midpoint " +
                      PointText(p->Midpoint()) + " is free on both floors " + floor + " and " +
                      next->floor);
    }
    SKETCHNAV_ASSIGN_OR_RETURN(bool ok, add_guide(*a, *tp));
    if (!ok) return plan;
    RouteLeg v;
    v.kind = RouteLeg::Kind::kVertical;
    v.floor = floor;
    v.to_floor = next->floor;
    v.portal_id = p->id;
    v.from_m = core::Vec3(tp->x(), tp->y(), a->flight_z_m);
    v.to_m = core::Vec3(tp->x(), tp->y(), b->flight_z_m);
    plan.length_m += std::abs(b->flight_z_m - a->flight_z_m);
    plan.legs.push_back(v);
    cur = *tp;
    floor = next->floor;
  }

  // The last floor: goal selection in the goal region.
  SKETCHNAV_ASSIGN_OR_RETURN(const FloorMap* last, map_of(floor));
  GoalRegion gr;
  gr.id = target->id;
  gr.polygon = target->polygon;
  gr.task_point_m = target->task_point;
  std::vector<std::string> first;
  if (!route.portals.empty()) first.push_back(route.portals.back());
  for (const graph::Portal* p : index.PortalsOf(target->id)) {
    if (!graph::IsVertical(p->kind) && p->id != (first.empty() ? "" : first.front())) {
      first.push_back(p->id);
    }
  }
  for (const std::string& id : first) {
    const graph::Portal* p = graph.FindPortal(id);
    if (p != nullptr && !graph::IsVertical(p->kind)) gr.entrances.push_back({p->id, p->p0, p->p1});
  }
  SKETCHNAV_ASSIGN_OR_RETURN(plan.goal,
                             SelectGoal(last->c_plan, last->c_plan.geometry().WorldToCell(cur), gr,
                                        /*task_done=*/false, options.goal));
  if (!plan.goal.found) {
    return Fail(plan, RouteTermination::kNoGoal, plan.goal.reason);
  }
  core::Vec2 goal_m = plan.goal.point_m;
  if (plan.goal.kind == GoalKind::kTask &&
      plan.goal.cell == last->c_plan.geometry().WorldToCell(target->task_point)) {
    goal_m = target->task_point;
  } else if (plan.goal.kind == GoalKind::kEntrance && options.aim == RouteGoal::kTask) {
    const std::optional<core::Vec2> task = NearestFree(
        {last}, target->task_point, options.goal.task_search_radius_m, lethal, &target->polygon);
    if (!task) {
      return Fail(plan, RouteTermination::kNoGoal,
                  "region " + target->id + ": no free cell inside it within " +
                      Num(options.goal.task_search_radius_m) + " m of its task point " +
                      PointText(target->task_point));
    }
    goal_m = *task;
  }
  SKETCHNAV_ASSIGN_OR_RETURN(bool ok, add_guide(*last, goal_m));
  if (!ok) return plan;
  // The regions and portals the legs actually cross (they differ from the graph route when a floor
  // fell back to the whole floor); kept only if the walk ends in the goal region.
  {
    std::vector<std::string> regions = {plan.start_region};
    std::vector<std::string> portals;
    auto cross = [&](const std::string& id) {
      const graph::Portal* p = graph.FindPortal(id);
      if (p == nullptr) return;
      if (p->a == regions.back()) {
        regions.push_back(p->b);
      } else if (p->b == regions.back()) {
        regions.push_back(p->a);
      } else {
        return;  // a door grazed, not crossed from the current region
      }
      portals.push_back(id);
    };
    for (const RouteLeg& leg : plan.legs) {
      if (leg.kind == RouteLeg::Kind::kVertical) {
        cross(leg.portal_id);
      } else {
        for (const std::string& id : leg.guide.crossing_ids) cross(id);
      }
    }
    if (regions.back() == goal_region) {
      if (!portals.empty() && plan.goal.kind == GoalKind::kEntrance) {
        plan.goal.portal_id = portals.back();
      }
      plan.regions = std::move(regions);
      plan.portals = std::move(portals);
    }
  }
  plan.termination = RouteTermination::kFound;
  int guides = 0;
  for (const RouteLeg& leg : plan.legs) guides += leg.kind == RouteLeg::Kind::kGuide ? 1 : 0;
  plan.message = "route " + IdList(plan.regions) + ": " + std::to_string(plan.legs.size()) +
                 " legs (" + std::to_string(guides) + " guides), " +
                 Num(std::round(plan.length_m * 100) / 100) + " m";
  return plan;
}

MincoS3 RestToRestTrajectory(const core::Vec3& from_m, const core::Vec3& to_m, double v_max_mps,
                             double a_max_mps2) {
  SKETCHNAV_CHECK(v_max_mps > 0.0 && a_max_mps2 > 0.0);
  const double length = (to_m - from_m).norm();
  // Minimum-jerk rest to rest: peak speed 1.875 L / T, peak acceleration 10 / sqrt(3) L / T^2.
  const double t = std::max(
      {0.1, 1.875 * length / v_max_mps, std::sqrt(10.0 / std::sqrt(3.0) * length / a_max_mps2)});
  BoundaryState head, tail;
  head.p_m = from_m;
  tail.p_m = to_m;
  Eigen::VectorXd durations(1);
  durations << t;
  auto traj = MincoS3::Create(head, tail, Eigen::Matrix3Xd(3, 0), durations);
  SKETCHNAV_CHECK(traj.ok());
  return *std::move(traj);
}

}  // namespace sketchnav::plan
