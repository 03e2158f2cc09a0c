#include "sketchnav/plan/astar.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <utility>
#include <vector>

#include "sketchnav/core/rng.hpp"

namespace sketchnav::plan {
namespace {

using map::Cell;
using map::CostGrid;

CostGrid Uniform(int w, int h, float cost, double res = 1.0) {
  map::GridGeometry g;
  g.resolution_m = res;
  g.width = w;
  g.height = h;
  return CostGrid(g, cost);
}

// Reference: Dijkstra with PlanAStar's rules (entered-cell cost x step length, no corner cutting).
double Dijkstra(const CostGrid& c, const Cell& s, const Cell& t, double lethal) {
  const int w = c.width(), h = c.height();
  std::vector<double> dist(c.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  const int si = s.y * w + s.x;
  dist[si] = 0.0;
  q.push({0.0, si});
  while (!q.empty()) {
    auto [d, u] = q.top();
    q.pop();
    if (d > dist[u]) continue;
    const int ux = u % w, uy = u / w;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const int vx = ux + dx, vy = uy + dy;
        if (vx < 0 || vy < 0 || vx >= w || vy >= h) continue;
        if (c.at(vx, vy) >= lethal) continue;
        double len = c.resolution_m();
        if (dx != 0 && dy != 0) {
          if (c.at(vx, uy) >= lethal || c.at(ux, vy) >= lethal) continue;
          len *= std::sqrt(2.0);
        }
        const double nd = d + len * c.at(vx, vy);
        const int v = vy * w + vx;
        if (nd < dist[v]) {
          dist[v] = nd;
          q.push({nd, v});
        }
      }
    }
  }
  return dist[t.y * w + t.x];
}

void ExpectValidPath(const CostGrid& c, const AStarResult& r, const Cell& s, const Cell& t) {
  ASSERT_FALSE(r.path_cells.empty());
  EXPECT_EQ(r.path_cells.front(), s);
  EXPECT_EQ(r.path_cells.back(), t);
  ASSERT_EQ(r.path_m.size(), r.path_cells.size());
  for (std::size_t i = 0; i < r.path_cells.size(); ++i) {
    EXPECT_LT(c.at(r.path_cells[i]), 254.0f);
    EXPECT_EQ(c.geometry().WorldToCell(r.path_m[i]), r.path_cells[i]);
  }
  EXPECT_NEAR(CellPathCost(c, r.path_cells), r.cost, 1e-9 * (1.0 + r.cost));
}

// A plain A* with the rules PlanAStar documents, written for clarity (std::priority_queue with
// lazy deletion): the same arithmetic (c_acc in double, the octile h scaled by the cost floor), the
// same expansion order ((f' = c_acc + eps (1 + kAStarTieBreak) h with its low b - 1 mantissa
// bits cleared, b the bit width of the padded cell count; cell index), smallest first),
// the same step order (+x, -x, +y, -y, then the diagonals (1,1), (1,-1), (-1,1), (-1,-1)), no
// corner cutting, lethal = !(cost < c_lethal), the expansion limit checked after the goal test,
// and the BadInput of an expansion that looked at a new cell below the floor (the last such cell
// of that expansion). Its outcome is compared field by field with the planner's.
struct ReferenceOutcome {
  bool bad_input = false;
  Cell bad_cell{-1, -1};  // the cell the BadInput names (bad_input only)
  AStarTermination termination = AStarTermination::kNoPath;
  std::vector<Cell> path;
  std::int64_t expansions = 0;
};

ReferenceOutcome ReferenceAStar(const CostGrid& c, const Cell& s, const Cell& t,
                                const AStarOptions& o) {
  ReferenceOutcome out;
  const int w = c.width(), h = c.height();
  const float lethal = static_cast<float>(o.c_lethal);
  auto in = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h; };
  auto free_cell = [&](int x, int y) { return c.at(x, y) < lethal; };
  if (!in(s.x, s.y) || !free_cell(s.x, s.y)) {
    out.termination = AStarTermination::kStartBlocked;
    return out;
  }
  if (!in(t.x, t.y) || !free_cell(t.x, t.y)) {
    out.termination = AStarTermination::kGoalBlocked;
    return out;
  }
  float floor_cost = static_cast<float>(o.cost_lower_bound);
  if (o.cost_lower_bound < 0.0) {
    floor_cost = std::numeric_limits<float>::infinity();
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (c[i] < lethal) floor_cost = std::min(floor_cost, c[i]);
    }
    floor_cost = std::max(0.0f, floor_cost);
  }
  const double res = c.resolution_m();
  const double h_scale = res * static_cast<double>(floor_cost);
  auto heuristic = [&](int x, int y) {
    const int dx = std::abs(x - t.x), dy = std::abs(y - t.y);
    return h_scale * ((std::max(dx, dy) - std::min(dx, dy)) + std::sqrt(2.0) * std::min(dx, dy));
  };
  enum State : std::uint8_t { kUnknown, kOpen, kClosed };
  std::vector<std::uint8_t> state(c.size(), kUnknown);
  std::vector<double> g(c.size(), 0.0);
  std::vector<int> parent(c.size(), -1);
  const double eps_tie = o.eps * (1.0 + kAStarTieBreak);
  int b = 1;
  while ((std::size_t{1} << b) <
         static_cast<std::size_t>(w + 2) * static_cast<std::size_t>(h + 2)) {
    ++b;
  }
  auto truncated = [b](double f) {
    std::uint64_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    bits &= ~((std::uint64_t{1} << (b - 1)) - 1);
    std::memcpy(&f, &bits, sizeof f);
    return f;
  };
  using Item = std::pair<double, int>;  // f' truncated, cell index
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const int si = s.y * w + s.x, ti = t.y * w + t.x;
  state[si] = kOpen;
  open.push({truncated(eps_tie * heuristic(s.x, s.y)), si});
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const double step_m[2] = {res, std::sqrt(2.0) * res};
  while (!open.empty()) {
    const int u = open.top().second;
    open.pop();
    if (state[u] == kClosed) continue;  // a stale entry
    state[u] = kClosed;
    ++out.expansions;
    if (u == ti) {
      out.termination = AStarTermination::kFound;
      for (int i = u; i >= 0; i = parent[i]) out.path.push_back({i % w, i / w});
      std::reverse(out.path.begin(), out.path.end());
      return out;
    }
    if (o.max_expansions > 0 && out.expansions >= o.max_expansions) {
      out.termination = AStarTermination::kExpansionLimit;
      return out;
    }
    const int ux = u % w, uy = u / w;
    int below = -1;
    for (int k = 0; k < 8; ++k) {
      const int vx = ux + kDx[k], vy = uy + kDy[k];
      if (!in(vx, vy) || !free_cell(vx, vy)) continue;
      const int v = vy * w + vx;
      if (state[v] == kClosed) continue;
      if (k >= 4 && (!free_cell(vx, uy) || !free_cell(ux, vy))) continue;
      const float cv = c.at(vx, vy);
      if (state[v] == kUnknown && cv < floor_cost) below = v;
      const double gv = g[u] + step_m[k >= 4] * cv;
      if (state[v] == kUnknown || gv < g[v]) {
        state[v] = kOpen;
        g[v] = gv;
        parent[v] = u;
        const double hv = heuristic(vx, vy);
        open.push({truncated(gv + eps_tie * hv), v});
      }
    }
    if (below >= 0) {
      out.bad_input = true;
      out.bad_cell = {below % w, below / w};
      return out;
    }
  }
  out.termination = AStarTermination::kNoPath;
  return out;
}

