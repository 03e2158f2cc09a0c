#include "sketchnav/map/structural_layer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sketchnav/core/internal/option_format.hpp"
#include "sketchnav/core/numeric.hpp"
#include "sketchnav/map/dynamic_update.hpp"

namespace sketchnav::map {
namespace {

using core::internal::FieldMessage;

// Tolerance for snapping the grid's extent to whole cells: 1e-9 cells absorbs the rounding of
// (extent / resolution) so that a 5 m extent at 0.05 m gives 100 cells, not 101.
constexpr double kSnapEps = 1e-9;

core::Polygon Transformed(const core::Polygon& p, const core::Pose2& T) {
  core::Polygon out;
  out.outer.reserve(p.outer.size());
  for (const core::Vec2& v : p.outer) out.outer.push_back(T * v);
  out.holes.reserve(p.holes.size());
  for (const core::Ring& h : p.holes) {
    core::Ring r;
    r.reserve(h.size());
    for (const core::Vec2& v : h) r.push_back(T * v);
    out.holes.push_back(std::move(r));
  }
  return out;
}

void AddCrossings(const core::Ring& ring, double y, std::vector<double>* xs) {
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const core::Vec2& a = ring[i];
    const core::Vec2& b = ring[(i + 1) % n];
    // Half-open rule: an edge counts when exactly one endpoint is at or below the scanline, so a
    // vertex on the line is counted once and horizontal edges never.
    if ((a.y() <= y) == (b.y() <= y)) continue;
    xs->push_back(a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
  }
}

bool PortalOnFloor(const graph::RegionGraph& graph, const graph::Portal& p,
                   const std::string& floor) {
  if (std::find(p.floors.begin(), p.floors.end(), floor) != p.floors.end()) return true;
  const graph::Region* a = graph.FindRegion(p.a);
  const graph::Region* b = graph.FindRegion(p.b);
  return a != nullptr && b != nullptr && a->floor == floor && b->floor == floor;
}

// Carves portal `p` (world-frame segment w0 -> w1) into `layer`; see BuildStructuralLayer.
void OpenPortal(const core::Vec2& w0, const core::Vec2& w1, double width_m, int region_a,
                int region_b, const StructuralLayerOptions& o, StructuralLayer* layer) {
  const GridGeometry& g = layer->cost.geometry();
  const core::Vec2 mid = 0.5 * (w0 + w1);
  const core::Vec2 dir = (w1 - w0).normalized();
  const core::Vec2 normal(-dir.y(), dir.x());
  const double half_w = 0.5 * width_m;
  // Sample spacing res/4: every cell whose centre lies in the band keeps an in-band part that
  // holds a disc of radius >= res/4, larger than the lattice's covering radius res/(4 sqrt 2).
  const double step = 0.25 * g.resolution_m;
  // The band along the portal is sampled where it can meet the grid: [-half_w, half_w] clipped
  // to the projections of the grid's corners (a valid graph's portal may be wider than the
  // floor, and its width any finite value). A walk across leaves the grid, and stops, within
  // the grid's diagonal.
  const double gw = g.width * g.resolution_m;
  const double gh = g.height * g.resolution_m;
  double u_lo = std::numeric_limits<double>::infinity();
  double u_hi = -u_lo;
  for (const core::Vec2& corner :
       {core::Vec2(0.0, 0.0), core::Vec2(gw, 0.0), core::Vec2(0.0, gh), core::Vec2(gw, gh)}) {
    const double u = (g.origin_m + corner - mid).dot(dir);
    u_lo = std::min(u_lo, u);
    u_hi = std::max(u_hi, u);
  }
  const double ua = std::max(-half_w, u_lo);
  const double ub = std::min(half_w, u_hi);
  if (!(ua <= ub)) return;
  const int max_steps = core::SaturatingCast<int>(std::ceil(std::hypot(gw, gh) / step) + 2.0, 1,
                                                  std::numeric_limits<int>::max() - 1);
  const int n_along =
      std::max(1, core::SaturatingCast<int>(std::ceil((ub - ua) / step), 0, max_steps));
  const int n_across =
      core::SaturatingCast<int>(std::ceil(o.max_wall_thickness_m / step), 0, max_steps);
  std::vector<Cell> pending;
  for (int i = 0; i <= n_along; ++i) {
    const double u = ua + (ub - ua) * i / n_along;
    for (int side = -1; side <= 1; side += 2) {
      pending.clear();
      int start_region = -2;  // not yet sampled
      for (int k = 0; k <= n_across; ++k) {
        const double v = side * std::min(k * step, o.max_wall_thickness_m);
        const Cell c = g.WorldToCell(mid + u * dir + v * normal);
        if (!g.InBounds(c)) break;
        const int r = layer->region.at(c);
        if (start_region == -2) start_region = r;
        if (r < 0) {
          pending.push_back(c);
          continue;
        }
        if (pending.empty()) continue;  // still in the region the walk started in
        // The gap ends at a region: open it if that region is one of the portal's two and not
        // the one the walk started in (which would be a notch of one region).
        if ((r == region_a || r == region_b) && r != start_region) {
          for (const Cell& pc : pending) {
            const double cu = (g.CellCenter(pc) - mid).dot(dir);
            if (std::abs(cu) <= half_w) {
              float& cost = layer->cost.at(pc);
              cost = std::min(cost, static_cast<float>(o.portal_cost));
            }
          }
        }
        break;
      }
    }
  }
}

// Clips segment a -> b to the box [lo, hi] (Liang-Barsky); false when it misses the box.
bool ClipToBox(const core::Vec2& lo, const core::Vec2& hi, core::Vec2* a, core::Vec2* b) {
  const core::Vec2 d = *b - *a;
  double t0 = 0.0;
  double t1 = 1.0;
  for (int axis = 0; axis < 2; ++axis) {
    const double p = d[axis];
    const double q_lo = (*a)[axis] - lo[axis];
    const double q_hi = hi[axis] - (*a)[axis];
    if (p == 0.0) {
      if (q_lo < 0.0 || q_hi < 0.0) return false;
      continue;
    }
    const double t_lo = -q_lo / p;
    const double t_hi = q_hi / p;
    t0 = std::max(t0, std::min(t_lo, t_hi));
    t1 = std::min(t1, std::max(t_lo, t_hi));
    if (t0 > t1) return false;
  }
  const core::Vec2 start = *a + t0 * d;
  *b = *a + t1 * d;
  *a = start;
  return true;
}

// Makes every cell that the wall segment w0 -> w1 (world frame) passes through lethal.
void MarkWall(const core::Vec2& w0, const core::Vec2& w1, float lethal, std::vector<Cell>* cells,
              StructuralLayer* layer) {
  const GridGeometry& g = layer->cost.geometry();
  // Clipped to the grid shrunk by a thousandth of a cell, so the walk's ends are grid cells and
  // its length is bounded by the grid.
  const double inset = 1e-3 * g.resolution_m;
  const core::Vec2 lo = g.origin_m + core::Vec2::Constant(inset);
  const core::Vec2 hi =
      g.origin_m +
      core::Vec2(static_cast<double>(g.width), static_cast<double>(g.height)) * g.resolution_m -
      core::Vec2::Constant(inset);
  if (!w0.allFinite() || !w1.allFinite()) return;
  core::Vec2 a = w0;
  core::Vec2 b = w1;
  if (!ClipToBox(lo, hi, &a, &b)) return;
  TraverseCells(g, a, b, cells);
  for (const Cell& c : *cells) {
    layer->cost.at(c) = lethal;
    layer->region.at(c) = -1;
  }
}

// The grid of `box` (world frame): grown by the margin, origin snapped down to a multiple of the
// resolution; wx, wy its size in cells (doubles: sized before any int is formed).
struct GridPlan {
  GridGeometry geometry;  // width and height not yet set
  double wx = 0.0;
  double wy = 0.0;
};

GridPlan GridFor(const core::Box2& box, const StructuralLayerOptions& options) {
  const double res = options.resolution_m;
  GridPlan p;
  p.geometry.resolution_m = res;
  const core::Vec2 lo = box.min - core::Vec2::Constant(options.margin_m);
  const core::Vec2 hi = box.max + core::Vec2::Constant(options.margin_m);
  p.geometry.origin_m = core::Vec2(std::floor(lo.x() / res + kSnapEps) * res,
                                   std::floor(lo.y() / res + kSnapEps) * res);
  p.wx = std::ceil((hi.x() - p.geometry.origin_m.x()) / res - kSnapEps);
  p.wy = std::ceil((hi.y() - p.geometry.origin_m.y()) / res - kSnapEps);
  return p;
}

// The bounding box of `floor`'s region polygons in the world frame (empty without any).
core::Box2 FloorBox(const graph::RegionGraph& graph, const std::string& floor,
                    const core::Pose2& T_world_sketch) {
  core::Box2 box;
  for (const graph::Region& r : graph.regions) {
    if (r.floor != floor) continue;
    for (const core::Vec2& v : r.polygon.outer) box.Extend(T_world_sketch * v);
  }
  return box;
}

}  // namespace

core::Status StructuralLayerOptions::Validate() const {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    return core::BadInput(FieldMessage("resolution_m", resolution_m, "must be > 0 and finite"));
  }
  if (!(margin_m >= 0.0) || !std::isfinite(margin_m)) {
    return core::BadInput(FieldMessage("margin_m", margin_m, "must be >= 0 and finite"));
  }
  if (!(c_lethal > 0.0) || !std::isfinite(c_lethal)) {
    return core::BadInput(FieldMessage("c_lethal", c_lethal, "must be > 0 and finite"));
  }
  const std::string range = "must be in [0, c_lethal) = [0, " + core::internal::Num(c_lethal) + ")";
  for (int k = 0; k < kNumRegionKinds; ++k) {
    const double c = region_kind_cost[static_cast<std::size_t>(k)];
    if (!(c >= 0.0) || !(c < c_lethal)) {
      return core::BadInput(FieldMessage(std::string("region_kind_cost[") +
                                             graph::ToString(static_cast<graph::RegionKind>(k)) +
                                             "]",
                                         c, range));
    }
  }
  if (!(portal_cost >= 0.0) || !(portal_cost < c_lethal)) {
    return core::BadInput(FieldMessage("portal_cost", portal_cost, range));
  }
  if (!(max_wall_thickness_m > 0.0) || !std::isfinite(max_wall_thickness_m)) {
    return core::BadInput(
        FieldMessage("max_wall_thickness_m", max_wall_thickness_m, "must be > 0 and finite"));
  }
  if (max_cells < 1 || max_cells > std::numeric_limits<std::int32_t>::max()) {
    return core::BadInput(
        FieldMessage("max_cells", static_cast<double>(max_cells), "must be in [1, 2^31 - 1]"));
  }
  return core::Status::Ok();
}

