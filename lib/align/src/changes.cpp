// The one translation unit of the changes detector; PCL (Euclidean clustering) stays here.
#include "sketchnav/align/changes.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <utility>

#include "sketchnav/core/format.hpp"
#include "sketchnav/core/numeric.hpp"
#include "sketchnav/graph/io.hpp"
#include "sketchnav/graph/query.hpp"

namespace sketchnav::align {

using core::Json;
using core::Result;
using core::Status;
using core::Vec2;

Cloud SelectBand(const Cloud& cloud, const graph::Floor& floor,
                 const std::optional<double>& band_half_m) {
  if (!band_half_m) return cloud;
  Cloud out;
  const double lo = floor.flight_height_m - *band_half_m;
  const double hi = floor.flight_height_m + *band_half_m;
  for (const Eigen::Vector3d& p : cloud.points) {
    const double h = p.z() - floor.elevation_m;
    if (h >= lo && h <= hi) out.points.push_back(p);
  }
  return out;
}

Cloud TransformCloud(const Cloud& cloud, const Eigen::Matrix4d& T_sketch_cloud) {
  Cloud out;
  out.points.reserve(cloud.points.size());
  const Eigen::Matrix3d A = T_sketch_cloud.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = T_sketch_cloud.topRightCorner<3, 1>();
  for (const Eigen::Vector3d& p : cloud.points) out.points.push_back(A * p + t);
  return out;
}

double DistanceToWalls(const Vec2& p, const std::vector<graph::WallSegment>& walls) {
  double best = std::numeric_limits<double>::infinity();
  for (const graph::WallSegment& w : walls) {
    best = std::min(best, core::PointSegmentDistance(p, w.a, w.b));
  }
  return best;
}

namespace {

// A uniform grid over the walls' bounding box; each cell lists the walls whose bounding box,
// grown by the query radius, touches it. "Is a wall within r of p" then tests only the walls of
// p's cell: the same answer as testing every wall, in O(walls near p).
class WallBuckets {
 public:
  WallBuckets(const std::vector<graph::WallSegment>& walls, double radius_m)
      : walls_(walls), radius_m_(radius_m) {
    if (walls.empty()) return;
    core::Box2 box;
    for (const graph::WallSegment& w : walls) {
      box.Extend(w.a);
      box.Extend(w.b);
    }
    // At most ~1024 cells a side whatever the building's extent.
    const double extent = std::max(box.max.x() - box.min.x(), box.max.y() - box.min.y());
    cell_m_ = std::max({0.5, 2.0 * radius_m, extent / 1024.0});
    origin_ = box.min - Vec2::Constant(radius_m + cell_m_);
    nx_ = static_cast<int>(std::ceil((box.max.x() - origin_.x() + radius_m + cell_m_) / cell_m_));
    ny_ = static_cast<int>(std::ceil((box.max.y() - origin_.y() + radius_m + cell_m_) / cell_m_));
    cells_.resize(static_cast<size_t>(nx_) * static_cast<size_t>(ny_));
    for (size_t k = 0; k < walls.size(); ++k) {
      const Vec2 lo = walls[k].a.cwiseMin(walls[k].b) - Vec2::Constant(radius_m);
      const Vec2 hi = walls[k].a.cwiseMax(walls[k].b) + Vec2::Constant(radius_m);
      for (int j = CellY(lo.y()); j <= CellY(hi.y()); ++j) {
        for (int i = CellX(lo.x()); i <= CellX(hi.x()); ++i) {
          cells_[static_cast<size_t>(j) * nx_ + i].push_back(static_cast<int>(k));
        }
      }
    }
  }

  // True when a wall lies within radius_m of p (the radius given at construction).
  bool AnyWithin(const Vec2& p) const {
    for (int k : CellOf(p)) {
      if (core::PointSegmentDistance(p, walls_[k].a, walls_[k].b) <= radius_m_) return true;
    }
    return false;
  }

