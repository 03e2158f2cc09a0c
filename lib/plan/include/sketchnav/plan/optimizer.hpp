#pragma once
/// @file
/// Guide-driven trajectory optimisation (METHOD.md sec. 6): a MINCO trajectory from a head state
/// to a tail state through M - 1 intermediate points, minimising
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
  /// Speed limit for J_feas (METHOD.md sec. 5's v'max), m/s; > 0. Default 1.5.
  double v_max_mps = 1.5;
  /// Acceleration limit for J_feas (a'max), m/s^2; > 0. Default 2.0.
  double a_max_mps2 = 2.0;
  /// Trapezoid intervals per piece for J_obs and J_feas; in [1, 1000]. Default 16.
  int samples_per_piece = 16;
  /// Initial durations: segment length / initial_speed_mps (at least 0.1 s); > 0. Default 1.0.
  double initial_speed_mps = 1.0;
  /// L-BFGS iteration limit; >= 1. Default 200.
  int max_iterations = 200;
  /// Ceres' function_tolerance (relative cost change); > 0. Default 1e-10.
  double function_tolerance = 1e-10;
  /// Ceres' gradient_tolerance; > 0. Default 1e-8.
  double gradient_tolerance = 1e-8;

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
  /// The initial x: q = reference, durations from segment lengths and initial_speed_mps.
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
  /// Minimum distance-field value over the trajectory's samples, metres.
  double min_clearance_m = 0.0;
};

/// Optimises from the initial guess of TrajectoryCost. BadInput for invalid options, a reference
/// with non-finite values, or non-finite boundary states. Deterministic (single-threaded).
core::Result<OptimizerResult> OptimizeTrajectory(const BoundaryState& head,
                                                 const BoundaryState& tail,
                                                 const Eigen::Matrix3Xd& reference,
                                                 const DistanceField& field,
                                                 const OptimizerOptions& options = {});

}  // namespace sketchnav::plan