void PolygonRowSpans(const core::Polygon& polygon, const GridGeometry& geometry, int y,
                     std::vector<std::pair<int, int>>* spans) {
  spans->clear();
  const double res = geometry.resolution_m;
  const double cy = geometry.origin_m.y() + (y + 0.5) * res;
  std::vector<double> xs;
  AddCrossings(polygon.outer, cy, &xs);
  for (const core::Ring& h : polygon.holes) AddCrossings(h, cy, &xs);
  std::sort(xs.begin(), xs.end());
  const double ox = geometry.origin_m.x();
  auto first_centre_at_or_after = [&](double x) {
    const double k = std::ceil((x - ox) / res - 0.5);
    return static_cast<int>(std::clamp(k, 0.0, static_cast<double>(geometry.width)));
  };
  // Even-odd: inside between crossings 2i and 2i+1; a cell is in when its centre is in [xa, xb).
  for (std::size_t i = 0; i + 1 < xs.size(); i += 2) {
    const int x0 = first_centre_at_or_after(xs[i]);
    const int x1 = first_centre_at_or_after(xs[i + 1]);
    if (x1 > x0) spans->emplace_back(x0, x1);
  }
}

namespace {

// The checks every entry point makes first: valid options, a floor that is in the graph.
core::Status CheckOptionsAndFloor(const graph::RegionGraph& graph, const std::string& floor,
                                  const StructuralLayerOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  if (graph.FindFloor(floor) == nullptr) {
    return core::BadInput("floor '" + floor + "': not in the region graph");
  }
  return core::Status::Ok();
}

}  // namespace