  // Index of the wall nearest to p if it lies within radius_m, else -1; also -1 when two walls
  // are equally near (a point exactly at a junction belongs to neither).
  int UniqueNearest(const Vec2& p) const {
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    bool tie = false;
    for (int k : CellOf(p)) {
      const double d = core::PointSegmentDistance(p, walls_[k].a, walls_[k].b);
      if (d > radius_m_) continue;
      if (d < best_d) {
        best = k;
        best_d = d;
        tie = false;
      } else if (d == best_d) {
        tie = true;
      }
    }
    return tie ? -1 : best;
  }

 private:
  // The walls listed for p's cell; none beyond every wall.
  const std::vector<int>& CellOf(const Vec2& p) const {
    static const std::vector<int> kNone;
    if (cells_.empty()) return kNone;
    const double fx = (p.x() - origin_.x()) / cell_m_;
    const double fy = (p.y() - origin_.y()) / cell_m_;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < nx_ && fy < ny_)) return kNone;
    return cells_[static_cast<size_t>(fy) * nx_ + static_cast<size_t>(fx)];
  }

  int CellX(double x) const {
    return core::SaturatingCast((x - origin_.x()) / cell_m_, 0, nx_ - 1);
  }
  int CellY(double y) const {
    return core::SaturatingCast((y - origin_.y()) / cell_m_, 0, ny_ - 1);
  }

  const std::vector<graph::WallSegment>& walls_;
  double radius_m_ = 0.0;
  double cell_m_ = 1.0;
  Vec2 origin_ = Vec2::Zero();
  int nx_ = 0;
  int ny_ = 0;
  std::vector<std::vector<int>> cells_;
};

}  // namespace

std::vector<bool> InlierFlags(const std::vector<Eigen::Vector3d>& points,
                              const std::vector<graph::WallSegment>& walls, double inlier_dist_m) {
  const WallBuckets buckets(walls, inlier_dist_m);
  std::vector<bool> flags(points.size());
  for (size_t i = 0; i < points.size(); ++i) flags[i] = buckets.AnyWithin(points[i].head<2>());
  return flags;
}

namespace {

Status Positive(const char* name, double v) {
  if (v > 0.0 && std::isfinite(v)) return Status::Ok();
  return core::UsageError(std::string(name) + " = " + core::FormatNumber(v) +
                          ": must be > 0 and finite");
}

// A length that sets a step of the analysis (its cost grows as 1 / v).
Status AtLeast(const char* name, double v, double min) {
  if (v >= min && std::isfinite(v)) return Status::Ok();
  return core::UsageError(
      core::FieldMessage(name, v, "must be >= " + core::FormatNumber(min) + " and finite"));
}

// Wall pieces per wall and bins per portal at most: a wall or an opening longer than that many
// steps (kilometres) is cut into longer ones, so that the work stays bounded.
constexpr int kMaxWallPieces = 1 << 16;
constexpr int kMaxPortalBins = 1 << 16;

}  // namespace

Status ChangeOptions::Validate() const {
  SKETCHNAV_RETURN_IF_ERROR(Positive("wall_clearance_m", wall_clearance_m));
  SKETCHNAV_RETURN_IF_ERROR(Positive("cluster_tolerance_m", cluster_tolerance_m));
  if (min_cluster_points < 1) {
    return core::UsageError("min_cluster_points = " + std::to_string(min_cluster_points) +
                            ": must be >= 1");
  }
  SKETCHNAV_RETURN_IF_ERROR(AtLeast("wall_piece_m", wall_piece_m, 0.01));
  SKETCHNAV_RETURN_IF_ERROR(AtLeast("wall_support_m", wall_support_m, 0.01));
  if (min_rays_through < 1) {
    return core::UsageError("min_rays_through = " + std::to_string(min_rays_through) +
                            ": must be >= 1");
  }
  if (!(min_removed_length_m >= 0.0 && std::isfinite(min_removed_length_m))) {
    return core::UsageError("min_removed_length_m = " + core::FormatNumber(min_removed_length_m) +
                            ": must be >= 0 and finite");
  }
  SKETCHNAV_RETURN_IF_ERROR(Positive("portal_band_m", portal_band_m));
  SKETCHNAV_RETURN_IF_ERROR(AtLeast("portal_bin_m", portal_bin_m, 0.001));
  if (!(portal_blocked_fraction > 0.0 && portal_blocked_fraction <= 1.0)) {
    return core::UsageError("portal_blocked_fraction = " +
                            core::FormatNumber(portal_blocked_fraction) + ": must be in (0, 1]");
  }
  if (!(max_see_through > 0.0 && max_see_through <= 1.0)) {
    return core::UsageError(core::FieldMessage("max_see_through", max_see_through,
                                               "must be in (0, 1]"));
  }
  return Status::Ok();
}

