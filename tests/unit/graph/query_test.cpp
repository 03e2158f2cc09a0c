#include "sketchnav/graph/query.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "test_graphs.hpp"

namespace sketchnav::graph {
namespace {

using ::testing::ElementsAre;
using ::testing::IsEmpty;
using testing::MakeFloor;
using testing::MakePortal;
using testing::MakeRegion;
using testing::Rect;
using testing::TwoByTwo;

std::string IdAt(const GraphIndex& index, double x, double y, const std::string& floor = "f0") {
  const Region* r = index.RegionAt({x, y}, floor);
  return r == nullptr ? "none" : r->id;
}

TEST(GraphIndexTest, RegionAtInteriorPoints) {
  const RegionGraph g = TwoByTwo();
  const GraphIndex index(g);
  EXPECT_EQ(IdAt(index, 1, 7), "r1");
  EXPECT_EQ(IdAt(index, 7, 7), "r2");
  EXPECT_EQ(IdAt(index, 1, 1), "r3");
  EXPECT_EQ(IdAt(index, 7.9, 0.1), "r4");
  EXPECT_EQ(IdAt(index, -0.1, 1), "none");
  EXPECT_EQ(IdAt(index, 9, 9), "none");
  EXPECT_EQ(IdAt(index, 1, 1, "f1"), "none");
  EXPECT_EQ(IdAt(index, std::nan(""), 1), "none");
}

TEST(GraphIndexTest, SharedBoundariesGoToTheLowestIndex) {
  const RegionGraph g = TwoByTwo();
  const GraphIndex index(g);
  EXPECT_EQ(IdAt(index, 4, 6), "r1");  // r1 | r2
  EXPECT_EQ(IdAt(index, 2, 4), "r1");  // r1 / r3
  EXPECT_EQ(IdAt(index, 4, 4), "r1");  // the corner of all four
  EXPECT_EQ(IdAt(index, 4, 2), "r3");  // r3 | r4
  EXPECT_EQ(IdAt(index, 6, 4), "r2");  // r2 / r4
  EXPECT_EQ(IdAt(index, 8, 0), "r4");  // outer corner
}

TEST(GraphIndexTest, HolesAreNotInside) {
  RegionGraph g = TwoByTwo();
  g.regions[3].polygon.holes.push_back({{5.5, 1.5}, {5.5, 2.5}, {6.5, 2.5}, {6.5, 1.5}});
  const GraphIndex index(g);
  EXPECT_EQ(IdAt(index, 6, 2), "none");
  EXPECT_EQ(IdAt(index, 6.5, 2), "r4");  // on the pillar's boundary
  EXPECT_EQ(IdAt(index, 6.6, 2), "r4");
}

TEST(GraphIndexTest, ManyRegionsUseTheGrid) {
  // A 20 x 20 block of 1 m cells: every cell centre finds its own region.
  RegionGraph g;
  g.floors.push_back(MakeFloor("f0"));
  for (int row = 0; row < 20; ++row) {
    for (int col = 0; col < 20; ++col) {
      g.regions.push_back(MakeRegion("c" + std::to_string(row * 20 + col), "f0",
                                     {Rect(col, row, col + 1, row + 1), {}}));
    }
  }
  const GraphIndex index(g);
  for (int row = 0; row < 20; ++row) {
    for (int col = 0; col < 20; ++col) {
      EXPECT_EQ(IdAt(index, col + 0.5, row + 0.5), "c" + std::to_string(row * 20 + col));
    }
  }
  EXPECT_EQ(IdAt(index, 20, 20), "c399");
  EXPECT_EQ(IdAt(index, 10, 10), "c189");  // corner of c189, c190, c209, c210: lowest index
}

TEST(GraphIndexTest, PortalsAndNeighbours) {
  const RegionGraph g = TwoByTwo();
  const GraphIndex index(g);
  std::vector<std::string> ids;
  for (const Portal* p : index.PortalsOf("r4")) ids.push_back(p->id);
  EXPECT_THAT(ids, ElementsAre("d3", "d4"));
  EXPECT_THAT(index.Neighbours("r1"), ElementsAre("r2", "r3"));
  EXPECT_THAT(index.Neighbours("r4"), ElementsAre("r2", "r3"));
  EXPECT_THAT(index.Neighbours("r9"), IsEmpty());
  EXPECT_THAT(index.PortalsOf("r9"), IsEmpty());
}

TEST(GraphIndexTest, NeighboursAreUniqueWithParallelPortals) {
  RegionGraph g = TwoByTwo();
  g.portals.push_back(MakePortal("d5", "r2", "r1", {4, 7}, {4, 7.8}, 0.8));
  const GraphIndex index(g);
  EXPECT_THAT(index.Neighbours("r1"), ElementsAre("r2", "r3"));
  EXPECT_EQ(index.PortalsOf("r1").size(), 3u);
}

// Three 4 m rooms in a row, doors at the middle of the shared walls: each hop is 2 + 2 m.
RegionGraph Chain() {
  RegionGraph g;
  g.floors.push_back(MakeFloor("f0"));
  g.regions.push_back(MakeRegion("r1", "f0", {Rect(0, 0, 4, 4), {}}));
  g.regions.push_back(MakeRegion("r2", "f0", {Rect(4, 0, 8, 4), {}}));
  g.regions.push_back(MakeRegion("r3", "f0", {Rect(8, 0, 12, 4), {}}));
  g.portals.push_back(MakePortal("d1", "r1", "r2", {4, 1.5}, {4, 2.5}, 1.0));
  g.portals.push_back(MakePortal("d2", "r2", "r3", {8, 1.5}, {8, 2.5}, 1.0));
  return g;
}

TEST(ShortestRouteTest, Chain) {
  const RouteResult r = ShortestRoute(Chain(), "r1", "r3");
  ASSERT_TRUE(r.found) << r.message;
  EXPECT_THAT(r.regions, ElementsAre("r1", "r2", "r3"));
  EXPECT_THAT(r.portals, ElementsAre("d1", "d2"));
  EXPECT_DOUBLE_EQ(r.length_m, 8.0);
  const RouteResult back = ShortestRoute(Chain(), "r3", "r1");
  EXPECT_THAT(back.regions, ElementsAre("r3", "r2", "r1"));
  EXPECT_DOUBLE_EQ(back.length_m, 8.0);
}

TEST(ShortestRouteTest, SameRegion) {
  const RouteResult r = ShortestRoute(Chain(), "r2", "r2");
  ASSERT_TRUE(r.found);
  EXPECT_THAT(r.regions, ElementsAre("r2"));
  EXPECT_THAT(r.portals, IsEmpty());
  EXPECT_EQ(r.length_m, 0.0);
}

TEST(ShortestRouteTest, DiamondTakesTheShorterSide) {
  RegionGraph g = TwoByTwo();
  // Move d1 up by 1 m: r1 -> r2 now costs 2 sqrt(5) m, so r1 -> r3 -> r4 (8 m) beats
  // r1 -> r2 -> r4 (2 sqrt(5) + 4 m).
  g.portals[0].p0 = {4, 6.5};
  g.portals[0].p1 = {4, 7.5};
  const RouteResult r = ShortestRoute(g, "r1", "r4");
  ASSERT_TRUE(r.found);
  EXPECT_THAT(r.regions, ElementsAre("r1", "r3", "r4"));
  EXPECT_THAT(r.portals, ElementsAre("d2", "d4"));
  EXPECT_DOUBLE_EQ(r.length_m, 8.0);
  const RouteResult r2 = ShortestRoute(g, "r2", "r3");
  EXPECT_THAT(r2.regions, ElementsAre("r2", "r4", "r3"));
  EXPECT_DOUBLE_EQ(r2.length_m, 8.0);
}

TEST(ShortestRouteTest, TiesAreBrokenByRegionIndex) {
  // Both sides of the symmetric diamond are 8 m; r2 (index 1) is settled before r3 (index 2).
  const RouteResult r = ShortestRoute(TwoByTwo(), "r1", "r4");
  EXPECT_THAT(r.regions, ElementsAre("r1", "r2", "r4"));
  EXPECT_DOUBLE_EQ(r.length_m, 8.0);
}

TEST(ShortestRouteTest, VerticalPortalsAddTheElevationDifference) {
  RegionGraph g = Chain();
  g.floors.push_back(MakeFloor("f1", 3.5));
  g.regions.push_back(MakeRegion("r4", "f1", {Rect(8, 0, 12, 4), {}}, RegionKind::kStairwell));
  g.portals.push_back(MakePortal("s1", "r3", "r4", {9, 2}, {11, 2}, 2.0, "f0", PortalKind::kStair));
  const RouteResult r = ShortestRoute(g, "r1", "r4");
  ASSERT_TRUE(r.found);
  EXPECT_THAT(r.portals, ElementsAre("d1", "d2", "s1"));
  EXPECT_DOUBLE_EQ(r.length_m, 8.0 + 3.5);
}

TEST(ShortestRouteTest, UnknownAndUnreachable) {
  RegionGraph g = Chain();
  RouteResult r = ShortestRoute(g, "r1", "r9");
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.message, "unknown region \"r9\"; regions are r1..r3");
  r = ShortestRoute(g, "x", "r1");
  EXPECT_EQ(r.message, "unknown region \"x\"; regions are r1..r3");
  g.regions[1].id = "hall";
  EXPECT_EQ(ShortestRoute(g, "r2", "r1").message, "unknown region \"r2\"; regions are r1, hall, r3");

