// Google Benchmark programs for lib/plan (issue 4, "Speed"). Not run by `make test`.
//   BM_AStar1000/<kind>: A* corner to corner on a 1000 x 1000 grid (5 cm cells, 50 m x 50 m);
//   the counter expansions_per_s is the figure of merit (target >= 10 M/s). No cost bound is
//   given, so each search first scans the grid for its smallest cost (O(cells)).
//   BM_AStar1000Bound/<kind>: the same with AStarOptions::cost_lower_bound = 1 (the grids'
//   smallest cost, as the agent passes the neutral cost c_n): same searches, no O(cells) set-up.
//   BM_AStar1000Eps15/<kind>: the same with eps = 1.5 and the bound, as the agent searches (f is
//   not monotone along a weighted search: an open list tuned for eps = 1 alone can lose here).
//   BM_AStar1000Building/<eps x 10>: the same 1000 x 1000 size on a floor plan: 10 x 10 rooms of
//   5 m with 15 cm walls, a 1 m door in every wall between neighbouring rooms, furniture blocks,
//   and the planning cost the agent searches (inflation of docs/method.md sec. 2 with the default
//   options, plus c_n = 1, passed as the bound); corner room to corner room: a search of the
//   agent's kind over a whole floor (walls, not the i.i.d. lethal cells of the grids above).
//   The A* rows are the median of 5 repetitions.
//   BM_MincoCostGradient: MINCO solve + jerk energy + gradient propagation for 10 pieces.
//   BM_OptimizeTrajectory: one full guide-driven optimisation (4 pieces, a pillar beside the
//   guide).
//   BM_SafetyCheck: CheckTrajectoryClearance on a 10-piece, 10 m trajectory (default spacing).
//   BM_SelectGoal: goal selection on the 1000 x 1000 grid (dominated by the O(cells) flood fill).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>

#include "sketchnav/core/rng.hpp"
#include "sketchnav/map/grid2d.hpp"
#include "sketchnav/map/inflation.hpp"
#include "sketchnav/map/plan_cost.hpp"
#include "sketchnav/plan/astar.hpp"
#include "sketchnav/plan/goal.hpp"
#include "sketchnav/plan/minco.hpp"
#include "sketchnav/plan/optimizer.hpp"
#include "sketchnav/plan/safety.hpp"

namespace {

using sketchnav::map::CostGrid;

// kind 0: random costs in [1, 10] with 15 % lethal cells (the heuristic is weak: most of the grid
// is expanded); kind 1: uniform cost with 15 % lethal cells; kind 2: open uniform grid (the
// search runs straight to the goal: the time is the O(cells) set-up).
CostGrid MakeGrid(int kind) {
  sketchnav::map::GridGeometry g;
  g.resolution_m = 0.05;
  g.width = 1000;
  g.height = 1000;
  CostGrid c(g, 1.0f);
  sketchnav::core::Rng rng(1000, static_cast<std::uint64_t>(kind));
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (kind < 2 && rng.Bernoulli(0.15)) {
      c[i] = 254.0f;
    } else if (kind == 0) {
      c[i] = static_cast<float>(rng.Uniform(1.0, 10.0));
    }
  }
  c.at(0, 0) = 1.0f;
  c.at(999, 999) = 1.0f;
  return c;
}

// Repeated searches from `start` to `goal`, with the counters expansions and expansions_per_s.
void RunAStar(benchmark::State& state, const CostGrid& grid, const sketchnav::map::Cell& start,
              const sketchnav::map::Cell& goal, const sketchnav::plan::AStarOptions& options) {
  std::int64_t expansions = 0;
  sketchnav::plan::AStarPlanner planner;  // buffers reused, as in a replanning loop
  for (auto _ : state) {
    auto r = planner.Plan(grid, start, goal, options);
    if (!r.ok() || !r->found()) {
      state.SkipWithError("no path");
      return;
    }
    expansions += r->expansions;
    benchmark::DoNotOptimize(r->cost);
  }
  state.counters["expansions"] =
      benchmark::Counter(static_cast<double>(expansions), benchmark::Counter::kAvgIterations);
  state.counters["expansions_per_s"] =
      benchmark::Counter(static_cast<double>(expansions), benchmark::Counter::kIsRate);
}

