// End-to-end tests of `sketchnav align` and `sketchnav align locate`: a small asymmetric graph,
// a cloud sampled on its walls and moved by a known transform, the outputs checked against the
// truth and the schemas, the same bytes twice, and every bad input of issue 3.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "common/graph_items.hpp"
#include "cli/cli_util.hpp"
#include "sketchnav/align/alignment_io.hpp"
#include "sketchnav/core/file_io.hpp"
#include "sketchnav/core/json_util.hpp"
#include "sketchnav/graph/io.hpp"
#include "sketchnav/graph/walls.hpp"

namespace sketchnav::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;

// Truth: T_sketch_cloud = (0.7 m, -0.4 m, 0.15 rad).
constexpr double kX = 0.7;
constexpr double kY = -0.4;
constexpr double kYaw = 0.15;

core::Ring Rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

graph::Region Room(const std::string& id, core::Ring ring, core::Vec2 task) {
  graph::Region r;
  r.id = id;
  r.name = id;
  r.floor = "f0";
  r.polygon.outer = std::move(ring);
  r.area_m2 = core::Area(r.polygon);
  r.task_point = task;
  return r;
}

// r1 [0,6]x[0,4], r2 [6,10]x[0,4], r3 [0,3]x[4,7]; doors d1 (x = 6, y 1.5..2.5) and
// d2 (y = 4, x 1..2). No symmetry maps it onto itself.
graph::RegionGraph Building() {
  graph::RegionGraph g;
  graph::Floor f;
  f.id = "f0";
  f.name = "ground";
  g.floors.push_back(f);
  g.regions.push_back(Room("r1", Rect(0, 0, 6, 4), {3, 2}));
  g.regions.push_back(Room("r2", Rect(6, 0, 10, 4), {8, 2}));
  g.regions.push_back(Room("r3", Rect(0, 4, 3, 7), {1.5, 5.5}));
  g.portals.push_back(Door("d1", "r1", "r2", {6, 1.5}, {6, 2.5}));
  g.portals.push_back(Door("d2", "r1", "r3", {1, 4}, {2, 4}));
  return g;
}

// A sketch-frame point in the cloud frame: T^-1 * p, divided by `scale` (a sketch drawn
// `scale` times too large).
core::Vec2 ToCloud(const core::Vec2& p, double scale = 1.0) {
  const double c = std::cos(kYaw);
  const double s = std::sin(kYaw);
  const core::Vec2 d = p - core::Vec2(kX, kY);
  return core::Vec2(c * d.x() + s * d.y(), -s * d.x() + c * d.y()) / scale;
}

// xyz text: the walls every 2 cm at z = 1.5 (the flight height), a 0.3 m box of points at
// (3, 2.5) in r1 standing from z 0.5 to 1.0 (an unmodelled obstacle), all in the cloud frame.
std::string WallCloud(double scale = 1.0) {
  const graph::RegionGraph g = Building();
  const auto walls = graph::FloorWallSegments(g, "f0");
  EXPECT_TRUE(walls.ok());
  std::string text = "# x y z\n";
  char line[96];
  auto add = [&](const core::Vec2& p, double z) {
    const core::Vec2 q = ToCloud(p, scale);
    std::snprintf(line, sizeof(line), "%.5f %.5f %.4f\n", q.x(), q.y(), z);
    text += line;
  };
  for (const graph::WallSegment& w : walls.value()) {
    const int n = static_cast<int>(std::ceil((w.b - w.a).norm() / 0.02));
    for (int i = 0; i <= n; ++i) add(w.a + (w.b - w.a) * (static_cast<double>(i) / n), 1.5);
  }
  for (int i = -3; i <= 3; ++i) {
    for (int k = -3; k <= 3; ++k) {
      for (double z : {0.5, 0.6, 0.7, 0.8, 0.9, 1.0}) add(core::Vec2(3.0 + 0.05 * i, 2.5 + 0.05 * k), z);
    }
  }
  return text;
}

