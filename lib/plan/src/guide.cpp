#include "sketchnav/plan/guide.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <utility>

#include "sketchnav/core/internal/option_format.hpp"
#include "sketchnav/core/numeric.hpp"

namespace sketchnav::plan {
namespace {

using core::internal::FieldMessage;
using core::internal::Num;

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string PointText(const core::Vec2& p) { return "(" + Num(p.x()) + ", " + Num(p.y()) + ")"; }

bool CellBlocks(const map::CostGrid& costs, int x, int y, float lethal) {
  return !costs.InBounds({x, y}) || costs.at(x, y) >= lethal;
}

// Nearest location of p on the polyline: (segment index, parameter in [0, 1], distance).
struct Projection {
  std::size_t segment = 0;
  double t = 0.0;
  double distance = kInf;
};

Projection Project(const std::vector<core::Vec2>& path, const core::Vec2& p) {
  Projection best;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const core::Vec2 d = path[i + 1] - path[i];
    const double len2 = d.squaredNorm();
    double t = len2 > 0.0 ? (p - path[i]).dot(d) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    const double dist = (path[i] + t * d - p).norm();
    if (dist < best.distance) best = {i, t, dist};  // strict: the first of equals wins
  }
  return best;
}

}  // namespace

PathCost SegmentCost(const map::CostGrid& costs, const core::Vec2& a_m, const core::Vec2& b_m,
                     double c_lethal) {
  const map::GridGeometry& geo = costs.geometry();
  const float lethal = static_cast<float>(c_lethal);
  PathCost out;
  const core::Vec2 ua = (a_m - geo.origin_m) / geo.resolution_m;
  const core::Vec2 ub = (b_m - geo.origin_m) / geo.resolution_m;
  if (!ua.allFinite() || !ub.allFinite()) return out;
  // Keep the integer conversions defined: anything this far out is outside the grid anyway.
  const double far = 4.0 * (geo.width + geo.height) + 4.0;
  if (ua.cwiseAbs().maxCoeff() > far || ub.cwiseAbs().maxCoeff() > far) return out;
  const core::Vec2 d = ub - ua;
  const double length_m = (b_m - a_m).norm();
  int cx = static_cast<int>(std::floor(ua.x()));
  int cy = static_cast<int>(std::floor(ua.y()));
  const int step_x = d.x() > 0 ? 1 : (d.x() < 0 ? -1 : 0);
  const int step_y = d.y() > 0 ? 1 : (d.y() < 0 ? -1 : 0);
  const double delta_x = step_x != 0 ? 1.0 / std::abs(d.x()) : kInf;
  const double delta_y = step_y != 0 ? 1.0 / std::abs(d.y()) : kInf;
  double next_x =
      step_x > 0 ? (cx + 1 - ua.x()) / d.x() : (step_x < 0 ? (cx - ua.x()) / d.x() : kInf);
  double next_y =
      step_y > 0 ? (cy + 1 - ua.y()) / d.y() : (step_y < 0 ? (cy - ua.y()) / d.y() : kInf);
  const int max_steps = std::abs(static_cast<int>(std::floor(ub.x())) - cx) +
                        std::abs(static_cast<int>(std::floor(ub.y())) - cy) + 4;
  double t = 0.0;
  double cost = 0.0;
  for (int s = 0; s <= max_steps; ++s) {
    if (CellBlocks(costs, cx, cy, lethal)) return out;
    const double t_next = std::min({next_x, next_y, 1.0});
    cost += costs.at(cx, cy) * (t_next - t) * length_m;
    if (t_next >= 1.0) {
      out.clear = true;
      out.cost = cost;
      return out;
    }
    t = t_next;
    if (next_x < next_y) {
      cx += step_x;
      next_x += delta_x;
    } else if (next_y < next_x) {
      cy += step_y;
      next_y += delta_y;
    } else {
      // Through a cell corner: the two cells beside it must be free too (no corner cutting).
      if (CellBlocks(costs, cx + step_x, cy, lethal) ||
          CellBlocks(costs, cx, cy + step_y, lethal)) {
        return out;
      }
      cx += step_x;
      cy += step_y;
      next_x += delta_x;
      next_y += delta_y;
    }
  }
  // Rounding left the end cell unreached within the step bound; the rest is inside the last cell.
  if (CellBlocks(costs, cx, cy, lethal)) return out;
  out.clear = true;
  out.cost = cost + costs.at(cx, cy) * (1.0 - t) * length_m;
  return out;
}

