#pragma once
// Small graph items for tests.

#include <string>

#include "sketchnav/graph/region_graph.hpp"

namespace sketchnav::testing {

/// A horizontal portal `id` from region `a` to `b` across p0-p1 on floor "f0", as wide as the
/// segment is long.
inline graph::Portal Door(const std::string& id, const std::string& a, const std::string& b,
                          core::Vec2 p0, core::Vec2 p1) {
  graph::Portal p;
  p.id = id;
  p.a = a;
  p.b = b;
  p.p0 = p0;
  p.p1 = p1;
  p.width_m = (p1 - p0).norm();
  p.floors = {"f0"};
  return p;
}

}  // namespace sketchnav::testing
