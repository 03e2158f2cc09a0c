#pragma once
/// @file
/// Post-processing of the A* grid path into the 2D guide P_2D (docs/method.md sec. 4):
/// line-of-sight pruning on the cost map and a smoothing that keeps must-pass points (portal
/// crossings). Segment costs are exact integrals over the cells a segment crosses (grid traversal,
/// Amanatides and Woo 1987): sum of cell cost x length inside the cell, in cost units x metres. A
/// segment that touches a lethal cell (including through a shared corner) or leaves the grid is
/// blocked. All functions are deterministic.

#include <cstddef>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/map/grid2d.hpp"

namespace sketchnav::plan {

/// The cost integral of a segment or polyline.
struct PathCost {
  /// False if the path touches a lethal cell or leaves the grid; cost is then meaningless.
  bool clear = false;
  /// Integral of the cell cost along the path, cost units x metres.
  double cost = 0.0;
};

/// Cost of the segment a_m -> b_m (world frame, metres). Cells with cost >= c_lethal block it.
PathCost SegmentCost(const map::CostGrid& costs, const core::Vec2& a_m, const core::Vec2& b_m,
                     double c_lethal);
/// Sum of SegmentCost over consecutive vertices; clear only if every segment is.
PathCost PolylineCost(const map::CostGrid& costs, const std::vector<core::Vec2>& path_m,
                      double c_lethal);

/// Options of PruneByLineOfSight.
struct PruneOptions {
  /// A shortcut replacing vertices i..j is taken only if its cost is at most
  /// (1 + cost_tolerance) x the cost of the replaced sub-path; >= 0. 0 never raises the cost.
  /// Default 0.02.
  double cost_tolerance = 0.02;
  /// Lethal cost; > 0. Default 254.
  double c_lethal = map::kDefaultLethalCost;

  /// Ok, or "<field> = <value>: <rule>".
  core::Status Validate() const;
};

/// Removes redundant vertices of `path_m` (e.g. A*'s cell centres): from each kept vertex, walks
/// forward while the straight segment to the next vertex is clear and within the cost tolerance,
/// then keeps the last vertex that passed. The first and last vertices and those listed in `keep`
/// (indices into path_m, e.g. portal crossings) are always kept. Consequently the pruned path
/// never crosses a lethal cell and its cost is at most (1 + cost_tolerance) x the input's.
/// BadInput for invalid options or an index in `keep` out of range.
core::Result<std::vector<core::Vec2>> PruneByLineOfSight(const map::CostGrid& costs,
                                                         const std::vector<core::Vec2>& path_m,
                                                         const std::vector<std::size_t>& keep,
                                                         const PruneOptions& options = {});

/// The finest SmoothOptions::spacing_m, metres: 1 mm, a fiftieth of the default 5 cm cell (a
/// finer resampling changes nothing the grid can show, and a 1 km guide stays at 1e6 points).
inline constexpr double kMinSmoothSpacingM = 1e-3;

/// Options of SmoothPath.
struct SmoothOptions {
  /// Resampling step before smoothing, metres; >= kMinSmoothSpacingM. Default 0.1 m.
  double spacing_m = 0.1;
  /// Gauss-Seidel sweeps; >= 0. Default 100.
  int iterations = 100;
  /// Pull towards the resampled input, per sweep; in [0, 1]. With w_smooth it sets how far a
  /// corner is rounded: about sqrt(w_smooth / w_data) samples on each side. Default 0.02.
  double w_data = 0.02;
  /// Pull towards the neighbours' midpoint, per sweep; in (0, 0.5]. Default 0.3.
  double w_smooth = 0.3;
  /// A must-pass point farther than this from the input path is refused, metres; >= 0.
  /// Default 0.1 m.
  double snap_tolerance_m = 0.1;
  /// Lethal cost; > 0. Default 254.
  double c_lethal = map::kDefaultLethalCost;

  /// Ok, or "<field> = <value>: <rule>".
  core::Status Validate() const;
};

/// Smooths `path_m`: inserts every must-pass point as a fixed vertex (at the input path's nearest
/// location; the point itself is used), resamples at spacing_m, then relaxes every free vertex by
///   y_i += w_data (x_i - y_i) + w_smooth (y_{i-1} + y_{i+1} - 2 y_i),
/// a move accepted only if both adjacent segments stay clear. Endpoints and must-pass points are
/// returned exactly, in path order. The input path must be clear (else BadInput naming the first
/// blocked segment); BadInput also for invalid options or a must-pass point too far from the path.
core::Result<std::vector<core::Vec2>> SmoothPath(const map::CostGrid& costs,
                                                 const std::vector<core::Vec2>& path_m,
                                                 const std::vector<core::Vec2>& must_pass_m,
                                                 const SmoothOptions& options = {});

}  // namespace sketchnav::plan
