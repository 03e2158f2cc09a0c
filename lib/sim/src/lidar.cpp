// LiDAR ray casting (lidar.hpp): walls through a uniform grid walked cell by cell along the ray's
// horizontal projection (Amanatides & Woo 1987), floor / ceiling planes, boxes by slabs and
// cylinders by their circle and caps.

#include "sketchnav/sim/lidar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "sketchnav/core/format.hpp"
#include "sketchnav/core/rng.hpp"

namespace sketchnav::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxCells = 4'000'000;

using core::FieldMessage;

double Cross(const core::Vec2& a, const core::Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Whether segment a-b meets the box [lo, hi] (Liang-Barsky clipping of the segment).
bool SegmentMeetsBox(const core::Vec2& a, const core::Vec2& b, const core::Vec2& lo,
                     const core::Vec2& hi) {
  double t0 = 0.0, t1 = 1.0;
  const core::Vec2 d = b - a;
  for (int k = 0; k < 2; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - a[k]) / d[k];
    double tb = (hi[k] - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

/// Ray (o + t d, t >= 0) against the box; the entry distance or +inf (a ray starting inside
/// sees the box's inside faces: the exit distance).
double RayBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const BoxObstacle& box) {
  double t0 = 0.0, t1 = kInf;
  bool inside = true;
  for (int k = 0; k < 3; ++k) {
    if (o[k] < box.min[k] || o[k] > box.max[k]) inside = false;
    if (std::abs(d[k]) < 1e-15) {
      if (o[k] < box.min[k] || o[k] > box.max[k]) return kInf;
      continue;
    }
    double ta = (box.min[k] - o[k]) / d[k];
    double tb = (box.max[k] - o[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return kInf;
  }
  return inside ? t1 : t0;
}

/// Ray against a closed vertical cylinder (side and caps); nearest t >= 0 or +inf.
double RayCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const CylinderObstacle& c) {
  double best = kInf;
  const core::Vec2 oc(o.x() - c.center.x(), o.y() - c.center.y());
  const core::Vec2 dh(d.x(), d.y());
  const double a = dh.squaredNorm();
  const double r2 = c.radius_m * c.radius_m;
  if (a > 1e-18) {
    const double b = oc.dot(dh);
    const double cc = oc.squaredNorm() - r2;
    const double disc = b * b - a * cc;
    if (disc >= 0.0) {
      const double s = std::sqrt(disc);
      for (double t : {(-b - s) / a, (-b + s) / a}) {
        if (t < 0.0) continue;
        const double z = o.z() + t * d.z();
        if (z >= c.z_min_m && z <= c.z_max_m) {
          best = std::min(best, t);
          break;
        }
      }
    }
  }
  if (std::abs(d.z()) > 1e-15) {
    for (double zc : {c.z_min_m, c.z_max_m}) {
      const double t = (zc - o.z()) / d.z();
      if (t < 0.0 || t >= best) continue;
      if ((oc + t * dh).squaredNorm() <= r2) best = t;
    }
  }
  return best;
}

}  // namespace

core::Status LidarOptions::Validate() const {
  using core::BadInput;
  if (beams < 1) return BadInput(FieldMessage("beams", beams, "must be >= 1"));
  if (!(fov_rad > 0.0 && fov_rad <= 2.0 * kPi + 1e-9)) {
    return BadInput(FieldMessage("fov_rad", fov_rad, "must be in (0, 2 pi]"));
  }
  if (vertical_angles_rad.empty()) return BadInput("vertical_angles_rad = []: must not be empty");
  for (std::size_t i = 0; i < vertical_angles_rad.size(); ++i) {
    const double v = vertical_angles_rad[i];
    if (!(v > -kPi / 2 && v < kPi / 2)) {
      return BadInput(FieldMessage("vertical_angles_rad[" + std::to_string(i) + "]", v,
                                   "must be in (-pi/2, pi/2)"));
    }
  }
  if (!(min_range_m >= 0.0) || !std::isfinite(min_range_m)) {
    return BadInput(FieldMessage("min_range_m", min_range_m, "must be >= 0 and finite"));
  }
  if (!(max_range_m > min_range_m) || !std::isfinite(max_range_m)) {
    return BadInput(FieldMessage("max_range_m", max_range_m, "must be > min_range_m and finite"));
  }
  if (!(noise_sigma_m >= 0.0) || !std::isfinite(noise_sigma_m)) {
    return BadInput(FieldMessage("noise_sigma_m", noise_sigma_m, "must be >= 0 and finite"));
  }
  if (!(outlier_fraction >= 0.0 && outlier_fraction < 1.0)) {
    return BadInput(FieldMessage("outlier_fraction", outlier_fraction, "must be in [0, 1)"));
  }
  if (!(dropout_fraction >= 0.0 && dropout_fraction < 1.0)) {
    return BadInput(FieldMessage("dropout_fraction", dropout_fraction, "must be in [0, 1)"));
  }
  if (!(grid_cell_m > 0.0) || !std::isfinite(grid_cell_m)) {
    return BadInput(FieldMessage("grid_cell_m", grid_cell_m, "must be > 0 and finite"));
  }
  return core::Status::Ok();
}

LidarOptions Vlp16Options() {
  LidarOptions o;
  o.beams = 1800;
  o.vertical_angles_rad.clear();
  for (int i = 0; i < 16; ++i) o.vertical_angles_rad.push_back((-15.0 + 2.0 * i) * kPi / 180.0);
  o.max_range_m = 100.0;
  return o;
}

core::Result<World> WorldFromGraph(const graph::RegionGraph& graph, const std::string& floor_id,
                                   const graph::WallSegmentOptions& wall_options) {
  SKETCHNAV_ASSIGN_OR_RETURN(std::vector<graph::WallSegment> walls,
                             graph::FloorWallSegments(graph, floor_id, wall_options));
  const graph::Floor* floor = graph.FindFloor(floor_id);
  if (floor == nullptr) return core::BadInput("floor \"" + floor_id + "\": no such floor");
  if (walls.empty()) return core::BadInput("floor \"" + floor_id + "\" has no walls");
  World w;
  w.walls = std::move(walls);
  w.floor_z_m = floor->elevation_m;
  w.ceiling_z_m = floor->elevation_m + floor->ceiling_m;
  return w;
}

core::Result<Lidar> Lidar::Create(World world, const LidarOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  if (!std::isfinite(world.floor_z_m) || !std::isfinite(world.ceiling_z_m) ||
      !(world.ceiling_z_m > world.floor_z_m)) {
    return core::BadInput("world: ceiling_z_m = " + core::FormatNumber(world.ceiling_z_m) +
                          ": must be above floor_z_m = " + core::FormatNumber(world.floor_z_m));
  }
  for (std::size_t i = 0; i < world.walls.size(); ++i) {
    const graph::WallSegment& s = world.walls[i];
    if (!s.a.allFinite() || !s.b.allFinite()) {
      return core::BadInput("world: walls[" + std::to_string(i) + "] has a non-finite end point");
    }
  }
  for (std::size_t i = 0; i < world.boxes.size(); ++i) {
    const BoxObstacle& b = world.boxes[i];
    if (!b.min.allFinite() || !b.max.allFinite() || !(b.min.array() < b.max.array()).all()) {
      return core::BadInput("world: boxes[" + std::to_string(i) +
                            "]: min must be below max and finite");
    }
  }
  for (std::size_t i = 0; i < world.cylinders.size(); ++i) {
    const CylinderObstacle& c = world.cylinders[i];
    if (!c.center.allFinite() || !(c.radius_m > 0.0) || !std::isfinite(c.radius_m) ||
        !(c.z_min_m < c.z_max_m) || !std::isfinite(c.z_min_m) || !std::isfinite(c.z_max_m)) {
      return core::BadInput("world: cylinders[" + std::to_string(i) +
                            "]: radius must be > 0 and z_min_m < z_max_m, all finite");
    }
  }
  Lidar lidar;
  lidar.world_ = std::move(world);
  lidar.options_ = options;
  const std::vector<graph::WallSegment>& walls = lidar.world_.walls;
  if (walls.empty()) return lidar;
  core::Box2 box;
  for (const graph::WallSegment& s : walls) {
    box.Extend(s.a);
    box.Extend(s.b);
  }
  box = box.Inflated(1e-6);
  double cell = options.grid_cell_m;
  const core::Vec2 size = box.max - box.min;
  // A coarser grid for huge worlds keeps the index within kMaxCells.
  while (std::ceil(size.x() / cell) * std::ceil(size.y() / cell) > kMaxCells) cell *= 2.0;
  lidar.options_.grid_cell_m = cell;
  lidar.grid_origin_ = box.min;
  lidar.grid_nx_ = std::max(1, static_cast<int>(std::ceil(size.x() / cell)));
  lidar.grid_ny_ = std::max(1, static_cast<int>(std::ceil(size.y() / cell)));
  lidar.cells_.assign(static_cast<std::size_t>(lidar.grid_nx_) * lidar.grid_ny_, {});
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const core::Vec2 lo = walls[i].a.cwiseMin(walls[i].b) - lidar.grid_origin_;
    const core::Vec2 hi = walls[i].a.cwiseMax(walls[i].b) - lidar.grid_origin_;
    const int i0 = std::clamp(static_cast<int>(std::floor(lo.x() / cell)), 0, lidar.grid_nx_ - 1);
    const int i1 = std::clamp(static_cast<int>(std::floor(hi.x() / cell)), 0, lidar.grid_nx_ - 1);
    const int j0 = std::clamp(static_cast<int>(std::floor(lo.y() / cell)), 0, lidar.grid_ny_ - 1);
    const int j1 = std::clamp(static_cast<int>(std::floor(hi.y() / cell)), 0, lidar.grid_ny_ - 1);
    for (int j = j0; j <= j1; ++j) {
      for (int ii = i0; ii <= i1; ++ii) {
        const core::Vec2 c_lo = lidar.grid_origin_ + core::Vec2(ii * cell, j * cell);
        const core::Vec2 c_hi = c_lo + core::Vec2(cell, cell);
        if (SegmentMeetsBox(walls[i].a, walls[i].b, c_lo.array() - 1e-9, c_hi.array() + 1e-9)) {
          lidar.cells_[static_cast<std::size_t>(j) * lidar.grid_nx_ + ii].push_back(
              static_cast<int>(i));
        }
      }
    }
  }
  return lidar;
}

double Lidar::CastWalls(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                        double t_max) const {
  if (cells_.empty()) return kInf;
  const core::Vec2 o(origin.x(), origin.y());
  const core::Vec2 h(dir.x(), dir.y());
  if (h.squaredNorm() < 1e-24) return kInf;  // vertical ray: walls are never hit head-on
  const double cell = options_.grid_cell_m;
  const core::Vec2 lo = grid_origin_;
  const core::Vec2 hi = grid_origin_ + core::Vec2(grid_nx_ * cell, grid_ny_ * cell);
  // Clip [0, t_max] to the grid's box.
  double t0 = 0.0, t1 = t_max;
  for (int k = 0; k < 2; ++k) {
    if (std::abs(h[k]) < 1e-15) {
      if (o[k] < lo[k] || o[k] > hi[k]) return kInf;
      continue;
    }
    double ta = (lo[k] - o[k]) / h[k];
    double tb = (hi[k] - o[k]) / h[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return kInf;
  const core::Vec2 start = o + t0 * h - lo;
  int ix = std::clamp(static_cast<int>(std::floor(start.x() / cell)), 0, grid_nx_ - 1);
  int iy = std::clamp(static_cast<int>(std::floor(start.y() / cell)), 0, grid_ny_ - 1);
  const int sx = h.x() > 0 ? 1 : -1;
  const int sy = h.y() > 0 ? 1 : -1;
  // Distance along the ray to the next vertical / horizontal cell boundary, and between them.
  auto boundary = [&](int k, int i, int s) {
    if (std::abs(h[k]) < 1e-15) return kInf;
    const double edge = lo[k] + (i + (s > 0 ? 1 : 0)) * cell;
    return (edge - o[k]) / h[k];
  };
  double next_x = boundary(0, ix, sx);
  double next_y = boundary(1, iy, sy);
  const double dx = std::abs(h.x()) < 1e-15 ? kInf : cell / std::abs(h.x());
  const double dy = std::abs(h.y()) < 1e-15 ? kInf : cell / std::abs(h.y());
  double best = kInf;
  const std::vector<graph::WallSegment>& walls = world_.walls;
  while (true) {
    for (int w : cells_[static_cast<std::size_t>(iy) * grid_nx_ + ix]) {
      const core::Vec2 e = walls[w].b - walls[w].a;
      const double denom = Cross(h, e);
      if (std::abs(denom) < 1e-15) continue;  // parallel: a grazing ray sees no area
      const core::Vec2 ao = walls[w].a - o;
      const double t = Cross(ao, e) / denom;
      const double s = Cross(ao, h) / denom;
      if (t >= 0.0 && t <= t_max && s >= 0.0 && s <= 1.0 && t < best) best = t;
    }
    const double cell_exit = std::min(next_x, next_y);
    if (best <= cell_exit || cell_exit > t1) break;
    if (next_x < next_y) {
      ix += sx;
      next_x += dx;
      if (ix < 0 || ix >= grid_nx_) break;
    } else {
      iy += sy;
      next_y += dy;
      if (iy < 0 || iy >= grid_ny_) break;
    }
  }
  return best;
}

double Lidar::Raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                      HitKind* kind) const {
  double best = options_.max_range_m;
  HitKind what = HitKind::kWall;
  bool hit = false;
  auto consider = [&](double t, HitKind k) {
    if (t >= 0.0 && t <= best) {
      best = t;
      what = k;
      hit = true;
    }
  };
  if (dir.z() < -1e-15) consider((world_.floor_z_m - origin.z()) / dir.z(), HitKind::kFloor);
  if (dir.z() > 1e-15) consider((world_.ceiling_z_m - origin.z()) / dir.z(), HitKind::kCeiling);
  for (const BoxObstacle& b : world_.boxes) consider(RayBox(origin, dir, b), HitKind::kBox);
  for (const CylinderObstacle& c : world_.cylinders) {
    consider(RayCylinder(origin, dir, c), HitKind::kCylinder);
  }
  consider(CastWalls(origin, dir, best), HitKind::kWall);
  if (!hit) return -1.0;
  if (kind != nullptr) *kind = what;
  return best;
}

Scan Lidar::Cast(const core::Pose3& T_world_sensor, std::uint64_t scan_index) const {
  Scan scan;
  core::Rng rng(options_.seed, scan_index);
  const int n = options_.beams;
  const bool full = options_.fov_rad >= 2.0 * kPi - 1e-9;
  const Eigen::Matrix3d R = T_world_sensor.rotation.toRotationMatrix();
  const Eigen::Vector3d origin = T_world_sensor.translation_m;
  scan.points_sensor.reserve(options_.vertical_angles_rad.size() * static_cast<std::size_t>(n));
  scan.kinds.reserve(scan.points_sensor.capacity());
  for (double elevation : options_.vertical_angles_rad) {
    const double ce = std::cos(elevation), se = std::sin(elevation);
    for (int k = 0; k < n; ++k) {
      double az = 0.0;
      if (full) {
        az = -kPi + 2.0 * kPi * k / n;
      } else if (n > 1) {
        az = -0.5 * options_.fov_rad + options_.fov_rad * k / (n - 1);
      }
      const Eigen::Vector3d d_sensor(ce * std::cos(az), ce * std::sin(az), se);
      ++scan.rays;
      HitKind kind = HitKind::kWall;
      const double range = Raycast(origin, R * d_sensor, &kind);
      if (range < options_.min_range_m) {
        ++scan.misses;
        continue;
      }
      // Four draws per return, whatever is enabled: the stream stays aligned across options.
      const double u_drop = rng.Uniform();
      const double u_out = rng.Uniform();
      const double u_range = rng.Uniform();
      const double noise = rng.Normal(0.0, 1.0);
      if (u_drop < options_.dropout_fraction) {
        ++scan.dropped;
        continue;
      }
      double r = range + options_.noise_sigma_m * noise;
      if (u_out < options_.outlier_fraction) {
        r = options_.min_range_m + u_range * (range - options_.min_range_m);
        kind = HitKind::kOutlier;
      }
      scan.points_sensor.push_back(r * d_sensor);
      scan.kinds.push_back(kind);
    }
  }
  return scan;
}

}  // namespace sketchnav::sim
