#include "sketchnav/graph/floors.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "sketchnav/core/file_io.hpp"
#include "sketchnav/graph/validate.hpp"
#include "common/temp_dir.hpp"
#include "test_graphs.hpp"

namespace sketchnav::graph {
namespace {

using ::testing::ElementsAre;
using testing::MakeFloor;
using testing::MakePortal;
using testing::MakeRegion;
using testing::Rect;
using sketchnav::testing::TempDir;

// One floor as sketch2graph produces it: floor "f0", room r1 [0,6]x[0,4], and r2 [6,9]x[0,4]
// (a stairwell unless `stair_kind` says otherwise), door d1 between them.
RegionGraph Plan(const std::string& file, RegionKind stair_kind = RegionKind::kStairwell) {
  RegionGraph g;
  g.floors.push_back(MakeFloor("f0"));
  g.floors[0].frame.file = "plans/" + file;
  g.regions.push_back(MakeRegion("r1", "f0", {Rect(0, 0, 6, 4), {}}));
  g.regions.push_back(MakeRegion("r2", "f0", {Rect(6, 0, 9, 4), {}}, stair_kind));
  g.portals.push_back(MakePortal("d1", "r1", "r2", {6, 1.5}, {6, 2.5}, 1.0));
  g.walls.push_back({"f0", {{0, 0}, {9, 0}}});
  return g;
}

class FloorsYamlTest : public ::testing::Test {
 protected:
  core::Result<FloorsConfig> Load(const std::string& text) {
    path_ = dir_.File("floors.yaml");
    SKETCHNAV_CHECK(core::WriteFileAtomic(path_, text).ok());
    return LoadFloorsYaml(path_);
  }
  // The message of a failed load, checking that it names the file.
  std::string Error(const std::string& text) {
    const core::Result<FloorsConfig> r = Load(text);
    if (r.ok()) return "ok";
    EXPECT_EQ(r.status().file(), path_);
    return r.status().message();
  }
  TempDir dir_;
  std::string path_;
};

constexpr const char* kTwoFloors = R"(
floors:
  - id: ground
    name: Ground floor
    plan: ground.png
    elevation: 0.0
    ceiling: 3.0
    flight_height: 1.5
    regions:
      - {at: [7.5, 2.0], kind: stairwell, name: Stair A}
  - id: first
    plan: first.dxf
    elevation: 3.2
    offset: [1.0, 0.0, 0.0]
connections:
  - {kind: elevator, from: {floor: ground, at: [3, 2]}, to: {floor: first, at: [4, 2]}, width: 1.2}
)";

TEST_F(FloorsYamlTest, LoadsTheDocumentedExample) {
  const core::Result<FloorsConfig> r = Load(kTwoFloors);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const FloorsConfig& c = r.value();
  ASSERT_EQ(c.floors.size(), 2u);
  EXPECT_EQ(c.floors[0].name, "Ground floor");
  EXPECT_EQ(c.floors[1].name, "first");
  EXPECT_EQ(c.floors[1].plan, "first.dxf");
  EXPECT_DOUBLE_EQ(c.floors[1].elevation_m, 3.2);
  EXPECT_DOUBLE_EQ(c.floors[1].ceiling_m, 3.0);
  EXPECT_DOUBLE_EQ(c.floors[1].offset.x_m, 1.0);
  ASSERT_EQ(c.floors[0].regions.size(), 1u);
  EXPECT_EQ(c.floors[0].regions[0].kind, RegionKind::kStairwell);
  EXPECT_EQ(c.floors[0].regions[0].name, "Stair A");
  ASSERT_EQ(c.connections.size(), 1u);
  EXPECT_EQ(c.connections[0].kind, PortalKind::kElevator);
  EXPECT_EQ(c.connections[0].to.floor, "first");
  EXPECT_DOUBLE_EQ(c.connections[0].width_m, 1.2);
  EXPECT_EQ(c.source, path_);
}

// The example of formats/floors.md must stay loadable.
TEST_F(FloorsYamlTest, FormatsDocExampleLoads) {
  const std::string doc =
      core::ReadFile(std::string(SKETCHNAV_SOURCE_DIR) + "/formats/floors.md").value();
  const size_t start = doc.find("```yaml\n");
  ASSERT_NE(start, std::string::npos);
  const size_t end = doc.find("```", start + 8);
  const core::Result<FloorsConfig> r = Load(doc.substr(start + 8, end - start - 8));
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->floors.size(), 2u);
  EXPECT_DOUBLE_EQ(r->floors[1].offset.yaw_rad, M_PI / 2);
  EXPECT_EQ(r->connections.size(), 1u);
}