// The planner's outcome equals the reference's: BadInput naming the same cell, or the same
// termination, expansions and path (so the same cost).
void ExpectSameAsReference(const core::Result<AStarResult>& r, const ReferenceOutcome& ref,
                           const std::string& what) {
  if (ref.bad_input) {
    ASSERT_FALSE(r.ok()) << what;
    const std::string cell =
        "cell (" + std::to_string(ref.bad_cell.x) + ", " + std::to_string(ref.bad_cell.y) + ")";
    EXPECT_NE(r.status().message().find(cell), std::string::npos)
        << what << ": " << r.status().message() << " should name " << cell;
    return;
  }
  ASSERT_TRUE(r.ok()) << what << ": " << r.status().message();
  EXPECT_EQ(r->termination, ref.termination) << what << ": " << r->message;
  EXPECT_EQ(r->expansions, ref.expansions) << what;
  EXPECT_EQ(r->path_cells, ref.path) << what;
}

TEST(AStarTest, DefaultOptionsAreValid) { EXPECT_TRUE(AStarOptions{}.Validate().ok()); }

TEST(AStarTest, ValidateNamesFieldValueAndRule) {
  AStarOptions o;
  o.eps = 0.5;
  EXPECT_EQ(o.Validate().message(), "eps = 0.5: must be >= 1");
  o = AStarOptions{};
  o.c_lethal = -3.0;
  EXPECT_EQ(o.Validate().message(), "c_lethal = -3: must be > 0 and finite");
  o = AStarOptions{};
  o.max_expansions = -1;
  EXPECT_EQ(o.Validate().message(), "max_expansions = -1: must be >= 0");
  o = AStarOptions{};
  o.cost_lower_bound = 300.0;
  EXPECT_EQ(o.Validate().message(), "cost_lower_bound = 300: must be < c_lethal (254)");
  o.cost_lower_bound = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(o.Validate().message(), "cost_lower_bound = nan: must be < c_lethal (254)");
  o.cost_lower_bound = 0.0;
  EXPECT_TRUE(o.Validate().ok());
  AStarOptions bad;
  bad.eps = 0.5;
  auto r = PlanAStar(Uniform(3, 3, 1.0f), {0, 0}, {2, 2}, bad);
  EXPECT_EQ(r.status().message(), "eps = 0.5: must be >= 1");
}

