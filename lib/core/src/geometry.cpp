#include "sketchnav/core/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace sketchnav::core {

double WrapAngle(double angle_rad) {
  double a = std::fmod(angle_rad + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

Eigen::Matrix2d Pose2::Rotation() const {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

Vec2 Pose2::operator*(const Vec2& p) const { return Rotation() * p + Translation(); }

Pose2 Pose2::operator*(const Pose2& other) const {
  const Vec2 t = (*this) * other.Translation();
  return {t.x(), t.y(), WrapAngle(yaw_rad + other.yaw_rad)};
}

Pose2 Pose2::Inverse() const {
  const Vec2 t = -(Rotation().transpose() * Translation());
  return {t.x(), t.y(), WrapAngle(-yaw_rad)};
}

Eigen::Matrix3d Pose2::Matrix() const {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m.topLeftCorner<2, 2>() = Rotation();
  m.topRightCorner<2, 1>() = Translation();
  return m;
}

Pose3 Pose3::operator*(const Pose3& other) const {
  Pose3 out;
  out.rotation = (rotation * other.rotation).normalized();
  out.translation_m = rotation * other.translation_m + translation_m;
  return out;
}

Pose3 Pose3::Inverse() const {
  Pose3 out;
  out.rotation = rotation.conjugate();
  out.translation_m = -(out.rotation * translation_m);
  return out;
}

Eigen::Matrix4d Pose3::Matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = rotation.toRotationMatrix();
  m.topRightCorner<3, 1>() = translation_m;
  return m;
}

double Pose3::Yaw() const {
  const Eigen::Matrix3d r = rotation.toRotationMatrix();
  return std::atan2(r(1, 0), r(0, 0));
}

void Box2::Extend(const Vec2& p) {
  min = min.cwiseMin(p);
  max = max.cwiseMax(p);
}
void Box2::Extend(const Box2& b) {
  if (b.Empty()) return;
  Extend(b.min);
  Extend(b.max);
}
bool Box2::Contains(const Vec2& p) const {
  return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y();
}
bool Box2::Intersects(const Box2& b) const {
  return !(b.min.x() > max.x() || b.max.x() < min.x() || b.min.y() > max.y() ||
           b.max.y() < min.y());
}
Box2 Box2::Inflated(double margin_m) const {
  Box2 b = *this;
  b.min.array() -= margin_m;
  b.max.array() += margin_m;
  return b;
}

double SignedArea(const Ring& ring) {
  const size_t n = ring.size();
  if (n < 3) return 0.0;
  // Shoelace relative to the first vertex, which keeps precision for far-from-origin plans.
  double twice = 0.0;
  const Vec2 o = ring[0];
  for (size_t i = 1; i + 1 < n; ++i) {
    const Vec2 a = ring[i] - o, b = ring[i + 1] - o;
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * twice;
}

double Area(const Polygon& polygon) {
  double a = std::abs(SignedArea(polygon.outer));
  for (const Ring& h : polygon.holes) a -= std::abs(SignedArea(h));
  return std::max(0.0, a);
}

double Perimeter(const Ring& ring) {
  double len = 0.0;
  for (size_t i = 0; i < ring.size(); ++i) len += (ring[(i + 1) % ring.size()] - ring[i]).norm();
  return len;
}

Box2 BoundingBox(const Ring& ring) {
  Box2 b;
  for (const Vec2& p : ring) b.Extend(p);
  return b;
}

Vec2 Centroid(const Ring& ring) {
  const size_t n = ring.size();
  if (n == 0) return Vec2::Zero();
  const Vec2 o = ring[0];
  double twice = 0.0;
  Vec2 acc = Vec2::Zero();
  for (size_t i = 0; i < n; ++i) {
    const Vec2 a = ring[i] - o, b = ring[(i + 1) % n] - o;
    const double cross = a.x() * b.y() - a.y() * b.x();
    twice += cross;
    acc += (a + b) * cross;
  }
  if (std::abs(twice) < 1e-15) {
    Vec2 mean = Vec2::Zero();
    for (const Vec2& p : ring) mean += p;
    return mean / static_cast<double>(n);
  }
  return o + acc / (3.0 * twice);
}

bool RingContains(const Ring& ring, const Vec2& p) {
  bool inside = false;
  const size_t n = ring.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[j];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x) inside = !inside;
    }
  }
  return inside;
}

bool PolygonContains(const Polygon& polygon, const Vec2& p) {
  if (!RingContains(polygon.outer, p)) return false;
  for (const Ring& h : polygon.holes) {
    if (RingContains(h, p)) return false;
  }
  return true;
}

double PointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0.0) return (p - a).norm();
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

double RingBoundaryDistance(const Ring& ring, const Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < ring.size(); ++i) {
    best = std::min(best, PointSegmentDistance(p, ring[i], ring[(i + 1) % ring.size()]));
  }
  return best;
}

double PolygonBoundaryDistance(const Polygon& polygon, const Vec2& p) {
  double best = RingBoundaryDistance(polygon.outer, p);
  for (const Ring& h : polygon.holes) best = std::min(best, RingBoundaryDistance(h, p));
  return best;
}

namespace {
double Orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}
bool OnSegment(const Vec2& a, const Vec2& b, const Vec2& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}
int Sign(double v) { return (v > 0.0) - (v < 0.0); }
}  // namespace