TEST_F(FloorsYamlTest, StrictErrorsNameTheKey) {
  EXPECT_EQ(Error("floors:\n  - {id: a, elevation: 0, colour: red}\n"),
            "floors[0].colour: unknown key");
  EXPECT_EQ(Error("floors:\n  - {elevation: 0}\n"), "floors[0].id: missing");
  EXPECT_EQ(Error("floors:\n  - {id: a}\n"), "floors[0].elevation: missing");
  EXPECT_EQ(Error("floors:\n  - {id: a, elevation: 0}\n  - {id: a, elevation: 3}\n"),
            "floors[1].id: \"a\" is used twice (also floors[0].id)");
  EXPECT_EQ(Error("floors:\n  - {id: a, elevation: 0, ceiling: -3}\n"),
            "floors[0].ceiling: -3 must be > 0");
  EXPECT_EQ(Error("floors:\n  - {id: a, elevation: 0, flight_height: 4}\n"),
            "floors[0].flight_height: 4 must be > 0 and < ceiling (3)");
  EXPECT_EQ(Error("floors:\n  - {id: a, elevation: 0, offset: [1, 2]}\n"),
            "floors[0].offset: expected [x_m, y_m, yaw_deg] (3 numbers), got 2");
  EXPECT_EQ(Error("floors:\n  - {id: a, elevation: high}\n"),
            "floors[0].elevation: expected a number, got \"high\"");
  EXPECT_EQ(Error("floors:\n  - {id: a, elevation: 0, regions: [{at: [1, 1], kind: kitchen}]}\n"),
            "floors[0].regions[0].kind: \"kitchen\" is not one of room, corridor, hall, stairwell, "
            "elevator, outdoor, other");
  EXPECT_EQ(Error("floors:\n  - {id: a, elevation: 0, regions: [{at: [1, 1]}]}\n"),
            "floors[0].regions[0]: gives neither kind nor name");
  EXPECT_EQ(Error("floors: []\n"), "floors: must list at least one floor");
  EXPECT_EQ(Error("levels: []\n"), "floors: missing");
  EXPECT_EQ(Error("- a\n- b\n"), "document: expected a map of keys");
}

TEST_F(FloorsYamlTest, ConnectionErrors) {
  const std::string floors = "floors:\n  - {id: ground, elevation: 0}\n  - {id: first, elevation: 3}\n";
  EXPECT_EQ(Error(floors + "connections:\n  - {kind: stair, from: {floor: ground, at: [0, 0]}, "
                           "to: {floor: attic, at: [0, 0]}}\n"),
            "connections[0].to.floor: \"attic\" is not a floor id of floors (first, ground)");
  EXPECT_EQ(Error(floors + "connections:\n  - {kind: stair, from: {floor: ground, at: [0, 0]}, "
                           "to: {floor: ground, at: [1, 1]}}\n"),
            "connections[0]: from.floor and to.floor are both \"ground\"; a vertical connection "
            "joins two floors");
  EXPECT_EQ(Error(floors + "connections:\n  - {kind: door, from: {floor: ground, at: [0, 0]}, "
                           "to: {floor: first, at: [0, 0]}}\n"),
            "connections[0].kind: \"door\" is not one of stair, elevator, shaft");
  EXPECT_EQ(Error(floors + "connections:\n  - {kind: stair, from: {floor: ground, at: [0, 0]}, "
                           "to: {floor: first, at: [0, 0]}, width: 0}\n"),
            "connections[0].width: 0 must be > 0");
  EXPECT_EQ(Error(floors + "connections:\n  - {kind: stair, from: {floor: ground, at: [0]}, "
                           "to: {floor: first, at: [0, 0]}}\n"),
            "connections[0].from.at: expected [x, y] (2 numbers), got 1");
}

