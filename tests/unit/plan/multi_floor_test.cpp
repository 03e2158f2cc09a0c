#include "sketchnav/plan/multi_floor.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "common/temp_dir.hpp"
#include "sketchnav/plan/static_map.hpp"
#include "two_floors.hpp"

namespace sketchnav::plan {
namespace {

using core::Vec2;
using core::Vec3;
using test_graphs::Maps;
using test_graphs::TwoFloors;

TEST(MultiFloorTest, DefaultOptionsAreValid) {
  EXPECT_TRUE(RouteOptions{}.Validate().ok());
  EXPECT_TRUE(StaticMapOptions{}.Validate().ok());
  RouteOptions r;
  r.transition_search_radius_m = -1;
  EXPECT_EQ(r.Validate().message(), "transition_search_radius_m = -1: must be >= 0 and finite");
  StaticMapOptions s;
  s.plan_cost.c_lethal = 100;
  EXPECT_EQ(s.Validate().message(),
            "c_lethal: structural, inflation and plan_cost must agree (254 / 254 / 100)");
}

TEST(MultiFloorTest, GuideVerticalGuideThroughTheStair) {
  const graph::RegionGraph g = TwoFloors();
  const std::vector<FloorMap> maps = Maps(g);
  EXPECT_DOUBLE_EQ(maps[1].flight_z_m, 4.5);
  auto r = PlanRoute(g, maps, Vec2(6, 2), "a", "B1");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_TRUE(r->found()) << r->message;
  EXPECT_EQ(r->start_region, "A2");
  EXPECT_EQ(r->regions, (std::vector<std::string>{"A2", "A1", "B1"}));
  EXPECT_EQ(r->portals, (std::vector<std::string>{"d1", "s1"}));
  ASSERT_EQ(r->legs.size(), 3u);
  const RouteLeg& first = r->legs[0];
  const RouteLeg& up = r->legs[1];
  const RouteLeg& last = r->legs[2];
  EXPECT_EQ(first.kind, RouteLeg::Kind::kGuide);
  EXPECT_EQ(first.floor, "a");
  EXPECT_EQ(first.guide.crossing_ids, (std::vector<std::string>{"d1"}));
  // The transition point is the footprint's midpoint (free on both floors).
  EXPECT_EQ(up.kind, RouteLeg::Kind::kVertical);
  EXPECT_EQ(up.portal_id, "s1");
  EXPECT_EQ(up.from_m, Vec3(2, 2, 1.5));
  EXPECT_EQ(up.to_m, Vec3(2, 2, 4.5));
  EXPECT_EQ(first.guide.guide_m.back(), Vec2(2, 2));
  EXPECT_EQ(last.floor, "b");
  EXPECT_EQ(last.guide.guide_m.front(), Vec2(2, 2));
  // Start inside B1 on floor b: the goal is its task point.
  EXPECT_EQ(r->goal.kind, GoalKind::kTask);
  EXPECT_EQ(last.guide.guide_m.back(), Vec2(3, 3));
  // The straight diagonal, up to the bend the inflation cost may leave (pruning tolerance 2 %).
  EXPECT_GE(last.guide.length_m, std::sqrt(2.0) - 1e-9);
  EXPECT_LT(last.guide.length_m, 1.02 * std::sqrt(2.0));
  EXPECT_NEAR(r->length_m, first.guide.length_m + 3.0 + last.guide.length_m, 1e-9);
}

TEST(MultiFloorTest, EntranceGoalStopsAtTheDoor) {
  const graph::RegionGraph g = TwoFloors();
  RouteOptions o;
  o.aim = RouteGoal::kEntrance;
  auto r = PlanRoute(g, Maps(g), Vec2(2, 3), "a", "A2", o);
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(r->found()) << r->message;
  EXPECT_EQ(r->goal.kind, GoalKind::kEntrance);
  EXPECT_EQ(r->goal.portal_id, "d1");
  ASSERT_EQ(r->legs.size(), 1u);
  EXPECT_NEAR(r->legs[0].guide.guide_m.back().x(), 4.0, 0.1);
}

TEST(MultiFloorTest, OutcomesAndBadInput) {
  const graph::RegionGraph g = TwoFloors();
  auto unknown = PlanRoute(g, Maps(g), Vec2(6, 2), "a", "Z9");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.status().message(), "region \"Z9\": no such region; regions are A1, A2, B1");
  auto floor = PlanRoute(g, Maps(g), Vec2(6, 2), "c", "B1");
  ASSERT_FALSE(floor.ok());
  EXPECT_EQ(floor.status().message(), "floor \"c\": no such floor; floors are a, b");
  auto wall = PlanRoute(g, Maps(g), Vec2(4.0, 0.5), "a", "B1");
  ASSERT_TRUE(wall.ok());
  EXPECT_EQ(wall->termination, RouteTermination::kStartBlocked);
  EXPECT_EQ(wall->message,
            "start (4, 0.5) on floor a is in a wall or obstacle, or closer to one than the UAV's "
            "radius");
  // A box over the door: A1 and beyond cannot be reached.
  StaticObstacle box;
  box.floor = "a";
  box.min_m = Vec2(3.5, 1.0);
  box.max_m = Vec2(4.5, 3.0);
  auto blocked = PlanRoute(g, Maps(g, {box}), Vec2(6, 2), "a", "B1");
  ASSERT_TRUE(blocked.ok());
  EXPECT_EQ(blocked->termination, RouteTermination::kUnreachable);
  EXPECT_TRUE(blocked->legs.empty());
  EXPECT_EQ(blocked->message.rfind("floor a: goal (2, 2) is not reachable from start (6, 2)", 0),
            0u)
      << blocked->message;
  // No map for floor b.
  auto no_map = PlanRoute(g, {Maps(g)[0]}, Vec2(6, 2), "a", "B1");
  ASSERT_FALSE(no_map.ok());
  EXPECT_EQ(no_map.status().message(), "floor b: no map was given for it");
}

TEST(StaticMapTest, ObstaclesAreLethalAndInflated) {
  const graph::RegionGraph g = TwoFloors();
  StaticObstacle disc;
  disc.shape = StaticObstacle::Shape::kCircle;
  disc.floor = "a";
  disc.center_m = Vec2(6, 2);
  disc.radius_m = 0.3;
  auto m = BuildFloorMap(g, "a", {disc});
  ASSERT_TRUE(m.ok());
  const map::GridGeometry& geo = m->c_plan.geometry();
  EXPECT_GE(m->c_plan.at(geo.WorldToCell(Vec2(6.01, 2.01))), 254.0f);
  EXPECT_LT(m->structural.cost.at(geo.WorldToCell(Vec2(6.01, 2.01))), 254.0f);
  // 0.3 m + 0.6 m away: inflated but free.
  const float near = m->c_plan.at(geo.WorldToCell(Vec2(6.9, 2.01)));
  EXPECT_GT(near, 1.0f);
  EXPECT_LT(near, 254.0f);
  // The distance field sees the disc's edge: at (6.9, 2) about 0.6 m (cell rounding).
  EXPECT_NEAR(m->field(Vec3(6.9, 2.0, 1.5)).distance_m, 0.6, 0.06);
}

TEST(StaticMapTest, ObstaclesThatCoverNoCellAreReported) {
  const graph::RegionGraph g = TwoFloors();
  auto disc = [](const std::string& floor, Vec2 c, double r) {
    StaticObstacle o;
    o.shape = StaticObstacle::Shape::kCircle;
    o.floor = floor;
    o.center_m = c;
    o.radius_m = r;
    return o;
  };
  StaticObstacle sliver;  // 1 cm x 1 cm, between the centres of 5 cm cells
  sliver.floor = "a";
  sliver.min_m = Vec2(6.001, 2.001);
  sliver.max_m = Vec2(6.011, 2.011);
  const std::vector<StaticObstacle> obstacles = {
      disc("a", Vec2(6, 2), 0.3),       // inside: covers cells
      disc("a", Vec2(500, 500), 1.0),   // far outside the map
      sliver,                           // inside, but covers no cell centre
      disc("b", Vec2(500, 500), 1.0)};  // another floor: not this map's business
  auto m = BuildFloorMap(g, "a", obstacles);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(m->obstacles_without_cells, (std::vector<std::size_t>{1, 2}));
  auto b = BuildFloorMap(g, "b", obstacles);
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  EXPECT_EQ(b->obstacles_without_cells, (std::vector<std::size_t>{3}));
}

TEST(StaticMapTest, ObstaclesFileIsReadStrictly) {
  const graph::RegionGraph g = TwoFloors();
  testing::TempDir dir;
  const std::string ok = dir.Write("o.yaml",
                                   "obstacles:\n  - {box: {min: [1, 1], max: [2, 2]}, floor: a}\n"
                                   "  - {circle: {center: [3, 3], radius: 0.5}, floor: b}\n");
  auto r = ReadObstaclesFile(ok, g);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->size(), 2u);
  EXPECT_EQ((*r)[1].shape, StaticObstacle::Shape::kCircle);
  EXPECT_EQ((*r)[1].floor, "b");
  EXPECT_EQ((*r)[1].radius_m, 0.5);
  auto bad = [&](const std::string& text) {
    auto res = ReadObstaclesFile(dir.Write("bad.yaml", text), g);
    EXPECT_FALSE(res.ok());
    const std::string m = res.status().ToString();
    const std::size_t at = m.find("bad.yaml");
    return at == std::string::npos ? m : m.substr(at);
  };
  EXPECT_EQ(bad("obstacles:\n  - {circle: {center: [3, 3], radius: -0.5}, floor: a}\n"),
            "bad.yaml: obstacles[0].circle.radius: -0.5 must be > 0");
  EXPECT_EQ(bad("obstacles:\n  - {box: {min: [1, 1], max: [2, 2]}}\n"),
            "bad.yaml: obstacles[0].floor: missing (the graph has floors a, b)");
  EXPECT_EQ(bad("obstacles:\n  - {box: {min: [1, 1], max: [2, 2]}, floor: z}\n"),
            "bad.yaml: obstacles[0].floor: \"z\" is not a floor of the graph (a, b)");
  EXPECT_EQ(bad("obstacles:\n  - {box: {min: [1, 1], max: [0, 2]}, floor: a}\n"),
            "bad.yaml: obstacles[0].box.max: [0, 2] must exceed min [1, 1] on both axes");
  EXPECT_EQ(bad("obstacles:\n  - {box: {min: [1, 1], max: [2, 2]}, circle: {}, floor: a}\n"),
            "bad.yaml: obstacles[0]: give exactly one of box and circle");
}

TEST(RestToRestTest, DurationFromTheSpeedAndAccelerationLimits) {
  const MincoS3 up = RestToRestTrajectory(Vec3(0, 0, 1.5), Vec3(0, 0, 4.5), 1.5, 2.0);
  EXPECT_DOUBLE_EQ(up.total_duration(), 3.75);  // 1.875 * 3 / 1.5 > sqrt(5.77 * 3 / 2)
  EXPECT_TRUE(up.Evaluate(3.75).isApprox(Vec3(0, 0, 4.5)));
  EXPECT_NEAR(up.Evaluate(1.875, 1).z(), 1.5, 1e-9);
  const MincoS3 slow = RestToRestTrajectory(Vec3(0, 0, 0), Vec3(0, 0, 3), 10.0, 0.5);
  EXPECT_NEAR(slow.total_duration(), std::sqrt(10.0 / std::sqrt(3.0) * 3.0 / 0.5), 1e-12);
}

}  // namespace
}  // namespace sketchnav::plan