TEST(AStarTest, HandComputedCosts) {
  CostGrid c = Uniform(3, 3, 1.0f, 0.5);
  auto r = PlanAStar(c, {0, 0}, {2, 2});
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(r->found()) << r->message;
  EXPECT_NEAR(r->cost, 2.0 * std::sqrt(2.0) * 0.5, 1e-12);  // two diagonal steps of 0.5 m
  EXPECT_EQ(r->path_cells.size(), 3u);
  // A lethal centre forbids both diagonals around it (no corner cutting): 4 straight steps.
  c.at(1, 1) = 254.0f;
  r = PlanAStar(c, {0, 0}, {2, 2});
  ASSERT_TRUE(r->found());
  EXPECT_NEAR(r->cost, 4 * 0.5, 1e-12);
  EXPECT_EQ(r->path_cells.size(), 5u);
  ExpectValidPath(c, *r, {0, 0}, {2, 2});
  // Entered-cell costs: start (0,0) is free, then 3 + 5 along a 3 x 1 row.
  CostGrid row = Uniform(3, 1, 1.0f);
  row.at(1, 0) = 3.0f;
  row.at(2, 0) = 5.0f;
  r = PlanAStar(row, {0, 0}, {2, 0});
  EXPECT_DOUBLE_EQ(r->cost, 8.0);
  // Start == goal: found, one cell, zero cost, one expansion.
  r = PlanAStar(row, {1, 0}, {1, 0});
  ASSERT_TRUE(r->found());
  EXPECT_EQ(r->path_cells.size(), 1u);
  EXPECT_EQ(r->cost, 0.0);
  EXPECT_EQ(r->expansions, 1);
}

TEST(AStarTest, BlockedEndpointsAreOutcomesWithReasons) {
  CostGrid c = Uniform(4, 4, 1.0f);
  c.at(0, 0) = 254.0f;
  c.at(3, 3) = 300.0f;
  auto r = PlanAStar(c, {0, 0}, {2, 2});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->termination, AStarTermination::kStartBlocked);
  EXPECT_EQ(r->message, "start cell (0, 0) is lethal (cost 254)");
  r = PlanAStar(c, {1, 1}, {3, 3});
  EXPECT_EQ(r->termination, AStarTermination::kGoalBlocked);
  EXPECT_EQ(r->message, "goal cell (3, 3) is lethal (cost 300)");
  r = PlanAStar(c, {-1, 2}, {2, 2});
  EXPECT_EQ(r->termination, AStarTermination::kStartBlocked);
  EXPECT_EQ(r->message, "start cell (-1, 2) is outside the 4 x 4 grid");
  r = PlanAStar(c, {1, 1}, {1, 4});
  EXPECT_EQ(r->termination, AStarTermination::kGoalBlocked);
  EXPECT_EQ(r->message, "goal cell (1, 4) is outside the 4 x 4 grid");
  EXPECT_TRUE(r->path_cells.empty());
  EXPECT_STREQ(ToString(AStarTermination::kGoalBlocked), "goal_blocked");
}

