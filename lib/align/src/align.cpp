// Align(): validation, the stage pipeline, scoring, deduplication, ambiguity and degeneracy.

#include "sketchnav/align/align.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <tuple>

#include "sketchnav/core/format.hpp"
#include "stages.hpp"
#include "stages_internal.hpp"

namespace sketchnav::align {
namespace internal {

std::string FieldMessage(const std::string& field, double value, const std::string& rule) {
  return field + " = " + core::FormatNumber(value) + ": " + rule;
}

}  // namespace internal

namespace {

using internal::FieldMessage;

bool Positive(double v) { return v > 0.0 && std::isfinite(v); }

core::Status Bad(const std::string& field, double value, const std::string& rule) {
  return core::BadInput(FieldMessage(field, value, rule));
}

bool Apart(const AlignmentEstimate& a, const AlignmentEstimate& b, const AlignOptions& options) {
  return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m) > options.ambiguity_min_distance_m ||
         std::abs(core::WrapAngle(a.yaw_rad - b.yaw_rad)) > options.ambiguity_min_angle_rad;
}

struct Candidate {
  AlignmentEstimate estimate;
  double score = 0.0;  // the ranking: FitScore::score, less `sight` when that evidence holds
  double sight = 0.0;  // share of points seen through sketch walls from the cloud's origin
  int index = 0;       // hypothesis order: the tie-breaker
  int icp_iterations = 0;
  int refine_iterations = 0;
  Eigen::Matrix2d translation_information = Eigen::Matrix2d::Zero();
};

// Hypotheses searched when the scan is small relative to the building: a scan that covers a
// k-th of the building's bounding box (by area) can match up to ~k places, so up to
// max_hypotheses * min(4, ceil(sqrt(k))) are kept.
constexpr int kMaxHypothesisFactor = 4;

// Hypotheses refined by Ceres: ranking score after ICP at least this share of the best's.
constexpr double kRefineShare = 0.8;
constexpr double kRefineShareSim2 = 0.5;

// Extra starting scales of the sim2 refinement (besides 1).
constexpr double kSim2StartScales[] = {0.97, 1.03, 0.94, 1.06};

int HypothesesFor(const WallModel& model, const PreprocessedCloud& pre, int max_hypotheses) {
  if (pre.points.empty()) return max_hypotheses;
  core::Box2 scan{pre.points.front(), pre.points.front()};
  for (const Vec2& p : pre.points) {
    scan.min = scan.min.cwiseMin(p);
    scan.max = scan.max.cwiseMax(p);
  }
  const double scan_area = std::max(1.0, (scan.max - scan.min).prod());
  const double building_area = (model.bounds.max - model.bounds.min).prod();
  const double k = std::sqrt(std::max(1.0, building_area / scan_area));
  const int factor = std::clamp(static_cast<int>(std::ceil(k - 1e-9)), 1, kMaxHypothesisFactor);
  return max_hypotheses * factor;
}

// Share of (a subset of) the scan points whose line of sight from the cloud's origin (the
// sensor) crosses a sketch wall more than kSightMarginM before the point: a pose that puts
// points behind walls is contradicted by the scan. Through-door views make wrong poses of a
// scan that covers two rooms visibly wrong; a one-room view gives no such evidence.
constexpr double kSightMarginM = 0.2;
constexpr int kSightPoints = 400;
// The evidence holds only for a cloud taken from its origin (one scan): then the right pose puts
// almost no point behind a wall. When every candidate puts more than this share behind walls,
// the cloud is a merged map or its origin is not the sensor, and the term is left out.
constexpr double kSightSingleScanMax = 0.05;

bool SegmentsCross(const Vec2& p0, const Vec2& p1, const Vec2& q0, const Vec2& q1) {
  auto cross = [](const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); };
  const Vec2 r = p1 - p0;
  const Vec2 s = q1 - q0;
  const double d = cross(r, s);
  if (std::abs(d) < 1e-12) return false;  // parallel: no proper crossing
  const double t = cross(q0 - p0, s) / d;
  const double u = cross(q0 - p0, r) / d;
  return t > 0.0 && t < 1.0 && u >= 0.0 && u <= 1.0;
}

