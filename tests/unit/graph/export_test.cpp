#include "sketchnav/graph/export.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sketchnav/core/json_util.hpp"
#include "test_graphs.hpp"

namespace sketchnav::graph {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::MakeFloor;
using testing::MakePortal;
using testing::MakeRegion;
using testing::Rect;

RegionGraph TwoFloors() {
  RegionGraph g = testing::TwoByTwo();
  g.floors.push_back(MakeFloor("f1", 3.0));
  g.regions.push_back(MakeRegion("r5", "f1", {Rect(0, 0, 4, 4), {}}, RegionKind::kStairwell));
  g.regions[4].name = "Stair \"A\"";
  g.portals.push_back(MakePortal("s1", "r3", "r5", {1, 2}, {3, 2}, 2.0, "f0", PortalKind::kStair));
  g.portals.back().floors = {"f0", "f1"};
  g.regions[3].polygon.holes.push_back({{5.5, 1.5}, {5.5, 2.5}, {6.5, 2.5}, {6.5, 1.5}});
  g.regions[3].area_m2 = 15.0;
  return g;
}

TEST(GeoJsonTest, OneFeaturePerRegionAndPortal) {
  const std::string text = GraphToGeoJson(TwoFloors());
  const core::Result<core::Json> j = core::ParseJson(text, "geojson");
  ASSERT_TRUE(j.ok()) << j.status().ToString();
  EXPECT_EQ((*j)["type"], "FeatureCollection");
  const core::Json& features = (*j)["features"];
  ASSERT_EQ(features.size(), 5u + 5u);
  const core::Json& r1 = features[0];
  EXPECT_EQ(r1["geometry"]["type"], "Polygon");
  EXPECT_EQ(r1["properties"]["id"], "r1");
  EXPECT_EQ(r1["properties"]["kind"], "room");
  EXPECT_EQ(r1["properties"]["floor"], "f0");
  EXPECT_EQ(r1["properties"]["area_m2"], 16.0);
  const core::Json& ring = r1["geometry"]["coordinates"][0];
  ASSERT_EQ(ring.size(), 5u);  // closed
  EXPECT_EQ(ring.front(), ring.back());
  EXPECT_EQ(features[3]["geometry"]["coordinates"].size(), 2u);  // outer + hole
  EXPECT_EQ(features[4]["properties"]["name"], "Stair \"A\"");
  const core::Json& d3 = features[7];
  EXPECT_EQ(d3["geometry"]["type"], "LineString");
  EXPECT_EQ(d3["properties"]["id"], "d3");
  EXPECT_EQ(d3["properties"]["width_m"], 0.8);
  EXPECT_EQ(d3["properties"]["a"], "r2");
  EXPECT_EQ(d3["properties"]["b"], "r4");
  EXPECT_EQ(d3["geometry"]["coordinates"][1], core::Json::array({6.4, 4.0}));
}

TEST(GeoJsonTest, IsDeterministic) {
  EXPECT_EQ(GraphToGeoJson(TwoFloors()), GraphToGeoJson(TwoFloors()));
}

TEST(DotTest, ClustersNodesAndEdges) {
  const std::string dot = GraphToDot(TwoFloors());
  EXPECT_THAT(dot, HasSubstr("graph sketchnav {\n"));
  EXPECT_THAT(dot, HasSubstr("subgraph cluster_0 {\n    label=\"Floor f0 (f0)\";\n"));
  EXPECT_THAT(dot, HasSubstr("subgraph cluster_1 {\n    label=\"Floor f1 (f1)\";\n"
                             "    \"r5\" [label=\"r5\\nstairwell 16.0 m\xC2\xB2\"];\n  }\n"));
  EXPECT_THAT(dot, HasSubstr("\"r1\" [label=\"r1\\nroom 16.0 m\xC2\xB2\"];"));
  EXPECT_THAT(dot, HasSubstr("\"r4\" [label=\"r4\\nhall 15.0 m\xC2\xB2\"];"));
  EXPECT_THAT(dot, HasSubstr("  \"r1\" -- \"r2\" [label=\"d1\\n1.00 m\"];\n"));
  EXPECT_THAT(dot, HasSubstr("  \"r2\" -- \"r4\" [label=\"d3\\n0.80 m\"];\n"));
  EXPECT_THAT(dot, HasSubstr("  \"r3\" -- \"r5\" [label=\"s1\\n2.00 m\", style=dashed];\n"));
  EXPECT_THAT(dot, Not(HasSubstr("\"d1\\n1.00 m\", style=dashed")));
  EXPECT_EQ(dot.substr(dot.size() - 2), "}\n");
}

}  // namespace
}  // namespace sketchnav::graph
