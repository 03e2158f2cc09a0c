#include "sketchnav/map/inflation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "edt1d.hpp"
#include "sketchnav/core/internal/option_format.hpp"
#include "sketchnav/core/numeric.hpp"

namespace sketchnav::map {
namespace {

using core::internal::FieldMessage;

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

namespace internal {

// Felzenszwalb-Huttenlocher 1D squared distance transform of samples f[0..n) (f = +inf means "no
// parabola"): d[q] = min_p (q - p)^2 + f[p]. v, z are scratch of size n and n + 1.
void SquaredDistance1D(const double* f, int n, double* d, int* v, double* z) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    // Pop the envelope's parabolas that the one rooted at q hides; z[0] = -inf stops the loop.
    double s = 0.0;
    while (true) {
      const int p = v[k];
      s = ((f[q] + static_cast<double>(q) * q) - (f[p] + static_cast<double>(p) * p)) /
          (2.0 * (q - p));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  if (k < 0) {
    std::fill(d, d + n, kInf);
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < q) ++j;
    const double dq = q - v[j];
    d[q] = dq * dq + f[v[j]];
  }
}

}  // namespace internal

namespace {
using internal::SquaredDistance1D;
}  // namespace

core::Status DynamicLayerOptions::Validate() const {
  if (!(beta >= 0.0) || !std::isfinite(beta)) {
    return core::BadInput(FieldMessage("beta", beta, "must be >= 0 and finite"));
  }
  if (!(alpha >= 0.0) || !std::isfinite(alpha)) {
    return core::BadInput(FieldMessage("alpha", alpha, "must be >= 0 and finite"));
  }
  if (!(r_ins_m >= 0.0) || !std::isfinite(r_ins_m)) {
    return core::BadInput(FieldMessage("r_ins_m", r_ins_m, "must be >= 0 and finite"));
  }
  if (!(r_inf_m >= r_ins_m) || !std::isfinite(r_inf_m)) {
    return core::BadInput(FieldMessage(
        "r_inf_m", r_inf_m, "must be >= r_ins_m (" + core::internal::Num(r_ins_m) + ")"));
  }
  if (!(c_lethal > 0.0) || !std::isfinite(c_lethal)) {
    return core::BadInput(FieldMessage("c_lethal", c_lethal, "must be > 0 and finite"));
  }
  if (!std::isfinite(k_d)) return core::BadInput(FieldMessage("k_d", k_d, "must be finite"));
  if (!(k_t >= 0.0) || !std::isfinite(k_t)) {
    return core::BadInput(FieldMessage("k_t", k_t, "must be >= 0 and finite"));
  }
  if (window < 1 || window > 32) {
    return core::BadInput(FieldMessage("window", window, "must be in [1, 32]"));
  }
  return core::Status::Ok();
}

namespace {

// `a` intersected with `b` (empty as {0, 0, 0, 0}).
CellWindow Intersect(const CellWindow& a, const CellWindow& b) {
  const CellWindow c{std::max(a.x_min, b.x_min), std::max(a.y_min, b.y_min),
                     std::min(a.x_max, b.x_max), std::min(a.y_max, b.y_max)};
  if (c.Empty()) return {0, 0, 0, 0};
  return c;
}

// Buffers of SquaredDistances, grown on demand and reused.
struct EdtScratch {
  std::vector<std::int32_t>& column;
  std::vector<double>& f;
  std::vector<double>& d;
  std::vector<double>& z;
  std::vector<int>& v;
};

// Squared distances, in cells, from every cell of `out` to the nearest occupied cell of `edt`
// (out inside edt, both clipped and non-empty), exact whenever they are <= cap^2; larger ones come
// out as some value > cap^2 or +infinity. emit(x, y, d2) receives them row by row (grid cells).
//
// Pass 1 runs down and up the columns with a running count (the 1D distance along a column is a
// plain scan, and row by row it vectorises), capped at cap + 1. Pass 2 is the Felzenszwalb-
// Huttenlocher lower envelope along each row of `out`, over the columns whose vertical distance
// is <= cap: an obstacle within cap cells of a cell is within cap rows of it, so it is among them.
// With cap >= the height of `edt` nothing is capped and the transform is the exact one.
template <typename Emit>
void SquaredDistances(const OccupancyGrid& occupancy, const CellWindow& edt, const CellWindow& out,
                      int cap, EdtScratch& s, Emit emit) {
  const int nx = edt.x_max - edt.x_min;
  const int rows = out.y_max - out.y_min;
  const std::int32_t far = cap + 1;
  const std::size_t row_len = static_cast<std::size_t>(nx);
  const std::size_t need = row_len * (static_cast<std::size_t>(rows) + 1);
  if (s.column.size() < need) s.column.resize(need);
  std::int32_t* col = s.column.data();
  std::int32_t* cur = col + row_len * static_cast<std::size_t>(rows);  // the running row
  const std::size_t width = static_cast<std::size_t>(occupancy.width());
  const std::uint8_t* occ = occupancy.data().data();
  auto occ_row = [&](int y) {
    return occ + static_cast<std::size_t>(y) * width + static_cast<std::size_t>(edt.x_min);
  };
  std::fill(cur, cur + nx, far);
  for (int y = edt.y_min; y < out.y_max; ++y) {
    const std::uint8_t* o = occ_row(y);
    for (int x = 0; x < nx; ++x) cur[x] = o[x] != 0 ? 0 : std::min(cur[x] + 1, far);
    if (y >= out.y_min) {
      std::copy(cur, cur + nx, col + row_len * static_cast<std::size_t>(y - out.y_min));
    }
  }
  std::fill(cur, cur + nx, far);
  for (int y = edt.y_max - 1; y >= out.y_min; --y) {
    const std::uint8_t* o = occ_row(y);
    for (int x = 0; x < nx; ++x) cur[x] = o[x] != 0 ? 0 : std::min(cur[x] + 1, far);
    if (y < out.y_max) {
      std::int32_t* g = col + row_len * static_cast<std::size_t>(y - out.y_min);
      for (int x = 0; x < nx; ++x) g[x] = std::min(g[x], cur[x]);
    }
  }
  if (s.f.size() < row_len) {
    s.f.resize(row_len);
    s.d.resize(row_len);
    s.v.resize(row_len);
    s.z.resize(row_len + 1);
  }
  const int x0 = out.x_min - edt.x_min;
  const int x1 = out.x_max - edt.x_min;
  for (int r = 0; r < rows; ++r) {
    const std::int32_t* g = col + row_len * static_cast<std::size_t>(r);
    bool any = false;
    for (int x = 0; x < nx; ++x) {
      const bool root = g[x] <= cap;
      any = any || root;
      s.f[static_cast<std::size_t>(x)] =
          root ? static_cast<double>(g[x]) * static_cast<double>(g[x]) : kInf;
    }
    const int y = out.y_min + r;
    if (!any) {
      for (int x = x0; x < x1; ++x) emit(edt.x_min + x, y, kInf);
      continue;
    }
    SquaredDistance1D(s.f.data(), nx, s.d.data(), s.v.data(), s.z.data());
    for (int x = x0; x < x1; ++x) emit(edt.x_min + x, y, s.d[static_cast<std::size_t>(x)]);
  }
}

// C_base of a cell at squared distance d2 (cells^2; 0: an occupied cell) from the nearest
// occupied cell; the distance is rounded to float first, exactly as the whole-grid transform
// stores it.
float BaseCostAtSquaredDistance(double d2, double resolution_m, const DynamicLayerOptions& o) {
  if (d2 == 0.0) return static_cast<float>(BaseCost(true, 0.0, o));
  const float d_m = static_cast<float>(std::sqrt(d2) * resolution_m);
  return static_cast<float>(BaseCost(false, d_m, o));
}

// The squared distances a BaseCostTable holds at most (4 MB): every one within 1024 cells (51 m
// at 5 cm). A wider margin (a large r_inf) computes the rest by formula rather than a table of
// margin^2 entries, which for r_inf = 1 km at 5 cm would take 1.6 GB.
constexpr std::size_t kMaxBaseTableEntries = std::size_t{1} << 20;

// C_base by squared distance in cells: entry k for d2 = k, for k in 0..min(margin^2,
// kMaxBaseTableEntries - 1).
std::vector<float> BaseCostTable(double resolution_m, int margin, const DynamicLayerOptions& o) {
  const std::size_t n =
      std::min(static_cast<std::size_t>(margin) * static_cast<std::size_t>(margin) + 1,
               kMaxBaseTableEntries);
  std::vector<float> table(n);
  for (std::size_t k = 0; k < n; ++k) {
    table[k] = BaseCostAtSquaredDistance(static_cast<double>(k), resolution_m, o);
  }
  return table;
}

// C_base at squared distance d2 (a whole number, from the distance transform) within `margin`
// cells: from `table` (BaseCostTable), by formula past its end, 0 beyond the margin.
float BaseCostOf(const std::vector<float>& table, double d2, int margin, double resolution_m,
                 const DynamicLayerOptions& o) {
  if (d2 < static_cast<double>(table.size())) return table[static_cast<std::size_t>(d2)];
  const double m = static_cast<double>(margin);
  return d2 <= m * m ? BaseCostAtSquaredDistance(d2, resolution_m, o) : 0.0f;
}

// S of docs/method.md sec. 2 for one cell: the sum of the valid non-zero scores of its ring of W
// slots (bit k of `nonzero`: slot k holds one; zero scores are not stored), in chronological
// order from `oldest`, the slot the next score will overwrite, in double precision.
double ChronologicalScoreSum(const float* ring, std::uint32_t nonzero, int oldest, int W) {
  double s = 0.0;
  for (int j = 0, k = oldest; j < W; ++j, k = k + 1 == W ? 0 : k + 1) {
    if ((nonzero >> k) & 1u) s += ring[k];
  }
  return s;
}

}  // namespace

int InflationMarginCells(const GridGeometry& geometry, const DynamicLayerOptions& options) {
  const double diagonal = std::ceil(
      std::hypot(static_cast<double>(geometry.width), static_cast<double>(geometry.height)));
  return core::SaturatingCast<int>(std::ceil(options.r_inf_m / geometry.resolution_m) + 1.0, 1,
                                   static_cast<int>(diagonal) + 1);
}

Grid2D<float> DistanceTransform(const OccupancyGrid& occupancy) {
  return DistanceTransform(occupancy, occupancy.geometry().Full());
}

Grid2D<float> DistanceTransform(const OccupancyGrid& occupancy, const CellWindow& window) {
  const GridGeometry& g = occupancy.geometry();
  Grid2D<float> out(g, std::numeric_limits<float>::infinity());
  const CellWindow w = g.Clip(window);
  if (w.Empty()) return out;
  std::vector<std::int32_t> column;
  std::vector<double> f, d, z;
  std::vector<int> v;
  EdtScratch scratch{column, f, d, z, v};
  const double res = g.resolution_m;
  float* o = out.data().data();
  const std::size_t width = static_cast<std::size_t>(g.width);
  SquaredDistances(occupancy, w, w, w.y_max - w.y_min, scratch, [&](int x, int y, double d2) {
    o[static_cast<std::size_t>(y) * width + static_cast<std::size_t>(x)] =
        d2 == kInf ? std::numeric_limits<float>::infinity()
                   : static_cast<float>(std::sqrt(d2) * res);
  });
  return out;
}

double InflationCost(double d_m, const DynamicLayerOptions& options) {
  // docs/method.md sec. 2, C_inf
  if (!(d_m <= options.r_inf_m)) return 0.0;
  return options.beta * std::exp(-options.alpha * (d_m - options.r_ins_m));
}

double BaseCost(bool occupied, double d_m, const DynamicLayerOptions& options) {
  // docs/method.md sec. 2, C_base = min(C_lethal, C_obs + C_inf)
  const double c_obs = occupied ? options.c_lethal : 0.0;
  return std::min(options.c_lethal, c_obs + InflationCost(d_m, options));
}

CostGrid ComputeBaseCost(const OccupancyGrid& occupancy, const CellWindow& window,
                         const DynamicLayerOptions& options) {
  SKETCHNAV_CHECK(options.Validate().ok());
  const GridGeometry& g = occupancy.geometry();
  CostGrid base(g, 0.0f);
  const CellWindow w = g.Clip(window);
  if (w.Empty()) return base;
  const int margin = InflationMarginCells(g, options);
  const std::vector<float> table = BaseCostTable(g.resolution_m, margin, options);
  std::vector<std::int32_t> column;
  std::vector<double> f, d, z;
  std::vector<int> v;
  EdtScratch scratch{column, f, d, z, v};
  float* b = base.data().data();
  const std::size_t width = static_cast<std::size_t>(g.width);
  SquaredDistances(occupancy, g.Clip(w.Inflated(margin)), w, margin, scratch,
                   [&](int x, int y, double d2) {
                     b[static_cast<std::size_t>(y) * width + static_cast<std::size_t>(x)] =
                         BaseCostOf(table, d2, margin, g.resolution_m, options);
                   });
  return base;
}

DynamicLayer::DynamicLayer(const GridGeometry& geometry, const DynamicLayerOptions& options)
    : options_(options),
      base_(geometry, 0.0f),
      trend_(geometry, 0.0f),
      dyn_(geometry, 0.0f),
      observed_(geometry.Size(), 0),
      scores_(geometry.Size() * static_cast<std::size_t>(options.window), 0.0f),
      valid_(geometry.Size(), 0),
      head_(geometry.Size(), 0),
      nonzero_(geometry.Size(), 0),
      rest_(geometry.Size(), 0),
      margin_(InflationMarginCells(geometry, options)),
      base_table_(BaseCostTable(geometry.resolution_m, margin_, options)) {}

core::Result<DynamicLayer> DynamicLayer::Create(const GridGeometry& geometry,
                                                const DynamicLayerOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(geometry.Validate());
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  return DynamicLayer(geometry, options);
}

core::Status DynamicLayer::Update(const OccupancyGrid& occupancy, const CellWindow& window) {
  return Update(occupancy, window, window);
}

core::Status DynamicLayer::Update(const OccupancyGrid& occupancy, const CellWindow& window,
                                  const CellWindow& changed) {
  const GridGeometry& a = occupancy.geometry();
  const GridGeometry& b = geometry();
  if (a != b) {
    return core::BadInput("occupancy grid: geometry differs from the dynamic layer's");
  }
  written_rows_.clear();
  const CellWindow w = b.Clip(window);
  if (w.Empty()) return core::Status::Ok();
  const CellWindow region =
      changed.Empty() ? CellWindow{0, 0, 0, 0} : Intersect(w, changed.Inflated(margin_));
  if (!region.Empty()) ComputeRegionBase(occupancy, region);
  Step(w, region, region_base_.data());
  return core::Status::Ok();
}

void DynamicLayer::ComputeRegionBase(const OccupancyGrid& occupancy, const CellWindow& region) {
  const GridGeometry& g = geometry();
  const int nx = region.x_max - region.x_min;
  const std::size_t n =
      static_cast<std::size_t>(nx) * static_cast<std::size_t>(region.y_max - region.y_min);
  if (region_base_.size() < n) region_base_.resize(n);
  float* out = region_base_.data();
  const double res = g.resolution_m;
  EdtScratch scratch{column_, f_, d_, z_, v_};
  SquaredDistances(occupancy, g.Clip(region.Inflated(margin_)), region, margin_, scratch,
                   [&](int x, int y, double d2) {
                     out[static_cast<std::size_t>(y - region.y_min) * static_cast<std::size_t>(nx) +
                         static_cast<std::size_t>(x - region.x_min)] =
                         BaseCostOf(base_table_, d2, margin_, res, options_);
                   });
}

core::Status DynamicLayer::UpdateFromBase(const CostGrid& base, const CellWindow& window) {
  const GridGeometry& a = base.geometry();
  const GridGeometry& b = geometry();
  if (a != b) {
    return core::BadInput("base cost grid: geometry differs from the dynamic layer's");
  }
  written_rows_.clear();
  const CellWindow w = b.Clip(window);
  if (w.Empty()) return core::Status::Ok();
  // The whole window is the recomputed region, its C_base read straight from `base`.
  for (int y = w.y_min; y < w.y_max; ++y) {
    const CellWindow row{w.x_min, y, w.x_max, y + 1};
    Step(row, row, &base[b.Index({w.x_min, y})]);
  }
  return core::Status::Ok();
}

void DynamicLayer::Step(const CellWindow& window, const CellWindow& region,
                        const float* region_base) {
  const std::size_t width = static_cast<std::size_t>(geometry().width);
  const int W = options_.window;
  const double k_d = options_.k_d;
  const double k_t = options_.k_t;
  const double c_lethal = options_.c_lethal;
  const std::uint32_t all_valid = W == 32 ? ~0u : (1u << W) - 1u;
  // One time step of cell i with C_base c (docs/method.md sec. 2). Scores of exactly 0 (a cell
  // whose C_base did not change: almost every cell of a typical update) are not stored; only the
  // `nonzero_` bit says so. Summing only the non-zero valid scores gives the same bits as summing
  // all of them (the sum starts at +0 and adding +-0 to it changes nothing).
  auto step_cell = [&](std::size_t i, float c) {
    const std::uint8_t slot = head_[i];
    const std::uint32_t bit = 1u << slot;
    if (observed_[i] != 0 && c == base_[i] && (nonzero_[i] & ~bit) == 0) {
      // The common case, taken out of the general one below with the same result: C_base did not
      // change (score 0) and no other valid score is non-zero, so S = 0 and C_trend = 0.
      valid_[i] |= bit;
      nonzero_[i] = 0;
      head_[i] = static_cast<std::uint8_t>(slot + 1 == W ? 0 : slot + 1);
      trend_[i] = 0.0f;
      dyn_[i] = static_cast<float>(std::min(c_lethal, static_cast<double>(c)));
      rest_[i] = valid_[i] == all_valid ? 1 : 0;
      return;
    }
    float* ring = &scores_[i * static_cast<std::size_t>(W)];
    if (observed_[i] != 0) {
      // docs/method.md sec. 2, dC and its score k_d * dC.
      const float score = static_cast<float>(k_d * (static_cast<double>(c) - base_[i]));
      valid_[i] |= bit;
      if (score != 0.0f) {
        ring[slot] = score;
        nonzero_[i] |= bit;
      } else {
        nonzero_[i] &= ~bit;
      }
    } else {
      valid_[i] &= ~bit;  // a cell's first observation has no score
      nonzero_[i] &= ~bit;
    }
    const int next = slot + 1 == W ? 0 : slot + 1;
    head_[i] = static_cast<std::uint8_t>(next);
    observed_[i] = 1;
    base_[i] = c;
    // docs/method.md sec. 2, S, Sbar (mean of the valid scores), C_trend, C_dyn. S sums the ring in
    // chronological order, oldest score (the new head) first: a cell at rest skips its steps
    // without advancing its head (see below), which rotates its ring of zeros but not the order
    // in which its later scores are summed.
    double c_trend = 0.0;
    const std::uint32_t nz = nonzero_[i];
    if (nz != 0) {
      const double s = ChronologicalScoreSum(ring, nz, next, W);
      int n_valid = 0;
      for (std::uint32_t v = valid_[i]; v != 0; v &= v - 1) ++n_valid;
      c_trend = std::max(0.0, k_t * (s / n_valid));
    }
    trend_[i] = static_cast<float>(c_trend);
    dyn_[i] = static_cast<float>(std::min(c_lethal, static_cast<double>(c) + c_trend));
    rest_[i] = nz == 0 && valid_[i] == all_valid ? 1 : 0;
  };
  // A cell at rest (observed, every score of its window valid and zero) whose C_base does not
  // change would take a step that changes nothing but its head: valid and zero again, C_trend 0,
  // C_dyn = min(C_lethal, C_base) as it already is. It is skipped; outside the recomputed region
  // (C_base unchanged) whole runs of such cells are skipped eight at a time.
  const std::uint8_t* rest = rest_.data();
  constexpr std::uint64_t kAllRest = 0x0101010101010101ull;
  // One call site, so step_cell is inlined; the region test is two compares per cell.
  const int rnx = region.x_max - region.x_min;
  for (int y = window.y_min; y < window.y_max; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * width;
    const bool in_rows = y >= region.y_min && y < region.y_max && rnx > 0;
    const int rx0 = in_rows ? region.x_min : window.x_max;
    const int rx1 = in_rows ? region.x_max : window.x_max;
    const float* rb = in_rows ? region_base + static_cast<std::size_t>(y - region.y_min) *
                                                  static_cast<std::size_t>(rnx)
                              : nullptr;
    int x = window.x_min;
    int first = window.x_max;  // the row's first and last stepped cell (written_rows_)
    int last = window.x_max;
    while (x < window.x_max) {
      const std::size_t i = row + static_cast<std::size_t>(x);
      if (x >= rx0 && x < rx1) {
        const float c = rb[x - rx0];
        if (rest[i] == 0 || c != base_[i]) {
          step_cell(i, c);
          first = std::min(first, x);
          last = x;
        }
        ++x;
        continue;
      }
      if (x + 8 <= window.x_max && (x + 8 <= rx0 || x >= rx1)) {
        std::uint64_t eight;
        std::memcpy(&eight, rest + i, sizeof(eight));
        if (eight == kAllRest) {
          x += 8;
          continue;
        }
      }
      if (rest[i] == 0) {
        step_cell(i, base_[i]);
        first = std::min(first, x);
        last = x;
      }
      ++x;
    }
    if (first < window.x_max) written_rows_.push_back({first, y, last + 1, y + 1});
  }
}

double DynamicLayer::Score(const Cell& c) const {
  const std::size_t i = geometry().Index(c);
  const float* ring = &scores_[i * static_cast<std::size_t>(options_.window)];
  return ChronologicalScoreSum(ring, nonzero_[i], head_[i], options_.window);  // as Step sums
}

int DynamicLayer::ValidScores(const Cell& c) const {
  const std::size_t i = geometry().Index(c);
  int n = 0;
  for (int k = 0; k < options_.window; ++k) n += static_cast<int>((valid_[i] >> k) & 1u);
  return n;
}

}  // namespace sketchnav::map