namespace {

// Position along a->b (m, unclamped) and distance from the segment of p.
struct Projection {
  double u = 0.0;
  double dist = 0.0;
};
Projection Project(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double len = d.norm();
  Projection pr;
  pr.u = len > 0.0 ? (p - a).dot(d) / len : 0.0;
  pr.dist = core::PointSegmentDistance(p, a, b);
  return pr;
}

// Clusters of `points` (indices into it) by PCL Euclidean clustering, each sorted, and sorted by
// their smallest index: PCL returns them by size with kd-tree-dependent ties, which must not
// reach an output.
std::vector<std::vector<int>> Clusters(const std::vector<Eigen::Vector3d>& points,
                                       const ChangeOptions& options) {
  std::vector<std::vector<int>> out;
  if (points.size() < static_cast<size_t>(options.min_cluster_points)) return out;
  pcl::PointCloud<pcl::PointXYZ>::Ptr pc(new pcl::PointCloud<pcl::PointXYZ>);
  pc->reserve(points.size());
  for (const Eigen::Vector3d& p : points) {
    pc->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                static_cast<float>(p.z())));
  }
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(pc);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(options.cluster_tolerance_m);
  ec.setMinClusterSize(options.min_cluster_points);
  ec.setMaxClusterSize(std::numeric_limits<int>::max());
  ec.setSearchMethod(tree);
  ec.setInputCloud(pc);
  std::vector<pcl::PointIndices> found;
  ec.extract(found);
  for (const pcl::PointIndices& c : found) {
    std::vector<int> idx(c.indices.begin(), c.indices.end());
    std::sort(idx.begin(), idx.end());
    out.push_back(std::move(idx));
  }
  std::sort(out.begin(), out.end(),
            [](const std::vector<int>& a, const std::vector<int>& b) { return a.front() < b.front(); });
  return out;
}

}  // namespace

