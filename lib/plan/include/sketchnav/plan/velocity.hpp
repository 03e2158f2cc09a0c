#pragma once
/// @file
/// Adaptive velocity limits of docs/method.md sec. 5: the forward risk C_front (max C_dyn over
/// samples on the guide ahead of the UAV) scales the nominal speed and acceleration limits down
/// between two thresholds and commands a hover above the upper one. Deterministic.

#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/map/grid2d.hpp"

namespace sketchnav::plan {

/// The most forward samples ForwardCost takes per call (VelocityOptions::Validate checks
/// lookahead_m / sample_spacing_m against it).
inline constexpr double kMaxForwardSamples = 1e6;

/// Parameters of the adaptive limits (docs/method.md sec. 5). Costs in the C_dyn grid's units.
struct VelocityOptions {
  /// Slow-down threshold C_s: below it the nominal limits hold; >= 0 and < c_stop. Default 50.
  double c_s = 50.0;
  /// Stop threshold C_stop: at or above it the UAV hovers; > c_s. Default 200 (below the
  /// default lethal 254, so inflation close to an obstacle already stops the UAV).
  double c_stop = 200.0;
  /// Ratio gamma reached as C_front approaches C_stop; in (0, 1]. Default 0.3.
  double gamma_min = 0.3;
  /// Nominal speed limit v_max, m/s; > 0. Default 1.5 m/s.
  double v_max_mps = 1.5;
  /// Nominal acceleration limit a_max, m/s^2; > 0. Default 2.0 m/s^2.
  double a_max_mps2 = 2.0;
  /// Floor of the adapted speed limit v_min, m/s; in [0, v_max_mps]. Default 0.3 m/s.
  double v_min_mps = 0.3;
  /// Floor of the adapted acceleration limit a_min, m/s^2; in [0, a_max_mps2]. Default 0.5.
  double a_min_mps2 = 0.5;
  /// Spacing of the forward samples S_p along the guide, metres; > 0 and at least
  /// lookahead_m / kMaxForwardSamples. Default 0.1 m (two cells at the default 5 cm resolution;
  /// smaller than an obstacle worth seeing).
  double sample_spacing_m = 0.1;
  /// How far ahead along the guide to sample, metres; >= 0. Default 2.0 m (about the braking
  /// distance at v_max plus a margin).
  double lookahead_m = 2.0;

  /// Ok, or the first violated rule: "<field> = <value>: <rule>".
  core::Status Validate() const;
};

/// Limits for the trajectory optimiser (J_feas) and the tracker.
struct VelocityLimits {
  /// The ratio gamma: 1 nominal, in [gamma_min, 1] when slowing, 0 when hovering.
  double gamma = 1.0;
  /// v'max, m/s (0 when hovering).
  double v_max_mps = 0.0;
  /// a'max, m/s^2 (the nominal a_max when hovering: full authority to brake).
  double a_max_mps2 = 0.0;
  /// C_front >= C_stop: stop tracking, hover until a safe guide or trajectory exists.
  bool hover = false;
};

/// docs/method.md sec. 5:
///   C_front <  C_s:           gamma = 1, nominal limits;
///   C_s <= C_front < C_stop:  gamma = 1 - (C_front - C_s) / (C_stop - C_s) * (1 - gamma_min),
///                             v'max = max(v_min, gamma v_max), a'max = max(a_min, gamma a_max);
///   C_front >= C_stop:        hover.
/// A NaN C_front is treated as +infinity (hover). Precondition: options valid (checked).
VelocityLimits AdaptLimits(double c_front, const VelocityOptions& options);

/// The forward risk and where it was found.
struct ForwardRisk {
  /// max C_dyn over the samples; +infinity if a sample lies outside the grid.
  double c_front = 0.0;
  /// Number of samples taken.
  int samples = 0;
  /// The first sample with the maximum cost, world frame, metres.
  core::Vec2 worst_m = core::Vec2::Zero();
};

/// Samples the guide polyline `guide_m` ahead of `position_m`: from the guide point nearest to the
/// position (the first of equally near ones), every sample_spacing_m along the guide up to
/// lookahead_m, plus the guide's end if it comes first. C_front is the maximum of `c_dyn` at the
/// samples' cells. BadInput for invalid options or an empty guide.
core::Result<ForwardRisk> ForwardCost(const map::CostGrid& c_dyn,
                                      const std::vector<core::Vec2>& guide_m,
                                      const core::Vec2& position_m, const VelocityOptions& options);

}  // namespace sketchnav::plan