bool SegmentsIntersect(const Vec2& a0, const Vec2& a1, const Vec2& b0, const Vec2& b1) {
  const int d1 = Sign(Orient(b0, b1, a0)), d2 = Sign(Orient(b0, b1, a1));
  const int d3 = Sign(Orient(a0, a1, b0)), d4 = Sign(Orient(a0, a1, b1));
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  if (d1 == 0 && OnSegment(b0, b1, a0)) return true;
  if (d2 == 0 && OnSegment(b0, b1, a1)) return true;
  if (d3 == 0 && OnSegment(a0, a1, b0)) return true;
  if (d4 == 0 && OnSegment(a0, a1, b1)) return true;
  return false;
}

bool SegmentsCrossProperly(const Vec2& a0, const Vec2& a1, const Vec2& b0, const Vec2& b1) {
  const int d1 = Sign(Orient(b0, b1, a0)), d2 = Sign(Orient(b0, b1, a1));
  const int d3 = Sign(Orient(a0, a1, b0)), d4 = Sign(Orient(a0, a1, b1));
  return d1 * d2 < 0 && d3 * d4 < 0;
}

bool IsSimple(const Ring& ring) {
  const size_t n = ring.size();
  if (n < 3) return false;
  for (size_t i = 0; i < n; ++i) {
    if (ring[i] == ring[(i + 1) % n]) return false;
  }
  if (std::abs(SignedArea(ring)) <= 0.0) return false;
  for (size_t i = 0; i < n; ++i) {
    const Vec2& a0 = ring[i];
    const Vec2& a1 = ring[(i + 1) % n];
    for (size_t j = i + 1; j < n; ++j) {
      const bool adjacent = (j == i + 1) || (i == 0 && j == n - 1);
      const Vec2& b0 = ring[j];
      const Vec2& b1 = ring[(j + 1) % n];
      if (adjacent) {
        // Adjacent edges share one vertex; they must not fold back onto each other.
        const Vec2& shared = (j == i + 1) ? a1 : a0;
        const Vec2& p = (j == i + 1) ? a0 : a1;
        const Vec2& q = (j == i + 1) ? b1 : b0;
        if (Orient(p, shared, q) == 0.0 && (p - shared).dot(q - shared) > 0.0) return false;
        continue;
      }
      if (SegmentsIntersect(a0, a1, b0, b1)) return false;
    }
  }
  return true;
}

namespace {
void DouglasPeucker(const Ring& pts, size_t first, size_t last, double eps, std::vector<bool>& keep) {
  double dmax = 0.0;
  size_t index = first;
  for (size_t i = first + 1; i < last; ++i) {
    const double d = PointSegmentDistance(pts[i], pts[first], pts[last]);
    if (d > dmax) {
      dmax = d;
      index = i;
    }
  }
  if (dmax > eps) {
    keep[index] = true;
    DouglasPeucker(pts, first, index, eps, keep);
    DouglasPeucker(pts, index, last, eps, keep);
  }
}
}  // namespace

Ring SimplifyRing(const Ring& ring, double epsilon_m) {
  const size_t n = ring.size();
  if (n <= 3) return ring;
  // Split the closed ring at vertex 0 and the vertex farthest from it, so both halves are open
  // chains with well-defined ends.
  size_t far = 0;
  double dfar = -1.0;
  for (size_t i = 1; i < n; ++i) {
    const double d = (ring[i] - ring[0]).squaredNorm();
    if (d > dfar) {
      dfar = d;
      far = i;
    }
  }
  Ring closed = ring;
  closed.push_back(ring[0]);
  std::vector<bool> keep(n + 1, false);
  keep[0] = keep[far] = keep[n] = true;
  DouglasPeucker(closed, 0, far, epsilon_m, keep);
  DouglasPeucker(closed, far, n, epsilon_m, keep);
  Ring out;
  for (size_t i = 0; i < n; ++i) {
    if (keep[i]) out.push_back(ring[i]);
  }
  if (out.size() < 3) return ring;
  return out;
}

Vec2 PoleOfInaccessibility(const Polygon& polygon, double step_m) {
  const Box2 box = BoundingBox(polygon.outer);
  Vec2 best = Centroid(polygon.outer);
  double best_d = PolygonContains(polygon, best) ? PolygonBoundaryDistance(polygon, best) : -1.0;
  auto search = [&](const Box2& area, double step) {
    for (double y = area.min.y() + 0.5 * step; y < area.max.y(); y += step) {
      for (double x = area.min.x() + 0.5 * step; x < area.max.x(); x += step) {
        const Vec2 p(x, y);
        if (!PolygonContains(polygon, p)) continue;
        const double d = PolygonBoundaryDistance(polygon, p);
        if (d > best_d) {
          best_d = d;
          best = p;
        }
      }
    }
  };
  const double extent = std::max(box.max.x() - box.min.x(), box.max.y() - box.min.y());
  double step = std::max(step_m, extent / 64.0);
  search(box, step);
  for (int level = 0; level < 3; ++level) {
    Box2 local;
    local.Extend(best - Vec2(step, step));
    local.Extend(best + Vec2(step, step));
    step /= 2.0;
    search(local, step);
  }
  return best;
}

}  // namespace sketchnav::core
