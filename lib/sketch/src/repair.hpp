#pragma once
/// @file
/// The last step of both converters (private to lib/sketch): a graph made from a readable plan
/// must pass graph::ValidateGraph. The pipelines build valid graphs by construction; this step
/// checks that, and where an item still breaks a rule (a drawing that is genuinely ambiguous:
/// faces that touch themselves after rounding, holes that touch their outer ring, a portal beside
/// the boundary) it repairs the item or drops it, and says so in one warning line per kind of
/// repair, with a count and the first places.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/graph/region_graph.hpp"
#include "sketchnav/sketch/sketch.hpp"

namespace sketchnav::sketch {

/// What EnsureValidGraph did.
struct RepairReport {
  /// For each region index before the repair, its index after, or -1 when it was dropped. Regions
  /// split off a repaired polygon come after the others and have no entry.
  std::vector<int> region_index;
  /// One line per kind of repair, with a count and the first three places (m).
  std::vector<std::string> warnings;
  /// How many items each kind of repair touched (the counts of `warnings`).
  int regions_traced = 0;   ///< Took their fallback outline.
  int regions_rebuilt = 0;  ///< Polygon split where it touched itself, or holes dropped.
  int regions_dropped = 0;
  int portals_clipped = 0;
  int portals_dropped = 0;
};

/// Validates `g` (default graph::ValidationOptions) and repairs it until it passes, round by
/// round on the items the report names:
/// - a region that breaks a rule of its own takes `fallback[i]` when given (a non-empty outer
///   ring: the exact outline a raster pipeline traced before simplifying); without one, its
///   polygon is rebuilt once: split where it touches itself (the largest loop keeps the region,
///   other loops of at least 1 m^2 become regions of their own with the same name and kind, id
///   `<id>.2`, ...), holes not strictly inside the outer ring dropped; a region still failing is
///   dropped with its portals;
/// - of two overlapping regions, each that has a fallback not yet taken takes it; when neither
///   has, the smaller is dropped;
/// - a portal that breaks a rule is clipped once to the longest part of its segment within 0.9 x
///   the portal tolerance of both regions' boundaries (dropped under 5 cm), and dropped when it
///   still fails.
/// Areas and task points are recomputed where a polygon changes. Every round replaces or drops at
/// least one item, so the loop ends, with a valid graph unless the floors themselves are invalid
/// (converters make them). Ids stay those of `g` (the caller assigns stable ids afterwards).
/// Precondition: `fallback` is empty or has one polygon per region. Deterministic.
RepairReport EnsureValidGraph(graph::RegionGraph& g, const std::vector<core::Polygon>& fallback);

/// True if every sample of the segment p0-p1 (m), taken every tol / 4 (at most 10^5), lies within
/// `tol` (m) of the boundaries of both polygons.
bool SegmentOnBoundaries(const core::Vec2& p0, const core::Vec2& p1, const core::Polygon& a,
                         const core::Polygon& b, double tol);

/// The longest part of the segment p0-p1 (m) whose samples, every 1 cm (at most 10^6), lie
/// within `tol` (m) of the boundaries of both polygons, as its two ends; nullopt if no sample
/// does.
std::optional<std::pair<core::Vec2, core::Vec2>> LongestPartOnBoundaries(const core::Vec2& p0,
                                                                         const core::Vec2& p1,
                                                                         const core::Polygon& a,
                                                                         const core::Polygon& b,
                                                                         double tol);

/// Copies the counts of `report` into the conversion's counters.
void RecordRepairs(const RepairReport& report, SketchStats* stats);

/// Sets a region's area and, when its task point is not inside the polygon, moves it to the
/// polygon's pole of inaccessibility (precision `precision_m`, > 0).
void FinishRegionGeometry(graph::Region& region, double precision_m);

}  // namespace sketchnav::sketch
