#include "repair.hpp"

#include <cstdio>
#include <set>
#include <utility>

#include "sketchnav/core/check.hpp"
#include "sketchnav/graph/validate.hpp"

namespace sketchnav::sketch {

namespace {

std::string Position(const core::Vec2& p) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "(%.2f, %.2f)", p.x(), p.y());
  return buf;
}

// "N <what>[s] <how> (at (x, y), (x, y), ...)": one line for a kind of repair, the first few
// positions named.
std::string CountLine(size_t count, const std::string& what, const std::string& how,
                      const std::vector<core::Vec2>& where) {
  std::string line = std::to_string(count) + " " + what + (count == 1 ? " " : "s ") + how;
  constexpr size_t kNamed = 3;
  line += " (at ";
  for (size_t i = 0; i < where.size() && i < kNamed; ++i) {
    line += (i ? ", " : "") + Position(where[i]);
  }
  line += where.size() > kNamed ? ", ...)" : ")";
  return line;
}

}  // namespace

void FinishRegionGeometry(graph::Region& region, double precision_m) {
  region.area_m2 = core::Area(region.polygon);
  if (!core::PolygonContains(region.polygon, region.task_point)) {
    region.task_point = core::PoleOfInaccessibility(region.polygon, precision_m);
  }
}

RepairReport EnsureValidGraph(graph::RegionGraph& g, const std::vector<core::Polygon>& fallback) {
  SKETCHNAV_CHECK(fallback.empty() || fallback.size() == g.regions.size());
  RepairReport report;
  const size_t n0 = g.regions.size();
  // original[i]: the index before the repair of the region now at index i.
  std::vector<size_t> original(n0);
  for (size_t i = 0; i < n0; ++i) original[i] = i;
  std::vector<bool> replaced(n0, false);
  std::vector<core::Vec2> replaced_at, dropped_regions_at, dropped_portals_at;
  while (true) {
    const graph::ValidationReport v = graph::ValidateGraph(g);
    if (v.ok()) break;
    // Floor-level errors (no floor, no region) name no item: nothing left to repair.
    if (v.invalid_regions.empty() && v.invalid_portals.empty()) break;
    std::set<std::string> drop_region_ids;
    for (const size_t i : v.invalid_regions) {
      graph::Region& r = g.regions[i];
      const size_t o = original[i];
      if (!fallback.empty() && !replaced[o] && !fallback[o].outer.empty()) {
        replaced[o] = true;
        replaced_at.push_back(r.task_point);
        r.polygon = fallback[o];
        FinishRegionGeometry(r, 0.05);
      } else {
        drop_region_ids.insert(r.id);
        dropped_regions_at.push_back(r.task_point);
      }
    }
    std::vector<graph::Portal> portals;
    for (size_t i = 0, next = 0; i < g.portals.size(); ++i) {
      const graph::Portal& p = g.portals[i];
      const bool invalid = next < v.invalid_portals.size() && v.invalid_portals[next] == i;
      if (invalid) ++next;
      if (drop_region_ids.count(p.a) || drop_region_ids.count(p.b)) continue;
      if (invalid) {
        dropped_portals_at.push_back(p.Midpoint());
        continue;
      }
      portals.push_back(p);
    }
    g.portals = std::move(portals);
    if (!drop_region_ids.empty()) {
      std::vector<graph::Region> regions;
      std::vector<size_t> kept;
      for (size_t i = 0; i < g.regions.size(); ++i) {
        if (drop_region_ids.count(g.regions[i].id)) continue;
        regions.push_back(std::move(g.regions[i]));
        kept.push_back(original[i]);
      }
      g.regions = std::move(regions);
      original = std::move(kept);
    }
  }
  report.region_index.assign(n0, -1);
  for (size_t i = 0; i < original.size(); ++i) {
    report.region_index[original[i]] = static_cast<int>(i);
  }
  if (!replaced_at.empty()) {
    report.warnings.push_back(CountLine(replaced_at.size(), "region",
                                        "kept at pixel accuracy: the simplified outline broke "
                                        "a graph rule",
                                        replaced_at));
  }
  if (!dropped_regions_at.empty()) {
    report.warnings.push_back(CountLine(dropped_regions_at.size(), "region",
                                        "dropped: its outline breaks a graph rule",
                                        dropped_regions_at));
  }
  if (!dropped_portals_at.empty()) {
    report.warnings.push_back(CountLine(dropped_portals_at.size(), "portal",
                                        "dropped: it breaks a graph rule", dropped_portals_at));
  }
  return report;
}

}  // namespace sketchnav::sketch
