// The wall model: sampled points with normals and a capped distance / nearest-wall field.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "sketchnav/core/format.hpp"
#include "stages.hpp"
#include "stages_internal.hpp"

namespace sketchnav::align {
namespace {

constexpr double kMaxWallSamples = 16e6;

// The centre of field cell (i, j): the one expression used to build and to read the field.
Vec2 CellCentre(const Vec2& origin, double resolution_m, int i, int j) {
  return origin + Vec2(i + 0.5, j + 0.5) * resolution_m;
}

// Cell (i, j) of `p`; false outside the field.
bool CellOf(const WallModel& m, const Vec2& p, int* i, int* j) {
  const double fx = (p.x() - m.origin.x()) / m.resolution_m;
  const double fy = (p.y() - m.origin.y()) / m.resolution_m;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < m.width && fy < m.height)) return false;
  *i = static_cast<int>(fx);
  *j = static_cast<int>(fy);
  return true;
}

// Field tiles of kTile x kTile cells are filled one at a time: the running minimum per cell
// lives in a tile-sized buffer (in cache), and a tile is kept only when some cell has a wall.
constexpr int kTile = NearestField::kTile;

// core::PointSegmentDistance(c, a, b) with the same operations in the same order (bit for bit
// the same value), inlined into the field's inner loop.
inline double SegmentDistance(const Vec2& c, const Vec2& a, const Vec2& ab, double len2) {
  if (len2 <= 0.0) return (c - a).norm();
  const double t = std::clamp((c - a).dot(ab) / len2, 0.0, 1.0);
  return (c - (a + t * ab)).norm();
}

// One segment (a, ab = b - a, len2 = |ab|^2, index k) against the cells first..last (tile
// columns) of row j: the running minimum `best` and its index `best_k` (tile row, by column),
// updated where the segment is strictly nearer (ties keep the lower index). centre_x[c] is the
// x of column c's centres (the tile starts at field column ti0). The distance is
// SegmentDistance's, operation for operation, two cells at a time with SSE2 (IEEE division and
// square root are correctly rounded in both forms, so the values are the same bits; the clamp
// by min / max differs from std::clamp only in the sign of a zero t, which cannot change the
// distance); the branch-free update keeps the square roots of successive cells independent.
void UpdateRow(const WallModel& m, const Vec2& a, const Vec2& ab, double len2, int k, int j,
               int first, int last, const double* centre_x, int ti0, double* best, int* best_k) {
  const double cy = CellCentre(m.origin, m.resolution_m, ti0, j).y();
  int c = first;
  if (len2 > 0.0) {
#if defined(__SSE2__)
    const __m128d ax = _mm_set1_pd(a.x());
    const __m128d ay = _mm_set1_pd(a.y());
    const __m128d abx = _mm_set1_pd(ab.x());
    const __m128d aby = _mm_set1_pd(ab.y());
    const __m128d uy_aby = _mm_set1_pd((cy - a.y()) * ab.y());
    const __m128d vcy = _mm_set1_pd(cy);
    const __m128d vlen2 = _mm_set1_pd(len2);
    const __m128d zero = _mm_setzero_pd();
    const __m128d one = _mm_set1_pd(1.0);
    const __m128i vk = _mm_set1_epi32(k);
    for (; c + 1 <= last; c += 2) {
      const __m128d cx = _mm_loadu_pd(centre_x + c);
      const __m128d dot = _mm_add_pd(_mm_mul_pd(_mm_sub_pd(cx, ax), abx), uy_aby);
      const __m128d t = _mm_min_pd(_mm_max_pd(_mm_div_pd(dot, vlen2), zero), one);
      const __m128d dx = _mm_sub_pd(cx, _mm_add_pd(ax, _mm_mul_pd(t, abx)));
      const __m128d dy = _mm_sub_pd(vcy, _mm_add_pd(ay, _mm_mul_pd(t, aby)));
      const __m128d d = _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)));
      const __m128d old = _mm_loadu_pd(best + c);
      const __m128d nearer = _mm_cmplt_pd(d, old);
      _mm_storeu_pd(best + c, _mm_or_pd(_mm_and_pd(nearer, d), _mm_andnot_pd(nearer, old)));
      // The two 64-bit lane masks as two 32-bit ones.
      const __m128i mask = _mm_shuffle_epi32(_mm_castpd_si128(nearer), _MM_SHUFFLE(2, 0, 2, 0));
      const __m128i old_k = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(best_k + c));
      _mm_storel_epi64(reinterpret_cast<__m128i*>(best_k + c),
                       _mm_or_si128(_mm_and_si128(mask, vk), _mm_andnot_si128(mask, old_k)));
    }
#endif
  }
  for (; c <= last; ++c) {
    const double d = SegmentDistance(Vec2(centre_x[c], cy), a, ab, len2);
    if (d < best[c]) {  // strict: ties keep the lower segment index
      best[c] = d;
      best_k[c] = k;
    }
  }
}