PathCost PolylineCost(const map::CostGrid& costs, const std::vector<core::Vec2>& path_m,
                      double c_lethal) {
  PathCost total;
  total.clear = true;
  if (path_m.size() == 1) return SegmentCost(costs, path_m[0], path_m[0], c_lethal);
  for (std::size_t i = 0; i + 1 < path_m.size(); ++i) {
    const PathCost s = SegmentCost(costs, path_m[i], path_m[i + 1], c_lethal);
    if (!s.clear) return PathCost{};
    total.cost += s.cost;
  }
  return total;
}

core::Status PruneOptions::Validate() const {
  if (!(cost_tolerance >= 0.0) || !std::isfinite(cost_tolerance)) {
    return core::BadInput(
        FieldMessage("cost_tolerance", cost_tolerance, "must be >= 0 and finite"));
  }
  if (!(c_lethal > 0.0) || !std::isfinite(c_lethal)) {
    return core::BadInput(FieldMessage("c_lethal", c_lethal, "must be > 0 and finite"));
  }
  return core::Status::Ok();
}

core::Result<std::vector<core::Vec2>> PruneByLineOfSight(const map::CostGrid& costs,
                                                         const std::vector<core::Vec2>& path_m,
                                                         const std::vector<std::size_t>& keep,
                                                         const PruneOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  const std::size_t n = path_m.size();
  std::vector<std::uint8_t> fixed(n, 0);
  for (std::size_t k = 0; k < keep.size(); ++k) {
    if (keep[k] >= n) {
      return core::BadInput("keep[" + std::to_string(k) + "] = " + std::to_string(keep[k]) +
                            ": must be < the number of path vertices (" + std::to_string(n) + ")");
    }
    fixed[keep[k]] = 1;
  }
  if (n <= 2) return path_m;
  fixed.front() = 1;
  fixed.back() = 1;
  // prefix[i]: cost of the input from vertex 0 to vertex i (blocked input segments count as +inf,
  // so no shortcut is measured against them and they are kept as they are).
  std::vector<double> prefix(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    const PathCost s = SegmentCost(costs, path_m[i - 1], path_m[i], options.c_lethal);
    prefix[i] = prefix[i - 1] + (s.clear ? s.cost : kInf);
  }
  std::vector<core::Vec2> out{path_m.front()};
  std::size_t i = 0;
  while (i + 1 < n) {
    std::size_t j = i + 1;
    while (!fixed[j] && j + 1 < n) {
      const std::size_t cand = j + 1;
      const PathCost shortcut = SegmentCost(costs, path_m[i], path_m[cand], options.c_lethal);
      if (!shortcut.clear) break;
      const double original = prefix[cand] - prefix[i];
      // Relative tolerance plus a rounding allowance for equal-cost straight runs.
      if (!(shortcut.cost <= (1.0 + options.cost_tolerance) * original + 1e-9 * (1.0 + original))) {
        break;
      }
      j = cand;
    }
    out.push_back(path_m[j]);
    i = j;
  }
  return out;
}

core::Status SmoothOptions::Validate() const {
  if (!(spacing_m >= kMinSmoothSpacingM) || !std::isfinite(spacing_m)) {
    return core::BadInput(
        FieldMessage("spacing_m", spacing_m, "must be >= 0.001 (1 mm) and finite"));
  }
  if (iterations < 0) return core::BadInput(FieldMessage("iterations", iterations, "must be >= 0"));
  if (!(w_data >= 0.0 && w_data <= 1.0)) {
    return core::BadInput(FieldMessage("w_data", w_data, "must be in [0, 1]"));
  }
  if (!(w_smooth > 0.0 && w_smooth <= 0.5)) {
    return core::BadInput(FieldMessage("w_smooth", w_smooth, "must be in (0, 0.5]"));
  }
  if (!(snap_tolerance_m >= 0.0) || !std::isfinite(snap_tolerance_m)) {
    return core::BadInput(
        FieldMessage("snap_tolerance_m", snap_tolerance_m, "must be >= 0 and finite"));
  }
  if (!(c_lethal > 0.0) || !std::isfinite(c_lethal)) {
    return core::BadInput(FieldMessage("c_lethal", c_lethal, "must be > 0 and finite"));
  }
  return core::Status::Ok();
}

