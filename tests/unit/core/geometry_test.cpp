#include "sketchnav/core/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sketchnav::core {
namespace {

Ring Square(double x0, double y0, double side) {
  return {{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}};
}

TEST(Pose2Test, ComposeAndInverse) {
  const Pose2 T_a_b{1.0, 2.0, M_PI / 2};
  const Vec2 p = T_a_b * Vec2(1.0, 0.0);
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.y(), 3.0, 1e-12);
  const Pose2 id = T_a_b * T_a_b.Inverse();
  EXPECT_NEAR(id.x_m, 0.0, 1e-12);
  EXPECT_NEAR(id.y_m, 0.0, 1e-12);
  EXPECT_NEAR(id.yaw_rad, 0.0, 1e-12);
}

TEST(Pose2Test, WrapAngleRange) {
  EXPECT_NEAR(WrapAngle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(WrapAngle(0.5), 0.5, 1e-15);
  EXPECT_NEAR(WrapAngle(-0.5 - 4 * M_PI), -0.5, 1e-12);
}

TEST(Pose3Test, InverseRoundTrip) {
  Pose3 T;
  T.translation_m = Vec3(1, -2, 3);
  T.rotation = Eigen::AngleAxisd(0.7, Vec3::UnitZ());
  const Vec3 p(0.3, 0.4, 0.5);
  EXPECT_TRUE(((T.Inverse() * (T * p)) - p).norm() < 1e-12);
  EXPECT_NEAR(T.Yaw(), 0.7, 1e-12);
}

TEST(PolygonTest, AreaOrientationCentroid) {
  const Ring sq = Square(1.0, 1.0, 2.0);
  EXPECT_DOUBLE_EQ(SignedArea(sq), 4.0);
  Ring cw(sq.rbegin(), sq.rend());
  EXPECT_DOUBLE_EQ(SignedArea(cw), -4.0);
  EXPECT_TRUE(Centroid(sq).isApprox(Vec2(2.0, 2.0)));
  Polygon with_hole{sq, {Ring{{1.5, 1.5}, {1.5, 2.0}, {2.0, 2.0}, {2.0, 1.5}}}};
  EXPECT_DOUBLE_EQ(Area(with_hole), 3.75);
  EXPECT_FALSE(PolygonContains(with_hole, {1.7, 1.7}));
  EXPECT_TRUE(PolygonContains(with_hole, {2.5, 2.5}));
  EXPECT_FALSE(PolygonContains(with_hole, {3.5, 2.5}));
  EXPECT_DOUBLE_EQ(Perimeter(sq), 8.0);
}

TEST(PolygonTest, IsSimpleRejectsBowtieAndSpikes) {
  EXPECT_TRUE(IsSimple(Square(0, 0, 1)));
  EXPECT_FALSE(IsSimple(Ring{{0, 0}, {1, 1}, {1, 0}, {0, 1}}));      // bow tie
  EXPECT_FALSE(IsSimple(Ring{{0, 0}, {1, 0}, {1, 0}, {0, 1}}));      // repeated vertex
  EXPECT_FALSE(IsSimple(Ring{{0, 0}, {2, 0}, {1, 0}, {1, 1}}));      // edge folds back
  EXPECT_FALSE(IsSimple(Ring{{0, 0}, {1, 0}}));
}

TEST(PolygonTest, DistancesAndSegments) {
  const Ring sq = Square(0, 0, 2);
  EXPECT_DOUBLE_EQ(RingBoundaryDistance(sq, {1.0, 0.5}), 0.5);
  EXPECT_DOUBLE_EQ(PointSegmentDistance({3, 4}, {0, 0}, {0, 0}), 5.0);
  EXPECT_TRUE(SegmentsIntersect({0, 0}, {2, 2}, {0, 2}, {2, 0}));
  EXPECT_TRUE(SegmentsIntersect({0, 0}, {1, 0}, {1, 0}, {1, 1}));  // touching
  EXPECT_FALSE(SegmentsCrossProperly({0, 0}, {1, 0}, {1, 0}, {1, 1}));
  EXPECT_FALSE(SegmentsIntersect({0, 0}, {1, 0}, {0, 1}, {1, 1}));
}

TEST(PolygonTest, SimplifyDropsCollinearVertices) {
  Ring dense;
  for (int i = 0; i < 10; ++i) dense.push_back({0.1 * i, 0.0});
  for (int i = 0; i < 10; ++i) dense.push_back({1.0, 0.1 * i});
  for (int i = 0; i < 10; ++i) dense.push_back({1.0 - 0.1 * i, 1.0});
  for (int i = 0; i < 10; ++i) dense.push_back({0.0, 1.0 - 0.1 * i});
  const Ring s = SimplifyRing(dense, 0.01);
  EXPECT_EQ(s.size(), 4u);
  EXPECT_NEAR(std::abs(SignedArea(s)), 1.0, 1e-12);
}

TEST(PolygonTest, PoleOfInaccessibilityOfLShape) {
  // An L: the big arm 0..4 x 0..2 dominates; its pole is near (3, 1) region, 1 m from walls.
  const Polygon l{Ring{{0, 0}, {4, 0}, {4, 2}, {1, 2}, {1, 4}, {0, 4}}, {}};
  const Vec2 p = PoleOfInaccessibility(l, 0.05);
  EXPECT_TRUE(PolygonContains(l, p));
  EXPECT_NEAR(PolygonBoundaryDistance(l, p), 1.0, 0.02);
}

}  // namespace
}  // namespace sketchnav::core