Result<ChangeReport> DetectChanges(const graph::RegionGraph& graph, const std::string& floor_id,
                                   const std::vector<graph::WallSegment>& walls,
                                   const Cloud& cloud_sketch, const Vec2& scan_origin_m,
                                   const ChangeOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  if (graph.FindFloor(floor_id) == nullptr) {
    return core::BadInput("floor \"" + floor_id + "\" does not exist");
  }
  // Points with a non-finite coordinate are not analysed (Align does not use them either); the
  // indices reported (Obstacle::first_index) stay those of cloud_sketch.
  const std::vector<Eigen::Vector3d>& given = cloud_sketch.points;
  const bool all_finite = std::all_of(given.begin(), given.end(),
                                      [](const Eigen::Vector3d& p) { return p.allFinite(); });
  std::vector<Eigen::Vector3d> finite;
  std::vector<size_t> source;  // index in `given` of each finite point (only when some are not)
  if (!all_finite) {
    for (size_t i = 0; i < given.size(); ++i) {
      if (!given[i].allFinite()) continue;
      finite.push_back(given[i]);
      source.push_back(i);
    }
  }
  const std::vector<Eigen::Vector3d>& pts = all_finite ? given : finite;
  auto given_index = [&](size_t i) { return all_finite ? i : source[i]; };
  ChangeReport report;
  report.points_analysed = pts.size();
  report.scan_origin_m = scan_origin_m;

  // Every point by its bearing from the scan origin (for the ray tests below).
  std::vector<std::pair<double, int>> by_bearing;
  by_bearing.reserve(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    const Vec2 d = pts[i].head<2>() - scan_origin_m;
    by_bearing.push_back({std::atan2(d.y(), d.x()), static_cast<int>(i)});
  }
  std::sort(by_bearing.begin(), by_bearing.end());
  // The points whose bearing lies in [lo, hi] (radians, lo <= hi, hi - lo < 2 pi; either end
  // may be beyond +-pi), by `visit(index)`.
  auto for_bearings = [&](double lo, double hi, const auto& visit) {
    auto run = [&](double a, double b) {
      auto it = std::lower_bound(by_bearing.begin(), by_bearing.end(), std::make_pair(a, -1));
      for (; it != by_bearing.end() && it->first <= b; ++it) visit(static_cast<size_t>(it->second));
    };
    if (lo < -M_PI) {
      run(-M_PI, hi);
      run(lo + 2.0 * M_PI, M_PI);
    } else if (hi > M_PI) {
      run(lo, M_PI);
      run(-M_PI, hi - 2.0 * M_PI);
    } else {
      run(lo, hi);
    }
  };
  // The points whose ray from the scan origin crosses segment a-b and that end more than
  // `band_m` beyond it (a ray ending on the segment itself, by noise, a small pose error or
  // grazing incidence, crosses its line without seeing through it), by `visit(index)`. Only
  // points whose bearing lies in the segment's angular interval can: [lo, lo + |span|] (less
  // than pi: the origin is off the segment), widened a little so that rounding never drops a
  // crossing point; the crossing itself is then tested exactly.
  auto for_rays_through = [&](const Vec2& a, const Vec2& b, double band_m, const auto& visit) {
    const Vec2 o = scan_origin_m;
    const double ta = std::atan2(a.y() - o.y(), a.x() - o.x());
    const double span = core::WrapAngle(std::atan2(b.y() - o.y(), b.x() - o.x()) - ta);
    const double lo = (span >= 0.0 ? ta : ta + span) - 1e-9;
    for_bearings(lo, lo + std::abs(span) + 2e-9, [&](size_t i) {
      const Vec2 q = pts[i].head<2>();
      if (core::SegmentsIntersect(o, q, a, b) && core::PointSegmentDistance(q, a, b) > band_m) {
        visit(i);
      }
    });
  };
  // Blocked portals; points in a portal opening are explained by it, not obstacles.
  std::vector<bool> in_portal(pts.size(), false);
  for (const graph::Portal& portal : graph.portals) {
    if (graph::IsVertical(portal.kind)) continue;
    if (std::find(portal.floors.begin(), portal.floors.end(), floor_id) == portal.floors.end()) {
      continue;
    }
    const double len = (portal.p1 - portal.p0).norm();
    const double bin_m = std::max(options.portal_bin_m, len / kMaxPortalBins);
    const int bins = core::SaturatingCast(std::ceil(len / bin_m), 1, kMaxPortalBins);
    auto bin_of = [&](double u) {
      return core::SaturatingCast(u / bin_m, size_t{0}, static_cast<size_t>(bins - 1));
    };
    std::vector<int> stopped(static_cast<size_t>(bins), 0);
    size_t near = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
      const Projection pr = Project(pts[i].head<2>(), portal.p0, portal.p1);
      // Written to be false for NaN (a point so far away that the projection overflowed).
      if (!(pr.dist <= options.portal_band_m && pr.u >= 0.0 && pr.u <= len)) continue;
      in_portal[i] = true;
      ++near;
      ++stopped[bin_of(pr.u)];
    }
    // One scan from its origin: a bin is covered only when more returns stop in it than rays pass
    // through it (cross the opening there and end beyond the band). A closed door stops every ray
    // that reaches it; the few spurious returns in mid-air among the many rays through an open
    // one (dust, rotor wash, mixed pixels at a jamb, a 3D sensor's outliers) do not close it.
    std::vector<int> passed(static_cast<size_t>(bins), 0);
    if (options.single_scan &&
        core::PointSegmentDistance(scan_origin_m, portal.p0, portal.p1) > options.portal_band_m) {
      const Vec2 o = scan_origin_m;
      const Vec2 s_dir = portal.p1 - portal.p0;
      auto cross = [](const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); };
      for_rays_through(portal.p0, portal.p1, options.portal_band_m, [&](size_t i) {
        const Vec2 q = pts[i].head<2>();
        const double denom = cross(s_dir, q - o);
        if (denom == 0.0) return;  // along the opening: crosses no bin
        ++passed[bin_of(cross(o - portal.p0, q - o) / denom * len)];
      });
    }
    int covered = 0;
    for (int k = 0; k < bins; ++k) {
      covered += stopped[static_cast<size_t>(k)] > passed[static_cast<size_t>(k)] ? 1 : 0;
    }
    const double fraction = static_cast<double>(covered) / bins;
    if (near > 0 && fraction >= options.portal_blocked_fraction) {
      report.blocked_portals.push_back(BlockedPortal{portal.id, fraction, near});
    }
  }

  // How much of what lies around a point's ray the point hides: among the returns whose bearing
  // is within a few centimetres (laterally, at the point's range; at most 5 deg) of the point's
  // and whose height is within the clustering distance of it, the share farther from the origin
  // than the point by more than the clustering distance. A point on a real object is the first
  // return of its neighbours' rays too (share ~0; ~0.5 at the object's silhouette); a spurious
  // return in mid-air lets its neighbours' rays pass (share ~1).
  constexpr double kNeighbourhoodM = 0.05;
  constexpr double kMaxWindowRad = 5.0 * M_PI / 180.0;
  auto see_through_at = [&](const Eigen::Vector3d& p) {
    const Vec2 d = p.head<2>() - scan_origin_m;
    const double range = d.norm();
    if (!(range > 0.0)) return 0.0;
    const double bearing = std::atan2(d.y(), d.x());
    const double w = std::min(kMaxWindowRad, std::atan2(kNeighbourhoodM, range));
    const double tol = options.cluster_tolerance_m;
    size_t around = 0, beyond = 0;
    for_bearings(bearing - w, bearing + w, [&](size_t i) {
      const Eigen::Vector3d& q = pts[i];
      if (std::abs(q.z() - p.z()) > tol) return;
      ++around;
      if ((q.head<2>() - scan_origin_m).norm() > range + tol) ++beyond;
    });
    return around == 0 ? 0.0 : static_cast<double>(beyond) / static_cast<double>(around);
  };

  // Obstacles: free-space points far from every wall, clustered; in a single scan, only the
  // clusters that hide what is behind them.
  const graph::GraphIndex index(graph);
  const WallBuckets near_wall(walls, options.wall_clearance_m);
  std::vector<Eigen::Vector3d> free_pts;
  std::vector<size_t> free_src;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (in_portal[i]) continue;
    const Vec2 p = pts[i].head<2>();
    if (index.RegionAt(p, floor_id) == nullptr) continue;
    if (near_wall.AnyWithin(p)) continue;
    free_pts.push_back(pts[i]);
    free_src.push_back(i);
  }
  report.points_free = free_pts.size();
  for (const std::vector<int>& c : Clusters(free_pts, options)) {
    Obstacle o;
    o.points = c.size();
    if (options.single_scan) {
      double sum = 0.0;
      for (int k : c) sum += see_through_at(free_pts[static_cast<size_t>(k)]);
      o.see_through = sum / static_cast<double>(c.size());
      if (o.see_through > options.max_see_through) continue;
    }
    o.min_m = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    o.max_m = -o.min_m;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (int k : c) {
      const Eigen::Vector3d& p = free_pts[static_cast<size_t>(k)];
      o.min_m = o.min_m.cwiseMin(p);
      o.max_m = o.max_m.cwiseMax(p);
      sum += p.head<2>();
    }
    o.centroid_m = sum / static_cast<double>(c.size());
    const graph::Region* r = index.RegionAt(o.centroid_m, floor_id);
    o.region = r == nullptr ? "" : r->id;
    o.first_index = given_index(free_src[static_cast<size_t>(c.front())]);
    report.obstacles.push_back(o);
  }

  // Removed walls: pieces without support that rays from the scan origin passed through.
  // Support: a point within wall_support_m of the piece whose nearest wall is the piece's own
  // (points bucketed by cell). A point on a standing wall that meets the piece (a cross wall, the
  // outer wall at its end) is that wall's evidence, not the piece's: otherwise a removed wall
  // keeps its end pieces wherever it met a standing one, and a short one (a closet's, a
  // partition between two cross walls) is never reported. Rays: for_rays_through the piece,
  // ending beyond the support band.
  const double support = options.wall_support_m;
  const WallBuckets owners(walls, support);
  std::vector<int> owner(pts.size());
  std::map<std::pair<std::int64_t, std::int64_t>, std::vector<int>> point_cells;
  // Cells of the sketch frame, whose coordinates have no bound (a valid graph may lie 1e12 m
  // from its origin): 64-bit and saturated.
  auto cell_of = [&](double v) { return core::SaturatingFloor(v / support); };
  for (size_t i = 0; i < pts.size(); ++i) {
    owner[i] = owners.UniqueNearest(pts[i].head<2>());
    if (owner[i] < 0) continue;
    point_cells[{cell_of(pts[i].x()), cell_of(pts[i].y())}].push_back(static_cast<int>(i));
  }
  auto supported_piece = [&](const Vec2& pa, const Vec2& pb, size_t wall) {
    const Vec2 lo = pa.cwiseMin(pb);
    const Vec2 hi = pa.cwiseMax(pb);
    for (std::int64_t cy = cell_of(lo.y() - support); cy <= cell_of(hi.y() + support); ++cy) {
      for (std::int64_t cx = cell_of(lo.x() - support); cx <= cell_of(hi.x() + support); ++cx) {
        const auto it = point_cells.find({cx, cy});
        if (it == point_cells.end()) continue;
        for (int k : it->second) {
          if (owner[static_cast<size_t>(k)] == static_cast<int>(wall) &&
              core::PointSegmentDistance(pts[k].head<2>(), pa, pb) <= support) {
            return true;
          }
        }
      }
    }
    return false;
  };
  auto rays_through = [&](const Vec2& pa, const Vec2& pb) {
    size_t rays = 0;
    for_rays_through(pa, pb, support, [&](size_t) { ++rays; });
    return rays;
  };
  for (size_t w = 0; options.single_scan && w < walls.size(); ++w) {
    const Vec2 a = walls[w].a;
    const Vec2 b = walls[w].b;
    const double len = (b - a).norm();
    const int pieces =
        core::SaturatingCast(std::round(len / options.wall_piece_m), 1, kMaxWallPieces);
    bool open = false;
    RemovedWall run;
    auto close = [&]() {
      if (open && run.length_m >= options.min_removed_length_m) report.removed_walls.push_back(run);
      open = false;
    };
    for (int k = 0; k < pieces; ++k) {
      const Vec2 pa = a + (b - a) * (static_cast<double>(k) / pieces);
      const Vec2 pb = a + (b - a) * (static_cast<double>(k + 1) / pieces);
      bool removed = false;
      size_t rays = 0;
      if (core::PointSegmentDistance(scan_origin_m, pa, pb) > support &&
          !supported_piece(pa, pb, w)) {
        rays = rays_through(pa, pb);
        removed = rays >= static_cast<size_t>(options.min_rays_through);
      }
      if (!removed) {
        close();
        continue;
      }
      if (!open) {
        run = RemovedWall{pa, pb, 0.0, w, 0};
        open = true;
      }
      run.b = pb;
      run.length_m = (run.b - run.a).norm();
      run.rays_through += rays;
    }
    close();
  }
  return report;
}

