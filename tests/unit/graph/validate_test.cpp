#include "sketchnav/graph/validate.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

std::vector<std::string> Errors(const RegionGraph& g) { return ValidateGraph(g).errors; }

TEST(ValidationOptionsTest, DefaultOptionsAreValid) {
  EXPECT_TRUE(ValidationOptions().Validate().ok());
}

TEST(ValidationOptionsTest, BadTolerancesAreNamed) {
  ValidationOptions o;
  o.overlap_tolerance_m = 0.0;
  EXPECT_EQ(o.Validate().message(), "overlap_tolerance_m = 0: must be finite and > 0");
  o = {};
  o.portal_tolerance_m = std::numeric_limits<double>::infinity();
  EXPECT_EQ(o.Validate().message(), "portal_tolerance_m = inf: must be finite and > 0");
}

TEST(ValidateGraphTest, GoodTwoByTwoPasses) {
  const ValidationReport r = ValidateGraph(TwoByTwo());
  EXPECT_TRUE(r.ok());
  EXPECT_THAT(r.errors, IsEmpty());
  EXPECT_THAT(r.warnings, IsEmpty());
  EXPECT_THAT(r.isolated_regions, IsEmpty());
}

TEST(ValidateGraphTest, GoodTwoFloorGraphPasses) {
  RegionGraph g = TwoByTwo();
  g.floors.push_back(MakeFloor("f1", 3.0));
  g.regions.push_back(MakeRegion("r5", "f1", {Rect(0, 0, 4, 4), {}}, RegionKind::kStairwell));
  g.portals.push_back(MakePortal("s1", "r3", "r5", {1, 2}, {3, 2}, 2.0, "f0", PortalKind::kStair));
  g.portals.back().floors = {"f0", "f1"};
  const ValidationReport r = ValidateGraph(g);
  EXPECT_THAT(r.errors, IsEmpty());
  EXPECT_THAT(r.warnings, IsEmpty());
}

TEST(ValidateGraphTest, EmptyGraph) {
  EXPECT_THAT(Errors(RegionGraph{}), ElementsAre("graph has no floors", "graph has no regions"));
}

TEST(ValidateGraphTest, DuplicateIds) {
  RegionGraph g = TwoByTwo();
  g.floors.push_back(MakeFloor("f0"));
  EXPECT_THAT(Errors(g), ElementsAre("floors[1] (f0): duplicate id (also floors[0])"));

  g = TwoByTwo();
  g.regions.push_back(MakeRegion("r2", "f0", {Rect(8, 4, 12, 8), {}}));
  EXPECT_THAT(Errors(g), ElementsAre("regions[4] (r2): duplicate id (also regions[1])"));

  g = TwoByTwo();
  g.portals[3].id = "d1";
  EXPECT_THAT(Errors(g), ElementsAre("portals[3] (d1): duplicate id (also portals[0])"));
}

TEST(ValidateGraphTest, FloorRules) {
  RegionGraph g = TwoByTwo();
  g.floors[0].ceiling_m = 0.0;
  EXPECT_THAT(Errors(g), ElementsAre("floors[0] (f0): ceiling_m = 0 must be finite and > 0",
                                     "floors[0] (f0): flight_height_m = 1.5 must be > 0 and < "
                                     "ceiling_m = 0"));
  g = TwoByTwo();
  g.floors[0].flight_height_m = 3.0;
  EXPECT_THAT(Errors(g), ElementsAre("floors[0] (f0): flight_height_m = 3 must be > 0 and < "
                                     "ceiling_m = 3"));
}

TEST(ValidateGraphTest, RegionFloorMustExist) {
  RegionGraph g = TwoByTwo();
  g.regions[1].floor = "f9";
  EXPECT_THAT(Errors(g),
              ElementsAre("regions[1] (r2): floor \"f9\" does not exist; floors are f0",
                          "portals[0] (d1): door joins regions of two floors (r1 on f0, r2 on f9); "
                          "only stair, elevator and shaft portals may",
                          "portals[2] (d3): door joins regions of two floors (r2 on f9, r4 on f0); "
                          "only stair, elevator and shaft portals may"));
}

