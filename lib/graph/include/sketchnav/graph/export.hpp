#pragma once
/// @file
/// Exports of a region graph for other tools: GeoJSON (QGIS, geojson.io) and Graphviz DOT.
/// Both are deterministic text (same graph, same bytes); coordinates are rounded like graph files
/// (1e-6 m).

#include <string>

#include "sketchnav/graph/region_graph.hpp"

namespace sketchnav::graph {

/// A GeoJSON FeatureCollection (RFC 7946 structure; coordinates are the graph frame's metres, not
/// WGS84, so load it as a layer without CRS / a local projected CRS). Features, in this order:
/// one Polygon per region (outer ring CCW then holes CW, each ring closed), with properties
/// {id, name, kind, floor, area_m2}; one LineString [p0, p1] per portal, with properties
/// {id, kind, width_m, a, b}. Each feature's top-level "id" is the region / portal id.
std::string GraphToGeoJson(const RegionGraph& graph);

/// A Graphviz `graph`: one cluster per floor holding a node per region, labelled
/// "r1\nroom 12.3 m²" (UTF-8), and one edge per portal labelled "d1\n0.90 m"; vertical portals
/// (stair, elevator, shaft) are dashed. Render with `dot -Tpng g.dot -o g.png`.
std::string GraphToDot(const RegionGraph& graph);

}  // namespace sketchnav::graph
