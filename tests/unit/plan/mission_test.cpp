#include "sketchnav/plan/mission.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "two_floors.hpp"

namespace sketchnav::plan {
namespace {

using core::Vec2;
using test_graphs::Maps;
using test_graphs::TwoFloors;

TEST(MissionTest, DefaultOptionsAreValidAndBadOnesNamed) {
  EXPECT_TRUE(MissionOptions{}.Validate().ok());
  MissionOptions o;
  o.velocity.v_max_mps = 0.0;
  EXPECT_EQ(o.Validate().message().rfind("velocity.v_max_mps = 0", 0), 0u) << o.Validate().message();
  o = {};
  o.sample.dt_s = -1.0;
  EXPECT_EQ(o.Validate().message().rfind("sample.dt_s = -1", 0), 0u) << o.Validate().message();
}

// Room A2 on floor a to stairwell B1 on floor b: a guide, the vertical leg, a guide; the legs
// follow each other in time, the profile covers them once, and each sample's clearance to the
// drawn geometry is there (the graph has no walls: +infinity in the plane, so the floor and
// ceiling bound it).
TEST(MissionTest, FliesGuideVerticalGuideWithAContinuousProfile) {
  const graph::RegionGraph g = TwoFloors();
  const std::vector<FloorMap> maps = Maps(g);
  auto r = PlanMission(g, maps, Vec2(6.0, 2.0), "a", "B1");
  ASSERT_TRUE(r.ok()) << r.status().message();
  const MissionPlan& m = *r;
  ASSERT_TRUE(m.planned()) << m.message;
  ASSERT_EQ(m.legs.size(), 3u);
  EXPECT_EQ(m.legs[1].route.kind, RouteLeg::Kind::kVertical);
  double t = 0.0;
  for (const FlownLeg& leg : m.legs) {
    EXPECT_DOUBLE_EQ(leg.start_time_s, t);
    t += leg.trajectory.total_duration();
  }
  EXPECT_NEAR(m.stats.duration_s, t, 1e-9);
  ASSERT_EQ(m.profile.size(), m.profile_floor.size());
  ASSERT_EQ(m.profile.size(), m.wall_clearance_m.size());
  for (std::size_t i = 1; i < m.profile.size(); ++i) {
    EXPECT_GT(m.profile[i].t_s, m.profile[i - 1].t_s);
  }
  EXPECT_EQ(m.profile_floor.front(), "a");
  EXPECT_EQ(m.profile_floor.back(), "b");
  EXPECT_GT(m.optimizer_iterations, 0);
  EXPECT_EQ(m.optimizer_iterations,
            m.legs[0].optimizer.iterations + m.legs[2].optimizer.iterations);
  // Guide legs: z - floor and ceiling - z at flight height 1.5 m under a 3 m ceiling.
  EXPECT_NEAR(m.wall_clearance_m.front(), 1.5, 1e-9);
  EXPECT_NEAR(m.min_wall_clearance_m, 1.5, 1e-9);
}

TEST(MissionTest, WallLinesAreMeasuredExactly) {
  graph::RegionGraph g = TwoFloors();
  g.walls.push_back({"a", {Vec2(5.0, 1.8), Vec2(7.0, 1.8)}});
  const std::vector<FloorMap> maps = Maps(g);
  auto r = PlanMission(g, maps, Vec2(6.0, 1.0), "a", "A1");
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_TRUE(r->planned()) << r->message;
  const Vec2 p0 = r->profile.front().p_m.head<2>();
  EXPECT_NEAR(r->wall_clearance_m.front(),
              core::PointSegmentDistance(p0, Vec2(5.0, 1.8), Vec2(7.0, 1.8)), 1e-12);
  EXPECT_NEAR(r->wall_clearance_m.front(), 0.8, 1e-9);
}

TEST(MissionTest, TerminationsAreResultsAndBadRequestsErrors) {
  const graph::RegionGraph g = TwoFloors();
  const std::vector<FloorMap> maps = Maps(g);
  auto blocked = PlanMission(g, maps, Vec2(4.0, 0.5), "a", "A1");  // in the wall at x = 4
  ASSERT_TRUE(blocked.ok()) << blocked.status().message();
  EXPECT_EQ(blocked->termination, MissionTermination::kStartBlocked);
  EXPECT_TRUE(blocked->legs.empty());
  EXPECT_FALSE(blocked->message.empty());
  EXPECT_STREQ(ToString(blocked->termination), "start_blocked");

  graph::RegionGraph closed = g;
  closed.portals.erase(closed.portals.begin());  // no door between A1 and A2
  const std::vector<FloorMap> closed_maps = Maps(closed);
  auto none = PlanMission(closed, closed_maps, Vec2(6.0, 2.0), "a", "B1");
  ASSERT_TRUE(none.ok()) << none.status().message();
  EXPECT_EQ(none->termination, MissionTermination::kNoRoute);

  EXPECT_FALSE(PlanMission(g, maps, Vec2(6.0, 2.0), "a", "nowhere").ok());
  EXPECT_FALSE(PlanMission(g, maps, Vec2(NAN, 2.0), "a", "B1").ok());
  MissionOptions bad;
  bad.trajectory.waypoint_spacing_m = 0.0;
  EXPECT_FALSE(PlanMission(g, maps, Vec2(6.0, 2.0), "a", "B1", bad).ok());
}

}  // namespace
}  // namespace sketchnav::plan
