#pragma once
/// @file
/// Guide-driven trajectory optimisation (docs/method.md sec. 6): a MINCO trajectory from a head
/// state to a tail state through M - 1 intermediate points, minimising
///   J = J_smooth + l_obs J_obs + l_soft J_soft + l_feas J_feas + l_var J_var + l_wp J_wp + l_t J_t
/// over the intermediate points q and the durations T (T = DurationFromTau(tau), so T > 0), with
/// Ceres' gradient-based solver (ceres::GradientProblem, L-BFGS line search).
///
/// Terms (all deterministic; time integrals by the trapezoidal rule on `samples_per_piece`
/// intervals per piece):
///   J_smooth = jerk energy (MincoS3::JerkEnergy);
///   J_obs    = integral of phi(d_safe - d(p(t))) dt, d from the distance field (the hard margin);
///   J_soft   = integral of phi(d_soft - d(p(t))) dt with d_soft >= d_safe (a soft margin: a gentle
///              push away from obstacles that are near but not yet inside d_safe);
///   J_feas   = integral of phi(|v|^2 - v_max^2) + phi(|a|^2 - a_max^2) dt (adapted limits);
///   J_var    = (1/M) sum_i (L_i - mean L)^2, L_i = |q_i - q_{i-1}| the lengths of the M segments
///              of the polyline head, q_1 .. q_{M-1}, tail (evenness of the intermediate points),
///              m^2;
///   J_wp     = sum_k |p(t_k) - q_ref_k|^2, m^2. Choice of t_k: reference sample k (column k of
///              `reference`) is matched at the k-th joint t_k = T_1 + .. + T_k, where the MINCO
///              trajectory passes exactly through the intermediate point q_k; so p(t_k) = q_k and
///              J_wp = sum_k |q_k - q_ref_k|^2, with no dependence on the durations. The caller
///              passes one reference sample per intermediate point (M - 1 samples);
///   J_t      = sum_i T_i;
/// with phi(x) = x^3 for x > 0 and 0 otherwise (C^2).
///
/// Initial guess: q = the reference, durations from a trapezoidal velocity profile along the
/// polyline head, q_1 .. q_{M-1}, tail (TrapezoidalDurations: cruise at initial_speed_mps, speed
/// changes at initial_accel_mps2, slower at sharp turns), which is close to the optimum, so the
/// solver starts near the limits instead of far below or above them.
///
/// J_feas is a penalty, so the optimum may overshoot the limits a little. With enforce_limits
/// (default) OptimizeTrajectory then checks speed and acceleration on a dense sampling and, if a
/// limit is exceeded, stretches time: all durations are multiplied by the smallest k >= 1 that
/// brings the peaks within the limits (v / k, a / k^2 for a trajectory that starts and ends at
/// rest: the same path, flown slower), and re-solves the trajectory with the scaled durations.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/plan/minco.hpp"

