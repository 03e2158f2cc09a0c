#pragma once
// A two-floor graph and its static maps, for the multi-floor and mission tests.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sketchnav/graph/region_graph.hpp"
#include "sketchnav/plan/static_map.hpp"

namespace sketchnav::plan::test_graphs {

using core::Vec2;

inline graph::Region Box(const std::string& id, const std::string& floor, double x0, double y0,
                         double x1, double y1, Vec2 task, graph::RegionKind kind) {
  graph::Region r;
  r.id = id;
  r.name = id;
  r.kind = kind;
  r.floor = floor;
  r.polygon.outer = {Vec2(x0, y0), Vec2(x1, y0), Vec2(x1, y1), Vec2(x0, y1)};
  r.task_point = task;
  r.area_m2 = (x1 - x0) * (y1 - y0);
  return r;
}

// Floor a (elevation 0): stairwell A1 [0, 3.9] x [0, 4] and room A2 [4.1, 8] x [0, 4], door d1
// at x = 4 for y in [1.5, 2.5]. Floor b (elevation 3): stairwell B1 [0, 3.9] x [0, 4]. Stair s1
// joins A1 and B1 with its footprint across x in [1, 3] at y = 2.
inline graph::RegionGraph TwoFloors() {
  graph::RegionGraph g;
  graph::Floor a;
  a.id = "a";
  a.elevation_m = 0.0;
  graph::Floor b;
  b.id = "b";
  b.elevation_m = 3.0;
  g.floors = {a, b};
  g.regions = {Box("A1", "a", 0, 0, 3.9, 4, Vec2(2, 3), graph::RegionKind::kStairwell),
               Box("A2", "a", 4.1, 0, 8, 4, Vec2(6, 2), graph::RegionKind::kRoom),
               Box("B1", "b", 0, 0, 3.9, 4, Vec2(3, 3), graph::RegionKind::kStairwell)};
  graph::Portal d1;
  d1.id = "d1";
  d1.a = "A1";
  d1.b = "A2";
  d1.p0 = Vec2(4, 1.5);
  d1.p1 = Vec2(4, 2.5);
  d1.width_m = 1.0;
  d1.floors = {"a"};
  graph::Portal s1;
  s1.id = "s1";
  s1.a = "A1";
  s1.b = "B1";
  s1.kind = graph::PortalKind::kStair;
  s1.p0 = Vec2(1, 2);
  s1.p1 = Vec2(3, 2);
  s1.width_m = 2.0;
  s1.floors = {"a", "b"};
  g.portals = {d1, s1};
  return g;
}

inline std::vector<FloorMap> Maps(const graph::RegionGraph& g,
                                  const std::vector<StaticObstacle>& obstacles = {}) {
  std::vector<FloorMap> maps;
  for (const graph::Floor& f : g.floors) {
    auto m = BuildFloorMap(g, f.id, obstacles);
    EXPECT_TRUE(m.ok()) << m.status().ToString();
    maps.push_back(*std::move(m));
  }
  return maps;
}

}  // namespace sketchnav::plan::test_graphs
