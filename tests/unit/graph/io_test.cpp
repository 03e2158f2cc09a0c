#include "sketchnav/graph/io.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "sketchnav/core/file_io.hpp"
#include "sketchnav/graph/validate.hpp"
#include "common/schema_check.hpp"
#include "common/temp_dir.hpp"
#include "test_graphs.hpp"

namespace sketchnav::graph {
namespace {

using core::Result;
using testing::Rect;
using sketchnav::testing::TempDir;
using sketchnav::testing::ValidateAgainstSchema;

RegionGraph RichGraph() {
  RegionGraph g = testing::TwoByTwo();
  Floor& f = g.floors[0];
  f.name = "Ground \"floor\"";
  f.frame.file = "plans/ground.png";
  f.frame.sha256 = std::string(64, 'a');
  f.frame.resolution_m = 0.05;
  f.frame.width_px = 160;
  f.frame.height_px = 160;
  f.frame.origin = {-1.0 / 3.0, 2.5, 0.1234567891234};
  // A pillar in r4, a name, and a value that needs rounding.
  g.regions[3].polygon.holes.push_back({{5.5, 1.5}, {5.5, 2.5}, {6.5, 2.5}, {6.5, 1.5}});
  g.regions[3].area_m2 = core::Area(g.regions[3].polygon);
  g.regions[3].task_point = {7.0, 3.0};
  g.regions[0].name = "Lab 2.14";
  g.regions[0].task_point = {2.0 / 3.0, 6.0};
  g.walls.push_back({"f0", {{0, 0}, {8, 0}, {8, 8}}});
  return g;
}

TEST(GraphIoTest, RoundTripIsByteStable) {
  const std::string first = WriteGraphJson(RichGraph());
  const core::Json j = core::ParseJson(first, "mem").value();
  const Result<RegionGraph> back = GraphFromJson(j, "mem");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  const std::string second = WriteGraphJson(back.value());
  EXPECT_EQ(first, second);
  EXPECT_EQ(WriteGraphJson(GraphFromJson(core::ParseJson(second, "m").value(), "m").value()),
            second);
}

TEST(GraphIoTest, EverythingRoundTrips) {
  const RegionGraph in = RichGraph();
  const RegionGraph g =
      GraphFromJson(core::ParseJson(WriteGraphJson(in), "m").value(), "m").value();
  ASSERT_EQ(g.floors.size(), 1u);
  EXPECT_EQ(g.floors[0].name, "Ground \"floor\"");
  EXPECT_EQ(g.floors[0].frame.file, "plans/ground.png");
  EXPECT_EQ(g.floors[0].frame.width_px, 160);
  EXPECT_DOUBLE_EQ(g.floors[0].frame.resolution_m, 0.05);
  EXPECT_DOUBLE_EQ(g.floors[0].frame.origin.x_m, -0.333333);
  EXPECT_DOUBLE_EQ(g.floors[0].frame.origin.yaw_rad, 0.123456789);
  ASSERT_EQ(g.regions.size(), 4u);
  EXPECT_EQ(g.regions[0].name, "Lab 2.14");
  EXPECT_DOUBLE_EQ(g.regions[0].task_point.x(), 0.666667);
  EXPECT_EQ(g.regions[1].kind, RegionKind::kCorridor);
  EXPECT_EQ(g.regions[3].kind, RegionKind::kHall);
  ASSERT_EQ(g.regions[3].polygon.holes.size(), 1u);
  EXPECT_EQ(g.regions[3].polygon.holes[0][2], Vec2(6.5, 2.5));
  EXPECT_DOUBLE_EQ(g.regions[3].area_m2, 15.0);
  ASSERT_EQ(g.portals.size(), 4u);
  EXPECT_EQ(g.portals[2].id, "d3");
  EXPECT_EQ(g.portals[2].a, "r2");
  EXPECT_DOUBLE_EQ(g.portals[2].width_m, 0.8);
  EXPECT_EQ(g.portals[2].p1, Vec2(6.4, 4));
  EXPECT_EQ(g.portals[2].floors, std::vector<std::string>{"f0"});
  ASSERT_EQ(g.walls.size(), 1u);
  EXPECT_EQ(g.walls[0].points.size(), 3u);
}

TEST(GraphIoTest, RoundingKeepsMicrometres) {
  EXPECT_DOUBLE_EQ(RoundMetres(1.23456789), 1.234568);
  EXPECT_EQ(RoundMetres(-1e-9), 0.0);
  EXPECT_FALSE(std::signbit(RoundMetres(-1e-9)));
  EXPECT_DOUBLE_EQ(RoundRadians(0.1234567891234), 0.123456789);
}

core::Json Doc() { return GraphToJson(testing::TwoByTwo()); }

std::string ReadError(const core::Json& j) {
  const Result<RegionGraph> g = GraphFromJson(j, "g.json");
  return g.ok() ? "ok" : g.status().ToString();
}

TEST(GraphIoTest, UnknownKeyIsNamedWithItsPath) {
  core::Json j = Doc();
  j["regions"][1]["colour"] = "red";
  EXPECT_EQ(ReadError(j), "g.json: regions[1].colour: unknown key");
  j = Doc();
  j["regions"][0]["polygon"]["outr"] = core::Json::array();
  EXPECT_EQ(ReadError(j), "g.json: regions[0].polygon.outr: unknown key");
  j = Doc();
  j["floors"][0]["frame"]["origin"]["z_m"] = 1.0;
  EXPECT_EQ(ReadError(j), "g.json: floors[0].frame.origin.z_m: unknown key");
  j = Doc();
  j["extra"] = 1;
  EXPECT_EQ(ReadError(j), "g.json: extra: unknown key");
}

TEST(GraphIoTest, WrongFormatOrVersionIsRejected) {
  core::Json j = Doc();
  j["format"] = "sketchnav.mission";
  EXPECT_EQ(ReadError(j), "g.json: format: \"sketchnav.mission\" is not \"sketchnav.region_graph\"");
  j = Doc();
  j["version"] = 2;
  EXPECT_EQ(ReadError(j), "g.json: version: 2 is not supported (this build reads 1)");
  j = Doc();
  j["version"] = "1";
  EXPECT_EQ(ReadError(j), "g.json: version: \"1\" is not supported (this build reads 1)");
  j = Doc();
  j.erase("format");
  EXPECT_EQ(ReadError(j), "g.json: format: missing");
}

TEST(GraphIoTest, BadValuesAreNamed) {
  core::Json j = Doc();
  j["regions"][2]["kind"] = "kitchen";
  EXPECT_EQ(ReadError(j),
            "g.json: regions[2].kind: \"kitchen\" is not one of room, corridor, hall, stairwell, "
            "elevator, outdoor, other");
  j = Doc();
  j["portals"][0]["kind"] = "window";
  EXPECT_EQ(ReadError(j),
            "g.json: portals[0].kind: \"window\" is not one of door, opening, stair, elevator, shaft");
  j = Doc();
  j["portals"][3]["p0"] = core::Json::array({1.0});
  EXPECT_EQ(ReadError(j), "g.json: portals[3].p0: expected [x, y]");
  j = Doc();
  j["regions"][1]["polygon"]["outer"][2] = core::Json::array({"a", 1});
  EXPECT_EQ(ReadError(j), "g.json: regions[1].polygon.outer[2]: expected [x, y]");
  j = Doc();
  j["floors"][0]["frame"]["width_px"] = -5;
  EXPECT_EQ(ReadError(j), "g.json: floors[0].frame.width_px: -5 is out of range [0, 2147483647]");
  j = Doc();
  j["regions"] = core::Json::object();
  EXPECT_EQ(ReadError(j), "g.json: regions: expected an array");
  EXPECT_EQ(ReadError(core::Json::array()), "g.json: document: expected an object");
}

TEST(GraphIoTest, OptionalFieldsGetDefaults) {
  const char* text = R"({
    "format": "sketchnav.region_graph", "version": 1,
    "floors": [{"id": "f0", "elevation_m": 0, "ceiling_m": 3, "flight_height_m": 1.5}],
    "regions": [
      {"id": "a", "kind": "room", "floor": "f0", "polygon": {"outer": [[0,0],[2,0],[2,2],[0,2]]},
       "task_point": [1, 1]},
      {"id": "b", "kind": "room", "floor": "f0", "polygon": {"outer": [[2,0],[4,0],[4,2],[2,2]]},
       "task_point": [3, 1]}],
    "portals": [{"id": "d1", "kind": "door", "a": "a", "b": "b", "p0": [2, 0.5], "p1": [2, 1.5],
                 "width_m": 1}]
  })";
  const Result<RegionGraph> g = GraphFromJson(core::ParseJson(text, "t").value(), "t");
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  EXPECT_EQ(g->floors[0].name, "f0");
  EXPECT_EQ(g->regions[0].name, "a");
  EXPECT_DOUBLE_EQ(g->regions[1].area_m2, 4.0);
  EXPECT_TRUE(g->regions[0].polygon.holes.empty());
  EXPECT_EQ(g->portals[0].floors, std::vector<std::string>{"f0"});
  EXPECT_TRUE(g->walls.empty());
}