namespace {

using graph::RoundMetres;

Json P2(const Vec2& p) { return Json::array({RoundMetres(p.x()), RoundMetres(p.y())}); }
Json P3(const Eigen::Vector3d& p) {
  return Json::array({RoundMetres(p.x()), RoundMetres(p.y()), RoundMetres(p.z())});
}

}  // namespace

Json ChangesToJson(const ChangeReport& report, const SourceFile& graph_file,
                   const SourceFile& cloud_file, const std::string& floor_id,
                   const ChangeOptions& options) {
  Json j;
  j["format"] = "sketchnav.changes";
  j["version"] = 1;
  j["graph"] = Json{{"file", graph_file.file}, {"sha256", graph_file.sha256}};
  j["cloud"] = Json{{"file", cloud_file.file}, {"sha256", cloud_file.sha256}};
  j["floor"] = floor_id;
  j["options"] = Json{{"wall_clearance_m", RoundMetres(options.wall_clearance_m)},
                      {"cluster_tolerance_m", RoundMetres(options.cluster_tolerance_m)},
                      {"min_cluster_points", options.min_cluster_points},
                      {"wall_piece_m", RoundMetres(options.wall_piece_m)},
                      {"wall_support_m", RoundMetres(options.wall_support_m)},
                      {"min_rays_through", options.min_rays_through},
                      {"min_removed_length_m", RoundMetres(options.min_removed_length_m)},
                      {"portal_band_m", RoundMetres(options.portal_band_m)},
                      {"portal_bin_m", RoundMetres(options.portal_bin_m)},
                      {"portal_blocked_fraction", RoundMetres(options.portal_blocked_fraction)},
                      {"single_scan", options.single_scan},
                      {"max_see_through", RoundMetres(options.max_see_through)}};
  j["points_analysed"] = report.points_analysed;
  j["points_free"] = report.points_free;
  j["scan_origin_m"] = P2(report.scan_origin_m);
  Json obstacles = Json::array();
  for (size_t i = 0; i < report.obstacles.size(); ++i) {
    const Obstacle& o = report.obstacles[i];
    obstacles.push_back(
        Json{{"id", "o" + std::to_string(i + 1)},
             {"points", o.points},
             {"region", o.region.empty() ? Json() : Json(o.region)},
             {"centroid_m", P2(o.centroid_m)},
             {"box2_m", Json{{"min", P2(o.min_m.head<2>())}, {"max", P2(o.max_m.head<2>())}}},
             {"box3_m", Json{{"min", P3(o.min_m)}, {"max", P3(o.max_m)}}},
             {"see_through", RoundMetres(o.see_through)}});
  }
  j["obstacles"] = obstacles;
  Json removed = Json::array();
  for (const RemovedWall& w : report.removed_walls) {
    removed.push_back(Json{{"a", P2(w.a)},
                           {"b", P2(w.b)},
                           {"length_m", RoundMetres(w.length_m)},
                           {"rays_through", w.rays_through}});
  }
  j["removed_walls"] = removed;
  Json blocked = Json::array();
  for (const BlockedPortal& b : report.blocked_portals) {
    blocked.push_back(Json{{"portal", b.portal},
                           {"covered_fraction", RoundMetres(b.covered_fraction)},
                           {"points", b.points}});
  }
  j["blocked_portals"] = blocked;
  return j;
}

}  // namespace sketchnav::align