TEST_F(FloorsYamlTest, MergeWithOffsetOverrideAutomaticStairAndConnection) {
  const FloorsConfig cfg = Load(kTwoFloors).value();
  // Ground's r2 is a "room" in the plan; floors.yaml makes it a stairwell named "Stair A".
  std::vector<RegionGraph> plans = {Plan("ground.png", RegionKind::kRoom), Plan("first.dxf")};
  const core::Result<RegionGraph> merged = MergeFloors(plans, cfg);
  ASSERT_TRUE(merged.ok()) << merged.status().ToString();
  const RegionGraph& g = merged.value();

  ASSERT_EQ(g.floors.size(), 2u);
  EXPECT_EQ(g.floors[0].id, "ground");
  EXPECT_EQ(g.floors[0].name, "Ground floor");
  EXPECT_EQ(g.floors[1].id, "first");
  EXPECT_DOUBLE_EQ(g.floors[1].elevation_m, 3.2);
  EXPECT_DOUBLE_EQ(g.floors[1].frame.origin.x_m, 1.0);

  ASSERT_EQ(g.regions.size(), 4u);
  std::vector<std::string> summary;
  for (const Region& r : g.regions) {
    summary.push_back(r.id + " " + r.name + " " + ToString(r.kind) + " " + r.floor);
  }
  EXPECT_THAT(summary, ElementsAre("r1 r1 room ground", "r2 Stair A stairwell ground",
                                   "r3 r3 room first", "r4 r4 stairwell first"));
  EXPECT_EQ(g.regions[2].polygon.outer[0], Vec2(1, 0));  // offset applied
  EXPECT_EQ(g.regions[3].task_point, Vec2(8.5, 2));
  EXPECT_EQ(g.walls[1].floor, "first");
  EXPECT_EQ(g.walls[1].points[1], Vec2(10, 0));

  std::vector<std::string> portals;
  for (const Portal& p : g.portals) {
    portals.push_back(p.id + " " + ToString(p.kind) + " " + p.a + "-" + p.b);
  }
  EXPECT_THAT(portals, ElementsAre("d1 door r1-r2", "d2 door r3-r4", "s1 elevator r1-r3",
                                   "s2 stair r2-r4"));
  const Portal& d2 = g.portals[1];
  EXPECT_EQ(d2.p0, Vec2(7, 1.5));
  EXPECT_EQ(d2.floors, std::vector<std::string>{"first"});
  // The explicit elevator: 1.2 m across the midpoint of (3, 2) and (4, 2).
  const Portal& s1 = g.portals[2];
  EXPECT_EQ(s1.p0, Vec2(2.9, 2));
  EXPECT_EQ(s1.p1, Vec2(4.1, 2));
  EXPECT_DOUBLE_EQ(s1.width_m, 1.2);
  EXPECT_THAT(s1.floors, ElementsAre("ground", "first"));
  // Stairwells [6,9]x[0,4] and [7,10]x[0,4] overlap in [7,9]x[0,4]: 4 m long, 2 m wide.
  const Portal& s2 = g.portals[3];
  EXPECT_EQ(s2.p0, Vec2(8, 0));
  EXPECT_EQ(s2.p1, Vec2(8, 4));
  EXPECT_DOUBLE_EQ(s2.width_m, 2.0);
  EXPECT_THAT(s2.floors, ElementsAre("ground", "first"));

  const ValidationReport report = ValidateGraph(g);
  EXPECT_TRUE(report.ok()) << report.errors.front();
  EXPECT_TRUE(report.warnings.empty());
}

TEST(MergeFloorsTest, RotatedOffsetMovesEverything) {
  FloorsConfig cfg;
  FloorSpec f;
  f.id = "only";
  f.name = "Only";
  f.offset = {10.0, 0.0, M_PI / 2};
  cfg.floors.push_back(f);
  const RegionGraph g = MergeFloors({Plan("a.png")}, cfg).value();
  // (x, y) -> (10 - y, x). The stairwell is now above the room, so it reads first: r1.
  ASSERT_EQ(g.regions.size(), 2u);
  const Region& room = g.regions[1];
  EXPECT_EQ(room.kind, RegionKind::kRoom);
  EXPECT_TRUE(room.polygon.outer[1].isApprox(Vec2(10, 6), 1e-12));
  EXPECT_TRUE(room.task_point.isApprox(Vec2(8, 3), 1e-12));
  EXPECT_TRUE(g.portals[0].p1.isApprox(Vec2(7.5, 6), 1e-12));
  EXPECT_DOUBLE_EQ(g.floors[0].frame.origin.x_m, 10.0);
  EXPECT_DOUBLE_EQ(g.floors[0].frame.origin.yaw_rad, M_PI / 2);
  EXPECT_TRUE(ValidateGraph(g).ok());
}

