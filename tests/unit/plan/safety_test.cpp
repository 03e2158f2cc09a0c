#include "sketchnav/plan/safety.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sketchnav/core/rng.hpp"

namespace sketchnav::plan {
namespace {

using core::Vec3;

// Distance to a point obstacle (a ball of radius r): 1-Lipschitz, exact gradient.
DistanceField Ball(const Vec3& c, double r) {
  return [=](const Vec3& p) {
    const Vec3 d = p - c;
    const double n = d.norm();
    return DistanceSample{n - r, n > 0.0 ? Vec3(d / n) : Vec3::Zero()};
  };
}

// (0,0,1) -> (1,0,1) -> (2,0,1) at 1 m/s throughout: the minimum-jerk trajectory is the line.
MincoS3 StraightLine() {
  BoundaryState head, tail;
  head.p_m = Vec3(0.0, 0.0, 1.0);
  head.v_mps = Vec3(1.0, 0.0, 0.0);
  tail.p_m = Vec3(2.0, 0.0, 1.0);
  tail.v_mps = Vec3(1.0, 0.0, 0.0);
  Eigen::Matrix3Xd q(3, 1);
  q.col(0) = Vec3(1.0, 0.0, 1.0);
  return *MincoS3::Create(head, tail, q, Eigen::Vector2d(1.0, 1.0));
}

TEST(SafetyTest, DefaultOptionsAreValid) { EXPECT_TRUE(SafetyOptions{}.Validate().ok()); }

TEST(SafetyTest, ValidateNamesFieldValueAndRule) {
  SafetyOptions o;
  o.emergency_clearance_m = -0.1;
  EXPECT_EQ(o.Validate().message(), "emergency_clearance_m = -0.1: must be >= 0 and finite");
  o = SafetyOptions{};
  o.max_time_step_s = 0.0;
  EXPECT_EQ(o.Validate().message(), "max_time_step_s = 0: must be > 0 and finite");
  o = SafetyOptions{};
  o.max_space_step_m = std::numeric_limits<double>::infinity();
  EXPECT_EQ(o.Validate().message(), "max_space_step_m = inf: must be > 0 and finite");
  o = SafetyOptions{};
  o.max_samples = 1;
  EXPECT_EQ(o.Validate().message(), "max_samples = 1: must be in [2, 1e8]");
  o = SafetyOptions{};
  o.velocity.c_stop = 10.0;
  EXPECT_EQ(o.Validate().message(), "velocity.c_stop = 10: must be > c_s (50)");
}

TEST(SafetyTest, BadInputs) {
  const SafetyOptions o;
  EXPECT_EQ(CheckTrajectoryClearance(MincoS3{}, Ball(Vec3::Zero(), 0.1), o, 0.0).status().message(),
            "trajectory: must have pieces");
  EXPECT_EQ(CheckTrajectoryClearance(StraightLine(), DistanceField{}, o, 0.0).status().message(),
            "distance field: must be set");
}

// A trajectory the sampling bound cannot cover is not safe: rejected unchecked, hover (also for a
// free path and a low forward risk, where a checked rejection would replan).
TEST(SafetyTest, TooManySamplesRejectsUnchecked) {
  SafetyOptions few;
  few.max_samples = 10;  // the line needs 2 x 40 steps at 2.5 cm
  auto r = CheckTrajectoryClearance(StraightLine(), Ball(Vec3(50.0, 50.0, 50.0), 0.1), few, 0.0);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->accepted());
  EXPECT_EQ(r->action, SafetyAction::kHover);
  EXPECT_EQ(r->samples, 0);
  EXPECT_EQ(r->min_clearance_m, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(r->message,
            "not checked: the trajectory (2 s) needs more than max_samples = 10 samples at "
            "max_time_step_s = 0.05 s and max_space_step_m = 0.025 m: hover");
  // Enough samples: checked and accepted.
  few.max_samples = 81;
  r = CheckTrajectoryClearance(StraightLine(), Ball(Vec3(50.0, 50.0, 50.0), 0.1), few, 0.0);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->accepted());
  EXPECT_EQ(r->samples, 81);
}

// A ball of radius 0.1 at (1, 0.3, 1): the line passes 0.2 m from its surface at t = 1 s.
TEST(SafetyTest, AcceptsAboveTheThresholdAndLocatesTheMinimum) {
  SafetyOptions o;
  o.max_time_step_s = 0.05;  // 20 steps per 1 s piece
  o.max_space_step_m = 0.3;  // speed bound 1 m/s: ceil(1 / 0.3) = 4 steps, fewer than 20
  auto r = CheckTrajectoryClearance(StraightLine(), Ball(Vec3(1.0, 0.3, 1.0), 0.1), o, 0.0);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->accepted());
  EXPECT_EQ(r->action, SafetyAction::kPublish);
  EXPECT_EQ(r->samples, 41);  // 2 pieces x 20 steps + the first sample
  EXPECT_NEAR(r->min_clearance_m, 0.2, 1e-12);
  EXPECT_NEAR(r->t_min_s, 1.0, 1e-12);
  EXPECT_NEAR((r->p_min_m - Vec3(1.0, 0.0, 1.0)).norm(), 0.0, 1e-12);
  // Space dominates when the time step is large: ceil(1 / 0.3) = 4 steps per piece.
  o.max_time_step_s = 10.0;
  r = CheckTrajectoryClearance(StraightLine(), Ball(Vec3(1.0, 0.3, 1.0), 0.1), o, 0.0);
  EXPECT_EQ(r->samples, 9);
}