TEST(AStarTest, NoPathThroughAWall) {
  CostGrid c = Uniform(5, 5, 1.0f);
  for (int y = 0; y < 5; ++y) c.at(2, y) = 254.0f;
  auto r = PlanAStar(c, {0, 2}, {4, 2});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->termination, AStarTermination::kNoPath);
  EXPECT_EQ(r->message,
            "goal cell (4, 2) is not reachable from start cell (0, 2) (10 cells expanded)");
  EXPECT_EQ(r->expansions, 10);  // the whole left side
  EXPECT_TRUE(r->path_cells.empty());
  // A diagonal gap between two lethal cells is no passage either.
  CostGrid d = Uniform(2, 2, 1.0f);
  d.at(1, 0) = 254.0f;
  d.at(0, 1) = 254.0f;
  EXPECT_EQ(PlanAStar(d, {0, 0}, {1, 1})->termination, AStarTermination::kNoPath);
}

TEST(AStarTest, CellsBelowTheBoundOrNegativeAreRefused) {
  CostGrid row = Uniform(4, 1, 1.0f);
  row.at(1, 0) = 3.0f;
  row.at(2, 0) = 1.5f;
  AStarOptions o;
  o.cost_lower_bound = 2.0;
  // The first cell the search looks at below the bound is named: (1, 0) costs 3 >= 2 passes,
  // (2, 0) costs 1.5 does not (the start's own cost is never used).
  AStarPlanner planner;
  auto r = planner.Plan(row, {0, 0}, {3, 0}, o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(),
            "cost_lower_bound = 2: must not exceed any non-lethal cell cost (cell (2, 0) costs "
            "1.5)");
  // A bound at or below every cell: found, with the cost of the unbounded search.
  o.cost_lower_bound = 1.0;
  r = planner.Plan(row, {0, 0}, {3, 0}, o);
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(r->found());
  EXPECT_DOUBLE_EQ(r->cost, 3.0 + 1.5 + 1.0);
  // A negative cost the search would enter, with or without a bound.
  row.at(2, 0) = -1.0f;
  r = planner.Plan(row, {0, 0}, {3, 0});
  EXPECT_EQ(r.status().message(), "cell (2, 0) has negative cost -1: costs must be >= 0");
  o.cost_lower_bound = 0.0;
  r = planner.Plan(row, {0, 0}, {3, 0}, o);
  EXPECT_EQ(r.status().message(), "cell (2, 0) has negative cost -1: costs must be >= 0");
  // One it never reaches is not looked at.
  r = planner.Plan(row, {0, 0}, {1, 0}, o);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->found());
}

TEST(AStarTest, NaNCostIsLethalAndBlocksCorners) {
  CostGrid c = Uniform(2, 2, 1.0f);
  c.at(1, 0) = std::numeric_limits<float>::quiet_NaN();
  auto r = PlanAStar(c, {0, 0}, {1, 1});
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(r->found());
  EXPECT_EQ(r->path_cells, (std::vector<Cell>{{0, 0}, {0, 1}, {1, 1}}));  // no squeeze past NaN
  EXPECT_DOUBLE_EQ(r->cost, 2.0);
  r = PlanAStar(c, {0, 0}, {1, 0});
  EXPECT_EQ(r->termination, AStarTermination::kGoalBlocked);
  EXPECT_EQ(r->message, "goal cell (1, 0) is lethal (cost nan)");
}

TEST(AStarTest, ExpansionLimit) {
  AStarOptions o;
  o.max_expansions = 3;
  auto r = PlanAStar(Uniform(10, 1, 1.0f), {0, 0}, {9, 0}, o);
  EXPECT_EQ(r->termination, AStarTermination::kExpansionLimit);
  EXPECT_EQ(r->expansions, 3);
}

// Across a uniform room every cell between the straight and the diagonal leg of an octile path
// has the same f (here 60 x 140 cells): the tie rule (h weighed by 1 + kAStarTieBreak) takes the
// one nearer the goal first, so the search runs down one optimal path instead of flooding the
// band of equal f. Same with eps > 1, and on a 5 cm grid, whose f values are not integers.
TEST(AStarTest, TiesInFGoTowardTheGoal) {
  for (const double res : {1.0, 0.05}) {
    for (const double eps : {1.0, 1.5}) {
      AStarOptions o;
      o.eps = eps;
      auto r = PlanAStar(Uniform(200, 100, 1.0f, res), {0, 0}, {199, 60}, o);
      ASSERT_TRUE(r.ok() && r->found());
      EXPECT_EQ(r->path_cells.size(), 200u);
      EXPECT_NEAR(r->cost, res * (139.0 + 60.0 * std::sqrt(2.0)), 1e-4 * res);
      EXPECT_LE(r->expansions, 400) << "res " << res << " eps " << eps;
    }
  }
}

