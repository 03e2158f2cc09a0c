#include "sketchnav/map/grid2d.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sketchnav/core/internal/option_format.hpp"

namespace sketchnav::map {

using core::internal::FieldMessage;
using core::internal::Num;

std::string GridGeometry::ExtentText() const {
  return "(x " + Num(origin_m.x()) + " .. " + Num(origin_m.x() + width * resolution_m) + " m, y " +
         Num(origin_m.y()) + " .. " + Num(origin_m.y() + height * resolution_m) + " m)";
}

core::Status GridGeometry::Validate() const {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    return core::BadInput(FieldMessage("resolution_m", resolution_m, "must be > 0 and finite"));
  }
  if (width <= 0) return core::BadInput(FieldMessage("width", width, "must be > 0"));
  if (height <= 0) return core::BadInput(FieldMessage("height", height, "must be > 0"));
  if (static_cast<long long>(width) * height > std::numeric_limits<int>::max()) {
    return core::BadInput(
        "width * height = " + std::to_string(static_cast<long long>(width) * height) +
        ": must be < 2^31");
  }
  if (!std::isfinite(origin_m.x()) || !std::isfinite(origin_m.y())) {
    return core::BadInput("origin_m = (" + core::internal::Num(origin_m.x()) + ", " +
                          core::internal::Num(origin_m.y()) + "): must be finite");
  }
  return core::Status::Ok();
}

Cell GridGeometry::WorldToCell(const core::Vec2& p_m) const {
  const double fx = std::floor((p_m.x() - origin_m.x()) / resolution_m);
  const double fy = std::floor((p_m.y() - origin_m.y()) / resolution_m);
  // Clamp far-away points to just outside the grid so the int conversion is defined.
  const double lo = -1.0;
  auto clamp_to = [lo](double v, int n) {
    if (!(v >= lo)) return -1;  // also NaN
    if (v > n) return n;
    return static_cast<int>(v);
  };
  return {clamp_to(fx, width), clamp_to(fy, height)};
}

CellWindow GridGeometry::Clip(const CellWindow& w) const {
  CellWindow c{std::max(w.x_min, 0), std::max(w.y_min, 0), std::min(w.x_max, width),
               std::min(w.y_max, height)};
  if (c.Empty()) return {0, 0, 0, 0};
  return c;
}

CellWindow GridGeometry::WindowOf(const core::Vec2& min_m, const core::Vec2& max_m) const {
  const Cell a = WorldToCell(min_m);
  const Cell b = WorldToCell(max_m);
  return Clip({a.x, a.y, b.x + 1, b.y + 1});
}

}  // namespace sketchnav::map