// Poses in the cloud frame walking from r1 (x = 4.05) through d1 into r2 (x = 8.05) along y = 2,
// 5 cm off every 0.1 m step so that no pose sits on a boundary or at exactly 0.3 m inside.
std::string PosesCsv() {
  std::string text = "t,x,y,z,yaw\n";
  char line[128];
  for (int i = 0; i <= 40; ++i) {
    const core::Vec2 q = ToCloud(core::Vec2(4.05 + 0.1 * i, 2.0));
    std::snprintf(line, sizeof(line), "%.2f,%.6f,%.6f,1.5,%.6f\n", 0.5 * i, q.x(), q.y(), -kYaw);
    text += line;
  }
  return text;
}

class AlignCliTest : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    Write("b.graph.json", graph::WriteGraphJson(Building()));
    Write("scan.xyz", WallCloud());
    Write("poses.csv", PosesCsv());
  }
  const std::vector<std::string> inputs_ = {"b.graph.json", "scan.xyz", "poses.csv"};

  // Runs `args`, expects `code` and exactly `message` on stderr, and no new file.
  void ExpectFailure(const std::vector<std::string>& args, int code, const std::string& message,
                     const std::vector<std::string>& extra_inputs = {}) {
    const RunResult r = Run(args);
    EXPECT_EQ(r.exit_code, code) << r.err;
    EXPECT_EQ(r.err, "sketchnav: error: " + message + "\n");
    std::vector<std::string> in = inputs_;
    in.insert(in.end(), extra_inputs.begin(), extra_inputs.end());
    EXPECT_THAT(NewFiles(in), ::testing::IsEmpty());
  }
};