void AStar1000(benchmark::State& state, const sketchnav::plan::AStarOptions& options) {
  RunAStar(state, MakeGrid(static_cast<int>(state.range(0))), {0, 0}, {999, 999}, options);
}
void BM_AStar1000(benchmark::State& state) { AStar1000(state, {}); }
// The A* figures are the median of 5 repetitions (make bench keeps the median rows): the VM this
// is developed on switches between two speeds ~35 % apart, and a single run may catch either.
void Repeated(benchmark::internal::Benchmark* b) {
  b->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
}
BENCHMARK(BM_AStar1000)->Arg(0)->Arg(1)->Arg(2)->Apply(Repeated);

void BM_AStar1000Bound(benchmark::State& state) {
  sketchnav::plan::AStarOptions options;
  options.cost_lower_bound = 1.0;  // MakeGrid's smallest cost
  AStar1000(state, options);
}
BENCHMARK(BM_AStar1000Bound)->Arg(0)->Arg(1)->Arg(2)->Apply(Repeated);

void BM_AStar1000Eps15(benchmark::State& state) {
  sketchnav::plan::AStarOptions options;
  options.eps = 1.5;               // the agent's default (AgentOptions::astar)
  options.cost_lower_bound = 1.0;  // as the agent passes c_n
  AStar1000(state, options);
}
BENCHMARK(BM_AStar1000Eps15)->Arg(0)->Arg(1)->Apply(Repeated);

// The floor plan of BM_AStar1000Building (see the top of the file).
CostGrid MakeBuildingGrid() {
  sketchnav::map::GridGeometry g;
  g.resolution_m = 0.05;
  g.width = 1000;
  g.height = 1000;
  sketchnav::map::OccupancyGrid occ(g, 0);
  auto block = [&](int x0, int y0, int x1, int y1) {  // [x0, x1) x [y0, y1), clipped
    for (int y = std::max(0, y0); y < std::min(g.height, y1); ++y) {
      for (int x = std::max(0, x0); x < std::min(g.width, x1); ++x) occ.at(x, y) = 1;
    }
  };
  constexpr int kRoom = 100;  // 5 m
  constexpr int kWall = 3;    // 15 cm
  constexpr int kDoor = 20;   // 1 m
  sketchnav::core::Rng rng(1000, 7);
  for (int k = 0; k <= 10; ++k) {  // wall lines x = k * kRoom and y = k * kRoom
    block(k * kRoom - 1, 0, k * kRoom - 1 + kWall, g.height);
    block(0, k * kRoom - 1, g.width, k * kRoom - 1 + kWall);
  }
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) {
      const int x0 = i * kRoom;
      const int y0 = j * kRoom;
      // Doors into the room to the right and the room above, at a random place along the wall.
      auto door_at = [&]() { return static_cast<int>(rng.UniformInt(15, kRoom - 15 - kDoor)); };
      if (i < 9) {
        const int d = door_at();
        for (int y = y0 + d; y < y0 + d + kDoor; ++y) {
          for (int x = x0 + kRoom - 1; x < x0 + kRoom - 1 + kWall; ++x) occ.at(x, y) = 0;
        }
      }
      if (j < 9) {
        const int d = door_at();
        for (int x = x0 + d; x < x0 + d + kDoor; ++x) {
          for (int y = y0 + kRoom - 1; y < y0 + kRoom - 1 + kWall; ++y) occ.at(x, y) = 0;
        }
      }
      // Two pieces of furniture (0.5-1.5 m) away from the doors' 1 m approach.
      for (int f = 0; f < 2; ++f) {
        const int w = static_cast<int>(rng.UniformInt(10, 30));
        const int h = static_cast<int>(rng.UniformInt(10, 30));
        const int fx = x0 + static_cast<int>(rng.UniformInt(25, kRoom - 25 - w));
        const int fy = y0 + static_cast<int>(rng.UniformInt(25, kRoom - 25 - h));
        block(fx, fy, fx + w, fy + h);
      }
    }
  }
  const sketchnav::map::CellWindow all{0, 0, g.width, g.height};
  const CostGrid base = sketchnav::map::ComputeBaseCost(occ, all, {});
  return *sketchnav::map::ComputePlanCost(base, CostGrid(g, 0.0f), {});
}

void BM_AStar1000Building(benchmark::State& state) {
  sketchnav::plan::AStarOptions options;
  options.eps = static_cast<double>(state.range(0)) / 10.0;
  options.cost_lower_bound = 1.0;  // c_n, as the agent passes it
  RunAStar(state, MakeBuildingGrid(), {12, 12}, {987, 987}, options);
}
BENCHMARK(BM_AStar1000Building)->Arg(10)->Arg(15)->Apply(Repeated);

