#include "sketchnav/align/changes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "common/schema_check.hpp"
#include "common/temp_dir.hpp"
#include "sketchnav/core/file_io.hpp"
#include "sketchnav/graph/walls.hpp"
#include "unit/graph/test_graphs.hpp"

namespace sketchnav::align {
namespace {

using sketchnav::testing::ValidateAgainstSchema;
using graph::testing::MakeFloor;
using graph::testing::MakePortal;
using graph::testing::MakeRegion;
using graph::testing::Rect;

// Points every `step` m along a -> b (both ends included) at height z.
void AddLine(Cloud& c, core::Vec2 a, core::Vec2 b, double z, double step = 0.05) {
  const int n = static_cast<int>(std::lround((b - a).norm() / step));
  for (int i = 0; i <= n; ++i) {
    const core::Vec2 p = a + (b - a) * (static_cast<double>(i) / n);
    c.points.emplace_back(p.x(), p.y(), z);
  }
}

// A 7 x 7 grid of points, 5 cm apart, centred on (x, y) at height z.
void AddBlob(Cloud& c, double x, double y, double z) {
  for (int i = -3; i <= 3; ++i) {
    for (int k = -3; k <= 3; ++k) c.points.emplace_back(x + 0.05 * i, y + 0.05 * k, z);
  }
}

// Two 4 m x 4 m rooms side by side, r1 [0,4]x[0,4] and r2 [4,8]x[0,4], optionally with a door
// on the shared wall x = 4 (y 1.5..2.5).
graph::RegionGraph TwoRooms(bool door) {
  graph::RegionGraph g;
  g.floors.push_back(MakeFloor("f0"));
  g.regions.push_back(MakeRegion("r1", "f0", {Rect(0, 0, 4, 4), {}}));
  g.regions.push_back(MakeRegion("r2", "f0", {Rect(4, 0, 8, 4), {}}));
  if (door) g.portals.push_back(MakePortal("d1", "r1", "r2", {4, 1.5}, {4, 2.5}, 1.0));
  return g;
}

std::vector<graph::WallSegment> Walls(const graph::RegionGraph& g) {
  const core::Result<std::vector<graph::WallSegment>> w = graph::FloorWallSegments(g, "f0");
  EXPECT_TRUE(w.ok()) << w.status().ToString();
  return w.ok() ? w.value() : std::vector<graph::WallSegment>{};
}

// The outer walls of TwoRooms.
Cloud OuterWalls() {
  Cloud c;
  AddLine(c, {0, 0}, {8, 0}, 1.5);
  AddLine(c, {8, 0}, {8, 4}, 1.5);
  AddLine(c, {8, 4}, {0, 4}, 1.5);
  AddLine(c, {0, 4}, {0, 0}, 1.5);
  return c;
}

TEST(ChangeOptionsTest, DefaultOptionsAreValid) { EXPECT_TRUE(ChangeOptions().Validate().ok()); }

TEST(ChangeOptionsTest, BadOptionsAreNamed) {
  ChangeOptions o;
  o.cluster_tolerance_m = 0.0;
  EXPECT_EQ(o.Validate().message(), "cluster_tolerance_m = 0: must be > 0 and finite");
  o = ChangeOptions();
  o.portal_blocked_fraction = 1.5;
  EXPECT_EQ(o.Validate().message(), "portal_blocked_fraction = 1.5: must be in (0, 1]");
  o = ChangeOptions();
  o.min_cluster_points = 0;
  EXPECT_EQ(o.Validate().message(), "min_cluster_points = 0: must be >= 1");
  o = ChangeOptions();
  o.max_see_through = 0.0;
  EXPECT_EQ(o.Validate().message(), "max_see_through = 0: must be in (0, 1]");
  // The steps of the analysis have a floor: its cost grows as their inverse.
  o = ChangeOptions();
  o.wall_piece_m = 0.009;
  EXPECT_EQ(o.Validate().message(), "wall_piece_m = 0.009: must be >= 0.01 and finite");
  o = ChangeOptions();
  o.wall_support_m = 1e-9;
  EXPECT_EQ(o.Validate().message(), "wall_support_m = 1e-09: must be >= 0.01 and finite");
  o = ChangeOptions();
  o.portal_bin_m = 0.0005;
  EXPECT_EQ(o.Validate().message(), "portal_bin_m = 0.0005: must be >= 0.001 and finite");
  o.portal_bin_m = 0.001;
  o.wall_piece_m = 0.01;
  o.wall_support_m = 0.01;
  EXPECT_TRUE(o.Validate().ok());
}

TEST(ChangesTest, ObstaclesAreClusteredInFirstIndexOrder) {
  const graph::RegionGraph g = TwoRooms(false);
  Cloud c;
  AddBlob(c, 6.0, 2.0, 1.0);  // first in the cloud, in r2
  Cloud walls = OuterWalls();
  c.points.insert(c.points.end(), walls.points.begin(), walls.points.end());
  AddLine(c, {4, 0}, {4, 4}, 1.5);  // the shared wall is there
  AddBlob(c, 2.0, 1.0, 0.5);        // in r1
  c.points.emplace_back(1.0, 3.0, 1.0);  // isolated: noise
  c.points.emplace_back(2.0, 10.0, 1.0);  // outside every region
  const core::Result<ChangeReport> r =
      DetectChanges(g, "f0", Walls(g), c, {2.0, 2.0}, ChangeOptions());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->obstacles.size(), 2u);
  const Obstacle& a = r->obstacles[0];
  EXPECT_EQ(a.region, "r2");
  EXPECT_EQ(a.points, 49u);
  EXPECT_EQ(a.first_index, 0u);
  EXPECT_NEAR(a.min_m.x(), 5.85, 1e-9);
  EXPECT_NEAR(a.max_m.y(), 2.15, 1e-9);
  EXPECT_NEAR(a.centroid_m.x(), 6.0, 1e-9);
  EXPECT_EQ(r->obstacles[1].region, "r1");
  EXPECT_NEAR(r->obstacles[1].min_m.z(), 0.5, 1e-9);
  EXPECT_EQ(r->points_free, 99u);  // two blobs and the noise point
  EXPECT_TRUE(r->removed_walls.empty());
  EXPECT_TRUE(r->blocked_portals.empty());
}

// A library caller may pass points the readers would have dropped: they are not analysed, and
// the indices reported are still those of the cloud given. Points so far away that the geometry
// overflows (1e300 m) are analysed without harm.
TEST(ChangesTest, NonFinitePointsAreSkippedAndIndicesKept) {
  const graph::RegionGraph g = TwoRooms(true);
  Cloud c;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  c.points.emplace_back(kNaN, 1.0, 1.0);
  c.points.emplace_back(1.0, kInf, 1.0);
  AddBlob(c, 6.0, 2.0, 1.0);  // indices 2 .. 50
  Cloud walls = OuterWalls();
  c.points.insert(c.points.end(), walls.points.begin(), walls.points.end());
  AddLine(c, {4, 0}, {4, 1.5}, 1.5);
  AddLine(c, {4, 2.5}, {4, 4}, 1.5);
  c.points.emplace_back(1e300, -1e300, 1.0);
  c.points.emplace_back(4.0, 2.0, kNaN);  // in the doorway
  const core::Result<ChangeReport> r =
      DetectChanges(g, "f0", Walls(g), c, {2.0, 2.0}, ChangeOptions());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->points_analysed, c.points.size() - 3);
  ASSERT_EQ(r->obstacles.size(), 1u);
  EXPECT_EQ(r->obstacles[0].first_index, 2u);
  EXPECT_EQ(r->obstacles[0].points, 49u);
  EXPECT_TRUE(r->blocked_portals.empty());
  EXPECT_TRUE(r->removed_walls.empty());
}

