#include "sketchnav/plan/goal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "sketchnav/core/internal/option_format.hpp"

namespace sketchnav::plan {
namespace {

using core::Vec2;
using core::internal::FieldMessage;
using core::internal::Num;

// Distances closer than this are ties (then the smaller cell index wins): exact comparisons of
// distances that are equal on paper would depend on rounding.
constexpr double kTieM = 1e-9;

std::string CellText(const map::Cell& c) {
  return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")";
}

std::string PointText(const Vec2& p) { return "(" + Num(p.x()) + ", " + Num(p.y()) + ")"; }

// Cells reachable from `start` under PlanAStar's rules: 8-connected, lethal cells never entered,
// a diagonal step only between two non-lethal orthogonal neighbours. Returns 1 per reached cell
// (row-major, like `costs`). The flood stops early once every cell of `targets` (row-major
// indices) is reached: only the targets' flags are read afterwards, so the result is the same.
std::vector<std::uint8_t> Flood(const map::CostGrid& costs, const map::Cell& start, float lethal,
                                const std::vector<std::size_t>& targets) {
  const int w = costs.width();
  const int h = costs.height();
  // Padded by one blocked cell on every side: neighbours are constant offsets, no bounds checks.
  // Values: 0 blocked, 1 free, 2 free target, 3 reached.
  const std::int32_t pw = w + 2;
  std::vector<std::uint8_t> cell(static_cast<std::size_t>(pw) * static_cast<std::size_t>(h + 2), 0);
  auto padded = [pw, w](std::size_t index) {
    const std::int32_t i = static_cast<std::int32_t>(index);
    return (i / w + 1) * pw + i % w + 1;
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
      cell[static_cast<std::size_t>((y + 1) * pw + x + 1)] = costs[i] < lethal ? 1 : 0;
    }
  }
  std::size_t remaining = 0;
  for (std::size_t t : targets) {
    std::uint8_t& c = cell[static_cast<std::size_t>(padded(t))];
    if (c == 1) {
      c = 2;
      ++remaining;
    }
  }
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  std::vector<std::int32_t> queue;
  const std::int32_t s = padded(costs.geometry().Index(start));
  if (cell[s] == 2) --remaining;
  cell[s] = 3;
  queue.push_back(s);
  for (std::size_t head = 0; head < queue.size() && remaining > 0; ++head) {
    const std::int32_t u = queue[head];
    for (int k = 0; k < 8; ++k) {
      const std::int32_t v = u + kDy[k] * pw + kDx[k];
      const std::uint8_t c = cell[static_cast<std::size_t>(v)];
      if (c == 0 || c == 3) continue;
      if (k >= 4 && (cell[static_cast<std::size_t>(u + kDx[k])] == 0 ||
                     cell[static_cast<std::size_t>(u + kDy[k] * pw)] == 0)) {
        continue;
      }
      if (c == 2) --remaining;
      cell[static_cast<std::size_t>(v)] = 3;
      queue.push_back(v);
    }
  }
  std::vector<std::uint8_t> reach(costs.size(), 0);
  for (std::int32_t p : queue) reach[static_cast<std::size_t>((p / pw - 1) * w + p % pw - 1)] = 1;
  return reach;
}

// The in-bounds cells a portal segment crosses (sampled every step_m), in order, with repeats.
std::vector<map::Cell> PortalCells(const map::GridGeometry& geo, const GoalPortal& portal,
                                   double step_m) {
  const double len = (portal.p1_m - portal.p0_m).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / step_m)));
  std::vector<map::Cell> cells;
  for (int j = 0; j <= n; ++j) {
    const Vec2 p = portal.p0_m + (portal.p1_m - portal.p0_m) * (static_cast<double>(j) / n);
    const map::Cell c = geo.WorldToCell(p);
    if (geo.InBounds(c)) cells.push_back(c);
  }
  return cells;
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
  Candidate best;
  double best_cost = 0.0;
  double best_dist = 0.0;
  std::size_t best_index = 0;
  int inside = 0;
  int non_lethal = 0;
  for (const map::Cell& c : PortalCells(geo, portal, step_m)) {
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
  // The candidate cells, so the flood can stop once it has reached all of them.
  std::vector<std::size_t> targets;
  if (result.kind == GoalKind::kTask) {
    const double r = options.task_search_radius_m;
    const Vec2 t = region.task_point_m;
    const map::CellWindow win = geo.WindowOf(t - Vec2(r, r), t + Vec2(r, r));
    for (int y = win.y_min; y < win.y_max; ++y) {
      for (int x = win.x_min; x < win.x_max; ++x) targets.push_back(geo.Index({x, y}));
    }
    if (geo.InBounds(geo.WorldToCell(t))) targets.push_back(geo.Index(geo.WorldToCell(t)));
  } else {
    for (const GoalPortal& p :
         result.kind == GoalKind::kEntrance ? region.entrances : region.exits) {
      for (const map::Cell& c : PortalCells(geo, p, options.portal_sample_step_m)) {
        targets.push_back(geo.Index(c));
      }
    }
  }
  const std::vector<std::uint8_t> reach = Flood(costs, start, lethal, targets);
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
