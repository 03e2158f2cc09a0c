#include "sketchnav/map/structural_layer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <deque>

namespace sketchnav::map {
namespace {

using core::Vec2;

core::Polygon Rect(double x0, double y0, double x1, double y1) {
  core::Polygon p;
  p.outer = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  return p;
}

// Room A = [0, 4] x [0, 4], room B = [4.2, 8.2] x [0, 4] (a 0.2 m wall between them), a 0.9 m
// door on the wall's centre line x = 4.1 from y = 1.56 to 2.46.
graph::RegionGraph TwoRooms() {
  graph::RegionGraph g;
  graph::Floor f;
  f.id = "f0";
  g.floors.push_back(f);
  graph::Region a;
  a.id = "r1";
  a.floor = "f0";
  a.polygon = Rect(0, 0, 4, 4);
  graph::Region b = a;
  b.id = "r2";
  b.kind = graph::RegionKind::kCorridor;
  b.polygon = Rect(4.2, 0, 8.2, 4);
  g.regions = {a, b};
  graph::Portal d;
  d.id = "d1";
  d.a = "r1";
  d.b = "r2";
  d.p0 = {4.1, 1.56};
  d.p1 = {4.1, 2.46};
  d.width_m = 0.9;
  d.floors = {"f0"};
  g.portals = {d};
  return g;
}

// Cells 4-connected to `start` through non-lethal cells.
Grid2D<std::uint8_t> Flood(const CostGrid& cost, const Cell& start, float lethal) {
  Grid2D<std::uint8_t> seen(cost.geometry(), 0);
  std::deque<Cell> q{start};
  seen.at(start) = 1;
  while (!q.empty()) {
    const Cell c = q.front();
    q.pop_front();
    const Cell nb[4] = {{c.x + 1, c.y}, {c.x - 1, c.y}, {c.x, c.y + 1}, {c.x, c.y - 1}};
    for (const Cell& n : nb) {
      if (!cost.InBounds(n) || seen.at(n) != 0 || cost.at(n) >= lethal) continue;
      seen.at(n) = 1;
      q.push_back(n);
    }
  }
  return seen;
}

TEST(StructuralLayerTest, DefaultOptionsAreValid) {
  EXPECT_TRUE(StructuralLayerOptions{}.Validate().ok());
}

TEST(StructuralLayerTest, BadOptionsNameFieldValueAndRule) {
  StructuralLayerOptions o;
  o.resolution_m = 0.0;
  EXPECT_EQ(o.Validate().message(), "resolution_m = 0: must be > 0 and finite");
  o = {};
  o.region_kind_cost[1] = 254.0;
  EXPECT_EQ(o.Validate().message(),
            "region_kind_cost[corridor] = 254: must be in [0, c_lethal) = [0, 254)");
  o = {};
  o.max_wall_thickness_m = -1.0;
  EXPECT_EQ(o.Validate().message(), "max_wall_thickness_m = -1: must be > 0 and finite");
  o = {};
  o.max_cells = 0;
  EXPECT_EQ(o.Validate().message(), "max_cells = 0: must be in [1, 2^31 - 1]");
  o.max_cells = std::int64_t{1} << 31;
  EXPECT_FALSE(o.Validate().ok());
}

TEST(StructuralLayerTest, GridAboveMaxCellsIsRefusedBeforeAllocating) {
  const graph::RegionGraph g = TwoRooms();
  StructuralLayerOptions o;
  auto fits = BuildStructuralLayer(g, "f0", core::Pose2::Identity(), o);
  ASSERT_TRUE(fits.ok()) << fits.status().message();
  const std::int64_t cells = static_cast<std::int64_t>(fits->cost.size());
  o.max_cells = cells;  // the bound is inclusive
  EXPECT_TRUE(BuildStructuralLayer(g, "f0", core::Pose2::Identity(), o).ok());
  o.max_cells = cells - 1;
  auto r = BuildStructuralLayer(g, "f0", core::Pose2::Identity(), o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), core::ErrorCode::kBadInput);
  EXPECT_EQ(r.status().message(), "floor 'f0': grid of " + std::to_string(fits->cost.width()) +
                                      " x " + std::to_string(fits->cost.height()) +
                                      " cells at resolution_m = 0.05 exceeds " +
                                      "max_cells = " + std::to_string(cells - 1) +
                                      " (is the graph in metres? else coarsen the resolution)");
}

TEST(StructuralLayerTest, UnknownOrEmptyFloorIsBadInput) {
  graph::RegionGraph g = TwoRooms();
  auto r = BuildStructuralLayer(g, "f9", core::Pose2::Identity(), {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "floor 'f9': not in the region graph");
  graph::Floor f1;
  f1.id = "f1";
  g.floors.push_back(f1);
  r = BuildStructuralLayer(g, "f1", core::Pose2::Identity(), {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "floor 'f1': has no region polygons");
}

TEST(StructuralLayerTest, TwoRoomsJoinedOnlyThroughTheDoor) {
  StructuralLayerOptions o;
  o.region_kind_cost[static_cast<int>(graph::RegionKind::kCorridor)] = 7.0;
  auto r = BuildStructuralLayer(TwoRooms(), "f0", core::Pose2::Identity(), o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  const StructuralLayer& L = *r;
  const GridGeometry& g = L.cost.geometry();
  // Extent [0, 8.2] x [0, 4] + 0.5 m margin: origin (-0.5, -0.5), 9.2 / 0.05 x 5 / 0.05 cells.
  EXPECT_EQ(g.origin_m, Vec2(-0.5, -0.5));
  EXPECT_EQ(g.width, 184);
  EXPECT_EQ(g.height, 100);
  const Cell in_a = g.WorldToCell({2.0, 2.0});
  const Cell in_b = g.WorldToCell({6.0, 2.0});
  EXPECT_EQ(L.cost.at(in_a), 0.0f);
  EXPECT_EQ(L.region.at(in_a), 0);
  EXPECT_EQ(L.cost.at(in_b), 7.0f);  // corridor cost
  EXPECT_EQ(L.region.at(in_b), 1);
  // Wall column: cell centres 4.025 .. 4.175 (cells 90..93); outside the door lethal.
  const Cell wall = g.WorldToCell({4.11, 1.0});
  EXPECT_EQ(wall.x, 92);
  EXPECT_EQ(L.cost.at(wall), 254.0f);
  EXPECT_EQ(L.region.at(wall), -1);
  EXPECT_EQ(L.cost.at(g.WorldToCell({-0.2, 2.0})), 254.0f);  // outside the building
  // Door: cells whose centre y is in [1.56, 2.46] are centres 1.575 .. 2.425: rows 41..58.
  for (int x = 90; x <= 93; ++x) {
    for (int y = 0; y < g.height; ++y) {
      const bool door = y >= 41 && y <= 58;
      EXPECT_EQ(L.cost.at(x, y), door ? 0.0f : 254.0f) << x << "," << y;
    }
  }
  EXPECT_EQ(L.cost.at(89, 50), 0.0f);  // last column of room A (centre 3.975)
  EXPECT_EQ(L.cost.at(94, 50), 7.0f);  // first column of room B (centre 4.225)
  // Flood fill from A reaches B; with the door cells closed it does not.
  EXPECT_EQ(Flood(L.cost, in_a, 254.0f).at(in_b), 1);
  CostGrid closed = L.cost;
  for (int x = 90; x <= 93; ++x) {
    for (int y = 41; y <= 58; ++y) closed.at(x, y) = 254.0f;
  }
  EXPECT_EQ(Flood(closed, in_a, 254.0f).at(in_b), 0);
}

// The graph's wall lines are lethal where they cross a region (a jamb that the simplified polygon
// cut off) and leave the rest alike; a zero-length wall is a point obstacle; walls_lethal = false
// leaves them out; lines far outside the grid change nothing.
TEST(StructuralLayerTest, WallLinesAreLethal) {
  graph::RegionGraph g = TwoRooms();
  const auto plain = BuildStructuralLayer(g, "f0", core::Pose2::Identity(), {});
  ASSERT_TRUE(plain.ok());
  g.walls.push_back({"f0", {Vec2(3.5, 0.0), Vec2(3.5, 1.2)}});  // a jamb inside room A
  g.walls.push_back({"f0", {Vec2(6.0, 3.0), Vec2(6.0, 3.0)}});  // a table leg in room B
  g.walls.push_back({"f0", {Vec2(-1e6, -1e6), Vec2(-1e6 + 1.0, -1e6)}});
  g.walls.push_back({"f1", {Vec2(2.0, 0.0), Vec2(2.0, 4.0)}});  // another floor's
  const auto r = BuildStructuralLayer(g, "f0", core::Pose2::Identity(), {});
  ASSERT_TRUE(r.ok()) << r.status().message();
  const GridGeometry& geo = r->cost.geometry();
  int changed = 0;
  for (int y = 0; y < geo.height; ++y) {
    for (int x = 0; x < geo.width; ++x) {
      const Vec2 c = geo.CellCenter({x, y});
      const double half = 0.5 * geo.resolution_m + 1e-9;
      const bool jamb = std::abs(c.x() - 3.5) <= half && c.y() <= 1.2 + half;
      const bool leg = (c - Vec2(6.0, 3.0)).cwiseAbs().maxCoeff() <= half;
      if (r->cost.at(x, y) != plain->cost.at(x, y)) {
        ++changed;
        EXPECT_TRUE(jamb || leg) << x << "," << y;
        EXPECT_EQ(r->cost.at(x, y), 254.0f);
        EXPECT_EQ(r->region.at(x, y), -1);
      }
    }
  }
  EXPECT_GE(changed, 24 + 1);  // the jamb's cells in room A (y 0..1.2) and the leg's
  EXPECT_EQ(r->cost.at(geo.WorldToCell({3.5, 0.6})), 254.0f);
  EXPECT_EQ(r->cost.at(geo.WorldToCell({6.0, 3.0})), 254.0f);
  EXPECT_EQ(r->cost.at(geo.WorldToCell({2.0, 2.0})), 0.0f);

  StructuralLayerOptions off;
  off.walls_lethal = false;
  const auto without = BuildStructuralLayer(g, "f0", core::Pose2::Identity(), off);
  ASSERT_TRUE(without.ok());
  EXPECT_EQ(without->cost.data(), plain->cost.data());
}

// Any finite wall thickness and portal width is valid: beyond the grid they change nothing, and
// the portal sampling stays within the grid (before, 1e9 overflowed the sample counts).
TEST(StructuralLayerTest, HugeWallThicknessAndPortalWidthActLikeTheGridSize) {
  auto reference = BuildStructuralLayer(TwoRooms(), "f0", core::Pose2::Identity(), {});
  ASSERT_TRUE(reference.ok());
  StructuralLayerOptions thick;
  for (double t : {20.0, 1e9, 1e300}) {
    thick.max_wall_thickness_m = t;
    auto r = BuildStructuralLayer(TwoRooms(), "f0", core::Pose2::Identity(), thick);
    ASSERT_TRUE(r.ok()) << r.status().message();
    EXPECT_EQ(r->cost.data(), reference->cost.data()) << "thickness " << t;
  }
  // A door as wide as the wall (and wider): the whole wall between the rooms opens, once.
  graph::RegionGraph wide = TwoRooms();
  wide.portals[0].width_m = 20.0;
  auto as_wide = BuildStructuralLayer(wide, "f0", core::Pose2::Identity(), {});
  ASSERT_TRUE(as_wide.ok());
  EXPECT_EQ(as_wide->cost.at(92, 10), 0.0f);    // the wall column, far below the door
  EXPECT_EQ(as_wide->cost.at(92, 75), 0.0f);    // and far above it
  EXPECT_EQ(as_wide->cost.at(92, 95), 254.0f);  // beyond the rooms (y > 4 m) the wall stays
  for (double w : {1e9, 1e300}) {
    wide.portals[0].width_m = w;
    auto r = BuildStructuralLayer(wide, "f0", core::Pose2::Identity(), {});
    ASSERT_TRUE(r.ok()) << r.status().message();
    EXPECT_EQ(r->cost.data(), as_wide->cost.data()) << "width " << w;
  }
}

TEST(StructuralLayerTest, HolesAreLethal) {
  graph::RegionGraph g = TwoRooms();
  g.regions[0].polygon.holes.push_back({{1, 1}, {1, 2}, {2, 2}, {2, 1}});  // CW pillar
  auto r = BuildStructuralLayer(g, "f0", core::Pose2::Identity(), {});
  ASSERT_TRUE(r.ok());
  const GridGeometry& geo = r->cost.geometry();
  EXPECT_EQ(r->cost.at(geo.WorldToCell({1.5, 1.5})), 254.0f);
  EXPECT_EQ(r->region.at(geo.WorldToCell({1.5, 1.5})), -1);
  EXPECT_EQ(r->cost.at(geo.WorldToCell({0.9, 1.5})), 0.0f);
  // The pillar covers cell centres 1.025 .. 1.975 in x and y: 20 x 20 cells.
  int lethal = 0;
  for (int y = 0; y < geo.height; ++y) {
    for (int x = 0; x < 90; ++x) {
      if (geo.CellCenter({x, y}).x() > 0 && geo.CellCenter({x, y}).x() < 4 &&
          geo.CellCenter({x, y}).y() > 0 && geo.CellCenter({x, y}).y() < 4) {
        lethal += r->cost.at(x, y) >= 254.0f ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(lethal, 400);
}

TEST(StructuralLayerTest, TransformMovesTheGrid) {
  // Rotate by +90 degrees and translate by (10, 5): (x, y) -> (10 - y, 5 + x).
  const core::Pose2 T{10.0, 5.0, M_PI / 2};
  auto r = BuildStructuralLayer(TwoRooms(), "f0", T, {});
  ASSERT_TRUE(r.ok());
  const GridGeometry& g = r->cost.geometry();
  // World extent [6, 10] x [5, 13.2] + margin: origin (5.5, 4.5), 100 x 184 cells.
  EXPECT_NEAR(g.origin_m.x(), 5.5, 1e-12);
  EXPECT_NEAR(g.origin_m.y(), 4.5, 1e-12);
  EXPECT_EQ(g.width, 100);
  EXPECT_EQ(g.height, 184);
  const Cell in_a = g.WorldToCell(T * Vec2(2.0, 2.0));
  const Cell in_b = g.WorldToCell(T * Vec2(6.0, 2.0));
  EXPECT_EQ(r->region.at(in_a), 0);
  EXPECT_EQ(r->region.at(in_b), 1);
  EXPECT_EQ(r->cost.at(g.WorldToCell(T * Vec2(4.11, 2.0))), 0.0f);    // door
  EXPECT_EQ(r->cost.at(g.WorldToCell(T * Vec2(4.11, 1.0))), 254.0f);  // wall
  EXPECT_EQ(Flood(r->cost, in_a, 254.0f).at(in_b), 1);
  // Same number of free cells as the untransformed layer (a 90-degree turn keeps the cells).
  auto id = BuildStructuralLayer(TwoRooms(), "f0", core::Pose2::Identity(), {});
  ASSERT_TRUE(id.ok());
  auto free_cells = [](const CostGrid& c) {
    int n = 0;
    for (std::size_t i = 0; i < c.size(); ++i) n += c[i] < 254.0f ? 1 : 0;
    return n;
  };
  EXPECT_EQ(free_cells(r->cost), free_cells(id->cost));
}

TEST(StructuralLayerTest, Oblique30DegreeDoorStillConnects) {
  // At 30 degrees the door band crosses cells obliquely; the res/4 sampling must still carve a
  // 4-connected passage, and without the portal the rooms stay apart.
  const core::Pose2 T{-3.0, 1.0, M_PI / 6};
  graph::RegionGraph g = TwoRooms();
  auto r = BuildStructuralLayer(g, "f0", T, {});
  ASSERT_TRUE(r.ok());
  const GridGeometry& geo = r->cost.geometry();
  const Cell in_a = geo.WorldToCell(T * Vec2(2.0, 2.0));
  const Cell in_b = geo.WorldToCell(T * Vec2(6.0, 2.0));
  EXPECT_EQ(Flood(r->cost, in_a, 254.0f).at(in_b), 1);
  g.portals.clear();
  auto closed = BuildStructuralLayer(g, "f0", T, {});
  ASSERT_TRUE(closed.ok());
  EXPECT_EQ(Flood(closed->cost, in_a, 254.0f).at(in_b), 0);
  // Opened cells lie within the door band: |u| <= 0.45 m along the wall, within the wall gap.
  const core::Pose2 Ti = T.Inverse();
  int opened = 0;
  for (std::size_t i = 0; i < r->cost.size(); ++i) {
    if (r->cost[i] < 254.0f && closed->cost[i] >= 254.0f) {
      const Vec2 p = Ti * geo.CellCenter(geo.CellOf(i));
      EXPECT_NEAR(p.y(), 2.01, 0.45 + 1e-9) << p.transpose();
      EXPECT_GT(p.x(), 4.0 - 1e-9);
      EXPECT_LT(p.x(), 4.2 + 1e-9);
      ++opened;
    }
  }
  // The band holds 0.9 m x 0.2 m = 72 cells of 0.05 m in area; centres give 72 +- the border.
  EXPECT_GT(opened, 60);
  EXPECT_LT(opened, 85);
}

TEST(StructuralLayerTest, PolygonRowSpansHandHand) {
  GridGeometry g;
  g.resolution_m = 1.0;
  g.width = 10;
  g.height = 3;
  // A triangle (0,0) (8,0) (0,3): at row 1 (y = 1.5) it spans x in [0, 4): centres 0.5 .. 3.5.
  core::Polygon tri;
  tri.outer = {{0, 0}, {8, 0}, {0, 3}};
  std::vector<std::pair<int, int>> spans;
  PolygonRowSpans(tri, g, 1, &spans);
  ASSERT_EQ(spans.size(), 1u);
  EXPECT_EQ(spans[0], std::make_pair(0, 4));
  // With a hole [1, 2] x [1, 2]: the row is split around cell 1.
  tri.holes.push_back({{1, 1}, {1, 2}, {2, 2}, {2, 1}});
  PolygonRowSpans(tri, g, 1, &spans);
  ASSERT_EQ(spans.size(), 2u);
  EXPECT_EQ(spans[0], std::make_pair(0, 1));
  EXPECT_EQ(spans[1], std::make_pair(2, 4));
}

}  // namespace
}  // namespace sketchnav::map
