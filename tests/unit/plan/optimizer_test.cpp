#include "sketchnav/plan/optimizer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sketchnav/core/rng.hpp"

namespace sketchnav::plan {
namespace {

using core::Vec3;

// A smooth distance field: a vertical cylinder of radius r around (cx, cy).
DistanceField Cylinder(double cx, double cy, double r) {
  return [=](const Vec3& p) {
    const Eigen::Vector2d d(p.x() - cx, p.y() - cy);
    const double n = d.norm();
    DistanceSample s;
    s.distance_m = n - r;
    if (n > 0.0) s.gradient = Vec3(d.x() / n, d.y() / n, 0.0);
    return s;
  };
}

DistanceField FreeSpace() {
  return [](const Vec3&) { return DistanceSample{100.0, Vec3::Zero()}; };
}

TEST(OptimizerTest, DefaultOptionsAreValid) { EXPECT_TRUE(OptimizerOptions{}.Validate().ok()); }

TEST(OptimizerTest, ValidateNamesFieldValueAndRule) {
  OptimizerOptions o;
  o.lambda_obs = -1.0;
  EXPECT_EQ(o.Validate().message(), "lambda_obs = -1: must be >= 0 and finite");
  o = OptimizerOptions{};
  o.samples_per_piece = 0;
  EXPECT_EQ(o.Validate().message(), "samples_per_piece = 0: must be in [1, 1000]");
  o = OptimizerOptions{};
  o.v_max_mps = 0.0;
  EXPECT_EQ(o.Validate().message(), "v_max_mps = 0: must be > 0 and finite");
  Eigen::Matrix3Xd ref = Eigen::Matrix3Xd::Zero(3, 1);
  ref(0, 0) = std::nan("");
  auto r = OptimizeTrajectory(BoundaryState{}, BoundaryState{}, ref, FreeSpace());
  EXPECT_EQ(r.status().message(), "reference: must be finite");
}

TEST(OptimizerTest, ValidateNewTerms) {
  OptimizerOptions o;
  o.lambda_soft = -2.0;
  EXPECT_EQ(o.Validate().message(), "lambda_soft = -2: must be >= 0 and finite");
  o = OptimizerOptions{};
  o.lambda_var = std::nan("");
  EXPECT_EQ(o.Validate().message(), "lambda_var = nan: must be >= 0 and finite");
  o = OptimizerOptions{};
  o.d_soft_m = 0.3;
  EXPECT_EQ(o.Validate().message(), "d_soft_m = 0.3: must be >= d_safe_m (0.4) and finite");
}

// Central differences of cost.Evaluate at x, relative error of the analytic gradient.
double GradientError(const TrajectoryCost& cost, const Eigen::VectorXd& x) {
  const TrajectoryCost::Evaluation e = cost.Evaluate(x);
  Eigen::VectorXd fd(x.size());
  for (int i = 0; i < x.size(); ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[i]));
    Eigen::VectorXd a = x, b = x;
    a[i] += h;
    b[i] -= h;
    fd[i] = (cost.Evaluate(a).cost - cost.Evaluate(b).cost) / (2 * h);
  }
  return (e.gradient - fd).norm() / fd.norm();
}

// A random instance: k intermediate points near the x axis, a pillar beside them.
struct Instance {
  BoundaryState head, tail;
  Eigen::Matrix3Xd ref;
};
Instance RandomInstance(core::Rng& rng) {
  const int k = static_cast<int>(rng.UniformInt(1, 5));
  Instance in;
  in.head.p_m = Vec3(0.0, 0.0, 1.0);
  in.head.v_mps = Vec3(rng.Uniform(-1, 1), rng.Uniform(-1, 1), 0.0);
  in.tail.p_m = Vec3(k + 1.0, rng.Uniform(-1, 1), 1.0);
  in.ref.resize(3, k);
  for (int j = 0; j < k; ++j) {
    in.ref.col(j) = Vec3(j + 1.0 + rng.Uniform(-0.4, 0.4), rng.Uniform(-0.5, 0.5), 1.0);
  }
  return in;
}

