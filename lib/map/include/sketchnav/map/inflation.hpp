#pragma once
/// @file
/// The dynamic traversability layer of docs/method.md sec. 2: exact Euclidean distance transform of
/// an occupancy grid, exponential inflation C_inf, base cost C_base, the temporal trend term over a
/// sliding window of W updates per cell, and C_dyn. Updates touch only a given window of cells
/// (nav2's contract: bounds first, then costs inside them). All functions are deterministic.

#include <cstdint>
#include <limits>
#include <vector>

#include "sketchnav/core/status.hpp"
#include "sketchnav/map/grid2d.hpp"

namespace sketchnav::map {

/// Parameters of the dynamic layer (docs/method.md sec. 2). Costs are in the grid's cost units.
struct DynamicLayerOptions {
  /// Inflation cost at d = r_ins (cost units); >= 0. Default 200 (below lethal 254, so the ring
  /// just outside the inscribed radius is expensive but not forbidden).
  double beta = 200.0;
  /// Inflation decay rate, 1/m; >= 0. Default 5: the cost halves every ~0.14 m.
  double alpha = 5.0;
  /// UAV inscribed radius r_ins, metres; >= 0. Default 0.25 m.
  double r_ins_m = 0.25;
  /// Inflation radius r_inf, metres; >= r_ins_m. Beyond it C_inf = 0. Default 1.0 m.
  double r_inf_m = 1.0;
  /// Lethal cost C_lethal (also C_obs of an occupied cell); > 0. Default 254.
  double c_lethal = kDefaultLethalCost;
  /// Score gain k_d applied to each cost change dC; finite. Default 1.
  double k_d = 1.0;
  /// Trend gain k_t applied to the mean score; >= 0. Default 1. 0 disables the trend term.
  double k_t = 1.0;
  /// Sliding window length W, in updates of a cell; in [1, 32]. Default 5.
  int window = 5;

  /// Ok, or the first violated rule: "<field> = <value>: <rule>".
  core::Status Validate() const;
};

/// docs/method.md sec. 2, d(x): exact Euclidean distance (metres) from every cell centre to the
/// centre of the nearest occupied cell (occupied: value != 0); 0 on occupied cells; +infinity when
/// the grid has no occupied cell. A scan down and up every column, then the
/// Felzenszwalb-Huttenlocher (2012) 1D lower envelope along every row: O(width * height), exact
/// (integer squared distances).
Grid2D<float> DistanceTransform(const OccupancyGrid& occupancy);

/// As DistanceTransform, but computed only over `window` (clipped to the grid); cells outside it
/// are +infinity and only obstacles inside `window` count. Used for local updates: pass the update
/// window inflated by ceil(r_inf / resolution) + 1 cells and the distances inside the update
/// window are exact up to r_inf.
Grid2D<float> DistanceTransform(const OccupancyGrid& occupancy, const CellWindow& window);

/// The inflation margin of `options` on `geometry`, in cells: ceil(r_inf / resolution) + 1, but
/// at most the grid's diagonal + 1 (no two cells of the grid are farther apart, so a larger
/// margin changes no cost, and r_inf may be any finite value). Every cell farther than this from
/// an occupied cell has C_inf = 0, so an occupancy change moves C_base only within this many
/// cells of it. Precondition: both valid (not re-checked).
int InflationMarginCells(const GridGeometry& geometry, const DynamicLayerOptions& options);

/// docs/method.md sec. 2, C_inf(d) = beta * exp(-alpha * (d - r_ins)) for d <= r_inf, else 0.
/// `d_m` in metres (may be +infinity). Precondition: options valid (not re-checked).
double InflationCost(double d_m, const DynamicLayerOptions& options);

/// docs/method.md sec. 2, C_base = min(C_lethal, C_obs + C_inf(d)), with C_obs = C_lethal on an
/// occupied cell and 0 elsewhere.
double BaseCost(bool occupied, double d_m, const DynamicLayerOptions& options);

/// C_base of every cell of `window` (clipped) of `occupancy`; cells outside the window are 0.
/// Distances come from the window inflated by the inflation margin, so values inside `window` are
/// exact (bit for bit those of the whole grid's transform). Precondition: options valid (checked).
/// Allocates a whole grid: DynamicLayer::Update computes the same values into reused buffers.
CostGrid ComputeBaseCost(const OccupancyGrid& occupancy, const CellWindow& window,
                         const DynamicLayerOptions& options);

/// The layer's state over a grid: per cell the last C_base, a ring of the last W scores
/// k_d * dC with validity bits, and the outputs C_trend and C_dyn (docs/method.md sec. 2).
///
/// One call to Update is one time step for every cell of its window; cells outside the window are
/// not touched (their history and outputs stay). A cell's first update has no previous C_base, so
/// its score is invalid; Sbar is the mean of the valid scores among the last W (0 if none).
class DynamicLayer {
 public:
  /// Validates geometry and options; all cells start unobserved with C_dyn = 0.
  static core::Result<DynamicLayer> Create(const GridGeometry& geometry,
                                           const DynamicLayerOptions& options);

