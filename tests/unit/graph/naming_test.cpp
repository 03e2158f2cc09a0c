#include "sketchnav/graph/naming.hpp"

#include <gtest/gtest.h>

namespace sketchnav::graph {
namespace {

Region Box(const std::string& id, double x0, double y0, double w, double h) {
  Region r;
  r.id = id;
  r.name = id;
  r.floor = "f0";
  r.polygon.outer = {{x0, y0}, {x0 + w, y0}, {x0 + w, y0 + h}, {x0, y0 + h}};
  r.task_point = {x0 + w / 2, y0 + h / 2};
  r.area_m2 = w * h;
  return r;
}

Portal Door(const std::string& a, const std::string& b, Vec2 p0, Vec2 p1) {
  Portal p;
  p.id = "tmp";
  p.a = a;
  p.b = b;
  p.p0 = p0;
  p.p1 = p1;
  p.width_m = (p1 - p0).norm();
  p.floors = {"f0"};
  return p;
}

TEST(NamingTest, ReadingOrderRowsThenColumns) {
  RegionGraph g;
  g.floors.push_back(Floor{"f0", "f0", 0, 3, 1.5, {}});
  // Two rows of three 4 x 4 rooms; the bottom row's task points jitter by 0.3 m, within tolerance.
  g.regions.push_back(Box("x5", 4, 0.3, 4, 4));
  g.regions.push_back(Box("x1", 0, 4, 4, 4));
  g.regions.push_back(Box("x6", 8, -0.2, 4, 4));
  g.regions.push_back(Box("x3", 8, 4, 4, 4));
  g.regions.push_back(Box("x4", 0, 0, 4, 4));
  g.regions.push_back(Box("x2", 4, 4, 4, 4));
  g.regions[0].name = "Lab";
  g.portals.push_back(Door("x6", "x3", {9, 4}, {10, 4}));
  g.portals.push_back(Door("x2", "x1", {4, 5}, {4, 6}));
  AssignStableIds(g);
  std::vector<std::string> old_order;
  for (const Region& r : g.regions) old_order.push_back(r.name);
  EXPECT_EQ(old_order, (std::vector<std::string>{"r1", "r2", "r3", "r4", "Lab", "r6"}));
  EXPECT_EQ(g.regions[4].id, "r5");
  ASSERT_EQ(g.portals.size(), 2u);
  // x2-x1 becomes r1-r2 (sorted first), x6-x3 becomes r3-r6.
  EXPECT_EQ(g.portals[0].id, "d1");
  EXPECT_EQ(g.portals[0].a, "r1");
  EXPECT_EQ(g.portals[0].b, "r2");
  EXPECT_EQ(g.portals[1].id, "d2");
  EXPECT_EQ(g.portals[1].a, "r3");
  EXPECT_EQ(g.portals[1].b, "r6");
}

TEST(NamingTest, RoomsSideBySideShareARowWhateverTheirTaskPoints) {
  RegionGraph g;
  g.floors.push_back(Floor{"f0", "f0", 0, 3, 1.5, {}});
  // Three 5 m tall rooms side by side; furniture moved their task points 2-3 m apart vertically.
  g.regions.push_back(Box("c", 10, 4, 5, 5));
  g.regions.push_back(Box("a", 0, 4, 5, 5));
  g.regions.push_back(Box("b", 5, 4, 5, 5));
  g.regions[0].task_point.y() = 8.5;
  g.regions[1].task_point.y() = 5.0;
  g.regions[2].task_point.y() = 7.5;
  // A corridor below them, and a tall hall on the right spanning both rows.
  g.regions.push_back(Box("corr", 0, 2, 15, 2));
  g.regions.push_back(Box("tall", 15, 0, 4, 9));
  g.regions[4].task_point.y() = 8.8;
  for (Region& r : g.regions) r.name = "room " + r.id;
  AssignStableIds(g);
  std::vector<std::string> names;
  for (const Region& r : g.regions) names.push_back(r.name);
  // Row 1: the three rooms and the tall hall (each task point inside the other's extent), left
  // to right; row 2: the corridor, whose extent holds none of their task points.
  EXPECT_EQ(names, (std::vector<std::string>{"room a", "room b", "room c", "room tall", "room corr"}));
}

TEST(NamingTest, FloorsInGraphOrderAndVerticalPortalsSeparate) {
  RegionGraph g;
  g.floors.push_back(Floor{"ground", "", 0, 3, 1.5, {}});
  g.floors.push_back(Floor{"first", "", 3, 3, 1.5, {}});
  Region up = Box("u", 0, 0, 3, 3);
  up.floor = "first";
  g.regions.push_back(up);
  g.regions.push_back(Box("g", 0, 0, 3, 3));
  g.regions[1].floor = "ground";
  Portal stair = Door("u", "g", {1, 1}, {2, 1});
  stair.kind = PortalKind::kStair;
  g.portals.push_back(stair);
  AssignStableIds(g);
  EXPECT_EQ(g.regions[0].floor, "ground");
  EXPECT_EQ(g.regions[0].id, "r1");
  EXPECT_EQ(g.portals[0].id, "s1");
  EXPECT_EQ(g.portals[0].a, "r1");
  EXPECT_EQ(g.portals[0].b, "r2");
}

TEST(NamingTest, Idempotent) {
  RegionGraph g;
  g.floors.push_back(Floor{"f0", "f0", 0, 3, 1.5, {}});
  g.regions.push_back(Box("b", 5, 0, 4, 4));
  g.regions.push_back(Box("a", 0, 0, 4, 4));
  g.portals.push_back(Door("a", "b", {4, 1}, {4, 2}));
  AssignStableIds(g);
  const RegionGraph once = g;
  AssignStableIds(g);
  for (size_t i = 0; i < g.regions.size(); ++i) EXPECT_EQ(g.regions[i].id, once.regions[i].id);
  EXPECT_EQ(g.portals[0].id, once.portals[0].id);
}

}  // namespace
}  // namespace sketchnav::graph
