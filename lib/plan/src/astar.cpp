#include "sketchnav/plan/astar.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <type_traits>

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

// True when a should be popped before b: (f_bits, tie) compared as one 128-bit integer, which
// compiles to a branch-free cmp + sbb (heap comparisons are unpredictable; this was the search's
// bottleneck).
__extension__ using Key128 = unsigned __int128;  // GCC / Clang: one cmp + sbb per comparison
inline Key128 Key(const OpenEntry& e) { return (static_cast<Key128>(e.f_bits) << 64) | e.tie; }
inline bool Before(const OpenEntry& a, const OpenEntry& b) { return Key(a) < Key(b); }

// An indexed binary min-heap on Before with decrease-key: each open cell has exactly one entry
// (no stale duplicates to pop and skip), and nodes[cell].heap_slot is its slot. (A 4-ary heap
// executed as many instructions and measured 10-25 % slower on the 1000 x 1000 benchmark.)
class OpenList {
 public:
  OpenList(std::vector<OpenEntry>& storage, internal::SearchNode* nodes)
      : heap_(storage), nodes_(nodes) {
    heap_.clear();
  }
  bool empty() const { return heap_.empty(); }
  static std::int32_t CellOf(const OpenEntry& e) {
    return static_cast<std::int32_t>(e.tie & 0xffffffffu);
  }
  void Push(const OpenEntry& e) {
    heap_.push_back(e);
    SiftUp(heap_.size() - 1, e);
  }
  // The entry of `cell` (in the heap) gets the smaller priority `e`.
  void Decrease(std::int32_t cell, const OpenEntry& e) {
    SiftUp(static_cast<std::size_t>(nodes_[cell].heap_slot), e);
  }
  // Bottom-up deletion: the hole left by the minimum moves down to a leaf along the smaller
  // children (one comparison per level instead of two), then the last entry sifts up from there
  // (usually zero or one level: it came from the bottom).
  OpenEntry Pop() {
    OpenEntry* heap = heap_.data();
    const OpenEntry top = heap[0];
    const std::size_t n = heap_.size() - 1;
    const OpenEntry last = heap[n];
    heap_.pop_back();
    if (n == 0) return top;
    std::size_t i = 0;
    while (2 * i + 2 < n) {
      const std::size_t first = 2 * i + 1;
      const std::size_t c = Before(heap[first + 1], heap[first]) ? first + 1 : first;
      Place(i, heap[c]);
      i = c;
    }
    if (2 * i + 1 < n) {
      Place(i, heap[2 * i + 1]);
      i = 2 * i + 1;
    }
    SiftUp(i, last);
    return top;
  }

 private:
  void Place(std::size_t i, const OpenEntry& e) {
    heap_.data()[i] = e;
    nodes_[CellOf(e)].heap_slot = static_cast<std::int32_t>(i);
  }
  void SiftUp(std::size_t i, const OpenEntry& e) {
    const OpenEntry* heap = heap_.data();
    while (i > 0) {
      const std::size_t p = (i - 1) / 2;
      if (!Before(e, heap[p])) break;
      Place(i, heap[p]);
      i = p;
    }
    Place(i, e);
  }

