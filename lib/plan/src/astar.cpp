#include "sketchnav/plan/astar.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "format.hpp"

namespace sketchnav::plan {
namespace {

using internal::FieldMessage;

constexpr double kSqrt2 = 1.4142135623730951;

struct OpenEntry {
  double f;
  double h;
  std::int32_t index;
};

// std heap functions keep the "largest" on top: "a after b" means a has lower priority.
struct LowerPriority {
  bool operator()(const OpenEntry& a, const OpenEntry& b) const {
    if (a.f != b.f) return a.f > b.f;
    if (a.h != b.h) return a.h > b.h;
    return a.index > b.index;
  }
};

std::string CellText(const map::Cell& c) {
  return "(" + std::to_string(c.x) + ", " + std::to_string(c.y) + ")";
}

}  // namespace

core::Status AStarOptions::Validate() const {
  if (!(eps >= 1.0) || !std::isfinite(eps)) {
    return core::BadInput(FieldMessage("eps", eps, "must be >= 1"));
  }
  if (!(c_lethal > 0.0) || !std::isfinite(c_lethal)) {
    return core::BadInput(FieldMessage("c_lethal", c_lethal, "must be > 0 and finite"));
  }
  if (max_expansions < 0) {
    return core::BadInput(FieldMessage("max_expansions", static_cast<double>(max_expansions),
                                       "must be >= 0"));
  }
  return core::Status::Ok();
}

const char* ToString(AStarTermination termination) {
  switch (termination) {
    case AStarTermination::kFound: return "found";
    case AStarTermination::kNoPath: return "no_path";
    case AStarTermination::kStartBlocked: return "start_blocked";
    case AStarTermination::kGoalBlocked: return "goal_blocked";
    case AStarTermination::kExpansionLimit: return "expansion_limit";
  }
  return "unknown";
}

core::Result<AStarResult> PlanAStar(const map::CostGrid& costs, const map::Cell& start,
                                    const map::Cell& goal, const AStarOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  const map::GridGeometry& geo = costs.geometry();
  const float lethal = static_cast<float>(options.c_lethal);
  AStarResult result;
  if (!geo.InBounds(start)) {
    result.termination = AStarTermination::kStartBlocked;
    result.message = "start cell " + CellText(start) + " is outside the " +
                     std::to_string(geo.width) + " x " + std::to_string(geo.height) + " grid";
    return result;
  }
  if (costs.at(start) >= lethal) {
    result.termination = AStarTermination::kStartBlocked;
    result.message = "start cell " + CellText(start) + " is lethal (cost " +
                     internal::Num(costs.at(start)) + ")";
    return result;
  }
  if (!geo.InBounds(goal)) {
    result.termination = AStarTermination::kGoalBlocked;
    result.message = "goal cell " + CellText(goal) + " is outside the " +
                     std::to_string(geo.width) + " x " + std::to_string(geo.height) + " grid";
    return result;
  }
  if (costs.at(goal) >= lethal) {
    result.termination = AStarTermination::kGoalBlocked;
    result.message = "goal cell " + CellText(goal) + " is lethal (cost " +
                     internal::Num(costs.at(goal)) + ")";
    return result;
  }

  const int w = geo.width;
  const int h = geo.height;
  const std::size_t n = geo.Size();
  const double res = geo.resolution_m;
  // The smallest step cost per metre keeps the octile heuristic admissible and consistent.
  float min_cost = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    if (costs[i] < lethal) min_cost = std::min(min_cost, costs[i]);
  }
  const double h_scale = res * std::max(0.0, static_cast<double>(min_cost));
  const double eps = options.eps;
  auto heuristic = [&](int x, int y) {
    const int dx = std::abs(x - goal.x);
    const int dy = std::abs(y - goal.y);
    const int lo = std::min(dx, dy);
    const int hi = std::max(dx, dy);
    return h_scale * ((hi - lo) + kSqrt2 * lo);
  };

