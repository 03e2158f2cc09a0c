#include "sketchnav/plan/safety.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "sketchnav/core/internal/option_format.hpp"

namespace sketchnav::plan {
namespace {

using core::Vec3;
using core::internal::FieldMessage;
using core::internal::Num;

bool PositiveFinite(double v) { return v > 0.0 && std::isfinite(v); }

// V_i = sum_{k=1..5} k |c_{i,k}| T^(k-1): an upper bound of |p_i'(t)| on [0, T].
double SpeedBound(const MincoS3& trajectory, int piece) {
  const double T = trajectory.durations()[piece];
  double bound = 0.0;
  double tk = 1.0;  // T^(k-1)
  for (int k = 1; k < 6; ++k) {
    bound += k * trajectory.coefficients().row(6 * piece + k).norm() * tk;
    tk *= T;
  }
  return bound;
}

}  // namespace

core::Status SafetyOptions::Validate() const {
  if (!(emergency_clearance_m >= 0.0) || !std::isfinite(emergency_clearance_m)) {
    return core::BadInput(
        FieldMessage("emergency_clearance_m", emergency_clearance_m, "must be >= 0 and finite"));
  }
  if (!PositiveFinite(max_time_step_s)) {
    return core::BadInput(
        FieldMessage("max_time_step_s", max_time_step_s, "must be > 0 and finite"));
  }
  if (!PositiveFinite(max_space_step_m)) {
    return core::BadInput(
        FieldMessage("max_space_step_m", max_space_step_m, "must be > 0 and finite"));
  }
  if (max_samples < 2 || max_samples > 100000000) {
    return core::BadInput(
        FieldMessage("max_samples", static_cast<double>(max_samples), "must be in [2, 1e8]"));
  }
  const core::Status v = velocity.Validate();
  if (!v.ok()) return core::BadInput("velocity." + v.message());
  return core::Status::Ok();
}

const char* ToString(SafetyVerdict verdict) {
  switch (verdict) {
    case SafetyVerdict::kAccept:
      return "accept";
    case SafetyVerdict::kReject:
      return "reject";
  }
  return "unknown";
}

const char* ToString(SafetyAction action) {
  switch (action) {
    case SafetyAction::kPublish:
      return "publish";
    case SafetyAction::kReplan:
      return "replan";
    case SafetyAction::kHover:
      return "hover";
  }
  return "unknown";
}

core::Result<SafetyCheckResult> CheckTrajectoryClearance(const MincoS3& trajectory,
                                                         const DistanceField& field,
                                                         const SafetyOptions& options,
                                                         double c_front) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  if (trajectory.num_pieces() == 0) return core::BadInput("trajectory: must have pieces");
  if (!field) return core::BadInput("distance field: must be set");
  // The sample counts first, so an absurd trajectory is refused before any field query.
  const int m = trajectory.num_pieces();
  std::vector<std::int64_t> steps(static_cast<std::size_t>(m));
  std::int64_t total = 1;  // the very first sample
  for (int i = 0; i < m; ++i) {
    const double T = trajectory.durations()[i];
    const double by_time = std::ceil(T / options.max_time_step_s);
    const double by_space = std::ceil(SpeedBound(trajectory, i) * T / options.max_space_step_m);
    const double n = std::max({1.0, by_time, by_space});
    // n is compared as a double first: it may not fit an integer.
    const bool too_many = !(n <= static_cast<double>(options.max_samples)) ||
                          total + static_cast<std::int64_t>(n) > options.max_samples;
    if (too_many) {
      // Not checked, so not safe: rejected, and hover (replanning with the same sampling would
      // give a trajectory just as long to check).
      SafetyCheckResult unchecked;
      unchecked.verdict = SafetyVerdict::kReject;
      unchecked.action = SafetyAction::kHover;
      unchecked.min_clearance_m = -std::numeric_limits<double>::infinity();
      unchecked.message =
          "not checked: the trajectory (" + Num(trajectory.total_duration()) +
          " s) needs more than max_samples = " + std::to_string(options.max_samples) +
          " samples at max_time_step_s = " + Num(options.max_time_step_s) +
          " s and max_space_step_m = " + Num(options.max_space_step_m) + " m: hover";
      return unchecked;
    }
    steps[static_cast<std::size_t>(i)] = static_cast<std::int64_t>(n);
    total += static_cast<std::int64_t>(n);
  }
  SafetyCheckResult result;
  result.min_clearance_m = std::numeric_limits<double>::infinity();
  double t0 = 0.0;  // global start time of the piece
  for (int i = 0; i < m; ++i) {
    const double T = trajectory.durations()[i];
    const std::int64_t n = steps[static_cast<std::size_t>(i)];
    // The first piece includes its start; every piece its end (the next piece's start).
    for (std::int64_t j = (i == 0 ? 0 : 1); j <= n; ++j) {
      const double t = T * static_cast<double>(j) / static_cast<double>(n);
      const Vec3 p = trajectory.EvaluatePiece(i, t, 0);
      double d = field(p).distance_m;
      if (!std::isfinite(d)) d = -std::numeric_limits<double>::infinity();
      ++result.samples;
      if (d < result.min_clearance_m) {
        result.min_clearance_m = d;
        result.t_min_s = t0 + t;
        result.p_min_m = p;
      }
    }
    t0 += T;
  }
  const std::string where = " at t = " + Num(result.t_min_s) + " s, (" + Num(result.p_min_m.x()) +
                            ", " + Num(result.p_min_m.y()) + ", " + Num(result.p_min_m.z()) + ")";
  if (result.min_clearance_m >= options.emergency_clearance_m) {
    result.verdict = SafetyVerdict::kAccept;
    result.action = SafetyAction::kPublish;
    result.message = "minimum clearance " + Num(result.min_clearance_m) + " m" + where +
                     " >= emergency threshold " + Num(options.emergency_clearance_m) + " m";
    return result;
  }
  result.verdict = SafetyVerdict::kReject;
  // docs/method.md sec. 6: rejected -> replan or hover, depending on the forward risk
  // (sec. 5's C_stop).
  const bool hover = AdaptLimits(c_front, options.velocity).hover;
  result.action = hover ? SafetyAction::kHover : SafetyAction::kReplan;
  result.message = "minimum clearance " + Num(result.min_clearance_m) + " m" + where +
                   " < emergency threshold " + Num(options.emergency_clearance_m) +
                   " m; forward risk C_front = " + Num(c_front) + (hover ? " >= " : " < ") +
                   "C_stop = " + Num(options.velocity.c_stop) + ": " + (hover ? "hover" : "replan");
  return result;
}

}  // namespace sketchnav::plan