core::Result<std::vector<core::Vec2>> SmoothPath(const map::CostGrid& costs,
                                                 const std::vector<core::Vec2>& path_m,
                                                 const std::vector<core::Vec2>& must_pass_m,
                                                 const SmoothOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  if (path_m.empty()) return core::BadInput("path: must have at least one vertex");
  for (std::size_t i = 0; i + 1 < path_m.size(); ++i) {
    if (!SegmentCost(costs, path_m[i], path_m[i + 1], options.c_lethal).clear) {
      return core::BadInput("path segment " + std::to_string(i) + " " + PointText(path_m[i]) +
                            " -> " + PointText(path_m[i + 1]) +
                            ": crosses a lethal cell or leaves the grid");
    }
  }
  if (path_m.size() == 1) {
    if (!must_pass_m.empty()) return core::BadInput("must_pass: a one-point path cannot have any");
    return path_m;
  }
  // 1. Must-pass points become fixed vertices, ordered along the path.
  struct Insert {
    std::size_t segment;
    double t;
    std::size_t order;
  };
  std::vector<Insert> inserts;
  for (std::size_t k = 0; k < must_pass_m.size(); ++k) {
    const Projection p = Project(path_m, must_pass_m[k]);
    if (!(p.distance <= options.snap_tolerance_m)) {
      return core::BadInput("must_pass[" + std::to_string(k) + "] = " + PointText(must_pass_m[k]) +
                            ": " + Num(p.distance) + " m from the path; must be within " +
                            "snap_tolerance_m = " + Num(options.snap_tolerance_m));
    }
    inserts.push_back({p.segment, p.t, k});
  }
  std::sort(inserts.begin(), inserts.end(), [](const Insert& a, const Insert& b) {
    if (a.segment != b.segment) return a.segment < b.segment;
    if (a.t != b.t) return a.t < b.t;
    return a.order < b.order;
  });
  std::vector<core::Vec2> vertices;
  std::vector<std::uint8_t> vertex_fixed;
  std::size_t next = 0;
  for (std::size_t i = 0; i < path_m.size(); ++i) {
    vertices.push_back(path_m[i]);
    vertex_fixed.push_back(i == 0 || i + 1 == path_m.size() ? 1 : 0);
    while (next < inserts.size() && inserts[next].segment == i) {
      vertices.push_back(must_pass_m[inserts[next].order]);
      vertex_fixed.push_back(1);
      ++next;
    }
  }
  // Segments run from vertex i to i + 1 with i <= n - 2, so no insert follows the last vertex.
  // 2. Resample every edge at spacing_m.
  std::vector<core::Vec2> x;
  std::vector<std::uint8_t> fixed;
  for (std::size_t i = 0; i + 1 < vertices.size(); ++i) {
    const core::Vec2 a = vertices[i];
    const core::Vec2 b = vertices[i + 1];
    const int pieces = core::SaturatingCast<int>(std::ceil((b - a).norm() / options.spacing_m), 1,
                                                 std::numeric_limits<int>::max());
    x.push_back(a);
    fixed.push_back(vertex_fixed[i]);
    for (int k = 1; k < pieces; ++k) {
      x.push_back(a + (b - a) * (static_cast<double>(k) / pieces));
      fixed.push_back(0);
    }
  }
  x.push_back(vertices.back());
  fixed.push_back(1);
  // 3. Relax the free vertices, never letting a segment touch a lethal cell.
  std::vector<core::Vec2> y = x;
  for (int it = 0; it < options.iterations; ++it) {
    for (std::size_t i = 1; i + 1 < y.size(); ++i) {
      if (fixed[i]) continue;
      const core::Vec2 moved = y[i] + options.w_data * (x[i] - y[i]) +
                               options.w_smooth * (y[i - 1] + y[i + 1] - 2.0 * y[i]);
      if (SegmentCost(costs, y[i - 1], moved, options.c_lethal).clear &&
          SegmentCost(costs, moved, y[i + 1], options.c_lethal).clear) {
        y[i] = moved;
      }
    }
  }
  return y;
}

}  // namespace sketchnav::plan
