#pragma once
/// @file
/// Region kind from shape, shared by the raster and DXF pipelines.

#include "sketchnav/graph/region_graph.hpp"

namespace sketchnav::sketch {

/// Thresholds of `ClassifyByShape` (defaults as in RasterOptions / DxfOptions).
struct ShapeClassOptions {
  double min_corridor_elongation = 3.0;  ///< length / width at least this -> corridor candidate.
  double max_corridor_width_m = 3.5;     ///< ... and width at most this.
  double min_hall_area_m2 = 80.0;        ///< area at least this (and not a corridor) -> hall.
  /// Holes smaller than this (m^2: text left in a room, thin columns) do not narrow a region's
  /// clear width; larger ones (pillars, shafts) do.
  double min_hole_area_m2 = 0.25;
};

/// Length and mean width of a band-like region from its area A and perimeter P, modelling it as a
/// strip of width w and length L (P = 2 (L + w), A = w L); works for L- and U-shaped corridors.
/// Returns {length_m, width_m}; for a square both equal its side.
std::pair<double, double> StripDimensions(double area_m2, double perimeter_m);

/// room / corridor / hall from the shape of `polygon`: its clear width is the diameter of the
/// largest inscribed circle (holes of at least min_hole_area_m2 count), its length area / width. Corridor: length / width >=
/// min_corridor_elongation and width <= max_corridor_width_m; else hall if area >=
/// min_hall_area_m2; else room. Degenerate polygons (zero area) are kOther.
graph::RegionKind ClassifyByShape(const graph::Polygon& polygon, const ShapeClassOptions& options);

}  // namespace sketchnav::sketch