// With eps = 1 the cost equals Dijkstra's; with eps = 2 it is within twice the optimum.
TEST(AStarTest, OptimalOnRandomGridsAgainstDijkstra) {
  core::Rng rng(2024, 7);
  int found = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const int w = static_cast<int>(rng.UniformInt(2, 40));
    const int h = static_cast<int>(rng.UniformInt(2, 40));
    CostGrid c = Uniform(w, h, 1.0f, rng.Uniform(0.05, 1.0));
    const double p_lethal = rng.Uniform(0.0, 0.35);
    for (std::size_t i = 0; i < c.size(); ++i) {
      c[i] = rng.Bernoulli(p_lethal) ? 254.0f : static_cast<float>(rng.Uniform(1.0, 20.0));
    }
    const Cell s{static_cast<int>(rng.UniformInt(0, w - 1)),
                 static_cast<int>(rng.UniformInt(0, h - 1))};
    const Cell t{static_cast<int>(rng.UniformInt(0, w - 1)),
                 static_cast<int>(rng.UniformInt(0, h - 1))};
    c.at(s) = 1.0f;
    c.at(t) = 1.0f;
    const double ref = Dijkstra(c, s, t, 254.0);
    auto r = PlanAStar(c, s, t);
    ASSERT_TRUE(r.ok());
    if (std::isinf(ref)) {
      EXPECT_EQ(r->termination, AStarTermination::kNoPath) << "trial " << trial;
      continue;
    }
    ++found;
    ASSERT_TRUE(r->found()) << "trial " << trial << ": " << r->message;
    // Both sum the same doubles along (possibly different) optimal paths: rounding only.
    EXPECT_NEAR(r->cost, ref, 1e-9 * ref) << "trial " << trial;
    ExpectValidPath(c, *r, s, t);
    // A bound equal to the smallest cost is the same search; a smaller one is still optimal.
    float min_cost = 254.0f;
    for (std::size_t i = 0; i < c.size(); ++i) min_cost = std::min(min_cost, c[i]);
    AStarOptions bounded;
    bounded.cost_lower_bound = min_cost;
    auto rb = PlanAStar(c, s, t, bounded);
    ASSERT_TRUE(rb.ok());
    EXPECT_EQ(rb->path_cells, r->path_cells) << "trial " << trial;
    EXPECT_EQ(rb->expansions, r->expansions) << "trial " << trial;
    bounded.cost_lower_bound = 0.5;
    rb = PlanAStar(c, s, t, bounded);
    ASSERT_TRUE(rb.ok() && rb->found()) << "trial " << trial;
    EXPECT_NEAR(rb->cost, ref, 1e-9 * ref) << "trial " << trial;
    EXPECT_GE(rb->expansions, r->expansions) << "trial " << trial;  // a weaker heuristic
    AStarOptions o;
    o.eps = 2.0;
    auto rw = PlanAStar(c, s, t, o);
    ASSERT_TRUE(rw->found());
    EXPECT_LE(rw->cost, 2.0 * ref + 1e-9) << "trial " << trial;
    EXPECT_GE(rw->cost, ref - 1e-9 * ref) << "trial " << trial;
    ExpectValidPath(c, *rw, s, t);
  }
  EXPECT_GE(found, 30);  // the test exercises found paths, not only no-path cases
}

