// Global initialisation: rotations from wall directions, then a branch-and-bound correlative
// translation search (Olson 2009, "Real-time correlative scan matching"; Hess et al. 2016,
// "Real-time loop closure in 2D LIDAR SLAM", sec. V: precomputation grids of maxima over
// 2^h x 2^h windows give upper bounds of every translation in a node).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <tuple>

#include "sketchnav/core/format.hpp"
#include "stages.hpp"
#include "stages_internal.hpp"

namespace sketchnav::align {
namespace {

using core::Pose2;

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxLevel = 7;           // root nodes cover 128 x 128 search cells
constexpr double kMinSearchScore = 0.05;
constexpr double kMinPeakShare = 0.3;  // rotation peaks below this share of the best are ignored
constexpr double kPeakSeparationRad = 5.0 * kPi / 180.0;
constexpr int kPolishSteps = 8;                        // +-8 steps of
constexpr double kPolishStepRad = 0.25 * kPi / 180.0;  // 0.25 deg: +-2 deg

// Circular histogram of undirected directions (angle mod pi), smoothed with a triangle of
// half-width 2 bins, normalised to sum 1.
std::vector<double> DirectionHistogram(const std::vector<std::pair<double, double>>& angle_weight,
                                       int bins) {
  std::vector<double> h(static_cast<std::size_t>(bins), 0.0);
  for (const auto& [angle, w] : angle_weight) {
    double a = std::fmod(angle, kPi);
    if (a < 0.0) a += kPi;
    int b = static_cast<int>(a / kPi * bins);
    if (b >= bins) b = bins - 1;
    for (int d = -2; d <= 2; ++d) {
      h[static_cast<std::size_t>((b + d + bins) % bins)] += w * (3 - std::abs(d));
    }
  }
  double sum = 0.0;
  for (double x : h) sum += x;
  if (sum > 0.0) {
    for (double& x : h) x /= sum;
  }
  return h;
}

// Candidate yaws (mod pi) maximising the correlation of the cloud's and the model's direction
// histograms, best first.
std::vector<double> RotationPeaks(const WallModel& model, const std::vector<Vec2>& normals,
                                  const AlignOptions& options) {
  const int bins = std::max(8, static_cast<int>(std::lround(kPi / options.search_angle_bin_rad)));
  const double bin = kPi / bins;
  std::vector<std::pair<double, double>> cloud_dirs;
  for (const Vec2& n : normals) {
    if (n.squaredNorm() > 0.5) cloud_dirs.emplace_back(std::atan2(n.y(), n.x()), 1.0);
  }
  std::vector<std::pair<double, double>> model_dirs;
  for (const graph::WallSegment& s : model.segments) {
    const Vec2 d = s.b - s.a;
    model_dirs.emplace_back(std::atan2(d.x(), -d.y()), d.norm());  // the normal's angle
  }
  if (cloud_dirs.size() < 10) {
    // No usable normals: try every 5 degrees of the half circle.
    std::vector<double> all;
    for (int i = 0; i < 36; ++i) all.push_back(i * kPi / 36.0);
    return all;
  }
  const std::vector<double> hc = DirectionHistogram(cloud_dirs, bins);
  const std::vector<double> hm = DirectionHistogram(model_dirs, bins);
  // yaw maps cloud directions onto model directions: theta_model = theta_cloud + yaw.
  std::vector<double> corr(static_cast<std::size_t>(bins), 0.0);
  for (int d = 0; d < bins; ++d) {
    double c = 0.0;
    for (int b = 0; b < bins; ++b) c += hc[b] * hm[(b + d) % bins];
    corr[d] = c;
  }
  std::vector<std::pair<double, int>> peaks;  // (-value, bin): sorted best first, ties by bin
  double best = 0.0;
  for (int d = 0; d < bins; ++d) best = std::max(best, corr[d]);
  for (int d = 0; d < bins; ++d) {
    const double l = corr[(d + bins - 1) % bins];
    const double r = corr[(d + 1) % bins];
    if (corr[d] >= l && corr[d] > r && corr[d] >= kMinPeakShare * best) {
      peaks.emplace_back(-corr[d], d);
    }
  }
  std::sort(peaks.begin(), peaks.end());
  std::vector<double> yaws;
  for (const auto& [neg, d] : peaks) {
    const double l = corr[(d + bins - 1) % bins];
    const double c = -neg;
    const double r = corr[(d + 1) % bins];
    const double denom = l - 2.0 * c + r;
    const double offset = denom < 0.0 ? 0.5 * (l - r) / denom : 0.0;  // parabola vertex
    const double yaw = (d + offset) * bin;
    bool near = false;
    for (double y : yaws) {
      const double diff = std::abs(core::WrapAngle(2.0 * (yaw - y))) / 2.0;  // mod pi
      if (diff < kPeakSeparationRad) near = true;
    }
    if (near) continue;
    yaws.push_back(yaw);
    if (static_cast<int>(yaws.size()) >= options.search_max_rotation_peaks) break;
  }
  return yaws;
}

// Precomputation grids: level h holds, at (x, y), the maximum of the likelihood over base cells
// [x, x + 2^h) x [y, y + 2^h). Indices are shifted by `pad` so that windows starting left of or
// below the map are representable.
struct Pyramid {
  int width = 0;   // base cells
  int height = 0;
  int pad = 0;
  int stride = 0;  // width + pad
  int rows = 0;    // height + pad
  Vec2 origin = Vec2::Zero();
  double resolution = 0.1;
  std::vector<std::vector<float>> levels;