// A wall or an opening of kilometres at the finest steps allowed is cut into at most 65536
// pieces or bins (the work stays bounded) and analysed as usual.
TEST(ChangesTest, HugeWallsAndOpeningsHaveBoundedPiecesAndBins) {
  graph::RegionGraph g;
  g.floors.push_back(MakeFloor("f0"));
  g.regions.push_back(MakeRegion("r1", "f0", {Rect(0, 0, 5000, 4), {}}));
  g.regions.push_back(MakeRegion("r2", "f0", {Rect(0, 4, 5000, 8), {}}));
  g.portals.push_back(MakePortal("d1", "r1", "r2", {1, 4}, {4999, 4}, 4998.0));
  ChangeOptions o;
  o.wall_piece_m = 0.01;
  o.portal_bin_m = 0.001;
  Cloud c;
  AddLine(c, {2, 0}, {12, 0}, 1.5);
  AddBlob(c, 6.0, 2.0, 1.0);
  const core::Result<ChangeReport> r = DetectChanges(g, "f0", Walls(g), c, {6.0, 1.0}, o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->obstacles.size(), 1u);
  EXPECT_EQ(r->obstacles[0].region, "r1");
  EXPECT_TRUE(r->blocked_portals.empty());
}

TEST(ChangesTest, AWallTheScanSawThroughIsRemoved) {
  const graph::RegionGraph g = TwoRooms(false);
  // Scan from (2, 2): the outer walls of both rooms are seen, the shared wall x = 4 is not there.
  const core::Result<ChangeReport> r =
      DetectChanges(g, "f0", Walls(g), OuterWalls(), {2.0, 2.0}, ChangeOptions());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->removed_walls.size(), 1u);
  const RemovedWall& w = r->removed_walls[0];
  // All of it: the outer walls' points near its ends are theirs (nearer to them), not support
  // for the shared wall's end pieces.
  EXPECT_NEAR(w.a.x(), 4.0, 1e-9);
  EXPECT_NEAR(w.b.x(), 4.0, 1e-9);
  EXPECT_NEAR(std::min(w.a.y(), w.b.y()), 0.0, 1e-9);
  EXPECT_NEAR(std::max(w.a.y(), w.b.y()), 4.0, 1e-9);
  EXPECT_NEAR(w.length_m, 4.0, 1e-9);
  EXPECT_GT(w.rays_through, 100u);

  // Seen from inside r2 with nothing of r1 visible, no ray crosses x = 4: nothing is removed.
  Cloud only_r2;
  AddLine(only_r2, {4.2, 0}, {8, 0}, 1.5);
  AddLine(only_r2, {8, 0}, {8, 4}, 1.5);
  AddLine(only_r2, {8, 4}, {4.2, 4}, 1.5);
  const core::Result<ChangeReport> unseen =
      DetectChanges(g, "f0", Walls(g), only_r2, {6.0, 2.0}, ChangeOptions());
  ASSERT_TRUE(unseen.ok());
  EXPECT_TRUE(unseen->removed_walls.empty());
}