// Each of J_soft and J_var alone (every other weight 0 except the smoothness term, which has no
// weight), against central differences: relative error <= 1e-6.
TEST(OptimizerTest, SoftAndVarGradientsMatchFiniteDifferences) {
  core::Rng rng(77, 1);
  for (int trial = 0; trial < 8; ++trial) {
    const Instance in = RandomInstance(rng);
    const int k = static_cast<int>(in.ref.cols());
    OptimizerOptions base;
    base.lambda_obs = 0.0;
    base.lambda_feas = 0.0;
    base.lambda_wp = 0.0;
    base.lambda_t = 0.0;
    base.lambda_soft = 0.0;
    base.lambda_var = 0.0;
    base.d_safe_m = 0.1;  // J_obs stays zero: only the soft margin reaches the trajectory
    base.d_soft_m = 1.0;
    OptimizerOptions soft = base;
    soft.lambda_soft = 1e3;
    OptimizerOptions var = base;
    var.lambda_var = 1e3;
    const DistanceField field = Cylinder(0.5 * (k + 1), 0.6, 0.2);
    for (const OptimizerOptions& o : {soft, var}) {
      const TrajectoryCost cost(in.head, in.tail, in.ref, field, o);
      Eigen::VectorXd x = cost.InitialParameters();
      for (int i = 0; i < x.size(); ++i) x[i] += rng.Uniform(-0.1, 0.1);
      const TrajectoryCost::Evaluation e = cost.Evaluate(x);
      if (o.lambda_soft > 0.0) {
        EXPECT_GT(e.terms.soft, 0.0);
      } else {
        EXPECT_GT(e.terms.var, 0.0);
      }
      EXPECT_LE(GradientError(cost, x), 1e-6) << "trial " << trial << " k " << k;
    }
  }
}

// J_var by hand: head (0,0,0), points (1,0,0), (3,0,0), tail (3,1,0): lengths 1, 2, 1, mean 4/3,
// variance ((1/3)^2 + (2/3)^2 + (1/3)^2) / 3 = 2/9. J_wp: |q - ref|^2 summed.
TEST(OptimizerTest, VarAndWaypointTermsByHand) {
  BoundaryState head, tail;
  tail.p_m = Vec3(3.0, 1.0, 0.0);
  Eigen::Matrix3Xd ref(3, 2);
  ref << 1.0, 3.0, 0.0, 0.5, 0.0, 0.0;  // (1,0,0) and (3,0.5,0)
  const TrajectoryCost cost(head, tail, ref, FreeSpace(), OptimizerOptions{});
  Eigen::VectorXd x = cost.InitialParameters();
  x.segment<3>(3) = Vec3(3.0, 0.0, 0.0);  // q_2 moved 0.5 m from its reference
  const TrajectoryCost::Evaluation e = cost.Evaluate(x);
  EXPECT_NEAR(e.terms.var, 2.0 / 9.0, 1e-12);
  EXPECT_NEAR(e.terms.wp, 0.25, 1e-12);
  EXPECT_EQ(e.terms.soft, 0.0);  // free space: d = 100 m
  // The total is the weighted sum of the terms.
  const OptimizerOptions o;
  EXPECT_NEAR(e.cost,
              e.terms.smooth + o.lambda_obs * e.terms.obs + o.lambda_soft * e.terms.soft +
                  o.lambda_feas * e.terms.feas + o.lambda_var * e.terms.var +
                  o.lambda_wp * e.terms.wp + o.lambda_t * e.terms.time,
              1e-9 * e.cost);
}

// J_soft by hand: a trajectory at rest at distance 0.5 m from a wall (a constant field) for the
// given durations: integral of (d_soft - 0.5)^3 dt = 0.1^3 x total duration.
TEST(OptimizerTest, SoftTermByHand) {
  BoundaryState head, tail;
  head.p_m = Vec3(0.0, 0.0, 1.0);
  tail.p_m = head.p_m;
  Eigen::Matrix3Xd ref(3, 1);
  ref.col(0) = head.p_m;
  const DistanceField wall = [](const Vec3&) { return DistanceSample{0.5, Vec3(0, 1, 0)}; };
  const TrajectoryCost cost(head, tail, ref, wall, OptimizerOptions{});
  Eigen::VectorXd x = cost.InitialParameters();  // two pieces of 0.1 s (the minimum)
  const TrajectoryCost::Evaluation e = cost.Evaluate(x);
  EXPECT_NEAR(e.terms.soft, 1e-3 * 0.2, 1e-15);
  EXPECT_EQ(e.terms.obs, 0.0);  // 0.5 m > d_safe = 0.4 m
}

