#pragma once
/// @file
/// Queries on a region graph: the region at a point (through a spatial index), the portals and
/// neighbours of a region, and the shortest region route (Dijkstra over portals).

#include <map>
#include <string>
#include <vector>

#include "sketchnav/graph/region_graph.hpp"

namespace sketchnav::graph {

/// A read-only index over a graph. It keeps a reference: `graph` must outlive the index and must
/// not change while the index is used. Building is O(regions + portals); the spatial index is a
/// uniform grid of buckets per floor over the regions' bounding boxes (about one region per cell).
class GraphIndex {
 public:
  explicit GraphIndex(const RegionGraph& graph);

  /// The region of floor `floor` containing `p` (graph frame, m): inside its outer ring and not
  /// inside a hole, boundaries included (within 1e-9 m). On a boundary shared by several regions
  /// the one with the lowest index in `graph.regions` wins. nullptr if none or the floor is unknown.
  const Region* RegionAt(const Vec2& p, const std::string& floor) const;

  /// The portals that touch `region` (as a or b), in graph order; empty for an unknown id.
  std::vector<const Portal*> PortalsOf(const std::string& region) const;

  /// The ids of the regions that share a portal with `region`, sorted and unique.
  std::vector<std::string> Neighbours(const std::string& region) const;

  const RegionGraph& graph() const { return graph_; }

 private:
  struct FloorGrid {
    core::Box2 box;
    int cols = 1;
    int rows = 1;
    double cell_w = 1.0;
    double cell_h = 1.0;
    std::vector<std::vector<int>> cells;  ///< region indices per cell, ascending
  };
  const RegionGraph& graph_;
  std::map<std::string, FloorGrid> grids_;
  std::map<std::string, std::vector<int>> portals_of_;  ///< portal indices per region id
  std::vector<core::Box2> boxes_;
};

/// The outcome of ShortestRoute. Not finding a route is an outcome, not an error.
struct RouteResult {
  /// True if a route exists.
  bool found = false;
  /// Why there is no route (names the ids), or "" when found.
  std::string message;
  /// Region ids from `from` to `to` inclusive (just `from` when from == to).
  std::vector<std::string> regions;
  /// Portal ids crossed, one fewer than regions.
  std::vector<std::string> portals;
  /// Route length (m): sum of the edge costs below.
  double length_m = 0.0;
};

/// Dijkstra over portals: nodes are regions, and crossing portal k from region a to region b costs
/// |task_point(a) - midpoint(k)| + |midpoint(k) - task_point(b)|, plus |elevation(a) -
/// elevation(b)| for vertical portals (floor elevations). Portals naming unknown regions are
/// ignored. Deterministic: among equal-length routes, the one whose regions are settled first in
/// (distance, region index) order wins, and between parallel portals the lower portal index.
/// Unknown `from` / `to` -> found = false with a message naming the id and the valid ids.
RouteResult ShortestRoute(const RegionGraph& graph, const std::string& from, const std::string& to);

/// The narrowest portal of kind door (first in graph order among equals), or nullptr when the
/// graph has none. Openings and vertical portals are not doors.
const Portal* NarrowestDoor(const RegionGraph& graph);

}  // namespace sketchnav::graph
