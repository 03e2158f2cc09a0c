// Cloud preprocessing: floor / ceiling planes, height band, 2D voxel grid, normals. All loops run
// over sorted keys, so the output does not depend on anything but the input.

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "sketchnav/core/format.hpp"
#include "stages.hpp"
#include "stages_internal.hpp"

namespace sketchnav::align {
namespace {

constexpr double kMaxAbsCoordinate = 1e6;  // metres; beyond this a cloud is not a building scan
constexpr double kSlabBin = 0.025;         // z histogram bin; a plane is two adjacent bins (5 cm)
constexpr double kPlaneShare = 0.05;       // share of points a slab needs to count as a plane
constexpr double kMinVerticalExtent = 0.5; // clouds flatter than this are 2D scans: no planes
constexpr std::size_t kMaxZSamples = 2000;
constexpr double kColumnM = 0.1;        // xy column of the plane test
constexpr double kWallColumnM = 0.5;    // a column with points this close above / below: a wall
constexpr double kSlabGapM = 0.1;       // ... ignoring points closer than this to the slab
constexpr double kMaxWallShare = 0.5;   // a plane slab has fewer of its points on such columns

// Key of the xy cell of side `cell` (m) holding (x, y): sorts by x cell, then y cell.
std::uint64_t CellKey(double x, double y, double cell) {
  const auto kx = static_cast<std::int64_t>(std::floor(x / cell)) + (std::int64_t{1} << 31);
  const auto ky = static_cast<std::int64_t>(std::floor(y / cell)) + (std::int64_t{1} << 31);
  return static_cast<std::uint64_t>(kx) * (std::uint64_t{1} << 32) + static_cast<std::uint64_t>(ky);
}

struct Planes {
  bool has_floor = false;
  bool has_ceiling = false;
  double floor_z = 0.0;
  double ceiling_z = 0.0;
  double floor_lo = 0.0, floor_hi = 0.0, ceiling_lo = 0.0, ceiling_hi = 0.0;
};

Planes DetectPlanes(const std::vector<Eigen::Vector3d>& pts) {
  Planes planes;
  double zmin = std::numeric_limits<double>::infinity();
  double zmax = -zmin;
  for (const auto& p : pts) {
    zmin = std::min(zmin, p.z());
    zmax = std::max(zmax, p.z());
  }
  if (!(zmax - zmin > kMinVerticalExtent) || zmax - zmin > 1000.0) return planes;
  const int bins = static_cast<int>((zmax - zmin) / kSlabBin) + 2;
  std::vector<std::size_t> hist(static_cast<std::size_t>(bins), 0);
  for (const auto& p : pts) ++hist[static_cast<std::size_t>((p.z() - zmin) / kSlabBin)];
  const double need = kPlaneShare * static_cast<double>(pts.size());
  int lowest = -1;
  int highest = -1;
  for (int b = 0; b + 1 < bins; ++b) {
    if (static_cast<double>(hist[b] + hist[b + 1]) >= need) {
      if (lowest < 0) lowest = b;
      highest = b;
    }
  }
  if (lowest < 0) return planes;
  // A slab is a plane only when its points are not mostly on vertical structure: a
  // near-horizontal LiDAR ring hits the walls at one height and fills a slab as well (a VLP-16
  // in a small room sees little floor). A slab point lies on a wall when its 0.1 m xy column
  // holds another point 0.1 to 0.5 m above or below the slab.
  std::vector<std::pair<std::uint64_t, double>> columns(pts.size());
  auto column_key = [](const Eigen::Vector3d& p) { return CellKey(p.x(), p.y(), kColumnM); };
  for (std::size_t i = 0; i < pts.size(); ++i) columns[i] = {column_key(pts[i]), pts[i].z()};
  std::sort(columns.begin(), columns.end());
  // Whether p's column holds a point between kSlabGapM and kWallColumnM above or below the
  // slab [lo, hi) (the gap: a plane's own noisy points just outside the slab do not count).
  auto on_wall = [&](const Eigen::Vector3d& p, double lo, double hi) {
    const std::uint64_t key = column_key(p);
    const auto below = std::lower_bound(columns.begin(), columns.end(),
                                        std::make_pair(key, lo - kWallColumnM));
    if (below != columns.end() && below->first == key && below->second < lo - kSlabGapM) {
      return true;
    }
    const auto above =
        std::lower_bound(columns.begin(), columns.end(), std::make_pair(key, hi + kSlabGapM));
    return above != columns.end() && above->first == key && above->second <= hi + kWallColumnM;
  };
  auto is_plane = [&](int b) {
    const double lo = zmin + b * kSlabBin;
    const double hi = lo + 2 * kSlabBin;
    std::size_t n = 0;
    std::size_t walls = 0;
    for (const auto& p : pts) {
      if (p.z() < lo || p.z() >= hi) continue;
      ++n;
      if (on_wall(p, lo, hi)) ++walls;
    }
    return n > 0 && static_cast<double>(walls) < kMaxWallShare * static_cast<double>(n);
  };
  lowest = -1;
  highest = -1;
  for (int b = 0; b + 1 < bins; ++b) {
    if (static_cast<double>(hist[b] + hist[b + 1]) >= need && is_plane(b)) {
      if (lowest < 0) lowest = b;
      highest = b;
    }
  }
  if (lowest < 0) return planes;
  auto slab_mean = [&](int b, double* lo, double* hi) {
    *lo = zmin + b * kSlabBin;
    *hi = *lo + 2 * kSlabBin;
    double sum = 0.0;
    std::size_t n = 0;
    for (const auto& p : pts) {
      if (p.z() >= *lo && p.z() < *hi) {
        sum += p.z();
        ++n;
      }
    }
    return n > 0 ? sum / static_cast<double>(n) : *lo + kSlabBin;
  };
  planes.has_floor = true;
  planes.floor_z = slab_mean(lowest, &planes.floor_lo, &planes.floor_hi);
  if (zmin + highest * kSlabBin > planes.floor_hi + 1.0) {
    planes.has_ceiling = true;
    planes.ceiling_z = slab_mean(highest, &planes.ceiling_lo, &planes.ceiling_hi);
  }
  return planes;
}

// Wall columns (3D clouds with a height band): the cloud's points (floor and ceiling slabs and
// anything below the floor left out) binned into kWallCellM xy columns. Seen from the cloud's
// origin, a wall at xy range r spans everything the sensor sees at r, from the lowest to the
// highest height it reaches there (or floor and ceiling), while furniture and people stop lower,
// and a spurious return (a range outlier, a dust hit) is a single point. The envelopes
// top(r) = the highest column top and bottom(r) = the lowest column bottom at range <= r are what
// walls reach (the sensor sees farther up and down with range; a merged cloud's walls span floor
// to ceiling everywhere); a column is a wall when it comes within the margin of both, spans at
// least half of the envelopes' gap and holds enough points (kMinColumnCountShare).
constexpr double kWallCellM = 0.1;
constexpr double kEnvelopeBinM = 0.1;
// Near the origin the envelopes are closer together than two margins; a wall column still spans
// at least this share of them (a lone point spans nothing).
constexpr double kMinColumnSpanShare = 0.5;
// A wall column holds a return of every ring that reaches it at every azimuth crossing it: the
// count falls with range, and the fullest column at the same or a larger range bounds it. Range
// outliers, dense near the origin, leave a few points per column.
constexpr double kMinColumnCountShare = 0.05;
constexpr double kMinWallColumnShare = 0.1;  // fewer band points on wall columns: keep all
constexpr std::size_t kMinWallColumnPoints = 50;

// Sorted keys of the wall columns.
std::vector<std::uint64_t> WallColumns(const std::vector<Eigen::Vector3d>& pts,
                                       const Planes& planes, double margin) {
  auto in_slab = [&](double z) {
    return (planes.has_floor && z < planes.floor_hi) ||
           (planes.has_ceiling && z >= planes.ceiling_lo);
  };
  std::vector<std::pair<std::uint64_t, double>> zs;  // (key, z), sorted
  zs.reserve(pts.size());
  for (const auto& p : pts) {
    if (!in_slab(p.z())) zs.emplace_back(CellKey(p.x(), p.y(), kWallCellM), p.z());
  }
  std::sort(zs.begin(), zs.end());
  struct Column {
    std::uint64_t key;
    double lo, hi;
    std::size_t count;
  };
  std::vector<Column> columns;
  for (std::size_t i = 0; i < zs.size();) {
    std::size_t j = i;
    while (j < zs.size() && zs[j].first == zs[i].first) ++j;
    columns.push_back({zs[i].first, zs[i].second, zs[j - 1].second, j - i});
    i = j;
  }
  auto range_bin = [](std::uint64_t key) {
    const double x = (static_cast<double>(key >> 32) - 2147483648.0 + 0.5) * kWallCellM;
    const double y = (static_cast<double>(key & 0xffffffffu) - 2147483648.0 + 0.5) * kWallCellM;
    return static_cast<std::size_t>(std::hypot(x, y) / kEnvelopeBinM);
  };
  std::size_t bins = 0;
  for (const Column& c : columns) bins = std::max(bins, range_bin(c.key) + 1);
  std::vector<double> top(bins, -std::numeric_limits<double>::infinity());
  std::vector<double> bottom(bins, std::numeric_limits<double>::infinity());
  std::vector<std::size_t> most(bins, 0);
  for (const Column& c : columns) {
    const std::size_t b = range_bin(c.key);
    top[b] = std::max(top[b], c.hi);
    bottom[b] = std::min(bottom[b], c.lo);
    most[b] = std::max(most[b], c.count);
  }
  for (std::size_t b = 1; b < bins; ++b) {
    top[b] = std::max(top[b], top[b - 1]);
    bottom[b] = std::min(bottom[b], bottom[b - 1]);
  }
  for (std::size_t b = bins - 1; b-- > 0;) most[b] = std::max(most[b], most[b + 1]);
  std::vector<std::uint64_t> walls;
  for (const Column& c : columns) {
    const std::size_t b = range_bin(c.key);
    if (c.hi >= top[b] - margin && c.lo <= bottom[b] + margin &&
        c.hi - c.lo >= kMinColumnSpanShare * (top[b] - bottom[b]) &&
        static_cast<double>(c.count) >= kMinColumnCountShare * static_cast<double>(most[b])) {
      walls.push_back(c.key);
    }
  }
  return walls;  // sorted: columns are in key order
}

std::vector<double> ZSamples(const std::vector<Eigen::Vector3d>& pts, double lo, double hi) {
  std::vector<double> z;
  for (const auto& p : pts) {
    if (p.z() >= lo && p.z() < hi) z.push_back(p.z());
  }
  if (z.size() <= kMaxZSamples) return z;
  std::vector<double> out;
  for (std::size_t i = 0; i < kMaxZSamples; ++i) out.push_back(z[i * z.size() / kMaxZSamples]);
  return out;
}

}  // namespace

core::Result<PreprocessedCloud> PreprocessCloud(const Cloud& cloud, const graph::Floor& floor,
                                                const AlignOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  PreprocessedCloud out;
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(cloud.points.size());
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const Eigen::Vector3d& p = cloud.points[i];
    if (!p.allFinite()) continue;
    if (p.cwiseAbs().maxCoeff() > kMaxAbsCoordinate) {
      return core::BadInput("cloud point " + std::to_string(i) + " (" + core::FormatNumber(p.x()) +
                            ", " + core::FormatNumber(p.y()) + ", " + core::FormatNumber(p.z()) +
                            "): coordinate beyond 1e+06 m");
    }
    pts.push_back(p);
  }
  out.points_input = pts.size();
  if (pts.empty()) {
    return core::BadInput(cloud.points.empty() ? "empty cloud" : "no finite points in the cloud");
  }
  const Planes planes = DetectPlanes(pts);
  out.has_floor = planes.has_floor;
  out.has_ceiling = planes.has_ceiling;
  out.floor_z_m = planes.floor_z;
  out.ceiling_z_m = planes.ceiling_z;
  if (planes.has_floor) out.floor_z_samples = ZSamples(pts, planes.floor_lo, planes.floor_hi);
  if (planes.has_ceiling) {
    out.ceiling_z_samples = ZSamples(pts, planes.ceiling_lo, planes.ceiling_hi);
  }

