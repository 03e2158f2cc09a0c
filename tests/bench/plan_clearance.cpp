// Clearances of plans against the map itself: each building of SlamTestSet() mapped by a
// simulated LiDAR run (synth_slam.hpp) and exported as a map_server trinary PGM + YAML, converted
// as `sketchnav sketch2graph` converts it, then flown as `sketchnav plan` flies
// (plan::PlanMission on plan::BuildFloorMap's maps) from the largest region's task point to up to
// six other regions. Every profile sample's two reported clearances (the planning grid's field
// and the exact distance to the graph's walls) are compared with the distance from the sample to
// the nearest occupied pixel of the exported map, measured here on the pixels.
//
// Usage: plan_clearance DIR
//   DIR  an existing folder; the maps are written there and kept.
// Prints one Markdown row per map and a row over all maps.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "sketchnav/fixtures/synth_slam.hpp"
#include "sketchnav/plan/mission.hpp"
#include "sketchnav/plan/static_map.hpp"
#include "sketchnav/sketch/sketch.hpp"

namespace {

using namespace sketchnav;  // NOLINT: a benchmark program

// Distance (m) from `p` to the nearest occupied pixel (its square) of `map` within `radius_m`;
// +infinity when there is none that close.
double PixelClearance(const fixtures::SlamMap& map, const core::Vec2& p, double radius_m) {
  const fixtures::GreyImage& img = map.occupancy;
  const double res = map.resolution_m;
  const double fc = (p.x() - map.origin_m.x()) / res;
  const double fr = img.height - (p.y() - map.origin_m.y()) / res;
  const int reach = static_cast<int>(std::ceil(radius_m / res)) + 1;
  const int c0 = std::max(0, static_cast<int>(fc) - reach);
  const int c1 = std::min(img.width - 1, static_cast<int>(fc) + reach);
  const int r0 = std::max(0, static_cast<int>(fr) - reach);
  const int r1 = std::min(img.height - 1, static_cast<int>(fr) + reach);
  double best = std::numeric_limits<double>::infinity();
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      if (img.at(c, r) != 0) continue;
      const double dx = std::max({c - fc, 0.0, fc - (c + 1.0)});
      const double dy = std::max({r - fr, 0.0, fr - (r + 1.0)});
      best = std::min(best, res * std::hypot(dx, dy));
    }
  }
  return best <= radius_m ? best : std::numeric_limits<double>::infinity();
}

struct Tally {
  int plans = 0;
  int planned = 0;
  int samples = 0;
  double true_min = std::numeric_limits<double>::infinity();
  double grid_over = -std::numeric_limits<double>::infinity();  // max (grid - truth)
  double wall_over = -std::numeric_limits<double>::infinity();  // max (wall - truth)
  double wall_under = -std::numeric_limits<double>::infinity();  // max (truth - wall)
  double ms = 0.0;

  void Add(const Tally& t) {
    plans += t.plans;
    planned += t.planned;
    samples += t.samples;
    true_min = std::min(true_min, t.true_min);
    grid_over = std::max(grid_over, t.grid_over);
    wall_over = std::max(wall_over, t.wall_over);
    wall_under = std::max(wall_under, t.wall_under);
    ms += t.ms;
  }
};

void PrintRow(const std::string& name, const std::string& res, const Tally& t) {
  std::printf("| %s | %s | %d | %d | %d | %.3f | %.3f | %.3f | %.3f | %.0f |\n", name.c_str(),
              res.c_str(), t.plans, t.planned, t.samples, t.true_min, t.grid_over, t.wall_over,
              t.wall_under, t.planned > 0 ? t.ms / t.planned : 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: plan_clearance DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  std::printf(
      "| map | resolution (m) | plans | planned | samples | min clearance to the pixels (m) | "
      "grid clearance above it, max (m) | wall clearance above it, max (m) | wall clearance "
      "below it, max (m) | time per plan (ms) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  Tally all;
  for (const fixtures::SlamCase& c : fixtures::SlamTestSet()) {
    const fixtures::SynthBuilding building = fixtures::GenerateBuilding(c.params, c.seed);
    const core::Result<fixtures::SlamMap> map = fixtures::SimulateSlamMap(building, c.sim, c.seed);
    if (!map.ok()) {
      std::fprintf(stderr, "plan_clearance: %s: %s\n", c.name.c_str(),
                   map.status().ToString().c_str());
      return 1;
    }
    const core::Result<fixtures::SlamMapFiles> files =
        fixtures::WriteSlamMap(*map, fixtures::SlamExportStyle::kTrinary, dir, c.name);
    if (!files.ok()) {
      std::fprintf(stderr, "plan_clearance: %s\n", files.status().ToString().c_str());
      return 1;
    }
    const core::Result<sketch::SketchResult> sketch = sketch::RasterToGraph(files->plan_path, {});
    if (!sketch.ok()) {
      std::fprintf(stderr, "plan_clearance: %s: %s\n", c.name.c_str(),
                   sketch.status().ToString().c_str());
      return 1;
    }
    const graph::RegionGraph& g = sketch->graph;
    std::vector<plan::FloorMap> maps;
    for (const graph::Floor& f : g.floors) {
      core::Result<plan::FloorMap> m = plan::BuildFloorMap(g, f.id, {});
      if (!m.ok()) {
        std::fprintf(stderr, "plan_clearance: %s: %s\n", c.name.c_str(),
                     m.status().ToString().c_str());
        return 1;
      }
      maps.push_back(*std::move(m));
    }
    // From the largest region to every k-th other region by area, at most six.
    std::vector<const graph::Region*> by_area;
    for (const graph::Region& r : g.regions) by_area.push_back(&r);
    std::stable_sort(by_area.begin(), by_area.end(),
                     [](const graph::Region* a, const graph::Region* b) {
                       return a->area_m2 > b->area_m2;
                     });
    const std::size_t step = std::max<std::size_t>(1, (by_area.size() - 1) / 6);
    Tally t;
    for (std::size_t k = 1; k < by_area.size() && t.plans < 6; k += step) {
      ++t.plans;
      const auto t0 = std::chrono::steady_clock::now();
      const core::Result<plan::MissionPlan> m = plan::PlanMission(
          g, maps, by_area.front()->task_point, by_area.front()->floor, by_area[k]->id);
      t.ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                  .count();
      if (!m.ok() || !m->planned()) continue;
      ++t.planned;
      for (std::size_t i = 0; i < m->profile.size(); ++i) {
        const plan::TrajectorySample& s = m->profile[i];
        const double grid = s.clearance_m;
        const double wall = m->wall_clearance_m[i];
        const double vertical = std::min(s.p_m.z() - maps.front().floor_z_m,
                                         maps.front().ceiling_z_m - s.p_m.z());
        const double radius = std::min(3.0, std::max(grid, wall) + 0.2);
        const double truth = std::min(PixelClearance(*map, s.p_m.head<2>(), radius), vertical);
        ++t.samples;
        t.true_min = std::min(t.true_min, truth);
        if (std::isfinite(truth)) {
          t.grid_over = std::max(t.grid_over, grid - truth);
          t.wall_over = std::max(t.wall_over, wall - truth);
          t.wall_under = std::max(t.wall_under, truth - wall);
        }
      }
    }
    PrintRow(c.name, std::to_string(map->resolution_m).substr(0, 4), t);
    std::fflush(stdout);
    all.Add(t);
  }
  PrintRow("**all maps**", "", all);
  return 0;
}
