// Google Benchmark program for lib/agent (issue 4, "Speed"). Not run by `make test`.
//   BM_AgentStep/<points>: one full Agent::Step on the six-rooms sample while the UAV flies the
//   mission r1 -> r4 -> r2 -> r5 -> r3 -> r6 from r3 (perfect tracking, 10 Hz steps, default
//   replan period 0.2 s: every other step replans), with a LiDAR-like cloud of <points> points
//   (wall surfaces within 8 m, z in [1, 2] m) at every step. CPU time of the Step only.
//   BM_ReplanCycle/<points>: the same flight with a replan forced at every step, so every Step is
//   a full replanning cycle (map update + local 3D map + A* + pruning/smoothing + optimisation +
//   safety check). Each step's thread CPU time is measured; the counters report the median, p99
//   and maximum in ms over the whole mission (targets: median <= 2 ms, p99 <= 10 ms), plus the
//   mean A* expansions (over the cycles that ran A*) and L-BFGS iterations per cycle. eps_x10:
//   A*'s eps times 10 (the agent's default is 1.5); astar_every_cycle = 1: guide_period_s = 0, so
//   every cycle runs A* (the "map update + A* + optimisation"); 0: the default
//   guide_period_s = 1 s (A* about every fifth cycle, the others re-optimise on the guide).

#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdint>
#include <string>
#include <vector>

#include "sketchnav/agent/agent.hpp"
#include "sketchnav/core/check.hpp"
#include "sketchnav/core/rng.hpp"
#include "sketchnav/graph/io.hpp"
#include "sketchnav/map/structural_layer.hpp"

namespace {

using sketchnav::agent::Agent;
using sketchnav::agent::AgentInputs;
using sketchnav::agent::AgentOptions;
using sketchnav::agent::AgentOutputs;
using sketchnav::core::Vec2;
using sketchnav::core::Vec3;

const sketchnav::graph::RegionGraph& Graph() {
  static const sketchnav::graph::RegionGraph g = [] {
    auto r = sketchnav::graph::ReadGraphFile(std::string(SKETCHNAV_TEST_DATA_DIR) +
                                             "/agent/six-rooms.graph.json");
    SKETCHNAV_CHECK(r.ok());
    return std::move(r).value();
  }();
  return g;
}

// Wall-surface cells (lethal structural cells with a free 4-neighbour), world centres.
const std::vector<Vec2>& WallSurface() {
  static const std::vector<Vec2> cells = [] {
    auto layer = sketchnav::map::BuildStructuralLayer(Graph(), "f0",
                                                      sketchnav::core::Pose2::Identity(), {});
    SKETCHNAV_CHECK(layer.ok());
    const auto& c = layer->cost;
    std::vector<Vec2> out;
    for (int y = 1; y + 1 < c.height(); ++y) {
      for (int x = 1; x + 1 < c.width(); ++x) {
        if (c.at(x, y) < 254.0f) continue;
        if (c.at(x - 1, y) < 254.0f || c.at(x + 1, y) < 254.0f || c.at(x, y - 1) < 254.0f ||
            c.at(x, y + 1) < 254.0f) {
          out.push_back(c.geometry().CellCenter({x, y}));
        }
      }
    }
    return out;
  }();
  return cells;
}

// A LiDAR-like cloud: `n` points on wall surfaces within 8 m of p, z uniform in [1, 2] m.
std::vector<Eigen::Vector3d> MakeCloud(const Vec3& p, int n, sketchnav::core::Rng* rng) {
  std::vector<Vec2> near;
  for (const Vec2& c : WallSurface()) {
    if ((c - p.head<2>()).norm() <= 8.0) near.push_back(c);
  }
  std::vector<Eigen::Vector3d> pts;
  if (near.empty()) return pts;
  pts.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Vec2& c =
        near[static_cast<std::size_t>(rng->UniformInt(0, static_cast<std::int64_t>(near.size()) - 1))];
    pts.emplace_back(c.x() + rng->Uniform(-0.025, 0.025), c.y() + rng->Uniform(-0.025, 0.025),
                     rng->Uniform(1.0, 2.0));
  }
  return pts;
}

// System (kernel) CPU time of this thread: page faults and the like, counted in the CPU time.
double ThreadSysSeconds() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return static_cast<double>(u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_stime.tv_usec);
}

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// One UAV flying the mission with perfect tracking; restarts when done.
class Flight {
 public:
  Flight(const AgentOptions& options, int points) : options_(options), points_(points) {
    Restart();
  }

  // Prepares the inputs of the next step (not timed).
  const AgentInputs& Next() {
    in_.t_s = k_ * 0.1;
    in_.odometry = odo_;
    in_.cloud.reset();
    if (points_ > 0) in_.cloud = sketchnav::agent::CloudInput{odo_.p_m, MakeCloud(odo_.p_m, points_, &rng_)};
    return in_;
  }
  // Runs the step (timed by the caller).
  sketchnav::core::Result<AgentOutputs> Step() { return agent_->Step(in_); }
  // Integrates the command (not timed).
  void Advance(const AgentOutputs& out) {
    ++k_;
    const double tn = k_ * 0.1;
    if (out.mission_done || k_ > 4000) {
      Restart();
      return;
    }
    if (!out.hover) {
      odo_.p_m = out.trajectory.Evaluate(tn - out.trajectory_t0_s, 0);
      odo_.v_mps = out.trajectory.Evaluate(tn - out.trajectory_t0_s, 1);
      odo_.a_mps2 = out.trajectory.Evaluate(tn - out.trajectory_t0_s, 2);
    } else {
      odo_.p_m = out.command.p_m;
      odo_.v_mps = Vec3::Zero();
      odo_.a_mps2 = Vec3::Zero();
    }
  }
  int restarts() const { return restarts_; }

