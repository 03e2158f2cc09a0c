#pragma once
// Private to lib/sketch: the planar arrangement of wall segments and door chords behind a plain
// interface, so that CGAL headers stay in dxf_arrangement.cpp (one slow translation unit).

#include <vector>

#include "sketchnav/core/geometry.hpp"

namespace sketchnav::sketch::dxf {

/// An input segment in metres. `chord` = -1 for a wall, else the id (>= 0) of the door chord.
struct ArrSegment {
  core::Vec2 a = core::Vec2::Zero();
  core::Vec2 b = core::Vec2::Zero();
  int chord = -1;
};

/// A bounded face: outer ring counter-clockwise, holes clockwise, metres; dangling edges
/// (antennas) removed, boundaries that touch themselves split into simple loops.
struct ArrFace {
  core::Polygon polygon;
};

/// An arrangement edge that comes from door chords only (no wall overlaps it): it separates face
/// `left` from face `right` (indices into ArrangementResult::faces, -1 = the unbounded face).
struct ArrChordEdge {
  int chord = -1;
  int left = -1;
  int right = -1;
  core::Vec2 p0 = core::Vec2::Zero();
  core::Vec2 p1 = core::Vec2::Zero();
};

struct ArrangementResult {
  std::vector<ArrFace> faces;
  std::vector<ArrChordEdge> chord_edges;
};

/// Builds the arrangement of `segments` (exact predicates and constructions, so crossings and
/// overlaps are found exactly; zero-length segments are skipped). Deterministic: the same input
/// in the same order gives the same output.
ArrangementResult BuildArrangement(const std::vector<ArrSegment>& segments);

}  // namespace sketchnav::sketch::dxf
