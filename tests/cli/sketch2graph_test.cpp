// End-to-end runs of `sketchnav sketch2graph` and `sketchnav graph` on small plans: outputs,
// summary, determinism, schema conformance.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cli_util.hpp"
#include "sketchnav/graph/io.hpp"

namespace sketchnav::testing {
namespace {

using ::testing::HasSubstr;

class Sketch2GraphRun : public CliTest {};

TEST_F(Sketch2GraphRun, TwoRoomsAllOutputs) {
  Write("plan.pgm", TwoRoomPgm());
  const RunResult r = Run({"sketch2graph", "plan.pgm", "--resolution", "0.05", "-o", "g.graph.json",
                           "--labels", "l.png", "--preview", "p.png", "--geojson", "g.geojson",
                           "--dot", "g.dot"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_THAT(r.out, HasSubstr("floor f0: 2 regions (2 room)"));
  EXPECT_THAT(r.out, HasSubstr("portals: 1 (1 door)"));
  EXPECT_THAT(r.out, HasSubstr("narrowest door: d1 (r1-r2) 1.00 m"));
  EXPECT_THAT(r.out, HasSubstr("wrote g.graph.json"));
  EXPECT_THAT(NewFiles({"plan.pgm"}),
              ::testing::ElementsAre("g.dot", "g.geojson", "g.graph.json", "l.png", "p.png"));

  const core::Result<graph::RegionGraph> g = graph::ReadGraphFile(Path("g.graph.json"));
  ASSERT_TRUE(g.ok()) << g.status().ToString();
  ASSERT_EQ(g->regions.size(), 2u);
  ASSERT_EQ(g->portals.size(), 1u);
  // The door spans rows 60..80 of a 140-row image: y = (140 - 80) * 0.05 .. (140 - 60) * 0.05.
  const graph::Portal& d = g->portals[0];
  EXPECT_NEAR(d.width_m, 1.0, 0.05 + 1e-9);
  EXPECT_NEAR(d.Midpoint().x(), 5.5, 0.15);
  EXPECT_NEAR(d.Midpoint().y(), 3.5, 0.05 + 1e-9);
  // r1 is the left room (reading order), about 4.7 m x 5.6 m of free space.
  EXPECT_LT(g->regions[0].task_point.x(), g->regions[1].task_point.x());
  EXPECT_NEAR(g->regions[0].area_m2, 4.7 * 5.8, 2.0);

  const RunResult v = Run({"graph", "validate", "g.graph.json"});
  EXPECT_EQ(v.exit_code, 0) << v.out << v.err;

  EXPECT_EQ(ValidateAgainstSchema("region_graph.schema.json", {Path("g.graph.json")}), 0);
}

// Every sample converts, validates (sketchnav graph validate) and conforms to the JSON Schema
// (checked by an independent validator, python3-jsonschema).
TEST_F(Sketch2GraphRun, EverySampleGivesAValidGraphThatMatchesTheSchema) {
  const std::string samples = std::string(SKETCHNAV_SOURCE_DIR) + "/samples/";
  const std::vector<std::vector<std::string>> runs = {
      {"six-rooms/six-rooms.yaml"},
      {"six-rooms/six-rooms.dxf"},
      {"narrow-room/narrow-room.yaml"},
      {"narrow-room/narrow-room.dxf"},
      {"slam-office/slam-office.yaml"},
      {"two-floors/ground.yaml", "two-floors/first.yaml", "--floors", "two-floors/floors.yaml"},
      {"two-floors/ground.yaml", "two-floors/first.dxf", "--floors", "two-floors/floors.yaml"},
  };
  std::vector<std::string> graphs;
  for (size_t i = 0; i < runs.size(); ++i) {
    std::vector<std::string> args = {"sketch2graph"};
    for (const std::string& a : runs[i]) args.push_back(a.rfind("--", 0) == 0 ? a : samples + a);
    const std::string out = "sample" + std::to_string(i) + ".graph.json";
    args.insert(args.end(), {"-o", out});
    const RunResult r = Run(args);
    ASSERT_EQ(r.exit_code, 0) << runs[i][0] << ": " << r.err;
    const RunResult v = Run({"graph", "validate", out});
    EXPECT_EQ(v.exit_code, 0) << runs[i][0] << ": " << v.out << v.err;
    graphs.push_back(Path(out));
  }
  EXPECT_EQ(ValidateAgainstSchema("region_graph.schema.json", graphs), 0);

  // The six-rooms plan names its regions r1..r6 as the mission expects, from PNG and from DXF.
  for (const char* out : {"sample0.graph.json", "sample1.graph.json"}) {
    const core::Result<graph::RegionGraph> g = graph::ReadGraphFile(Path(out));
    ASSERT_TRUE(g.ok()) << g.status().ToString();
    ASSERT_EQ(g->regions.size(), 6u) << out;
    // Two rows of three: r1..r3 above r4..r6, left to right.
    for (int k = 0; k < 3; ++k) {
      EXPECT_GT(g->regions[k].task_point.y(), g->regions[k + 3].task_point.y()) << out;
      if (k > 0) {
        EXPECT_GT(g->regions[k].task_point.x(), g->regions[k - 1].task_point.x()) << out;
      }
    }
  }
}

TEST_F(Sketch2GraphRun, SameInputSameBytes) {
  Write("plan.pgm", TwoRoomPgm());
  for (const char* n : {"1", "2"}) {
    const RunResult r = Run({"sketch2graph", "plan.pgm", "--resolution", "0.05", "-o",
                             std::string("g") + n + ".json", "--labels", std::string("l") + n + ".png",
                             "--geojson", std::string("g") + n + ".geojson"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(Slurp(Path("g1.json")), Slurp(Path("g2.json")));
  EXPECT_EQ(Slurp(Path("l1.png")), Slurp(Path("l2.png")));
  EXPECT_EQ(Slurp(Path("g1.geojson")), Slurp(Path("g2.geojson")));
}

// --min-door, --max-door and --min-region-area hold for DXF plans as for raster ones (they were
// ignored for DXF).
TEST_F(Sketch2GraphRun, DoorAndAreaFlagsApplyToDxfPlans) {
  const std::string dxf = std::string(SKETCHNAV_SOURCE_DIR) + "/samples/six-rooms/six-rooms.dxf";
  const RunResult base = Run({"sketch2graph", dxf, "-o", "base.json"});
  ASSERT_EQ(base.exit_code, 0) << base.err;
  EXPECT_THAT(base.out, HasSubstr("floor f0: 6 regions (6 room)\nportals: 6 (4 door, 2 opening)"));
  // The two 0.9 m doors are narrower than --min-door: closed, and r6 (behind one) is cut off.
  const RunResult narrow = Run({"sketch2graph", dxf, "-o", "narrow.json", "--min-door", "0.95"});
  ASSERT_EQ(narrow.exit_code, 0) << narrow.err;
  EXPECT_THAT(narrow.out, HasSubstr("portals: 4 (2 door, 2 opening)"));
  EXPECT_EQ(narrow.err,
            "sketchnav: warning: 1 of 6 regions is not reachable from the largest "
            "connected component (5 regions): r6\n");
  // Doors up to 0.95 m only: the 1 m doors become openings.
  const RunResult max = Run({"sketch2graph", dxf, "-o", "max.json", "--max-door", "0.95"});
  ASSERT_EQ(max.exit_code, 0) << max.err;
  EXPECT_THAT(max.out, HasSubstr("portals: 6 (2 door, 4 opening)"));
  // Rooms of 28 m^2 are below 30 m^2: only the two 33 m^2 rooms are regions.
  const RunResult area = Run({"sketch2graph", dxf, "-o", "area.json", "--min-region-area", "30"});
  ASSERT_EQ(area.exit_code, 0) << area.err;
  EXPECT_THAT(area.out, HasSubstr("floor f0: 2 regions"));
  const RunResult none =
      Run({"sketch2graph", dxf, "-o", "none.json", "--min-region-area", "1e300"});
  EXPECT_EQ(none.exit_code, 3);
  EXPECT_EQ(none.err, "sketchnav: error: " + dxf +
                          ": no enclosed region: the largest enclosed face has 33 m^2, less than "
                          "min_region_area_m2 = 1e+300 m^2\n");
  // A door narrower than the DXF reader's wall-gap tolerance is a bad flag for a DXF only.
  const RunResult tiny = Run({"sketch2graph", dxf, "-o", "tiny.json", "--min-door", "0.01"});
  EXPECT_EQ(tiny.exit_code, 2);
  EXPECT_EQ(tiny.err,
            "sketchnav: error: --min-door 0.01: too narrow for a DXF plan (max_wall_gap_m = 0.05: "
            "must be < min_door_width_m)\n");
  Write("plan.pgm", TwoRoomPgm());
  const RunResult raster = Run(
      {"sketch2graph", "plan.pgm", "--resolution", "0.05", "-o", "r.json", "--min-door", "0.01"});
  EXPECT_EQ(raster.exit_code, 0) << raster.err;
}

// A DXF drawn in centimetres with $INSUNITS 0: the unit check reads centimetres and says so in
// one warning line; --units cm says it and silences the check; a unit that is no unit is a usage
// error naming the flag.
TEST_F(Sketch2GraphRun, DxfUnitsCheckedAndOverridden) {
  const std::string dxf =
      std::string(SKETCHNAV_SOURCE_DIR) + "/tests/data/dxf/real/school_cm_units0.dxf";
  const RunResult checked = Run({"sketch2graph", dxf, "-o", "checked.json"});
  ASSERT_EQ(checked.exit_code, 0) << checked.err;
  EXPECT_EQ(checked.err,
            "sketchnav: warning: units: $INSUNITS = 0 (unitless): read as cm (walls "
            "span 48.3 x 18.3 m, door swings 1.00 m (median of 11), room outlines "
            "64.4 m^2 (median of 12)); --units overrides\n");
  EXPECT_THAT(checked.out, HasSubstr("floor f0: 12 regions"));
  const RunResult given = Run({"sketch2graph", dxf, "-o", "given.json", "--units", "cm"});
  ASSERT_EQ(given.exit_code, 0) << given.err;
  EXPECT_EQ(given.err, "");
  EXPECT_EQ(Slurp(Path("checked.json")), Slurp(Path("given.json")));
  const RunResult bad = Run({"sketch2graph", dxf, "-o", "bad.json", "--units", "furlong"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err,
            "sketchnav: error: --units furlong: expected m, cm, mm, dm, in, ft or metres "
            "per unit (> 0)\n");
  EXPECT_FALSE(std::filesystem::exists(Path("bad.json")));
}

TEST_F(Sketch2GraphRun, HelpExplainsEveryFlagWithDefaults) {
  const RunResult r = Run({"sketch2graph", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* flag : {"--resolution", "--max-pixels", "--labels", "--preview", "--geojson",
                           "--dot", "--floors", "--units", "--layers", "--min-door", "--max-door"}) {
    EXPECT_THAT(r.out, HasSubstr(flag));
  }
  EXPECT_THAT(r.out, HasSubstr("50000000"));  // --max-pixels default
  const RunResult v = Run({"--version"});
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_THAT(v.out, HasSubstr("sketchnav 0.1.0"));
}

}  // namespace
}  // namespace sketchnav::testing
