// BuildingWallFaces: the faces a LiDAR sees in a synthetic building (sample scans, simulation).
#include <cmath>
#include <vector>

#include "sketchnav/sketch/synth.hpp"
#include "synth_internal.hpp"

namespace sketchnav::sketch {
namespace {

using core::Ring;
using core::Vec2;
using internal::WallPiece;

void AddRingFaces(const Ring& ring, const std::vector<WallPiece>& openings, double tolerance_m,
                  std::vector<graph::WallSegment>* out) {
  const size_t n = ring.size();
  for (size_t i = 0; i < n; ++i) {
    const WallPiece edge{ring[i], ring[(i + 1) % n]};
    for (const WallPiece& p : internal::SubtractOpenings(edge, openings, tolerance_m)) {
      out->push_back({p.p0, p.p1});
    }
  }
}

}  // namespace

std::vector<graph::WallSegment> BuildingWallFaces(const SynthBuilding& building) {
  const double t = building.wall_thickness_m;
  std::vector<WallPiece> openings;
  for (const SynthDoor& d : building.doors) openings.push_back({d.p0, d.p1});
  // The faces lie half a wall thickness off the centre line the openings are drawn on.
  const double tolerance_m = 0.5 * t + 1e-6;

  std::vector<graph::WallSegment> faces;
  AddRingFaces(OffsetOrthogonalRing(building.footprint, 0.5 * t), openings, tolerance_m, &faces);
  for (const SynthSpace& s : building.spaces) AddRingFaces(s.outline, openings, tolerance_m, &faces);
  for (const WallPiece& o : openings) {
    const Vec2 n = internal::LeftNormal(o.p0, o.p1);
    faces.push_back({o.p0 - 0.5 * t * n, o.p0 + 0.5 * t * n});
    faces.push_back({o.p1 - 0.5 * t * n, o.p1 + 0.5 * t * n});
  }
  for (const SynthPillar& p : building.pillars) {
    const int sides = p.round ? 16 : 4;
    const double r = p.round ? p.half_size_m : p.half_size_m * std::sqrt(2.0);
    const double phase = p.round ? 0.0 : M_PI / 4.0;
    for (int k = 0; k < sides; ++k) {
      const double a0 = phase + 2.0 * M_PI * k / sides;
      const double a1 = phase + 2.0 * M_PI * (k + 1) / sides;
      faces.push_back({p.centre + r * Vec2(std::cos(a0), std::sin(a0)),
                       p.centre + r * Vec2(std::cos(a1), std::sin(a1))});
    }
  }
  return faces;
}

}  // namespace sketchnav::sketch