// Whether the line of sight from `origin` to `q` (sketch frame) crosses a sketch wall more than
// kSightMarginM before q; points within 2 kSightMarginM of the origin never do.
bool SeenThroughWall(const WallModel& model, const Vec2& origin, const Vec2& q) {
  const Vec2 d = q - origin;
  const double len = d.norm();
  if (len <= 2.0 * kSightMarginM) return false;
  const Vec2 end = origin + d * ((len - kSightMarginM) / len);
  for (const graph::WallSegment& w : model.segments) {
    if (SegmentsCross(origin, end, w.a, w.b)) return true;
  }
  return false;
}

double SightViolations(const WallModel& model, const std::vector<Vec2>& points_cloud,
                       const AlignmentEstimate& e) {
  const std::vector<Vec2> pts = Subsample(points_cloud, kSightPoints);
  if (pts.empty()) return 0.0;
  const Eigen::Matrix2d sr = e.scale * Eigen::Rotation2Dd(e.yaw_rad).matrix();
  const Vec2 t(e.x_m, e.y_m);
  int violations = 0;
  for (const Vec2& p : pts) violations += SeenThroughWall(model, t, sr * p + t) ? 1 : 0;
  return static_cast<double>(violations) / static_cast<double>(pts.size());
}

// Segments bucketed in a uniform grid of 1 m cells: each cell lists the segments whose
// bounding box, inflated by the segment's own `inflation` (metres), overlaps it, so a query
// near q tests a few segments instead of all. The grid spans the segments' bounding box
// inflated by `box_inflation` (>= every inflation); Near(q) is null outside it or when there
// are no segments.
class SegmentCells {
 public:
  SegmentCells() = default;
  SegmentCells(const std::vector<graph::WallSegment>& segments,
               const std::vector<double>& inflation, double box_inflation) {
    SKETCHNAV_CHECK(inflation.size() == segments.size());
    if (segments.empty()) return;
    for (const graph::WallSegment& s : segments) {
      box_.Extend(s.a);
      box_.Extend(s.b);
    }
    box_ = box_.Inflated(box_inflation);
    width_ = static_cast<int>(std::ceil((box_.max.x() - box_.min.x()) / kCellM)) + 1;
    height_ = static_cast<int>(std::ceil((box_.max.y() - box_.min.y()) / kCellM)) + 1;
    cells_.assign(static_cast<std::size_t>(width_) * height_, {});
    for (std::size_t k = 0; k < segments.size(); ++k) {
      core::Box2 b;
      b.Extend(segments[k].a);
      b.Extend(segments[k].b);
      b = b.Inflated(inflation[k]);
      const int i0 = CellX(b.min.x()), i1 = CellX(b.max.x());
      const int j0 = CellY(b.min.y()), j1 = CellY(b.max.y());
      for (int j = j0; j <= j1; ++j) {
        for (int i = i0; i <= i1; ++i) {
          cells_[static_cast<std::size_t>(j) * width_ + i].push_back(static_cast<int>(k));
        }
      }
    }
  }

  /// The indices of the segments listed in q's cell, or null (q outside the grid, or none).
  const std::vector<int>* Near(const Vec2& q) const {
    if (cells_.empty() || !box_.Contains(q)) return nullptr;
    return &cells_[static_cast<std::size_t>(CellY(q.y())) * width_ + CellX(q.x())];
  }

 private:
  static constexpr double kCellM = 1.0;
  int CellX(double x) const {
    return std::clamp(static_cast<int>(std::floor((x - box_.min.x()) / kCellM)), 0, width_ - 1);
  }
  int CellY(double y) const {
    return std::clamp(static_cast<int>(std::floor((y - box_.min.y()) / kCellM)), 0, height_ - 1);
  }

  core::Box2 box_;
  int width_ = 0;
  int height_ = 0;
  std::vector<std::vector<int>> cells_;
};

// Occlusion: a return lies on the first surface its ray meets. A scan point that lies behind a
// sketch wall its line of sight crosses, within kSightMarginM of the point (deeper ones are
// seen through the wall: SeenThroughWall), is no return of any wall line behind that face (the
// far face of a wall drawn with both faces, a window's glazing in the wall's depth, the next
// room's wall): it is at least its depth behind the crossed face from anything that could
// have returned it, and is scored at that distance (WallCrossings::Depth). A point in front of
// a face, clutter, keeps the distance to its nearest wall; a point behind a doorway line
// crosses no wall (the opening is cut out of the model), so a door recessed in its frame keeps
// its score. Noise behind the face a point belongs to costs nothing: that face is also the
// point's nearest wall. Only for a single scan from the cloud's origin (as the sight test).
class WallCrossings {
 public:
  explicit WallCrossings(const WallModel& model)
      : model_(model),
        cells_(model.segments, std::vector<double>(model.segments.size(), kSightMarginM),
               kSightMarginM) {}

