#pragma once
// Private to lib/sketch: the last step of the DXF pipeline, which makes its graph pass
// graph::ValidateGraph where the drawing is ambiguous (faces that touch themselves after
// rounding, holes that touch their outer ring, portals beside the boundary).

#include <string>
#include <vector>

#include "sketchnav/graph/region_graph.hpp"

namespace sketchnav::sketch::dxf {

/// Validates `graph` (default ValidationOptions) and repairs what fails, in up to four rounds:
/// a region polygon that is not simple is split at the points where it touches itself (the
/// largest loop keeps the region, other loops of at least 1 m^2 become regions of their own with
/// the same name and kind, id `<id>.2`, ...; clockwise loops become holes of the loop they lie
/// in), holes not strictly inside the outer ring are dropped, area and task point recomputed; a
/// region still failing, or the smaller of two overlapping regions, is dropped with its portals; a
/// portal off the shared boundary is clipped to the longest part on it (dropped if under 5 cm).
/// Appends one warning per kind of repair, with the count and the first three places. Region and
/// portal ids are those of `graph` (the caller assigns stable ids afterwards). Deterministic.
void RepairGraph(graph::RegionGraph& graph, std::vector<std::string>& warnings);

}  // namespace sketchnav::sketch::dxf