// Longer paths (5 cm cells, continuous costs): optimal within the tie factor 1 + kAStarTieBreak
// (and the key's 2^-33 relative precision), never below the optimum.
TEST(AStarTest, OptimalWithinTheTieFactorOnLargerGrids) {
  core::Rng rng(88, 2);
  int found = 0;
  for (int trial = 0; trial < 3; ++trial) {
    CostGrid c = Uniform(200, 150, 1.0f, 0.05);
    for (std::size_t i = 0; i < c.size(); ++i) {
      c[i] = rng.Bernoulli(0.2) ? 254.0f : static_cast<float>(rng.Uniform(1.0, 10.0));
    }
    c.at(0, 0) = 1.0f;
    c.at(199, 149) = 1.0f;
    const double ref = Dijkstra(c, {0, 0}, {199, 149}, 254.0);
    if (std::isinf(ref)) continue;
    auto r = PlanAStar(c, {0, 0}, {199, 149});
    ASSERT_TRUE(r->found()) << "trial " << trial;
    ++found;
    EXPECT_LE(r->cost, ref * (1.0 + kAStarTieBreak) + 1e-9 * ref) << "trial " << trial;
    EXPECT_GE(r->cost, ref - 1e-9 * ref) << "trial " << trial;  // never below the optimum
    ExpectValidPath(c, *r, {0, 0}, {199, 149});
  }
  EXPECT_GE(found, 2);
}

TEST(AStarTest, DeterministicAcrossRuns) {
  core::Rng rng(5, 0);
  CostGrid c = Uniform(60, 40, 1.0f);
  for (std::size_t i = 0; i < c.size(); ++i) c[i] = rng.Bernoulli(0.2) ? 254.0f : 1.0f;
  c.at(0, 0) = 1.0f;
  c.at(59, 39) = 1.0f;
  auto a = PlanAStar(c, {0, 0}, {59, 39});
  auto b = PlanAStar(c, {0, 0}, {59, 39});
  ASSERT_EQ(a->termination, b->termination);
  EXPECT_EQ(a->path_cells, b->path_cells);
  EXPECT_EQ(a->cost, b->cost);
  EXPECT_EQ(a->expansions, b->expansions);
}

TEST(AStarTest, ReusedPlannerMatchesFreshSearches) {
  core::Rng rng(9, 3);
  AStarPlanner planner;
  for (int trial = 0; trial < 5; ++trial) {
    const int w = static_cast<int>(rng.UniformInt(5, 30));
    const int h = static_cast<int>(rng.UniformInt(5, 30));
    CostGrid c = Uniform(w, h, 1.0f);
    for (std::size_t i = 0; i < c.size(); ++i) {
      c[i] = rng.Bernoulli(0.2) ? 254.0f : static_cast<float>(rng.Uniform(1.0, 5.0));
    }
    c.at(0, 0) = 1.0f;
    c.at(w - 1, h - 1) = 1.0f;
    auto fresh = PlanAStar(c, {0, 0}, {w - 1, h - 1});
    auto reused = planner.Plan(c, {0, 0}, {w - 1, h - 1});
    ASSERT_EQ(fresh->termination, reused->termination) << "trial " << trial;
    EXPECT_EQ(fresh->path_cells, reused->path_cells) << "trial " << trial;
    EXPECT_EQ(fresh->cost, reused->cost) << "trial " << trial;
    EXPECT_EQ(fresh->expansions, reused->expansions) << "trial " << trial;
  }
}

// The planner resets only the cells the previous search touched: searches on same-size grids
// whose contents change, after searches that ended early (limit, BadInput, no path), with and
// without a bound, match fresh searches.
TEST(AStarTest, ReusedPlannerOnChangingGridsOfOneSize) {
  core::Rng rng(31, 4);
  AStarPlanner planner;
  for (int trial = 0; trial < 40; ++trial) {
    CostGrid c = Uniform(25, 18, 1.0f, 0.1);
    const double p_lethal = rng.Uniform(0.0, 0.45);
    for (std::size_t i = 0; i < c.size(); ++i) {
      c[i] = rng.Bernoulli(p_lethal) ? 254.0f : static_cast<float>(rng.Uniform(1.0, 4.0));
    }
    if (trial % 7 == 3) c[rng.UniformInt(0, static_cast<std::int64_t>(c.size()) - 1)] = -2.0f;
    const Cell s{static_cast<int>(rng.UniformInt(0, 24)), static_cast<int>(rng.UniformInt(0, 17))};
    const Cell t{static_cast<int>(rng.UniformInt(0, 24)), static_cast<int>(rng.UniformInt(0, 17))};
    c.at(s) = 1.0f;
    c.at(t) = 1.0f;
    AStarOptions o;
    if (trial % 5 == 1) o.max_expansions = 20;
    if (trial % 2 == 0) o.cost_lower_bound = 1.0;
    if (trial % 3 == 0) o.eps = 1.5;
    auto fresh = PlanAStar(c, s, t, o);
    auto reused = planner.Plan(c, s, t, o);
    ASSERT_EQ(fresh.ok(), reused.ok()) << "trial " << trial;
    if (!fresh.ok()) {
      EXPECT_EQ(fresh.status().message(), reused.status().message()) << "trial " << trial;
      continue;
    }
    ASSERT_EQ(fresh->termination, reused->termination) << "trial " << trial;
    EXPECT_EQ(fresh->path_cells, reused->path_cells) << "trial " << trial;
    EXPECT_EQ(fresh->expansions, reused->expansions) << "trial " << trial;
    EXPECT_EQ(fresh->message, reused->message) << "trial " << trial;
  }
}