  /// How far (metres, perpendicular) `q` lies behind the deepest sketch wall that the line of
  /// sight from `origin` crosses within kSightMarginM of q (sketch frame); 0 when none.
  double Depth(const Vec2& origin, const Vec2& q) const {
    const std::vector<int>* near = cells_.Near(q);
    if (near == nullptr) return 0.0;
    const Vec2 d = q - origin;
    const double len = d.norm();
    if (!(len > 0.0)) return 0.0;
    const Vec2 start = q - d * (std::min(len, kSightMarginM) / len);
    double depth = 0.0;
    for (int k : *near) {
      const graph::WallSegment& w = model_.segments[static_cast<std::size_t>(k)];
      if (!SegmentsCross(start, q, w.a, w.b)) continue;
      const Vec2 t = w.b - w.a;
      const double n = t.norm();
      if (!(n > 0.0)) continue;
      const Vec2 r = q - w.a;
      depth = std::max(depth, std::abs(t.x() * r.y() - t.y() * r.x()) / n);
    }
    return depth;
  }

 private:
  const WallModel& model_;
  SegmentCells cells_;
};

// The sketch's doorways as places that a scan point may lie in. A portal of the sketch is an
// opening in the wall model, but in the building its door may be shut (or the opening blocked
// by a partition, a curtain, a cabinet): a scan point in the doorway is explained by the sketch
// in part (kShutDoorWeight). "In the doorway": within the doorway's half depth of the portal
// segment (a shut leaf may sit anywhere across the wall's thickness: flush with either face or
// in the middle), the half depth being the distance from the portal's line to the walls just
// beyond its ends (the jambs' faces; 0 for a portal drawn on a shared region edge), at most
// kMaxDoorwayHalfDepthM. Without this, the true pose of a scan whose doors are shut
// loses every point on them, while a wrong pose that lays the same doors onto solid walls
// elsewhere (a twin room with fewer doorways) keeps them and wins; and a true pose is never
// contradicted by a shut door. Used by the ranking and the evidence only (ICP and Ceres drop
// such points by their gates; the reported fitness stays the share of points near walls).
// Vertical portals (stairs, elevators) are footprints, not wall openings, and are left out.
// The validation's tolerance between a portal and its regions' boundaries
// (graph::WallSegmentOptions::portal_tolerance_m): no doorway is deeper than twice this.
constexpr double kMaxDoorwayHalfDepthM = 0.15;
// The jambs' faces are probed this far beyond the portal's ends, along the portal.
constexpr double kJambProbeM = 0.1;

// Exact distance from q to the nearest model wall (the field's nearest segment), capped at the
// field's range.
double WallDistance(const WallModel& model, const Vec2& q) {
  const int k = model.Nearest(q);
  if (k < 0) return model.max_distance_m;
  const graph::WallSegment& s = model.segments[static_cast<std::size_t>(k)];
  return core::PointSegmentDistance(q, s.a, s.b);
}

class PortalLines {
 public:
  PortalLines(const graph::RegionGraph& graph, const std::string& floor_id,
              const WallModel& model, double reach_m)
      : reach_m_(reach_m) {
    for (const graph::Portal& p : graph.portals) {
      if (graph::IsVertical(p.kind)) continue;
      if (std::find(p.floors.begin(), p.floors.end(), floor_id) == p.floors.end()) continue;
      const double len = (p.p1 - p.p0).norm();
      if (!(len > 0.0)) continue;
      const Vec2 t = (p.p1 - p.p0) / len;
      const double half_depth =
          std::min({kMaxDoorwayHalfDepthM, WallDistance(model, p.p0 - kJambProbeM * t),
                    WallDistance(model, p.p1 + kJambProbeM * t)});
      segments_.push_back({p.p0, p.p1});
      half_depths_.push_back(half_depth);
    }
    // Each portal listed in the cells within reach of it (a floor holds tens to hundreds of
    // portals; a lookup then tests a few).
    std::vector<double> inflation(half_depths_.size());
    for (std::size_t k = 0; k < inflation.size(); ++k) inflation[k] = reach_m_ + half_depths_[k];
    cells_ = SegmentCells(segments_, inflation, reach_m_ + kMaxDoorwayHalfDepthM);
  }