namespace sketchnav::plan {

/// Distance to the nearest obstacle at a point and its gradient (world frame, metres).
struct DistanceSample {
  double distance_m = 0.0;
  core::Vec3 gradient = core::Vec3::Zero();
};

/// A distance field: must be deterministic and, for the gradient to be exact, differentiable
/// where it is sampled.
using DistanceField = std::function<DistanceSample(const core::Vec3&)>;

/// Weights and parameters of the trajectory cost and the solver.
struct OptimizerOptions {
  /// l_obs, weight of J_obs; >= 0. Default 1e4 (10 cm inside d_safe for 1 s costs 10).
  double lambda_obs = 1e4;
  /// l_soft, weight of J_soft; >= 0. Default 100 (0.2 m inside d_soft for 1 s costs 0.8, a
  /// nudge next to J_obs's 1e4).
  double lambda_soft = 100.0;
  /// l_feas, weight of J_feas; >= 0. Default 1e3.
  double lambda_feas = 1e3;
  /// l_var, weight of J_var, 1/m^2; >= 0. Default 10 (segments of 0.5 m and 1.5 m cost 2.5).
  double lambda_var = 10.0;
  /// l_wp, weight of J_wp, 1/m^2; >= 0. Default 100.
  double lambda_wp = 100.0;
  /// l_t, weight of J_t, 1/s; >= 0. Default 100.
  double lambda_t = 100.0;
  /// Clearance below which J_obs is positive, metres; >= 0. Default 0.4 m.
  double d_safe_m = 0.4;
  /// Soft clearance d_soft below which J_soft is positive, metres; >= d_safe_m. Default 0.6 m.
  double d_soft_m = 0.6;
  /// Speed limit for J_feas (docs/method.md sec. 5's v'max), m/s; > 0. Default 1.5.
  double v_max_mps = 1.5;
  /// Acceleration limit for J_feas (a'max), m/s^2; > 0. Default 2.0.
  double a_max_mps2 = 2.0;
  /// Trapezoid intervals per piece for J_obs and J_feas; in [1, 1000]. Default 16.
  int samples_per_piece = 16;
  /// Cruise speed of the initial trapezoidal profile (TrapezoidalDurations), m/s; > 0.
  /// Default 1.0. PlanTrajectory sets it from the limits.
  double initial_speed_mps = 1.0;
  /// Acceleration of the initial trapezoidal profile, m/s^2; > 0. Default 1.0 (half of
  /// a_max_mps2: a minimum-jerk start from rest peaks at about twice its mean acceleration).
  /// PlanTrajectory sets it from the limits.
  double initial_accel_mps2 = 1.0;
  /// Scaling of the duration variables in the solver: L-BFGS works on tau / tau_scale, so that
  /// a step moves the durations and the points (metres) by comparable amounts of cost (the
  /// Hessian's diagonal is about 10 x larger for the points than for tau on the samples);
  /// > 0 and finite. Default 3. Does not change the minimum, only the way to it.
  double tau_scale = 3.0;
  /// L-BFGS iteration limit; >= 1. Default 200.
  int max_iterations = 200;
  /// Ceres' function_tolerance (relative cost change per iteration); > 0. Default 1e-6
  /// (Ceres' default; 1e-10 made the solver run 600 more iterations for the last 0.1 % of J).
  double function_tolerance = 1e-6;
  /// Ceres' gradient_tolerance; > 0. Default 1e-8.
  double gradient_tolerance = 1e-8;
  /// After the solve, stretch time until speed and acceleration are within v_max_mps and
  /// a_max_mps2 on a dense sampling (see the file comment). Default true.
  bool enforce_limits = true;
  /// Samples per piece of the limit check (SampleLimitPeaks: each piece's largest sample is then
  /// refined between its neighbours); in [2, 10000]. Default 64.
  int limit_samples_per_piece = 64;

  /// Ok, or the first violated rule: "<field> = <value>: <rule>".
  core::Status Validate() const;
};

/// The value of each term (unweighted) and the weighted total.
struct TermCosts {
  double smooth = 0.0;
  double obs = 0.0;
  double soft = 0.0;
  double feas = 0.0;
  double var = 0.0;
  double wp = 0.0;
  double time = 0.0;
  double total = 0.0;
};

/// The cost J(x) with x = [q_1 (3) .. q_{M-1} (3), tau_1 .. tau_M], for the gradient checks and
/// for the solver. M = reference.cols() + 1.
class TrajectoryCost {
 public:
  /// Precondition: options valid (checked); `field` callable.
  TrajectoryCost(BoundaryState head, BoundaryState tail, Eigen::Matrix3Xd reference,
                 DistanceField field, OptimizerOptions options);

  int NumParameters() const { return static_cast<int>(4 * reference_.cols() + 1); }
  /// The initial x: q = reference, durations TrapezoidalDurations(head, reference, tail) with
  /// the head's and tail's speeds, initial_speed_mps and initial_accel_mps2.
  Eigen::VectorXd InitialParameters() const;
  /// Cost, gradient (size NumParameters()) and the terms at x. Precondition: size (checked).
  struct Evaluation {
    double cost = 0.0;
    Eigen::VectorXd gradient;
    TermCosts terms;
  };
  Evaluation Evaluate(const Eigen::VectorXd& x) const;
  /// The trajectory at x.
  MincoS3 Trajectory(const Eigen::VectorXd& x) const;

