#include "sketchnav/plan/optimizer.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "format.hpp"

namespace sketchnav::plan {
namespace {

using core::Vec3;
using internal::FieldMessage;

// phi(x) = x^3 for x > 0 (C^2 penalty) and its derivative.
inline double Phi(double x) { return x > 0.0 ? x * x * x : 0.0; }
inline double PhiDerivative(double x) { return x > 0.0 ? 3.0 * x * x : 0.0; }

bool NonNegativeFinite(double v) { return v >= 0.0 && std::isfinite(v); }
bool PositiveFinite(double v) { return v > 0.0 && std::isfinite(v); }

// Adapts TrajectoryCost to Ceres (Ceres owns the object it is given).
class CeresCost final : public ceres::FirstOrderFunction {
 public:
  explicit CeresCost(const TrajectoryCost& cost) : cost_(cost) {}
  bool Evaluate(const double* parameters, double* cost, double* gradient) const override {
    const Eigen::Map<const Eigen::VectorXd> x(parameters, cost_.NumParameters());
    ++evaluations_;
    const TrajectoryCost::Evaluation e = cost_.Evaluate(x);
    if (!std::isfinite(e.cost) || !e.gradient.allFinite()) return false;
    *cost = e.cost;
    if (gradient != nullptr)
      Eigen::Map<Eigen::VectorXd>(gradient, cost_.NumParameters()) = e.gradient;
    return true;
  }
  int NumParameters() const override { return cost_.NumParameters(); }
  int evaluations() const { return evaluations_; }

