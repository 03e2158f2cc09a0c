#include "sketchnav/plan/goal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "format.hpp"

namespace sketchnav::plan {
namespace {

using core::Vec2;
using internal::FieldMessage;
using internal::Num;

// Distances closer than this are ties (then the smaller cell index wins): exact comparisons of
// distances that are equal on paper would depend on rounding.
constexpr double kTieM = 1e-9;

std::string CellText(const map::Cell& c) {
  return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")";
}

std::string PointText(const Vec2& p) { return "(" + Num(p.x()) + ", " + Num(p.y()) + ")"; }

// Cells reachable from `start` under PlanAStar's rules: 8-connected, lethal cells never entered,
// a diagonal step only between two non-lethal orthogonal neighbours. 1 = reachable.
std::vector<std::uint8_t> Flood(const map::CostGrid& costs, const map::Cell& start, float lethal) {
  const int w = costs.width();
  const int h = costs.height();
  std::vector<std::uint8_t> reach(costs.size(), 0);
  auto free = [&](int x, int y) {
    return x >= 0 && y >= 0 && x < w && y < h &&
           costs[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                 static_cast<std::size_t>(x)] < lethal;
  };
  std::vector<std::int32_t> queue;
  queue.push_back(static_cast<std::int32_t>(costs.geometry().Index(start)));
  reach[queue.back()] = 1;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int ux = queue[head] % w;
    const int uy = queue[head] / w;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || !free(ux + dx, uy + dy)) continue;
        if (dx != 0 && dy != 0 && (!free(ux + dx, uy) || !free(ux, uy + dy))) continue;
        const std::int32_t v = (uy + dy) * w + (ux + dx);
        if (reach[v] != 0) continue;
        reach[v] = 1;
        queue.push_back(v);
      }
    }
  }
  return reach;
}

struct Candidate {
  bool found = false;
  map::Cell cell;
  std::string reason;  // why not, when !found
};

// The best valid cell on a portal segment: smallest cost, then nearest the midpoint, then index.
Candidate OnPortal(const map::CostGrid& costs, const std::vector<std::uint8_t>& reach,
                   const GoalPortal& portal, float lethal, double step_m) {
  const map::GridGeometry& geo = costs.geometry();
  const Vec2 mid = 0.5 * (portal.p0_m + portal.p1_m);
  const double len = (portal.p1_m - portal.p0_m).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / step_m)));
  Candidate best;
  double best_cost = 0.0;
  double best_dist = 0.0;
  std::size_t best_index = 0;
  int inside = 0;
  int non_lethal = 0;
  for (int j = 0; j <= n; ++j) {
    const Vec2 p = portal.p0_m + (portal.p1_m - portal.p0_m) * (static_cast<double>(j) / n);
    const map::Cell c = geo.WorldToCell(p);
    if (!geo.InBounds(c)) continue;
    ++inside;
    const std::size_t index = geo.Index(c);
    const double cost = costs[index];
    if (cost >= lethal) continue;
    ++non_lethal;
    if (reach[index] == 0) continue;
    const double dist = (geo.CellCenter(c) - mid).norm();
    const bool near_tie = std::abs(dist - best_dist) <= kTieM;
    const bool better = !best.found || cost < best_cost ||
                        (cost == best_cost &&
                         ((!near_tie && dist < best_dist) || (near_tie && index < best_index)));
    if (better) {
      best.found = true;
      best.cell = c;
      best_cost = cost;
      best_dist = dist;
      best_index = index;
    }
  }
  if (!best.found) {
    best.reason = "portal " + portal.id + ": " +
                  (inside == 0       ? std::string("outside the grid")
                   : non_lethal == 0 ? std::string("every cell on it is lethal")
                                     : std::string("not reachable from the start"));
  }
  return best;
}