// A 1.2 m partition between two 4 m x 1.2 m rooms, gone, met at both ends by the standing outer
// walls: both of its 0.6 m pieces are seen through, and the outer walls' points next to its
// ends (within wall_support_m of it) are theirs, so all 1.2 m are reported.
TEST(ChangesTest, AShortWallBetweenStandingWallsIsRemovedWhole) {
  graph::RegionGraph g;
  g.floors.push_back(MakeFloor("f0"));
  g.regions.push_back(MakeRegion("r1", "f0", {Rect(0, 0, 4, 1.2), {}}));
  g.regions.push_back(MakeRegion("r2", "f0", {Rect(4, 0, 8, 1.2), {}}));
  Cloud c;
  AddLine(c, {0, 0}, {8, 0}, 1.5);
  AddLine(c, {8, 0}, {8, 1.2}, 1.5);
  AddLine(c, {8, 1.2}, {0, 1.2}, 1.5);
  AddLine(c, {0, 1.2}, {0, 0}, 1.5);
  const core::Result<ChangeReport> r =
      DetectChanges(g, "f0", Walls(g), c, {2.0, 0.6}, ChangeOptions());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->removed_walls.size(), 1u);
  EXPECT_NEAR(r->removed_walls[0].a.x(), 4.0, 1e-9);
  EXPECT_NEAR(r->removed_walls[0].length_m, 1.2, 1e-9);
}

// One scan from (2, 2) in r1 of TwoRooms(false): the walls of r1 (the shared wall x = 4 with
// points every 2 cm) and, when `box`, the face x = 2.85, y 1.85..2.15 of a box in front of it
// and not what the box hides of x = 4.
Cloud ScanOfRoomOne(bool box) {
  Cloud c;
  AddLine(c, {0, 0}, {4, 0}, 1.5);
  AddLine(c, {4, 4}, {0, 4}, 1.5);
  AddLine(c, {0, 4}, {0, 0}, 1.5);
  Cloud shared;
  AddLine(shared, {4, 0}, {4, 4}, 1.5, 0.02);
  for (const Eigen::Vector3d& p : shared.points) {
    // The face spans bearings atan(0.15 / 0.85) each side of +x: it hides y in 2 -+ 0.353.
    if (!box || std::abs(p.y() - 2.0) > 0.36) c.points.push_back(p);
  }
  if (box) AddLine(c, {2.85, 1.85}, {2.85, 2.15}, 1.5, 0.02);
  return c;
}