// Every term active; the analytic gradient against central differences, relative error <= 1e-6.
TEST(OptimizerTest, CostGradientMatchesFiniteDifferences) {
  core::Rng rng(31, 0);
  for (int trial = 0; trial < 8; ++trial) {
    const int k = static_cast<int>(rng.UniformInt(1, 5));
    BoundaryState head, tail;
    head.p_m = Vec3(0.0, 0.0, 1.0);
    head.v_mps = Vec3(rng.Uniform(-1, 1), rng.Uniform(-1, 1), 0.0);
    tail.p_m = Vec3(k + 1.0, rng.Uniform(-1, 1), 1.0);
    Eigen::Matrix3Xd ref(3, k);
    for (int j = 0; j < k; ++j) ref.col(j) = Vec3(j + 1.0, rng.Uniform(-0.5, 0.5), 1.0);
    OptimizerOptions o;
    o.d_safe_m = 1.0;
    o.d_soft_m = 1.3;
    o.v_max_mps = 0.5;
    o.a_max_mps2 = 0.5;
    o.initial_speed_mps = 2.0;  // fast enough to violate the limits
    const TrajectoryCost cost(head, tail, ref, Cylinder(0.5 * (k + 1), 0.6, 0.2), o);
    Eigen::VectorXd x = cost.InitialParameters();
    for (int i = 0; i < x.size(); ++i) x[i] += rng.Uniform(-0.1, 0.1);
    const TrajectoryCost::Evaluation e = cost.Evaluate(x);
    EXPECT_GT(e.terms.obs, 0.0);
    EXPECT_GT(e.terms.feas, 0.0);
    EXPECT_GT(e.terms.wp, 0.0);
    EXPECT_GT(e.terms.soft, 0.0);
    EXPECT_GT(e.terms.var, 0.0);
    Eigen::VectorXd fd(x.size());
    for (int i = 0; i < x.size(); ++i) {
      const double h = 1e-6 * std::max(1.0, std::abs(x[i]));
      Eigen::VectorXd a = x, b = x;
      a[i] += h;
      b[i] -= h;
      fd[i] = (cost.Evaluate(a).cost - cost.Evaluate(b).cost) / (2 * h);
    }
    const double rel = (e.gradient - fd).norm() / fd.norm();
    EXPECT_LE(rel, 1e-6) << "trial " << trial << " k " << k;
  }
}

TEST(OptimizerTest, FreeSpaceStraightLineConverges) {
  BoundaryState head, tail;
  tail.p_m = Vec3(4.0, 0.0, 1.0);
  head.p_m = Vec3(0.0, 0.0, 1.0);
  Eigen::Matrix3Xd ref(3, 3);
  ref << 1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0;
  auto r = OptimizeTrajectory(head, tail, ref, FreeSpace());
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->termination, OptimizerTermination::kConverged) << r->message;
  EXPECT_GT(r->iterations, 0);
  EXPECT_GE(r->evaluations, r->iterations);
  EXPECT_LT(r->final.total, r->initial.total);
  EXPECT_EQ(r->final.obs, 0.0);
  // The limits are respected up to the penalty's slack; the points stay near the guide.
  for (int j = 0; j < 3; ++j) {
    const double tj = r->trajectory.durations().head(j + 1).sum();
    EXPECT_LT((r->trajectory.Evaluate(tj) - Vec3(ref.col(j))).norm(), 0.05) << j;
  }
  double vmax = 0.0;
  for (double t = 0.0; t <= r->trajectory.total_duration(); t += 0.01) {
    vmax = std::max(vmax, r->trajectory.Evaluate(t, 1).norm());
  }
  EXPECT_LE(vmax, 1.5);  // enforce_limits: time stretched where the penalty overshot
  // Deterministic: the same inputs give bit-identical coefficients.
  auto again = OptimizeTrajectory(head, tail, ref, FreeSpace());
  EXPECT_EQ(again->trajectory.coefficients(), r->trajectory.coefficients());
  EXPECT_EQ(again->iterations, r->iterations);
}

TEST(OptimizerTest, KeepsClearOfAnObstacleBesideTheGuide) {
  BoundaryState head, tail;
  head.p_m = Vec3(0.0, 0.0, 1.0);
  tail.p_m = Vec3(4.0, 0.0, 1.0);
  Eigen::Matrix3Xd ref(3, 3);
  ref << 1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0;
  // A pillar of radius 0.2 at (2, 0.35): the guide passes 0.15 m from its surface.
  const DistanceField field = Cylinder(2.0, 0.35, 0.2);
  OptimizerOptions o;
  auto r = OptimizeTrajectory(head, tail, ref, field, o);
  ASSERT_TRUE(r.ok());
  EXPECT_NE(r->termination, OptimizerTermination::kFailure) << r->message;
  EXPECT_GT(r->initial.obs, 0.0);
  EXPECT_LT(r->final.obs, r->initial.obs);
  EXPECT_GT(r->min_clearance_m, 0.25);  // pushed out well beyond the guide's 0.15 m
}