// Inclusive cell range.
struct Range {
  int i0, i1, j0, j1;
};

// Distance from segment a-b to the box [lo, hi] (0 when they meet): in the plane the nearest
// points of a segment and a box that do not meet include a vertex of one of them.
double SegmentBoxDistance(const Vec2& a, const Vec2& b, const Vec2& lo, const Vec2& hi) {
  auto inside = [&](const Vec2& p) {
    return p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y();
  };
  if (inside(a) || inside(b)) return 0.0;
  const Vec2 corners[4] = {lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y())};
  double best = std::numeric_limits<double>::infinity();
  for (int c = 0; c < 4; ++c) {
    const Vec2& p = corners[c];
    const Vec2& q = corners[(c + 1) % 4];
    if (core::SegmentsIntersect(a, b, p, q)) return 0.0;
    best = std::min({best, core::PointSegmentDistance(p, a, b)});
  }
  auto box_distance = [&](const Vec2& p) {
    const double dx = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
    const double dy = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
    return std::hypot(dx, dy);
  };
  return std::min({best, box_distance(a), box_distance(b)});
}

// Which tiles each segment can reach at one resolution: the tiles of its bounding box inflated by
// max_distance_m whose cell-centre box comes within max_distance_m of it (with a margin for
// rounding: a tile kept in vain only costs time, and is dropped when filled).
struct FieldLayout {
  double wx = 0.0;  // field cells along x and y (double: sized before any int is formed)
  double wy = 0.0;
  double tiles = 0.0;  // of the bounding box
  int tiles_x = 0;
  int tiles_y = 0;
  std::vector<Range> ranges;  // per segment
  // Per tile (CSR: offsets has tiles + 1 entries) the segments reaching it, increasing.
  std::vector<std::int64_t> offsets;
  std::vector<std::int32_t> segments;
  std::size_t tiles_reached = 0;

  double CellsReached() const { return static_cast<double>(tiles_reached) * kTile * kTile; }
  bool Fits(std::size_t max_cells) const {
    return tiles <= static_cast<double>(kMaxFieldTiles) &&
           CellsReached() <= static_cast<double>(max_cells);
  }
};

FieldLayout PlanField(const WallModel& m) {
  FieldLayout f;
  const core::Box2 box = m.bounds.Inflated(m.max_distance_m + m.resolution_m);
  f.wx = std::ceil((box.max.x() - box.min.x()) / m.resolution_m);
  f.wy = std::ceil((box.max.y() - box.min.y()) / m.resolution_m);
  f.tiles = std::ceil(f.wx / kTile) * std::ceil(f.wy / kTile);
  if (!(f.tiles <= static_cast<double>(kMaxFieldTiles))) return f;  // no int formed yet
  const int width = static_cast<int>(f.wx);
  const int height = static_cast<int>(f.wy);
  f.tiles_x = (width + kTile - 1) / kTile;
  f.tiles_y = (height + kTile - 1) / kTile;
  const Vec2 origin = box.min;
  const double reach =
      m.max_distance_m * (1.0 + 1e-9) + 1e-9 * (1.0 + box.max.cwiseAbs().maxCoeff());
  std::vector<std::pair<std::int32_t, std::int32_t>> pairs;  // (tile, segment), by segment
  f.ranges.resize(m.segments.size());
  for (std::size_t k = 0; k < m.segments.size(); ++k) {
    const graph::WallSegment& s = m.segments[k];
    core::Box2 sb;
    sb.Extend(s.a);
    sb.Extend(s.b);
    sb = sb.Inflated(m.max_distance_m);
    Range& r = f.ranges[k];
    r.i0 = std::max(0, static_cast<int>((sb.min.x() - origin.x()) / m.resolution_m));
    r.j0 = std::max(0, static_cast<int>((sb.min.y() - origin.y()) / m.resolution_m));
    r.i1 = std::min(width - 1, static_cast<int>((sb.max.x() - origin.x()) / m.resolution_m));
    r.j1 = std::min(height - 1, static_cast<int>((sb.max.y() - origin.y()) / m.resolution_m));
    for (int ty = r.j0 / kTile; ty <= r.j1 / kTile && r.i0 <= r.i1; ++ty) {
      for (int tx = r.i0 / kTile; tx <= r.i1 / kTile; ++tx) {
        const int ti0 = tx * kTile;
        const int tj0 = ty * kTile;
        const Vec2 lo = CellCentre(origin, m.resolution_m, ti0, tj0);
        const Vec2 hi = CellCentre(origin, m.resolution_m, std::min(width, ti0 + kTile) - 1,
                                   std::min(height, tj0 + kTile) - 1);
        if (SegmentBoxDistance(s.a, s.b, lo, hi) > reach) continue;
        pairs.emplace_back(ty * f.tiles_x + tx, static_cast<std::int32_t>(k));
      }
    }
  }
  // Counting sort by tile; stable, so each tile's segments stay in increasing order.
  const std::size_t tiles = static_cast<std::size_t>(f.tiles_x) * f.tiles_y;
  f.offsets.assign(tiles + 1, 0);
  for (const auto& [t, k] : pairs) ++f.offsets[static_cast<std::size_t>(t) + 1];
  for (std::size_t t = 0; t < tiles; ++t) {
    f.tiles_reached += f.offsets[t + 1] > 0;
    f.offsets[t + 1] += f.offsets[t];
  }
  f.segments.resize(pairs.size());
  std::vector<std::int64_t> next(f.offsets.begin(), f.offsets.end() - 1);
  for (const auto& [t, k] : pairs) f.segments[static_cast<std::size_t>(next[t]++)] = k;
  return f;
}

