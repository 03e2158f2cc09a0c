#pragma once
/// @file
/// The picture of `sketchnav plan`: every floor the plan visits, side by side in the order
/// given, each drawn as RenderGraphPng draws it, with the extra obstacles (dark grey), the 2D
/// guide (thin black line), the trajectory coloured by speed (blue 0 -> green -> yellow -> red at
/// the colour scale's top), the start (white disc), the goal (black cross) and the vertical
/// transitions (blue ring); a legend band at the bottom shows the colour scale and the symbols.
/// Deterministic. No OpenCV type appears here.

#include <string>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"
#include "sketchnav/viz/render.hpp"

namespace sketchnav::viz {

/// What to draw on one floor, graph frame, metres.
struct PlanFloorOverlay {
  std::string floor;
  /// Guide polylines.
  std::vector<std::vector<core::Vec2>> guides;
  /// Trajectory samples (x, y) with their speeds (m/s), in time order; consecutive samples are
  /// joined by a segment coloured by their mean speed. A new polyline starts at each index in
  /// `breaks` (e.g. where a leg on another floor intervened).
  std::vector<core::Vec2> trajectory;
  std::vector<double> speeds_mps;
  std::vector<std::size_t> breaks;
  /// Obstacle outlines (boxes and discs as polygons).
  std::vector<core::Ring> obstacles;
  /// Markers.
  std::vector<core::Vec2> starts;
  std::vector<core::Vec2> goals;
  std::vector<core::Vec2> transitions;
};

/// The picture: floors, speed scale and base drawing options.
struct PlanPicture {
  std::vector<PlanFloorOverlay> floors;
  /// Top of the colour scale (red), m/s; > 0 and finite.
  double speed_scale_mps = 1.5;
};

/// PNG bytes of the plan picture. `options.floor` is ignored (each overlay names its floor).
/// Errors: invalid options, no floors, an unknown floor, a speed scale not > 0, a sample count
/// differing from the speed count, and RenderGraphPng's size limits for the whole picture.
core::Result<std::string> RenderPlanPng(const graph::RegionGraph& graph, const PlanPicture& picture,
                                        const RenderOptions& options);

}  // namespace sketchnav::viz