  /// Distance (metres) from `q` (sketch frame) to the nearest doorway (0 inside one), or
  /// reach_m when none is nearer.
  double Distance(const Vec2& q) const {
    const std::vector<int>* near = cells_.Near(q);
    if (near == nullptr) return reach_m_;
    double best = reach_m_;
    for (int k : *near) {
      const auto i = static_cast<std::size_t>(k);
      const graph::WallSegment& s = segments_[i];
      best = std::min(best,
                      std::max(0.0, core::PointSegmentDistance(q, s.a, s.b) - half_depths_[i]));
    }
    return best;
  }

 private:
  double reach_m_ = 0.1;
  std::vector<graph::WallSegment> segments_;
  std::vector<double> half_depths_;  // metres, per segment
  SegmentCells cells_;
};

// A point in a doorway counts this much of a point on a wall: the sketch does not say whether
// the door is shut, so the doorway neither supports nor refutes the pose fully. (Counted as
// wall, doorways would excuse every wrong pose that puts wall points into them, and the
// through-door views that tell rooms apart would lose their force; counted as nothing, the true
// pose of a scan whose doors are shut loses those points and a twin room with fewer doorways
// wins: six-rooms, a scan of r1 + r2 with their doors shut was placed in r4 + r5.)
constexpr double kShutDoorWeight = 0.5;

// How well the sketch explains one point q (sketch frame), in [0, 1]: u(d) = max(0, 1 -
// (d / inlier_dist_m)^2) of the distance d to the nearest wall, or kShutDoorWeight x u of the
// distance to the nearest doorway (see PortalLines) when that is more.
// With `occlusion` (a single scan from `origin`, the sensor), both distances are at least q's
// depth behind a crossed wall face (see WallCrossings).
double Explained(const WallModel& model, const PortalLines& portals,
                 const WallCrossings* occlusion, const Vec2& origin, const Vec2& q,
                 double inlier_dist_m) {
  auto u = [&](double d) {
    return d <= inlier_dist_m ? 1.0 - (d * d) / (inlier_dist_m * inlier_dist_m) : 0.0;
  };
  const double wall = WallDistance(model, q);
  const double door = portals.Distance(q);
  if (occlusion == nullptr || std::min(wall, door) >= inlier_dist_m) {
    return std::max(u(wall), kShutDoorWeight * u(door));
  }
  const double depth = occlusion->Depth(origin, q);
  return std::max(u(std::max(wall, depth)), kShutDoorWeight * u(std::max(door, depth)));
}

// Mean of Explained over `points_cloud` mapped by `e`: the ranking's inlier term (like
// FitScore::score, with portals counted as walls).
double RankingScore(const WallModel& model, const PortalLines& portals,
                    const WallCrossings* occlusion, const std::vector<Vec2>& points_cloud,
                    const AlignmentEstimate& e, double inlier_dist_m) {
  if (points_cloud.empty()) return 0.0;
  const Eigen::Matrix2d sr = e.scale * Eigen::Rotation2Dd(e.yaw_rad).matrix();
  const Vec2 t(e.x_m, e.y_m);
  double sum = 0.0;
  for (const Vec2& p : points_cloud) {
    sum += Explained(model, portals, occlusion, t, sr * p + t, inlier_dist_m);
  }
  return sum / static_cast<double>(points_cloud.size());
}

// Paired evidence between two poses of the same scan, point by point on the ranking's own
// score: u = Explained(q), less 1 when the line-of-sight evidence holds and the point is seen
// through a wall. Under a symmetry of the building the differences
// D = u_best - u_other split evenly about 0; z = sum D / sqrt(sum D^2) (a paired sign-type
// statistic; points on one feature are not independent, hence the high bar) says whether the
// best is better beyond chance.
constexpr int kEvidencePoints = 1000;
constexpr double kMinEvidenceZ = 4.0;