TEST(ChangesTest, AnObjectHidesWhatIsBehindItASprayOfReturnsDoesNot) {
  const graph::RegionGraph g = TwoRooms(false);
  const core::Result<ChangeReport> box =
      DetectChanges(g, "f0", Walls(g), ScanOfRoomOne(true), {2.0, 2.0}, ChangeOptions());
  ASSERT_TRUE(box.ok()) << box.status().ToString();
  ASSERT_EQ(box->obstacles.size(), 1u);
  EXPECT_NEAR(box->obstacles[0].centroid_m.x(), 2.85, 1e-9);
  // Only the points within 5 cm of the face's ends see past it, on one side of their rays
  // (the silhouette): ~0.5 there, 0 elsewhere.
  EXPECT_LT(box->obstacles[0].see_through, 0.25);

  // 16 spurious returns 0.4-0.8 m in front of the sensor, a 0.12 m grid (one cluster), and the
  // wall behind them fully seen: beside each one's ray lie ~10-17 wall points 2 cm apart.
  Cloud spray = ScanOfRoomOne(false);
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 4; ++k) spray.points.emplace_back(2.4 + 0.12 * i, 1.82 + 0.12 * k, 1.5);
  }
  const core::Result<ChangeReport> r =
      DetectChanges(g, "f0", Walls(g), spray, {2.0, 2.0}, ChangeOptions());
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->obstacles.empty());
  EXPECT_EQ(r->points_free, 16u);

  // A merged map has no single origin: the spray is an obstacle and see_through is not tested.
  ChangeOptions merged;
  merged.single_scan = false;
  const core::Result<ChangeReport> m = DetectChanges(g, "f0", Walls(g), spray, {2.0, 2.0}, merged);
  ASSERT_TRUE(m.ok());
  ASSERT_EQ(m->obstacles.size(), 1u);
  EXPECT_EQ(m->obstacles[0].points, 16u);
  EXPECT_EQ(m->obstacles[0].see_through, 0.0);

  // The threshold: at 1 nothing is rejected.
  ChangeOptions lenient;
  lenient.max_see_through = 1.0;
  const core::Result<ChangeReport> l = DetectChanges(g, "f0", Walls(g), spray, {2.0, 2.0}, lenient);
  ASSERT_TRUE(l.ok());
  ASSERT_EQ(l->obstacles.size(), 1u);
  EXPECT_GT(l->obstacles[0].see_through, 0.7);
}

TEST(ChangesTest, MergedCloudsReportNoRemovedWalls) {
  const graph::RegionGraph g = TwoRooms(false);
  ChangeOptions merged;
  merged.single_scan = false;
  const core::Result<ChangeReport> r =
      DetectChanges(g, "f0", Walls(g), OuterWalls(), {2.0, 2.0}, merged);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->removed_walls.empty());  // single_scan would find the missing x = 4 (above)
}

// What a scan from (2, 2) in r1 of TwoRooms(true) sees with door d1 (x = 4, y 1.5..2.5) shut:
// `open_scan` less the points behind the door, plus the door leaf.
Cloud ShutDoorScan(const Cloud& open_scan) {
  Cloud c;
  for (const Eigen::Vector3d& p : open_scan.points) {
    if (!core::SegmentsIntersect({2.0, 2.0}, p.head<2>(), {4, 1.5}, {4, 2.5})) c.points.push_back(p);
  }
  AddLine(c, {4, 1.55}, {4, 2.45}, 1.5);
  return c;
}

TEST(ChangesTest, ABlockedDoorIsReportedAndNotAnObstacle) {
  const graph::RegionGraph g = TwoRooms(true);
  Cloud c = OuterWalls();
  AddLine(c, {4, 0}, {4, 1.5}, 1.5);
  AddLine(c, {4, 2.5}, {4, 4}, 1.5);
  const core::Result<ChangeReport> open =
      DetectChanges(g, "f0", Walls(g), c, {2.0, 2.0}, ChangeOptions());
  ASSERT_TRUE(open.ok());
  EXPECT_TRUE(open->blocked_portals.empty());
  // Spurious returns in mid-air across the open door, one in each of 12 of its 20 bins: the
  // rays through it to r2's walls outnumber them, so the door stays open.
  Cloud noisy = c;
  for (int k = 0; k < 12; ++k) noisy.points.emplace_back(4.03, 1.52 + 0.05 * k, 1.5);
  const core::Result<ChangeReport> dusty =
      DetectChanges(g, "f0", Walls(g), noisy, {2.0, 2.0}, ChangeOptions());
  ASSERT_TRUE(dusty.ok());
  EXPECT_TRUE(dusty->blocked_portals.empty());
  const core::Result<ChangeReport> shut =
      DetectChanges(g, "f0", Walls(g), ShutDoorScan(c), {2.0, 2.0}, ChangeOptions());
  ASSERT_TRUE(shut.ok());
  ASSERT_EQ(shut->blocked_portals.size(), 1u);
  EXPECT_EQ(shut->blocked_portals[0].portal, "d1");
  EXPECT_GE(shut->blocked_portals[0].covered_fraction, 0.9);
  EXPECT_TRUE(shut->obstacles.empty());
  EXPECT_TRUE(shut->removed_walls.empty());
}

