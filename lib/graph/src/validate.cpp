#include "sketchnav/graph/validate.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "graph_util.hpp"
#include "sketchnav/graph/io.hpp"

namespace sketchnav::graph {

using internal::ItemLabel;
using internal::Num;
using internal::Pt;

core::Status ValidationOptions::Validate() const {
  if (!std::isfinite(overlap_tolerance_m) || overlap_tolerance_m <= 0.0) {
    return core::BadInput("overlap_tolerance_m = " + Num(overlap_tolerance_m) +
                          ": must be finite and > 0");
  }
  if (!std::isfinite(portal_tolerance_m) || portal_tolerance_m <= 0.0) {
    return core::BadInput("portal_tolerance_m = " + Num(portal_tolerance_m) +
                          ": must be finite and > 0");
  }
  return core::Status::Ok();
}

namespace {

// Points on a boundary are "on" it within this distance (m): far below any plan's precision.
constexpr double kOnBoundaryM = 1e-9;

bool AllFinite(const core::Polygon& poly) {
  for (const Vec2& p : poly.outer) {
    if (!p.allFinite()) return false;
  }
  for (const core::Ring& h : poly.holes) {
    for (const Vec2& p : h) {
      if (!p.allFinite()) return false;
    }
  }
  return true;
}

double Orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// Why `ring` is not simple, or "" if it is. Edge i joins vertex i and vertex i + 1 (0-based).
std::string WhyNotSimple(const core::Ring& ring) {
  const size_t n = ring.size();
  if (n < 3) return "it has " + std::to_string(n) + " vertices; at least 3 are needed";
  for (size_t i = 0; i < n; ++i) {
    if (ring[i] == ring[(i + 1) % n]) {
      return "vertices " + std::to_string(i) + " and " + std::to_string((i + 1) % n) +
             " coincide";
    }
  }
  // The offending pair of edges (i < j) that comes first in (i, j) order, as a scan of every pair
  // would find it; the pairs are found by a sweep along x, so a ring of tens of thousands of
  // edges (a region traced at pixel accuracy) costs about n log n, not n^2.
  size_t best_i = n;
  size_t best_j = n;
  const char* best_why = nullptr;
  auto consider = [&](size_t i, size_t j, const char* why) {
    if (std::make_pair(i, j) < std::make_pair(best_i, best_j)) {
      best_i = i;
      best_j = j;
      best_why = why;
    }
  };
  // Adjacent edges share one vertex; they must not run back along each other.
  auto folds = [&](const Vec2& p, const Vec2& shared, const Vec2& q) {
    return Orient(p, shared, q) == 0.0 && (p - shared).dot(q - shared) > 0.0;
  };
  for (size_t i = 0; i + 1 < n; ++i) {
    if (folds(ring[i], ring[i + 1], ring[(i + 2) % n]))
      consider(i, i + 1, "fold back onto each other");
  }
  if (folds(ring[1], ring[0], ring[n - 1])) consider(0, n - 1, "fold back onto each other");
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  auto x_lo = [&](size_t e) { return std::min(ring[e].x(), ring[(e + 1) % n].x()); };
  auto x_hi = [&](size_t e) { return std::max(ring[e].x(), ring[(e + 1) % n].x()); };
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return std::make_pair(x_lo(a), a) < std::make_pair(x_lo(b), b);
  });
  for (size_t u = 0; u < n; ++u) {
    const size_t e = order[u];
    const Vec2& a0 = ring[e];
    const Vec2& a1 = ring[(e + 1) % n];
    const double a_hi = x_hi(e);
    const double a_ylo = std::min(a0.y(), a1.y());
    const double a_yhi = std::max(a0.y(), a1.y());
    for (size_t v = u + 1; v < n && x_lo(order[v]) <= a_hi; ++v) {
      const size_t f = order[v];
      const size_t i = std::min(e, f);
      const size_t j = std::max(e, f);
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // adjacent: checked above
      const Vec2& b0 = ring[f];
      const Vec2& b1 = ring[(f + 1) % n];
      if (std::max(b0.y(), b1.y()) < a_ylo || std::min(b0.y(), b1.y()) > a_yhi) continue;
      if (core::SegmentsCrossProperly(ring[i], ring[(i + 1) % n], ring[j], ring[(j + 1) % n])) {
        consider(i, j, "cross");
      } else if (core::SegmentsIntersect(ring[i], ring[(i + 1) % n], ring[j], ring[(j + 1) % n])) {
        consider(i, j, "touch");
      }
    }
  }
  if (best_why != nullptr) {
    return "edges " + std::to_string(best_i) + " and " + std::to_string(best_j) + " " + best_why;
  }
  if (core::SignedArea(ring) == 0.0) return "it has zero area";
  return "";
}

