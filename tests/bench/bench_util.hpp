#pragma once
// Small helpers shared by the table-printing benchmark programs (align_quality,
// changes_quality): process CPU time, quantiles, seeded positions inside regions, and the
// sample graphs the simulated scans are made from.

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/rng.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"
#include "sketchnav/sketch/sketch.hpp"

namespace sketchnav::bench {

/// CPU time of this process, seconds (not the wall clock: other jobs on the machine do not count).
inline double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// The q-quantile (q in [0, 1]) of `v` with linear interpolation; NaN when `v` is empty.
inline double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

/// Horizontal portals touching region `id`, in graph order.
inline std::vector<const graph::Portal*> PortalsOf(const graph::RegionGraph& g,
                                                   const std::string& id) {
  std::vector<const graph::Portal*> out;
  for (const graph::Portal& p : g.portals) {
    if (!graph::IsVertical(p.kind) && (p.a == id || p.b == id)) out.push_back(&p);
  }
  return out;
}

/// A point inside `r` at least `clearance` (m) from its boundary, by rejection sampling from
/// `rng`; the task point when 200 draws find none.
inline core::Vec2 PointIn(const graph::Region& r, core::Rng& rng, double clearance) {
  const core::Box2 b = core::BoundingBox(r.polygon.outer);
  for (int k = 0; k < 200; ++k) {
    const core::Vec2 p(rng.Uniform(b.min.x(), b.max.x()), rng.Uniform(b.min.y(), b.max.y()));
    if (core::PolygonContains(r.polygon, p) &&
        core::PolygonBoundaryDistance(r.polygon, p) >= clearance) {
      return p;
    }
  }
  return r.task_point;
}

/// A sample building as the benchmarks use it: its graph and the floor scanned.
struct SampleGraph {
  std::string key;  ///< "six-rooms", "two-floors/first", ...
  graph::RegionGraph graph;
  std::string floor;  ///< The first floor of the graph.
};

/// The graph of `samples_dir`/`path` (a DXF by DxfToGraph, else a raster plan or ROS map by
/// RasterToGraph, default options) under the name `key`.
inline core::Result<SampleGraph> LoadSampleGraph(const std::string& samples_dir,
                                                 const std::string& key, const std::string& path) {
  const std::string full = samples_dir + "/" + path;
  const bool dxf = full.size() > 4 && full.compare(full.size() - 4, 4, ".dxf") == 0;
  core::Result<sketch::SketchResult> r =
      dxf ? sketch::DxfToGraph(full, {}) : sketch::RasterToGraph(full, {});
  if (!r.ok()) return r.status();
  SampleGraph s{key, std::move(r->graph), ""};
  s.floor = s.graph.floors.front().id;
  return s;
}

}  // namespace sketchnav::bench