TEST(ChangesTest, JsonKnownFieldsAndSchema) {
  const graph::RegionGraph g = TwoRooms(true);
  Cloud c = ShutDoorScan(OuterWalls());
  AddBlob(c, 1.0, 1.0, 1.0);
  const core::Result<ChangeReport> r =
      DetectChanges(g, "f0", Walls(g), c, {2.0, 2.0}, ChangeOptions());
  ASSERT_TRUE(r.ok());
  const core::Json j = ChangesToJson(r.value(), {"g.json", std::string(64, 'a')},
                                     {"c.xyz", std::string(64, 'b')}, "f0", ChangeOptions());
  EXPECT_EQ(j["format"], "sketchnav.changes");
  EXPECT_EQ(j["obstacles"][0]["id"], "o1");
  EXPECT_EQ(j["obstacles"][0]["region"], "r1");
  EXPECT_EQ(j["obstacles"][0]["box3_m"]["min"], core::Json({0.85, 0.85, 1.0}));
  EXPECT_EQ(j["blocked_portals"][0]["portal"], "d1");
  sketchnav::testing::TempDir dir;
  const std::string path = dir.File("c.json");
  ASSERT_TRUE(core::WriteFileAtomic(path, core::DumpJson(j)).ok());
  EXPECT_EQ(ValidateAgainstSchema("changes.schema.json", {path}), 0);
  core::Json bad = j;
  bad["obstacles"][0]["points"] = 0;
  ASSERT_TRUE(core::WriteFileAtomic(path, core::DumpJson(bad)).ok());
  EXPECT_EQ(ValidateAgainstSchema("changes.schema.json", {path}), 1);
}

TEST(ChangesTest, UnknownFloorAndBadOptions) {
  const graph::RegionGraph g = TwoRooms(false);
  EXPECT_EQ(DetectChanges(g, "f9", {}, Cloud{}, {0, 0}, ChangeOptions()).status().message(),
            "floor \"f9\" does not exist");
  ChangeOptions o;
  o.wall_piece_m = -1;
  EXPECT_EQ(DetectChanges(g, "f0", {}, Cloud{}, {0, 0}, o).status().message(),
            "wall_piece_m = -1: must be >= 0.01 and finite");
}

TEST(CloudHelpersTest, BandTransformAndInliers) {
  graph::Floor f = MakeFloor("f0", 10.0);
  f.flight_height_m = 1.5;
  Cloud c;
  c.points = {{0, 0, 11.0}, {0, 0, 11.5}, {0, 0, 12.1}, {0, 0, 11.8}, {0, 0, 11.2}};
  EXPECT_EQ(SelectBand(c, f, 0.4).points.size(), 3u);  // 11.1 .. 11.9
  EXPECT_EQ(SelectBand(c, f, std::nullopt).points.size(), 5u);
  Cloud one;
  one.points = {{1, 0, 2}};
  const Eigen::Matrix4d T = PoseMatrix(1.0, 2.0, 0.5, M_PI / 2, 1.0);
  const Eigen::Vector3d q = TransformCloud(one, T).points[0];
  EXPECT_NEAR(q.x(), 1.0, 1e-12);
  EXPECT_NEAR(q.y(), 3.0, 1e-12);
  EXPECT_NEAR(q.z(), 2.5, 1e-12);
  const std::vector<graph::WallSegment> walls = {{{0, 0}, {4, 0}}};
  const std::vector<bool> in = InlierFlags({{1, 0.05, 0}, {1, 0.2, 0}, {5, 0, 0}}, walls, 0.1);
  EXPECT_EQ(in, (std::vector<bool>{true, false, false}));
  EXPECT_TRUE(std::isinf(DistanceToWalls({0, 0}, {})));
}

}  // namespace
}  // namespace sketchnav::align