// Checks one region's own geometry; returns false if its polygon is unusable for the
// cross-region checks.
bool CheckRegionGeometry(const Region& r, const std::string& label,
                         std::vector<std::string>& errors) {
  if (!AllFinite(r.polygon)) {
    errors.push_back(label + ": polygon has a non-finite coordinate");
    return false;
  }
  bool usable = true;
  const std::string why = WhyNotSimple(r.polygon.outer);
  if (!why.empty()) {
    errors.push_back(label + ": polygon is not simple (" + why + ")");
    usable = false;
  } else {
    const double sa = core::SignedArea(r.polygon.outer);
    if (sa < 0.0) {
      errors.push_back(label + ": polygon's outer ring is clockwise (signed area " + Num(sa) +
                       " m^2); it must be counter-clockwise");
    }
  }
  for (size_t h = 0; h < r.polygon.holes.size(); ++h) {
    const core::Ring& hole = r.polygon.holes[h];
    const std::string hl = label + ": hole " + std::to_string(h);
    const std::string hwhy = WhyNotSimple(hole);
    if (!hwhy.empty()) {
      errors.push_back(hl + " is not simple (" + hwhy + ")");
      usable = false;
      continue;
    }
    const double sa = core::SignedArea(hole);
    if (sa > 0.0) {
      errors.push_back(hl + " is counter-clockwise (signed area " + Num(sa) +
                       " m^2); holes must be clockwise");
    }
    if (!why.empty()) continue;
    bool inside = true;
    for (size_t v = 0; v < hole.size() && inside; ++v) {
      if (!core::RingContains(r.polygon.outer, hole[v]) &&
          core::RingBoundaryDistance(r.polygon.outer, hole[v]) > kOnBoundaryM) {
        errors.push_back(hl + " is not inside the outer ring (vertex " + std::to_string(v) +
                         " at " + Pt(hole[v]) + " is outside)");
        inside = false;
      }
    }
    for (size_t e = 0; e < hole.size() && inside; ++e) {
      for (size_t o = 0; o < r.polygon.outer.size() && inside; ++o) {
        if (core::SegmentsCrossProperly(hole[e], hole[(e + 1) % hole.size()], r.polygon.outer[o],
                                        r.polygon.outer[(o + 1) % r.polygon.outer.size()])) {
          errors.push_back(hl + " crosses the outer ring (hole edge " + std::to_string(e) +
                           ", outer edge " + std::to_string(o) + ")");
          inside = false;
        }
      }
    }
    if (!inside) usable = false;
  }
  if (!usable) return false;
  const double area = core::Area(r.polygon);
  if (!std::isfinite(r.area_m2) || std::abs(r.area_m2 - area) > std::max(0.01 * area, 1e-4)) {
    errors.push_back(label + ": area_m2 = " + Num(r.area_m2) + " differs from the polygon's area " +
                     Num(area) + " m^2 by more than 1 %");
  }
  if (!r.task_point.allFinite() || !core::PolygonContains(r.polygon, r.task_point)) {
    errors.push_back(label + ": task_point " + Pt(r.task_point) + " is not inside its polygon");
  }
  return true;
}