std::vector<double> PointScores(const WallModel& model, const PortalLines& portals,
                                const WallCrossings* occlusion, const std::vector<Vec2>& pts,
                                const AlignmentEstimate& e, double inlier_dist_m) {
  const Eigen::Matrix2d sr = e.scale * Eigen::Rotation2Dd(e.yaw_rad).matrix();
  const Vec2 t(e.x_m, e.y_m);
  std::vector<double> out(pts.size(), 0.0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec2 q = sr * pts[i] + t;
    out[i] = Explained(model, portals, occlusion, t, q, inlier_dist_m);
    if (occlusion != nullptr && SeenThroughWall(model, t, q)) out[i] -= 1.0;
  }
  return out;
}

// The paired z of `best` over `other` (see kMinEvidenceZ); 0 when no point tells them apart.
double EvidenceZ(const std::vector<double>& best, const std::vector<double>& other) {
  double sum = 0.0;
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < best.size(); ++i) {
    const double d = best[i] - other[i];
    sum += d;
    sum_sq += d * d;
  }
  return sum_sq > 0.0 ? sum / std::sqrt(sum_sq) : 0.0;
}

}  // namespace

core::Status AlignOptions::Validate() const {
  if (init.has_value() &&
      !(std::isfinite(init->x_m) && std::isfinite(init->y_m) && std::isfinite(init->yaw_rad))) {
    return core::BadInput("init = (" + core::FormatNumber(init->x_m) + ", " +
                          core::FormatNumber(init->y_m) + ", " + core::FormatNumber(init->yaw_rad) +
                          "): must be finite");
  }
  if (band_half_m.has_value() && !Positive(*band_half_m)) {
    return Bad("band_half_m", *band_half_m, "must be > 0 and finite when set");
  }
  if (!(wall_column_margin_m >= 0.0) || !std::isfinite(wall_column_margin_m)) {
    return Bad("wall_column_margin_m", wall_column_margin_m, "must be >= 0 and finite");
  }
  if (!(voxel_m >= 1e-3) || !std::isfinite(voxel_m)) {
    return Bad("voxel_m", voxel_m, "must be >= 0.001 and finite");
  }
  if (!Positive(inlier_dist_m))
    return Bad("inlier_dist_m", inlier_dist_m, "must be > 0 and finite");
  if (!(model_spacing_m >= 1e-3) || !std::isfinite(model_spacing_m)) {
    return Bad("model_spacing_m", model_spacing_m, "must be >= 0.001 and finite");
  }
  if (max_hypotheses < 1) return Bad("max_hypotheses", max_hypotheses, "must be >= 1");
  if (!(ambiguity_score_margin >= 0.0 && ambiguity_score_margin < 1.0)) {
    return Bad("ambiguity_score_margin", ambiguity_score_margin, "must be in [0, 1)");
  }
  if (!Positive(ambiguity_min_distance_m)) {
    return Bad("ambiguity_min_distance_m", ambiguity_min_distance_m, "must be > 0 and finite");
  }
  if (!Positive(ambiguity_min_angle_rad)) {
    return Bad("ambiguity_min_angle_rad", ambiguity_min_angle_rad, "must be > 0 and finite");
  }
  if (!Positive(min_scale)) return Bad("min_scale", min_scale, "must be > 0 and finite");
  if (!(max_scale > min_scale) || !std::isfinite(max_scale)) {
    return Bad("max_scale", max_scale,
               "must be > min_scale (" + core::FormatNumber(min_scale) + ") and finite");
  }
  if (!(min_scale <= 1.0 && max_scale >= 1.0)) {
    return Bad("min_scale", min_scale,
               "[min_scale, max_scale] = [" + core::FormatNumber(min_scale) + ", " +
                   core::FormatNumber(max_scale) + "] must contain 1");
  }
  if (field_resolution_m.has_value() &&
      (!(*field_resolution_m >= 1e-3) || !std::isfinite(*field_resolution_m))) {
    return Bad("field_resolution_m", *field_resolution_m, "must be >= 0.001 and finite when set");
  }
  if (!(field_max_distance_m >= inlier_dist_m) || !std::isfinite(field_max_distance_m)) {
    return Bad("field_max_distance_m", field_max_distance_m,
               "must be >= inlier_dist_m (" + core::FormatNumber(inlier_dist_m) + ") and finite");
  }
  if (!(field_max_distance_m >= refine_gate_m)) {
    return Bad("field_max_distance_m", field_max_distance_m,
               "must be >= refine_gate_m (" + core::FormatNumber(refine_gate_m) + ")");
  }
  if (max_field_cells < 4096) {
    return Bad("max_field_cells", static_cast<double>(max_field_cells),
               "must be >= 4096 (one tile)");
  }
  if (!(search_resolution_m >= 1e-2) || !std::isfinite(search_resolution_m)) {
    return Bad("search_resolution_m", search_resolution_m, "must be >= 0.01 and finite");
  }
  // The search scores the field's cells, so a finer step sees nothing more (its grids have
  // their own cell budget, PlanSearchGrid).
  const double field_m = field_resolution_m.value_or(kDefaultFieldResolutionM);
  if (!(search_resolution_m >= field_m)) {
    return Bad("search_resolution_m", search_resolution_m,
               "must be >= field_resolution_m (" + core::FormatNumber(field_m) + ")");
  }
  if (!Positive(search_sigma_m))
    return Bad("search_sigma_m", search_sigma_m, "must be > 0 and finite");
  if (max_search_cells < 65536) {
    return Bad("max_search_cells", static_cast<double>(max_search_cells), "must be >= 65536");
  }
  if (search_max_points < 10) return Bad("search_max_points", search_max_points, "must be >= 10");
  if (!(search_angle_bin_rad > 0.0 && search_angle_bin_rad <= 0.1)) {
    return Bad("search_angle_bin_rad", search_angle_bin_rad, "must be in (0, 0.1]");
  }
  if (search_max_rotation_peaks < 1) {
    return Bad("search_max_rotation_peaks", search_max_rotation_peaks, "must be >= 1");
  }
  if (icp_max_iterations < 1) return Bad("icp_max_iterations", icp_max_iterations, "must be >= 1");
  if (!Positive(icp_max_correspondence_m)) {
    return Bad("icp_max_correspondence_m", icp_max_correspondence_m, "must be > 0 and finite");
  }
  if (icp_max_points < 10) return Bad("icp_max_points", icp_max_points, "must be >= 10");
  if (!Positive(refine_loss_scale_m)) {
    return Bad("refine_loss_scale_m", refine_loss_scale_m, "must be > 0 and finite");
  }
  if (!Positive(refine_gate_m))
    return Bad("refine_gate_m", refine_gate_m, "must be > 0 and finite");
  if (refine_max_points < 10) return Bad("refine_max_points", refine_max_points, "must be >= 10");
  if (refine_rounds < 1) return Bad("refine_rounds", refine_rounds, "must be >= 1");
  if (refine_max_iterations < 1) {
    return Bad("refine_max_iterations", refine_max_iterations, "must be >= 1");
  }
  if (!(degeneracy_ratio >= 0.0 && degeneracy_ratio < 1.0)) {
    return Bad("degeneracy_ratio", degeneracy_ratio, "must be in [0, 1)");
  }
  return core::Status::Ok();
}