// The planner (one reused planner, and fresh ones) against ReferenceAStar on 3000 random grids:
// sizes 1..40 (the planner's buffers are laid out anew when the size changes), continuous costs,
// few distinct integer costs and uniform costs (exact ties in f), zero costs (h = 0), NaN and
// over-lethal cells, negative cells, eps in [1, 3], with and without a bound (exact, smaller, too
// large), expansion limits.
TEST(AStarTest, SameSearchAsAPlainReferenceOnRandomGrids) {
  core::Rng rng(4242, 5);
  AStarPlanner planner;
  int found = 0, limited = 0, bad = 0, no_path = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int w = static_cast<int>(rng.UniformInt(1, 40));
    const int h = static_cast<int>(rng.UniformInt(1, 40));
    // Resolutions 1 and 0.5 with integer costs make exact ties in f (broken by h, then index).
    const int res_mode = static_cast<int>(rng.UniformInt(0, 2));
    CostGrid c = Uniform(w, h, 1.0f,
                         res_mode == 0   ? 1.0
                         : res_mode == 1 ? 0.5
                                         : rng.Uniform(0.05, 1.0));
    const double p_lethal = rng.Uniform(0.0, 0.4);
    const int mode = static_cast<int>(rng.UniformInt(0, 4));
    for (std::size_t i = 0; i < c.size(); ++i) {
      float v = 0.0f;
      if (mode == 0) v = static_cast<float>(rng.Uniform(1.0, 20.0));
      if (mode == 1) v = static_cast<float>(rng.UniformInt(1, 3));
      if (mode == 2) v = static_cast<float>(rng.UniformInt(0, 2));
      if (mode == 3) v = static_cast<float>(rng.Uniform(0.5, 250.0));
      if (mode == 4) v = 1.0f;
      c[i] = rng.Bernoulli(p_lethal) ? (rng.Bernoulli(0.5) ? 254.0f : 1e6f) : v;
      if (rng.Bernoulli(0.002)) c[i] = std::numeric_limits<float>::quiet_NaN();
    }
    if (trial % 97 == 5) c[rng.UniformInt(0, static_cast<std::int64_t>(c.size()) - 1)] = -1.0f;
    const Cell s{static_cast<int>(rng.UniformInt(0, w - 1)),
                 static_cast<int>(rng.UniformInt(0, h - 1))};
    const Cell t{static_cast<int>(rng.UniformInt(0, w - 1)),
                 static_cast<int>(rng.UniformInt(0, h - 1))};
    if (!rng.Bernoulli(0.05)) c.at(s) = 1.0f;
    if (!rng.Bernoulli(0.05)) c.at(t) = 1.0f;
    AStarOptions o;
    const int eps_mode = static_cast<int>(rng.UniformInt(0, 3));
    o.eps = eps_mode == 0 ? 1.0 : eps_mode == 1 ? 2.0 : rng.Uniform(1.0, 3.0);
    const int bound_mode = static_cast<int>(rng.UniformInt(0, 3));
    if (bound_mode == 1) o.cost_lower_bound = 0.0;
    if (bound_mode == 2) o.cost_lower_bound = mode == 3 ? 0.5 : mode == 2 ? 0.0 : 1.0;
    if (bound_mode == 3) o.cost_lower_bound = 1.5;  // too large for most grids: BadInput
    if (rng.Bernoulli(0.1)) o.max_expansions = rng.UniformInt(1, 50);
    const ReferenceOutcome ref = ReferenceAStar(c, s, t, o);
    const std::string what = "trial " + std::to_string(trial);
    ExpectSameAsReference(planner.Plan(c, s, t, o), ref, what + " (reused planner)");
    if (trial % 10 == 0) ExpectSameAsReference(PlanAStar(c, s, t, o), ref, what + " (fresh)");
    if (HasFailure()) return;
    if (ref.bad_input) {
      ++bad;
    } else if (ref.termination == AStarTermination::kFound) {
      ++found;
    } else if (ref.termination == AStarTermination::kExpansionLimit) {
      ++limited;
    } else if (ref.termination == AStarTermination::kNoPath) {
      ++no_path;
    }
  }
  // Every kind of outcome is exercised.
  EXPECT_GE(found, 1000);
  EXPECT_GE(limited, 50);
  EXPECT_GE(bad, 50);
  EXPECT_GE(no_path, 50);
}

