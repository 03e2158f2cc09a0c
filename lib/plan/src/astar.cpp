#include "sketchnav/plan/astar.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "format.hpp"

namespace sketchnav::plan {
namespace {

using internal::FieldMessage;

constexpr double kSqrt2 = 1.4142135623730951;

// An open-list entry with its priority packed into two integers compared lexicographically:
// the bits of f (a non-negative double, so its bit pattern orders like its value), then the bits
// of h rounded to float (also non-negative) above the cell index. Same order as (f, h, index),
// except that h values equal after rounding to float fall through to the index.
using internal::OpenEntry;

std::uint64_t DoubleBits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

std::uint64_t TieKey(double h, std::int32_t index) {
  const float hf = static_cast<float>(h);
  std::uint32_t b;
  std::memcpy(&b, &hf, sizeof b);
  return (static_cast<std::uint64_t>(b) << 32) | static_cast<std::uint32_t>(index);
}

// True when a should be popped before b.
// Bitwise rather than short-circuit operators: the comparison compiles without branches, which
// matters because heap comparisons are unpredictable.
inline bool Before(const OpenEntry& a, const OpenEntry& b) {
  return (a.f_bits < b.f_bits) | ((a.f_bits == b.f_bits) & (a.tie < b.tie));
}

// A 4-ary min-heap on Before: the four children of a node share one 64-byte cache line, and the
// tree is half as deep as a binary heap's (std::push_heap/pop_heap were the search's bottleneck).
class OpenList {
 public:
  explicit OpenList(std::vector<OpenEntry>& storage) : heap_(storage) { heap_.clear(); }
  bool empty() const { return heap_.empty(); }
  void push(const OpenEntry& e) {
    std::size_t i = heap_.size();
    heap_.push_back(e);
    while (i > 0) {
      const std::size_t p = (i - 1) / 4;
      if (!Before(e, heap_[p])) break;
      heap_[i] = heap_[p];
      i = p;
    }
    heap_[i] = e;
  }
  OpenEntry pop() {
    const OpenEntry top = heap_.front();
    const OpenEntry last = heap_.back();
    heap_.pop_back();
    const std::size_t n = heap_.size();
    if (n == 0) return top;
    std::size_t i = 0;
    while (true) {
      const std::size_t first = 4 * i + 1;
      if (first >= n) break;
      std::size_t c = first;
      if (first + 4 <= n) {
        // Full node: a branch-free tournament over the four children.
        const std::size_t a = Before(heap_[first + 1], heap_[first]) ? first + 1 : first;
        const std::size_t b = Before(heap_[first + 3], heap_[first + 2]) ? first + 3 : first + 2;
        c = Before(heap_[b], heap_[a]) ? b : a;
      } else {
        for (std::size_t k = first + 1; k < n; ++k) {
          if (Before(heap_[k], heap_[c])) c = k;
        }
      }
      if (!Before(heap_[c], last)) break;
      heap_[i] = heap_[c];
      i = c;
    }
    heap_[i] = last;
    return top;
  }

 private:
  std::vector<OpenEntry>& heap_;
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
    return core::BadInput(
        FieldMessage("max_expansions", static_cast<double>(max_expansions), "must be >= 0"));
  }
  return core::Status::Ok();
}

const char* ToString(AStarTermination termination) {
  switch (termination) {
    case AStarTermination::kFound:
      return "found";
    case AStarTermination::kNoPath:
      return "no_path";
    case AStarTermination::kStartBlocked:
      return "start_blocked";
    case AStarTermination::kGoalBlocked:
      return "goal_blocked";
    case AStarTermination::kExpansionLimit:
      return "expansion_limit";
  }
  return "unknown";
}

core::Result<AStarResult> PlanAStar(const map::CostGrid& costs, const map::Cell& start,
                                    const map::Cell& goal, const AStarOptions& options) {
  AStarPlanner planner;
  return planner.Plan(costs, start, goal, options);
}

core::Result<AStarResult> AStarPlanner::Plan(const map::CostGrid& costs, const map::Cell& start,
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
    result.message =
        "goal cell " + CellText(goal) + " is lethal (cost " + internal::Num(costs.at(goal)) + ")";
    return result;
  }

