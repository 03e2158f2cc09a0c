#include "sketchnav/plan/velocity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sketchnav/core/internal/option_format.hpp"

namespace sketchnav::plan {
namespace {

using core::internal::FieldMessage;
using core::internal::Num;

bool NonNegativeFinite(double v) { return v >= 0.0 && std::isfinite(v); }

}  // namespace

core::Status VelocityOptions::Validate() const {
  if (!NonNegativeFinite(c_s)) {
    return core::BadInput(FieldMessage("c_s", c_s, "must be >= 0 and finite"));
  }
  if (!(c_stop > c_s) || !std::isfinite(c_stop)) {
    return core::BadInput(FieldMessage("c_stop", c_stop, "must be > c_s (" + Num(c_s) + ")"));
  }
  if (!(gamma_min > 0.0 && gamma_min <= 1.0)) {
    return core::BadInput(FieldMessage("gamma_min", gamma_min, "must be in (0, 1]"));
  }
  if (!(v_max_mps > 0.0) || !std::isfinite(v_max_mps)) {
    return core::BadInput(FieldMessage("v_max_mps", v_max_mps, "must be > 0 and finite"));
  }
  if (!(a_max_mps2 > 0.0) || !std::isfinite(a_max_mps2)) {
    return core::BadInput(FieldMessage("a_max_mps2", a_max_mps2, "must be > 0 and finite"));
  }
  if (!(v_min_mps >= 0.0 && v_min_mps <= v_max_mps)) {
    return core::BadInput(FieldMessage("v_min_mps", v_min_mps,
                                       "must be in [0, v_max_mps] = [0, " + Num(v_max_mps) + "]"));
  }
  if (!(a_min_mps2 >= 0.0 && a_min_mps2 <= a_max_mps2)) {
    return core::BadInput(FieldMessage(
        "a_min_mps2", a_min_mps2, "must be in [0, a_max_mps2] = [0, " + Num(a_max_mps2) + "]"));
  }
  if (!(sample_spacing_m > 0.0) || !std::isfinite(sample_spacing_m)) {
    return core::BadInput(
        FieldMessage("sample_spacing_m", sample_spacing_m, "must be > 0 and finite"));
  }
  if (!NonNegativeFinite(lookahead_m)) {
    return core::BadInput(FieldMessage("lookahead_m", lookahead_m, "must be >= 0 and finite"));
  }
  if (!(lookahead_m / sample_spacing_m <= kMaxForwardSamples)) {
    return core::BadInput(FieldMessage("sample_spacing_m", sample_spacing_m,
                                       "must be >= lookahead_m / 1e6 (" +
                                           Num(lookahead_m / kMaxForwardSamples) +
                                           "): at most 1e6 forward samples"));
  }
  return core::Status::Ok();
}

VelocityLimits AdaptLimits(double c_front, const VelocityOptions& options) {
  SKETCHNAV_CHECK(options.Validate().ok());
  VelocityLimits out;
  if (c_front < options.c_s) {  // docs/method.md sec. 5, nominal limits
    out.gamma = 1.0;
    out.v_max_mps = options.v_max_mps;
    out.a_max_mps2 = options.a_max_mps2;
    return out;
  }
  if (c_front < options.c_stop) {  // docs/method.md sec. 5, gamma, v'max, a'max
    out.gamma =
        1.0 - (c_front - options.c_s) / (options.c_stop - options.c_s) * (1.0 - options.gamma_min);
    out.v_max_mps = std::max(options.v_min_mps, out.gamma * options.v_max_mps);
    out.a_max_mps2 = std::max(options.a_min_mps2, out.gamma * options.a_max_mps2);
    return out;
  }
  // docs/method.md sec. 5, C_front >= C_stop (and NaN): hover.
  out.gamma = 0.0;
  out.v_max_mps = 0.0;
  out.a_max_mps2 = options.a_max_mps2;
  out.hover = true;
  return out;
}

core::Result<ForwardRisk> ForwardCost(const map::CostGrid& c_dyn,
                                      const std::vector<core::Vec2>& guide_m,
                                      const core::Vec2& position_m,
                                      const VelocityOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  if (guide_m.empty()) return core::BadInput("guide: must have at least one point");
  // The nearest guide location: segment index and arc length along the guide.
  std::vector<double> arc(guide_m.size(), 0.0);
  for (std::size_t i = 1; i < guide_m.size(); ++i) {
    arc[i] = arc[i - 1] + (guide_m[i] - guide_m[i - 1]).norm();
  }
  double s0 = 0.0;
  double best = (guide_m[0] - position_m).norm();
  for (std::size_t i = 0; i + 1 < guide_m.size(); ++i) {
    const core::Vec2 d = guide_m[i + 1] - guide_m[i];
    const double len2 = d.squaredNorm();
    const double t =
        len2 > 0.0 ? std::clamp((position_m - guide_m[i]).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double dist = (guide_m[i] + t * d - position_m).norm();
    if (dist < best) {
      best = dist;
      s0 = arc[i] + t * std::sqrt(len2);
    }
  }
  const double s_end = std::min(arc.back(), s0 + options.lookahead_m);
  ForwardRisk risk;
  risk.c_front = -std::numeric_limits<double>::infinity();
  std::size_t seg = 0;
  auto point_at = [&](double s) {
    while (seg + 1 < guide_m.size() - 1 && arc[seg + 1] < s) ++seg;
    if (guide_m.size() == 1) return guide_m[0];
    const double len = arc[seg + 1] - arc[seg];
    const double t = len > 0.0 ? std::clamp((s - arc[seg]) / len, 0.0, 1.0) : 0.0;
    return core::Vec2(guide_m[seg] + t * (guide_m[seg + 1] - guide_m[seg]));
  };
  auto sample = [&](double s) {
    const core::Vec2 p = point_at(s);
    const map::Cell c = c_dyn.geometry().WorldToCell(p);
    const double cost = c_dyn.InBounds(c) ? static_cast<double>(c_dyn.at(c))
                                          : std::numeric_limits<double>::infinity();
    ++risk.samples;
    if (cost > risk.c_front) {
      risk.c_front = cost;
      risk.worst_m = p;
    }
  };
  // docs/method.md sec. 5, S_p: samples every sample_spacing_m from the nearest guide point.
  const int n = static_cast<int>(std::floor((s_end - s0) / options.sample_spacing_m + 1e-9));
  for (int k = 0; k <= n; ++k) sample(s0 + k * options.sample_spacing_m);
  if (s0 + n * options.sample_spacing_m < s_end - 1e-9) sample(s_end);
  return risk;
}

}  // namespace sketchnav::plan
