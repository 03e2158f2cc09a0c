#pragma once
/// @file
/// Stable ids for regions and portals, so the same plan always gives the same names.

#include "sketchnav/graph/region_graph.hpp"

namespace sketchnav::graph {

struct NamingOptions {
  /// Task points whose y differs from a row's first (topmost) member by less than this share that
  /// row (metres, > 0); so do regions whose task points each lie within the other's vertical
  /// extent. Rows go top to bottom, and left to right inside a row.
  double row_tolerance_m = 1.0;
  /// First number given (r1, d1, s1 by default).
  int first_index = 1;
};

/// Reorders `graph.regions` into reading order by task point (floor by floor, in the order of
/// `graph.floors`) and renames them r1, r2, ...; renames horizontal portals d1, d2, ... and
/// vertical ones s1, s2, ..., ordered by (smallest region index they join, other region index,
/// midpoint x, midpoint y); updates portal endpoints `a`/`b` to the new ids, with a < b in region
/// order. A region whose `name` was equal to its old id gets the new id as name. Deterministic.
void AssignStableIds(RegionGraph& graph, const NamingOptions& options = {});

}  // namespace sketchnav::graph
