#pragma once
/// @file
/// The static structural layer of docs/method.md sec. 1: the (aligned) region graph of one floor
/// rasterised into a world-frame cost grid. Cells inside a region get that region kind's cost;
/// cells outside every region (walls, outside the building, holes such as pillars) are lethal;
/// each horizontal portal's opening is carved through the wall gap between its two regions, so a
/// path can pass from one to the other only there; the graph's wall lines are lethal too.
/// Deterministic: polygons are filled by a scanline over their edges (even-odd rule, holes
/// included) at cell centres.

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"
#include "sketchnav/map/grid2d.hpp"

namespace sketchnav::map {

/// Number of graph::RegionKind values (room .. other).
inline constexpr int kNumRegionKinds = 7;

/// Parameters of BuildStructuralLayer.
struct StructuralLayerOptions {
  /// Cell edge length, metres; > 0. Default 0.05 m.
  double resolution_m = 0.05;
  /// Lethal border added around the floor's extent on every side, metres; >= 0. Default 0.5 m.
  double margin_m = 0.5;
  /// Cost of a cell inside a region, per graph::RegionKind (indexed by the enum's value: room,
  /// corridor, hall, stairwell, elevator, outdoor, other); each in [0, c_lethal). Default 0.
  std::array<double, kNumRegionKinds> region_kind_cost{};
  /// Cost of an opened portal cell (in the wall gap), in [0, c_lethal). Default 0.
  double portal_cost = 0.0;
  /// Lethal cost C_lethal; > 0. Default 254.
  double c_lethal = kDefaultLethalCost;
  /// Widest wall gap a portal bridges, metres: from the portal segment the opening is carved
  /// across at most this far on each side, stopping where a region begins. > 0. Default 0.5 m.
  double max_wall_thickness_m = 0.5;
  /// The graph's wall polylines of the floor are lethal: every cell a wall segment passes
  /// through (after the portals are opened). A raster plan's walls trace its obstacles to
  /// within a pixel, while its region polygons are simplified; with this the layer follows the
  /// drawing, not the simplification. Default true.
  bool walls_lethal = true;
  /// Largest grid, in cells, that BuildStructuralLayer makes; in [1, 2^31 - 1]. A floor whose
  /// extent needs more is refused (BadInput naming the grid), not allocated: a graph drawn in
  /// millimetres, or one stray far-away vertex, would otherwise ask for tens of gigabytes
  /// (`sketchnav plan` peaks at about 48 bytes per cell, 362 MB for a 3780 x 1980 grid, measured
  /// before A* kept c_acc in double, which adds up to 4 bytes per cell it reaches).
  /// Default 2^27 (134 M cells: 580 m x 580 m at 5 cm, about 6.5-7 GB for `plan`).
  std::int64_t max_cells = std::int64_t{1} << 27;

  /// Ok, or the first violated rule: "<field> = <value>: <rule>".
  core::Status Validate() const;
};

/// The structural layer of one floor in the world frame.
struct StructuralLayer {
  /// C_struct per cell (docs/method.md sec. 1): region kind cost, portal_cost, or c_lethal.
  CostGrid cost;
  /// Index into graph.regions of the region containing each cell centre; -1 for walls, opened
  /// portal cells, outside and holes. Where regions overlap the first in graph order wins.
  Grid2D<std::int32_t> region;
};

/// Rasterises `floor` of `graph`, placed in the world frame by `T_world_sketch` (maps graph-frame
/// points to world points). The grid is axis-aligned in the world frame and covers the bounding
/// box of the floor's transformed region polygons grown by margin_m, with its origin snapped down
/// to a multiple of resolution_m. Portals: every non-vertical portal listed on `floor` (or whose
/// two regions are on it) opens a band of width width_m centred on the segment's midpoint along
/// p0 -> p1; across it, the non-region cells from the segment up to the first region cell (at most
/// max_wall_thickness_m) on each side get portal_cost. Then, with walls_lethal, every cell that
/// a segment of the floor's `walls` polylines passes through is lethal and in no region.
///
/// Errors (BadInput): invalid options; unknown floor; a floor without regions.
core::Result<StructuralLayer> BuildStructuralLayer(const graph::RegionGraph& graph,
                                                   const std::string& floor,
                                                   const core::Pose2& T_world_sketch,
                                                   const StructuralLayerOptions& options);

/// Size in cells of the grid BuildStructuralLayer makes (doubles: a floor of any size is
/// representable).
struct StructuralGridSize {
  double width = 0.0;   ///< Cells along x.
  double height = 0.0;  ///< Cells along y.
};

/// The size of the grid BuildStructuralLayer would make for `floor` with `options` (computed, not
/// allocated; max_cells not applied). Errors (BadInput): invalid options; unknown floor; a floor
/// without regions.
core::Result<StructuralGridSize> StructuralGridSizeOf(const graph::RegionGraph& graph,
                                                      const std::string& floor,
                                                      const core::Pose2& T_world_sketch,
                                                      const StructuralLayerOptions& options);

/// The finest resolution, options.resolution_m or coarser in 1 mm steps, at which `floor`'s grid
/// holds at most options.max_cells cells (metres). Terminates: each step at least 1 mm coarser,
/// and a grid shrinks to 1 x 1 cells plus the margin. Errors: as StructuralGridSizeOf.
core::Result<double> FinestFittingResolution(const graph::RegionGraph& graph,
                                             const std::string& floor,
                                             const core::Pose2& T_world_sketch,
                                             const StructuralLayerOptions& options);

/// Fills `value` into every cell of `grid` whose centre lies inside `polygon` (world frame, even-
/// odd over the outer ring and the holes) and for which `pred(current value)` holds. Exposed for
/// tests and for other layers (e.g. obstacle polygons).
template <typename T, typename Pred>
void FillPolygon(const core::Polygon& polygon, T value, Pred pred, Grid2D<T>* grid);

/// Cell x ranges [x_begin, x_end) of row `y` whose centres lie inside `polygon` (even-odd),
/// sorted and disjoint. The scanline step of FillPolygon.
void PolygonRowSpans(const core::Polygon& polygon, const GridGeometry& geometry, int y,
                     std::vector<std::pair<int, int>>* spans);

template <typename T, typename Pred>
void FillPolygon(const core::Polygon& polygon, T value, Pred pred, Grid2D<T>* grid) {
  std::vector<std::pair<int, int>> spans;
  const core::Box2 box = core::BoundingBox(polygon.outer);
  if (box.Empty()) return;
  const CellWindow rows = grid->geometry().WindowOf(box.min, box.max);
  for (int y = rows.y_min; y < rows.y_max; ++y) {
    PolygonRowSpans(polygon, grid->geometry(), y, &spans);
    for (const auto& [x0, x1] : spans) {
      for (int x = x0; x < x1; ++x) {
        T& v = grid->at(x, y);
        if (pred(v)) v = value;
      }
    }
  }
}

}  // namespace sketchnav::map
