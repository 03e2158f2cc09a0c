#include "repair.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <utility>

#include "sketchnav/core/check.hpp"
#include "sketchnav/graph/validate.hpp"

namespace sketchnav::sketch {

namespace {

using core::Ring;
using core::Vec2;

constexpr double kSame = 1e-9;  // m: vertices this close are one point
constexpr double kMinPortalM = 0.05;
constexpr double kMinPieceM2 = 1.0;  // split-off pieces smaller than this are dropped

std::string Place(const Vec2& p) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "(%.2f, %.2f)", p.x(), p.y());
  return buf;
}

// One kind of repair: how many and where (the first three).
struct Tally {
  int count = 0;
  std::string places;
  void Add(const Vec2& where) {
    if (count < 3) places += (count ? ", " : "") + Place(where);
    ++count;
  }
  std::string Text(const std::string& what) const {
    return std::to_string(count) + " " + what + " (at " + places + (count > 3 ? ", ..." : "") +
           " m)";
  }
};

// Inserts into `ring` every vertex that lies on a non-adjacent edge (so that touching becomes a
// repeated vertex), then removes consecutive duplicates.
Ring SplitEdgesAtVertices(const Ring& ring) {
  Ring out;
  const size_t n = ring.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[(i + 1) % n];
    std::vector<std::pair<double, Vec2>> on;
    const Vec2 d = b - a;
    const double len2 = d.squaredNorm();
    for (size_t j = 0; j < n && len2 > 0.0; ++j) {
      if (j == i || j == (i + 1) % n) continue;
      const Vec2& p = ring[j];
      if (core::PointSegmentDistance(p, a, b) > kSame) continue;
      const double t = (p - a).dot(d) / len2;
      if (t > 0.0 && t < 1.0) on.emplace_back(t, p);
    }
    std::sort(on.begin(), on.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    out.push_back(a);
    for (const auto& [t, p] : on) out.push_back(p);
  }
  Ring clean;
  for (const Vec2& p : out) {
    if (clean.empty() || (p - clean.back()).norm() > kSame) clean.push_back(p);
  }
  while (clean.size() > 1 && (clean.front() - clean.back()).norm() <= kSame) clean.pop_back();
  return clean;
}

// Splits a closed ring at repeated vertices into loops without repeats.
std::vector<Ring> SplitAtRepeats(const Ring& ring) {
  std::vector<Ring> loops;
  Ring stack;
  for (const Vec2& p : ring) {
    size_t found = stack.size();
    for (size_t k = 0; k < stack.size(); ++k) {
      if ((stack[k] - p).norm() <= kSame) {
        found = k;
        break;
      }
    }
    if (found < stack.size()) {
      Ring loop(stack.begin() + static_cast<std::ptrdiff_t>(found), stack.end());
      stack.resize(found + 1);
      if (loop.size() >= 3) loops.push_back(std::move(loop));
      continue;
    }
    stack.push_back(p);
  }
  if (stack.size() >= 3) loops.push_back(std::move(stack));
  return loops;
}

// True if hole `h` lies strictly inside `outer`: every vertex inside and off its boundary, no
// edges touching.
bool StrictlyInside(const Ring& h, const Ring& outer) {
  for (const Vec2& p : h) {
    if (!core::RingContains(outer, p)) return false;
  }
  for (size_t i = 0; i < h.size(); ++i) {
    const Vec2& a0 = h[i];
    const Vec2& a1 = h[(i + 1) % h.size()];
    for (size_t j = 0; j < outer.size(); ++j) {
      if (core::SegmentsIntersect(a0, a1, outer[j], outer[(j + 1) % outer.size()])) return false;
    }
  }
  return true;
}

