#pragma once
// Tiny synthetic graphs with known answers, shared by the graph and render tests.

#include <string>

#include "sketchnav/graph/region_graph.hpp"

namespace sketchnav::graph::testing {

/// Counter-clockwise axis-aligned rectangle.
inline core::Ring Rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

/// A region with the polygon's area and the centre of its bounding box as task point.
inline Region MakeRegion(const std::string& id, const std::string& floor, core::Polygon polygon,
                         RegionKind kind = RegionKind::kRoom) {
  Region r;
  r.id = id;
  r.name = id;
  r.kind = kind;
  r.floor = floor;
  r.polygon = std::move(polygon);
  r.area_m2 = core::Area(r.polygon);
  const core::Box2 b = core::BoundingBox(r.polygon.outer);
  r.task_point = 0.5 * (b.min + b.max);
  return r;
}

inline Portal MakePortal(const std::string& id, const std::string& a, const std::string& b,
                         Vec2 p0, Vec2 p1, double width_m, const std::string& floor = "f0",
                         PortalKind kind = PortalKind::kDoor) {
  Portal p;
  p.id = id;
  p.a = a;
  p.b = b;
  p.kind = kind;
  p.p0 = p0;
  p.p1 = p1;
  p.width_m = width_m;
  p.floors = {floor};
  return p;
}

inline Floor MakeFloor(const std::string& id, double elevation_m = 0.0) {
  Floor f;
  f.id = id;
  f.name = "Floor " + id;
  f.elevation_m = elevation_m;
  return f;
}

/// Four 4 m x 4 m rooms on floor f0:
///   r1 [0,4]x[4,8]  r2 [4,8]x[4,8]
///   r3 [0,4]x[0,4]  r4 [4,8]x[0,4]
/// doors d1 r1-r2 (x = 4, y 5.5..6.5, 1.0 m), d2 r1-r3 (y = 4, x 1.5..2.5, 1.0 m),
/// d3 r2-r4 (y = 4, x 5.6..6.4, 0.8 m), d4 r3-r4 (x = 4, y 1.5..2.5, 1.0 m). Task points at the
/// room centres; every door's midpoint is 2 m from both centres.
inline RegionGraph TwoByTwo() {
  RegionGraph g;
  g.floors.push_back(MakeFloor("f0"));
  g.regions.push_back(MakeRegion("r1", "f0", {Rect(0, 4, 4, 8), {}}));
  g.regions.push_back(MakeRegion("r2", "f0", {Rect(4, 4, 8, 8), {}}, RegionKind::kCorridor));
  g.regions.push_back(MakeRegion("r3", "f0", {Rect(0, 0, 4, 4), {}}));
  g.regions.push_back(MakeRegion("r4", "f0", {Rect(4, 0, 8, 4), {}}, RegionKind::kHall));
  g.portals.push_back(MakePortal("d1", "r1", "r2", {4, 5.5}, {4, 6.5}, 1.0));
  g.portals.push_back(MakePortal("d2", "r1", "r3", {1.5, 4}, {2.5, 4}, 1.0));
  g.portals.push_back(MakePortal("d3", "r2", "r4", {5.6, 4}, {6.4, 4}, 0.8));
  g.portals.push_back(MakePortal("d4", "r3", "r4", {4, 1.5}, {4, 2.5}, 1.0));
  return g;
}

}  // namespace sketchnav::graph::testing
