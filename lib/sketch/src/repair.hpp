#pragma once
/// @file
/// The last step of both converters (private to lib/sketch): a graph made from a readable plan
/// must pass graph::ValidateGraph. The pipelines build valid graphs by construction; this step
/// checks that, and where an item still breaks a rule (a genuinely ambiguous drawing) it repairs
/// the item or drops it, and says so in one warning line per kind of repair.

#include <string>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/graph/region_graph.hpp"

namespace sketchnav::sketch {

/// What EnsureValidGraph did.
struct RepairReport {
  /// For each region index before the repair, its index after, or -1 when it was dropped.
  std::vector<int> region_index;
  /// One line per kind of repair, with a count and the first items' positions (m).
  std::vector<std::string> warnings;
};

/// Validates `g` with the default graph::ValidationOptions and repairs it until it passes: a
/// region that breaks a rule of its own or overlaps another takes `fallback[i]` when that is given
/// (a non-empty outer ring: the exact outline the pipeline traced before simplifying) and is
/// dropped otherwise or when that fails too, with every portal that touches it; a portal that
/// breaks a rule is dropped. Region areas and task points are recomputed where the polygon
/// changes. Every round removes or replaces at least one item, so the loop ends. Preconditions:
/// `fallback` is empty or has one polygon per region; the graph's floors are valid (converters
/// make them). Deterministic.
RepairReport EnsureValidGraph(graph::RegionGraph& g, const std::vector<core::Polygon>& fallback);

/// Sets a region's area and, when its task point is not inside the polygon, moves it to the
/// polygon's pole of inaccessibility (precision `precision_m`, > 0).
void FinishRegionGeometry(graph::Region& region, double precision_m);

}  // namespace sketchnav::sketch
