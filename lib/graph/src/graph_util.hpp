#pragma once
// Private helpers of lib/graph: number formatting for messages and small geometry utilities.

#include <string>
#include <vector>

#include "sketchnav/graph/region_graph.hpp"

namespace sketchnav::graph::internal {

/// A number for a message: up to 6 significant digits, no trailing zeros ("0.8", "12.25", "-3").
std::string Num(double v);
/// "(x, y)" with Num.
std::string Pt(const Vec2& p);
/// A number with exactly `decimals` decimals ("0.80").
std::string Fixed(double v, int decimals);

/// `regions[i] (id)`-style label of array item `i`.
std::string ItemLabel(const char* array, size_t i, const std::string& id);

/// At most this many intervals per segment in SampleSegment (3.3 km at validation's default
/// 5 cm spacing): longer segments are sampled more coarsely rather than asking for memory in
/// proportion to their length.
inline constexpr int kMaxSegmentIntervals = 1 << 16;
/// Points along the closed ring every at most `step_m` (all vertices included; see
/// SampleSegment for long edges).
std::vector<Vec2> SampleRing(const core::Ring& ring, double step_m);
/// Points along segment [a, b] every at most `step_m`, in at most kMaxSegmentIntervals equal
/// intervals (both ends included; a non-finite segment gives its two ends).
std::vector<Vec2> SampleSegment(const Vec2& a, const Vec2& b, double step_m);

/// Inside the polygon (holes excluded) or within `eps_m` of its boundary.
bool InsideOrOn(const core::Polygon& polygon, const Vec2& p, double eps_m);

/// Bounding box of the outer ring.
core::Box2 PolygonBox(const core::Polygon& polygon);

/// "a, b, c" for short lists; "a, b, c, ..., z (N in all)" for long ones.
std::string JoinIds(const std::vector<std::string>& ids);
/// Human description of the region ids of `graph` for "unknown id" messages:
/// "regions are r1..r6", "regions are a, b, c" or "the graph has no regions".
std::string RegionRange(const RegionGraph& graph);

}  // namespace sketchnav::graph::internal