  /// One time step over `window` (clipped): C_base from `occupancy` (same geometry, checked),
  /// then the trend. Returns BadInput if the occupancy grid's geometry differs. No allocation once
  /// the layer's buffers have grown to the window's size.
  core::Status Update(const OccupancyGrid& occupancy, const CellWindow& window);

  /// As Update(occupancy, window), but C_base is recomputed only for the cells of `window` within
  /// InflationMarginCells() of `changed`; the other cells of `window` take their time step with
  /// their previous C_base (dC = 0). The result equals Update(occupancy, window) when the caller
  /// keeps the promise: every cell whose C_base is stale (its occupancy, or an occupancy within the
  /// margin, changed since the layer last computed it) lies within the margin of `changed`. That
  /// holds when `changed` contains every cell whose occupancy changed since the previous update and
  /// every update's window covers its own changes grown by the margin, as DynamicMapUpdater does.
  /// An empty `changed` recomputes nothing. Same errors as Update.
  core::Status Update(const OccupancyGrid& occupancy, const CellWindow& window,
                      const CellWindow& changed);

  /// One time step over `window` (clipped) from given C_base values (same geometry, checked):
  ///   dC = C_base(t) - C_base(t-1);  score = k_d * dC;  S = sum of the valid scores of the last W;
  ///   Sbar = S / (number of valid scores);  C_trend = max(0, k_t * Sbar);
  ///   C_dyn = min(C_lethal, C_base + C_trend).
  /// S is summed in chronological order, oldest score first (in double precision).
  core::Status UpdateFromBase(const CostGrid& base, const CellWindow& window);

  const GridGeometry& geometry() const { return base_.geometry(); }
  const DynamicLayerOptions& options() const { return options_; }
  /// Last C_base per cell (0 where never observed).
  const CostGrid& base() const { return base_; }
  /// Last C_trend per cell.
  const CostGrid& trend() const { return trend_; }
  /// Last C_dyn per cell: the layer's output.
  const CostGrid& dyn() const { return dyn_; }
  /// S(x, t) of the last update of `c`: the sum of its valid scores (0 if none).
  double Score(const Cell& c) const;
  /// Number of valid scores in `c`'s window (0..W).
  int ValidScores(const Cell& c) const;
  /// The cells whose outputs (C_base, C_trend, C_dyn) the last Update / UpdateFromBase may have
  /// written, as one-row windows in increasing y, each from the first to the last such cell of
  /// its row (rows with none are left out). Every other cell kept its outputs: cells outside the
  /// window, and cells at rest (observed, all W scores valid and zero) whose C_base did not change.
  const std::vector<CellWindow>& written_rows() const { return written_rows_; }

 private:
  DynamicLayer(const GridGeometry& geometry, const DynamicLayerOptions& options);
  // C_base from `occupancy` over `region` (clipped, non-empty) into region_base_ (row-major over
  // the region), through the bounded transform and base_table_.
  void ComputeRegionBase(const OccupancyGrid& occupancy, const CellWindow& region);
  // The time step of every cell of `window`; cells inside `region` take C_base from `region_base`
  // (row-major over `region`), the others keep theirs.
  void Step(const CellWindow& window, const CellWindow& region, const float* region_base);

  DynamicLayerOptions options_;
  CostGrid base_;
  CostGrid trend_;
  CostGrid dyn_;
  std::vector<std::uint8_t> observed_;  // 1 once a cell has a C_base
  std::vector<float> scores_;           // W per cell, ring
  std::vector<std::uint32_t> valid_;    // bit k: ring slot k holds a valid score
  std::vector<std::uint8_t> head_;      // next ring slot per cell
  std::vector<std::uint32_t> nonzero_;  // bit k: ring slot k holds a valid non-zero score
  std::vector<std::uint8_t> rest_;      // 1: observed, all W scores valid and zero (see Step)
  std::vector<CellWindow> written_rows_;  // see written_rows()
  int margin_ = 0;                      // InflationMarginCells
  std::vector<float> base_table_;       // BaseCostTable: C_base by squared distance in cells
  std::vector<float> region_base_;      // scratch, reused across updates
  std::vector<std::int32_t> column_;    // scratch: capped vertical distances
  std::vector<double> f_, d_, z_;       // scratch of the 1D transform
  std::vector<int> v_;
};

}  // namespace sketchnav::map
