// Speed of the alignment stages (lib/align) on a 20k-point synthetic scan of a 40 x 22 m office
// floor, one core; and a success / accuracy sweep over random unknown poses (counters).
// The full accuracy benchmark with the LiDAR simulator lives elsewhere; this one isolates the
// stages of Align so that each can be timed on its own.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "stages.hpp"
#include "sketchnav/align/align.hpp"
#include "sketchnav/core/rng.hpp"
#include "sketchnav/graph/walls.hpp"

namespace sketchnav::align {
namespace {

using core::Pose2;
using core::Vec2;

constexpr double kPi = 3.14159265358979323846;

core::Ring Rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

// A corridor [0, 40] x [9, 12] with rooms of random widths (3..6 m) and depths south and north.
graph::RegionGraph Office(std::uint64_t seed) {
  core::Rng rng(seed);
  graph::RegionGraph g;
  graph::Floor f;
  f.id = "f0";
  g.floors.push_back(f);
  auto add_region = [&](const core::Ring& ring, graph::RegionKind kind) {
    graph::Region r;
    r.id = "r" + std::to_string(g.regions.size() + 1);
    r.floor = "f0";
    r.kind = kind;
    r.polygon.outer = ring;
    g.regions.push_back(r);
    return r.id;
  };
  const std::string corridor = add_region(Rect(0, 9, 40, 12), graph::RegionKind::kCorridor);
  for (int side = 0; side < 2; ++side) {
    double x = 0.0;
    while (x < 39.0) {
      const double w = std::min(40.0 - x, rng.Uniform(3.0, 6.0));
      const double depth = rng.Uniform(6.0, 9.0);
      const core::Ring ring = side == 0 ? Rect(x, 9.0 - depth, x + w, 9.0)
                                        : Rect(x, 12.0, x + w, 12.0 + depth);
      const std::string id = add_region(ring, graph::RegionKind::kRoom);
      const double d0 = x + rng.Uniform(0.3, w - 1.2);
      graph::Portal p;
      p.id = "d" + std::to_string(g.portals.size() + 1);
      p.a = id;
      p.b = corridor;
      p.p0 = {d0, side == 0 ? 9.0 : 12.0};
      p.p1 = {d0 + 0.9, side == 0 ? 9.0 : 12.0};
      p.width_m = 0.9;
      p.floors = {"f0"};
      g.portals.push_back(p);
      x += w;
    }
  }
  return g;
}

// `n` points uniformly along the visible walls (sigma 2 cm across the wall), 10 % outliers.
Cloud Scan(const graph::RegionGraph& g, const Pose2& T_sketch_cloud, std::size_t n,
           const core::Box2& visible, std::uint64_t seed) {
  core::Rng rng(seed, 1);
  const auto walls = graph::FloorWallSegments(g, "f0").value();
  std::vector<graph::WallSegment> seen;
  std::vector<double> cum;
  double total = 0.0;
  for (const graph::WallSegment& s : walls) {
    core::Box2 sb;
    sb.Extend(s.a);
    sb.Extend(s.b);
    if (!sb.Intersects(visible)) continue;
    seen.push_back(s);
    total += (s.b - s.a).norm();
    cum.push_back(total);
  }
  const std::size_t outliers = n / 10;
  std::vector<Vec2> pts;
  for (std::size_t i = 0; i + outliers < n; ++i) {
    const double u = rng.Uniform(0.0, total);
    const std::size_t k =
        std::min(seen.size() - 1,
                 static_cast<std::size_t>(std::lower_bound(cum.begin(), cum.end(), u) - cum.begin()));
    const graph::WallSegment& s = seen[k];
    const Vec2 d = (s.b - s.a).normalized();
    const Vec2 q = s.a + (s.b - s.a) * rng.Uniform() + Vec2(-d.y(), d.x()) * rng.Normal(0.0, 0.02);
    if (visible.Contains(q)) {
      pts.push_back(q);
    } else {
      --i;  // walls only partly in view: draw again (the visible share is > 0 by the test above)
    }
  }
  for (std::size_t i = 0; i < outliers; ++i) {
    pts.emplace_back(rng.Uniform(visible.min.x(), visible.max.x()),
                     rng.Uniform(visible.min.y(), visible.max.y()));
  }
  Cloud c;
  const Pose2 inv = T_sketch_cloud.Inverse();
  for (const Vec2& q : pts) {
    const Vec2 p = inv * q;
    c.points.emplace_back(p.x(), p.y(), 0.0);
  }
  return c;
}

core::Box2 Everything() {
  core::Box2 b;
  b.Extend({-1, -1});
  b.Extend({41, 22});
  return b;
}

struct Fixture {
  graph::RegionGraph graph = Office(5);
  Pose2 truth{7.3, -3.1, 2.2};
  Cloud cloud = Scan(graph, truth, 20000, Everything(), 9);
  AlignOptions options;
  WallModel model = BuildWallModel(graph, "f0", options).value();
  PreprocessedCloud pre = PreprocessCloud(cloud, graph.floors[0], options).value();
};

const Fixture& F() {
  static const Fixture f;
  return f;
}

void BM_Preprocess(benchmark::State& state) {
  const Fixture& f = F();
  for (auto _ : state) {
    benchmark::DoNotOptimize(PreprocessCloud(f.cloud, f.graph.floors[0], f.options));
  }
  state.counters["points_used"] = static_cast<double>(f.pre.points.size());
}
BENCHMARK(BM_Preprocess)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

void BM_BuildWallModel(benchmark::State& state) {
  const Fixture& f = F();
  for (auto _ : state) benchmark::DoNotOptimize(BuildWallModel(f.graph, "f0", f.options));
  state.counters["segments"] = static_cast<double>(f.model.segments.size());
}
BENCHMARK(BM_BuildWallModel)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

void BM_GlobalSearch(benchmark::State& state) {
  const Fixture& f = F();
  std::vector<PoseHypothesis> h;
  for (auto _ : state) h = GlobalSearch(f.model, f.pre, f.options);
  state.counters["hypotheses"] = static_cast<double>(h.size());
  // Index of the first hypothesis within 0.3 m and 2 deg of the truth (-1: none).
  int hit = -1;
  for (std::size_t i = 0; i < h.size() && hit < 0; ++i) {
    if ((h[i].T_sketch_cloud.Translation() - f.truth.Translation()).norm() < 0.3 &&
        std::abs(core::WrapAngle(h[i].T_sketch_cloud.yaw_rad - f.truth.yaw_rad)) < 2 * kPi / 180) {
      hit = static_cast<int>(i);
    }
  }
  state.counters["truth_rank"] = hit;
}
BENCHMARK(BM_GlobalSearch)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

// One ICP run from a hypothesis 0.1 m, 1 deg off.
void BM_IcpOneHypothesis(benchmark::State& state) {
  const Fixture& f = F();
  const Pose2 start{f.truth.x_m + 0.1, f.truth.y_m - 0.05, f.truth.yaw_rad + kPi / 180.0};
  IcpResult r;
  for (auto _ : state) r = RunIcp(f.model, f.pre.points, start, f.options);
  state.counters["iterations"] = r.iterations;
  state.counters["err_m"] = (r.T_sketch_cloud.Translation() - f.truth.Translation()).norm();
}
BENCHMARK(BM_IcpOneHypothesis)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

// Ceres refinement from the same start (ICP skipped).
void BM_RefineCeres(benchmark::State& state) {
  const Fixture& f = F();
  const Pose2 start{f.truth.x_m + 0.1, f.truth.y_m - 0.05, f.truth.yaw_rad + kPi / 180.0};
  RefineResult r;
  for (auto _ : state) r = RefineCeres(f.model, f.pre, start, f.options);
  state.counters["iterations"] = r.iterations;
  state.counters["residuals"] = r.residuals;
  state.counters["err_mm"] =
      1e3 * std::hypot(r.estimate.x_m - f.truth.x_m, r.estimate.y_m - f.truth.y_m);
}
BENCHMARK(BM_RefineCeres)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

void BM_AlignFromInit(benchmark::State& state) {
  const Fixture& f = F();
  AlignOptions o = f.options;
  o.init = Pose2{f.truth.x_m + 0.2, f.truth.y_m + 0.2, f.truth.yaw_rad - 2.0 * kPi / 180.0};
  for (auto _ : state) benchmark::DoNotOptimize(Align(f.graph, "f0", f.cloud, o));
}
BENCHMARK(BM_AlignFromInit)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

void BM_AlignGlobal(benchmark::State& state) {
  const Fixture& f = F();
  for (auto _ : state) benchmark::DoNotOptimize(Align(f.graph, "f0", f.cloud, f.options));
}
BENCHMARK(BM_AlignGlobal)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

// Success rate (error < 10 cm and < 1 deg) and median / worst errors over random unknown poses,
// for a whole-floor scan (arg 0) and a scan of a 12 x 12 m window (about two rooms and the
// corridor, arg 1) and of a 4 x 6.8 m window (about one room, arg 2). Counters: success, ambiguous (flagged), wrong_confident (wrong and not
// flagged), median_mm, median_mdeg.
void BM_SuccessSweep(benchmark::State& state) {
  const bool partial = state.range(0) == 1;
  const int runs = 50;
  const bool verbose = std::getenv("ALIGN_SWEEP_VERBOSE") != nullptr;
  for (auto _ : state) {
    int success = 0, ambiguous = 0, wrong_confident = 0;
    std::vector<double> et, ey;
    for (int i = 0; i < runs; ++i) {
      core::Rng rng(100 + i, 3);
      const graph::RegionGraph g = Office(20 + i);
      const Pose2 truth{rng.Uniform(-30, 30), rng.Uniform(-30, 30), rng.Uniform(-kPi, kPi)};
      core::Box2 box = Everything();
      if (partial) {
        const double x0 = rng.Uniform(0.0, 28.0);
        box = core::Box2();
        box.Extend({x0, 3.0});
        box.Extend({x0 + 12.0, 15.0});
      }
      if (state.range(0) == 2) {  // about one room: a 4 x 6.8 m window south of the corridor wall
        const double x0 = rng.Uniform(0.0, 36.0);
        box = core::Box2();
        box.Extend({x0, 2.5});
        box.Extend({x0 + 4.0, 9.3});
      }
      const Cloud c = Scan(g, truth, 20000, box, 1000 + i);
      const auto r = Align(g, "f0", c, AlignOptions{});
      if (!r.ok()) continue;
      const double t = std::hypot(r->best.x_m - truth.x_m, r->best.y_m - truth.y_m);
      const double y = std::abs(core::WrapAngle(r->best.yaw_rad - truth.yaw_rad));
      const bool ok = t < 0.10 && y < kPi / 180.0;
      if (verbose) {  // per-run lines on stderr (ALIGN_SWEEP_VERBOSE set)
        AlignOptions at_truth;
        at_truth.init = truth;
        const auto rt = Align(g, "f0", c, at_truth);
        std::fprintf(stderr, "[truth refined: fit %.3f] ", rt.ok() ? rt->best.fitness : -1.0);
        // Wall points and outliers (Scan appends n / 10 outliers) scored apart, truth vs best.
        std::vector<Vec2> wall_pts, out_pts;
        const std::size_t outliers = 20000 / 10;
        for (std::size_t k = 0; k < c.points.size(); ++k) {
          (k + outliers < c.points.size() ? wall_pts : out_pts)
              .emplace_back(c.points[k].x(), c.points[k].y());
        }
        const WallModel m = BuildWallModel(g, "f0", AlignOptions{}).value();
        AlignmentEstimate te;
        te.x_m = truth.x_m;
        te.y_m = truth.y_m;
        te.yaw_rad = truth.yaw_rad;
        int found = -1;  // the alternative at the truth, if any
        for (std::size_t k = 0; k < r->alternatives.size(); ++k) {
          const AlignmentEstimate& e = r->alternatives[k];
          if (found < 0 && std::hypot(e.x_m - truth.x_m, e.y_m - truth.y_m) < 0.1) {
            found = static_cast<int>(k);
          }
        }
        std::fprintf(stderr, "[truth: alternative %d of %zu] ", found, r->alternatives.size());
        std::fprintf(stderr, "[walls truth %.3f best %.3f; outliers truth %.3f best %.3f] ",
                     ScoreEstimate(m, wall_pts, te, AlignOptions{}).fitness,
                     ScoreEstimate(m, wall_pts, r->best, AlignOptions{}).fitness,
                     ScoreEstimate(m, out_pts, te, AlignOptions{}).fitness,
                     ScoreEstimate(m, out_pts, r->best, AlignOptions{}).fitness);
        std::fprintf(stderr,
                     "sweep %d #%d: truth (%.2f, %.2f, %.1f deg) -> (%.2f, %.2f, %.1f deg) fit %.3f "
                     "z %.1f%s%s\n",
                     static_cast<int>(state.range(0)), i, truth.x_m, truth.y_m,
                     truth.yaw_rad * 180 / kPi, r->best.x_m, r->best.y_m,
                     r->best.yaw_rad * 180 / kPi, r->best.fitness, r->evidence_z.value_or(-1.0),
                     r->ambiguous ? " AMBIGUOUS" : "", ok ? "" : " MISS");
      }
      success += ok;
      ambiguous += r->ambiguous;
      wrong_confident += !ok && !r->ambiguous;
      if (ok) {
        et.push_back(t);
        ey.push_back(y);
      }
    }
    std::sort(et.begin(), et.end());
    std::sort(ey.begin(), ey.end());
    state.counters["success"] = static_cast<double>(success) / runs;
    state.counters["ambiguous"] = static_cast<double>(ambiguous) / runs;
    state.counters["wrong_confident"] = static_cast<double>(wrong_confident) / runs;
    state.counters["median_mm"] = et.empty() ? -1.0 : 1e3 * et[et.size() / 2];
    state.counters["median_mdeg"] = ey.empty() ? -1.0 : 1e3 * ey[ey.size() / 2] * 180.0 / kPi;
  }
}
BENCHMARK(BM_SuccessSweep)->Arg(0)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace sketchnav::align

BENCHMARK_MAIN();
