#include "graph_util.hpp"

#include "sketchnav/core/format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sketchnav::graph::internal {

std::string Num(double v) { return core::FormatNumber(v); }

std::string Pt(const Vec2& p) { return "(" + Num(p.x()) + ", " + Num(p.y()) + ")"; }

std::string Fixed(double v, int decimals) { return core::FormatFixed(v, decimals); }

std::string ItemLabel(const char* array, size_t i, const std::string& id) {
  std::string s = std::string(array) + "[" + std::to_string(i) + "]";
  if (!id.empty()) s += " (" + id + ")";
  return s;
}

std::vector<Vec2> SampleSegment(const Vec2& a, const Vec2& b, double step_m) {
  std::vector<Vec2> out;
  const double len = (b - a).norm();
  // In double first: the interval count of a long segment does not fit an int (a 5e7 m edge at
  // 5 cm asked for 1e9 samples; beyond 2^31 the cast was undefined).
  const double steps = std::ceil(len / step_m);
  const int n = std::isfinite(len) && steps > 1.0
                    ? static_cast<int>(std::min(steps, double{kMaxSegmentIntervals}))
                    : 1;
  out.reserve(static_cast<size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / n));
  return out;
}

std::vector<Vec2> SampleRing(const core::Ring& ring, double step_m) {
  std::vector<Vec2> out;
  const size_t n = ring.size();
  for (size_t i = 0; i < n; ++i) {
    std::vector<Vec2> s = SampleSegment(ring[i], ring[(i + 1) % n], step_m);
    out.insert(out.end(), s.begin(), s.end() - 1);  // the end is the next edge's start
  }
  return out;
}

bool InsideOrOn(const core::Polygon& polygon, const Vec2& p, double eps_m) {
  return core::PolygonContains(polygon, p) || core::PolygonBoundaryDistance(polygon, p) <= eps_m;
}

core::Box2 PolygonBox(const core::Polygon& polygon) { return core::BoundingBox(polygon.outer); }

std::string JoinIds(const std::vector<std::string>& ids) {
  std::string s;
  const size_t kShown = 8;
  for (size_t i = 0; i < ids.size(); ++i) {
    if (ids.size() > kShown + 1 && i == kShown - 1) {
      s += ", ..., " + ids.back() + " (" + std::to_string(ids.size()) + " in all)";
      break;
    }
    if (i > 0) s += ", ";
    s += ids[i];
  }
  return s;
}

std::string RegionRange(const RegionGraph& graph) {
  if (graph.regions.empty()) return "the graph has no regions";
  bool numbered = true;
  for (size_t i = 0; i < graph.regions.size(); ++i) {
    if (graph.regions[i].id != "r" + std::to_string(i + 1)) numbered = false;
  }
  if (numbered) {
    if (graph.regions.size() == 1) return "the only region is r1";
    return "regions are r1..r" + std::to_string(graph.regions.size());
  }
  std::vector<std::string> ids;
  for (const Region& r : graph.regions) ids.push_back(r.id);
  return "regions are " + JoinIds(ids);
}

}  // namespace sketchnav::graph::internal