  // Height band. In xyz-yaw the cloud's z offset is unknown: measure from its floor plane.
  std::vector<Vec2> band;
  band.reserve(pts.size());
  if (options.band_half_m.has_value()) {
    double z0 = floor.elevation_m;
    if (options.mode == AlignMode::kXyzYaw) {
      // The cloud's z offset is unknown: its floor plane, else its ceiling plane, else the
      // cloud's origin is the sensor at the floor's flight height.
      if (planes.has_floor) {
        z0 = planes.floor_z;
      } else if (planes.has_ceiling) {
        z0 = planes.ceiling_z - floor.ceiling_m;
      } else {
        z0 = -floor.flight_height_m;
      }
      out.band_floor_z_m = z0;
    }
    const double lo = z0 + floor.flight_height_m - *options.band_half_m;
    const double hi = z0 + floor.flight_height_m + *options.band_half_m;
    std::vector<Eigen::Vector3d> in_band;
    for (const auto& p : pts) {
      if (p.z() >= lo && p.z() <= hi) in_band.push_back(p);
    }
    for (const auto& p : in_band) band.emplace_back(p.x(), p.y());
    out.points_in_band = band.size();
    double zmin = std::numeric_limits<double>::infinity();
    double zmax = -zmin;
    for (const auto& p : pts) {
      zmin = std::min(zmin, p.z());
      zmax = std::max(zmax, p.z());
    }
    if (options.wall_column_margin_m > 0.0 && zmax - zmin > kMinVerticalExtent &&
        !in_band.empty()) {
      const std::vector<std::uint64_t> walls =
          WallColumns(pts, planes, options.wall_column_margin_m);
      std::vector<Vec2> on_walls;
      for (const auto& p : in_band) {
        if (std::binary_search(walls.begin(), walls.end(), CellKey(p.x(), p.y(), kWallCellM))) {
          on_walls.emplace_back(p.x(), p.y());
        }
      }
      if (on_walls.size() >= kMinWallColumnPoints &&
          static_cast<double>(on_walls.size()) >=
              kMinWallColumnShare * static_cast<double>(in_band.size())) {
        out.points_on_wall_columns = on_walls.size();
        band = std::move(on_walls);
      }
    }
    if (band.empty()) {
      return core::BadInput("no cloud points in the height band z = [" + core::FormatNumber(lo) +
                            ", " + core::FormatNumber(hi) + "] m (the cloud spans z = [" +
                            core::FormatNumber(zmin) + ", " + core::FormatNumber(zmax) + "] m)");
    }
  } else {
    for (const auto& p : pts) band.emplace_back(p.x(), p.y());
    out.points_in_band = band.size();
  }