  std::vector<OpenEntry>& heap_;
  internal::SearchNode* nodes_;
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
  // The search runs on arrays padded by one blocked cell on every side, so neighbour steps are
  // constant index offsets without bounds checks. Padded index p = (y + 1) * pw + (x + 1).
  const std::int32_t pw = w + 2;
  const std::size_t np = static_cast<std::size_t>(pw) * static_cast<std::size_t>(h + 2);
  SKETCHNAV_CHECK(np < static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()));
  // One byte per cell (the hot array stays in cache): bits 0-1 the state, bits 2-4 the direction
  // of the step that reached the cell (its parent is the cell minus that step's offset). g and
  // the heap slot are only read for cells that are open or closed, so they need no set-up.
  constexpr std::uint8_t kUnseen = 0;
  constexpr std::uint8_t kOpen = 1;
  constexpr std::uint8_t kClosed = 2;
  constexpr std::uint8_t kBlocked = 3;
  constexpr std::uint8_t kStateMask = 3;
  std::vector<std::uint8_t>& state = state_;
  state.resize(np);
  // The smallest step cost per metre keeps the octile heuristic admissible and consistent. The
  // set-up is the only O(cells) work of a search (all of it on an open grid), so it is written to
  // vectorise: branch-free, with kLanes independent minima (min is exact, so the order in which
  // the lanes are combined does not matter).
  constexpr float kInfF = std::numeric_limits<float>::infinity();
  constexpr int kLanes = 16;
  float lane_min[kLanes];
  std::fill(lane_min, lane_min + kLanes, kInfF);
  std::fill(state.begin(), state.begin() + pw, kBlocked);
  std::fill(state.end() - pw, state.end(), kBlocked);
  for (int y = 0; y < h; ++y) {
    const float* row = &costs[static_cast<std::size_t>(y) * static_cast<std::size_t>(w)];
    std::uint8_t* srow = &state[static_cast<std::size_t>(y + 1) * static_cast<std::size_t>(pw) + 1];
    srow[-1] = kBlocked;
    srow[w] = kBlocked;
    int x = 0;
    for (; x + kLanes <= w; x += kLanes) {
      for (int l = 0; l < kLanes; ++l) {
        const float c = row[x + l];
        const bool free = c < lethal;
        srow[x + l] = free ? kUnseen : kBlocked;
        const float m = free ? c : kInfF;
        lane_min[l] = m < lane_min[l] ? m : lane_min[l];
      }
    }
    for (; x < w; ++x) {
      const float c = row[x];
      const bool free = c < lethal;
      srow[x] = free ? kUnseen : kBlocked;
      const float m = free ? c : kInfF;
      lane_min[0] = m < lane_min[0] ? m : lane_min[0];
    }
  }
  float min_cost = kInfF;
  for (float m : lane_min) min_cost = std::min(min_cost, m);
  const double h_scale = res * std::max(0.0, static_cast<double>(min_cost));
  const double eps = options.eps;
  const int gx = goal.x;
  const int gy = goal.y;
  auto heuristic = [h_scale, gx, gy](int x, int y) {
    const int dx = std::abs(x - gx);
    const int dy = std::abs(y - gy);
    const int lo = std::min(dx, dy);
    const int hi = std::max(dx, dy);
    return h_scale * ((hi - lo) + kSqrt2 * lo);
  };
  if (nodes_.size() < np) nodes_.resize(np);
  internal::SearchNode* node = nodes_.data();
  OpenList open(open_, node);
  const float* cost = costs.data().data();

  const std::int32_t start_p = (start.y + 1) * pw + start.x + 1;
  const std::int32_t goal_p = (goal.y + 1) * pw + goal.x + 1;
  node[start_p].g = 0.0f;
  state[start_p] = kOpen;
  {
    const double h0 = heuristic(start.x, start.y);
    open.Push({DoubleBits(eps * h0), TieKey(h0, start_p)});
  }
  // Orthogonal steps first, then diagonals; (dx, dy), the padded offset and the offset in
  // `costs` of each.
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  std::int32_t offset[8];
  std::int32_t cost_offset[8];
  for (int k = 0; k < 8; ++k) {
    offset[k] = kDy[k] * pw + kDx[k];
    cost_offset[k] = kDy[k] * w + kDx[k];
  }
  const double step_m[2] = {res, kSqrt2 * res};
  const std::int64_t max_expansions = options.max_expansions > 0
                                          ? options.max_expansions
                                          : std::numeric_limits<std::int64_t>::max();
  bool found = false;
  while (!open.empty()) {
    const std::int32_t u = OpenList::CellOf(open.Pop());
    state[u] = static_cast<std::uint8_t>((state[u] & ~kStateMask) | kClosed);
    ++result.expansions;
    if (u == goal_p) {
      found = true;
      break;
    }
    if (result.expansions >= max_expansions) {
      result.termination = AStarTermination::kExpansionLimit;
      result.message = "stopped after " + std::to_string(result.expansions) + " expansions";
      return result;
    }
    const int uy = u / pw - 1;
    const int ux = u - (uy + 1) * pw - 1;
    const std::int32_t u_orig = uy * w + ux;  // index into `costs`
    const double gu = node[u].g;
    // One step k; instantiated for each of the 8 steps so direction, length and the diagonal
    // test are compile-time constants.
    auto relax = [&](auto step) {
      constexpr int k = decltype(step)::value;
      constexpr bool kDiagonal = k >= 4;
      const std::int32_t v = u + offset[k];
      const std::uint8_t sv = state[v] & kStateMask;
      if (sv >= kClosed) return;  // closed, lethal or padding
      // No corner cutting: both orthogonal neighbours of a diagonal step must be non-lethal.
      if (kDiagonal && (((state[u + kDx[k]] & kStateMask) == kBlocked) |
                        ((state[u + offset[k] - kDx[k]] & kStateMask) == kBlocked))) {
        return;
      }
      // METHOD.md sec. 4, c_acc: summed Cbar
      const float gv = static_cast<float>(gu + step_m[kDiagonal] * cost[u_orig + cost_offset[k]]);
      if (sv == kUnseen || gv < node[v].g) {
        node[v].g = gv;
        state[v] = static_cast<std::uint8_t>((k << 2) | kOpen);
        const double hv = heuristic(ux + kDx[k], uy + kDy[k]);
        // METHOD.md sec. 4, f = c_acc + eps h
        const OpenEntry e{DoubleBits(gv + eps * hv), TieKey(hv, v)};
        if (sv == kUnseen) {
          open.Push(e);
        } else {
          open.Decrease(v, e);
        }
      }
    };
    relax(std::integral_constant<int, 0>{});
    relax(std::integral_constant<int, 1>{});
    relax(std::integral_constant<int, 2>{});
    relax(std::integral_constant<int, 3>{});
    relax(std::integral_constant<int, 4>{});
    relax(std::integral_constant<int, 5>{});
    relax(std::integral_constant<int, 6>{});
    relax(std::integral_constant<int, 7>{});
  }
  if (!found) {
    result.termination = AStarTermination::kNoPath;
    result.message = "goal cell " + CellText(goal) + " is not reachable from start cell " +
                     CellText(start) + " (" + std::to_string(result.expansions) +
                     " cells expanded)";
    return result;
  }
  for (std::int32_t i = goal_p;; i -= offset[state[i] >> 2]) {
    result.path_cells.push_back({i % pw - 1, i / pw - 1});
    if (i == start_p) break;
  }
  std::reverse(result.path_cells.begin(), result.path_cells.end());
  result.path_m.reserve(result.path_cells.size());
  for (const map::Cell& c : result.path_cells) result.path_m.push_back(geo.CellCenter(c));
  // The search compares costs in float; the reported cost is summed in double along the path.
  result.cost = CellPathCost(costs, result.path_cells);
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