core::Result<StructuralLayer> BuildStructuralLayer(const graph::RegionGraph& graph,
                                                   const std::string& floor,
                                                   const core::Pose2& T_world_sketch,
                                                   const StructuralLayerOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(CheckOptionsAndFloor(graph, floor, options));
  std::vector<int> on_floor;
  std::vector<core::Polygon> world;
  core::Box2 box;
  for (std::size_t i = 0; i < graph.regions.size(); ++i) {
    const graph::Region& r = graph.regions[i];
    if (r.floor != floor) continue;
    on_floor.push_back(static_cast<int>(i));
    world.push_back(Transformed(r.polygon, T_world_sketch));
    box.Extend(core::BoundingBox(world.back().outer));
  }
  if (on_floor.empty() || box.Empty()) {
    return core::BadInput("floor '" + floor + "': has no region polygons");
  }
  const double res = options.resolution_m;
  const GridPlan plan = GridFor(box, options);
  GridGeometry g = plan.geometry;
  const double wx = plan.wx;
  const double wy = plan.wy;
  if (!(wx * wy <= static_cast<double>(options.max_cells))) {
    return core::BadInput("floor '" + floor + "': grid of " + core::internal::Num(wx) + " x " +
                          core::internal::Num(wy) +
                          " cells at resolution_m = " + core::internal::Num(res) +
                          " exceeds max_cells = " + std::to_string(options.max_cells) +
                          " (is the graph in metres? else coarsen the resolution)");
  }
  g.width = std::max(1, static_cast<int>(wx));
  g.height = std::max(1, static_cast<int>(wy));
  SKETCHNAV_RETURN_IF_ERROR(g.Validate());

  StructuralLayer layer{CostGrid(g, static_cast<float>(options.c_lethal)),
                        Grid2D<std::int32_t>(g, -1)};
  for (std::size_t k = 0; k < on_floor.size(); ++k) {
    FillPolygon(
        world[k], static_cast<std::int32_t>(on_floor[k]), [](std::int32_t v) { return v < 0; },
        &layer.region);
  }
  // docs/method.md sec. 1: inside a region its kind's cost; everything else lethal.
  for (std::size_t i = 0; i < layer.region.size(); ++i) {
    const std::int32_t r = layer.region[i];
    if (r < 0) continue;
    const auto kind = static_cast<std::size_t>(graph.regions[static_cast<std::size_t>(r)].kind);
    layer.cost[i] = static_cast<float>(options.region_kind_cost[kind]);
  }
  // Portals open the wall gap between their two regions.
  for (const graph::Portal& p : graph.portals) {
    if (graph::IsVertical(p.kind) || !PortalOnFloor(graph, p, floor)) continue;
    const core::Vec2 w0 = T_world_sketch * p.p0;
    const core::Vec2 w1 = T_world_sketch * p.p1;
    if (!((w1 - w0).norm() > 0.0)) {
      return core::BadInput("portal '" + p.id + "': p0 == p1, the opening has no direction");
    }
    const double width = p.width_m > 0.0 ? p.width_m : (w1 - w0).norm();
    OpenPortal(w0, w1, width, graph.RegionIndex(p.a), graph.RegionIndex(p.b), options, &layer);
  }
  if (options.walls_lethal) {
    std::vector<Cell> cells;
    const float lethal = static_cast<float>(options.c_lethal);
    for (const graph::Wall& w : graph.walls) {
      if (w.floor != floor) continue;
      for (std::size_t i = 0; i + 1 < w.points.size(); ++i) {
        MarkWall(T_world_sketch * w.points[i], T_world_sketch * w.points[i + 1], lethal, &cells,
                 &layer);
      }
    }
  }
  return layer;
}

