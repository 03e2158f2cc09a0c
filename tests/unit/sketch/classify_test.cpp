#include "sketchnav/sketch/classify.hpp"

#include <gtest/gtest.h>

namespace sketchnav::sketch {
namespace {

graph::Polygon Rect(double w, double h) {
  return graph::Polygon{{{0, 0}, {w, 0}, {w, h}, {0, h}}, {}};
}

TEST(StripDimensionsTest, RectanglesAreRecovered) {
  auto [l1, w1] = StripDimensions(4.0 * 4.0, 16.0);
  EXPECT_NEAR(l1, 4.0, 1e-9);
  EXPECT_NEAR(w1, 4.0, 1e-9);
  auto [l2, w2] = StripDimensions(20.0 * 2.0, 44.0);
  EXPECT_NEAR(l2, 20.0, 1e-9);
  EXPECT_NEAR(w2, 2.0, 1e-9);
  EXPECT_EQ(StripDimensions(0.0, 1.0).first, 0.0);
}

TEST(StripDimensionsTest, LShapedCorridor) {
  // Two 2 m wide arms of 10 m outer length: area 36, perimeter 40 -> ~18 m long, ~2 m wide.
  const graph::Polygon l{{{0, 0}, {10, 0}, {10, 2}, {2, 2}, {2, 10}, {0, 10}}, {}};
  auto [len, width] = StripDimensions(core::Area(l), core::Perimeter(l.outer));
  EXPECT_NEAR(width, 2.0, 0.1);
  EXPECT_NEAR(len, 18.0, 0.5);
}

TEST(ClassifyByShapeTest, RoomCorridorHall) {
  const ShapeClassOptions o;
  EXPECT_EQ(ClassifyByShape(Rect(4, 5), o), graph::RegionKind::kRoom);
  EXPECT_EQ(ClassifyByShape(Rect(20, 2), o), graph::RegionKind::kCorridor);
  EXPECT_EQ(ClassifyByShape(Rect(10, 10), o), graph::RegionKind::kHall);
  // Elongated but too wide to be a corridor: a long hall.
  EXPECT_EQ(ClassifyByShape(Rect(40, 5), o), graph::RegionKind::kHall);
}

}  // namespace
}  // namespace sketchnav::sketch
