#pragma once
// Private to lib/sketch: choosing the drawing unit of a DXF whose header gives none ($INSUNITS
// absent or 0) or one that makes the building implausible.

#include <string>

#include "dxf_read.hpp"

namespace sketchnav::sketch::dxf {

/// What a drawing says about its size, in metres at the unit scale it was read with.
struct UnitEvidence {
  double extent_w_m = 0.0;     ///< Walls' extent (1st to 99th percentile of their vertices), x.
  double extent_h_m = 0.0;     ///< Same, y.
  double door_radius_m = 0.0;  ///< Median radius of door swing arcs (sweep 75-105 deg); 0 = none.
  int doors = 0;               ///< How many swing arcs.
  double room_area_m2 = 0.0;   ///< Median area of closed room outlines; 0 = none.
  int rooms = 0;               ///< How many room outlines.
};

/// The unit to read the drawing in and, when it is not simply the header's, the one-line
/// warning that says which and why.
struct UnitChoice {
  double unit_scale_m = 1.0;  ///< Metres per drawing unit.
  std::string warning;        ///< "" when the header's unit is plausible and used.
};

/// Plausible: walls spanning 2-500 m (longer side), median door swing 0.6-2.5 m, median room
/// outline 4-200 m^2 (each where the drawing has them). `applied_scale_m` is the scale the
/// evidence was measured at; `header_scale_m` the header's (0 = none: $INSUNITS absent or 0, or
/// unknown); `insunits` the header's code (-1 absent) for the message. Candidates: mm, cm, m, in,
/// ft and the header's unit. A plausible header unit is kept (no warning); without one, metres
/// when plausible, else the plausible candidate whose doors and rooms come closest to 0.9 m and
/// 20 m^2 (log scale); when none is plausible, the applied scale and no warning (the area check
/// after the arrangement speaks then). Deterministic.
UnitChoice ChooseUnits(const UnitEvidence& evidence, double applied_scale_m, double header_scale_m,
                       int insunits);

}  // namespace sketchnav::sketch::dxf