// The first point of `samples` inside `other` deeper than `tol`, with its depth; depth < 0 if none.
std::pair<Vec2, double> DeepestPenetration(const std::vector<Vec2>& samples,
                                           const core::Polygon& other, const core::Box2& other_box,
                                           double tol) {
  // A point deeper than tol has a disk of radius tol inside `other`, so inside its shrunk box.
  const core::Box2 inner = other_box.Inflated(-tol);
  for (const Vec2& p : samples) {
    if (!inner.Contains(p) || !core::PolygonContains(other, p)) continue;
    const double d = core::PolygonBoundaryDistance(other, p);
    if (d > tol + kOnBoundaryM) return {p, d};
  }
  return {Vec2::Zero(), -1.0};
}

// Appends an error and the index pair for every pair of overlapping regions.
void CheckOverlaps(const RegionGraph& g, const std::vector<bool>& usable, double tol,
                   std::vector<std::string>& errors,
                   std::vector<std::pair<size_t, size_t>>& overlapping) {
  const size_t n = g.regions.size();
  std::vector<core::Box2> boxes(n);
  std::vector<std::vector<Vec2>> samples(n);
  for (size_t i = 0; i < n; ++i) {
    if (!usable[i]) continue;
    const Region& r = g.regions[i];
    boxes[i] = internal::PolygonBox(r.polygon);
    samples[i] = internal::SampleRing(r.polygon.outer, 0.5 * tol);
    for (const core::Ring& h : r.polygon.holes) {
      std::vector<Vec2> s = internal::SampleRing(h, 0.5 * tol);
      samples[i].insert(samples[i].end(), s.begin(), s.end());
    }
    // The task point catches identical or nested polygons whose boundaries never enter the other
    // (a task point outside its own polygon is reported on its own, not as an overlap).
    if (core::PolygonContains(r.polygon, r.task_point)) samples[i].push_back(r.task_point);
  }
  for (size_t i = 0; i < n; ++i) {
    if (!usable[i]) continue;
    for (size_t j = i + 1; j < n; ++j) {
      if (!usable[j] || g.regions[i].floor != g.regions[j].floor) continue;
      if (!boxes[i].Inflated(-tol).Intersects(boxes[j])) continue;
      const Region& a = g.regions[i];
      const Region& b = g.regions[j];
      auto hit = DeepestPenetration(samples[i], b.polygon, boxes[j], tol);
      const Region* inner = &a;
      const Region* outer = &b;
      if (hit.second < 0.0) {
        hit = DeepestPenetration(samples[j], a.polygon, boxes[i], tol);
        inner = &b;
        outer = &a;
      }
      if (hit.second < 0.0) continue;
      errors.push_back("regions " + a.id + " and " + b.id + " overlap on floor " + a.floor +
                       ": point " + Pt(hit.first) + " of " + inner->id + " is " +
                       Num(hit.second) + " m inside " + outer->id + " (tolerance " + Num(tol) +
                       " m)");
      overlapping.emplace_back(i, j);
    }
  }
}

// Returns false if the portal's ends are unusable for reachability.
// Index of region `id` (its first occurrence), or -1.
int IndexOf(const std::map<std::string, int>& index, const std::string& id) {
  auto it = index.find(id);
  return it == index.end() ? -1 : it->second;
}

