#include "sketchnav/graph/walls.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "sketchnav/core/format.hpp"

namespace sketchnav::graph {
namespace {

using Interval = std::pair<double, double>;

// Two segments whose end points lie this close to each other's line count as collinear when
// removing the second copy of a shared edge (metres; far below any drawing precision, above the
// 1e-6 m rounding of graph files).
constexpr double kCollinearTolerance = 1e-4;

using core::FieldMessage;

double LineDistance(const Vec2& p, const Vec2& a, const Vec2& dir_unit) {
  const Vec2 d = p - a;
  return std::abs(dir_unit.x() * d.y() - dir_unit.y() * d.x());
}

// Removes the intervals `cuts` (parameters along the edge, any order, may overlap) from [0, 1].
std::vector<Interval> Subtract(std::vector<Interval> cuts) {
  std::sort(cuts.begin(), cuts.end());
  std::vector<Interval> kept;
  double start = 0.0;
  for (const Interval& c : cuts) {
    if (c.first > start) kept.emplace_back(start, std::min(c.first, 1.0));
    start = std::max(start, c.second);
    if (start >= 1.0) break;
  }
  if (start < 1.0) kept.emplace_back(start, 1.0);
  return kept;
}

bool PortalOnFloor(const Portal& p, const std::string& floor_id) {
  if (IsVertical(p.kind)) return false;
  return std::find(p.floors.begin(), p.floors.end(), floor_id) != p.floors.end();
}

}  // namespace

core::Status WallSegmentOptions::Validate() const {
  if (!(portal_tolerance_m > 0.0) || !std::isfinite(portal_tolerance_m)) {
    return core::BadInput(
        FieldMessage("portal_tolerance_m", portal_tolerance_m, "must be > 0 and finite"));
  }
  if (!(min_length_m >= 0.0) || !std::isfinite(min_length_m)) {
    return core::BadInput(FieldMessage("min_length_m", min_length_m, "must be >= 0 and finite"));
  }
  return core::Status::Ok();
}

core::Result<std::vector<WallSegment>> FloorWallSegments(const RegionGraph& graph,
                                                         const std::string& floor_id,
                                                         const WallSegmentOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  if (graph.FindFloor(floor_id) == nullptr) {
    std::string known;
    for (const Floor& f : graph.floors) known += (known.empty() ? "" : ", ") + f.id;
    return core::BadInput("floor '" + floor_id + "': not in the region graph (floors: " +
                          (known.empty() ? std::string("none") : known) + ")");
  }
  std::vector<const Portal*> portals;
  for (const Portal& p : graph.portals) {
    if (PortalOnFloor(p, floor_id)) portals.push_back(&p);
  }

  std::vector<WallSegment> out;
  auto add_edge = [&](const Vec2& a, const Vec2& b) {
    const Vec2 ab = b - a;
    const double len = ab.norm();
    if (!(len > 0.0)) return;
    const Vec2 u = ab / len;
    std::vector<Interval> cuts;
    // Portal openings on this edge's line.
    for (const Portal* p : portals) {
      if (LineDistance(p->p0, a, u) > options.portal_tolerance_m ||
          LineDistance(p->p1, a, u) > options.portal_tolerance_m) {
        continue;
      }
      const double t0 = u.dot(p->p0 - a) / len;
      const double t1 = u.dot(p->p1 - a) / len;
      const double lo = std::max(0.0, std::min(t0, t1));
      const double hi = std::min(1.0, std::max(t0, t1));
      if (hi > lo) cuts.emplace_back(lo, hi);
    }
    // Parts already emitted by an adjacent region's edge on the same line (a shared edge).
    for (const WallSegment& s : out) {
      if (LineDistance(s.a, a, u) > kCollinearTolerance ||
          LineDistance(s.b, a, u) > kCollinearTolerance) {
        continue;
      }
      const double t0 = u.dot(s.a - a) / len;
      const double t1 = u.dot(s.b - a) / len;
      const double lo = std::max(0.0, std::min(t0, t1));
      const double hi = std::min(1.0, std::max(t0, t1));
      if (hi > lo) cuts.emplace_back(lo, hi);
    }
    for (const Interval& piece : Subtract(std::move(cuts))) {
      if ((piece.second - piece.first) * len < options.min_length_m) continue;
      if (!((piece.second - piece.first) * len > 0.0)) continue;
      WallSegment s;
      s.a = a + piece.first * ab;
      s.b = a + piece.second * ab;
      out.push_back(s);
    }
  };
  auto add_ring = [&](const core::Ring& ring) {
    const std::size_t n = ring.size();
    if (n < 2) return;
    for (std::size_t i = 0; i < n; ++i) add_edge(ring[i], ring[(i + 1) % n]);
  };
  for (const Region& r : graph.regions) {
    if (r.floor != floor_id) continue;
    add_ring(r.polygon.outer);
    for (const core::Ring& hole : r.polygon.holes) add_ring(hole);
  }
  // The plan's own wall lines, minus what the region edges already cover (a DXF's wall faces
  // are also the edges of the rooms they bound) and minus portal openings.
  for (const Wall& w : graph.walls) {
    if (w.floor != floor_id) continue;
    for (std::size_t i = 0; i + 1 < w.points.size(); ++i) add_edge(w.points[i], w.points[i + 1]);
  }
  return out;
}

}  // namespace sketchnav::graph
