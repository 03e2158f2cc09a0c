#include "sketchnav/sketch/classify.hpp"

#include <algorithm>
#include <cmath>

namespace sketchnav::sketch {

std::pair<double, double> StripDimensions(double area_m2, double perimeter_m) {
  if (area_m2 <= 0.0 || perimeter_m <= 0.0) return {0.0, 0.0};
  // P = 2 w (1 + r), A = w^2 r with r = L / w  =>  k = P^2 / (4 A) = (1 + r)^2 / r, so
  // r^2 + (2 - k) r + 1 = 0; the larger root is the elongation. k >= 4 for any shape (a square
  // gives exactly 4, r = 1); clamp rounding below 4.
  const double k = std::max(4.0, perimeter_m * perimeter_m / (4.0 * area_m2));
  const double b = k - 2.0;
  const double r = 0.5 * (b + std::sqrt(std::max(0.0, b * b - 4.0)));
  const double width = std::sqrt(area_m2 / r);
  return {r * width, width};
}

graph::RegionKind ClassifyByShape(const graph::Polygon& polygon, const ShapeClassOptions& options) {
  const double area = core::Area(polygon);
  if (area <= 0.0) return graph::RegionKind::kOther;
  // Width from the largest inscribed circle, not from the perimeter: notches where furniture or
  // a pillar touches the wall lengthen a room's outline a lot but leave its clear width alone.
  // For a strip of width w and length L, the inscribed diameter is w and A / w is L.
  graph::Polygon outline{polygon.outer, {}};
  for (const core::Ring& hole : polygon.holes) {
    if (std::abs(core::SignedArea(hole)) >= options.min_hole_area_m2) outline.holes.push_back(hole);
  }
  const double step = std::sqrt(area) / 64.0;
  const core::Vec2 pole = core::PoleOfInaccessibility(outline, step);
  const double width = 2.0 * core::PolygonBoundaryDistance(outline, pole);
  if (width > 0.0) {
    const double length = area / width;
    if (length / width >= options.min_corridor_elongation && width <= options.max_corridor_width_m) {
      return graph::RegionKind::kCorridor;
    }
  }
  if (area >= options.min_hall_area_m2) return graph::RegionKind::kHall;
  return graph::RegionKind::kRoom;
}

}  // namespace sketchnav::sketch
