#include "sketchnav/map/inflation.hpp"

#include <algorithm>
#include <cmath>

#include "edt1d.hpp"
#include "format.hpp"

namespace sketchnav::map {
namespace {

using internal::FieldMessage;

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
    return core::BadInput(
        FieldMessage("r_inf_m", r_inf_m, "must be >= r_ins_m (" + internal::Num(r_ins_m) + ")"));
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

Grid2D<float> DistanceTransform(const OccupancyGrid& occupancy) {
  return DistanceTransform(occupancy, occupancy.geometry().Full());
}

Grid2D<float> DistanceTransform(const OccupancyGrid& occupancy, const CellWindow& window) {
  const GridGeometry& g = occupancy.geometry();
  Grid2D<float> out(g, std::numeric_limits<float>::infinity());
  const CellWindow w = g.Clip(window);
  if (w.Empty()) return out;
  const int nx = w.x_max - w.x_min;
  const int ny = w.y_max - w.y_min;
  const int n = std::max(nx, ny);
  std::vector<double> f(static_cast<std::size_t>(n)), d(static_cast<std::size_t>(n));
  std::vector<int> v(static_cast<std::size_t>(n));
  std::vector<double> z(static_cast<std::size_t>(n) + 1);
  // Squared distances in cell units, window-local, row-major.
  std::vector<double> sq(static_cast<std::size_t>(nx) * ny);
  // Pass 1: along x in every row.
  for (int y = 0; y < ny; ++y) {
    for (int x = 0; x < nx; ++x) {
      f[x] = occupancy.at(w.x_min + x, w.y_min + y) != 0 ? 0.0 : kInf;
    }
    SquaredDistance1D(f.data(), nx, d.data(), v.data(), z.data());
    std::copy(d.begin(), d.begin() + nx, sq.begin() + static_cast<std::ptrdiff_t>(y) * nx);
  }
  // Pass 2: along y in every column.
  const double res = g.resolution_m;
  for (int x = 0; x < nx; ++x) {
    for (int y = 0; y < ny; ++y) f[y] = sq[static_cast<std::size_t>(y) * nx + x];
    SquaredDistance1D(f.data(), ny, d.data(), v.data(), z.data());
    for (int y = 0; y < ny; ++y) {
      out.at(w.x_min + x, w.y_min + y) = d[y] == kInf ? std::numeric_limits<float>::infinity()
                                                      : static_cast<float>(std::sqrt(d[y]) * res);
    }
  }
  return out;
}

double InflationCost(double d_m, const DynamicLayerOptions& options) {
  // METHOD.md sec. 2, C_inf
  if (!(d_m <= options.r_inf_m)) return 0.0;
  return options.beta * std::exp(-options.alpha * (d_m - options.r_ins_m));
}

double BaseCost(bool occupied, double d_m, const DynamicLayerOptions& options) {
  // METHOD.md sec. 2, C_base = min(C_lethal, C_obs + C_inf)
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
  const int margin = static_cast<int>(std::ceil(options.r_inf_m / g.resolution_m)) + 1;
  const Grid2D<float> dist = DistanceTransform(occupancy, w.Inflated(margin));
  for (int y = w.y_min; y < w.y_max; ++y) {
    for (int x = w.x_min; x < w.x_max; ++x) {
      base.at(x, y) = static_cast<float>(BaseCost(occupancy.at(x, y) != 0, dist.at(x, y), options));
    }
  }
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
      head_(geometry.Size(), 0) {}

core::Result<DynamicLayer> DynamicLayer::Create(const GridGeometry& geometry,
                                                const DynamicLayerOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(geometry.Validate());
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  return DynamicLayer(geometry, options);
}

core::Status DynamicLayer::Update(const OccupancyGrid& occupancy, const CellWindow& window) {
  const GridGeometry& a = occupancy.geometry();
  const GridGeometry& b = geometry();
  if (a != b) {
    return core::BadInput("occupancy grid: geometry differs from the dynamic layer's");
  }
  return UpdateFromBase(ComputeBaseCost(occupancy, window, options_), window);
}

core::Status DynamicLayer::UpdateFromBase(const CostGrid& base, const CellWindow& window) {
  const GridGeometry& a = base.geometry();
  const GridGeometry& b = geometry();
  if (a != b) {
    return core::BadInput("base cost grid: geometry differs from the dynamic layer's");
  }
  const CellWindow w = b.Clip(window);
  const int W = options_.window;
  for (int y = w.y_min; y < w.y_max; ++y) {
    for (int x = w.x_min; x < w.x_max; ++x) {
      const std::size_t i = b.Index({x, y});
      const double c_base = base[i];
      // METHOD.md sec. 2, dC and its score k_d * dC (invalid on a cell's first observation).
      const std::uint32_t slot_bit = 1u << head_[i];
      float* ring = &scores_[i * static_cast<std::size_t>(W)];
      if (observed_[i] != 0) {
        ring[head_[i]] = static_cast<float>(options_.k_d * (c_base - base_[i]));
        valid_[i] |= slot_bit;
      } else {
        ring[head_[i]] = 0.0f;
        valid_[i] &= ~slot_bit;
      }
      head_[i] = static_cast<std::uint8_t>((head_[i] + 1) % W);
      observed_[i] = 1;
      base_[i] = static_cast<float>(c_base);
      // METHOD.md sec. 2, S, Sbar (mean of the valid scores), C_trend, C_dyn.
      double s = 0.0;
      int n_valid = 0;
      for (int k = 0; k < W; ++k) {
        if ((valid_[i] >> k) & 1u) {
          s += ring[k];
          ++n_valid;
        }
      }
      const double s_bar = n_valid > 0 ? s / n_valid : 0.0;
      const double c_trend = std::max(0.0, options_.k_t * s_bar);
      trend_[i] = static_cast<float>(c_trend);
      dyn_[i] = static_cast<float>(std::min(options_.c_lethal, c_base + c_trend));
    }
  }
  return core::Status::Ok();
}

double DynamicLayer::Score(const Cell& c) const {
  const std::size_t i = geometry().Index(c);
  const float* ring = &scores_[i * static_cast<std::size_t>(options_.window)];
  double s = 0.0;
  for (int k = 0; k < options_.window; ++k) {
    if ((valid_[i] >> k) & 1u) s += ring[k];
  }
  return s;
}

int DynamicLayer::ValidScores(const Cell& c) const {
  const std::size_t i = geometry().Index(c);
  int n = 0;
  for (int k = 0; k < options_.window; ++k) n += static_cast<int>((valid_[i] >> k) & 1u);
  return n;
}

}  // namespace sketchnav::map