// The nearest-segment field (see WallModel::nearest): per cell the exact minimum over the
// segments of core::PointSegmentDistance to the cell's centre, in double, strictly below
// max_distance_m, ties to the lowest segment index. Each tile visits the segments that reach it
// (PlanField), each over the cells of its bounding box inflated by max_distance_m (no cell outside
// it is that near), in increasing segment order, so the result is that of one pass over all
// segments per cell. Tiles without a cell that near hold no cells.
NearestField FillField(const WallModel& m, const FieldLayout& layout) {
  NearestField field;
  field.width = m.width;
  field.height = m.height;
  field.tiles_x = layout.tiles_x;
  field.tiles_y = layout.tiles_y;
  field.tile_first.assign(static_cast<std::size_t>(layout.tiles_x) * layout.tiles_y, -1);
  field.cells.reserve(layout.tiles_reached * kTile * kTile);
  std::vector<double> best(static_cast<std::size_t>(kTile) * kTile);
  std::vector<int> best_k(best.size());
  std::vector<double> centre_x(kTile);  // of the tile's columns
  for (int ty = 0; ty < layout.tiles_y; ++ty) {
    for (int tx = 0; tx < layout.tiles_x; ++tx) {
      const std::size_t t = static_cast<std::size_t>(ty) * layout.tiles_x + tx;
      if (layout.offsets[t] == layout.offsets[t + 1]) continue;
      const int ti0 = tx * kTile;
      const int tj0 = ty * kTile;
      const int ti1 = std::min(m.width, ti0 + kTile) - 1;
      const int tj1 = std::min(m.height, tj0 + kTile) - 1;
      std::fill(best.begin(), best.end(), m.max_distance_m);
      std::fill(best_k.begin(), best_k.end(), -1);
      for (int i = ti0; i <= ti1; ++i) {
        centre_x[static_cast<std::size_t>(i - ti0)] =
            CellCentre(m.origin, m.resolution_m, i, 0).x();
      }
      for (std::int64_t e = layout.offsets[t]; e < layout.offsets[t + 1]; ++e) {
        const int k = layout.segments[static_cast<std::size_t>(e)];
        const Range& r = layout.ranges[static_cast<std::size_t>(k)];
        const graph::WallSegment& s = m.segments[static_cast<std::size_t>(k)];
        const Vec2 ab = s.b - s.a;
        const double len2 = ab.squaredNorm();
        const int i0 = std::max(r.i0, ti0);
        const int i1 = std::min(r.i1, ti1);
        const int j0 = std::max(r.j0, tj0);
        const int j1 = std::min(r.j1, tj1);
        for (int j = j0; j <= j1; ++j) {
          const std::size_t row = static_cast<std::size_t>(j - tj0) * kTile;
          UpdateRow(m, s.a, ab, len2, k, j, i0 - ti0, i1 - ti0, centre_x.data(), ti0,
                    best.data() + row, best_k.data() + row);
        }
      }
      if (std::all_of(best_k.begin(), best_k.end(), [](int k) { return k < 0; })) continue;
      field.tile_first[t] = static_cast<std::int64_t>(field.cells.size());
      field.cells.insert(field.cells.end(), best_k.begin(), best_k.end());
    }
  }
  field.cells.shrink_to_fit();
  return field;
}

// `r` rounded up to a whole millimetre (r within 1e-9 m of one stays).
double RoundUpToMm(double r) { return std::ceil(r * 1e3 - 1e-6) / 1e3; }

std::string Count(double n) { return std::to_string(static_cast<long long>(n)); }