TEST(GraphIoTest, ReadGraphFileNamesTheFile) {
  TempDir dir;
  const std::string path = dir.File("g.graph.json");
  ASSERT_TRUE(core::WriteFileAtomic(path, WriteGraphJson(testing::TwoByTwo())).ok());
  const Result<RegionGraph> g = ReadGraphFile(path);
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  EXPECT_EQ(g->regions.size(), 4u);

  ASSERT_TRUE(core::WriteFileAtomic(path, "{\"format\": ").ok());
  const Result<RegionGraph> bad = ReadGraphFile(path);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().file(), path);
  EXPECT_EQ(bad.status().code(), core::ErrorCode::kBadInput);

  const Result<RegionGraph> missing = ReadGraphFile(dir.File("nope.json"));
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().ToString().find("nope.json"), std::string::npos);
}

// The example of formats/region_graph.md must stay readable and valid.
TEST(GraphIoTest, FormatsDocExampleReads) {
  const std::string doc =
      core::ReadFile(std::string(SKETCHNAV_SOURCE_DIR) + "/formats/region_graph.md").value();
  const size_t start = doc.find("```json\n");
  ASSERT_NE(start, std::string::npos);
  const size_t end = doc.find("```", start + 8);
  const core::Result<core::Json> j = core::ParseJson(doc.substr(start + 8, end - start - 8), "md");
  ASSERT_TRUE(j.ok()) << j.status().ToString();
  const Result<RegionGraph> g = GraphFromJson(j.value(), "md");
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  EXPECT_TRUE(ValidateGraph(g.value()).ok());
  EXPECT_EQ(g->regions[1].polygon.holes.size(), 1u);
}