core::Result<AlignmentResult> Align(const graph::RegionGraph& graph, const std::string& floor_id,
                                    const Cloud& cloud, const AlignOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  SKETCHNAV_ASSIGN_OR_RETURN(const WallModel model, BuildWallModel(graph, floor_id, options));
  const graph::Floor* floor = graph.FindFloor(floor_id);
  SKETCHNAV_CHECK(floor != nullptr);
  SKETCHNAV_ASSIGN_OR_RETURN(const PreprocessedCloud pre, PreprocessCloud(cloud, *floor, options));
  if (pre.points.size() < kMinAlignPoints) {
    return core::BadInput(
        "only " + std::to_string(pre.points.size()) + " of the " +
        std::to_string(pre.points_input) + " cloud points remain after the height band and the " +
        core::FormatNumber(options.voxel_m) + " m voxel grid; aligning needs at least " +
        std::to_string(kMinAlignPoints) + " (a smaller voxel_m keeps more)");
  }
  const PortalLines portals(graph, floor_id, model, options.inlier_dist_m);
  const WallCrossings crossings(model);

  AlignmentResult result;
  result.mode = options.mode;
  result.floor = floor_id;
  result.points_input = pre.points_input;
  result.points_in_band = pre.points_in_band;
  result.points_used = pre.points.size();
  result.grids.field_resolution_m = model.resolution_m;
  result.grids.field_width = model.width;
  result.grids.field_height = model.height;
  result.grids.field_cells = model.nearest->CellsHeld();
  result.grids.field_bytes = model.nearest->Bytes();
  if (!model.resolution_note.empty()) result.notes.push_back(model.resolution_note);
  if (!options.init.has_value()) {
    const SearchGrid grid = PlanSearchGrid(model, options);
    result.grids.search_resolution_m = grid.resolution_m;
    result.grids.search_cells = grid.cells_per_level;
    result.grids.search_levels = grid.levels;
    result.grids.search_bytes = grid.Bytes();
    if (!grid.note.empty()) result.notes.push_back(grid.note);
  }

  std::vector<PoseHypothesis> hypotheses;
  if (options.init.has_value()) {
    hypotheses.push_back({*options.init, 0.0});
  } else {
    result.global_search = true;
    AlignOptions search_options = options;
    search_options.max_hypotheses = HypothesesFor(model, pre, options.max_hypotheses);
    hypotheses = GlobalSearch(model, pre, search_options);
    if (hypotheses.empty()) {
      return core::Infeasible("global search: no pose of the " + std::to_string(pre.points.size()) +
                              " scan points matches the sketch of floor '" + floor_id + "'");
    }
  }
  result.hypotheses_tried = static_cast<int>(hypotheses.size());

  std::vector<Candidate> candidates;
  double diverged_scale = 0.0;
  bool any_diverged = false;
  // sim2: the search ran at scale 1; the refinement also starts from a coarse sweep of scales
  // (about the scan's centroid) so that a sketch a few percent off converges.
  std::vector<double> start_scales = {1.0};
  if (options.mode == AlignMode::kSim2) {
    for (double s : kSim2StartScales) {
      if (s >= options.min_scale && s <= options.max_scale) start_scales.push_back(s);
    }
  }
  // ICP from every hypothesis; Ceres only from those whose ICP pose can still win: a ranking
  // score (smooth score less the line-of-sight share, same rule as below) within kRefineShare
  // of the best ICP pose's (Ceres moves a converged ICP pose by centimetres; sim2's search and
  // ICP ran at scale 1, hence the wider share there). This gate leaves the occlusion test out
  // (WallCrossings): it judges exact poses, and an ICP pose a degree off (pulled by a wall the
  // sketch misplaces) puts points just behind faces that Ceres would have brought back.
  std::vector<IcpResult> icps;
  std::vector<double> icp_scores;
  std::vector<double> icp_sights;
  const std::vector<Vec2> rank_pts = Subsample(pre.points, kEvidencePoints);
  for (const PoseHypothesis& h : hypotheses) {
    icps.push_back(RunIcp(model, pre.points, h.T_sketch_cloud, options));
    AlignmentEstimate e;
    const core::Pose2& T = icps.back().converged ? icps.back().T_sketch_cloud : h.T_sketch_cloud;
    e.x_m = T.x_m;
    e.y_m = T.y_m;
    e.yaw_rad = T.yaw_rad;
    icp_scores.push_back(
        RankingScore(model, portals, nullptr, rank_pts, e, options.inlier_dist_m));
    icp_sights.push_back(result.global_search ? SightViolations(model, pre.points, e) : 0.0);
  }
  std::vector<char> refine(hypotheses.size(), 1);
  if (hypotheses.size() > 1) {
    const double min_icp_sight = *std::min_element(icp_sights.begin(), icp_sights.end());
    double best_icp = -1.0;
    for (std::size_t i = 0; i < icps.size(); ++i) {
      if (min_icp_sight <= kSightSingleScanMax) icp_scores[i] -= icp_sights[i];
      best_icp = std::max(best_icp, icp_scores[i]);
    }
    const double share = options.mode == AlignMode::kSim2 ? kRefineShareSim2 : kRefineShare;
    for (std::size_t i = 0; i < icps.size(); ++i) {
      refine[i] = best_icp <= 0.0 || icp_scores[i] >= share * best_icp ? 1 : 0;
    }
  }
  for (std::size_t i = 0; i < hypotheses.size(); ++i) {
    if (!refine[i]) continue;
    const IcpResult& icp = icps[i];
    for (double start_scale : start_scales) {
      const core::Pose2 start =
          icp.converged && start_scale == 1.0 ? icp.T_sketch_cloud : hypotheses[i].T_sketch_cloud;
      RefineResult refined = RefineCeres(model, pre, start, options, start_scale);
      if (!refined.converged) continue;
      if (options.mode == AlignMode::kSim2 && (refined.estimate.scale < options.min_scale ||
                                               refined.estimate.scale > options.max_scale)) {
        if (!any_diverged) diverged_scale = refined.estimate.scale;
        any_diverged = true;
        continue;
      }
      Candidate c;
      c.estimate = std::move(refined.estimate);
      const FitScore fit = ScoreEstimate(model, pre.points, c.estimate, options);
      c.estimate.fitness = fit.fitness;
      c.estimate.inlier_rmse_m = fit.inlier_rmse_m;
      c.sight = result.global_search ? SightViolations(model, pre.points, c.estimate) : 0.0;
      c.index = static_cast<int>(i);
      c.icp_iterations = icp.iterations;
      c.refine_iterations = refined.iterations;
      c.translation_information = refined.translation_information;
      candidates.push_back(std::move(c));
    }
  }
  if (candidates.empty()) {
    if (any_diverged) {
      return core::Infeasible("sim2 scale diverged to " + core::FormatNumber(diverged_scale) +
                              ", outside [min_scale, max_scale] = [" +
                              core::FormatNumber(options.min_scale) + ", " +
                              core::FormatNumber(options.max_scale) + "]");
    }
    return core::Infeasible("refinement did not converge from any of the " +
                            std::to_string(hypotheses.size()) + " hypotheses");
  }
  // Ranked by the smooth inlier score less the share of points seen through walls, when the
  // cloud is a single scan from its origin (the ambiguity test below uses the same number).
  double min_sight = 1.0;
  for (const Candidate& c : candidates) min_sight = std::min(min_sight, c.sight);
  const bool use_sight = result.global_search && min_sight <= kSightSingleScanMax;
  const WallCrossings* occlusion = use_sight ? &crossings : nullptr;
  for (Candidate& c : candidates) {
    c.score = RankingScore(model, portals, occlusion, pre.points, c.estimate,
                           options.inlier_dist_m);
    if (use_sight) c.score -= c.sight;
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return std::make_tuple(-a.score, a.index) < std::make_tuple(-b.score, b.index);
  });
  // Hypotheses that converged to the same pose count once (the better copy).
  std::vector<Candidate> distinct;
  for (Candidate& c : candidates) {
    bool apart = true;
    for (const Candidate& d : distinct) apart = apart && Apart(d.estimate, c.estimate, options);
    if (apart) distinct.push_back(std::move(c));
  }
  const Candidate& best = distinct.front();
  result.best = best.estimate;
  result.icp_iterations = best.icp_iterations;
  result.refine_iterations = best.refine_iterations;
  for (std::size_t i = 1; i < distinct.size(); ++i)
    result.alternatives.push_back(distinct[i].estimate);
  // Ambiguous when a second, distinct pose explains the scan nearly as well, on the ranking's
  // own score, and the points that tell the two apart do not favour the best clearly.
  const std::vector<Vec2>& evidence_pts = rank_pts;
  std::vector<double> best_explained;
  for (std::size_t i = 1; i < distinct.size() && !result.ambiguous; ++i) {
    if (distinct[i].score < (1.0 - options.ambiguity_score_margin) * best.score) continue;
    if (best_explained.empty()) {
      best_explained = PointScores(model, portals, occlusion, evidence_pts, best.estimate,
                                   options.inlier_dist_m);
    }
    const std::vector<double> other = PointScores(model, portals, occlusion, evidence_pts,
                                                  distinct[i].estimate, options.inlier_dist_m);
    const double z = EvidenceZ(best_explained, other);
    if (!result.evidence_z.has_value() || z < *result.evidence_z) result.evidence_z = z;
    result.ambiguous = z < kMinEvidenceZ;
  }

  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(best.translation_information);
  const double lmin = eig.eigenvalues()(0);
  const double lmax = eig.eigenvalues()(1);
  if (!(lmax > 0.0) || lmin < options.degeneracy_ratio * lmax) {
    result.degenerate = true;
    Eigen::Vector2d w = eig.eigenvectors().col(0).normalized();
    // One sign for the same line: the larger component positive, x on a tie.
    const int major = std::abs(w.x()) >= std::abs(w.y()) ? 0 : 1;
    if (w(major) < 0.0) w = -w;
    result.weak_direction = Eigen::Vector3d(w.x(), w.y(), 0.0);
  }
  return result;
}

}  // namespace sketchnav::align
