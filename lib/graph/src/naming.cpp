#include "sketchnav/graph/naming.hpp"

#include <algorithm>
#include <map>
#include <numeric>

#include "sketchnav/core/check.hpp"

namespace sketchnav::graph {

namespace {

// Reading order of regions on one floor: rows top to bottom, left to right inside a row. A row
// starts with the topmost remaining task point; another region joins it when its task point is
// within row_tolerance of that one, or when each of the two task points lies within the other
// region's vertical extent (rooms side by side whose task points furniture has moved apart; a
// tall corridor beside them does not join, since their task points do not span its own). Ties by
// the old index, so the order is total and deterministic.
std::vector<size_t> ReadingOrder(const std::vector<Region>& regions, std::vector<size_t> members,
                                 double row_tolerance_m) {
  std::stable_sort(members.begin(), members.end(), [&](size_t a, size_t b) {
    return regions[a].task_point.y() > regions[b].task_point.y();
  });
  std::vector<core::Box2> boxes(regions.size());
  for (size_t i : members) boxes[i] = core::BoundingBox(regions[i].polygon.outer);
  auto within_extent = [&](size_t of, size_t point) {
    const double y = regions[point].task_point.y();
    return y >= boxes[of].min.y() && y <= boxes[of].max.y();
  };
  std::vector<size_t> ordered;
  std::vector<bool> placed(regions.size(), false);
  for (size_t first : members) {
    if (placed[first]) continue;
    std::vector<size_t> row;
    for (size_t m : members) {
      if (placed[m]) continue;
      const bool close = regions[first].task_point.y() - regions[m].task_point.y() < row_tolerance_m;
      if (m == first || close || (within_extent(first, m) && within_extent(m, first))) {
        row.push_back(m);
        placed[m] = true;
      }
    }
    std::stable_sort(row.begin(), row.end(), [&](size_t a, size_t b) {
      const Vec2& pa = regions[a].task_point;
      const Vec2& pb = regions[b].task_point;
      if (pa.x() != pb.x()) return pa.x() < pb.x();
      return a < b;
    });
    ordered.insert(ordered.end(), row.begin(), row.end());
  }
  return ordered;
}

}  // namespace

void AssignStableIds(RegionGraph& graph, const NamingOptions& options) {
  SKETCHNAV_CHECK(options.row_tolerance_m > 0.0);
  const std::vector<Region>& old = graph.regions;

  // Floors in graph order; regions of unknown floors last (validation reports them).
  std::map<std::string, size_t> floor_rank;
  for (size_t i = 0; i < graph.floors.size(); ++i) floor_rank.emplace(graph.floors[i].id, i);
  std::vector<std::vector<size_t>> by_floor(graph.floors.size() + 1);
  for (size_t i = 0; i < old.size(); ++i) {
    auto it = floor_rank.find(old[i].floor);
    by_floor[it == floor_rank.end() ? graph.floors.size() : it->second].push_back(i);
  }
  std::vector<size_t> order;
  for (const auto& members : by_floor) {
    const std::vector<size_t> floor_order = ReadingOrder(old, members, options.row_tolerance_m);
    order.insert(order.end(), floor_order.begin(), floor_order.end());
  }

  std::map<std::string, std::string> new_id;
  std::map<std::string, size_t> new_index;
  std::vector<Region> regions;
  regions.reserve(old.size());
  for (size_t k = 0; k < order.size(); ++k) {
    Region r = old[order[k]];
    const std::string id = "r" + std::to_string(options.first_index + static_cast<int>(k));
    if (r.name.empty() || r.name == r.id) r.name = id;
    new_id[r.id] = id;
    new_index[id] = k;
    r.id = id;
    regions.push_back(std::move(r));
  }
  graph.regions = std::move(regions);

  auto index_of = [&](const std::string& id) -> size_t {
    auto it = new_index.find(id);
    return it == new_index.end() ? graph.regions.size() : it->second;
  };
  for (Portal& p : graph.portals) {
    auto ia = new_id.find(p.a);
    auto ib = new_id.find(p.b);
    if (ia != new_id.end()) p.a = ia->second;
    if (ib != new_id.end()) p.b = ib->second;
    if (index_of(p.b) < index_of(p.a)) std::swap(p.a, p.b);
  }
  std::stable_sort(graph.portals.begin(), graph.portals.end(), [&](const Portal& x, const Portal& y) {
    const size_t xa = index_of(x.a), ya = index_of(y.a);
    if (xa != ya) return xa < ya;
    const size_t xb = index_of(x.b), yb = index_of(y.b);
    if (xb != yb) return xb < yb;
    const Vec2 mx = x.Midpoint(), my = y.Midpoint();
    if (mx.x() != my.x()) return mx.x() < my.x();
    return mx.y() < my.y();
  });
  int doors = options.first_index, shafts = options.first_index;
  for (Portal& p : graph.portals) {
    p.id = IsVertical(p.kind) ? "s" + std::to_string(shafts++) : "d" + std::to_string(doors++);
  }
}

}  // namespace sketchnav::graph