TEST(GraphSchemaTest, WrittenGraphsValidate) {
  TempDir dir;
  const std::string rich = dir.File("rich.graph.json");
  ASSERT_TRUE(core::WriteFileAtomic(rich, WriteGraphJson(RichGraph())).ok());
  EXPECT_EQ(ValidateAgainstSchema("region_graph.schema.json", {rich}), 0);
  RegionGraph two_floors = testing::TwoByTwo();
  two_floors.floors.push_back(testing::MakeFloor("f1", 3.0));
  two_floors.regions.push_back(
      testing::MakeRegion("r5", "f1", {Rect(0, 0, 4, 4), {}}, RegionKind::kStairwell));
  two_floors.portals.push_back(testing::MakePortal("s1", "r3", "r5", {1, 2}, {3, 2}, 2.0, "f0",
                                                   PortalKind::kStair));
  two_floors.portals.back().floors = {"f0", "f1"};
  const std::string two = dir.File("two.graph.json");
  ASSERT_TRUE(core::WriteFileAtomic(two, WriteGraphJson(two_floors)).ok());
  EXPECT_EQ(ValidateAgainstSchema("region_graph.schema.json", {two}), 0);
}

TEST(GraphSchemaTest, SchemaRejectsWhatTheReaderRejects) {
  TempDir dir;
  core::Json j = GraphToJson(testing::TwoByTwo());
  j["regions"][0]["colour"] = "red";
  const std::string path = dir.File("bad.json");
  ASSERT_TRUE(core::WriteFileAtomic(path, core::DumpJson(j)).ok());
  EXPECT_EQ(ValidateAgainstSchema("region_graph.schema.json", {path}), 1);
  j = GraphToJson(testing::TwoByTwo());
  j["version"] = 2;
  ASSERT_TRUE(core::WriteFileAtomic(path, core::DumpJson(j)).ok());
  EXPECT_EQ(ValidateAgainstSchema("region_graph.schema.json", {path}), 1);
}

}  // namespace
}  // namespace sketchnav::graph