  std::vector<double> g(n, std::numeric_limits<double>::infinity());
  std::vector<std::int32_t> parent(n, -1);
  std::vector<std::uint8_t> closed(n, 0);
  std::vector<OpenEntry> open;
  open.reserve(1024);
  const LowerPriority lower;

  const std::int32_t start_i = static_cast<std::int32_t>(geo.Index(start));
  const std::int32_t goal_i = static_cast<std::int32_t>(geo.Index(goal));
  g[start_i] = 0.0;
  {
    const double h0 = heuristic(start.x, start.y);
    open.push_back({eps * h0, h0, start_i});
  }
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const float* cost = costs.data().data();
  bool found = false;
  while (!open.empty()) {
    std::pop_heap(open.begin(), open.end(), lower);
    const OpenEntry top = open.back();
    open.pop_back();
    const std::int32_t u = top.index;
    if (closed[u]) continue;  // a stale entry: the cell was closed with a smaller f
    closed[u] = 1;
    ++result.expansions;
    if (u == goal_i) {
      found = true;
      break;
    }
    if (options.max_expansions > 0 && result.expansions >= options.max_expansions) {
      result.termination = AStarTermination::kExpansionLimit;
      result.message = "stopped after " + std::to_string(result.expansions) + " expansions";
      return result;
    }
    const int ux = u % w;
    const int uy = u / w;
    const double gu = g[u];
    for (int k = 0; k < 8; ++k) {
      const int vx = ux + kDx[k];
      const int vy = uy + kDy[k];
      if (vx < 0 || vy < 0 || vx >= w || vy >= h) continue;
      const std::int32_t v = vy * w + vx;
      if (closed[v] || cost[v] >= lethal) continue;
      double step = res;
      if (k >= 4) {
        // No corner cutting: both orthogonal neighbours of a diagonal step must be free.
        if (cost[uy * w + vx] >= lethal || cost[vy * w + ux] >= lethal) continue;
        step = kSqrt2 * res;
      }
      const double gv = gu + step * cost[v];  // METHOD.md sec. 4, c_acc: summed Cbar
      if (gv < g[v]) {
        g[v] = gv;
        parent[v] = u;
        const double hv = heuristic(vx, vy);
        open.push_back({gv + eps * hv, hv, v});  // METHOD.md sec. 4, f = c_acc + eps h
        std::push_heap(open.begin(), open.end(), lower);
      }
    }
  }
  if (!found) {
    result.termination = AStarTermination::kNoPath;
    result.message = "goal cell " + CellText(goal) + " is not reachable from start cell " +
                     CellText(start) + " (" + std::to_string(result.expansions) +
                     " cells expanded)";
    return result;
  }
  for (std::int32_t i = goal_i; i >= 0; i = parent[i]) {
    result.path_cells.push_back(geo.CellOf(static_cast<std::size_t>(i)));
  }
  std::reverse(result.path_cells.begin(), result.path_cells.end());
  result.path_m.reserve(result.path_cells.size());
  for (const map::Cell& c : result.path_cells) result.path_m.push_back(geo.CellCenter(c));
  result.cost = g[goal_i];
  result.termination = AStarTermination::kFound;
  result.message = "path of " + std::to_string(result.path_cells.size()) + " cells, cost " +
                   internal::Num(result.cost);
  return result;
}

double CellPathCost(const map::CostGrid& costs, const std::vector<map::Cell>& path) {
  double total = 0.0;
  const double res = costs.resolution_m();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const int dx = std::abs(path[i].x - path[i - 1].x);
    const int dy = std::abs(path[i].y - path[i - 1].y);
    SKETCHNAV_CHECK(dx <= 1 && dy <= 1 && dx + dy > 0);
    total += (dx + dy == 2 ? kSqrt2 : 1.0) * res * costs.at(path[i]);
  }
  return total;
}

}  // namespace sketchnav::plan