bool CheckPortal(const RegionGraph& g, const std::map<std::string, int>& index, const Portal& p,
                 const std::string& label, const std::vector<bool>& usable, double tol,
                 std::vector<std::string>& errors) {
  bool ends_ok = true;
  const int ia = IndexOf(index, p.a);
  const int ib = IndexOf(index, p.b);
  if (ia < 0) {
    errors.push_back(label + ": region a = \"" + p.a + "\" does not exist; " +
                     internal::RegionRange(g));
    ends_ok = false;
  }
  if (ib < 0) {
    errors.push_back(label + ": region b = \"" + p.b + "\" does not exist; " +
                     internal::RegionRange(g));
    ends_ok = false;
  }
  if (ends_ok && ia == ib) {
    errors.push_back(label + ": joins region " + p.a + " to itself");
    ends_ok = false;
  }
  if (!std::isfinite(p.width_m) || p.width_m <= 0.0) {
    errors.push_back(label + ": width_m = " + Num(p.width_m) + " must be finite and > 0");
  }
  if (!p.p0.allFinite() || !p.p1.allFinite()) {
    errors.push_back(label + ": segment has a non-finite coordinate");
    return ends_ok;
  }
  if (!ends_ok) return false;
  const Region& a = g.regions[static_cast<size_t>(ia)];
  const Region& b = g.regions[static_cast<size_t>(ib)];
  std::vector<std::string> listed = p.floors;
  if (!IsVertical(p.kind)) {
    if (a.floor != b.floor) {
      errors.push_back(label + ": " + ToString(p.kind) + " joins regions of two floors (" + a.id +
                       " on " + a.floor + ", " + b.id + " on " + b.floor +
                       "); only stair, elevator and shaft portals may");
      return true;
    }
    if (listed != std::vector<std::string>{a.floor}) {
      errors.push_back(label + ": floors = [" + internal::JoinIds(listed) + "] must be [" +
                       a.floor + "]");
    }
    if (!usable[static_cast<size_t>(ia)] || !usable[static_cast<size_t>(ib)]) return true;
    for (const Vec2& s : internal::SampleSegment(p.p0, p.p1, 0.5 * tol)) {
      for (const Region* r : {&a, &b}) {
        const double d = core::PolygonBoundaryDistance(r->polygon, s);
        if (d > tol + kOnBoundaryM) {
          errors.push_back(label + ": segment is not on the shared boundary of " + a.id +
                           " and " + b.id + " (point " + Pt(s) + " is " + Num(d) + " m from " +
                           r->id + "'s boundary; tolerance " + Num(tol) + " m)");
          return true;
        }
      }
    }
    return true;
  }
  if (a.floor == b.floor) {
    errors.push_back(label + ": " + ToString(p.kind) + " joins two regions of floor " + a.floor +
                     "; a vertical portal joins two floors");
    return true;
  }
  std::sort(listed.begin(), listed.end());
  std::vector<std::string> want = {a.floor, b.floor};
  std::sort(want.begin(), want.end());
  if (listed != want) {
    errors.push_back(label + ": floors = [" + internal::JoinIds(p.floors) + "] must list " +
                     a.floor + " and " + b.floor);
  }
  return true;
}

int Find(std::vector<int>& parent, int x) {
  while (parent[static_cast<size_t>(x)] != x) {
    parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
    x = parent[static_cast<size_t>(x)];
  }
  return x;
}

}  // namespace