// Rebuilds a region's polygon from its rings: touching points split, the largest
// counter-clockwise loop is the outer ring, clockwise loops and holes strictly inside it stay.
// Returns the other counter-clockwise loops of at least 1 m^2 (pieces split off), largest first,
// each with the clockwise loops inside it.
std::vector<core::Polygon> RepairPolygon(graph::Region& r) {
  std::vector<Ring> ccw;
  std::vector<Ring> cw;
  auto sort_in = [&](const Ring& ring) {
    for (Ring& loop : SplitAtRepeats(SplitEdgesAtVertices(ring))) {
      const double a = core::SignedArea(loop);
      if (a > 0.0)
        ccw.push_back(std::move(loop));
      else if (a < 0.0)
        cw.push_back(std::move(loop));
    }
  };
  sort_in(r.polygon.outer);
  for (const Ring& h : r.polygon.holes) sort_in(h);
  if (ccw.empty()) {
    r.polygon.outer.clear();
    return {};
  }
  std::stable_sort(ccw.begin(), ccw.end(), [](const Ring& x, const Ring& y) {
    return core::SignedArea(x) > core::SignedArea(y);
  });
  std::vector<core::Polygon> pieces;
  for (Ring& outer : ccw) {
    core::Polygon poly;
    poly.outer = std::move(outer);
    for (const Ring& h : cw) {
      if (StrictlyInside(h, poly.outer)) poly.holes.push_back(h);
    }
    if (pieces.empty() || core::Area(poly) >= kMinPieceM2) pieces.push_back(std::move(poly));
  }
  r.polygon = std::move(pieces.front());
  r.area_m2 = core::Area(r.polygon);
  if (!core::PolygonContains(r.polygon, r.task_point)) {
    r.task_point = core::PoleOfInaccessibility(r.polygon, 0.05);
  }
  return {std::make_move_iterator(pieces.begin() + 1), std::make_move_iterator(pieces.end())};
}

// Clips portal p to the longest part of its segment on both regions' boundaries; false if no
// part is or it is shorter than kMinPortalM.
bool ClipPortal(graph::Portal& p, const graph::Region& a, const graph::Region& b, double tol) {
  const auto part = LongestPartOnBoundaries(p.p0, p.p1, a.polygon, b.polygon, tol);
  if (!part || (part->second - part->first).norm() < kMinPortalM) return false;
  p.p0 = part->first;
  p.p1 = part->second;
  p.width_m = (p.p1 - p.p0).norm();
  return true;
}

}  // namespace

namespace {

// The edges of every ring of `polygon` that come within `tol` of the bounding box of p0-p1: all
// a distance query along that segment can need. Polygons traced at pixel accuracy have tens of
// thousands of edges; a portal is near a few.
std::vector<std::pair<Vec2, Vec2>> EdgesNear(const core::Polygon& polygon, const Vec2& p0,
                                             const Vec2& p1, double tol) {
  const Vec2 lo = p0.cwiseMin(p1) - Vec2(tol, tol);
  const Vec2 hi = p0.cwiseMax(p1) + Vec2(tol, tol);
  std::vector<std::pair<Vec2, Vec2>> out;
  auto add_ring = [&](const Ring& ring) {
    for (size_t i = 0; i < ring.size(); ++i) {
      const Vec2& a = ring[i];
      const Vec2& b = ring[(i + 1) % ring.size()];
      if (std::max(a.x(), b.x()) < lo.x() || std::min(a.x(), b.x()) > hi.x() ||
          std::max(a.y(), b.y()) < lo.y() || std::min(a.y(), b.y()) > hi.y()) {
        continue;
      }
      out.emplace_back(a, b);
    }
  };
  add_ring(polygon.outer);
  for (const Ring& h : polygon.holes) add_ring(h);
  return out;
}

double DistanceToEdges(const std::vector<std::pair<Vec2, Vec2>>& edges, const Vec2& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& [a, b] : edges) d = std::min(d, core::PointSegmentDistance(p, a, b));
  return d;
}

// Which of n + 1 evenly spaced samples of p0-p1 lie within `tol` of both polygons' boundaries.
std::vector<bool> SamplesOnBoundaries(const Vec2& p0, const Vec2& p1, const core::Polygon& a,
                                      const core::Polygon& b, double tol, int n) {
  const auto near_a = EdgesNear(a, p0, p1, tol);
  const auto near_b = EdgesNear(b, p0, p1, tol);
  std::vector<bool> on(static_cast<size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) {
    const Vec2 s = p0 + (p1 - p0) * (static_cast<double>(i) / n);
    on[static_cast<size_t>(i)] =
        DistanceToEdges(near_a, s) <= tol && DistanceToEdges(near_b, s) <= tol;
  }
  return on;
}

}  // namespace

bool SegmentOnBoundaries(const Vec2& p0, const Vec2& p1, const core::Polygon& a,
                         const core::Polygon& b, double tol) {
  const double len = (p1 - p0).norm();
  const int n = std::max(1, static_cast<int>(std::min(std::ceil(4.0 * len / tol), 1e5)));
  const std::vector<bool> on = SamplesOnBoundaries(p0, p1, a, b, tol, n);
  return std::all_of(on.begin(), on.end(), [](bool v) { return v; });
}