  const int w = geo.width;
  const int h = geo.height;
  const double res = geo.resolution_m;
  // The search runs on a copy padded by one blocked cell on every side, so neighbour steps are
  // constant index offsets without bounds checks. Padded index p = (y + 1) * pw + (x + 1).
  const std::int32_t pw = w + 2;
  const std::size_t np = static_cast<std::size_t>(pw) * static_cast<std::size_t>(h + 2);
  constexpr std::uint8_t kClosed = 1;
  constexpr std::uint8_t kBlocked = 2;
  std::vector<std::uint8_t>& state = state_;  // 1 byte per cell: the hot array stays in cache
  state.assign(np, kBlocked);
  // The smallest step cost per metre keeps the octile heuristic admissible and consistent.
  float min_cost = std::numeric_limits<float>::infinity();
  for (int y = 0; y < h; ++y) {
    const float* row = &costs[static_cast<std::size_t>(y) * static_cast<std::size_t>(w)];
    std::uint8_t* srow = &state[static_cast<std::size_t>(y + 1) * static_cast<std::size_t>(pw) + 1];
    for (int x = 0; x < w; ++x) {
      if (row[x] < lethal) {
        srow[x] = 0;
        min_cost = std::min(min_cost, row[x]);
      }
    }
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

  // g is initialised; parent is written before it is read (whenever g is lowered).
  std::vector<double>& g = g_;
  g.assign(np, std::numeric_limits<double>::infinity());
  std::vector<std::int32_t>& parent = parent_;
  if (parent.size() < np) parent.resize(np);
  OpenList open(open_);
  const float* cost = costs.data().data();

  const std::int32_t start_p = (start.y + 1) * pw + start.x + 1;
  const std::int32_t goal_p = (goal.y + 1) * pw + goal.x + 1;
  g[start_p] = 0.0;
  parent[start_p] = -1;
  {
    const double h0 = heuristic(start.x, start.y);
    open.push({DoubleBits(eps * h0), TieKey(h0, start_p)});
  }
  // Orthogonal steps first, then diagonals; (dx, dy) and the padded offset of each.
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  std::int32_t offset[8];
  for (int k = 0; k < 8; ++k) offset[k] = kDy[k] * pw + kDx[k];
  SKETCHNAV_CHECK(np < static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()));
  const double diagonal_m = kSqrt2 * res;
  bool found = false;
  while (!open.empty()) {
    const std::int32_t u = static_cast<std::int32_t>(open.pop().tie & 0xffffffffu);
    if (state[u] == kClosed) continue;  // a stale entry: the cell was closed with a smaller f
    state[u] = kClosed;
    ++result.expansions;
    if (u == goal_p) {
      found = true;
      break;
    }
    if (options.max_expansions > 0 && result.expansions >= options.max_expansions) {
      result.termination = AStarTermination::kExpansionLimit;
      result.message = "stopped after " + std::to_string(result.expansions) + " expansions";
      return result;
    }
    const int ux = u % pw - 1;
    const int uy = u / pw - 1;
    const std::int32_t u_orig = uy * w + ux;  // index into `costs`
    const double gu = g[u];
    for (int k = 0; k < 8; ++k) {
      const std::int32_t v = u + offset[k];
      if (state[v] != 0) continue;  // closed, lethal or padding
      double step = res;
      if (k >= 4) {
        // No corner cutting: both orthogonal neighbours of a diagonal step must be non-lethal.
        if (state[u + kDx[k]] == kBlocked || state[u + kDy[k] * pw] == kBlocked) continue;
        step = diagonal_m;
      }
      // METHOD.md sec. 4, c_acc: summed Cbar
      const double gv = gu + step * cost[u_orig + kDy[k] * w + kDx[k]];
      if (gv < g[v]) {
        g[v] = gv;
        parent[v] = u;
        const double hv = heuristic(ux + kDx[k], uy + kDy[k]);
        // METHOD.md sec. 4, f = c_acc + eps h
        open.push({DoubleBits(gv + eps * hv), TieKey(hv, v)});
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
  for (std::int32_t i = goal_p; i >= 0; i = parent[i]) {
    result.path_cells.push_back({i % pw - 1, i / pw - 1});
  }
  std::reverse(result.path_cells.begin(), result.path_cells.end());
  result.path_m.reserve(result.path_cells.size());
  for (const map::Cell& c : result.path_cells) result.path_m.push_back(geo.CellCenter(c));
  result.cost = g[goal_p];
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
