#include "sketchnav/graph/walls.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "test_graphs.hpp"

namespace sketchnav::graph {
namespace {

using testing::MakeFloor;
using testing::MakePortal;
using testing::MakeRegion;
using testing::Rect;

double TotalLength(const std::vector<WallSegment>& segs) {
  double sum = 0.0;
  for (const WallSegment& s : segs) sum += (s.b - s.a).norm();
  return sum;
}

// True if some segment has end points (a, b) in either direction, to 1e-9 m.
bool HasSegment(const std::vector<WallSegment>& segs, Vec2 a, Vec2 b) {
  return std::any_of(segs.begin(), segs.end(), [&](const WallSegment& s) {
    return ((s.a - a).norm() < 1e-9 && (s.b - b).norm() < 1e-9) ||
           ((s.a - b).norm() < 1e-9 && (s.b - a).norm() < 1e-9);
  });
}

// Two 4 x 4 m rooms side by side, sharing the edge x = 4, y 0..4, with a 1 m door at y 1.5..2.5.
RegionGraph TwoRooms() {
  RegionGraph g;
  g.floors.push_back(MakeFloor("f0"));
  g.regions.push_back(MakeRegion("r1", "f0", {Rect(0, 0, 4, 4), {}}));
  g.regions.push_back(MakeRegion("r2", "f0", {Rect(4, 0, 8, 4), {}}));
  g.portals.push_back(MakePortal("d1", "r1", "r2", {4, 1.5}, {4, 2.5}, 1.0));
  return g;
}

TEST(WallsTest, DefaultOptionsAreValid) { EXPECT_TRUE(WallSegmentOptions{}.Validate().ok()); }

TEST(WallsTest, ValidateNamesFieldValueAndRule) {
  WallSegmentOptions o;
  o.portal_tolerance_m = 0.0;
  EXPECT_EQ(o.Validate().message(), "portal_tolerance_m = 0: must be > 0 and finite");
  o = WallSegmentOptions{};
  o.min_length_m = -0.5;
  EXPECT_EQ(o.Validate().message(), "min_length_m = -0.5: must be >= 0 and finite");
  o.min_length_m = NAN;
  EXPECT_EQ(o.Validate().message(), "min_length_m = nan: must be >= 0 and finite");
}

TEST(WallsTest, TwoRoomsWithDoorShareTheirEdgeOnceAndOpenTheDoor) {
  const auto segs = FloorWallSegments(TwoRooms(), "f0");
  ASSERT_TRUE(segs.ok()) << segs.status().ToString();
  // r1: bottom, two pieces of the right edge (door cut out), top, left = 5 pieces;
  // r2: its left edge is r1's right edge (already emitted, door cut) -> bottom, right, top = 3.
  ASSERT_EQ(segs->size(), 8u);
  // Perimeter of both rooms (16 + 16) minus the shared edge counted once (4) minus the door (1).
  EXPECT_NEAR(TotalLength(*segs), 27.0, 1e-9);
  EXPECT_TRUE(HasSegment(*segs, {4, 0}, {4, 1.5}));
  EXPECT_TRUE(HasSegment(*segs, {4, 2.5}, {4, 4}));
  EXPECT_TRUE(HasSegment(*segs, {0, 0}, {4, 0}));
  EXPECT_TRUE(HasSegment(*segs, {8, 0}, {8, 4}));
  // Order: r1's edges in ring order first.
  EXPECT_LT(((*segs)[0].a - Vec2(0, 0)).norm(), 1e-12);
  EXPECT_LT(((*segs)[0].b - Vec2(4, 0)).norm(), 1e-12);
  // No piece lies inside the door opening.
  for (const WallSegment& s : *segs) {
    const Vec2 mid = 0.5 * (s.a + s.b);
    EXPECT_FALSE(std::abs(mid.x() - 4.0) < 1e-9 && mid.y() > 1.5 && mid.y() < 2.5);
  }
}

TEST(WallsTest, PortalOffTheEdgeLineDoesNotCutIt) {
  RegionGraph g = TwoRooms();
  g.portals[0].p0 = {4.2, 1.5};  // 0.2 m off the line: beyond the 0.15 m tolerance
  const auto segs = FloorWallSegments(g, "f0");
  ASSERT_TRUE(segs.ok());
  EXPECT_NEAR(TotalLength(*segs), 28.0, 1e-9);
  WallSegmentOptions o;
  o.portal_tolerance_m = 0.3;
  const auto cut = FloorWallSegments(g, "f0", o);
  ASSERT_TRUE(cut.ok());
  EXPECT_NEAR(TotalLength(*cut), 27.0, 1e-9);
}

TEST(WallsTest, PortalOnTheWallCentreCutsTheFacesOfBothRooms) {
  // A raster plan: rooms r1 [0, 3.9] and r2 [4.1, 8] on either side of a 0.2 m wall, the door's
  // portal on the wall's centre line x = 4, 0.1 m from each face.
  RegionGraph g;
  g.floors.push_back(MakeFloor("f0"));
  g.regions.push_back(MakeRegion("r1", "f0", {Rect(0, 0, 3.9, 4), {}}));
  g.regions.push_back(MakeRegion("r2", "f0", {Rect(4.1, 0, 8, 4), {}}));
  g.portals.push_back(MakePortal("d1", "r1", "r2", {4, 1.5}, {4, 2.5}, 1.0));
  const auto segs = FloorWallSegments(g, "f0");
  ASSERT_TRUE(segs.ok());
  EXPECT_NEAR(TotalLength(*segs), 2 * (3.9 + 4) * 2 - 2.0, 1e-9);  // both faces open 1 m
  // r1's east face x = 3.9 runs north to south (CCW ring): 4 -> 2.5, then 1.5 -> 0.
  EXPECT_TRUE(HasSegment(*segs, {3.9, 1.5}, {3.9, 0}));
  EXPECT_TRUE(HasSegment(*segs, {3.9, 4}, {3.9, 2.5}));
  EXPECT_TRUE(HasSegment(*segs, {4.1, 0}, {4.1, 1.5}));
}

TEST(WallsTest, ShortPiecesAreDropped) {
  RegionGraph g = TwoRooms();
  g.portals[0].p0 = {4, 0.01};  // leaves a 1 cm stub below the door
  const auto segs = FloorWallSegments(g, "f0");
  ASSERT_TRUE(segs.ok());
  EXPECT_FALSE(HasSegment(*segs, {4, 0}, {4, 0.01}));
  EXPECT_NEAR(TotalLength(*segs), 28.0 - 2.49 - 0.01, 1e-9);
  WallSegmentOptions keep;
  keep.min_length_m = 0.0;
  const auto all = FloorWallSegments(g, "f0", keep);
  ASSERT_TRUE(all.ok());
  EXPECT_TRUE(HasSegment(*all, {4, 0}, {4, 0.01}));
}

TEST(WallsTest, HolesAndGraphWallsAreIncluded) {
  RegionGraph g = TwoRooms();
  core::Ring hole = Rect(1, 1, 2, 2);
  std::reverse(hole.begin(), hole.end());  // holes are clockwise
  g.regions[0].polygon.holes.push_back(hole);
  Wall w;
  w.floor = "f0";
  w.points = {{6, 1}, {6, 3}, {7, 3}};
  g.walls.push_back(w);
  Wall other;
  other.floor = "f1";
  other.points = {{0, 0}, {100, 0}};
  g.walls.push_back(other);
  const auto segs = FloorWallSegments(g, "f0");
  ASSERT_TRUE(segs.ok());
  ASSERT_EQ(segs->size(), 8u + 4u + 2u);
  EXPECT_NEAR(TotalLength(*segs), 27.0 + 4.0 + 3.0, 1e-9);
  EXPECT_TRUE(HasSegment(*segs, {1, 1}, {1, 2}));
  // Graph walls come last, in polyline order.
  EXPECT_TRUE(((*segs)[12].a - Vec2(6, 1)).norm() < 1e-12);
  EXPECT_TRUE(((*segs)[13].b - Vec2(7, 3)).norm() < 1e-12);
}

TEST(WallsTest, GraphWallsOnRegionEdgesAppearOnceAndOpenAtPortals) {
  RegionGraph g = TwoRooms();
  Wall w;  // the DXF's wall line along the bottom edges and up the shared edge, through the door
  w.floor = "f0";
  w.points = {{8, 0}, {0, 0}, {0, -1}};
  g.walls.push_back(w);
  Wall shared;
  shared.floor = "f0";
  shared.points = {{4, 0}, {4, 4}};
  g.walls.push_back(shared);
  const auto segs = FloorWallSegments(g, "f0");
  ASSERT_TRUE(segs.ok());
  // The rooms' 27 m of wall (the door open) plus the 1 m stub below (0, 0): nothing twice.
  EXPECT_NEAR(TotalLength(*segs), 27.0 + 1.0, 1e-9);
  EXPECT_TRUE(HasSegment(*segs, {0, 0}, {0, -1}));
  for (const WallSegment& s : *segs) {
    const bool in_door = std::abs(s.a.x() - 4) < 1e-9 && std::abs(s.b.x() - 4) < 1e-9 &&
                         std::max(s.a.y(), s.b.y()) > 1.5 + 1e-9 &&
                         std::min(s.a.y(), s.b.y()) < 2.5 - 1e-9;
    EXPECT_FALSE(in_door) << s.a.transpose() << " - " << s.b.transpose();
  }
}

TEST(WallsTest, OtherFloorsAndVerticalPortalsAreIgnored) {
  RegionGraph g = TwoRooms();
  g.floors.push_back(MakeFloor("f1", 3.0));
  g.regions.push_back(MakeRegion("r3", "f1", {Rect(0, 0, 10, 10), {}}));
  // A stair footprint segment on the shared edge does not open it.
  g.portals.push_back(
      MakePortal("s1", "r1", "r3", {4, 3.0}, {4, 3.8}, 0.8, "f0", PortalKind::kStair));
  g.portals.back().floors = {"f0", "f1"};
  const auto segs = FloorWallSegments(g, "f0");
  ASSERT_TRUE(segs.ok());
  EXPECT_NEAR(TotalLength(*segs), 27.0, 1e-9);
  const auto upper = FloorWallSegments(g, "f1");
  ASSERT_TRUE(upper.ok());
  EXPECT_NEAR(TotalLength(*upper), 40.0, 1e-9);
}

TEST(WallsTest, UnknownFloorIsBadInputNamingIt) {
  const auto segs = FloorWallSegments(TwoRooms(), "f9");
  ASSERT_FALSE(segs.ok());
  EXPECT_EQ(segs.status().code(), core::ErrorCode::kBadInput);
  EXPECT_EQ(segs.status().message(), "floor 'f9': not in the region graph (floors: f0)");
}

TEST(WallsTest, InvalidOptionsAreReported) {
  WallSegmentOptions o;
  o.portal_tolerance_m = -1.0;
  const auto segs = FloorWallSegments(TwoRooms(), "f0", o);
  ASSERT_FALSE(segs.ok());
  EXPECT_EQ(segs.status().message(), "portal_tolerance_m = -1: must be > 0 and finite");
}

// Distances and box queries of the bucket index equal brute force over the same segments: short
// walls, long ones, a site-wide line kept outside the buckets, zero-length point obstacles, and
// query points inside, between and far outside the buckets.
TEST(WallSegmentIndex, AgreesWithBruteForce) {
  std::vector<WallSegment> segs;
  std::uint64_t state = 12345;
  auto uniform = [&state](double lo, double hi) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return lo + (hi - lo) * static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  for (int i = 0; i < 300; ++i) {
    const Vec2 a(uniform(-20, 20), uniform(-10, 10));
    const Vec2 d(uniform(-3, 3), uniform(-3, 3));
    segs.push_back({a, i % 10 == 0 ? a : Vec2(a + d)});
  }
  segs.push_back({Vec2(-5000, 30), Vec2(5000, 30)});
  const WallSegmentIndex index(segs, 0.7);
  ASSERT_EQ(index.size(), segs.size());
  for (int i = 0; i < 400; ++i) {
    const double far = i % 4 == 0 ? 200.0 : 25.0;
    const Vec2 p(uniform(-far, far), uniform(-far, far));
    double brute = std::numeric_limits<double>::infinity();
    for (const WallSegment& s : segs) {
      brute = std::min(brute, core::PointSegmentDistance(p, s.a, s.b));
    }
    EXPECT_EQ(index.Distance(p), brute) << p.transpose();

    core::Box2 box;
    box.Extend(p);
    box = box.Inflated(uniform(0.0, 4.0));
    std::vector<int> expected;
    for (std::size_t k = 0; k < segs.size(); ++k) {
      core::Box2 b;
      b.Extend(segs[k].a);
      b.Extend(segs[k].b);
      if (b.Intersects(box)) expected.push_back(static_cast<int>(k));
    }
    EXPECT_EQ(index.Near(box), expected);
  }
  EXPECT_TRUE(std::isinf(WallSegmentIndex().Distance(Vec2(1, 2))));
  EXPECT_TRUE(std::isinf(index.Distance(Vec2(std::nan(""), 0.0))));
}

// A graph's wall lines that repeat a region edge are not emitted twice, also among thousands of
// collinear pieces (the index finds the shared ones).
TEST(FloorWallSegments, ManyWallPiecesOnRegionEdgesAreEmittedOnce) {
  RegionGraph g = TwoRooms();
  Wall w;
  w.floor = "f0";
  for (int i = 0; i <= 4000; ++i) w.points.push_back(Vec2(8.0 * i / 4000.0, 0.0));
  g.walls.push_back(w);
  auto segs = FloorWallSegments(g, "f0");
  ASSERT_TRUE(segs.ok()) << segs.status().message();
  auto plain = FloorWallSegments(TwoRooms(), "f0");
  ASSERT_TRUE(plain.ok());
  EXPECT_NEAR(TotalLength(*segs), TotalLength(*plain), 1e-9);
}

}  // namespace
}  // namespace sketchnav::graph