core::Result<StructuralGridSize> StructuralGridSizeOf(const graph::RegionGraph& graph,
                                                      const std::string& floor,
                                                      const core::Pose2& T_world_sketch,
                                                      const StructuralLayerOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(CheckOptionsAndFloor(graph, floor, options));
  const core::Box2 box = FloorBox(graph, floor, T_world_sketch);
  if (box.Empty()) return core::BadInput("floor '" + floor + "': has no region polygons");
  const GridPlan plan = GridFor(box, options);
  return StructuralGridSize{plan.wx, plan.wy};
}

core::Result<double> FinestFittingResolution(const graph::RegionGraph& graph,
                                             const std::string& floor,
                                             const core::Pose2& T_world_sketch,
                                             const StructuralLayerOptions& options) {
  StructuralLayerOptions o = options;
  auto cells_at = [&](double r) -> core::Result<double> {
    o.resolution_m = r;
    SKETCHNAV_ASSIGN_OR_RETURN(const StructuralGridSize size,
                               StructuralGridSizeOf(graph, floor, T_world_sketch, o));
    return size.width * size.height;
  };
  const double max_cells = static_cast<double>(options.max_cells);
  double hi = options.resolution_m;
  SKETCHNAV_ASSIGN_OR_RETURN(double cells, cells_at(hi));
  if (cells <= max_cells) return hi;
  // Grow by the square root of the excess (cells follow 1 / r^2, plus the margin's share), at
  // least 1 mm, rounded up to the mm; then bisect back to 1 mm between the last resolution that
  // did not fit and the first that did. The excess shrinks by its square root per step on any
  // floor of more than a few cells: 64 steps are far more than any max_cells >= 4 needs (a grid of
  // 2 x 2 cells fits any origin).
  double lo = hi;
  int step = 0;
  for (; cells > max_cells && step < 64; ++step) {
    lo = hi;
    hi = std::ceil(std::max(hi * std::sqrt(cells / max_cells), hi + 1e-3) * 1e3 - 1e-6) / 1e3;
    SKETCHNAV_ASSIGN_OR_RETURN(cells, cells_at(hi));
  }
  if (cells > max_cells) {
    return core::BadInput(
        "floor '" + floor + "': no resolution up to " + core::internal::Num(hi) +
        " m gives a grid within max_cells = " + std::to_string(options.max_cells));
  }
  while (hi - lo > 1.5e-3) {
    const double mid = std::ceil(0.5 * (lo + hi) * 1e3 - 1e-6) / 1e3;
    SKETCHNAV_ASSIGN_OR_RETURN(const double c, cells_at(mid));
    (c <= max_cells ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace sketchnav::map