TEST(OptimizerTest, ValidateLimitAndScalingOptions) {
  OptimizerOptions o;
  o.initial_accel_mps2 = 0.0;
  EXPECT_EQ(o.Validate().message(), "initial_accel_mps2 = 0: must be > 0 and finite");
  o = OptimizerOptions{};
  o.tau_scale = -1.0;
  EXPECT_EQ(o.Validate().message(), "tau_scale = -1: must be > 0 and finite");
  o = OptimizerOptions{};
  o.limit_samples_per_piece = 1;
  EXPECT_EQ(o.Validate().message(), "limit_samples_per_piece = 1: must be in [2, 10000]");
}

// Straight 4 m in two pieces of 2 m, rest to rest, v 1 m/s, a 1 m/s^2: accelerate 1 s over
// 0.5 m, cruise 1.5 m (1.5 s), and the mirror image: 2.5 s each (total L / v + v / a = 5 s).
TEST(TrapezoidalDurationsTest, StraightLineByHand) {
  const Eigen::VectorXd t = TrapezoidalDurations(
      {Vec3(0, 0, 1), Vec3(2, 0, 1), Vec3(4, 0, 1)}, 0.0, 0.0, 1.0, 1.0);
  ASSERT_EQ(t.size(), 2);
  EXPECT_NEAR(t[0], 2.5, 1e-12);
  EXPECT_NEAR(t[1], 2.5, 1e-12);
  // 1 m with v_max 5, a 1: a triangle, peak sqrt(a L) = 1 m/s after 1 s, then 1 s down.
  const Eigen::VectorXd tri = TrapezoidalDurations({Vec3(0, 0, 0), Vec3(1, 0, 0)}, 0, 0, 5, 1);
  EXPECT_NEAR(tri[0], 2.0, 1e-12);
  // Starting at 1 m/s = v_max: 1 m cruise (1 s), then 1 m in which 1 m/s -> 0 needs 0.5 m:
  // 0.5 m cruise (0.5 s) + 1 s braking.
  const Eigen::VectorXd moving =
      TrapezoidalDurations({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)}, 1.0, 0.0, 1.0, 1.0);
  EXPECT_NEAR(moving[0], 1.0, 1e-12);
  EXPECT_NEAR(moving[1], 1.5, 1e-12);
}

// A right-angle turn (0,0) -> (1,0) -> (1,1): the circle through the three points has radius
// sqrt(2) / 2, so the corner speed is sqrt(a R) = sqrt(2 x 0.7071) = 1.1892 m/s < v_max 3.
// From rest with a = 2: 1 m reaches sqrt(2 a 1) = 2 > 1.1892, so each piece is a trapezoid
// with peak sqrt((2 a L + 0 + 1.1892^2) / 2) = sqrt(2.7071) = 1.6453 m/s (< v_max):
// t = (1.6453 - 0) / 2 + (1.6453 - 1.1892) / 2 = 1.0507 s.
TEST(TrapezoidalDurationsTest, SlowsAtACorner) {
  const Eigen::VectorXd t = TrapezoidalDurations(
      {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)}, 0.0, 0.0, 3.0, 2.0);
  const double corner = std::sqrt(2.0 * std::sqrt(0.5));
  const double peak = std::sqrt((2.0 * 2.0 * 1.0 + corner * corner) / 2.0);
  EXPECT_NEAR(t[0], peak / 2.0 + (peak - corner) / 2.0, 1e-12);
  EXPECT_NEAR(t[1], t[0], 1e-12);
  EXPECT_NEAR(t[0], 1.0507, 1e-4);
}

TEST(TimeScaleTest, SmallestFactorByHand) {
  // Speed 3 against 1.5: k = 2; acceleration 2 against 2 needs none.
  EXPECT_DOUBLE_EQ(TimeScaleForLimits({3.0, 2.0}, 1.5, 2.0), 2.0);
  // Acceleration 8 against 2: k = sqrt(4) = 2 (a / k^2); speed 1 is fine.
  EXPECT_DOUBLE_EQ(TimeScaleForLimits({1.0, 8.0}, 1.5, 2.0), 2.0);
  // Within the limits: 1.
  EXPECT_DOUBLE_EQ(TimeScaleForLimits({1.0, 1.0}, 1.5, 2.0), 1.0);
}