std::optional<std::pair<Vec2, Vec2>> LongestPartOnBoundaries(const Vec2& p0, const Vec2& p1,
                                                             const core::Polygon& a,
                                                             const core::Polygon& b, double tol) {
  const double len = (p1 - p0).norm();
  const int n = std::max(2, static_cast<int>(std::min(std::ceil(len / 0.01), 1e6)));
  const std::vector<bool> on = SamplesOnBoundaries(p0, p1, a, b, tol, n);
  int run_start = -1;
  int best_start = -1;
  int best_end = -1;
  for (int i = 0; i <= n + 1; ++i) {
    const bool here = i <= n && on[static_cast<size_t>(i)];
    if (here && run_start < 0) run_start = i;
    if (!here && run_start >= 0) {
      if (best_start < 0 || i - 1 - run_start > best_end - best_start) {
        best_start = run_start;
        best_end = i - 1;
      }
      run_start = -1;
    }
  }
  if (best_start < 0) return std::nullopt;
  return std::make_pair(p0 + (p1 - p0) * (static_cast<double>(best_start) / n),
                        p0 + (p1 - p0) * (static_cast<double>(best_end) / n));
}

void RecordRepairs(const RepairReport& report, SketchStats* stats) {
  stats->repaired_regions = report.regions_traced + report.regions_rebuilt;
  stats->dropped_regions = report.regions_dropped;
  stats->clipped_portals = report.portals_clipped;
  stats->dropped_portals = report.portals_dropped;
}

void FinishRegionGeometry(graph::Region& region, double precision_m) {
  region.area_m2 = core::Area(region.polygon);
  if (!core::PolygonContains(region.polygon, region.task_point)) {
    region.task_point = core::PoleOfInaccessibility(region.polygon, precision_m);
  }
}