// The task point's cell if valid, else the nearest valid cell inside the polygon within radius.
Candidate AtTask(const map::CostGrid& costs, const std::vector<std::uint8_t>& reach,
                 const GoalRegion& region, float lethal, double radius_m) {
  const map::GridGeometry& geo = costs.geometry();
  const Vec2 t = region.task_point_m;
  const map::Cell tc = geo.WorldToCell(t);
  Candidate out;
  std::string why;
  if (!geo.InBounds(tc)) {
    why = "its cell " + CellText(tc) + " is outside the grid";
  } else if (costs.at(tc) >= lethal) {
    why = "its cell " + CellText(tc) + " is lethal";
  } else if (reach[geo.Index(tc)] == 0) {
    why = "its cell " + CellText(tc) + " is not reachable from the start";
  } else {
    out.found = true;
    out.cell = tc;
    return out;
  }
  const map::CellWindow win =
      geo.WindowOf(t - Vec2(radius_m, radius_m), t + Vec2(radius_m, radius_m));
  double best_dist = std::numeric_limits<double>::infinity();
  for (int y = win.y_min; y < win.y_max; ++y) {
    for (int x = win.x_min; x < win.x_max; ++x) {  // row-major: ties go to the smaller index
      const map::Cell c{x, y};
      const std::size_t index = geo.Index(c);
      if (costs[index] >= lethal || reach[index] == 0) continue;
      const Vec2 centre = geo.CellCenter(c);
      const double dist = (centre - t).norm();
      // Row-major order: a later cell has a larger index, so it wins only when clearly nearer.
      if (dist > radius_m || dist >= best_dist - kTieM) continue;
      if (!core::PolygonContains(region.polygon, centre)) continue;
      best_dist = dist;
      out.found = true;
      out.cell = c;
    }
  }
  if (!out.found) {
    out.reason = "task point " + PointText(t) + ": " + why + " and no valid cell inside the " +
                 "region lies within " + Num(radius_m) + " m";
  }
  return out;
}

}  // namespace

core::Status GoalOptions::Validate() const {
  if (!(c_lethal > 0.0) || !std::isfinite(c_lethal)) {
    return core::BadInput(FieldMessage("c_lethal", c_lethal, "must be > 0 and finite"));
  }
  if (!(portal_sample_step_m > 0.0) || !std::isfinite(portal_sample_step_m)) {
    return core::BadInput(
        FieldMessage("portal_sample_step_m", portal_sample_step_m, "must be > 0 and finite"));
  }
  if (!(task_search_radius_m >= 0.0) || !std::isfinite(task_search_radius_m)) {
    return core::BadInput(
        FieldMessage("task_search_radius_m", task_search_radius_m, "must be >= 0 and finite"));
  }
  return core::Status::Ok();
}

const char* ToString(GoalKind kind) {
  switch (kind) {
    case GoalKind::kEntrance:
      return "entrance";
    case GoalKind::kTask:
      return "task";
    case GoalKind::kExit:
      return "exit";
  }
  return "unknown";
}

core::Result<GoalResult> SelectGoal(const map::CostGrid& costs, const map::Cell& start,
                                    const GoalRegion& region, bool task_done,
                                    const GoalOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  if (region.polygon.outer.size() < 3) {
    return core::BadInput("region " + region.id + ": polygon must have >= 3 outer vertices");
  }
  const map::GridGeometry& geo = costs.geometry();
  const float lethal = static_cast<float>(options.c_lethal);
  GoalResult result;
  const bool inside = core::PolygonContains(region.polygon, geo.CellCenter(start));
  result.kind = !inside ? GoalKind::kEntrance : (task_done ? GoalKind::kExit : GoalKind::kTask);
  const std::string what = std::string(ToString(result.kind)) + " of region " + region.id;
  if (!geo.InBounds(start)) {
    result.reason = "no " + what + ": start cell " + CellText(start) + " is outside the grid";
    return result;
  }
  if (costs.at(start) >= lethal) {
    result.reason = "no " + what + ": start cell " + CellText(start) + " is lethal";
    return result;
  }
  const std::vector<std::uint8_t> reach = Flood(costs, start, lethal);
  if (result.kind == GoalKind::kTask) {
    const Candidate c = AtTask(costs, reach, region, lethal, options.task_search_radius_m);
    if (!c.found) {
      result.reason = "no " + what + ": " + c.reason;
      return result;
    }
    result.found = true;
    result.cell = c.cell;
  } else {
    const std::vector<GoalPortal>& portals =
        result.kind == GoalKind::kEntrance ? region.entrances : region.exits;
    if (portals.empty()) {
      result.reason = "no " + what + ": the region has no " +
                      (result.kind == GoalKind::kEntrance ? "entrance" : "exit") + " portal";
      return result;
    }
    std::string reasons;
    for (const GoalPortal& p : portals) {
      const Candidate c = OnPortal(costs, reach, p, lethal, options.portal_sample_step_m);
      if (c.found) {
        result.found = true;
        result.cell = c.cell;
        result.portal_id = p.id;
        break;
      }
      reasons += (reasons.empty() ? "" : "; ") + c.reason;
    }
    if (!result.found) {
      result.reason = "no " + what + ": " + reasons;
      return result;
    }
  }
  result.point_m = geo.CellCenter(result.cell);
  result.reason = what + (result.portal_id.empty() ? "" : " " + result.portal_id) + " at cell " +
                  CellText(result.cell) + " " + PointText(result.point_m);
  return result;
}

}  // namespace sketchnav::plan