ValidationReport ValidateGraph(const RegionGraph& g, const ValidationOptions& options) {
  SKETCHNAV_CHECK_MSG(options.Validate().ok(), "ValidateGraph: invalid ValidationOptions");
  ValidationReport rep;
  auto& errors = rep.errors;

  if (g.floors.empty()) errors.push_back("graph has no floors");
  if (g.regions.empty()) errors.push_back("graph has no regions");

  std::map<std::string, size_t> seen;
  for (size_t i = 0; i < g.floors.size(); ++i) {
    const Floor& f = g.floors[i];
    const std::string label = ItemLabel("floors", i, f.id);
    if (f.id.empty()) {
      errors.push_back(label + ": id is empty");
    } else if (!seen.emplace(f.id, i).second) {
      errors.push_back(label + ": duplicate id (also floors[" + std::to_string(seen[f.id]) + "])");
    }
    if (!std::isfinite(f.elevation_m)) {
      errors.push_back(label + ": elevation_m = " + Num(f.elevation_m) + " must be finite");
    }
    if (!std::isfinite(f.ceiling_m) || f.ceiling_m <= 0.0) {
      errors.push_back(label + ": ceiling_m = " + Num(f.ceiling_m) + " must be finite and > 0");
    }
    if (!std::isfinite(f.flight_height_m) || f.flight_height_m <= 0.0 ||
        f.flight_height_m >= f.ceiling_m) {
      errors.push_back(label + ": flight_height_m = " + Num(f.flight_height_m) +
                       " must be > 0 and < ceiling_m = " + Num(f.ceiling_m));
    }
  }

  std::vector<std::string> floor_ids;
  for (const Floor& f : g.floors) floor_ids.push_back(f.id);
  seen.clear();
  std::vector<bool> usable(g.regions.size(), false);
  for (size_t i = 0; i < g.regions.size(); ++i) {
    const Region& r = g.regions[i];
    const std::string label = ItemLabel("regions", i, r.id);
    if (r.id.empty()) {
      errors.push_back(label + ": id is empty");
    } else if (!seen.emplace(r.id, i).second) {
      errors.push_back(label + ": duplicate id (also regions[" + std::to_string(seen[r.id]) +
                       "])");
    }
    if (g.FindFloor(r.floor) == nullptr) {
      errors.push_back(label + ": floor \"" + r.floor + "\" does not exist; floors are " +
                       (floor_ids.empty() ? std::string("none") : internal::JoinIds(floor_ids)));
    }
    const size_t errors_before = errors.size();
    usable[i] = CheckRegionGeometry(r, label, errors);
    if (errors.size() > errors_before) rep.invalid_regions.push_back(i);
  }

  CheckOverlaps(g, usable, options.overlap_tolerance_m, errors, rep.overlapping_regions);

  seen.clear();
  const int n = static_cast<int>(g.regions.size());
  std::map<std::string, int> index;
  for (int i = 0; i < n; ++i) index.emplace(g.regions[static_cast<size_t>(i)].id, i);
  std::vector<int> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  for (size_t i = 0; i < g.portals.size(); ++i) {
    const Portal& p = g.portals[i];
    const std::string label = ItemLabel("portals", i, p.id);
    const size_t errors_before = errors.size();
    if (p.id.empty()) {
      errors.push_back(label + ": id is empty");
    } else if (!seen.emplace(p.id, i).second) {
      errors.push_back(label + ": duplicate id (also portals[" + std::to_string(seen[p.id]) +
                       "])");
    }
    if (CheckPortal(g, index, p, label, usable, options.portal_tolerance_m, errors)) {
      const int ra = Find(parent, IndexOf(index, p.a));
      const int rb = Find(parent, IndexOf(index, p.b));
      // Union towards the lower index, so each root is its component's lowest region index.
      if (ra != rb) parent[static_cast<size_t>(std::max(ra, rb))] = std::min(ra, rb);
    }
    if (errors.size() > errors_before) rep.invalid_portals.push_back(i);
  }

  // Reachability: the largest component wins; ties go to the lowest root (lowest region index).
  std::vector<int> size(static_cast<size_t>(n), 0);
  for (int i = 0; i < n; ++i) ++size[static_cast<size_t>(Find(parent, i))];
  int best = -1;
  for (int i = 0; i < n; ++i) {
    if (best < 0 || size[static_cast<size_t>(i)] > size[static_cast<size_t>(best)]) best = i;
  }
  for (int i = 0; i < n; ++i) {
    if (Find(parent, i) == best) continue;
    const Region& r = g.regions[static_cast<size_t>(i)];
    rep.isolated_regions.push_back(r.id);
    rep.warnings.push_back(ItemLabel("regions", static_cast<size_t>(i), r.id) +
                           ": not reachable from the largest connected component (" +
                           std::to_string(size[static_cast<size_t>(best)]) + " of " +
                           std::to_string(n) + " regions, including " +
                           g.regions[static_cast<size_t>(best)].id + ")");
  }
  return rep;
}

core::Result<RegionGraph> ReadValidGraphFile(const std::string& path,
                                             const ValidationOptions& options) {
  SKETCHNAV_ASSIGN_OR_RETURN(RegionGraph g, ReadGraphFile(path));
  const ValidationReport report = ValidateGraph(g, options);
  if (!report.ok()) {
    const std::size_t n = report.errors.size();
    return core::BadInput("invalid region graph (" + std::to_string(n) +
                          (n == 1 ? " error" : " errors") + "; first: " + report.errors.front() +
                          ")")
        .WithFile(path);
  }
  return g;
}

}  // namespace sketchnav::graph
