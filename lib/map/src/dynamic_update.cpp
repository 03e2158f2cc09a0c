#include "sketchnav/map/dynamic_update.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "floor_div.hpp"
#include "sketchnav/core/internal/option_format.hpp"

namespace sketchnav::map {
namespace {

using core::internal::FieldMessage;

// Grows the (possibly empty) window `w` to contain cell `c`.
void Extend(CellWindow* w, const Cell& c) {
  if (w->Empty()) {
    *w = {c.x, c.y, c.x + 1, c.y + 1};
    return;
  }
  w->x_min = std::min(w->x_min, c.x);
  w->y_min = std::min(w->y_min, c.y);
  w->x_max = std::max(w->x_max, c.x + 1);
  w->y_max = std::max(w->y_max, c.y + 1);
}

using internal::FloorDiv;

// Cell of a world point, not clipped to the grid (rays start and end outside it), but clamped to
// +-2^30 so the int conversion is defined for any finite point. FloorDiv: the floor of the
// quotient by the resolution, exactly, mostly without the division; inv = 1 / resolution.
inline Cell RawCell(const GridGeometry& g, double inv, const core::Vec2& p) {
  double fx = 0.0;
  double fy = 0.0;
  internal::FloorDiv2(p.x() - g.origin_m.x(), p.y() - g.origin_m.y(), g.resolution_m, inv, &fx,
                      &fy);
  auto to_int = [](double f) {
    return static_cast<int>(std::clamp(f, -1073741824.0, 1073741824.0));
  };
  return {to_int(fx), to_int(fy)};
}

// RawCell from the point already in cell units, (p - origin) / resolution.
inline Cell ScaledCell(const core::Vec2& s) {
  auto to_int = [](double v) {
    return static_cast<int>(std::clamp(internal::Floor(v), -1073741824.0, 1073741824.0));
  };
  return {to_int(s.x()), to_int(s.y())};
}

}  // namespace

core::Status DynamicUpdateOptions::Validate() const {
  if (!std::isfinite(flight_height_m)) {
    return core::BadInput(FieldMessage("flight_height_m", flight_height_m, "must be finite"));
  }
  if (!(band_below_m >= 0.0) || !std::isfinite(band_below_m)) {
    return core::BadInput(FieldMessage("band_below_m", band_below_m, "must be >= 0 and finite"));
  }
  if (!(band_above_m >= 0.0) || !std::isfinite(band_above_m)) {
    return core::BadInput(FieldMessage("band_above_m", band_above_m, "must be >= 0 and finite"));
  }
  if (!(max_range_m > 0.0) || !std::isfinite(max_range_m)) {
    return core::BadInput(FieldMessage("max_range_m", max_range_m, "must be > 0 and finite"));
  }
  if (!(decay_s >= 0.0) || !std::isfinite(decay_s)) {
    return core::BadInput(
        FieldMessage("decay_s", decay_s, "must be 0 (no decay) or > 0, and finite"));
  }
  if (!(neighbour_radius_m >= 0.0) || !std::isfinite(neighbour_radius_m)) {
    return core::BadInput(
        FieldMessage("neighbour_radius_m", neighbour_radius_m, "must be >= 0 and finite"));
  }
  return core::Status::Ok();
}

namespace {

// Amanatides-Woo in cell units from a's cell to b's cell: step to the next x or y cell boundary,
// whichever is nearer; fn(cell, last) for every in-grid cell, `last` on b's cell.
template <typename Fn>
void WalkRay(const GridGeometry& g, const core::Vec2& a, const core::Vec2& b, Fn&& fn) {
  const double res = g.resolution_m;
  const core::Vec2 s = (a - g.origin_m) / res;
  const core::Vec2 e = (b - g.origin_m) / res;
  Cell c = ScaledCell(s);
  const Cell end = ScaledCell(e);
  const core::Vec2 d = e - s;
  const int step_x = d.x() > 0 ? 1 : (d.x() < 0 ? -1 : 0);
  const int step_y = d.y() > 0 ? 1 : (d.y() < 0 ? -1 : 0);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double dt_x = step_x != 0 ? 1.0 / std::abs(d.x()) : kInf;
  const double dt_y = step_y != 0 ? 1.0 / std::abs(d.y()) : kInf;
  double t_x = step_x > 0 ? (c.x + 1 - s.x()) * dt_x : step_x < 0 ? (s.x() - c.x) * dt_x : kInf;
  double t_y = step_y > 0 ? (c.y + 1 - s.y()) * dt_y : step_y < 0 ? (s.y() - c.y) * dt_y : kInf;
  const int n = std::abs(end.x - c.x) + std::abs(end.y - c.y);
  if (g.InBounds(c) && g.InBounds(end)) {
    // Both ends in the grid, so is every cell between them (the walk is monotone in x and y):
    // the same steps without bounds checks, the x-or-y choice branch-free (it is unpredictable).
    int rem_x = std::abs(end.x - c.x);
    int rem_y = std::abs(end.y - c.y);
    fn(c, n == 0);
    for (int k = 1; k <= n; ++k) {
      const bool go_x = (t_x <= t_y && rem_x != 0) || rem_y == 0;
      c.x += go_x ? step_x : 0;
      c.y += go_x ? 0 : step_y;
      rem_x -= go_x ? 1 : 0;
      rem_y -= go_x ? 0 : 1;
      t_x += go_x ? dt_x : 0.0;
      t_y += go_x ? 0.0 : dt_y;
      fn(c, k == n);
    }
    return;
  }
  if (g.InBounds(c)) fn(c, n == 0);
  for (int k = 1; k <= n; ++k) {
    // Ties step x first (deterministic); the step count keeps the walk ending in b's cell.
    if ((t_x <= t_y && c.x != end.x) || c.y == end.y) {
      c.x += step_x;
      t_x += dt_x;
    } else {
      c.y += step_y;
      t_y += dt_y;
    }
    if (g.InBounds(c)) fn(c, k == n);
  }
}

// One ray of WalkRay's both-ends-in-grid loop as a flat index (step_y = +-width): the same start
// values, the same steps. `left` counts the steps still to take before the end cell (which is not
// cleared).
using internal::RayLane;

// WalkRay's set-up for a ray from the cell-unit point s (in cell c of the grid) to the cell-unit
// point e (in cell end of the grid), the same expressions in the same order.
inline RayLane MakeLane(const core::Vec2& s, const Cell& c, const core::Vec2& e, const Cell& end,
                        std::int64_t width) {
  const core::Vec2 d = e - s;
  const int step_x = d.x() > 0 ? 1 : (d.x() < 0 ? -1 : 0);
  const int step_y = d.y() > 0 ? 1 : (d.y() < 0 ? -1 : 0);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  RayLane l;
  l.dt_x = step_x != 0 ? 1.0 / std::abs(d.x()) : kInf;
  l.dt_y = step_y != 0 ? 1.0 / std::abs(d.y()) : kInf;
  l.t_x = step_x > 0 ? (c.x + 1 - s.x()) * l.dt_x : step_x < 0 ? (s.x() - c.x) * l.dt_x : kInf;
  l.t_y = step_y > 0 ? (c.y + 1 - s.y()) * l.dt_y : step_y < 0 ? (s.y() - c.y) * l.dt_y : kInf;
  l.idx = static_cast<std::int64_t>(c.y) * width + c.x;
  l.step_x = step_x;
  l.step_y = step_y * width;
  l.rem_x = std::abs(end.x - c.x);
  l.rem_y = std::abs(end.y - c.y);
  l.left = l.rem_x + l.rem_y - 1;
  return l;
}

// Walks every ray of `lanes` (all from one cell, every cell in the grid) and calls visit(index)
// on each cell after the start cell and before the end cell: the cells of WalkRay's in-grid loop,
// with the step counts tested only on the axis that stepped.
template <typename Visit>
void WalkLanes(const std::vector<RayLane>& lanes, Visit&& visit) {
  for (const RayLane& l : lanes) {
    if (l.left <= 0) continue;
    // While both axes have steps left, WalkRay's choice (x when t_x <= t_y and x has steps left,
    // or y has none) is t_x <= t_y, and no step of this loop is the last (the other axis still
    // has one): each entered cell is visited. Once an axis has none left, the rest are straight
    // steps along the other; the last of them (the end cell) is not visited.
    double t_x = l.t_x;
    double t_y = l.t_y;
    std::int64_t idx = l.idx;
    int rem_x = l.rem_x;
    int rem_y = l.rem_y;
    if (rem_x > 0 && rem_y > 0) {
      while (true) {
        if (t_x <= t_y) {
          idx += l.step_x;
          t_x += l.dt_x;
          visit(idx);
          if (--rem_x == 0) break;
        } else {
          idx += l.step_y;
          t_y += l.dt_y;
          visit(idx);
          if (--rem_y == 0) break;
        }
      }
    }
    const std::int64_t step = rem_x > 0 ? l.step_x : l.step_y;
    for (int k = (rem_x > 0 ? rem_x : rem_y) - 1; k > 0; --k) {
      idx += step;
      visit(idx);
    }
  }
}

}  // namespace

void TraverseCells(const GridGeometry& g, const core::Vec2& a, const core::Vec2& b,
                   std::vector<Cell>* cells) {
  cells->clear();
  WalkRay(g, a, b, [cells](const Cell& c, bool) { cells->push_back(c); });
}

DynamicMapUpdater::DynamicMapUpdater(const GridGeometry& geometry, DynamicLayer layer,
                                     const DynamicUpdateOptions& options)
    : options_(options),
      sensed_(geometry, 0),
      occupancy_(geometry, 0),
      last_seen_s_(options.decay_s > 0.0 ? geometry.Size() : 0, 0.0),
      listed_(options.decay_s > 0.0 ? geometry.Size() : 0, 0),
      ray_stamp_(geometry.Size(), 0),
      layer_(std::move(layer)) {}

core::Result<DynamicMapUpdater> DynamicMapUpdater::Create(const GridGeometry& geometry,
                                                          const DynamicLayerOptions& layer_options,
                                                          const DynamicUpdateOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  SKETCHNAV_ASSIGN_OR_RETURN(DynamicLayer layer, DynamicLayer::Create(geometry, layer_options));
  return DynamicMapUpdater(geometry, std::move(layer), options);
}

core::Result<DynamicUpdateStats> DynamicMapUpdater::Update(const DynamicObservation& obs) {
  if (!std::isfinite(obs.t_s) || obs.t_s < last_t_s_) {
    return core::BadInput(FieldMessage("t_s", obs.t_s,
                                       "must be finite and >= the previous update's t_s (" +
                                           core::internal::Num(last_t_s_) + ")"));
  }
  if (!obs.sensor_origin_m.allFinite()) {
    return core::BadInput("sensor_origin_m: must be finite");
  }
  last_t_s_ = obs.t_s;
  const GridGeometry& g = occupancy_.geometry();
  DynamicUpdateStats st;
  CellWindow bounds;
  CellWindow changed;

  // (1) Bounds. Decay first: stale sensed cells (the list also holds cells cleared since they
  // were marked; they leave it here).
  std::vector<std::size_t>& decayed = decayed_;
  decayed.clear();
  if (options_.decay_s > 0.0) {
    std::size_t kept = 0;
    for (const std::uint32_t i : sensed_list_) {
      if (sensed_[i] == 0) {
        listed_[i] = 0;
        continue;
      }
      sensed_list_[kept++] = i;
      if (obs.t_s - last_seen_s_[i] > options_.decay_s) {
        decayed.push_back(i);
        Extend(&bounds, g.CellOf(i));
      }
    }
    sensed_list_.resize(kept);
  }
  const core::Vec2 origin = obs.sensor_origin_m.head<2>();
  const double z_lo = options_.flight_height_m - options_.band_below_m;
  const double z_hi = options_.flight_height_m + options_.band_above_m;
  const double range2 = options_.max_range_m * options_.max_range_m;
  const double inv_res = 1.0 / g.resolution_m;
  const double range2_lo = range2 * (1.0 - 1e-9);
  const double range2_hi = range2 * (1.0 + 1e-9);
  std::vector<core::Vec2>& used = used_;
  std::vector<Cell>& used_cells = used_cells_;  // RawCell of each used point
  // Whether a point is in the band is unpredictable: every finite point is written to the next
  // slot and the count advances only for a used one (no branch on the band).
  const std::vector<Eigen::Vector3d>& points =
      obs.points_view != nullptr ? *obs.points_view : obs.points_m;
  used.resize(points.size());
  std::size_t n_used = 0;
  for (const Eigen::Vector3d& p : points) {
    if (!p.allFinite()) continue;
    const core::Vec2 q = p.head<2>();
    const bool in_band = (p.z() >= z_lo) & (p.z() <= z_hi);
    // (q - origin).norm() <= max_range_m, decided on the squared norm away from the boundary (the
    // norm is the correctly rounded square root of it, so only near-ties need the root).
    const double d2 = (q - origin).squaredNorm();
    const bool in_range =
        d2 < range2_lo || (d2 <= range2_hi && !(std::sqrt(d2) > options_.max_range_m));
    used[n_used] = q;
    n_used += in_band & in_range ? 1 : 0;
  }
  used.resize(n_used);
  used_cells.resize(n_used);
  for (std::size_t k = 0; k < n_used; ++k) used_cells[k] = RawCell(g, inv_res, used[k]);
  if (!used.empty()) {
    const Cell oc = RawCell(g, inv_res, origin);
    Extend(&bounds, oc);
    // The used cells' bounding box as four plain reductions (Extend's empty test per cell keeps
    // the compiler from vectorising them).
    int x_lo = oc.x, y_lo = oc.y, x_hi = oc.x, y_hi = oc.y;
    for (const Cell& c : used_cells) {
      x_lo = std::min(x_lo, c.x);
      y_lo = std::min(y_lo, c.y);
      x_hi = std::max(x_hi, c.x);
      y_hi = std::max(y_hi, c.y);
    }
    Extend(&bounds, {x_lo, y_lo});
    Extend(&bounds, {x_hi, y_hi});
  }
  for (std::size_t i : neighbour_cells_) Extend(&bounds, g.CellOf(i));
  std::vector<std::size_t>& discs = discs_;
  discs.clear();
  const double r = options_.neighbour_radius_m;
  for (const core::Vec2& n : obs.neighbours_m) {
    const CellWindow w = g.WindowOf(n - core::Vec2(r, r), n + core::Vec2(r, r));
    for (int y = w.y_min; y < w.y_max; ++y) {
      for (int x = w.x_min; x < w.x_max; ++x) {
        if ((g.CellCenter({x, y}) - n).norm() <= r) discs.push_back(g.Index({x, y}));
      }
    }
    const Cell c = g.WorldToCell(n);
    if (g.InBounds(c)) discs.push_back(g.Index(c));  // a disc always holds its centre's cell
  }
  std::sort(discs.begin(), discs.end());
  discs.erase(std::unique(discs.begin(), discs.end()), discs.end());
  for (std::size_t i : discs) Extend(&bounds, g.CellOf(i));
  st.bounds = g.Clip(bounds);
  // Cells whose occupancy may change in this update; `changed` is the bounding box of those whose
  // value really differs afterwards. A ray that grazes a wall clears cells that its own scan marks
  // again: those are unchanged, and C_base depends on the final occupancy only.
  std::vector<std::size_t>& touched = touched_;
  touched.clear();
  touched.insert(touched.end(), decayed.begin(), decayed.end());
  if (discs != neighbour_cells_) {
    touched.insert(touched.end(), neighbour_cells_.begin(), neighbour_cells_.end());
    touched.insert(touched.end(), discs.begin(), discs.end());
  }

  // (2) Occupancy: decay, clear along rays, mark hits, neighbour discs.
  for (std::size_t i : decayed) {
    sensed_[i] = 0;
    ++st.cells_decayed;
  }
  // The first point of each in-grid hit cell, in input order: it gets the cell's ray, and the
  // hits are marked cell by cell in that order (the later points of a cell would find it marked
  // already). In-grid hit cells are recognised by a per-cell stamp (stamped cells are repeats;
  // the test is unpredictable, so the list is built branch-free); the (rare) hits outside the
  // grid are listed apart.
  if (++stamp_ == 0) {  // wrapped: forget every old stamp
    std::fill(ray_stamp_.begin(), ray_stamp_.end(), 0);
    stamp_ = 1;
  }
  std::vector<std::size_t>& outside = ray_ends_;
  outside.clear();
  std::vector<std::size_t>& rays = rays_;
  rays.resize(used.size());
  std::size_t n_rays = 0;
  for (std::size_t k = 0; k < used.size(); ++k) {
    const Cell c = used_cells[k];
    if (!g.InBounds(c)) {
      outside.push_back(k);
      continue;
    }
    const std::size_t i = g.Index(c);
    const bool fresh = ray_stamp_[i] != stamp_;
    ray_stamp_[i] = stamp_;
    rays[n_rays] = k;
    n_rays += fresh ? 1 : 0;
  }
  rays.resize(n_rays);
  if (options_.clear_by_raycast && !used.empty()) {
    // One ray per hit cell, to its first point in input order: dense clouds put many points in a
    // cell, and rays to the same cell clear almost the same cells. Clearing is idempotent, so the
    // order of the rays does not matter.
    const std::int64_t width = g.width;
    std::uint8_t* const sensed = sensed_.data().data();
    // Clearing an occupied cell is rare on a ray; out of line, so the walk stays in registers.
    auto clear = [&](std::int64_t i) __attribute__((noinline)) {
      sensed[i] = 0;
      touched.push_back(static_cast<std::size_t>(i));
      ++st.cells_cleared;
    };
    auto clear_cell = [sensed, &clear](std::int64_t i) {
      if (sensed[i] != 0) clear(i);
    };
    auto cast = [&](const core::Vec2& q) {
      WalkRay(g, origin, q, [&](const Cell& c, bool last) {
        if (!last) clear_cell(static_cast<std::int64_t>(c.y) * width + c.x);
      });
    };
    const core::Vec2 s0 = (origin - g.origin_m) / g.resolution_m;
    const Cell c0 = ScaledCell(s0);
    if (g.InBounds(c0)) {
      // Every in-grid ray (both ends in the grid) as a lane of WalkLanes: the cells WalkRay
      // visits, each but the first and last cleared; the first (the sensor's cell) is cleared
      // once if any ray leaves it.
      std::vector<RayLane>& lanes = lanes_;
      lanes.resize(rays.size());
      bool any_step = false;
      for (std::size_t j = 0; j < rays.size(); ++j) {
        const core::Vec2 e = (used[rays[j]] - g.origin_m) / g.resolution_m;
        lanes[j] = MakeLane(s0, c0, e, ScaledCell(e), width);
        any_step = any_step || lanes[j].left >= 0;
      }
      if (any_step) clear_cell(static_cast<std::int64_t>(c0.y) * width + c0.x);
      WalkLanes(lanes, clear_cell);
    } else {
      for (std::size_t k : rays) cast(used[k]);
    }
    std::stable_sort(outside.begin(), outside.end(), [&](std::size_t a, std::size_t b) {
      const Cell ca = used_cells[a];
      const Cell cb = used_cells[b];
      return ca.y != cb.y ? ca.y < cb.y : ca.x < cb.x;
    });
    for (std::size_t e = 0; e < outside.size(); ++e) {
      if (e > 0 && used_cells[outside[e]] == used_cells[outside[e - 1]]) continue;
      cast(used[outside[e]]);
    }
  }
  const bool keep_list = options_.decay_s > 0.0;
  for (const std::size_t k : rays) {
    const Cell c = used_cells[k];
    const std::size_t i = g.Index(c);
    if (sensed_[i] == 0) {
      ++st.cells_marked;
      touched.push_back(i);
      sensed_[i] = 1;
      if (keep_list && listed_[i] == 0) {
        listed_[i] = 1;
        sensed_list_.push_back(static_cast<std::uint32_t>(i));
      }
    }
    if (keep_list) last_seen_s_[i] = obs.t_s;
  }
  st.points_used = static_cast<int>(used.size() - outside.size());
  // occupancy_ still holds the previous update's values: keep those of the touched cells.
  std::vector<std::uint8_t>& before = touched_before_;
  before.resize(touched.size());
  for (std::size_t k = 0; k < touched.size(); ++k) before[k] = occupancy_[touched[k]];
  const CellWindow b = st.bounds;
  const std::size_t width = static_cast<std::size_t>(g.width);
  for (int y = b.y_min; y < b.y_max; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * width;
    std::copy(&sensed_[row + static_cast<std::size_t>(b.x_min)],
              &sensed_[row + static_cast<std::size_t>(b.x_max - 1)] + 1,
              &occupancy_[row + static_cast<std::size_t>(b.x_min)]);
  }
  for (std::size_t i : discs) occupancy_[i] = 2;
  neighbour_cells_.swap(discs);
  for (std::size_t k = 0; k < touched.size(); ++k) {
    if (occupancy_[touched[k]] != before[k]) Extend(&changed, g.CellOf(touched[k]));
  }
  st.changed = g.Clip(changed);

  // (3) Costs: one time step of the layer over the bounds grown by the inflation margin, C_base
  // recomputed only near the changes (docs/method.md sec. 2 via DynamicLayer).
  if (b.Empty()) return st;
  st.cost_window = g.Clip(b.Inflated(InflationMarginCells(g, layer_.options())));
  SKETCHNAV_RETURN_IF_ERROR(layer_.Update(occupancy_, st.cost_window, st.changed));
  return st;
}

}  // namespace sketchnav::map
