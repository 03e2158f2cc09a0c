#pragma once
// Private helpers shared by synth.cpp, synth_render.cpp and dxf_writer.cpp.

#include <vector>

#include "sketchnav/sketch/synth.hpp"

namespace sketchnav::sketch::internal {

/// An axis-aligned wall piece on the centre line, between two spaces (or a space and outside, -1).
struct WallPiece {
  core::Vec2 p0 = core::Vec2::Zero();
  core::Vec2 p1 = core::Vec2::Zero();
};

/// Every wall centre-line piece of the building (edges of all centre rings, split at every vertex
/// and door jamb, deduplicated, door openings removed, collinear neighbours merged). Sorted.
std::vector<WallPiece> CentreLineWalls(const SynthBuilding& building);

/// Unit direction p0 -> p1 and the left normal.
core::Vec2 Direction(const core::Vec2& p0, const core::Vec2& p1);
core::Vec2 LeftNormal(const core::Vec2& p0, const core::Vec2& p1);

/// The swing normal of a door (unit, pointing to the side the leaf opens into), its hinge and the
/// opposite jamb.
core::Vec2 SwingNormal(const SynthDoor& door);
core::Vec2 Hinge(const SynthDoor& door);
core::Vec2 FreeJamb(const SynthDoor& door);

/// Stair tread segments of a stairwell space (inset from its faces), metres.
std::vector<WallPiece> StairTreads(const SynthSpace& space, double wall_thickness_m);

/// The interval [lo, hi] of `pieces`' coordinate along an axis-aligned segment minus the intervals
/// of doors and windows lying on it: returns the remaining sub-segments.
std::vector<WallPiece> SubtractOpenings(const WallPiece& segment,
                                        const std::vector<WallPiece>& openings, double tolerance_m);

}  // namespace sketchnav::sketch::internal
