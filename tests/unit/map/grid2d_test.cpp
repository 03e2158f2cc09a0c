#include "sketchnav/map/grid2d.hpp"

#include <gtest/gtest.h>

namespace sketchnav::map {
namespace {

GridGeometry SmallGeometry() {
  GridGeometry g;
  g.origin_m = core::Vec2(-1.0, 2.0);
  g.resolution_m = 0.5;
  g.width = 4;
  g.height = 3;
  return g;
}

TEST(GridGeometryTest, DefaultResolutionIsFiveCentimetres) {
  EXPECT_EQ(GridGeometry{}.resolution_m, 0.05);
}

TEST(GridGeometryTest, IndexIsRowMajor) {
  const GridGeometry g = SmallGeometry();
  ASSERT_TRUE(g.Validate().ok());
  EXPECT_EQ(g.Size(), 12u);
  EXPECT_EQ(g.Index({0, 0}), 0u);
  EXPECT_EQ(g.Index({3, 0}), 3u);
  EXPECT_EQ(g.Index({0, 1}), 4u);
  EXPECT_EQ(g.Index({3, 2}), 11u);
  for (std::size_t i = 0; i < g.Size(); ++i) EXPECT_EQ(g.Index(g.CellOf(i)), i);
}

TEST(GridGeometryTest, WorldToCellAndBack) {
  const GridGeometry g = SmallGeometry();
  EXPECT_EQ(g.WorldToCell({-0.9, 2.1}), (Cell{0, 0}));
  EXPECT_EQ(g.WorldToCell({0.99, 3.49}), (Cell{3, 2}));
  // Cell edges belong to the cell above / to the right.
  EXPECT_EQ(g.WorldToCell({-0.5, 2.5}), (Cell{1, 1}));
  EXPECT_FALSE(g.InBounds(g.WorldToCell({1.0, 2.0})));    // x = 4 is past the last column
  EXPECT_FALSE(g.InBounds(g.WorldToCell({-1.01, 2.0})));  // left of the origin
  EXPECT_FALSE(g.ContainsWorld({0.0, 3.5}));
  EXPECT_TRUE(g.ContainsWorld({0.0, 3.49}));
  const core::Vec2 c = g.CellCenter({1, 2});
  EXPECT_DOUBLE_EQ(c.x(), -0.25);
  EXPECT_DOUBLE_EQ(c.y(), 3.25);
  EXPECT_EQ(g.WorldToCell(c), (Cell{1, 2}));
  // Far away and NaN points map outside, without undefined conversions.
  EXPECT_FALSE(g.InBounds(g.WorldToCell({1e300, -1e300})));
  EXPECT_FALSE(g.InBounds(g.WorldToCell({std::nan(""), 2.0})));
}

TEST(GridGeometryTest, ClipAndWindowOf) {
  const GridGeometry g = SmallGeometry();
  const CellWindow w = g.Clip({-3, 1, 2, 10});
  EXPECT_EQ(w.x_min, 0);
  EXPECT_EQ(w.y_min, 1);
  EXPECT_EQ(w.x_max, 2);
  EXPECT_EQ(w.y_max, 3);
  EXPECT_TRUE(g.Clip({5, 0, 9, 3}).Empty());
  const CellWindow b = g.WindowOf({-0.6, 2.4}, {-0.1, 2.6});
  EXPECT_EQ(b.x_min, 0);
  EXPECT_EQ(b.x_max, 2);
  EXPECT_EQ(b.y_min, 0);
  EXPECT_EQ(b.y_max, 2);
}

TEST(GridGeometryTest, ValidateNamesFieldValueAndRule) {
  GridGeometry g = SmallGeometry();
  g.resolution_m = 0.0;
  EXPECT_EQ(g.Validate().message(), "resolution_m = 0: must be > 0 and finite");
  g = SmallGeometry();
  g.width = -2;
  EXPECT_EQ(g.Validate().message(), "width = -2: must be > 0");
  g = SmallGeometry();
  g.height = 0;
  EXPECT_EQ(g.Validate().message(), "height = 0: must be > 0");
  g = SmallGeometry();
  g.width = 100000;
  g.height = 100000;
  EXPECT_EQ(g.Validate().message(), "width * height = 10000000000: must be < 2^31");
}

TEST(Grid2DTest, CreateFillsAndRefusesBadGeometry) {
  auto grid = Grid2D<int>::Create(SmallGeometry(), 7);
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(grid->size(), 12u);
  EXPECT_EQ(grid->at(3, 2), 7);
  grid->at(Cell{2, 1}) = 5;
  EXPECT_EQ((*grid)[6], 5);
  GridGeometry bad = SmallGeometry();
  bad.resolution_m = -1.0;
  auto refused = Grid2D<int>::Create(bad);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), core::ErrorCode::kBadInput);
}

}  // namespace
}  // namespace sketchnav::map