TEST(MergeFloorsTest, SliversAndDifferentKindsGetNoPortal) {
  FloorsConfig cfg;
  cfg.floors.resize(3);
  cfg.floors[0].id = "a";
  cfg.floors[1].id = "b";
  cfg.floors[1].elevation_m = 3.0;
  cfg.floors[1].offset = {2.8, 0.0, 0.0};  // stairwells overlap by 0.2 m only
  cfg.floors[2].id = "c";
  cfg.floors[2].elevation_m = 6.0;
  const RegionGraph g =
      MergeFloors({Plan("a.png"), Plan("b.png"), Plan("c.png", RegionKind::kElevator)}, cfg)
          .value();
  for (const Portal& p : g.portals) EXPECT_FALSE(IsVertical(p.kind)) << p.id;
}

TEST(MergeFloorsTest, ConsecutiveFloorsAreByElevation) {
  // Inputs listed top floor first: the stair still joins neighbours in elevation only.
  FloorsConfig cfg;
  cfg.floors.resize(3);
  cfg.floors[0].id = "top";
  cfg.floors[0].elevation_m = 6.0;
  cfg.floors[1].id = "ground";
  cfg.floors[2].id = "mid";
  cfg.floors[2].elevation_m = 3.0;
  const RegionGraph g = MergeFloors({Plan("t.png"), Plan("g.png"), Plan("m.png")}, cfg).value();
  std::vector<std::string> stairs;
  for (const Portal& p : g.portals) {
    if (IsVertical(p.kind)) stairs.push_back(p.id + " " + p.floors[0] + "-" + p.floors[1]);
  }
  // Regions: top r1 r2, ground r3 r4, mid r5 r6. Pairs (r2, r6) and (r4, r6).
  EXPECT_THAT(stairs, ElementsAre("s1 top-mid", "s2 ground-mid"));
}

TEST(MergeFloorsTest, Errors) {
  FloorsConfig cfg;
  cfg.source = "floors.yaml";
  cfg.floors.resize(2);
  cfg.floors[0].id = "a";
  cfg.floors[1].id = "b";
  EXPECT_EQ(MergeFloors({Plan("a.png")}, cfg).status().message(),
            "floors.yaml lists 2 floor(s) but 1 plan(s) were given; give one floors entry per "
            "plan, in the same order");

  RegionGraph two = Plan("x.png");
  two.floors.push_back(MakeFloor("f1"));
  EXPECT_EQ(MergeFloors({Plan("a.png"), two}, cfg).status().message(),
            "plan 2 (plans/x.png): has 2 floors; each plan must have exactly 1");

  FloorsConfig named = cfg;
  named.floors[1].plan = "b.png";
  EXPECT_EQ(MergeFloors({Plan("a.png"), Plan("c.png")}, named).status().message(),
            "floors.yaml: floors[1].plan = \"b.png\" but plan 2 is \"c.png\"");

  FloorsConfig over = cfg;
  over.floors[1].regions.push_back({Vec2(20, 20), RegionKind::kHall, std::nullopt});
  EXPECT_EQ(MergeFloors({Plan("a.png"), Plan("b.png")}, over).status().message(),
            "floors.yaml: floors[1].regions[0].at = (20, 20): no region of floor b contains this "
            "point");

  FloorsConfig conn = cfg;
  conn.connections.push_back({PortalKind::kStair, {"a", Vec2(1, 1)}, {"b", Vec2(-1, 1)}, 1.0});
  EXPECT_EQ(MergeFloors({Plan("a.png"), Plan("b.png")}, conn).status().message(),
            "floors.yaml: connections[0].to.at = (-1, 1): no region of floor b contains this point");
}

}  // namespace
}  // namespace sketchnav::graph