// Larger grids like the benchmark's (random costs 1-10 or uniform, 15 % lethal), corner to
// corner with eps 1 and 1.5: long searches whose open list is thousands of cells.
TEST(AStarTest, SameSearchAsAPlainReferenceOnLargerGrids) {
  AStarPlanner planner;
  for (int kind = 0; kind < 2; ++kind) {
    CostGrid c = Uniform(300, 250, 1.0f, 0.05);
    core::Rng rng(1000, static_cast<std::uint64_t>(kind));
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (rng.Bernoulli(0.15)) {
        c[i] = 254.0f;
      } else if (kind == 0) {
        c[i] = static_cast<float>(rng.Uniform(1.0, 10.0));
      }
    }
    c.at(0, 0) = 1.0f;
    c.at(299, 249) = 1.0f;
    for (const double eps : {1.0, 1.5}) {
      AStarOptions o;
      o.eps = eps;
      const ReferenceOutcome ref = ReferenceAStar(c, {0, 0}, {299, 249}, o);
      ASSERT_EQ(ref.termination, AStarTermination::kFound);
      ExpectSameAsReference(planner.Plan(c, {0, 0}, {299, 249}, o), ref,
                            "kind " + std::to_string(kind) + " eps " + std::to_string(eps));
      o.cost_lower_bound = 1.0;
      ExpectSameAsReference(
          planner.Plan(c, {0, 0}, {299, 249}, o), ref,
          "kind " + std::to_string(kind) + " eps " + std::to_string(eps) + " bound");
    }
  }
}

// Costs over six orders of magnitude (log-uniform in [1e-3, 200]), so the heuristic's cost floor
// is near zero and f spreads over many octaves (the key's truncated f' must order them as the
// reference does), and with eps up to 4 f falls along a search. The planner must still take the
// reference's steps exactly.
TEST(AStarTest, SameSearchAsAPlainReferenceWithCostsOverManyOctaves) {
  AStarPlanner planner;
  core::Rng rng(77, 3);
  for (int trial = 0; trial < 6; ++trial) {
    CostGrid c = Uniform(160, 120, 1.0f, trial % 2 == 0 ? 0.05 : 1.0);
    for (std::size_t i = 0; i < c.size(); ++i) {
      c[i] =
          rng.Bernoulli(0.1) ? 254.0f : static_cast<float>(std::pow(10.0, rng.Uniform(-3.0, 2.3)));
    }
    const Cell s{static_cast<int>(rng.UniformInt(0, 159)),
                 static_cast<int>(rng.UniformInt(0, 119))};
    const Cell t{static_cast<int>(rng.UniformInt(0, 159)),
                 static_cast<int>(rng.UniformInt(0, 119))};
    c.at(s) = 1.0f;
    c.at(t) = 1.0f;
    for (const double eps : {1.0, 1.5, 4.0}) {
      AStarOptions o;
      o.eps = eps;
      const ReferenceOutcome ref = ReferenceAStar(c, s, t, o);
      ExpectSameAsReference(planner.Plan(c, s, t, o), ref,
                            "trial " + std::to_string(trial) + " eps " + std::to_string(eps));
    }
  }
}

TEST(AStarTest, HeuristicReducesExpansionsOnOpenGrid) {
  CostGrid c = Uniform(50, 50, 1.0f);
  auto r = PlanAStar(c, {0, 25}, {49, 25});
  ASSERT_TRUE(r->found());
  EXPECT_NEAR(r->cost, 49.0, 1e-9);
  // Ties in f go to the smaller h, so the search runs straight to the goal.
  EXPECT_EQ(r->expansions, 50);
}

}  // namespace
}  // namespace sketchnav::plan