TEST_F(AlignCliTest, HappyPathFindsTheTruthAndWritesValidFiles) {
  const RunResult r = Run({"align", "--graph", "b.graph.json", "--cloud", "scan.xyz", "-o",
                           "scan.align.json", "--overlay", "overlay.png", "--changes",
                           "changes.json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_THAT(r.out, HasSubstr("scan.xyz -> scan.align.json (floor f0, se2, global search"));
  // The obstacle's points are outliers that may pull the estimate by a millimetre.
  EXPECT_THAT(r.out, ::testing::ContainsRegex("T_sketch_cloud: x 0\\.(69[89]|70[01]) m, "
                                              "y -0\\.(39[89]|40[01]) m, yaw 8\\.(5[89]|60) deg\n"));
  EXPECT_THAT(r.out, HasSubstr("changes: 1 obstacles, 0 removed walls, 0 blocked portals\n"));
  EXPECT_THAT(r.out, HasSubstr("time: "));
  EXPECT_THAT(r.out, ::testing::Not(HasSubstr("AMBIGUOUS")));
  const core::Result<align::AlignmentRecord> rec = align::ReadAlignmentFile(Path("scan.align.json"));
  ASSERT_TRUE(rec.ok()) << rec.status().ToString();
  const align::AlignmentEstimate& best = rec->result.best;
  EXPECT_NEAR(best.x_m, kX, 0.01);
  EXPECT_NEAR(best.y_m, kY, 0.01);
  EXPECT_NEAR(best.yaw_rad, kYaw, 0.1 * M_PI / 180);
  EXPECT_GT(best.fitness, 0.9);
  EXPECT_EQ(rec->graph.file, "b.graph.json");
  EXPECT_EQ(rec->graph.sha256, core::Sha256Hex(Slurp(Path("b.graph.json"))));
  EXPECT_EQ(rec->cloud.sha256, core::Sha256Hex(Slurp(Path("scan.xyz"))));
  EXPECT_EQ(ValidateAgainstSchema("alignment.schema.json", {Path("scan.align.json")}), 0);
  EXPECT_EQ(ValidateAgainstSchema("changes.schema.json", {Path("changes.json")}), 0);
  const core::Result<core::Json> changes = core::ParseJson(Slurp(Path("changes.json")), "c");
  ASSERT_TRUE(changes.ok());
  const core::Json& o = changes.value()["obstacles"][0];
  EXPECT_EQ(o["region"], "r1");
  EXPECT_EQ(o["points"], 294);
  EXPECT_NEAR(o["centroid_m"][0].get<double>(), 3.0, 0.02);
  EXPECT_NEAR(o["box3_m"]["max"][2].get<double>(), 1.0, 1e-6);
  EXPECT_EQ(Slurp(Path("overlay.png")).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

TEST_F(AlignCliTest, SameInputSameBytes) {
  for (const char* run : {"1", "2"}) {
    const RunResult r =
        Run({"align", "--graph", "b.graph.json", "--cloud", "scan.xyz", "-o",
             std::string("a") + run + ".json", "--overlay", std::string("o") + run + ".png",
             "--changes", std::string("c") + run + ".json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  EXPECT_EQ(Slurp(Path("a1.json")), Slurp(Path("a2.json")));
  EXPECT_EQ(Slurp(Path("o1.png")), Slurp(Path("o2.png")));
  // The changes name their inputs only, so they match too.
  EXPECT_EQ(Slurp(Path("c1.json")), Slurp(Path("c2.json")));
}

TEST_F(AlignCliTest, LocateWritesTheTimeline) {
  ASSERT_EQ(Run({"align", "--graph", "b.graph.json", "--cloud", "scan.xyz", "-o", "a.json"})
                .exit_code,
            0);
  const RunResult r = Run({"align", "locate", "--graph", "b.graph.json", "--align", "a.json",
                           "--poses", "poses.csv", "-o", "timeline.json", "--csv",
                           "timeline.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("poses.csv -> timeline.json: 41 poses, t 0.000 .. 20.000 s, "
                               "3 events, 0 poses in no region\n"));
  EXPECT_EQ(ValidateAgainstSchema("timeline.schema.json", {Path("timeline.json")}), 0);
  const core::Result<core::Json> j = core::ParseJson(Slurp(Path("timeline.json")), "t");
  ASSERT_TRUE(j.ok());
  const core::Json& ev = j.value()["events"];
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_EQ(ev[0]["event"], "enter");
  EXPECT_EQ(ev[0]["region"], "r1");
  EXPECT_EQ(ev[1]["event"], "leave");
  // The door is at x = 6 (t = 9.75 s); r2 is entered >= 0.3 m inside, at x = 6.35 (t = 11.5 s).
  EXPECT_EQ(ev[1]["t_s"], 11.5);
  EXPECT_EQ(ev[2]["region"], "r2");
  EXPECT_NEAR(j.value()["entries"][0]["yaw_rad"].get<double>(), 0.0, 1e-3);
  const std::string csv = Slurp(Path("timeline.csv"));
  EXPECT_EQ(LineCount(csv), 42);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t_s,x_m,y_m,z_m,yaw_rad,floor,region,at");
  // Same bytes again.
  ASSERT_EQ(Run({"align", "locate", "--graph", "b.graph.json", "--align", "a.json", "--poses",
                 "poses.csv", "-o", "t2.json", "--csv", "t2.csv"})
                .exit_code,
            0);
  EXPECT_EQ(Slurp(Path("t2.json")), Slurp(Path("timeline.json")));
  EXPECT_EQ(Slurp(Path("t2.csv")), csv);
}

TEST_F(AlignCliTest, HelpNamesEveryFlagWithDefaultAndUnit) {
  const RunResult r = Run({"align", "--help"});
  ASSERT_EQ(r.exit_code, 0);
  for (const char* flag : {"--graph", "--cloud", "--floor", "--init", "--mode TEXT=se2", "--band",
                           "--voxel FLOAT=0.05", "--inlier-dist FLOAT=0.1", "--overlay",
                           "--changes", "--merged", "--min-scale FLOAT=0.5", "--max-scale FLOAT=2", "locate"}) {
    EXPECT_THAT(r.out, HasSubstr(flag));
  }
  const RunResult l = Run({"align", "locate", "--help"});
  ASSERT_EQ(l.exit_code, 0);
  EXPECT_THAT(l.out, HasSubstr("--hysteresis FLOAT=0.3"));
  EXPECT_THAT(l.out, HasSubstr("--csv"));
}

// --- Bad input (issue 3): message, exit code, nothing written. ---

TEST_F(AlignCliTest, MissingCloud) {
  ExpectFailure({"align", "--graph", "b.graph.json", "--cloud", "nope.pcd", "-o", "a.json"}, 3,
                "nope.pcd: cannot open: No such file or directory");
}

TEST_F(AlignCliTest, NotAPcdOrPly) {
  Write("scan.bin", std::string("\x01\x02garbage\xff", 11));
  ExpectFailure({"align", "--graph", "b.graph.json", "--cloud", "scan.bin", "-o", "a.json"}, 3,
                "scan.bin: not a PCD, PLY or xyz file (extension \"bin\"; xyz text needs .xyz, "
                ".txt or .csv)",
                {"scan.bin"});
}

TEST_F(AlignCliTest, EmptyCloud) {
  Write("empty.xyz", "");
  ExpectFailure({"align", "--graph", "b.graph.json", "--cloud", "empty.xyz", "-o", "a.json"}, 3,
                "empty.xyz: empty cloud", {"empty.xyz"});
}

TEST_F(AlignCliTest, AllNanCloud) {
  Write("nan.xyz", "nan nan nan\n1 nan 2\ninf 0 0\n");
  ExpectFailure({"align", "--graph", "b.graph.json", "--cloud", "nan.xyz", "-o", "a.json"}, 3,
                "nan.xyz: no finite points (3 points, all NaN or infinite)", {"nan.xyz"});
}

TEST_F(AlignCliTest, NoPointsInTheHeightBand) {
  Write("floor.xyz", "0 0 0.0\n1 0 0.1\n2 0 0.2\n");
  ExpectFailure({"align", "--graph", "b.graph.json", "--cloud", "floor.xyz", "--band", "0.2",
                 "-o", "a.json"},
                3,
                "floor.xyz: no cloud points in the height band z = [1.3, 1.7] m (the cloud spans "
                "z = [0, 0.2] m)",
                {"floor.xyz"});
}

TEST_F(AlignCliTest, TooFewPointsToFixAPose) {
  Write("few.xyz", "1 1 1.5\n2 1 1.5\n3 1 1.5\n");
  ExpectFailure({"align", "--graph", "b.graph.json", "--cloud", "few.xyz", "-o", "a.json"}, 3,
                "few.xyz: only 3 of the 3 cloud points remain after the height band and the 0.05 m "
                "voxel grid; aligning needs at least 10 (a smaller voxel_m keeps more)",
                {"few.xyz"});
}

TEST_F(AlignCliTest, GraphThatFailsValidation) {
  graph::RegionGraph g = Building();
  g.portals[0].b = "r9";
  Write("bad.graph.json", graph::WriteGraphJson(g));
  ExpectFailure({"align", "--graph", "bad.graph.json", "--cloud", "scan.xyz", "-o", "a.json"}, 3,
                "bad.graph.json: invalid region graph (1 error; first: portals[0] (d1): region "
                "b = \"r9\" does not exist; regions are r1..r3)",
                {"bad.graph.json"});
}

TEST_F(AlignCliTest, MalformedInit) {
  for (const char* init : {"1,2", "1,2,x", "1,,2", "1,2,3,4", "nan,0,0"}) {
    ExpectFailure({"align", "--graph", "b.graph.json", "--cloud", "scan.xyz", "--init", init,
                   "-o", "a.json"},
                  2,
                  std::string("--init ") + init +
                      ": expected x,y,yaw (three finite numbers: metres, metres, radians)");
  }
}

TEST_F(AlignCliTest, UnknownFloor) {
  ExpectFailure({"align", "--graph", "b.graph.json", "--cloud", "scan.xyz", "--floor", "f9", "-o",
                 "a.json"},
                3, "--floor f9: no such floor in b.graph.json; floors are f0");
}

TEST_F(AlignCliTest, BadFlagValuesAreUsageErrors) {
  ExpectFailure({"align", "--graph", "b.graph.json", "--cloud", "scan.xyz", "--mode", "se3", "-o",
                 "a.json"},
                2, "--mode se3: must be se2, sim2 or xyz-yaw");
  ExpectFailure({"align", "--graph", "b.graph.json", "--cloud", "scan.xyz", "--voxel", "0", "-o",
                 "a.json"},
                2, "--voxel: voxel_m = 0: must be >= 0.001 and finite");
  ExpectFailure({"align", "--graph", "b.graph.json", "--cloud", "scan.xyz", "--band", "-1", "-o",
                 "a.json"},
                2, "--band: band_half_m = -1: must be > 0 and finite when set");
  ExpectFailure({"align", "--graph", "b.graph.json", "--cloud", "scan.xyz"}, 2,
                "-o is required (the alignment file to write)");
  ExpectFailure({"align", "--graph", "b.graph.json", "--cloud", "scan.xyz", "-o", "a.json",
                 "--overlay", "o.jpg"},
                2, "--overlay o.jpg: the extension must be .png");
  ExpectFailure({"align", "--graph", "b.graph.json", "--cloud", "scan.xyz", "-o", "a.json",
                 "--merged"},
                2, "--merged describes the cloud for --changes: give --changes too");
}

TEST_F(AlignCliTest, Sim2ScaleThatDivergesIsReportedNotWritten) {
  // The sketch is drawn 5 % too large; only 2 % are allowed.
  Write("scaled.xyz", WallCloud(1.05));
  const RunResult r =
      Run({"align", "--graph", "b.graph.json", "--cloud", "scaled.xyz", "--mode", "sim2",
           "--init", "0.7,-0.4,0.15", "--max-scale", "1.02", "-o", "a.json"});
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_THAT(r.err, MatchesRegex("sketchnav: error: scaled.xyz: sim2 scale diverged to "
                                  "1\\.0[0-9]*, outside \\[min_scale, max_scale\\] = "
                                  "\\[0\\.5, 1\\.02\\]\n"));
  std::vector<std::string> in = inputs_;
  in.push_back("scaled.xyz");
  EXPECT_THAT(NewFiles(in), ::testing::IsEmpty());
}

TEST_F(AlignCliTest, LocateBadInputs) {
  ASSERT_EQ(Run({"align", "--graph", "b.graph.json", "--cloud", "scan.xyz", "-o", "a.json"})
                .exit_code,
            0);
  const std::vector<std::string> in = {"a.json"};
  Write("bad.csv", "t,x,y,z,yaw\n0,1,2,1.5,0\n1,1,2,1.5\n");
  ExpectFailure({"align", "locate", "--graph", "b.graph.json", "--align", "a.json", "--poses",
                 "bad.csv", "-o", "t.json"},
                3, "bad.csv:3: 4 fields; expected 5 (t, x, y, z, yaw)", {"a.json", "bad.csv"});
  Write("back.csv", "0,1,2,1.5,0\n2,1,2,1.5,0\n1,1,2,1.5,0\n");
  ExpectFailure({"align", "locate", "--graph", "b.graph.json", "--align", "a.json", "--poses",
                 "back.csv", "-o", "t.json"},
                3, "back.csv:3: t = 1 is before the previous t = 2 (line 2); t must not decrease",
                {"a.json", "bad.csv", "back.csv"});
  ExpectFailure({"align", "locate", "--graph", "b.graph.json", "--align", "a.json", "--poses",
                 "poses.csv", "--hysteresis", "-1", "-o", "t.json"},
                2, "--hysteresis: hysteresis_m = -1: must be in [0, 10]",
                {"a.json", "bad.csv", "back.csv"});
  // An alignment made against another graph.
  graph::RegionGraph other = Building();
  other.regions[0].name = "Lab";
  Write("other.graph.json", graph::WriteGraphJson(other));
  const RunResult r = Run({"align", "locate", "--graph", "other.graph.json", "--align", "a.json",
                           "--poses", "poses.csv", "-o", "t.json"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, MatchesRegex("sketchnav: error: a\\.json: graph\\.sha256 = [0-9a-f]{12}\\.\\.\\.: "
                                  "the alignment was made against another graph "
                                  "\\(other\\.graph\\.json is [0-9a-f]{12}\\.\\.\\.\\)\n"));
  EXPECT_FALSE(std::filesystem::exists(Path("t.json")));
  Write("broken.json", "{\"format\": \"sketchnav.alignment\", \"version\": 7}");
  ExpectFailure({"align", "locate", "--graph", "b.graph.json", "--align", "broken.json",
                 "--poses", "poses.csv", "-o", "t.json"},
                3, "broken.json: version: 7 is not supported (this build reads 1)",
                {"a.json", "bad.csv", "back.csv", "other.graph.json", "broken.json"});
}

}  // namespace
}  // namespace sketchnav::testing
