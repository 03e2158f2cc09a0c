#include "sketchnav/plan/optimizer.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "sketchnav/core/internal/option_format.hpp"

namespace sketchnav::plan {
namespace {

using core::Vec3;
using core::internal::FieldMessage;

// phi(x) = x^3 for x > 0 (C^2 penalty) and its derivative.
inline double Phi(double x) { return x > 0.0 ? x * x * x : 0.0; }
inline double PhiDerivative(double x) { return x > 0.0 ? 3.0 * x * x : 0.0; }

bool NonNegativeFinite(double v) { return v >= 0.0 && std::isfinite(v); }
bool PositiveFinite(double v) { return v > 0.0 && std::isfinite(v); }

// Adapts TrajectoryCost to Ceres (Ceres owns the object it is given). Ceres sees y with
// x = D y, D = diag(1 for the points, tau_scale for the taus): the gradient is D dJ/dx.
class CeresCost final : public ceres::FirstOrderFunction {
 public:
  CeresCost(const TrajectoryCost& cost, Eigen::VectorXd scale)
      : cost_(cost), scale_(std::move(scale)) {}
  bool Evaluate(const double* parameters, double* cost, double* gradient) const override {
    const Eigen::Map<const Eigen::VectorXd> y(parameters, cost_.NumParameters());
    ++evaluations_;
    const TrajectoryCost::Evaluation e = cost_.Evaluate(y.cwiseProduct(scale_));
    if (!std::isfinite(e.cost) || !e.gradient.allFinite()) return false;
    *cost = e.cost;
    if (gradient != nullptr) {
      Eigen::Map<Eigen::VectorXd>(gradient, cost_.NumParameters()) =
          e.gradient.cwiseProduct(scale_);
    }
    return true;
  }
  int NumParameters() const override { return cost_.NumParameters(); }
  int evaluations() const { return evaluations_; }

