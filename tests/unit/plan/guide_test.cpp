#include "sketchnav/plan/guide.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sketchnav/plan/astar.hpp"

namespace sketchnav::plan {
namespace {

using core::Vec2;
using map::CostGrid;

CostGrid Uniform(int w, int h, float cost, double res) {
  map::GridGeometry g;
  g.resolution_m = res;
  g.width = w;
  g.height = h;
  return CostGrid(g, cost);
}

double MaxTurn(const std::vector<Vec2>& p) {
  double worst = 0.0;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const Vec2 a = p[i] - p[i - 1], b = p[i + 1] - p[i];
    if (a.norm() < 1e-12 || b.norm() < 1e-12) continue;
    worst = std::max(worst, std::acos(std::clamp(a.dot(b) / (a.norm() * b.norm()), -1.0, 1.0)));
  }
  return worst;
}

TEST(GuideTest, DefaultOptionsAreValid) {
  EXPECT_TRUE(PruneOptions{}.Validate().ok());
  EXPECT_TRUE(SmoothOptions{}.Validate().ok());
}

TEST(GuideTest, ValidateNamesFieldValueAndRule) {
  PruneOptions p;
  p.cost_tolerance = -0.1;
  EXPECT_EQ(p.Validate().message(), "cost_tolerance = -0.1: must be >= 0 and finite");
  SmoothOptions s;
  s.w_smooth = 0.7;
  EXPECT_EQ(s.Validate().message(), "w_smooth = 0.7: must be in (0, 0.5]");
  s = SmoothOptions{};
  s.spacing_m = 0.0;
  EXPECT_EQ(s.Validate().message(), "spacing_m = 0: must be >= 0.001 (1 mm) and finite");
  s.spacing_m = 1e-9;  // 1e10 points on a 10 m guide
  EXPECT_EQ(s.Validate().message(), "spacing_m = 1e-09: must be >= 0.001 (1 mm) and finite");
  s.spacing_m = 0.001;
  EXPECT_TRUE(s.Validate().ok());
}

TEST(SegmentCostTest, ExactIntegralOverCells) {
  CostGrid c = Uniform(3, 1, 1.0f, 0.5);
  c.at(1, 0) = 3.0f;
  c.at(2, 0) = 5.0f;
  // From the centre of cell 0 to the centre of cell 2: 0.25 m in each end cell, 0.5 m in cell 1.
  const PathCost r = SegmentCost(c, {0.25, 0.25}, {1.25, 0.25}, 254.0);
  ASSERT_TRUE(r.clear);
  EXPECT_NEAR(r.cost, 0.25 * 1 + 0.5 * 3 + 0.25 * 5, 1e-12);
  // Reversed direction, same integral.
  EXPECT_NEAR(SegmentCost(c, {1.25, 0.25}, {0.25, 0.25}, 254.0).cost, 3.0, 1e-12);
  // Leaving the grid blocks.
  EXPECT_FALSE(SegmentCost(c, {0.25, 0.25}, {1.75, 0.25}, 254.0).clear);
  EXPECT_FALSE(SegmentCost(c, {0.25, 0.25}, {0.25, 0.6}, 254.0).clear);
}

TEST(SegmentCostTest, LethalCellsAndCornersBlock) {
  CostGrid c = Uniform(3, 3, 2.0f, 1.0);
  EXPECT_NEAR(SegmentCost(c, {0.5, 0.5}, {2.5, 2.5}, 254.0).cost, 2.0 * 2.0 * std::sqrt(2.0),
              1e-12);
  c.at(1, 0) = 254.0f;  // beside the corner (1, 1) that the diagonal (0,0)->(1,1) passes through
  EXPECT_FALSE(SegmentCost(c, {0.5, 0.5}, {1.5, 1.5}, 254.0).clear);
  EXPECT_TRUE(SegmentCost(c, {0.5, 1.5}, {2.5, 1.5}, 254.0).clear);
  c.at(1, 1) = 254.0f;
  EXPECT_FALSE(SegmentCost(c, {0.5, 1.5}, {2.5, 1.5}, 254.0).clear);
}

TEST(PruneTest, StraightRunCollapsesToEndpoints) {
  CostGrid c = Uniform(20, 20, 1.0f, 0.1);
  auto a = PlanAStar(c, {1, 1}, {15, 8});
  ASSERT_TRUE(a->found());
  auto pruned = PruneByLineOfSight(c, a->path_m, {});
  ASSERT_TRUE(pruned.ok());
  ASSERT_EQ(pruned->size(), 2u);
  EXPECT_EQ(pruned->front(), a->path_m.front());
  EXPECT_EQ(pruned->back(), a->path_m.back());
}

TEST(PruneTest, NeverThroughLethalNeverAboveTolerance) {
  CostGrid c = Uniform(30, 30, 1.0f, 0.1);
  for (int y = 0; y < 20; ++y) c.at(15, y) = 254.0f;  // a wall with a gap at the top
  // A band of high (non-lethal) cost that a straight shortcut would cross.
  for (int x = 0; x < 30; ++x) c.at(x, 25) = 50.0f;
  auto a = PlanAStar(c, {2, 2}, {28, 2});
  ASSERT_TRUE(a->found());
  const PathCost before = PolylineCost(c, a->path_m, 254.0);
  ASSERT_TRUE(before.clear);
  PruneOptions o;
  o.cost_tolerance = 0.0;
  auto pruned = PruneByLineOfSight(c, a->path_m, {}, o);
  ASSERT_TRUE(pruned.ok());
  EXPECT_LT(pruned->size(), a->path_m.size());
  const PathCost after = PolylineCost(c, *pruned, 254.0);
  ASSERT_TRUE(after.clear);
  EXPECT_LE(after.cost, before.cost * (1.0 + 1e-9));
  // A kept vertex survives.
  const std::size_t k = a->path_m.size() / 2;
  auto kept = PruneByLineOfSight(c, a->path_m, {k}, o);
  ASSERT_TRUE(kept.ok());
  EXPECT_NE(std::find(kept->begin(), kept->end(), a->path_m[k]), kept->end());
  EXPECT_TRUE(PolylineCost(c, *kept, 254.0).clear);
}

TEST(PruneTest, ToleranceRefusesCostlyShortcuts) {
  // Two cheap routes around a costly square; the shortcut through it is blocked by tolerance.
  CostGrid c = Uniform(10, 10, 1.0f, 1.0);
  for (int y = 2; y < 8; ++y) {
    for (int x = 2; x < 8; ++x) c.at(x, y) = 100.0f;
  }
  const std::vector<Vec2> path{{0.5, 0.5}, {0.5, 9.5}, {9.5, 9.5}};
  auto pruned = PruneByLineOfSight(c, path, {}, PruneOptions{});
  ASSERT_TRUE(pruned.ok());
  EXPECT_EQ(*pruned, path);
  // Without the costly square the diagonal shortcut is taken.
  auto open = PruneByLineOfSight(Uniform(10, 10, 1.0f, 1.0), path, {}, PruneOptions{});
  EXPECT_EQ(open->size(), 2u);
}

TEST(PruneTest, RefusesKeepOutOfRange) {
  auto r = PruneByLineOfSight(Uniform(3, 3, 1.0f, 1.0), {{0.5, 0.5}, {2.5, 2.5}}, {5});
  EXPECT_EQ(r.status().message(), "keep[0] = 5: must be < the number of path vertices (2)");
}

TEST(SmoothTest, KeepsEndpointsAndMustPassPointsAndStaysClear) {
  CostGrid c = Uniform(40, 40, 1.0f, 0.1);
  for (int y = 0; y < 30; ++y) {
    for (int x = 10; x < 40; ++x) c.at(x, y) = 254.0f;  // a block the L-path goes around
  }
  const std::vector<Vec2> path{{0.5, 0.5}, {0.5, 3.5}, {3.5, 3.5}};
  const Vec2 portal(0.52, 2.0);  // 0.02 m beside the first leg
  auto s = SmoothPath(c, path, {portal});
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_EQ(s->front(), path.front());
  EXPECT_EQ(s->back(), path.back());
  EXPECT_NE(std::find(s->begin(), s->end(), portal), s->end());
  EXPECT_TRUE(PolylineCost(c, *s, 254.0).clear);
  // The 90 degree corner is rounded: consecutive 0.1 m steps turn by far less.
  EXPECT_LT(MaxTurn(*s), 0.5);
  EXPECT_GT(MaxTurn(path), 1.5);
}

TEST(SmoothTest, RefusesFarMustPassAndBlockedInput) {
  CostGrid c = Uniform(10, 10, 1.0f, 0.1);
  const std::vector<Vec2> path{{0.05, 0.05}, {0.95, 0.05}};
  auto far = SmoothPath(c, path, {{0.5, 0.5}});
  EXPECT_EQ(
      far.status().message(),
      "must_pass[0] = (0.5, 0.5): 0.45 m from the path; must be within snap_tolerance_m = 0.1");
  c.at(5, 0) = 254.0f;
  auto blocked = SmoothPath(c, path, {});
  EXPECT_EQ(
      blocked.status().message(),
      "path segment 0 (0.05, 0.05) -> (0.95, 0.05): crosses a lethal cell or leaves the grid");
}

}  // namespace
}  // namespace sketchnav::plan
