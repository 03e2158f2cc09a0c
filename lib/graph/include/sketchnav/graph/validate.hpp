#pragma once
/// @file
/// The rules a region graph must satisfy (formats/region_graph.md, "Rules"), checked all at once so
/// that a user sees every problem of a file in one run.

#include <string>
#include <utility>
#include <vector>

#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"

namespace sketchnav::graph {

/// Tolerances of ValidateGraph.
struct ValidationOptions {
  /// Regions of one floor may overlap by at most this much (m, > 0, finite): a boundary point of
  /// one region may lie inside another region at most this far from that region's boundary.
  /// Raise it for plans whose walls are drawn as thick lines shared by both rooms. Default 0.10.
  double overlap_tolerance_m = 0.10;
  /// Every sample of a horizontal portal's segment must lie within this distance (m, > 0, finite)
  /// of the boundaries of both regions it joins. Default 0.15 (about half a wall thickness).
  double portal_tolerance_m = 0.15;

  /// Error naming the field, value and rule, or ok.
  core::Status Validate() const;
};

/// What ValidateGraph found. Messages name the item by index and id and give the offending value,
/// e.g. `regions[2] (r3): polygon is not simple (edges 3 and 7 cross)`.
struct ValidationReport {
  /// Rule violations: the graph must not be used.
  std::vector<std::string> errors;
  /// Things worth knowing that do not make the graph unusable (isolated regions).
  std::vector<std::string> warnings;
  /// Ids of regions not connected (through portals) to the largest connected component, in
  /// region order. Ties for the largest component go to the one holding the lowest region index.
  std::vector<std::string> isolated_regions;
  /// Indices (into graph.regions) of the regions that break a rule of their own (geometry, id,
  /// floor), ascending. With the two lists below, lets a converter repair or drop exactly the
  /// offending items.
  std::vector<size_t> invalid_regions;
  /// Pairs of region indices (i < j) that overlap by more than the tolerance, in error order.
  std::vector<std::pair<size_t, size_t>> overlapping_regions;
  /// Indices (into graph.portals) of the portals that some error names, ascending.
  std::vector<size_t> invalid_portals;

  bool ok() const { return errors.empty(); }
};

/// Checks, in this order (messages appear in the same order):
/// - floors: ids non-empty and unique; elevation finite; ceiling_m > 0; 0 < flight_height_m <
///   ceiling_m;
/// - regions: ids non-empty and unique; the floor exists; coordinates finite; outer ring and holes
///   simple; outer ring counter-clockwise, holes clockwise and inside the outer ring; area_m2
///   within 1 % (and 1e-4 m^2) of the polygon's area; task_point inside the polygon;
/// - overlaps: regions of one floor do not overlap by more than overlap_tolerance_m (boundary
///   samples every tolerance / 2, at most 65536 per edge, and each task point, tested against
///   the other region);
/// - portals: ids non-empty and unique; a and b exist and differ; width_m finite and > 0;
///   horizontal portals (door, opening) join two regions of one floor, list exactly that floor,
///   and lie on the boundaries of both regions (samples of the segment every tolerance / 2 within
///   portal_tolerance_m); vertical portals (stair, elevator, shaft) join regions of two different
///   floors and list both floors;
/// - reachability: regions outside the largest connected component are listed in
///   `isolated_regions`, each with a warning.
/// Precondition: `options.Validate()` is ok (checked). Deterministic.
ValidationReport ValidateGraph(const RegionGraph& graph, const ValidationOptions& options = {});

/// ReadGraphFile (io.hpp), then ValidateGraph: what every command that uses a graph reads it
/// with. BadInput naming the file when it cannot be read or parsed, or when a rule is violated
/// ("g.json: invalid region graph (2 errors; first: regions[1] (r2): ...)"); warnings pass.
core::Result<RegionGraph> ReadValidGraphFile(const std::string& path,
                                             const ValidationOptions& options = {});

}  // namespace sketchnav::graph
