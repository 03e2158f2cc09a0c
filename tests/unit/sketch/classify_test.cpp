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
  // An L-shaped corridor, 2 m wide, 18 m long.
  const graph::Polygon l{{{0, 0}, {10, 0}, {10, 2}, {2, 2}, {2, 10}, {0, 10}}, {}};
  EXPECT_EQ(ClassifyByShape(l, o), graph::RegionKind::kCorridor);
}

TEST(ClassifyByShapeTest, NotchesFromFurnitureKeepARoomARoom) {
  // A 6 m x 5 m room whose outline has six 1 m x 0.5 m notches (desks against the walls): the
  // perimeter grows by 6 m, which a perimeter-based measure reads as elongation.
  graph::Polygon room{{{0, 0}, {1, 0}, {1, 0.5}, {2, 0.5}, {2, 0}, {3, 0}, {3, 0.5}, {4, 0.5},
                       {4, 0}, {6, 0}, {6, 5}, {5, 5}, {5, 4.5}, {4, 4.5}, {4, 5}, {3, 5},
                       {3, 4.5}, {2, 4.5}, {2, 5}, {1, 5}, {1, 4.5}, {0.5, 4.5}, {0.5, 5}, {0, 5}},
                      {}};
  EXPECT_EQ(ClassifyByShape(room, ShapeClassOptions{}), graph::RegionKind::kRoom);
  EXPECT_EQ(ClassifyByShape(graph::Polygon{}, ShapeClassOptions{}), graph::RegionKind::kOther);
}

TEST(ClassifyByShapeTest, SmallHolesDoNotNarrowARoomButPillarsDo) {
  // A 5 m x 5 m room with a row of letter-sized holes across its middle stays a room ...
  graph::Polygon room = Rect(5, 5);
  for (int i = 0; i < 8; ++i) {
    const double x = 0.6 + 0.5 * i;
    room.holes.push_back({{x, 2.4}, {x, 2.6}, {x + 0.15, 2.6}, {x + 0.15, 2.4}});
  }
  EXPECT_EQ(ClassifyByShape(room, ShapeClassOptions{}), graph::RegionKind::kRoom);
  // ... while a 12 m x 3.2 m hall split lengthwise by a 10 m x 0.6 m pillar wall is a corridor loop.
  graph::Polygon loop = Rect(12, 3.2);
  loop.holes.push_back({{1, 1.3}, {1, 1.9}, {11, 1.9}, {11, 1.3}});
  EXPECT_EQ(ClassifyByShape(loop, ShapeClassOptions{}), graph::RegionKind::kCorridor);
}

}  // namespace
}  // namespace sketchnav::sketch
