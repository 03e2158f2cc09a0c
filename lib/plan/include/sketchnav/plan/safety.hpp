#pragma once
/// @file
/// The safety check before a trajectory is published (docs/method.md sec. 6, end): the minimum
/// clearance of the trajectory in the (inflated) local 3D map, sampled densely in time and in
/// space; below the emergency threshold the trajectory is rejected and the caller replans or
/// hovers according to the forward risk C_front (docs/method.md sec. 5). Deterministic.
///
/// Sampling: piece i of duration T_i is cut into n_i equal time steps,
///   n_i = max(1, ceil(T_i / max_time_step_s), ceil(V_i T_i / max_space_step_m)),
/// where V_i = sum_{k=1..5} k |c_{i,k}| T_i^(k-1) bounds the speed on the piece from above (the
/// triangle inequality on p_i'(t) = sum_k k c_{i,k} t^(k-1), 0 <= t <= T_i). So consecutive
/// samples are at most max_time_step_s apart in time and at most max_space_step_m apart along the
/// trajectory; the samples include both ends of every piece. A trajectory that needs more than
/// max_samples samples is not checked, and is rejected (action kHover).

#include <cstdint>
#include <string>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/plan/minco.hpp"
#include "sketchnav/plan/optimizer.hpp"
#include "sketchnav/plan/velocity.hpp"

namespace sketchnav::plan {

/// Parameters of CheckTrajectoryClearance.
struct SafetyOptions {
  /// Emergency clearance: a trajectory whose minimum distance-field value is below it is
  /// rejected, metres; >= 0 and finite. Default 0.15 m (the distance field is already inflated by
  /// the UAV radius, so this is the margin left between the airframe and the obstacle).
  double emergency_clearance_m = 0.15;
  /// Largest time between samples, seconds; > 0 and finite. Default 0.05 s.
  double max_time_step_s = 0.05;
  /// Largest distance along the trajectory between samples, metres; > 0 and finite. Default
  /// 0.025 m (half a 5 cm voxel: an obstacle voxel cannot slip between two samples).
  double max_space_step_m = 0.025;
  /// Upper bound on the number of samples (a guard against absurd durations); in [2, 1e8].
  /// Default 1e6.
  std::int64_t max_samples = 1000000;
  /// Thresholds of the forward-risk decision (only c_s, c_stop and gamma_min matter here; see
  /// AdaptLimits). Default: VelocityOptions' defaults.
  VelocityOptions velocity;

  /// Ok, or the first violated rule: "<field> = <value>: <rule>" (velocity fields prefixed
  /// "velocity.").
  core::Status Validate() const;
};

/// Whether the trajectory may be published.
enum class SafetyVerdict {
  kAccept,  ///< Minimum clearance >= emergency_clearance_m.
  kReject,  ///< Minimum clearance below it (or a non-finite distance sample).
};

/// What the caller should do.
enum class SafetyAction {
  kPublish,  ///< Accepted: publish the trajectory.
  kReplan,   ///< Rejected, forward risk below C_stop: replan (the guide ahead is passable).
  kHover,    ///< Rejected, forward risk at or above C_stop: hover until a safe plan exists.
};

/// "accept", "reject".
const char* ToString(SafetyVerdict verdict);
/// "publish", "replan", "hover".
const char* ToString(SafetyAction action);

/// What CheckTrajectoryClearance returns.
struct SafetyCheckResult {
  SafetyVerdict verdict = SafetyVerdict::kReject;
  SafetyAction action = SafetyAction::kHover;
  /// Minimum distance-field value over the samples, metres (-infinity if a sample was not
  /// finite, or if the trajectory needed more than max_samples samples and none was taken).
  double min_clearance_m = 0.0;
  /// Global time of the first sample with the minimum, seconds.
  double t_min_s = 0.0;
  /// Position of that sample, world frame, metres.
  core::Vec3 p_min_m = core::Vec3::Zero();
  /// Number of distance-field samples taken.
  std::int64_t samples = 0;
  /// One sentence saying why (clearance, threshold, and for a rejection the forward risk).
  std::string message;

  bool accepted() const { return verdict == SafetyVerdict::kAccept; }
};

/// Samples `trajectory` as described in the file comment and compares the minimum clearance
/// with options.emergency_clearance_m. A rejection's action is kHover when AdaptLimits(c_front,
/// options.velocity).hover (C_front >= C_stop, or C_front NaN) and kReplan otherwise. `c_front`
/// is the forward risk of ForwardCost on the current guide (cost units of the C_dyn grid).
/// A trajectory that needs more than options.max_samples samples is rejected unchecked (action
/// kHover, no samples, min_clearance_m -infinity; the message says so). BadInput for invalid
/// options, an empty trajectory or an unset field.
core::Result<SafetyCheckResult> CheckTrajectoryClearance(const MincoS3& trajectory,
                                                         const DistanceField& field,
                                                         const SafetyOptions& options,
                                                         double c_front);

}  // namespace sketchnav::plan