TEST(ValidateGraphTest, PolygonMustBeSimple) {
  RegionGraph g = TwoByTwo();
  // An 8-gon whose closing edge 7 (26, 5) -> (20, 0) cuts through edge 3 (24, 2) -> (24, 4).
  core::Ring ring = {{20, 0}, {22, 0}, {24, 0}, {24, 2}, {24, 4}, {22, 4}, {20, 4}, {26, 5}};
  g.regions.push_back(MakeRegion("r5", "f0", {ring, {}}));
  const ValidationReport r = ValidateGraph(g);
  EXPECT_THAT(r.errors, ElementsAre("regions[4] (r5): polygon is not simple (edges 3 and 7 cross)"));

  g = TwoByTwo();
  g.regions[0].polygon.outer = {{0, 4}, {4, 4}, {4, 4}, {4, 8}, {0, 8}};
  EXPECT_THAT(Errors(g),
              ElementsAre("regions[0] (r1): polygon is not simple (vertices 1 and 2 coincide)"));

  g = TwoByTwo();
  g.regions[0].polygon.outer = {{0, 4}, {4, 4}};
  EXPECT_THAT(Errors(g), ElementsAre("regions[0] (r1): polygon is not simple (it has 2 vertices; "
                                     "at least 3 are needed)"));
}

TEST(ValidateGraphTest, NonFiniteCoordinate) {
  RegionGraph g = TwoByTwo();
  g.regions[0].polygon.outer[1].x() = std::nan("");
  EXPECT_THAT(Errors(g), ElementsAre("regions[0] (r1): polygon has a non-finite coordinate"));
}

TEST(ValidateGraphTest, OuterRingMustBeCounterClockwise) {
  RegionGraph g = TwoByTwo();
  std::reverse(g.regions[0].polygon.outer.begin(), g.regions[0].polygon.outer.end());
  EXPECT_THAT(Errors(g), ElementsAre("regions[0] (r1): polygon's outer ring is clockwise (signed "
                                     "area -16 m^2); it must be counter-clockwise"));
}

TEST(ValidateGraphTest, HolesMustBeClockwiseAndInside) {
  RegionGraph g = TwoByTwo();
  Region& r4 = g.regions[3];
  r4.polygon.holes.push_back(Rect(5.5, 1.5, 6.5, 2.5));  // counter-clockwise
  r4.area_m2 = 15.0;
  r4.task_point = {7, 3};
  EXPECT_THAT(Errors(g), ElementsAre("regions[3] (r4): hole 0 is counter-clockwise (signed area 1 "
                                     "m^2); holes must be clockwise"));

  r4.polygon.holes[0] = {{9, 1}, {9, 2}, {10, 2}, {10, 1}};  // clockwise, outside
  EXPECT_THAT(Errors(g), ElementsAre("regions[3] (r4): hole 0 is not inside the outer ring (vertex "
                                     "0 at (9, 1) is outside)"));
}

TEST(ValidateGraphTest, AreaMustMatchPolygon) {
  RegionGraph g = TwoByTwo();
  g.regions[0].area_m2 = 10.0;
  EXPECT_THAT(Errors(g), ElementsAre("regions[0] (r1): area_m2 = 10 differs from the polygon's "
                                     "area 16 m^2 by more than 1 %"));
  g.regions[0].area_m2 = 16.1;  // within 1 %
  EXPECT_THAT(Errors(g), IsEmpty());
}

TEST(ValidateGraphTest, TaskPointMustBeInside) {
  RegionGraph g = TwoByTwo();
  g.regions[2].task_point = {5, 2};
  EXPECT_THAT(Errors(g),
              ElementsAre("regions[2] (r3): task_point (5, 2) is not inside its polygon"));
}

TEST(ValidateGraphTest, OverlapBeyondTolerance) {
  RegionGraph g = TwoByTwo();
  // r3 grows a 1 m x 0.5 m bump into r1's lower right corner, away from door d2. r1's lower edge
  // runs through the bump: its samples at x = 3.05, 3.1 are within 0.1 m of the bump's side.
  g.regions[2] = MakeRegion("r3", "f0", {{{0, 0}, {4, 0}, {4, 4.5}, {3, 4.5}, {3, 4}, {0, 4}}, {}});
  EXPECT_THAT(Errors(g), ElementsAre("regions r1 and r3 overlap on floor f0: point (3.15, 4) of "
                                     "r1 is 0.15 m inside r3 (tolerance 0.1 m)"));
  ValidationOptions loose;
  loose.overlap_tolerance_m = 0.6;
  EXPECT_THAT(ValidateGraph(g, loose).errors, IsEmpty());
}

TEST(ValidateGraphTest, HugeRegionIsCheckedWithinBoundedMemory) {
  // Edges of 5e7 m sampled every 5 cm asked for 1e9 points each (bad_alloc); beyond 2^31 the
  // interval count overflowed an int (found by tests/fuzz/graph_fuzz). Edges are now sampled in
  // at most 65536 intervals, so the overlap with r1 (a 4 m room inside the huge region) is still
  // found through r1's own samples.
  RegionGraph g = TwoByTwo();
  g.regions.push_back(MakeRegion("r5", "f0", {Rect(100, 100, 5e7, 5e7), {}}));
  ValidationReport report = ValidateGraph(g);
  EXPECT_THAT(report.errors, IsEmpty());
  EXPECT_THAT(report.isolated_regions, ElementsAre("r5"));
  g.regions.back() = MakeRegion("r5", "f0", {Rect(-1e7, -1e7, 5e7, 5e7), {}});
  report = ValidateGraph(g);
  ASSERT_FALSE(report.errors.empty());
  EXPECT_THAT(report.errors.front(), ::testing::StartsWith("regions r1 and r5 overlap on floor f0"));
}

