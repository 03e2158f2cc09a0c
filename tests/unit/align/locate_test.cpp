#include "sketchnav/align/locate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "common/schema_check.hpp"
#include "common/temp_dir.hpp"
#include "sketchnav/align/alignment_io.hpp"
#include "sketchnav/core/file_io.hpp"
#include "unit/graph/test_graphs.hpp"

namespace sketchnav::align {
namespace {

using sketchnav::testing::ValidateAgainstSchema;
using graph::testing::MakeFloor;
using graph::testing::MakeRegion;
using graph::testing::Rect;

std::string ErrorOf(const std::string& text) {
  const core::Result<std::vector<PoseSample>> r = ParsePosesCsv(text, "poses.csv");
  return r.ok() ? std::string("ok") : r.status().ToString();
}

TEST(PosesCsvTest, HeaderCommentsAndSpaces) {
  const core::Result<std::vector<PoseSample>> r =
      ParsePosesCsv("t,x,y,z,yaw\n# a comment\n\n0, 1, 2, 3, 0.5\r\n0.5,1e-1,-2,3,0\n", "p.csv");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->size(), 2u);
  EXPECT_DOUBLE_EQ((*r)[0].position_m.y(), 2.0);
  EXPECT_DOUBLE_EQ((*r)[0].yaw_rad, 0.5);
  EXPECT_EQ((*r)[0].line, 4);
  EXPECT_DOUBLE_EQ((*r)[1].position_m.x(), 0.1);
  EXPECT_EQ((*r)[1].line, 5);
  // Without a header, the first line is a pose.
  EXPECT_EQ(ParsePosesCsv("1,0,0,0,0\n", "p.csv")->size(), 1u);
}

TEST(PosesCsvTest, BadLinesNameTheLine) {
  EXPECT_EQ(ErrorOf("t,x,y,z,yaw\n0,1,2,3\n"),
            "poses.csv:2: 4 fields; expected 5 (t, x, y, z, yaw)");
  EXPECT_EQ(ErrorOf("0,1,2,3,0\n1,1,abc,3,0\n"), "poses.csv:2: y = \"abc\": not a finite number");
  EXPECT_EQ(ErrorOf("0,1,2,3,0\n1,1,2,nan,0\n"), "poses.csv:2: z = \"nan\": not a finite number");
  EXPECT_EQ(ErrorOf("0,1,2,3,0\n1,1,2,3,\n"), "poses.csv:2: yaw = \"\": not a finite number");
  EXPECT_EQ(ErrorOf("t\n2,0,0,0,0\n# c\n1.5,0,0,0,0\n"),
            "poses.csv:4: t = 1.5 is before the previous t = 2 (line 2); t must not decrease");
  EXPECT_EQ(ErrorOf("t,x,y,z,yaw\n"), "poses.csv: no poses (expected lines of t, x, y, z, yaw)");
  EXPECT_EQ(ErrorOf(""), "poses.csv: no poses (expected lines of t, x, y, z, yaw)");
  // A second non-numeric line is not a header.
  EXPECT_EQ(ErrorOf("t,x,y,z,yaw\nt,x,y,z,yaw\n"), "poses.csv:2: t = \"t\": not a finite number");
}

TEST(LocateOptionsTest, DefaultOptionsAreValid) { EXPECT_TRUE(LocateOptions().Validate().ok()); }

TEST(LocateOptionsTest, BadOptionsAreNamed) {
  LocateOptions o;
  o.hysteresis_m = -0.1;
  EXPECT_EQ(o.Validate().message(), "hysteresis_m = -0.1: must be in [0, 10]");
  o = LocateOptions();
  o.floor_margin_m = std::nan("");
  EXPECT_EQ(o.Validate().message(), "floor_margin_m = nan: must be in [0, 100]");
}

std::vector<PoseSample> WalkAlongX(const std::vector<double>& xs, double y, double z) {
  std::vector<PoseSample> poses;
  for (size_t i = 0; i < xs.size(); ++i) {
    PoseSample p;
    p.t_s = static_cast<double>(i);
    p.position_m = Eigen::Vector3d(xs[i], y, z);
    poses.push_back(p);
  }
  return poses;
}

// r3 [0,4]x[0,4] -> door d4 at x = 4 -> r4 [4,8]x[0,4]; the cloud frame is the sketch shifted by
// -1 m in x (T_sketch_cloud translates by +1).
TEST(LocateTest, HysteresisAtADoorway) {
  const graph::RegionGraph g = graph::testing::TwoByTwo();
  const Eigen::Matrix4d T = PoseMatrix(1.0, 0.0, 0.0, 0.0, 1.0);
  // Sketch x: 2, 3.9, 4.1, 4.2, 4.35, 5, 4.1 (back near the door: stays in r4), 3.8 (0.2 inside
  // r3: stays), 3.6 (0.4 inside r3: switches).
  const std::vector<PoseSample> poses =
      WalkAlongX({1.0, 2.9, 3.1, 3.2, 3.35, 4.0, 3.1, 2.8, 2.6}, 2.0, 1.5);
  const Timeline tl = Locate(g, T, poses, LocateOptions());
  ASSERT_EQ(tl.entries.size(), 9u);
  const char* expect_region[] = {"r3", "r3", "r3", "r3", "r4", "r4", "r4", "r4", "r3"};
  const char* expect_at[] = {"r3", "r3", "r4", "r4", "r4", "r4", "r4", "r3", "r3"};
  for (size_t i = 0; i < 9; ++i) {
    EXPECT_EQ(tl.entries[i].region, expect_region[i]) << i;
    EXPECT_EQ(tl.entries[i].at, expect_at[i]) << i;
    EXPECT_EQ(tl.entries[i].floor, "f0");
  }
  EXPECT_DOUBLE_EQ(tl.entries[4].xy_m.x(), 4.35);
  ASSERT_EQ(tl.events.size(), 5u);
  EXPECT_TRUE(tl.events[0].enter);
  EXPECT_EQ(tl.events[0].region, "r3");
  EXPECT_DOUBLE_EQ(tl.events[0].t_s, 0.0);
  EXPECT_FALSE(tl.events[1].enter);
  EXPECT_EQ(tl.events[1].region, "r3");
  EXPECT_DOUBLE_EQ(tl.events[1].t_s, 4.0);
  EXPECT_TRUE(tl.events[2].enter);
  EXPECT_EQ(tl.events[2].region, "r4");
  EXPECT_DOUBLE_EQ(tl.events[4].t_s, 8.0);
  ASSERT_EQ(tl.dwell.size(), 2u);
  EXPECT_EQ(tl.dwell[0].region, "r3");
  EXPECT_DOUBLE_EQ(tl.dwell[0].duration_s, 4.0);  // t 0..4, the last pose adds nothing
  EXPECT_EQ(tl.dwell[0].visits, 2);
  EXPECT_DOUBLE_EQ(tl.dwell[1].duration_s, 4.0);
  EXPECT_EQ(tl.dwell[1].visits, 1);

  // Zero hysteresis switches at the boundary.
  LocateOptions zero;
  zero.hysteresis_m = 0.0;
  const Timeline tz = Locate(g, T, poses, zero);
  EXPECT_EQ(tz.entries[2].region, "r4");
  EXPECT_EQ(tz.entries[7].region, "r3");
}

TEST(LocateTest, LeavingIntoNothingNeedsTheHysteresisToo) {
  const graph::RegionGraph g = graph::testing::TwoByTwo();
  // r3's left wall is x = 0: -0.2 outside keeps r3, -0.5 leaves.
  const Timeline tl = Locate(g, Eigen::Matrix4d::Identity(), WalkAlongX({1.0, -0.2, -0.5, 1.0}, 2.0, 0.0),
                             LocateOptions());
  EXPECT_EQ(tl.entries[1].region, "r3");
  EXPECT_EQ(tl.entries[1].at, "");
  EXPECT_EQ(tl.entries[2].region, "");
  EXPECT_EQ(tl.entries[3].region, "r3");  // 1.0 m inside
  ASSERT_EQ(tl.events.size(), 3u);
  EXPECT_FALSE(tl.events[1].enter);
  EXPECT_DOUBLE_EQ(tl.events[1].t_s, 2.0);
}

TEST(LocateTest, FloorByHeightAndYawThroughTheTransform) {
  graph::RegionGraph g;
  g.floors.push_back(MakeFloor("ground", 0.0));
  g.floors.push_back(MakeFloor("first", 3.0));
  g.regions.push_back(MakeRegion("r1", "ground", {Rect(0, 0, 4, 4), {}}));
  g.regions.push_back(MakeRegion("r2", "first", {Rect(0, 0, 4, 4), {}}));
  // Yaw 90 deg: cloud (1, -2) -> sketch (2, 1).
  const Eigen::Matrix4d T = PoseMatrix(0.0, 0.0, 0.0, M_PI / 2, 1.0);
  std::vector<PoseSample> poses = WalkAlongX({1.0, 1.0, 1.0, 1.0}, -2.0, 0.0);
  poses[0].position_m.z() = 1.5;    // ground
  poses[1].position_m.z() = 3.2;    // both floors qualify: the higher one
  poses[2].position_m.z() = -1.0;   // below every floor (margin 0.5)
  poses[3].position_m.z() = 50.0;   // above every ceiling
  poses[0].yaw_rad = 3.0;
  const Timeline tl = Locate(g, T, poses, LocateOptions());
  EXPECT_EQ(tl.entries[0].floor, "ground");
  EXPECT_EQ(tl.entries[0].region, "r1");
  EXPECT_NEAR(tl.entries[0].xy_m.x(), 2.0, 1e-12);
  EXPECT_NEAR(tl.entries[0].xy_m.y(), 1.0, 1e-12);
  EXPECT_NEAR(tl.entries[0].yaw_rad, 3.0 + M_PI / 2 - 2 * M_PI, 1e-12);
  EXPECT_EQ(tl.entries[1].floor, "first");
  EXPECT_EQ(tl.entries[1].region, "r2");  // another floor: switched at once (1 m inside)
  EXPECT_EQ(tl.entries[2].floor, "");
  EXPECT_EQ(tl.entries[2].region, "");  // no floor: left at once
  EXPECT_EQ(tl.entries[3].floor, "");
}

TEST(LocateTest, CsvAndJsonKnownAnswer) {
  const graph::RegionGraph g = graph::testing::TwoByTwo();
  const Timeline tl =
      Locate(g, Eigen::Matrix4d::Identity(), WalkAlongX({2.0, -3.0}, 2.0, 1.5), LocateOptions());
  EXPECT_EQ(TimelineCsv(tl),
            "t_s,x_m,y_m,z_m,yaw_rad,floor,region,at\n"
            "0.000000,2.000000,2.000000,1.500000,0.000000000,f0,r3,r3\n"
            "1.000000,-3.000000,2.000000,1.500000,0.000000000,f0,,\n");
  const core::Json j = TimelineToJson(tl, {"g.json", std::string(64, 'a')},
                                      {"a.json", std::string(64, 'b')},
                                      {"p.csv", std::string(64, 'c')}, LocateOptions());
  EXPECT_EQ(j["format"], "sketchnav.timeline");
  EXPECT_TRUE(j["entries"][1]["region"].is_null());
  EXPECT_EQ(j["events"][1]["event"], "leave");
  EXPECT_EQ(j["dwell"][0]["duration_s"], 1.0);
  sketchnav::testing::TempDir dir;
  const std::string path = dir.File("t.json");
  ASSERT_TRUE(core::WriteFileAtomic(path, core::DumpJson(j)).ok());
  EXPECT_EQ(ValidateAgainstSchema("timeline.schema.json", {path}), 0);
  core::Json bad = j;
  bad["events"][0]["event"] = "stay";
  ASSERT_TRUE(core::WriteFileAtomic(path, core::DumpJson(bad)).ok());
  EXPECT_EQ(ValidateAgainstSchema("timeline.schema.json", {path}), 1);
}

}  // namespace
}  // namespace sketchnav::align
