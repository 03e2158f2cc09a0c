#pragma once
/// @file
/// The wall geometry of one floor as line segments: what a range sensor would see of the sketch.
/// Used as the alignment model (lib/align) and as the simulated world's walls (lib/sim).

#include <string>
#include <vector>

#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"

namespace sketchnav::graph {

/// A straight wall piece, metres, graph frame.
struct WallSegment {
  Vec2 a = Vec2::Zero();
  Vec2 b = Vec2::Zero();
};

/// Parameters of FloorWallSegments.
struct WallSegmentOptions {
  /// A portal cuts a region edge when both its end points lie within this distance of the edge's
  /// line, metres; > 0. Default 0.15 m, the tolerance within which validation requires a portal
  /// to lie on both regions' boundaries (ValidationOptions::portal_tolerance_m): a raster plan's
  /// portal runs along the wall's centre line, its regions' edges along the wall faces.
  double portal_tolerance_m = 0.15;
  /// Pieces shorter than this after cutting are dropped, metres; >= 0. Default 0.02 m.
  double min_length_m = 0.02;
  /// Ok, or the first violated rule: "<field> = <value>: <rule>".
  core::Status Validate() const;
};

/// The walls of floor `floor_id`: every region boundary edge (outer rings and holes) and every
/// segment of the graph's `walls` polylines of that floor, minus the openings of the floor's
/// horizontal portals. Every stretch of wall appears once: a part of an edge or wall line that
/// an earlier one already covers (the shared edge of two adjacent regions, a DXF wall face that is
/// also a room's edge; collinear within 0.1 mm, either direction) is left out. Order is
/// deterministic: regions, then rings, then edges in graph order, then `walls`.
/// Bad input (unknown floor) -> error naming the floor.
core::Result<std::vector<WallSegment>> FloorWallSegments(const RegionGraph& graph,
                                                         const std::string& floor_id,
                                                         const WallSegmentOptions& options = {});

}  // namespace sketchnav::graph
