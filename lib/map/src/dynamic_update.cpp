#include "sketchnav/map/dynamic_update.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "format.hpp"

namespace sketchnav::map {
namespace {

using internal::FieldMessage;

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

// Cell of a world point, not clipped to the grid (rays start and end outside it), but clamped to
// +-2^30 so the int conversion is defined for any finite point.
Cell RawCell(const GridGeometry& g, const core::Vec2& p) {
  auto to_int = [](double v) {
    return static_cast<int>(std::clamp(std::floor(v), -1073741824.0, 1073741824.0));
  };
  return {to_int((p.x() - g.origin_m.x()) / g.resolution_m),
          to_int((p.y() - g.origin_m.y()) / g.resolution_m)};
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

void TraverseCells(const GridGeometry& g, const core::Vec2& a, const core::Vec2& b,
                   std::vector<Cell>* cells) {
  cells->clear();
  // Amanatides-Woo in cell units: step to the next x or y cell boundary, whichever is nearer.
  const double res = g.resolution_m;
  const core::Vec2 s = (a - g.origin_m) / res;
  const core::Vec2 e = (b - g.origin_m) / res;
  Cell c = RawCell(g, a);
  const Cell end = RawCell(g, b);
  const core::Vec2 d = e - s;
  const int step_x = d.x() > 0 ? 1 : (d.x() < 0 ? -1 : 0);
  const int step_y = d.y() > 0 ? 1 : (d.y() < 0 ? -1 : 0);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double dt_x = step_x != 0 ? 1.0 / std::abs(d.x()) : kInf;
  const double dt_y = step_y != 0 ? 1.0 / std::abs(d.y()) : kInf;
  double t_x = step_x > 0 ? (c.x + 1 - s.x()) * dt_x : step_x < 0 ? (s.x() - c.x) * dt_x : kInf;
  double t_y = step_y > 0 ? (c.y + 1 - s.y()) * dt_y : step_y < 0 ? (s.y() - c.y) * dt_y : kInf;
  const int n = std::abs(end.x - c.x) + std::abs(end.y - c.y);
  if (g.InBounds(c)) cells->push_back(c);
  for (int k = 0; k < n; ++k) {
    // Ties step x first (deterministic); the step count keeps the walk ending in b's cell.
    if ((t_x <= t_y && c.x != end.x) || c.y == end.y) {
      c.x += step_x;
      t_x += dt_x;
    } else {
      c.y += step_y;
      t_y += dt_y;
    }
    if (g.InBounds(c)) cells->push_back(c);
  }
}

DynamicMapUpdater::DynamicMapUpdater(const GridGeometry& geometry, DynamicLayer layer,
                                     const DynamicUpdateOptions& options)
    : options_(options),
      sensed_(geometry, 0),
      occupancy_(geometry, 0),
      last_seen_s_(geometry.Size(), 0.0),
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
    return core::BadInput(FieldMessage(
        "t_s", obs.t_s,
        "must be finite and >= the previous update's t_s (" + internal::Num(last_t_s_) + ")"));
  }
  if (!obs.sensor_origin_m.allFinite()) {
    return core::BadInput("sensor_origin_m: must be finite");
  }
  last_t_s_ = obs.t_s;
  const GridGeometry& g = occupancy_.geometry();
  DynamicUpdateStats st;
  CellWindow bounds;

  // (1) Bounds. Decay first: stale sensed cells, in index order.
  std::vector<std::size_t> decayed;
  if (options_.decay_s > 0.0) {
    for (std::size_t i : occupied_) {
      if (obs.t_s - last_seen_s_[i] > options_.decay_s) {
        decayed.push_back(i);
        Extend(&bounds, g.CellOf(i));
      }
    }
  }
  const core::Vec2 origin = obs.sensor_origin_m.head<2>();
  const double z_lo = options_.flight_height_m - options_.band_below_m;
  const double z_hi = options_.flight_height_m + options_.band_above_m;
  std::vector<core::Vec2> used;
  used.reserve(obs.points_m.size());
  for (const Eigen::Vector3d& p : obs.points_m) {
    if (!p.allFinite() || p.z() < z_lo || p.z() > z_hi) continue;
    const core::Vec2 q = p.head<2>();
    if ((q - origin).norm() > options_.max_range_m) continue;
    used.push_back(q);
  }
  if (!used.empty()) {
    const Cell oc = RawCell(g, origin);
    Extend(&bounds, oc);
    for (const core::Vec2& q : used) Extend(&bounds, RawCell(g, q));
  }
  for (std::size_t i : neighbour_cells_) Extend(&bounds, g.CellOf(i));
  std::vector<std::size_t> discs;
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

  // (2) Occupancy: decay, clear along rays, mark hits, neighbour discs.
  for (std::size_t i : decayed) {
    sensed_[i] = 0;
    occupied_.erase(i);
    ++st.cells_decayed;
  }
  std::vector<Cell> ray;
  if (options_.clear_by_raycast) {
    // One ray per hit cell (to its first point in input order): dense clouds put many points in
    // a cell, and rays to the same cell clear almost the same cells.
    std::vector<std::pair<std::pair<int, int>, std::size_t>> ends;
    ends.reserve(used.size());
    for (std::size_t k = 0; k < used.size(); ++k) {
      const Cell c = RawCell(g, used[k]);
      ends.push_back({{c.y, c.x}, k});
    }
    std::sort(ends.begin(), ends.end());
    for (std::size_t e = 0; e < ends.size(); ++e) {
      if (e > 0 && ends[e].first == ends[e - 1].first) continue;
      const core::Vec2& q = used[ends[e].second];
      TraverseCells(g, origin, q, &ray);
      const Cell hit = RawCell(g, q);
      for (const Cell& c : ray) {
        if (c == hit) continue;
        const std::size_t i = g.Index(c);
        if (sensed_[i] == 0) continue;
        sensed_[i] = 0;
        occupied_.erase(i);
        ++st.cells_cleared;
      }
    }
  }
  for (const core::Vec2& q : used) {
    const Cell c = RawCell(g, q);
    if (!g.InBounds(c)) continue;
    const std::size_t i = g.Index(c);
    if (sensed_[i] == 0) ++st.cells_marked;
    sensed_[i] = 1;
    last_seen_s_[i] = obs.t_s;
    occupied_.insert(i);
    ++st.points_used;
  }
  const CellWindow b = st.bounds;
  for (int y = b.y_min; y < b.y_max; ++y) {
    for (int x = b.x_min; x < b.x_max; ++x) occupancy_.at(x, y) = sensed_.at(x, y);
  }
  for (std::size_t i : discs) occupancy_[i] = 2;
  neighbour_cells_ = std::move(discs);

  // (3) Costs inside the bounds grown by the inflation radius (METHOD.md sec. 2 via
  // DynamicLayer): cells farther than r_inf from every changed cell keep their cost.
  if (b.Empty()) return st;
  const int margin = static_cast<int>(std::ceil(layer_.options().r_inf_m / g.resolution_m)) + 1;
  st.cost_window = g.Clip(b.Inflated(margin));
  SKETCHNAV_RETURN_IF_ERROR(layer_.Update(occupancy_, st.cost_window));
  return st;
}

}  // namespace sketchnav::map
