// EnsureValidGraph (lib/sketch/src/repair.hpp), both converters' last step: graphs that fail
// graph::ValidateGraph the ways ambiguous plans make them fail come out valid, with one warning
// line per kind of repair.

#include "repair.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/graph_items.hpp"
#include "sketchnav/core/geometry.hpp"
#include "sketchnav/graph/validate.hpp"

namespace sketchnav::sketch {
namespace {

using core::Vec2;
using ::testing::ElementsAre;

graph::Region Room(const std::string& id, core::Ring outer) {
  graph::Region r;
  r.id = id;
  r.name = id;
  r.floor = "f0";
  r.polygon.outer = std::move(outer);
  r.area_m2 = core::Area(r.polygon);
  r.task_point = core::PoleOfInaccessibility(r.polygon, 0.05);
  return r;
}

// The DXF pipeline's call: no fallback outlines.
std::vector<std::string> Repair(graph::RegionGraph& g) { return EnsureValidGraph(g, {}).warnings; }

graph::RegionGraph OneFloor() {
  graph::RegionGraph g;
  graph::Floor f;
  f.id = "f0";
  g.floors.push_back(f);
  return g;
}

using testing::Door;

// A ring whose vertex (2, 0) lies on its own bottom edge: two 7 m^2 rooms joined at a point.
// Split there into two regions, both valid, the piece named after the region.
TEST(EnsureValidGraphTest, SelfTouchingPolygonIsSplitIntoRegions) {
  graph::RegionGraph g = OneFloor();
  g.regions.push_back(Room("a", {{0, 0}, {4, 0}, {4, 4}, {2.5, 4}, {2, 0}, {1.5, 4}, {0, 4}}));
  ASSERT_FALSE(graph::ValidateGraph(g).ok());
  const std::vector<std::string> warnings = Repair(g);
  const graph::ValidationReport report = graph::ValidateGraph(g);
  for (const std::string& e : report.errors) ADD_FAILURE() << e;
  ASSERT_EQ(g.regions.size(), 2u);
  EXPECT_EQ(g.regions[1].id, "a.2");
  EXPECT_NEAR(g.regions[0].area_m2 + g.regions[1].area_m2, 14.0, 1e-9);
  EXPECT_THAT(warnings, ElementsAre("repaired 1 region polygons that touched themselves or had "
                                    "holes not inside them (split at the touching points into "
                                    "separate regions; holes not inside dropped) (at (3.06, 0.94) "
                                    "m)"));
}

// A hole that reaches out of the outer ring is dropped (the region covers it); a portal that runs
// past the shared boundary is clipped to it; the smaller of two overlapping regions is dropped with
// its portal.
TEST(EnsureValidGraphTest, HolesPortalsOverlaps) {
  graph::RegionGraph g = OneFloor();
  g.regions.push_back(Room("a", {{0, 0}, {4, 0}, {4, 4}, {0, 4}}));
  g.regions[0].polygon.holes.push_back({{1, -0.5}, {1, 1}, {2, 1}});  // pokes out below
  g.regions[0].area_m2 = core::Area(g.regions[0].polygon);
  g.regions.push_back(Room("b", {{4, 0}, {8, 0}, {8, 4}, {4, 4}}));
  g.regions.push_back(Room("c", {{6, 1}, {7, 1}, {7, 2}, {6, 2}}));  // inside b
  g.portals.push_back(Door("d1", "a", "b", {4, 1}, {4, 6}));         // 4..6 is off both boundaries
  g.portals.push_back(Door("d2", "b", "c", {6, 1}, {7, 1}));
  const RepairReport repair = EnsureValidGraph(g, {});
  const std::vector<std::string>& warnings = repair.warnings;
  EXPECT_THAT(repair.region_index, ElementsAre(0, 1, -1));  // c, the smaller, is dropped
  const graph::ValidationReport report = graph::ValidateGraph(g);
  for (const std::string& e : report.errors) ADD_FAILURE() << e;
  ASSERT_EQ(g.regions.size(), 2u);
  EXPECT_TRUE(g.regions[0].polygon.holes.empty());
  EXPECT_NEAR(g.regions[0].area_m2, 16.0, 1e-9);
  ASSERT_EQ(g.portals.size(), 1u);
  EXPECT_NEAR(g.portals[0].p0.y(), 1.0, 1e-9);
  EXPECT_NEAR(g.portals[0].p1.y(), 4.13, 0.011);  // within 0.9 x portal_tolerance_m of (4, 4)
  EXPECT_EQ(warnings.size(), 4u);
}

// A valid graph is left as it is, without warnings.
TEST(EnsureValidGraphTest, ValidGraphUnchanged) {
  graph::RegionGraph g = OneFloor();
  g.regions.push_back(Room("a", {{0, 0}, {4, 0}, {4, 4}, {0, 4}}));
  g.regions.push_back(Room("b", {{4, 0}, {8, 0}, {8, 4}, {4, 4}}));
  g.portals.push_back(Door("d1", "a", "b", {4, 1}, {4, 2}));
  const graph::RegionGraph before = g;
  const std::vector<std::string> warnings = Repair(g);
  EXPECT_TRUE(warnings.empty());
  ASSERT_EQ(g.regions.size(), 2u);
  EXPECT_EQ(g.portals[0].p1, before.portals[0].p1);
}

// The raster pipeline's call: a region whose (simplified) outline breaks a rule takes its exact
// outline; regions that overlap take theirs; the index map follows the regions.
TEST(EnsureValidGraphTest, FallbackOutlinesReplaceFailingPolygons) {
  graph::RegionGraph g = OneFloor();
  g.regions.push_back(Room("a", {{0, 0}, {4, 0}, {4, 4}, {0, 4}}));
  g.regions.push_back(Room("b", {{4, 0}, {8, 0}, {8, 4}, {4, 4}}));
  // a's simplified outline crosses itself; b's reaches 0.5 m into a.
  g.regions[0].polygon.outer = {{0, 0}, {4, 0}, {0, 4}, {4, 4}};
  g.regions[1].polygon.outer = {{3.5, 0}, {8, 0}, {8, 4}, {3.5, 4}};
  g.regions[1].area_m2 = core::Area(g.regions[1].polygon);
  const std::vector<core::Polygon> exact = {
      core::Polygon{{{0, 0}, {4, 0}, {4, 4}, {0, 4}}, {}},
      core::Polygon{{{4, 0}, {8, 0}, {8, 4}, {4, 4}}, {}}};
  g.portals.push_back(Door("d1", "a", "b", {4, 1}, {4, 2}));
  const RepairReport report = EnsureValidGraph(g, exact);
  const graph::ValidationReport v = graph::ValidateGraph(g);
  for (const std::string& e : v.errors) ADD_FAILURE() << e;
  ASSERT_EQ(g.regions.size(), 2u);
  EXPECT_EQ(g.regions[0].polygon.outer, exact[0].outer);
  EXPECT_EQ(g.regions[1].polygon.outer, exact[1].outer);
  EXPECT_NEAR(g.regions[1].area_m2, 16.0, 1e-9);
  EXPECT_THAT(report.region_index, ElementsAre(0, 1));
  ASSERT_EQ(g.portals.size(), 1u);
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_EQ(report.warnings[0].rfind("kept 2 regions at pixel accuracy", 0), 0u)
      << report.warnings[0];
}

}  // namespace
}  // namespace sketchnav::sketch