// "distance field of W x H cells needs N cells near walls, more than ..." (a layout that does not
// fit).
std::string FieldTooLarge(const FieldLayout& f, std::size_t max_cells) {
  if (!(f.tiles <= static_cast<double>(kMaxFieldTiles))) {
    return "distance field of " + core::FormatNumber(f.wx) + " x " + core::FormatNumber(f.wy) +
           " cells spans " + Count(f.tiles) + " tiles of " + std::to_string(kTile) + " x " +
           std::to_string(kTile) + ", more than " + Count(kMaxFieldTiles);
  }
  return "distance field of " + core::FormatNumber(f.wx) + " x " + core::FormatNumber(f.wy) +
         " cells needs " + Count(f.CellsReached()) +
         " cells near walls, more than max_field_cells " + Count(static_cast<double>(max_cells));
}

// The field's layout at options.field_resolution_m, or when that is unset at the finest
// resolution from kDefaultFieldResolutionM up that fits, to 1 mm.
core::Result<FieldLayout> ChooseField(WallModel& m, const std::string& floor_id,
                                      const AlignOptions& options) {
  const bool fixed = options.field_resolution_m.has_value();
  m.resolution_m = options.field_resolution_m.value_or(kDefaultFieldResolutionM);
  const FieldLayout first = PlanField(m);
  if (first.Fits(options.max_field_cells)) return first;
  if (fixed) {
    return core::BadInput("floor '" + floor_id +
                          "': " + FieldTooLarge(first, options.max_field_cells) +
                          "; raise field_resolution_m (now " + core::FormatNumber(m.resolution_m) +
                          ") or max_field_cells");
  }
  // Grow the resolution until the field fits (by the square root of the excess, which the cell
  // count follows on a floor full of walls, at least 1 mm), then bisect back in 1 mm steps between
  // the last that did not fit and the first that did.
  double lo = m.resolution_m;  // does not fit
  double hi = lo;
  FieldLayout f = first;
  while (!f.Fits(options.max_field_cells)) {
    if (hi >= kMaxAutoFieldResolutionM) {
      return core::BadInput("floor '" + floor_id +
                            "': " + FieldTooLarge(f, options.max_field_cells) + " at " +
                            core::FormatNumber(hi) +
                            " m, the coarsest resolution chosen automatically; is the sketch in "
                            "metres? Else set field_resolution_m coarser");
    }
    lo = hi;
    const double excess = std::max(f.tiles / static_cast<double>(kMaxFieldTiles),
                                   f.CellsReached() / static_cast<double>(options.max_field_cells));
    hi = std::min(kMaxAutoFieldResolutionM,
                  RoundUpToMm(std::max(hi * std::sqrt(excess), hi + 1e-3)));
    m.resolution_m = hi;
    f = PlanField(m);
  }
  while (hi - lo > 1.5e-3) {
    m.resolution_m = RoundUpToMm(0.5 * (lo + hi));
    FieldLayout mid = PlanField(m);
    if (mid.Fits(options.max_field_cells)) {
      hi = m.resolution_m;
      f = std::move(mid);
    } else {
      lo = m.resolution_m;
    }
  }
  m.resolution_m = hi;
  m.resolution_note = "field_resolution_m " + core::FormatNumber(hi) + " (not " +
                      core::FormatNumber(kDefaultFieldResolutionM) + "): at " +
                      core::FormatNumber(kDefaultFieldResolutionM) + " m the " +
                      FieldTooLarge(first, options.max_field_cells);
  return f;
}

}  // namespace

double WallModel::Distance(const Vec2& p) const {
  int i = 0;
  int j = 0;
  if (!CellOf(*this, p, &i, &j)) return max_distance_m;
  const int k = nearest->At(i, j);
  if (k < 0) return static_cast<float>(max_distance_m);
  const graph::WallSegment& s = segments[static_cast<std::size_t>(k)];
  return static_cast<float>(
      core::PointSegmentDistance(CellCentre(origin, resolution_m, i, j), s.a, s.b));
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
  // The field's size first: a floor too large is refused before any sampling.
  m.max_distance_m = options.field_max_distance_m;
  SKETCHNAV_ASSIGN_OR_RETURN(const FieldLayout layout, ChooseField(m, floor_id, options));
  // Sample points along every segment, both end points included: at most 16 million (many long
  // walls at a fine spacing are refused, not allocated; the count is summed in double, so no
  // integer overflows first).
  double samples = 0.0;
  for (const graph::WallSegment& s : m.segments) {
    samples += std::ceil((s.b - s.a).norm() / options.model_spacing_m) + 1.0;
  }
  if (samples > kMaxWallSamples) {
    return core::BadInput("floor '" + floor_id + "': " + core::FormatNumber(samples) +
                          " wall samples exceed 16 million; raise model_spacing_m (now " +
                          core::FormatNumber(options.model_spacing_m) + ")");
  }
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
  m.origin = m.bounds.Inflated(m.max_distance_m + m.resolution_m).min;
  m.width = static_cast<int>(layout.wx);
  m.height = static_cast<int>(layout.wy);
  m.nearest = std::make_shared<const NearestField>(FillField(m, layout));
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