RepairReport EnsureValidGraph(graph::RegionGraph& g, const std::vector<core::Polygon>& fallback) {
  SKETCHNAV_CHECK(fallback.empty() || fallback.size() == g.regions.size());
  const graph::ValidationOptions options;
  // Portals are clipped a little inside the validator's tolerance, so rounding cannot push them
  // back out.
  const double clip_tol = 0.9 * options.portal_tolerance_m;
  // The original index of each region (-1: split off during the repair), kept beside g.regions.
  const size_t regions_before = g.regions.size();
  std::vector<int> original(regions_before);
  for (size_t i = 0; i < original.size(); ++i) original[i] = static_cast<int>(i);
  auto has_fallback = [&](size_t i) {
    return original[i] >= 0 && !fallback.empty() &&
           !fallback[static_cast<size_t>(original[i])].outer.empty();
  };
  Tally traced, rebuilt, dropped_regions, clipped, dropped_portals;
  std::set<std::string> tried_regions;  // polygon replaced or rebuilt once already
  std::set<std::string> tried_portals;  // clipped once already
  while (true) {
    const graph::ValidationReport report = graph::ValidateGraph(g, options);
    if (report.ok()) break;
    if (report.invalid_regions.empty() && report.overlapping_regions.empty() &&
        report.invalid_portals.empty()) {
      break;  // floor-level errors name no item
    }
    bool changed = false;
    std::set<std::string> drop;
    std::set<std::string> touched;  // regions whose polygon changes this round
    auto replace_with_fallback = [&](size_t i) {
      graph::Region& r = g.regions[i];
      r.polygon = fallback[static_cast<size_t>(original[i])];
      FinishRegionGeometry(r, 0.05);
      traced.Add(r.task_point);
      tried_regions.insert(r.id);
      touched.insert(r.id);
      changed = true;
    };
    std::vector<graph::Region> split_off;
    for (const size_t i : report.invalid_regions) {
      graph::Region& r = g.regions[i];
      if (tried_regions.count(r.id)) {
        drop.insert(r.id);
        continue;
      }
      if (has_fallback(i)) {
        replace_with_fallback(i);
        continue;
      }
      tried_regions.insert(r.id);
      touched.insert(r.id);
      changed = true;
      std::vector<core::Polygon> pieces = RepairPolygon(r);
      if (r.polygon.outer.size() < 3) {
        drop.insert(r.id);
        continue;
      }
      rebuilt.Add(r.task_point);
      for (size_t k = 0; k < pieces.size(); ++k) {
        graph::Region piece = r;
        piece.id = r.id + "." + std::to_string(k + 2);
        if (r.name == r.id) piece.name = piece.id;
        piece.polygon = std::move(pieces[k]);
        piece.area_m2 = core::Area(piece.polygon);
        piece.task_point = core::PoleOfInaccessibility(piece.polygon, 0.05);
        tried_regions.insert(piece.id);
        split_off.push_back(std::move(piece));
      }
    }
    for (const auto& [i, j] : report.overlapping_regions) {
      const graph::Region& a = g.regions[i];
      const graph::Region& b = g.regions[j];
      if (drop.count(a.id) || drop.count(b.id) || touched.count(a.id) || touched.count(b.id)) {
        continue;  // decided already, or on the next round with the new polygon
      }
      bool replaced = false;
      for (const size_t k : {i, j}) {
        if (has_fallback(k) && !tried_regions.count(g.regions[k].id)) {
          replace_with_fallback(k);
          replaced = true;
        }
      }
      if (!replaced) drop.insert(a.area_m2 < b.area_m2 ? a.id : b.id);
    }
    std::map<std::string, size_t> index;
    for (size_t i = 0; i < g.regions.size(); ++i) index.emplace(g.regions[i].id, i);
    for (const size_t i : report.invalid_portals) {
      graph::Portal& p = g.portals[i];
      const auto ia = index.find(p.a);
      const auto ib = index.find(p.b);
      if (ia == index.end() || ib == index.end()) {
        p.id.clear();  // joins a region that does not exist: marks it for removal
        dropped_portals.Add(p.Midpoint());
        continue;
      }
      if (drop.count(p.a) || drop.count(p.b) || touched.count(p.a) || touched.count(p.b)) {
        continue;  // decided with its regions, or on the next round
      }
      const Vec2 mid = p.Midpoint();
      if (tried_portals.insert(p.id).second &&
          ClipPortal(p, g.regions[ia->second], g.regions[ib->second], clip_tol)) {
        clipped.Add(mid);
      } else {
        p.id.clear();
        dropped_portals.Add(mid);
      }
    }
    std::vector<graph::Region> kept;
    std::vector<int> kept_original;
    for (size_t i = 0; i < g.regions.size(); ++i) {
      if (drop.count(g.regions[i].id)) {
        dropped_regions.Add(g.regions[i].task_point);
        continue;
      }
      kept.push_back(std::move(g.regions[i]));
      kept_original.push_back(original[i]);
    }
    for (graph::Region& piece : split_off) {
      kept.push_back(std::move(piece));
      kept_original.push_back(-1);
    }
    g.regions = std::move(kept);
    original = std::move(kept_original);
    std::vector<graph::Portal> kept_portals;
    for (graph::Portal& p : g.portals) {
      if (p.id.empty()) {
        changed = true;
        continue;
      }
      if (drop.count(p.a) || drop.count(p.b)) {
        dropped_portals.Add(p.Midpoint());
        continue;
      }
      kept_portals.push_back(std::move(p));
    }
    g.portals = std::move(kept_portals);
    changed = changed || !drop.empty() || clipped.count > 0;
    SKETCHNAV_CHECK_MSG(changed, "EnsureValidGraph: a round changed nothing");
  }
  RepairReport out;
  out.region_index.assign(regions_before, -1);
  for (size_t i = 0; i < original.size(); ++i) {
    if (original[i] >= 0) out.region_index[static_cast<size_t>(original[i])] = static_cast<int>(i);
  }
  out.regions_traced = traced.count;
  out.regions_rebuilt = rebuilt.count;
  out.regions_dropped = dropped_regions.count;
  out.portals_clipped = clipped.count;
  out.portals_dropped = dropped_portals.count;
  if (traced.count > 0) {
    out.warnings.push_back("kept " + traced.Text("regions at pixel accuracy (their simplified "
                                                 "outline broke a graph rule)"));
  }
  if (rebuilt.count > 0) {
    out.warnings.push_back("repaired " + rebuilt.Text("region polygons that touched themselves or "
                                                      "had holes not inside them (split at the "
                                                      "touching points into separate regions; "
                                                      "holes not inside dropped)"));
  }
  if (dropped_regions.count > 0) {
    out.warnings.push_back("dropped " + dropped_regions.Text("regions that could not be made "
                                                             "valid (polygons not simple, or "
                                                             "overlapping a larger region)"));
  }
  if (clipped.count > 0) {
    out.warnings.push_back("clipped " + clipped.Text("portals to their regions' shared boundary"));
  }
  if (dropped_portals.count > 0) {
    out.warnings.push_back("dropped " + dropped_portals.Text("portals off their regions' shared "
                                                             "boundary or of dropped regions"));
  }
  return out;
}

}  // namespace sketchnav::sketch