void BM_MincoCostGradient(benchmark::State& state) {
  using sketchnav::core::Vec3;
  sketchnav::plan::BoundaryState head, tail;
  tail.p_m = Vec3(10.0, 0.0, 1.0);
  const int m = 10;
  Eigen::Matrix3Xd q(3, m - 1);
  for (int j = 0; j < m - 1; ++j) q.col(j) = Vec3(j + 1.0, 0.3 * (j % 2), 1.0);
  const Eigen::VectorXd t = Eigen::VectorXd::Constant(m, 1.0);
  for (auto _ : state) {
    auto traj = sketchnav::plan::MincoS3::Create(head, tail, q, t);
    const auto g = traj->Propagate(traj->JerkEnergyPartials());
    benchmark::DoNotOptimize(traj->JerkEnergy());
    benchmark::DoNotOptimize(g.durations[0]);
  }
}
BENCHMARK(BM_MincoCostGradient)->Unit(benchmark::kMicrosecond);

void BM_OptimizeTrajectory(benchmark::State& state) {
  using sketchnav::core::Vec3;
  sketchnav::plan::BoundaryState head, tail;
  head.p_m = Vec3(0.0, 0.0, 1.0);
  tail.p_m = Vec3(4.0, 0.0, 1.0);
  Eigen::Matrix3Xd ref(3, 3);
  ref << 1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0;
  const sketchnav::plan::DistanceField field = [](const Vec3& p) {
    const Eigen::Vector2d d(p.x() - 2.0, p.y() - 0.35);
    const double n = d.norm();
    return sketchnav::plan::DistanceSample{n - 0.2, Vec3(d.x() / n, d.y() / n, 0.0)};
  };
  int iterations = 0;
  for (auto _ : state) {
    auto r = sketchnav::plan::OptimizeTrajectory(head, tail, ref, field);
    iterations = r->iterations;
    benchmark::DoNotOptimize(r->final.total);
  }
  state.counters["lbfgs_iterations"] = iterations;
}
BENCHMARK(BM_OptimizeTrajectory)->Unit(benchmark::kMillisecond);

void BM_SafetyCheck(benchmark::State& state) {
  using sketchnav::core::Vec3;
  sketchnav::plan::BoundaryState head, tail;
  tail.p_m = Vec3(10.0, 0.0, 1.0);
  head.p_m = Vec3(0.0, 0.0, 1.0);
  const int m = 10;
  Eigen::Matrix3Xd q(3, m - 1);
  for (int j = 0; j < m - 1; ++j) q.col(j) = Vec3(j + 1.0, 0.3 * (j % 2), 1.0);
  const auto traj =
      sketchnav::plan::MincoS3::Create(head, tail, q, Eigen::VectorXd::Constant(m, 1.0));
  const sketchnav::plan::DistanceField field = [](const Vec3& p) {
    const Eigen::Vector2d d(p.x() - 5.0, p.y() - 1.0);
    const double n = d.norm();
    return sketchnav::plan::DistanceSample{n - 0.2, Vec3(d.x() / n, d.y() / n, 0.0)};
  };
  std::int64_t samples = 0;
  for (auto _ : state) {
    auto r = sketchnav::plan::CheckTrajectoryClearance(*traj, field, {}, 0.0);
    samples = r->samples;
    benchmark::DoNotOptimize(r->min_clearance_m);
  }
  state.counters["samples"] = static_cast<double>(samples);
}
BENCHMARK(BM_SafetyCheck)->Unit(benchmark::kMicrosecond);

void BM_SelectGoal(benchmark::State& state) {
  using sketchnav::core::Vec2;
  const CostGrid grid = MakeGrid(1);
  sketchnav::plan::GoalRegion region;
  region.id = "r1";
  region.polygon.outer = {Vec2(25.0, 25.0), Vec2(50.0, 25.0), Vec2(50.0, 50.0), Vec2(25.0, 50.0)};
  region.task_point_m = Vec2(37.5, 37.5);
  region.entrances.push_back({"d1", Vec2(25.0, 30.0), Vec2(25.0, 31.0)});
  for (auto _ : state) {
    auto r = sketchnav::plan::SelectGoal(grid, {0, 0}, region, false);
    benchmark::DoNotOptimize(r->cell);
  }
}
BENCHMARK(BM_SelectGoal)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