 private:
  BoundaryState head_;
  BoundaryState tail_;
  Eigen::Matrix3Xd reference_;
  DistanceField field_;
  OptimizerOptions options_;
};

/// Durations (seconds, one per segment of `polyline_m`, at least 0.1 s each) of a trapezoidal
/// velocity profile along the polyline: speed v_start_mps at its first point and v_end_mps at its
/// last, at most v_max_mps, at most sqrt(a_max_mps2 R) at an inner point whose neighbours and
/// itself lie on a circle of radius R, speed changes at a_max_mps2 (forward and backward passes,
/// then per segment: accelerate, cruise, decelerate; a segment that cannot reach its end speed is
/// flown at constant acceleration). Precondition: >= 2 points, limits > 0 (checked).
Eigen::VectorXd TrapezoidalDurations(const std::vector<core::Vec3>& polyline_m, double v_start_mps,
                                     double v_end_mps, double v_max_mps, double a_max_mps2);

/// Peak speed and acceleration of a trajectory on a dense sampling.
struct LimitPeaks {
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;
};

/// Peaks of |v| and |a|: per piece, the largest of `samples_per_piece` + 1 equally spaced
/// samples, refined by a golden-section search between its neighbouring samples (so a peak
/// between samples is found to ~1e-12 s, unless a second, higher local maximum hides between two
/// samples of one piece). Precondition: samples_per_piece >= 1, a non-empty trajectory (checked).
LimitPeaks SampleLimitPeaks(const MincoS3& trajectory, int samples_per_piece);

/// The smallest k >= 1 with peaks.speed_mps / k <= v_max_mps and peaks.accel_mps2 / k^2 <=
/// a_max_mps2: max(1, speed / v_max, sqrt(accel / a_max)). Precondition: limits > 0 (checked).
double TimeScaleForLimits(const LimitPeaks& peaks, double v_max_mps, double a_max_mps2);

/// How the solver stopped.
enum class OptimizerTermination {
  kConverged,      ///< A Ceres tolerance was met.
  kNoConvergence,  ///< max_iterations was reached; the trajectory is the last iterate.
  kFailure,        ///< Ceres failed (e.g. the line search could not make progress).
};

/// "converged", "no_convergence", "failure".
const char* ToString(OptimizerTermination termination);

/// What OptimizeTrajectory returns.
struct OptimizerResult {
  OptimizerTermination termination = OptimizerTermination::kFailure;
  /// Ceres' message.
  std::string message;
  /// L-BFGS iterations.
  int iterations = 0;
  /// Cost evaluations (each one solve and one adjoint solve).
  int evaluations = 0;
  TermCosts initial;
  TermCosts final;
  /// The optimised trajectory (the initial one if Ceres failed before any step).
  MincoS3 trajectory;
  /// Minimum distance-field value over the trajectory's samples, metres (after any time scaling).
  double min_clearance_m = 0.0;
  /// The factor k >= 1 all durations of the optimiser's solution were multiplied by to respect
  /// the limits (enforce_limits); 1 when they already did. `final` is the cost of the optimiser's
  /// solution, before scaling.
  double time_scale = 1.0;
  /// Whether time was stretched (time_scale > 1).
  bool time_scaled = false;
  /// Peak speed and acceleration of the optimiser's solution before scaling and of `trajectory`
  /// (after), on the limit check's sampling. With a moving head each stretch is re-solved with
  /// the head state kept and checked again, at most 8 times: `peaks` then says what is left.
  LimitPeaks peaks_before;
  LimitPeaks peaks;
  /// The limits the check used: v_max_mps and a_max_mps2, raised to the head's and tail's speed
  /// and acceleration when those exceed them (no time scaling can slow the given ends).
  double checked_v_max_mps = 0.0;
  double checked_a_max_mps2 = 0.0;
};

/// Optimises from the initial guess of TrajectoryCost. BadInput for invalid options, a reference
/// with non-finite values, or non-finite boundary states. Deterministic (single-threaded).
core::Result<OptimizerResult> OptimizeTrajectory(const BoundaryState& head,
                                                 const BoundaryState& tail,
                                                 const Eigen::Matrix3Xd& reference,
                                                 const DistanceField& field,
                                                 const OptimizerOptions& options = {});

}  // namespace sketchnav::plan
