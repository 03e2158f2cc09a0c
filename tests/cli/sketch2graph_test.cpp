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