  float At(int h, int x, int y) const {
    const int xi = x + pad;
    const int yi = y + pad;
    if (xi < 0 || yi < 0 || xi >= stride || yi >= rows) return 0.0f;
    return levels[static_cast<std::size_t>(h)][static_cast<std::size_t>(yi) * stride + xi];
  }
};

// The grid's size at step `resolution` (doubles: no int is formed before the size is known).
struct GridSize {
  double width = 0.0;
  double height = 0.0;
  double cells = 0.0;  // with the pad
};

GridSize SizeAt(const WallModel& model, double resolution) {
  const core::Box2 box = model.bounds.Inflated(2.0 * resolution);
  GridSize g;
  g.width = std::ceil((box.max.x() - box.min.x()) / resolution);
  g.height = std::ceil((box.max.y() - box.min.y()) / resolution);
  g.cells = (g.width + (1 << kMaxLevel)) * (g.height + (1 << kMaxLevel));
  return g;
}

Pyramid BuildPyramid(const WallModel& model, const SearchGrid& grid, const AlignOptions& options,
                     int max_level) {
  Pyramid p;
  p.resolution = grid.resolution_m;
  const core::Box2 box = model.bounds.Inflated(2.0 * p.resolution);
  p.origin = box.min;
  p.width = grid.width;
  p.height = grid.height;
  p.pad = 1 << max_level;
  p.stride = p.width + p.pad;
  p.rows = p.height + p.pad;
  const double inv2s2 = 1.0 / (2.0 * options.search_sigma_m * options.search_sigma_m);
  std::vector<float> base(static_cast<std::size_t>(p.stride) * p.rows, 0.0f);
  for (int j = 0; j < p.height; ++j) {
    for (int i = 0; i < p.width; ++i) {
      const Vec2 c = p.origin + Vec2(i + 0.5, j + 0.5) * p.resolution;
      const double d = model.Distance(c);
      base[static_cast<std::size_t>(j + p.pad) * p.stride + i + p.pad] =
          static_cast<float>(std::exp(-d * d * inv2s2));
    }
  }
  p.levels.push_back(std::move(base));
  for (int h = 1; h <= max_level; ++h) {
    const std::vector<float>& prev = p.levels.back();
    const int d = 1 << (h - 1);
    std::vector<float> next(prev.size(), 0.0f);
    for (int y = 0; y < p.rows; ++y) {
      for (int x = 0; x < p.stride; ++x) {
        float m = prev[static_cast<std::size_t>(y) * p.stride + x];
        if (x + d < p.stride) m = std::max(m, prev[static_cast<std::size_t>(y) * p.stride + x + d]);
        if (y + d < p.rows) {
          m = std::max(m, prev[static_cast<std::size_t>(y + d) * p.stride + x]);
          if (x + d < p.stride) {
            m = std::max(m, prev[static_cast<std::size_t>(y + d) * p.stride + x + d]);
          }
        }
        next[static_cast<std::size_t>(y) * p.stride + x] = m;
      }
    }
    p.levels.push_back(std::move(next));
  }
  return p;
}

// One rotation of the scan. A point's pyramid cell at translation (a, b) is its cell + (a, b),
// both counted from the pyramid cell of the rotated centroid at zero translation (k0): the
// translation is (a, b) - k0 cells. So cells and (a, b) stay far below int's range however far
// the cloud's frame is from the sketch's (a graph 1e12 m from its origin overflowed them).
struct RotatedScan {
  double yaw = 0.0;
  std::vector<Eigen::Vector2i> cells;                // each rotated point's cell, less k0
  int a_min = 0, a_max = -1, b_min = 0, b_max = -1;  // translation range, cells
  Vec2 k0 = Vec2::Zero();                            // integers, in cells
};

struct Node {
  double bound = 0.0;
  int rotation = 0;
  int a = 0;
  int b = 0;
  int level = 0;
};

// Best first; ties by rotation, then a, then b (a total order: deterministic).
bool Better(const Node& x, const Node& y) {
  if (x.bound != y.bound) return x.bound > y.bound;
  return std::tie(x.rotation, x.a, x.b) < std::tie(y.rotation, y.a, y.b);
}

double NodeScore(const Pyramid& p, const RotatedScan& scan, int level, int a, int b) {
  double sum = 0.0;
  for (const Eigen::Vector2i& c : scan.cells) sum += p.At(level, c.x() + a, c.y() + b);
  return sum / static_cast<double>(scan.cells.size());
}

bool Apart(const core::Pose2& x, const core::Pose2& y, const AlignOptions& options) {
  return (x.Translation() - y.Translation()).norm() > options.ambiguity_min_distance_m ||
         std::abs(core::WrapAngle(x.yaw_rad - y.yaw_rad)) > options.ambiguity_min_angle_rad;
}

class Search {
 public:
  Search(const Pyramid& pyramid, const std::vector<RotatedScan>& scans, const AlignOptions& options)
      : p_(pyramid), scans_(scans), options_(options) {}

