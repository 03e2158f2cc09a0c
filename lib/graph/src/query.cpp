#include "sketchnav/graph/query.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <set>

#include "graph_util.hpp"

namespace sketchnav::graph {

namespace {
constexpr double kOnBoundaryM = 1e-9;
constexpr int kMaxCellsPerAxis = 256;
}  // namespace

GraphIndex::GraphIndex(const RegionGraph& graph) : graph_(graph) {
  const size_t n = graph.regions.size();
  boxes_.resize(n);
  std::map<std::string, std::vector<int>> by_floor;
  for (size_t i = 0; i < n; ++i) {
    boxes_[i] = internal::PolygonBox(graph.regions[i].polygon);
    if (!boxes_[i].Empty()) by_floor[graph.regions[i].floor].push_back(static_cast<int>(i));
  }
  for (const auto& [floor, members] : by_floor) {
    FloorGrid grid;
    for (int i : members) grid.box.Extend(boxes_[static_cast<size_t>(i)]);
    // About one region per cell: sqrt(n) cells along each axis.
    const int side = std::clamp(static_cast<int>(std::ceil(std::sqrt(members.size()))), 1,
                                kMaxCellsPerAxis);
    grid.cols = side;
    grid.rows = side;
    grid.cell_w = std::max((grid.box.max.x() - grid.box.min.x()) / side, 1e-9);
    grid.cell_h = std::max((grid.box.max.y() - grid.box.min.y()) / side, 1e-9);
    grid.cells.resize(static_cast<size_t>(side) * side);
    auto cell_of = [](double v, double lo, double w, int count) {
      return std::clamp(static_cast<int>(std::floor((v - lo) / w)), 0, count - 1);
    };
    for (int i : members) {
      const core::Box2 b = boxes_[static_cast<size_t>(i)].Inflated(kOnBoundaryM);
      const int c0 = cell_of(b.min.x(), grid.box.min.x(), grid.cell_w, grid.cols);
      const int c1 = cell_of(b.max.x(), grid.box.min.x(), grid.cell_w, grid.cols);
      const int r0 = cell_of(b.min.y(), grid.box.min.y(), grid.cell_h, grid.rows);
      const int r1 = cell_of(b.max.y(), grid.box.min.y(), grid.cell_h, grid.rows);
      for (int r = r0; r <= r1; ++r) {
        for (int c = c0; c <= c1; ++c) grid.cells[static_cast<size_t>(r) * grid.cols + c].push_back(i);
      }
    }
    grids_.emplace(floor, std::move(grid));
  }
  for (size_t k = 0; k < graph.portals.size(); ++k) {
    const Portal& p = graph.portals[k];
    portals_of_[p.a].push_back(static_cast<int>(k));
    if (p.b != p.a) portals_of_[p.b].push_back(static_cast<int>(k));
  }
}

const Region* GraphIndex::RegionAt(const Vec2& p, const std::string& floor) const {
  auto it = grids_.find(floor);
  if (it == grids_.end() || !p.allFinite()) return nullptr;
  const FloorGrid& grid = it->second;
  if (!grid.box.Inflated(kOnBoundaryM).Contains(p)) return nullptr;
  const int c = std::clamp(static_cast<int>(std::floor((p.x() - grid.box.min.x()) / grid.cell_w)),
                           0, grid.cols - 1);
  const int r = std::clamp(static_cast<int>(std::floor((p.y() - grid.box.min.y()) / grid.cell_h)),
                           0, grid.rows - 1);
  // Candidates are in ascending region index, so the first hit is the lowest index.
  for (int i : grid.cells[static_cast<size_t>(r) * grid.cols + c]) {
    if (!boxes_[static_cast<size_t>(i)].Inflated(kOnBoundaryM).Contains(p)) continue;
    const Region& region = graph_.regions[static_cast<size_t>(i)];
    if (internal::InsideOrOn(region.polygon, p, kOnBoundaryM)) return &region;
  }
  return nullptr;
}

std::vector<const Portal*> GraphIndex::PortalsOf(const std::string& region) const {
  std::vector<const Portal*> out;
  auto it = portals_of_.find(region);
  if (it == portals_of_.end()) return out;
  for (int k : it->second) out.push_back(&graph_.portals[static_cast<size_t>(k)]);
  return out;
}

std::vector<std::string> GraphIndex::Neighbours(const std::string& region) const {
  std::set<std::string> out;
  for (const Portal* p : PortalsOf(region)) {
    const std::string& other = p->a == region ? p->b : p->a;
    if (other != region) out.insert(other);
  }
  return {out.begin(), out.end()};
}

RouteResult ShortestRoute(const RegionGraph& graph, const std::string& from,
                          const std::string& to) {
  RouteResult res;
  const int src = graph.RegionIndex(from);
  const int dst = graph.RegionIndex(to);
  if (src < 0 || dst < 0) {
    const std::string& bad = src < 0 ? from : to;
    res.message = "unknown region \"" + bad + "\"; " + internal::RegionRange(graph);
    return res;
  }
  const size_t n = graph.regions.size();
  auto elevation = [&graph](const Region& r) {
    const Floor* f = graph.FindFloor(r.floor);
    return f == nullptr ? 0.0 : f->elevation_m;
  };
  struct Edge {
    int to;
    int portal;
    double cost;
  };
  std::map<std::string, int> index;  // first occurrence of each id, like RegionIndex
  for (size_t i = 0; i < n; ++i) index.emplace(graph.regions[i].id, static_cast<int>(i));
  auto index_of = [&index](const std::string& id) {
    auto it = index.find(id);
    return it == index.end() ? -1 : it->second;
  };
  std::vector<std::vector<Edge>> adj(n);
  for (size_t k = 0; k < graph.portals.size(); ++k) {
    const Portal& p = graph.portals[k];
    const int a = index_of(p.a);
    const int b = index_of(p.b);
    if (a < 0 || b < 0 || a == b) continue;
    const Region& ra = graph.regions[static_cast<size_t>(a)];
    const Region& rb = graph.regions[static_cast<size_t>(b)];
    const Vec2 mid = p.Midpoint();
    double cost = (ra.task_point - mid).norm() + (mid - rb.task_point).norm();
    if (IsVertical(p.kind)) cost += std::abs(elevation(ra) - elevation(rb));
    if (!std::isfinite(cost)) continue;
    adj[static_cast<size_t>(a)].push_back({b, static_cast<int>(k), cost});
    adj[static_cast<size_t>(b)].push_back({a, static_cast<int>(k), cost});
  }
  const double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(n, kInf);
  std::vector<int> prev(n, -1), via(n, -1);
  std::vector<bool> done(n, false);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  dist[static_cast<size_t>(src)] = 0.0;
  queue.push({0.0, src});
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (done[static_cast<size_t>(u)]) continue;
    done[static_cast<size_t>(u)] = true;
    if (u == dst) break;
    for (const Edge& e : adj[static_cast<size_t>(u)]) {
      const double nd = d + e.cost;
      // Strictly shorter only: the first settled predecessor (and lowest portal) keeps ties.
      if (nd < dist[static_cast<size_t>(e.to)]) {
        dist[static_cast<size_t>(e.to)] = nd;
        prev[static_cast<size_t>(e.to)] = u;
        via[static_cast<size_t>(e.to)] = e.portal;
        queue.push({nd, e.to});
      }
    }
  }
  if (!std::isfinite(dist[static_cast<size_t>(dst)])) {
    res.message = "no route from " + from + " to " + to + ": " + to +
                  " is not connected to " + from + " by portals";
    return res;
  }
  res.found = true;
  res.length_m = dist[static_cast<size_t>(dst)];
  for (int v = dst; v >= 0; v = prev[static_cast<size_t>(v)]) {
    res.regions.push_back(graph.regions[static_cast<size_t>(v)].id);
    if (via[static_cast<size_t>(v)] >= 0) {
      res.portals.push_back(graph.portals[static_cast<size_t>(via[static_cast<size_t>(v)])].id);
    }
  }
  std::reverse(res.regions.begin(), res.regions.end());
  std::reverse(res.portals.begin(), res.portals.end());
  return res;
}

const Portal* NarrowestDoor(const RegionGraph& graph) {
  const Portal* narrowest = nullptr;
  for (const Portal& p : graph.portals) {
    if (p.kind != PortalKind::kDoor) continue;
    if (narrowest == nullptr || p.width_m < narrowest->width_m) narrowest = &p;
  }
  return narrowest;
}

}  // namespace sketchnav::graph