// Peak speed and acceleration of a dense sampling (1000 per piece).
LimitPeaks DensePeaks(const MincoS3& t) { return SampleLimitPeaks(t, 1000); }

// A strong time weight makes the optimum overshoot the limits (J_feas is a penalty); the result
// is stretched by k = max(v / v_max, sqrt(a / a_max)): the same path, v / k and a / k^2.
TEST(OptimizerTest, StretchesTimeToTheLimits) {
  BoundaryState head, tail;
  head.p_m = Vec3(0.0, 0.0, 1.0);
  tail.p_m = Vec3(4.0, 0.0, 1.0);
  Eigen::Matrix3Xd ref(3, 3);
  ref << 1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0;
  OptimizerOptions o;
  o.lambda_t = 2000.0;  // overshoot
  o.v_max_mps = 1.0;
  o.a_max_mps2 = 1.0;
  o.enforce_limits = false;
  auto raw = OptimizeTrajectory(head, tail, ref, FreeSpace(), o);
  ASSERT_TRUE(raw.ok());
  const LimitPeaks before = DensePeaks(raw->trajectory);
  ASSERT_GT(before.speed_mps, 1.01);  // the premise: the penalty lets it overshoot
  EXPECT_EQ(raw->time_scale, 1.0);
  EXPECT_FALSE(raw->time_scaled);
  o.enforce_limits = true;
  auto r = OptimizeTrajectory(head, tail, ref, FreeSpace(), o);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->time_scaled);
  // The same solve, then k from the peaks on the check's sampling (with a 1e-9 margin).
  EXPECT_EQ(r->iterations, raw->iterations);
  const double k = TimeScaleForLimits(r->peaks_before, 1.0, 1.0) * (1.0 + 1e-9);
  EXPECT_NEAR(r->time_scale, k, 1e-12);
  EXPECT_NEAR(r->trajectory.total_duration(), k * raw->trajectory.total_duration(), 1e-9);
  // Rest to rest: exactly the time-scaled trajectory p(t / k).
  for (double s = 0.0; s <= 1.0; s += 0.05) {
    const double t = s * raw->trajectory.total_duration();
    EXPECT_LT((r->trajectory.Evaluate(k * t) - raw->trajectory.Evaluate(t)).norm(), 1e-9) << s;
    EXPECT_LT((r->trajectory.Evaluate(k * t, 1) * k - raw->trajectory.Evaluate(t, 1)).norm(),
              1e-9)
        << s;
  }
  // Within the limits on a 15 x denser sampling than the check's (whose peaks are refined
  // between samples).
  const LimitPeaks after = DensePeaks(r->trajectory);
  EXPECT_LE(after.speed_mps, 1.0);
  EXPECT_LE(after.accel_mps2, 1.0);
  EXPECT_LE(r->peaks.speed_mps, 1.0);
  EXPECT_LE(r->peaks.accel_mps2, 1.0);
  // One limit is met exactly (the binding one), within the margin.
  EXPECT_NEAR(std::max(r->peaks.speed_mps, std::sqrt(r->peaks.accel_mps2)), 1.0, 1e-8);
}

// A head moving faster than the limit cannot be slowed by scaling time: the check allows that
// speed, and everything after respects it.
TEST(OptimizerTest, FastHeadRaisesTheCheckedLimit) {
  BoundaryState head, tail;
  head.p_m = Vec3(0.0, 0.0, 1.0);
  head.v_mps = Vec3(1.2, 0.0, 0.0);
  tail.p_m = Vec3(4.0, 0.0, 1.0);
  Eigen::Matrix3Xd ref(3, 3);
  ref << 1.0, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0;
  OptimizerOptions o;
  o.v_max_mps = 1.0;
  o.a_max_mps2 = 1.0;
  auto r = OptimizeTrajectory(head, tail, ref, FreeSpace(), o);
  ASSERT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r->checked_v_max_mps, 1.2);
  EXPECT_DOUBLE_EQ(r->checked_a_max_mps2, 1.0);
  EXPECT_LE(r->peaks.speed_mps, 1.2);
  EXPECT_LE(r->peaks.accel_mps2, 1.0);
  // The head state is kept (re-solved, not rescaled).
  EXPECT_LT((r->trajectory.Evaluate(0.0, 1) - head.v_mps).norm(), 1e-9);
}

}  // namespace
}  // namespace sketchnav::plan