  void Run(int max_level) {
    std::vector<Node> roots;
    const int step = 1 << max_level;
    for (int r = 0; r < static_cast<int>(scans_.size()); ++r) {
      const RotatedScan& s = scans_[static_cast<std::size_t>(r)];
      for (int a = s.a_min; a <= s.a_max; a += step) {
        for (int b = s.b_min; b <= s.b_max; b += step) {
          roots.push_back({NodeScore(p_, s, max_level, a, b), r, a, b, max_level});
        }
      }
    }
    std::sort(roots.begin(), roots.end(), Better);
    for (const Node& n : roots) Visit(n);
  }

  std::vector<PoseHypothesis> Take() { return std::move(found_); }

 private:
  double Threshold() const {
    if (static_cast<int>(found_.size()) < options_.max_hypotheses) return kMinSearchScore;
    return std::max(kMinSearchScore, found_.back().score);
  }

  void Visit(const Node& n) {
    if (n.bound <= Threshold()) return;
    const RotatedScan& s = scans_[static_cast<std::size_t>(n.rotation)];
    if (n.level == 0) {
      Offer(n.bound, s, n.a, n.b);
      return;
    }
    const int half = 1 << (n.level - 1);
    std::vector<Node> children;
    for (int da = 0; da < 2; ++da) {
      for (int db = 0; db < 2; ++db) {
        const int a = n.a + da * half;
        const int b = n.b + db * half;
        if (a > s.a_max || b > s.b_max) continue;
        children.push_back({NodeScore(p_, s, n.level - 1, a, b), n.rotation, a, b, n.level - 1});
      }
    }
    std::sort(children.begin(), children.end(), Better);
    for (const Node& c : children) Visit(c);
  }