 private:
  void Restart() {
    sketchnav::agent::AgentMission m;
    m.sequence = {"r1", "r4", "r2", "r5", "r3", "r6"};
    auto a = Agent::Create(Graph(), sketchnav::core::Pose2::Identity(), m, options_);
    SKETCHNAV_CHECK(a.ok());
    agent_.emplace(std::move(a).value());
    const Vec2 tp = Graph().FindRegion("r3")->task_point;
    odo_ = {};
    odo_.p_m = Vec3(tp.x(), tp.y(), 1.5);
    k_ = 0;
    ++restarts_;
  }

  AgentOptions options_;
  int points_;
  std::optional<Agent> agent_;
  sketchnav::agent::Odometry odo_;
  AgentInputs in_;
  int k_ = 0;
  int restarts_ = -1;
  sketchnav::core::Rng rng_{20000, 4};
};

void BM_AgentStep(benchmark::State& state) {
  Flight flight(AgentOptions{}, static_cast<int>(state.range(0)));
  std::int64_t replans = 0, steps = 0;
  for (auto _ : state) {
    state.PauseTiming();
    flight.Next();
    state.ResumeTiming();
    auto out = flight.Step();
    state.PauseTiming();
    SKETCHNAV_CHECK(out.ok());
    replans += out->trace.replanned ? 1 : 0;
    ++steps;
    flight.Advance(*out);
    state.ResumeTiming();
  }
  state.counters["replan_share"] = static_cast<double>(replans) / static_cast<double>(steps);
  state.counters["mission_restarts"] = flight.restarts();
}
BENCHMARK(BM_AgentStep)->Arg(20000)->Unit(benchmark::kMillisecond)->Iterations(400);

void BM_ReplanCycle(benchmark::State& state) {
  AgentOptions options;
  options.replan_period_s = 1e-9;  // every step replans
  options.astar.eps = 0.1 * static_cast<double>(state.range(1));
  if (state.range(2) != 0) options.guide_period_s = 0.0;  // A* in every cycle
  const int points = static_cast<int>(state.range(0));
  std::vector<double> ms;
  double expansions = 0.0, iterations = 0.0, sys_ms = 0.0;
  int cycles = 0, guides = 0, missions = 0;
  for (auto _ : state) {
    // One whole mission per benchmark iteration; each step timed on the thread's CPU clock.
    Flight flight(options, points);
    for (int k = 0; k < 4000; ++k) {
      flight.Next();
      const double t0 = ThreadCpuSeconds();
      const double s0 = ThreadSysSeconds();
      auto out = flight.Step();
      const double t1 = ThreadCpuSeconds();
      sys_ms += 1e3 * (ThreadSysSeconds() - s0);
      SKETCHNAV_CHECK(out.ok());
      if (1e3 * (t1 - t0) > 20.0) {
        std::fprintf(stderr,
                     "step %d: %.1f ms CPU (%.1f ms system); guide %d, %lld expansions, %d "
                     "evaluations, %lld safety samples\n",
                     k, 1e3 * (t1 - t0), 1e3 * (ThreadSysSeconds() - s0),
                     out->trace.guide_replanned ? 1 : 0,
                     static_cast<long long>(out->trace.astar_expansions),
                     out->trace.optimizer_evaluations,
                     static_cast<long long>(out->trace.safety_samples));
      }
      if (out->trace.replanned && out->trace.optimized) {
        ms.push_back(1e3 * (t1 - t0));
        if (out->trace.guide_replanned) {
          expansions += static_cast<double>(out->trace.astar_expansions);
          ++guides;
        }
        iterations += out->trace.optimizer_iterations;
        ++cycles;
      }
      if (out->mission_done) break;
      flight.Advance(*out);
    }
    ++missions;
  }
  std::sort(ms.begin(), ms.end());
  auto pct = [&](double q) {
    if (ms.empty()) return 0.0;
    return ms[std::min(ms.size() - 1, static_cast<std::size_t>(q * static_cast<double>(ms.size())))];
  };
  state.counters["cycles"] = cycles;
  state.counters["median_ms"] = pct(0.5);
  state.counters["p99_ms"] = pct(0.99);
  state.counters["max_ms"] = ms.empty() ? 0.0 : ms.back();
  state.counters["astar_share"] = cycles > 0 ? static_cast<double>(guides) / cycles : 0.0;
  state.counters["astar_expansions"] = guides > 0 ? expansions / guides : 0.0;
  state.counters["lbfgs_iterations"] = cycles > 0 ? iterations / cycles : 0.0;
  state.counters["missions"] = missions;
  state.counters["sys_ms_total"] = sys_ms;
}
BENCHMARK(BM_ReplanCycle)
    ->ArgNames({"points", "eps_x10", "astar_every_cycle"})
    ->Args({0, 15, 1})
    ->Args({0, 10, 1})
    ->Args({0, 30, 1})
    ->Args({0, 15, 0})
    ->Args({20000, 15, 1})
    ->Args({20000, 15, 0})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