 private:
  const TrajectoryCost& cost_;
  mutable int evaluations_ = 0;  // Ceres calls Evaluate from one thread (GradientProblemSolver)
};

}  // namespace

core::Status OptimizerOptions::Validate() const {
  if (!NonNegativeFinite(lambda_obs)) {
    return core::BadInput(FieldMessage("lambda_obs", lambda_obs, "must be >= 0 and finite"));
  }
  if (!NonNegativeFinite(lambda_feas)) {
    return core::BadInput(FieldMessage("lambda_feas", lambda_feas, "must be >= 0 and finite"));
  }
  if (!NonNegativeFinite(lambda_wp)) {
    return core::BadInput(FieldMessage("lambda_wp", lambda_wp, "must be >= 0 and finite"));
  }
  if (!NonNegativeFinite(lambda_t)) {
    return core::BadInput(FieldMessage("lambda_t", lambda_t, "must be >= 0 and finite"));
  }
  if (!NonNegativeFinite(d_safe_m)) {
    return core::BadInput(FieldMessage("d_safe_m", d_safe_m, "must be >= 0 and finite"));
  }
  if (!NonNegativeFinite(lambda_soft)) {
    return core::BadInput(FieldMessage("lambda_soft", lambda_soft, "must be >= 0 and finite"));
  }
  if (!NonNegativeFinite(lambda_var)) {
    return core::BadInput(FieldMessage("lambda_var", lambda_var, "must be >= 0 and finite"));
  }
  if (!(d_soft_m >= d_safe_m) || !std::isfinite(d_soft_m)) {
    return core::BadInput(FieldMessage(
        "d_soft_m", d_soft_m, "must be >= d_safe_m (" + internal::Num(d_safe_m) + ") and finite"));
  }
  if (!PositiveFinite(v_max_mps)) {
    return core::BadInput(FieldMessage("v_max_mps", v_max_mps, "must be > 0 and finite"));
  }
  if (!PositiveFinite(a_max_mps2)) {
    return core::BadInput(FieldMessage("a_max_mps2", a_max_mps2, "must be > 0 and finite"));
  }
  if (samples_per_piece < 1 || samples_per_piece > 1000) {
    return core::BadInput(
        FieldMessage("samples_per_piece", samples_per_piece, "must be in [1, 1000]"));
  }
  if (!PositiveFinite(initial_speed_mps)) {
    return core::BadInput(
        FieldMessage("initial_speed_mps", initial_speed_mps, "must be > 0 and finite"));
  }
  if (max_iterations < 1) {
    return core::BadInput(FieldMessage("max_iterations", max_iterations, "must be >= 1"));
  }
  if (!PositiveFinite(function_tolerance)) {
    return core::BadInput(
        FieldMessage("function_tolerance", function_tolerance, "must be > 0 and finite"));
  }
  if (!PositiveFinite(gradient_tolerance)) {
    return core::BadInput(
        FieldMessage("gradient_tolerance", gradient_tolerance, "must be > 0 and finite"));
  }
  return core::Status::Ok();
}

TrajectoryCost::TrajectoryCost(BoundaryState head, BoundaryState tail, Eigen::Matrix3Xd reference,
                               DistanceField field, OptimizerOptions options)
    : head_(std::move(head)),
      tail_(std::move(tail)),
      reference_(std::move(reference)),
      field_(std::move(field)),
      options_(std::move(options)) {
  SKETCHNAV_CHECK(options_.Validate().ok());
  SKETCHNAV_CHECK(static_cast<bool>(field_));
}

Eigen::VectorXd TrajectoryCost::InitialParameters() const {
  const int k = static_cast<int>(reference_.cols());
  Eigen::VectorXd x(4 * k + 1);
  for (int j = 0; j < k; ++j) x.segment<3>(3 * j) = reference_.col(j);
  Vec3 prev = head_.p_m;
  for (int i = 0; i <= k; ++i) {
    const Vec3 next = i < k ? Vec3(reference_.col(i)) : tail_.p_m;
    const double t = std::max(0.1, (next - prev).norm() / options_.initial_speed_mps);
    x[3 * k + i] = TauFromDuration(t);
    prev = next;
  }
  return x;
}

MincoS3 TrajectoryCost::Trajectory(const Eigen::VectorXd& x) const {
  const int k = static_cast<int>(reference_.cols());
  SKETCHNAV_CHECK(x.size() == NumParameters());
  Eigen::Matrix3Xd q(3, k);
  for (int j = 0; j < k; ++j) q.col(j) = x.segment<3>(3 * j);
  Eigen::VectorXd t(k + 1);
  for (int i = 0; i <= k; ++i) t[i] = DurationFromTau(x[3 * k + i]);
  auto traj = MincoS3::Create(head_, tail_, q, t);
  SKETCHNAV_CHECK(traj.ok());  // durations are positive by construction; inputs were checked
  return *std::move(traj);
}

TrajectoryCost::Evaluation TrajectoryCost::Evaluate(const Eigen::VectorXd& x) const {
  const int k = static_cast<int>(reference_.cols());
  const int m = k + 1;
  const MincoS3 traj = Trajectory(x);
  const OptimizerOptions& o = options_;
  Evaluation e;
  // METHOD.md sec. 6, J_smooth and its partials.
  e.terms.smooth = traj.JerkEnergy();
  CoefficientGradient partials = traj.JerkEnergyPartials();
  // METHOD.md sec. 6, J_obs and J_feas: trapezoidal time integrals over each piece.
  const int kappa = o.samples_per_piece;
  const double v2 = o.v_max_mps * o.v_max_mps;
  const double a2 = o.a_max_mps2 * o.a_max_mps2;
  for (int i = 0; i < m; ++i) {
    const double T = traj.durations()[i];
    const double dt = T / kappa;
    for (int j = 0; j <= kappa; ++j) {
      const double w = (j == 0 || j == kappa) ? 0.5 : 1.0;
      const double s = static_cast<double>(j) / kappa;
      const double t = s * T;
      const Vec3 p = traj.EvaluatePiece(i, t, 0);
      const Vec3 v = traj.EvaluatePiece(i, t, 1);
      const Vec3 a = traj.EvaluatePiece(i, t, 2);
      const Vec3 jerk = traj.EvaluatePiece(i, t, 3);
      const DistanceSample d = field_(p);
      const double x_obs = o.d_safe_m - d.distance_m;
      const double x_soft = o.d_soft_m - d.distance_m;
      const double x_v = v.squaredNorm() - v2;
      const double x_a = a.squaredNorm() - a2;
      const double g_obs = Phi(x_obs);
      const double g_soft = Phi(x_soft);
      const double g_feas = Phi(x_v) + Phi(x_a);
      e.terms.obs += w * dt * g_obs;
      e.terms.soft += w * dt * g_soft;
      e.terms.feas += w * dt * g_feas;
      const double g = o.lambda_obs * g_obs + o.lambda_soft * g_soft + o.lambda_feas * g_feas;
      const Vec3 dg_dp =
          -(o.lambda_obs * PhiDerivative(x_obs) + o.lambda_soft * PhiDerivative(x_soft)) *
          d.gradient;
      const Vec3 dg_dv = o.lambda_feas * PhiDerivative(x_v) * 2.0 * v;
      const Vec3 dg_da = o.lambda_feas * PhiDerivative(x_a) * 2.0 * a;
      if (g == 0.0 && dg_dp.isZero(0.0) && dg_dv.isZero(0.0) && dg_da.isZero(0.0)) continue;
      // d/dc_{i,k} of p, v, a at local time t: t^k, k t^(k-1), k (k-1) t^(k-2).
      double tk[6];
      tk[0] = 1.0;
      for (int q = 1; q < 6; ++q) tk[q] = tk[q - 1] * t;
      for (int q = 0; q < 6; ++q) {
        Vec3 row = dg_dp * tk[q];
        if (q >= 1) row += dg_dv * (q * tk[q - 1]);
        if (q >= 2) row += dg_da * (q * (q - 1) * tk[q - 2]);
        partials.coefficients.row(6 * i + q) += (w * dt) * row.transpose();
      }
      // d/dT_i: the interval dt = T / kappa and the sample time t = s T both move with T.
      partials.durations[i] +=
          w * (g / kappa + dt * s * (dg_dp.dot(v) + dg_dv.dot(a) + dg_da.dot(jerk)));
    }
  }
  // METHOD.md sec. 6, J_t.
  e.terms.time = traj.total_duration();
  partials.durations.array() += o.lambda_t;
  const ParameterGradient pg = traj.Propagate(partials);
  e.gradient.resize(NumParameters());
  for (int j = 0; j < k; ++j) {
    // METHOD.md sec. 6, J_wp: p(t_j) is the intermediate point q_j.
    const Vec3 diff = x.segment<3>(3 * j) - Vec3(reference_.col(j));
    e.terms.wp += diff.squaredNorm();
    e.gradient.segment<3>(3 * j) = pg.points.col(j) + 2.0 * o.lambda_wp * diff;
  }
  // METHOD.md sec. 6, J_var: the variance of the M segment lengths L_i = |q_i - q_{i-1}| of the
  // polyline head, q_1 .. q_{M-1}, tail. dJ_var/dL_i = 2 (L_i - mean) / M (the mean's own
  // derivative cancels: the deviations sum to zero); dL_i/dq_i = u_i, dL_i/dq_{i-1} = -u_i with
  // u_i the unit direction (zero for a degenerate segment).
  {
    std::vector<Vec3> u(static_cast<std::size_t>(m));
    Eigen::VectorXd len(m);
    for (int i = 0; i < m; ++i) {
      const Vec3 a = i == 0 ? head_.p_m : Vec3(x.segment<3>(3 * (i - 1)));
      const Vec3 b = i == k ? tail_.p_m : Vec3(x.segment<3>(3 * i));
      len[i] = (b - a).norm();
      u[static_cast<std::size_t>(i)] = len[i] > 0.0 ? Vec3((b - a) / len[i]) : Vec3::Zero();
    }
    const double mean = len.mean();
    e.terms.var = (len.array() - mean).square().sum() / m;
    for (int i = 0; i < m; ++i) {
      const Vec3 gi = (o.lambda_var * 2.0 * (len[i] - mean) / m) * u[static_cast<std::size_t>(i)];
      if (i < k) e.gradient.segment<3>(3 * i) += gi;        // q_i is the segment's end
      if (i > 0) e.gradient.segment<3>(3 * (i - 1)) -= gi;  // q_{i-1} is its start
    }
  }
  for (int i = 0; i < m; ++i) {
    e.gradient[3 * k + i] = pg.durations[i] * DurationFromTauDerivative(x[3 * k + i]);
  }
  e.terms.total = e.terms.smooth + o.lambda_obs * e.terms.obs + o.lambda_soft * e.terms.soft +
                  o.lambda_feas * e.terms.feas + o.lambda_var * e.terms.var +
                  o.lambda_wp * e.terms.wp + o.lambda_t * e.terms.time;
  e.cost = e.terms.total;
  return e;
}

const char* ToString(OptimizerTermination termination) {
  switch (termination) {
    case OptimizerTermination::kConverged:
      return "converged";
    case OptimizerTermination::kNoConvergence:
      return "no_convergence";
    case OptimizerTermination::kFailure:
      return "failure";
  }
  return "unknown";
}

core::Result<OptimizerResult> OptimizeTrajectory(const BoundaryState& head,
                                                 const BoundaryState& tail,
                                                 const Eigen::Matrix3Xd& reference,
                                                 const DistanceField& field,
                                                 const OptimizerOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  if (!reference.allFinite()) return core::BadInput("reference: must be finite");
  if (!head.p_m.allFinite() || !head.v_mps.allFinite() || !head.a_mps2.allFinite()) {
    return core::BadInput("head state: must be finite");
  }
  if (!tail.p_m.allFinite() || !tail.v_mps.allFinite() || !tail.a_mps2.allFinite()) {
    return core::BadInput("tail state: must be finite");
  }
  if (!field) return core::BadInput("distance field: must be set");
  const TrajectoryCost cost(head, tail, reference, field, options);
  Eigen::VectorXd x = cost.InitialParameters();
  OptimizerResult result;
  result.initial = cost.Evaluate(x).terms;

  auto* ceres_cost = new CeresCost(cost);  // owned by `problem`
  ceres::GradientProblem problem(ceres_cost);
  ceres::GradientProblemSolver::Options solver_options;
  solver_options.line_search_direction_type = ceres::LBFGS;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.gradient_tolerance = options.gradient_tolerance;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(solver_options, problem, x.data(), &summary);

  switch (summary.termination_type) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS:
      result.termination = OptimizerTermination::kConverged;
      break;
    case ceres::NO_CONVERGENCE:
      result.termination = OptimizerTermination::kNoConvergence;
      break;
    default:
      result.termination = OptimizerTermination::kFailure;
      break;
  }
  result.message = summary.message;
  result.iterations = static_cast<int>(summary.iterations.size()) - 1;  // entry 0 is the start
  result.evaluations = ceres_cost->evaluations();
  result.final = cost.Evaluate(x).terms;
  result.trajectory = cost.Trajectory(x);
  double clearance = std::numeric_limits<double>::infinity();
  for (int i = 0; i < result.trajectory.num_pieces(); ++i) {
    const double T = result.trajectory.durations()[i];
    for (int j = 0; j <= options.samples_per_piece; ++j) {
      const Vec3 p = result.trajectory.EvaluatePiece(i, T * j / options.samples_per_piece, 0);
      clearance = std::min(clearance, field(p).distance_m);
    }
  }
  result.min_clearance_m = clearance;
  return result;
}

}  // namespace sketchnav::plan
