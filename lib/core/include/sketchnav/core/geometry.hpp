#pragma once
/// @file
/// 2D/3D poses and planar polygons, in metres and radians (REP 103: x east/forward, y north/left,
/// z up, right-handed). All functions are deterministic and allocation-light.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace sketchnav::core {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

/// Wraps an angle to (-pi, pi].
double WrapAngle(double angle_rad);

/// A rigid transform of the plane. `T_a_b` maps points of frame b into frame a.
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;

  static Pose2 Identity() { return {}; }
  Eigen::Matrix2d Rotation() const;
  Vec2 Translation() const { return {x_m, y_m}; }
  /// Maps a point of the source frame into the target frame.
  Vec2 operator*(const Vec2& p) const;
  /// Composition: (T_a_b * T_b_c) = T_a_c.
  Pose2 operator*(const Pose2& other) const;
  Pose2 Inverse() const;
  /// The 3x3 homogeneous matrix.
  Eigen::Matrix3d Matrix() const;
};

/// A rigid transform of space: translation and unit quaternion.
struct Pose3 {
  Vec3 translation_m = Vec3::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();

  static Pose3 Identity() { return {}; }
  Vec3 operator*(const Vec3& p) const { return rotation * p + translation_m; }
  Pose3 operator*(const Pose3& other) const;
  Pose3 Inverse() const;
  Eigen::Matrix4d Matrix() const;
  /// Yaw about +z of the rotation (ZYX convention).
  double Yaw() const;
};

/// An axis-aligned box; empty when min > max.
struct Box2 {
  Vec2 min{1e300, 1e300};
  Vec2 max{-1e300, -1e300};

  bool Empty() const { return min.x() > max.x() || min.y() > max.y(); }
  void Extend(const Vec2& p);
  void Extend(const Box2& b);
  bool Contains(const Vec2& p) const;
  bool Intersects(const Box2& b) const;
  /// Grown by `margin_m` on every side.
  Box2 Inflated(double margin_m) const;
};

/// A simple closed ring: vertices without the closing repeat.
using Ring = std::vector<Vec2>;

/// A polygon with optional holes. Convention: outer ring counter-clockwise, holes clockwise.
struct Polygon {
  Ring outer;
  std::vector<Ring> holes;
};

/// Twice the signed area is avoided: this is the signed area (positive = counter-clockwise).
double SignedArea(const Ring& ring);
/// Area of the outer ring minus the holes, in m^2.
double Area(const Polygon& polygon);
/// Perimeter of the outer ring.
double Perimeter(const Ring& ring);
Box2 BoundingBox(const Ring& ring);
/// Area centroid of a ring (vertex mean for degenerate rings).
Vec2 Centroid(const Ring& ring);

/// True if `p` is inside the ring (even-odd rule; points on the boundary may go either way).
bool RingContains(const Ring& ring, const Vec2& p);
/// Inside the outer ring and not inside any hole.
bool PolygonContains(const Polygon& polygon, const Vec2& p);

/// Distance from `p` to segment [a, b].
double PointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b);
/// Distance from `p` to the nearest edge of the ring.
double RingBoundaryDistance(const Ring& ring, const Vec2& p);
/// Distance from `p` to the nearest edge of the outer ring or of any hole.
double PolygonBoundaryDistance(const Polygon& polygon, const Vec2& p);

/// True if the closed segments [a0, a1] and [b0, b1] intersect (touching counts).
bool SegmentsIntersect(const Vec2& a0, const Vec2& a1, const Vec2& b0, const Vec2& b1);
/// True if the segments cross at a single point interior to both (no touching, no overlap).
bool SegmentsCrossProperly(const Vec2& a0, const Vec2& a1, const Vec2& b0, const Vec2& b1);

/// True if the ring has >= 3 vertices, no repeated consecutive vertices, non-zero area and no
/// two non-adjacent edges intersect. O(n^2); rings from floor plans are small.
bool IsSimple(const Ring& ring);

/// Douglas-Peucker simplification of a closed ring with tolerance `epsilon_m`; keeps >= 3 vertices.
Ring SimplifyRing(const Ring& ring, double epsilon_m);

/// A point of `polygon`'s interior as far from its boundary as a grid search of spacing
/// `step_m` finds (the pole of inaccessibility), refined to about step_m / 8.
Vec2 PoleOfInaccessibility(const Polygon& polygon, double step_m);

}  // namespace sketchnav::core