  // 2D voxel grid: centroids per cell, cells in key order, points summed in input order.
  const double v = options.voxel_m;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keys(band.size());
  constexpr std::int64_t kSpan = std::int64_t{1} << 31;
  // |x| / v < 2^31 holds (|x| <= 1e6 m, voxel_m >= 1e-3 m): the key fits 64 unsigned bits.
  auto key_of = [&](std::int64_t kx, std::int64_t ky) {
    return static_cast<std::uint64_t>(kx + kSpan) * static_cast<std::uint64_t>(2 * kSpan) +
           static_cast<std::uint64_t>(ky + kSpan);
  };
  for (std::size_t i = 0; i < band.size(); ++i) {
    const auto kx = static_cast<std::int64_t>(std::floor(band[i].x() / v));
    const auto ky = static_cast<std::int64_t>(std::floor(band[i].y() / v));
    keys[i] = {key_of(kx, ky), static_cast<std::uint32_t>(i)};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<std::uint64_t> voxel_keys;
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    Vec2 sum = Vec2::Zero();
    while (j < keys.size() && keys[j].first == keys[i].first) sum += band[keys[j++].second];
    out.points.push_back(sum / static_cast<double>(j - i));
    voxel_keys.push_back(keys[i].first);
    i = j;
  }

  // Normals: PCA of the voxel centroids within 3 voxels (a disc: a square window would tilt the
  // principal axis of a noisy oblique wall towards the window's diagonal).
  out.normals.assign(out.points.size(), Vec2::Zero());
  const double r2 = 9.0 * v * v;
  for (std::size_t i = 0; i < out.points.size(); ++i) {
    const auto span2 = static_cast<std::uint64_t>(2 * kSpan);
    const std::int64_t kx = static_cast<std::int64_t>(voxel_keys[i] / span2) - kSpan;
    const std::int64_t ky = static_cast<std::int64_t>(voxel_keys[i] % span2) - kSpan;
    const Vec2& c = out.points[i];
    Vec2 mean = Vec2::Zero();
    Eigen::Matrix2d second = Eigen::Matrix2d::Zero();
    int n = 0;
    for (std::int64_t dx = -3; dx <= 3; ++dx) {
      // Keys of one column are contiguous: one range search per dx.
      const auto lo =
          std::lower_bound(voxel_keys.begin(), voxel_keys.end(), key_of(kx + dx, ky - 3));
      for (auto it = lo; it != voxel_keys.end() && *it <= key_of(kx + dx, ky + 3); ++it) {
        const Vec2 q = out.points[static_cast<std::size_t>(it - voxel_keys.begin())] - c;
        if (q.squaredNorm() > r2) continue;
        mean += q;
        second += q * q.transpose();
        ++n;
      }
    }
    if (n < 3) continue;
    mean /= n;
    const Eigen::Matrix2d cov = second / n - mean * mean.transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    const Eigen::Vector2d ev = eig.eigenvalues();
    if (!(ev(1) > 0.0) || ev(0) > 0.3 * ev(1)) continue;  // not a line: corner or clutter
    Vec2 normal = eig.eigenvectors().col(0).normalized();
    if (normal.dot(-out.points[i]) < 0.0) normal = -normal;
    out.normals[i] = normal;
  }
  return out;
}

}  // namespace sketchnav::align