 private:
  const TrajectoryCost& cost_;
  Eigen::VectorXd scale_;
  mutable int evaluations_ = 0;  // Ceres calls Evaluate from one thread (GradientProblemSolver)
};

// Time of one segment of length `length` from speed u to speed w, cruising at most at v with
// speed changes at a (u, w already consistent with a over the length, except at a given head
// speed above what the segment allows).
double SegmentTime(double length, double u, double w, double v, double a) {
  if (!(length > 0.0)) return 0.0;
  // Peak of the triangle profile; a trapezoid when it would exceed v.
  double peak = std::sqrt((2.0 * a * length + u * u + w * w) / 2.0);
  if (peak > v) peak = std::max({v, u, w});
  const double d_up = std::max(0.0, (peak * peak - u * u) / (2.0 * a));
  const double d_down = std::max(0.0, (peak * peak - w * w) / (2.0 * a));
  if (d_up + d_down > length * (1.0 + 1e-12) || !(peak > 0.0)) {
    // Cannot reach the peak and come back: constant acceleration from u to w.
    return 2.0 * length / std::max(u + w, 1e-9);
  }
  return (peak - u) / a + (peak - w) / a + (length - d_up - d_down) / peak;
}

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
    return core::BadInput(
        FieldMessage("d_soft_m", d_soft_m,
                     "must be >= d_safe_m (" + core::internal::Num(d_safe_m) + ") and finite"));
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
  if (!PositiveFinite(initial_accel_mps2)) {
    return core::BadInput(
        FieldMessage("initial_accel_mps2", initial_accel_mps2, "must be > 0 and finite"));
  }
  if (!PositiveFinite(tau_scale)) {
    return core::BadInput(FieldMessage("tau_scale", tau_scale, "must be > 0 and finite"));
  }
  if (limit_samples_per_piece < 2 || limit_samples_per_piece > 10000) {
    return core::BadInput(
        FieldMessage("limit_samples_per_piece", limit_samples_per_piece, "must be in [2, 10000]"));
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

Eigen::VectorXd TrapezoidalDurations(const std::vector<Vec3>& polyline_m, double v_start_mps,
                                     double v_end_mps, double v_max_mps, double a_max_mps2) {
  SKETCHNAV_CHECK(polyline_m.size() >= 2);
  SKETCHNAV_CHECK(v_max_mps > 0.0 && a_max_mps2 > 0.0);
  const int m = static_cast<int>(polyline_m.size()) - 1;
  const auto at = [&polyline_m](int i) -> const Vec3& {
    return polyline_m[static_cast<std::size_t>(i)];
  };
  std::vector<double> cap(static_cast<std::size_t>(m + 1), v_max_mps);
  cap.front() = std::max(0.0, v_start_mps);
  cap.back() = std::max(0.0, v_end_mps);
  for (int i = 1; i < m; ++i) {
    // Circumradius R = |AB| |BC| |CA| / (2 |AB x BC|); lateral acceleration v^2 / R <= a_max.
    const Vec3 ab = at(i) - at(i - 1);
    const Vec3 bc = at(i + 1) - at(i);
    const double cross = ab.cross(bc).norm();
    if (cross > 1e-12) {
      const double r = ab.norm() * bc.norm() * (at(i + 1) - at(i - 1)).norm() / (2.0 * cross);
      cap[static_cast<std::size_t>(i)] = std::min(v_max_mps, std::sqrt(a_max_mps2 * r));
    }
  }
  std::vector<double> speed = cap;
  for (int i = 1; i <= m; ++i) {  // forward: what the acceleration allows
    const auto u = static_cast<std::size_t>(i);
    const double len = (at(i) - at(i - 1)).norm();
    speed[u] = std::min(speed[u], std::sqrt(speed[u - 1] * speed[u - 1] + 2.0 * a_max_mps2 * len));
  }
  for (int i = m - 1; i >= 1; --i) {  // backward: what the deceleration allows
    const auto u = static_cast<std::size_t>(i);
    const double len = (at(i + 1) - at(i)).norm();
    speed[u] = std::min(speed[u], std::sqrt(speed[u + 1] * speed[u + 1] + 2.0 * a_max_mps2 * len));
  }
  Eigen::VectorXd t(m);
  for (int i = 0; i < m; ++i) {
    const auto u = static_cast<std::size_t>(i);
    t[i] = std::max(0.1, SegmentTime((at(i + 1) - at(i)).norm(), speed[u], speed[u + 1], v_max_mps,
                                     a_max_mps2));
  }
  return t;
}

// The largest |d-th derivative| of piece i on [lo, hi] by golden-section search (the bracket
// around a sampled maximum, where the norm is unimodal), at least `start`.
double RefinePeak(const MincoS3& trajectory, int i, int d, double lo, double hi, double start) {
  constexpr double kInvPhi = 0.6180339887498949;
  const auto f = [&](double t) { return trajectory.EvaluatePiece(i, t, d).norm(); };
  double a = lo;
  double b = hi;
  double c = b - kInvPhi * (b - a);
  double e = a + kInvPhi * (b - a);
  double fc = f(c);
  double fe = f(e);
  double best = std::max(start, std::max(fc, fe));
  for (int it = 0; it < 40 && b - a > 1e-12; ++it) {
    if (fc > fe) {
      b = e;
      e = c;
      fe = fc;
      c = b - kInvPhi * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = e;
      fc = fe;
      e = a + kInvPhi * (b - a);
      fe = f(e);
    }
    best = std::max(best, std::max(fc, fe));
  }
  return best;
}

LimitPeaks SampleLimitPeaks(const MincoS3& trajectory, int samples_per_piece) {
  SKETCHNAV_CHECK(samples_per_piece >= 1);
  SKETCHNAV_CHECK(trajectory.num_pieces() > 0);
  LimitPeaks p;
  for (int i = 0; i < trajectory.num_pieces(); ++i) {
    const double T = trajectory.durations()[i];
    const double h = T / samples_per_piece;
    double v_best = -1.0;
    double a_best = -1.0;
    int v_at = 0;
    int a_at = 0;
    for (int j = 0; j <= samples_per_piece; ++j) {
      const double t = h * j;
      const double v = trajectory.EvaluatePiece(i, t, 1).norm();
      const double a = trajectory.EvaluatePiece(i, t, 2).norm();
      if (v > v_best) {
        v_best = v;
        v_at = j;
      }
      if (a > a_best) {
        a_best = a;
        a_at = j;
      }
    }
    // The piece's largest sample brackets its peak within one step on either side.
    const auto lo = [&](int j) { return std::max(0.0, h * (j - 1)); };
    const auto hi = [&](int j) { return std::min(T, h * (j + 1)); };
    p.speed_mps = std::max(p.speed_mps, RefinePeak(trajectory, i, 1, lo(v_at), hi(v_at), v_best));
    p.accel_mps2 = std::max(p.accel_mps2, RefinePeak(trajectory, i, 2, lo(a_at), hi(a_at), a_best));
  }
  return p;
}

double TimeScaleForLimits(const LimitPeaks& peaks, double v_max_mps, double a_max_mps2) {
  SKETCHNAV_CHECK(v_max_mps > 0.0 && a_max_mps2 > 0.0);
  return std::max({1.0, peaks.speed_mps / v_max_mps, std::sqrt(peaks.accel_mps2 / a_max_mps2)});
}

Eigen::VectorXd TrajectoryCost::InitialParameters() const {
  const int k = static_cast<int>(reference_.cols());
  Eigen::VectorXd x(4 * k + 1);
  std::vector<Vec3> polyline;
  polyline.reserve(static_cast<std::size_t>(k) + 2);
  polyline.push_back(head_.p_m);
  for (int j = 0; j < k; ++j) {
    x.segment<3>(3 * j) = reference_.col(j);
    polyline.push_back(reference_.col(j));
  }
  polyline.push_back(tail_.p_m);
  const Eigen::VectorXd t =
      TrapezoidalDurations(polyline, head_.v_mps.norm(), tail_.v_mps.norm(),
                           options_.initial_speed_mps, options_.initial_accel_mps2);
  for (int i = 0; i <= k; ++i) x[3 * k + i] = TauFromDuration(t[i]);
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
  // docs/method.md sec. 6, J_smooth and its partials.
  e.terms.smooth = traj.JerkEnergy();
  CoefficientGradient partials = traj.JerkEnergyPartials();
  // docs/method.md sec. 6, J_obs and J_feas: trapezoidal time integrals over each piece.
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
  // docs/method.md sec. 6, J_t.
  e.terms.time = traj.total_duration();
  partials.durations.array() += o.lambda_t;
  const ParameterGradient pg = traj.Propagate(partials);
  e.gradient.resize(NumParameters());
  for (int j = 0; j < k; ++j) {
    // docs/method.md sec. 6, J_wp: p(t_j) is the intermediate point q_j.
    const Vec3 diff = x.segment<3>(3 * j) - Vec3(reference_.col(j));
    e.terms.wp += diff.squaredNorm();
    e.gradient.segment<3>(3 * j) = pg.points.col(j) + 2.0 * o.lambda_wp * diff;
  }
  // docs/method.md sec. 6, J_var: the variance of the M segment lengths L_i = |q_i - q_{i-1}| of
  // the polyline head, q_1 .. q_{M-1}, tail. dJ_var/dL_i = 2 (L_i - mean) / M (the mean's own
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

  const int k = static_cast<int>(reference.cols());
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(x.size());
  scale.tail(k + 1).setConstant(options.tau_scale);
  Eigen::VectorXd y = x.cwiseQuotient(scale);
  auto* ceres_cost = new CeresCost(cost, scale);  // owned by `problem`
  ceres::GradientProblem problem(ceres_cost);
  ceres::GradientProblemSolver::Options solver_options;
  solver_options.line_search_direction_type = ceres::LBFGS;
  // Rescale the L-BFGS initial Hessian by the latest curvature pair (Nocedal & Wright, 7.20):
  // with the variables of two kinds, the identity scaling made the first steps far too small.
  solver_options.use_approximate_eigenvalue_bfgs_scaling = true;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.gradient_tolerance = options.gradient_tolerance;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(solver_options, problem, y.data(), &summary);
  x = y.cwiseProduct(scale);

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
  // The limits: J_feas is a penalty, so stretch time where the solution overshoots. A given head
  // or tail faster than the limits cannot be slowed: the check allows those speeds.
  result.checked_v_max_mps = std::max({options.v_max_mps, head.v_mps.norm(), tail.v_mps.norm()});
  result.checked_a_max_mps2 =
      std::max({options.a_max_mps2, head.a_mps2.norm(), tail.a_mps2.norm()});
  result.peaks_before = SampleLimitPeaks(result.trajectory, options.limit_samples_per_piece);
  result.peaks = result.peaks_before;
  if (options.enforce_limits) {
    // 1e-9 of margin so that rounding leaves the scaled peaks at or below the limits. For a
    // trajectory at rest at both ends one pass is exact (the same path, p(t / k)); with a moving
    // head the re-solved path differs slightly, so check again (a few passes at most).
    constexpr double kMargin = 1.0 + 1e-9;
    double total = 1.0;
    for (int pass = 0; pass < 8; ++pass) {
      const double f =
          TimeScaleForLimits(result.peaks, result.checked_v_max_mps, result.checked_a_max_mps2);
      if (f <= 1.0) break;
      total *= f * kMargin;
      Eigen::VectorXd xs = x;
      for (int i = 0; i <= k; ++i) {
        xs[3 * k + i] = TauFromDuration(DurationFromTau(x[3 * k + i]) * total);
      }
      result.trajectory = cost.Trajectory(xs);
      result.peaks = SampleLimitPeaks(result.trajectory, options.limit_samples_per_piece);
    }
    result.time_scale = total;
    result.time_scaled = total > 1.0;
  }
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