  void Offer(double score, const RotatedScan& s, int a, int b) {
    PoseHypothesis h;
    h.T_sketch_cloud = {(a - s.k0.x()) * p_.resolution, (b - s.k0.y()) * p_.resolution,
                        core::WrapAngle(s.yaw)};
    h.score = score;
    // Non-maximum suppression: one hypothesis per neighbourhood, the better one.
    for (const PoseHypothesis& f : found_) {
      if (!Apart(f.T_sketch_cloud, h.T_sketch_cloud, options_) && f.score >= score) return;
    }
    found_.erase(std::remove_if(found_.begin(), found_.end(),
                                [&](const PoseHypothesis& f) {
                                  return !Apart(f.T_sketch_cloud, h.T_sketch_cloud, options_);
                                }),
                 found_.end());
    auto pos = std::upper_bound(
        found_.begin(), found_.end(), h,
        [](const PoseHypothesis& x, const PoseHypothesis& y) { return x.score > y.score; });
    found_.insert(pos, h);
    if (static_cast<int>(found_.size()) > options_.max_hypotheses) found_.pop_back();
  }

  const Pyramid& p_;
  const std::vector<RotatedScan>& scans_;
  const AlignOptions& options_;
  std::vector<PoseHypothesis> found_;  // best first
};

}  // namespace

SearchGrid PlanSearchGrid(const WallModel& model, const AlignOptions& options) {
  SearchGrid grid;
  grid.levels = kMaxLevel + 1;
  const double wanted = std::max(options.search_resolution_m, model.resolution_m);
  double r = wanted;
  GridSize size = SizeAt(model, r);
  const GridSize first = size;
  // The cell count follows 1 / r^2 on a floor much larger than the pad: scale by the square root
  // of the excess, by at least 1 mm, rounded up to the mm.
  const auto fits = [&](const GridSize& g) {
    return g.cells <= static_cast<double>(options.max_search_cells);
  };
  double lo = r;  // does not fit while the loop runs
  while (!fits(size)) {
    lo = r;
    const double next = std::max(
        r * std::sqrt(size.cells / static_cast<double>(options.max_search_cells)), r + 1e-3);
    r = std::ceil(next * 1e3 - 1e-6) / 1e3;
    size = SizeAt(model, r);
  }
  // Bisect back in 1 mm steps between the last step that did not fit and the first that did.
  while (r - lo > 1.5e-3) {
    const double mid = std::ceil(0.5 * (lo + r) * 1e3 - 1e-6) / 1e3;
    const GridSize g = SizeAt(model, mid);
    if (fits(g)) {
      r = mid;
      size = g;
    } else {
      lo = mid;
    }
  }
  grid.resolution_m = r;
  grid.width = static_cast<int>(size.width);
  grid.height = static_cast<int>(size.height);
  grid.cells_per_level = static_cast<std::size_t>(size.cells);
  if (r > options.search_resolution_m) {
    if (r == model.resolution_m) {
      grid.note = "search_resolution_m " + core::FormatNumber(r) + " (not " +
                  core::FormatNumber(options.search_resolution_m) +
                  "): the field's resolution, as the search scores field cells";
    } else {
      grid.note = "search_resolution_m " + core::FormatNumber(r) + " (not " +
                  core::FormatNumber(wanted) + "): at " + core::FormatNumber(wanted) +
                  " m the search grids would hold " +
                  std::to_string(static_cast<long long>(first.cells)) +
                  " cells per level, more than max_search_cells " +
                  std::to_string(options.max_search_cells);
    }
  }
  return grid;
}

std::vector<PoseHypothesis> GlobalSearch(const WallModel& model, const PreprocessedCloud& cloud,
                                         const AlignOptions& options) {
  if (cloud.points.empty() || model.segments.empty()) return {};
  const std::vector<Vec2> pts = Subsample(cloud.points, options.search_max_points);
  // Normals of all points for the direction histogram (cheap, and steadier).
  const std::vector<double> peaks = RotationPeaks(model, cloud.normals, options);

  const Pyramid pyramid = BuildPyramid(model, PlanSearchGrid(model, options), options, kMaxLevel);
  Vec2 centroid = Vec2::Zero();
  for (const Vec2& q : pts) centroid += q;
  centroid /= static_cast<double>(pts.size());
  std::vector<RotatedScan> scans;
  for (double peak : peaks) {
    for (double yaw : {peak, peak + kPi}) {
      RotatedScan s;
      s.yaw = core::WrapAngle(yaw);
      const Eigen::Matrix2d R = Eigen::Rotation2Dd(s.yaw).matrix();
      const Vec2 rc = R * centroid;
      const Vec2 rc_cell = (rc - pyramid.origin) / pyramid.resolution;
      s.k0 = Vec2(std::floor(rc_cell.x()), std::floor(rc_cell.y()));
      // Points are within 2e6 m of each other (ReadCloud bounds coordinates by 1e6 m) and the
      // search resolution is >= 1 cm: relative cells fit an int (exact: integers in doubles).
      for (const Vec2& q : pts) {
        const Vec2 c = (R * q - pyramid.origin) / pyramid.resolution;
        s.cells.emplace_back(static_cast<int>(std::floor(c.x()) - s.k0.x()),
                             static_cast<int>(std::floor(c.y()) - s.k0.y()));
      }
      // The scan's centroid anywhere inside the model's bounds (within the pyramid's cells).
      s.a_min = static_cast<int>(std::ceil((model.bounds.min.x() - rc.x()) / pyramid.resolution) +
                                 s.k0.x());
      s.a_max = static_cast<int>(std::floor((model.bounds.max.x() - rc.x()) / pyramid.resolution) +
                                 s.k0.x());
      s.b_min = static_cast<int>(std::ceil((model.bounds.min.y() - rc.y()) / pyramid.resolution) +
                                 s.k0.y());
      s.b_max = static_cast<int>(std::floor((model.bounds.max.y() - rc.y()) / pyramid.resolution) +
                                 s.k0.y());
      scans.push_back(std::move(s));
    }
  }
  Search search(pyramid, scans, options);
  search.Run(kMaxLevel);
  std::vector<PoseHypothesis> found = search.Take();
  // The histogram's rotation is good to a bin or two; polish each hypothesis over yaw (about the
  // scan's centroid, so that the centroid stays put) and +-2 translation cells, on the finest grid.
  for (PoseHypothesis& h : found) {
    const Pose2 start = h.T_sketch_cloud;
    const Vec2 c_sketch = start * centroid;
    for (int k = -kPolishSteps; k <= kPolishSteps; ++k) {
      const double yaw = start.yaw_rad + k * kPolishStepRad;
      const Eigen::Matrix2d R = Eigen::Rotation2Dd(yaw).matrix();
      const Vec2 t0 = c_sketch - R * centroid;
      for (int da = -2; da <= 2; ++da) {
        for (int db = -2; db <= 2; ++db) {
          const Vec2 t = t0 + Vec2(da, db) * pyramid.resolution;
          double sum = 0.0;
          for (const Vec2& q : pts) {
            const Vec2 cell = (R * q + t - pyramid.origin) / pyramid.resolution;
            sum += pyramid.At(0, static_cast<int>(std::floor(cell.x())),
                              static_cast<int>(std::floor(cell.y())));
          }
          const double score = sum / static_cast<double>(pts.size());
          if (score > h.score) {  // strict: ties keep the earlier (k, da, db)
            h.score = score;
            h.T_sketch_cloud = {t.x(), t.y(), core::WrapAngle(yaw)};
          }
        }
      }
    }
  }
  std::stable_sort(found.begin(), found.end(), [](const PoseHypothesis& a, const PoseHypothesis& b) {
    return a.score > b.score;
  });
  return found;
}

}  // namespace sketchnav::align