  g = Chain();
  g.portals.pop_back();
  r = ShortestRoute(g, "r1", "r3");
  EXPECT_FALSE(r.found);
  EXPECT_EQ(r.message, "no route from r1 to r3: r3 is not connected to r1 by portals");
  EXPECT_THAT(r.regions, IsEmpty());
}

// ScaledGraph: every horizontal length times the factor, heights kept, the source frame still
// maps pixels onto the scaled geometry.
TEST(ScaledGraphTest, ScalesLengthsAreasAndTheSourceFrame) {
  RegionGraph g = TwoByTwo();
  g.floors[0].ceiling_m = 2.8;
  g.floors[0].frame.resolution_m = 0.05;
  g.floors[0].frame.height_px = 200;
  g.floors[0].frame.origin = core::Pose2{1.0, -2.0, 0.5};
  g.walls.push_back(Wall{"f0", {{0, 0}, {8, 0}}});
  const RegionGraph s = ScaledGraph(g, 2.5);
  EXPECT_EQ(s.regions[1].polygon.outer, (core::Ring{{10, 10}, {20, 10}, {20, 20}, {10, 20}}));
  EXPECT_DOUBLE_EQ(s.regions[1].area_m2, 100.0);  // 16 m^2 * 2.5^2
  EXPECT_EQ(s.regions[1].task_point, Vec2(15, 15));
  EXPECT_EQ(s.portals[2].p0, Vec2(14, 10));
  EXPECT_EQ(s.portals[2].p1, Vec2(16, 10));
  EXPECT_DOUBLE_EQ(s.portals[2].width_m, 2.0);
  EXPECT_EQ(s.walls[0].points[1], Vec2(20, 0));
  EXPECT_EQ(s.floors[0].ceiling_m, 2.8);
  EXPECT_EQ(s.floors[0].elevation_m, 0.0);
  EXPECT_DOUBLE_EQ(s.floors[0].frame.resolution_m, 0.125);
  const Vec2 before = g.floors[0].frame.PixelToMetres(17, 40);
  const Vec2 after = s.floors[0].frame.PixelToMetres(17, 40);
  EXPECT_NEAR(after.x(), 2.5 * before.x(), 1e-12);
  EXPECT_NEAR(after.y(), 2.5 * before.y(), 1e-12);
  EXPECT_EQ(s.floors[0].frame.origin.yaw_rad, 0.5);
}

}  // namespace
}  // namespace sketchnav::graph
