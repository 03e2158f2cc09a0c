// The wall model: sampled points with normals and a capped distance / nearest-wall field.

#include <algorithm>
#include <cmath>
#include <limits>

#include "sketchnav/align/stages.hpp"
#include "sketchnav/core/format.hpp"
#include "stages_internal.hpp"

namespace sketchnav::align {
namespace {

constexpr double kMaxFieldCells = 16e6;

}  // namespace

double WallModel::Distance(const Vec2& p) const {
  const double fx = (p.x() - origin.x()) / resolution_m;
  const double fy = (p.y() - origin.y()) / resolution_m;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < width && fy < height)) return max_distance_m;
  return distance_m[static_cast<std::size_t>(static_cast<int>(fy)) * width + static_cast<int>(fx)];
}

int WallModel::Nearest(const Vec2& p) const {
  const double fx = (p.x() - origin.x()) / resolution_m;
  const double fy = (p.y() - origin.y()) / resolution_m;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < width && fy < height)) return -1;
  return nearest[static_cast<std::size_t>(static_cast<int>(fy)) * width + static_cast<int>(fx)];
}

core::Result<WallModel> BuildWallModel(const graph::RegionGraph& graph, const std::string& floor_id,
                                       const AlignOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  SKETCHNAV_ASSIGN_OR_RETURN(std::vector<graph::WallSegment> segments,
                             graph::FloorWallSegments(graph, floor_id));
  if (segments.empty()) {
    return core::BadInput("floor '" + floor_id + "': the sketch has no walls to align to");
  }
  const graph::Floor* floor = graph.FindFloor(floor_id);
  SKETCHNAV_CHECK(floor != nullptr);
  WallModel m;
  m.segments = std::move(segments);
  m.elevation_m = floor->elevation_m;
  m.ceiling_m = floor->ceiling_m;
  for (const graph::WallSegment& s : m.segments) {
    m.bounds.Extend(s.a);
    m.bounds.Extend(s.b);
  }
  // Sample points along every segment, both end points included.
  for (std::size_t k = 0; k < m.segments.size(); ++k) {
    const graph::WallSegment& s = m.segments[k];
    const Vec2 d = s.b - s.a;
    const double len = d.norm();
    const Vec2 normal(-d.y() / len, d.x() / len);
    const int n = std::max(1, static_cast<int>(std::ceil(len / options.model_spacing_m)));
    for (int i = 0; i <= n; ++i) {
      m.points.push_back(s.a + d * (static_cast<double>(i) / n));
      m.normals.push_back(normal);
      m.segment_of.push_back(static_cast<int>(k));
    }
  }
  // The field.
  m.resolution_m = options.field_resolution_m;
  m.max_distance_m = options.field_max_distance_m;
  const core::Box2 box = m.bounds.Inflated(m.max_distance_m + m.resolution_m);
  const double wx = std::ceil((box.max.x() - box.min.x()) / m.resolution_m);
  const double wy = std::ceil((box.max.y() - box.min.y()) / m.resolution_m);
  if (wx * wy > kMaxFieldCells) {
    return core::BadInput("floor '" + floor_id + "': distance field of " + core::FormatNumber(wx) +
                          " x " + core::FormatNumber(wy) +
                          " cells exceeds 16 million; raise field_resolution_m (now " +
                          core::FormatNumber(m.resolution_m) + ")");
  }
  m.origin = box.min;
  m.width = static_cast<int>(wx);
  m.height = static_cast<int>(wy);
  const std::size_t cells = static_cast<std::size_t>(m.width) * m.height;
  m.distance_m.assign(cells, static_cast<float>(m.max_distance_m));
  m.nearest.assign(cells, -1);
  std::vector<double> best(cells, m.max_distance_m);
  // Each segment updates only the cells within max_distance_m of it: O(wall length x range).
  for (std::size_t k = 0; k < m.segments.size(); ++k) {
    const graph::WallSegment& s = m.segments[k];
    core::Box2 sb;
    sb.Extend(s.a);
    sb.Extend(s.b);
    sb = sb.Inflated(m.max_distance_m);
    const int i0 = std::max(0, static_cast<int>((sb.min.x() - m.origin.x()) / m.resolution_m));
    const int j0 = std::max(0, static_cast<int>((sb.min.y() - m.origin.y()) / m.resolution_m));
    const int i1 =
        std::min(m.width - 1, static_cast<int>((sb.max.x() - m.origin.x()) / m.resolution_m));
    const int j1 =
        std::min(m.height - 1, static_cast<int>((sb.max.y() - m.origin.y()) / m.resolution_m));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const Vec2 c = m.origin + Vec2(i + 0.5, j + 0.5) * m.resolution_m;
        const double d = core::PointSegmentDistance(c, s.a, s.b);
        const std::size_t idx = static_cast<std::size_t>(j) * m.width + i;
        if (d < best[idx]) {  // strict: ties keep the lower segment index
          best[idx] = d;
          m.nearest[idx] = static_cast<int>(k);
        }
      }
    }
  }
  for (std::size_t i = 0; i < cells; ++i) m.distance_m[i] = static_cast<float>(best[i]);
  m.icp_target = internal::BuildIcpTarget(m);
  return m;
}

FitScore ScoreEstimate(const WallModel& model, const std::vector<Vec2>& points_cloud,
                       const AlignmentEstimate& estimate, const AlignOptions& options) {
  FitScore score;
  if (points_cloud.empty()) return score;
  const Eigen::Matrix2d sr = estimate.scale * Eigen::Rotation2Dd(estimate.yaw_rad).matrix();
  const Vec2 t(estimate.x_m, estimate.y_m);
  std::size_t inliers = 0;
  double sum_sq = 0.0;
  double smooth = 0.0;
  for (const Vec2& p : points_cloud) {
    const Vec2 q = sr * p + t;
    const int k = model.Nearest(q);
    if (k < 0) continue;
    const graph::WallSegment& s = model.segments[static_cast<std::size_t>(k)];
    const double d = core::PointSegmentDistance(q, s.a, s.b);
    if (d <= options.inlier_dist_m) {
      ++inliers;
      sum_sq += d * d;
      smooth += 1.0 - (d * d) / (options.inlier_dist_m * options.inlier_dist_m);
    }
  }
  score.fitness = static_cast<double>(inliers) / static_cast<double>(points_cloud.size());
  score.inlier_rmse_m = inliers > 0 ? std::sqrt(sum_sq / static_cast<double>(inliers)) : 0.0;
  score.score = smooth / static_cast<double>(points_cloud.size());
  return score;
}

std::vector<Vec2> Subsample(const std::vector<Vec2>& points, int max_points) {
  if (max_points <= 0 || points.size() <= static_cast<std::size_t>(max_points)) return points;
  const std::size_t n = points.size();
  const std::size_t m = static_cast<std::size_t>(max_points);
  std::vector<Vec2> out;
  out.reserve(m);
  // Evenly spaced indices floor(i * n / m): exactly m points spread over the whole scan.
  for (std::size_t i = 0; i < m; ++i) out.push_back(points[i * n / m]);
  return out;
}

}  // namespace sketchnav::align