TEST(ValidateGraphTest, IdenticalRegionsOverlap) {
  RegionGraph g = TwoByTwo();
  g.regions.push_back(MakeRegion("r5", "f0", {Rect(0, 0, 4, 4), {}}));
  g.portals.push_back(MakePortal("d5", "r4", "r5", {4, 1.5}, {4, 2.5}, 1.0));
  EXPECT_THAT(Errors(g), ElementsAre("regions r3 and r5 overlap on floor f0: point (2, 2) of r3 is "
                                     "2 m inside r5 (tolerance 0.1 m)"));
}

TEST(ValidateGraphTest, PortalMustLieOnSharedBoundary) {
  RegionGraph g = TwoByTwo();
  g.portals[0].p0 = {3, 5.5};
  g.portals[0].p1 = {3, 6.5};
  EXPECT_THAT(Errors(g), ElementsAre("portals[0] (d1): segment is not on the shared boundary of r1 "
                                     "and r2 (point (3, 5.5) is 1 m from r1's boundary; tolerance "
                                     "0.15 m)"));
}

TEST(ValidateGraphTest, PortalWidthAndEnds) {
  RegionGraph g = TwoByTwo();
  g.portals[2].width_m = 0.0;
  EXPECT_THAT(Errors(g), ElementsAre("portals[2] (d3): width_m = 0 must be finite and > 0"));

  g = TwoByTwo();
  g.portals[3].b = "r3";
  EXPECT_THAT(Errors(g), ElementsAre("portals[3] (d4): joins region r3 to itself"));

  g = TwoByTwo();
  g.portals[3].b = "r9";
  EXPECT_THAT(Errors(g), ElementsAre("portals[3] (d4): region b = \"r9\" does not exist; regions "
                                     "are r1..r4"));
}

TEST(ValidateGraphTest, VerticalPortalsJoinTwoListedFloors) {
  RegionGraph g = TwoByTwo();
  g.portals[3].kind = PortalKind::kStair;
  EXPECT_THAT(Errors(g), ElementsAre("portals[3] (d4): stair joins two regions of floor f0; a "
                                     "vertical portal joins two floors"));

  g = TwoByTwo();
  g.floors.push_back(MakeFloor("f1", 3.0));
  g.regions.push_back(MakeRegion("r5", "f1", {Rect(0, 0, 4, 4), {}}, RegionKind::kStairwell));
  g.portals.push_back(MakePortal("s1", "r3", "r5", {1, 2}, {3, 2}, 2.0, "f0", PortalKind::kStair));
  EXPECT_THAT(Errors(g), ElementsAre("portals[4] (s1): floors = [f0] must list f0 and f1"));

  g.portals.back().kind = PortalKind::kDoor;
  EXPECT_THAT(Errors(g), ElementsAre("portals[4] (s1): door joins regions of two floors (r3 on f0, "
                                     "r5 on f1); only stair, elevator and shaft portals may"));
}

TEST(ValidateGraphTest, HorizontalPortalListsItsFloor) {
  RegionGraph g = TwoByTwo();
  g.portals[1].floors = {};
  EXPECT_THAT(Errors(g), ElementsAre("portals[1] (d2): floors = [] must be [f0]"));
}

TEST(ValidateGraphTest, IsolatedRegionsAreWarnings) {
  RegionGraph g = TwoByTwo();
  g.portals.erase(g.portals.begin() + 2, g.portals.end());  // drop d3 and d4
  const ValidationReport r = ValidateGraph(g);
  EXPECT_TRUE(r.ok());
  EXPECT_THAT(r.isolated_regions, ElementsAre("r4"));
  EXPECT_THAT(r.warnings, ElementsAre("regions[3] (r4): not reachable from the largest connected "
                                      "component (3 of 4 regions, including r1)"));
}

TEST(ValidateGraphTest, LargestComponentWinsOverLowerIndex) {
  RegionGraph g = TwoByTwo();
  g.portals = {g.portals[3], g.portals[2]};  // only r3-r4 and r2-r4: r1 alone
  const ValidationReport r = ValidateGraph(g);
  EXPECT_THAT(r.isolated_regions, ElementsAre("r1"));
}

}  // namespace
}  // namespace sketchnav::graph
