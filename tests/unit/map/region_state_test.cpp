#include "sketchnav/map/region_state.hpp"

#include <gtest/gtest.h>

namespace sketchnav::map {
namespace {

using core::Vec2;

const std::vector<std::string> kSeq = {"r1", "r2", "r3"};
const std::vector<Vec2> kTasks = {{0, 0}, {10, 0}, {20, 0}};

RegionStateTracker Make(int n, const RegionStateOptions& o) {
  auto t = RegionStateTracker::Create(kSeq, kTasks, n, o);
  SKETCHNAV_CHECK(t.ok());
  return std::move(t).value();
}

TEST(RegionStateTest, DefaultOptionsAreValid) { EXPECT_TRUE(RegionStateOptions{}.Validate().ok()); }

TEST(RegionStateTest, BadOptionsAndInput) {
  RegionStateOptions o;
  o.visit_radius_m = 0.0;
  EXPECT_EQ(o.Validate().message(), "visit_radius_m = 0: must be > 0 and finite");
  o = {};
  o.max_comm_wait_s = -1.0;
  EXPECT_EQ(o.Validate().message(), "max_comm_wait_s = -1: must be >= 0 and finite");
  o = {};
  o.policy = CompletionPolicy::kKOfN;
  o.k = 3;
  EXPECT_EQ(RegionStateTracker::Create(kSeq, kTasks, 2, o).status().message(),
            "k = 3: must be <= num_uavs (2)");
  graph::RegionGraph g;
  EXPECT_EQ(RegionStateTracker::FromGraph(g, {"r7"}, 1, {}).status().message(),
            "sequence[0] = 'r7': not a region of the graph");
  RegionStateTracker t = Make(2, {});
  EXPECT_EQ(t.Update(2, {0, 0}, "r1", 0.0).status().message(),
            "uav = 2: must be in [0, num_uavs) = [0, 2)");
  EXPECT_EQ(ParseCompletionPolicy("k_of_n"), CompletionPolicy::kKOfN);
  EXPECT_EQ(ParseCompletionPolicy("most"), std::nullopt);
  EXPECT_STREQ(ToString(CompletionPolicy::kAll), "all");
}

TEST(RegionStateTest, SequenceUnderAllNeedsEveryUav) {
  RegionStateTracker t = Make(2, {});  // all, radius 0.5
  EXPECT_EQ(t.state().StepStatus(0), RegionStatus::kActive);
  EXPECT_EQ(t.state().StepStatus(1), RegionStatus::kUnvisited);
  EXPECT_TRUE(*t.Update(0, {0.3, 0.0}, "r1", 1.0));   // visit (0.3 <= 0.5)
  EXPECT_FALSE(*t.Update(0, {0.0, 0.0}, "r1", 1.5));  // already counted
  EXPECT_EQ(t.state().StepStatus(0), RegionStatus::kActive);
  EXPECT_FALSE(*t.Update(1, {0.0, 0.6}, "r1", 1.8));  // 0.6 > 0.5: not a visit
  EXPECT_TRUE(*t.Update(1, {0.0, 0.4}, "r1", 2.0));
  EXPECT_EQ(t.state().StepStatus(0), RegionStatus::kCompleted);
  EXPECT_DOUBLE_EQ(t.state().steps[0].completed_at_s, 2.0);  // the later visit
  EXPECT_EQ(t.state().ActiveStep(), 1);
  EXPECT_EQ(t.state().StatusOf("r2"), RegionStatus::kActive);
  EXPECT_EQ(t.state().StatusOf("r3"), RegionStatus::kUnvisited);
  EXPECT_EQ(t.state().StatusOf("r9"), std::nullopt);
  // Order is kept: reaching r3's task point while r2 is the target is no visit.
  EXPECT_FALSE(*t.Update(0, {20.0, 0.0}, "r3", 3.0));
  EXPECT_TRUE(t.state().steps[2].visits.empty());
  EXPECT_TRUE(*t.Update(0, {10.0, 0.0}, "r2", 4.0));
  EXPECT_TRUE(*t.Update(1, {10.0, 0.0}, "r2", 5.0));
  EXPECT_TRUE(*t.Update(1, {20.0, 0.0}, "r3", 6.0));
  EXPECT_FALSE(t.state().Done());
  EXPECT_TRUE(*t.Update(0, {20.0, 0.0}, "r3", 7.0));
  EXPECT_TRUE(t.state().Done());
  EXPECT_EQ(t.TargetStep(0), 3);
  EXPECT_FALSE(*t.Update(0, {20.0, 0.0}, "r3", 8.0));
}

TEST(RegionStateTest, SequenceUnderAnyAndKOfN) {
  RegionStateOptions o;
  o.policy = CompletionPolicy::kAny;
  RegionStateTracker t = Make(2, o);
  EXPECT_TRUE(*t.Update(0, {0.0, 0.0}, "r1", 1.0));
  EXPECT_EQ(t.state().StepStatus(0), RegionStatus::kCompleted);
  EXPECT_EQ(t.TargetStep(1), 1);  // UAV 1 never went to r1: it moves on too
  EXPECT_TRUE(*t.Update(1, {10.0, 0.0}, "r2", 2.0));
  EXPECT_EQ(t.state().ActiveStep(), 2);

  o.policy = CompletionPolicy::kKOfN;
  o.k = 2;
  auto made = RegionStateTracker::Create(kSeq, kTasks, 3, o);
  ASSERT_TRUE(made.ok());
  RegionStateTracker& k = *made;
  EXPECT_TRUE(*k.Update(2, {0.0, 0.0}, "r1", 3.0));
  EXPECT_EQ(k.state().ActiveStep(), 0);
  EXPECT_TRUE(*k.Update(0, {0.0, 0.0}, "r1", 1.0));  // visit times need not arrive in order
  EXPECT_EQ(k.state().ActiveStep(), 1);
  EXPECT_DOUBLE_EQ(k.state().steps[0].completed_at_s, 3.0);  // 2nd earliest of {1, 3}
}

TEST(RegionStateTest, DwellVersusRadius) {
  RegionStateOptions o;
  o.visit_rule = VisitRule::kDwell;
  o.dwell_s = 2.0;
  o.policy = CompletionPolicy::kAny;
  RegionStateTracker t = Make(1, o);
  // Far from the task point but inside r1: dwell counts, radius would not.
  const Vec2 p(3.0, 3.0);
  EXPECT_FALSE(*t.Update(0, p, "r1", 0.0));  // enters: timer starts
  EXPECT_FALSE(*t.Update(0, p, "r1", 1.5));
  EXPECT_FALSE(*t.Update(0, p, "", 1.6));    // leaves: timer resets
  EXPECT_FALSE(*t.Update(0, p, "r1", 2.0));  // re-enters at 2.0
  EXPECT_FALSE(*t.Update(0, p, "r1", 3.9));
  EXPECT_TRUE(*t.Update(0, p, "r1", 4.0));  // 2.0 s inside
  EXPECT_DOUBLE_EQ(t.state().steps[0].completed_at_s, 4.0);

  o.visit_rule = VisitRule::kRadius;
  RegionStateTracker r = Make(1, o);
  EXPECT_FALSE(*r.Update(0, p, "r1", 0.0));
  EXPECT_FALSE(*r.Update(0, p, "r1", 10.0));          // inside for 10 s, 4.2 m from the task point
  EXPECT_TRUE(*r.Update(0, {0.5, 0.0}, "r1", 11.0));  // on the radius: counts
}

// Two UAVs' views under `all`: each saw its own visits only.
struct TwoViews {
  RegionStateTracker a = Make(2, {});
  RegionStateTracker b = Make(2, {});
  TwoViews() {
    SKETCHNAV_CHECK(*a.Update(0, {0, 0}, "r1", 1.0));
    SKETCHNAV_CHECK(*b.Update(1, {0, 0}, "r1", 2.0));
  }
};

TEST(RegionStateTest, MergeIsCommutativeIdempotentMonotone) {
  TwoViews v;
  const RegionStateOptions o;
  MissionState ab = v.a.state();
  ASSERT_TRUE(ab.Merge(v.b.state(), o).ok());
  MissionState ba = v.b.state();
  ASSERT_TRUE(ba.Merge(v.a.state(), o).ok());
  EXPECT_EQ(ab, ba);
  // The united visits meet `all`: r1 completes at the later visit.
  EXPECT_TRUE(ab.steps[0].completed);
  EXPECT_DOUBLE_EQ(ab.steps[0].completed_at_s, 2.0);
  EXPECT_EQ(ab.ActiveStep(), 1);
  MissionState aa = ab;
  ASSERT_TRUE(aa.Merge(ab, o).ok());
  EXPECT_EQ(aa, ab);
  // Monotone: merging an old state (nothing completed) changes nothing.
  MissionState old = v.a.state();
  ASSERT_TRUE(aa.Merge(old, o).ok());
  EXPECT_EQ(aa, ab);
  EXPECT_TRUE(aa.steps[0].completed);
  // Associativity with a third view that completed r1 earlier by its own knowledge.
  MissionState c = v.a.state();
  c.steps[0].completed = true;
  c.steps[0].completed_at_s = 1.5;
  MissionState x = ab;
  ASSERT_TRUE(x.Merge(c, o).ok());
  MissionState y = c;
  MissionState bc = v.b.state();
  ASSERT_TRUE(bc.Merge(v.a.state(), o).ok());
  ASSERT_TRUE(y.Merge(bc, o).ok());
  EXPECT_EQ(x, y);
  EXPECT_DOUBLE_EQ(x.steps[0].completed_at_s, 1.5);
  // Through the tracker: the shared state and the radio clock.
  ASSERT_TRUE(v.a.Merge(v.b.state(), 3.0).ok());
  EXPECT_EQ(v.a.state(), ab);
  EXPECT_DOUBLE_EQ(v.a.last_message_s(), 3.0);
  // A different sequence is refused.
  MissionState other = ab;
  other.steps[1].region = "r9";
  EXPECT_EQ(ab.Merge(other, o).message(), "received mission state: its sequence differs from ours");
}

TEST(RegionStateTest, JsonRoundTripIsExact) {
  TwoViews v;
  MissionState s = v.a.state();
  ASSERT_TRUE(s.Merge(v.b.state(), {}).ok());
  const core::Json j = s.ToJson();
  EXPECT_EQ(j.dump(), R"({"num_uavs":2,"steps":[{"region":"r1","visits":[{"uav":0,"t_s":1.0},)"
                      R"({"uav":1,"t_s":2.0}],"completed":true,"completed_at_s":2.0},)"
                      R"({"region":"r2","visits":[],"completed":false},)"
                      R"({"region":"r3","visits":[],"completed":false}]})");
  auto back = MissionState::FromJson(j);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(*back, s);
  core::Json bad = j;
  bad["steps"][0]["visits"][0]["uav"] = 5;
  EXPECT_EQ(MissionState::FromJson(bad).status().message(),
            "mission_state.steps[0].visits[0].uav = 5: must be in [0, num_uavs) = [0, 2)");
  bad = j;
  bad["steps"][1]["seen"] = true;
  EXPECT_EQ(MissionState::FromJson(bad).status().message(),
            "mission_state.steps[1].seen: unknown key");
}

TEST(RegionStateTest, CommLossWaitExpires) {
  RegionStateOptions o;  // all, max_comm_wait_s = 5
  EXPECT_TRUE(ShouldWaitForRadio(4.9, o));
  EXPECT_FALSE(ShouldWaitForRadio(5.0, o));
  RegionStateTracker t = Make(2, o);
  EXPECT_EQ(t.ResolveCommWait(0, 0.5), CommDecision::kNotBlocked);  // r1 not visited yet
  ASSERT_TRUE(*t.Update(0, {0, 0}, "r1", 1.0));
  EXPECT_EQ(t.ResolveCommWait(0, 4.9), CommDecision::kWait);  // radio last heard at t = 0
  EXPECT_EQ(t.ResolveCommWait(1, 4.9), CommDecision::kNotBlocked);
  // A message at t = 3 restarts the clock.
  MissionState empty = Make(2, o).state();
  ASSERT_TRUE(t.Merge(empty, 3.0).ok());
  EXPECT_EQ(t.ResolveCommWait(0, 7.9), CommDecision::kWait);
  EXPECT_EQ(t.ResolveCommWait(0, 8.0), CommDecision::kContinue);
  // UAV 0 moves on; the shared state still has r1 active (UAV 1 has not been there).
  EXPECT_EQ(t.TargetStep(0), 1);
  EXPECT_EQ(t.TargetStep(1), 0);
  EXPECT_EQ(t.state().ActiveStep(), 0);
  EXPECT_TRUE(*t.Update(0, {10, 0}, "r2", 9.0));  // its visit of r2 is recorded
  EXPECT_EQ(t.state().steps[1].visits.count(0), 1u);
}

}  // namespace
}  // namespace sketchnav::map