TEST(SafetyTest, RejectsBelowTheThresholdReplanOrHoverByForwardRisk) {
  SafetyOptions o;
  o.emergency_clearance_m = 0.25;
  const DistanceField field = Ball(Vec3(1.0, 0.3, 1.0), 0.1);
  auto replan = CheckTrajectoryClearance(StraightLine(), field, o, 100.0);  // C_s <= 100 < C_stop
  ASSERT_TRUE(replan.ok());
  EXPECT_EQ(replan->verdict, SafetyVerdict::kReject);
  EXPECT_EQ(replan->action, SafetyAction::kReplan);
  EXPECT_EQ(replan->message,
            "minimum clearance 0.2 m at t = 1 s, (1, 0, 1) < emergency threshold 0.25 m; forward "
            "risk C_front = 100 < C_stop = 200: replan");
  auto hover = CheckTrajectoryClearance(StraightLine(), field, o, 200.0);
  EXPECT_EQ(hover->action, SafetyAction::kHover);
  auto unknown = CheckTrajectoryClearance(StraightLine(), field, o, std::nan(""));
  EXPECT_EQ(unknown->action, SafetyAction::kHover);
  // A field that returns NaN somewhere counts as no clearance.
  const DistanceField broken = [](const Vec3& p) {
    return DistanceSample{p.x() > 1.5 ? std::nan("") : 1.0, Vec3::Zero()};
  };
  auto b = CheckTrajectoryClearance(StraightLine(), broken, SafetyOptions{}, 0.0);
  EXPECT_FALSE(b->accepted());
  EXPECT_EQ(b->min_clearance_m, -std::numeric_limits<double>::infinity());
  EXPECT_GT(b->t_min_s, 1.5);
}

// The sampling is dense in space: for a 1-Lipschitz field, the sampled minimum is within
// max_space_step_m of the minimum over a much finer sampling, on random curved trajectories.
TEST(SafetyTest, SampledMinimumIsWithinTheSpaceStep) {
  core::Rng rng(12, 4);
  for (int trial = 0; trial < 10; ++trial) {
    BoundaryState head, tail;
    head.v_mps = Vec3(rng.Uniform(-2, 2), rng.Uniform(-2, 2), 0.0);
    tail.p_m = Vec3(3.0, rng.Uniform(-1, 1), 0.0);
    Eigen::Matrix3Xd q(3, 2);
    q << 1.0, 2.0, rng.Uniform(-1, 1), rng.Uniform(-1, 1), 0.0, 0.0;
    const Eigen::Vector3d t(rng.Uniform(0.3, 1.5), rng.Uniform(0.3, 1.5), rng.Uniform(0.3, 1.5));
    const MincoS3 traj = *MincoS3::Create(head, tail, q, t);
    const DistanceField field = Ball(Vec3(rng.Uniform(0, 3), rng.Uniform(-1, 1), 0.0), 0.05);
    SafetyOptions o;
    o.max_time_step_s = 10.0;  // only the space step limits the spacing
    o.max_space_step_m = 0.1;
    auto r = CheckTrajectoryClearance(traj, field, o, 0.0);
    ASSERT_TRUE(r.ok());
    double fine = std::numeric_limits<double>::infinity();
    for (double s = 0.0; s <= traj.total_duration(); s += 1e-4) {
      fine = std::min(fine, field(traj.Evaluate(s)).distance_m);
    }
    EXPECT_GE(r->min_clearance_m, fine - 1e-9) << trial;
    EXPECT_LE(r->min_clearance_m, fine + o.max_space_step_m) << trial;
  }
}

}  // namespace
}  // namespace sketchnav::plan
