#include "sketchnav/plan/pipeline.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "sketchnav/plan/multi_floor.hpp"
#include "sketchnav/plan/static_map.hpp"
#include "unit/graph/test_graphs.hpp"

namespace sketchnav::plan {
namespace {

using core::Vec2;
using core::Vec3;
using map::CostGrid;

CostGrid Uniform(int w, int h, float cost, double res) {
  map::GridGeometry g;
  g.resolution_m = res;
  g.width = w;
  g.height = h;
  return CostGrid(g, cost);
}

// 40 x 20 cells of 0.1 m (4 m x 2 m), free cost 1, a wall at x = 2.0..2.1 m with a gap at
// y = 1.4..1.8 m (cells 14..17), and a lethal border.
CostGrid WallWithDoor(bool door) {
  CostGrid c = Uniform(40, 20, 1.0f, 0.1);
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 40; ++x) {
      const bool border = x == 0 || y == 0 || x == 39 || y == 19;
      const bool wall = x == 20 && !(door && y >= 14 && y <= 17);
      if (border || wall) c.at(x, y) = map::kDefaultLethalCost;
    }
  }
  return c;
}

TEST(PipelineTest, DefaultOptionsAreValid) {
  EXPECT_TRUE(GuideOptions{}.Validate().ok());
  EXPECT_TRUE(TrajectoryOptions{}.Validate().ok());
  EXPECT_TRUE(SampleOptions{}.Validate().ok());
}

TEST(PipelineTest, ValidateNamesStageFieldValueAndRule) {
  GuideOptions g;
  g.astar.eps = 0.5;
  EXPECT_EQ(g.Validate().message(), "astar.eps = 0.5: must be >= 1");
  g = GuideOptions{};
  g.smooth.c_lethal = 100;
  EXPECT_EQ(g.Validate().message(), "c_lethal: astar, prune and smooth must agree (254 / 254 / 100)");
  TrajectoryOptions t;
  t.waypoint_spacing_m = -1;
  EXPECT_EQ(t.Validate().message(), "waypoint_spacing_m = -1: must be > 0 and finite");
  t = TrajectoryOptions{};
  t.initial_speed_ratio = 1.5;
  EXPECT_EQ(t.Validate().message(), "initial_speed_ratio = 1.5: must be in (0, 1]");
  t = TrajectoryOptions{};
  t.initial_accel_ratio = 0.0;
  EXPECT_EQ(t.Validate().message(), "initial_accel_ratio = 0: must be in (0, 1]");
  SampleOptions s;
  s.dt_s = 0;
  EXPECT_EQ(s.Validate().message(), "dt_s = 0: must be > 0 and finite");
}

TEST(PlanGuideTest, OpenSpaceGivesTheStraightSegment) {
  const CostGrid c = Uniform(30, 30, 1.0f, 0.1);
  auto r = PlanGuide(c, Vec2(0.23, 0.31), Vec2(2.71, 1.92), {});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_TRUE(r->found()) << r->message;
  ASSERT_EQ(r->pruned_m.size(), 2u);
  EXPECT_EQ(r->pruned_m.front(), Vec2(0.23, 0.31));
  EXPECT_EQ(r->pruned_m.back(), Vec2(2.71, 1.92));
  EXPECT_EQ(r->guide_m.front(), Vec2(0.23, 0.31));
  EXPECT_EQ(r->guide_m.back(), Vec2(2.71, 1.92));
  EXPECT_NEAR(r->length_m, (Vec2(2.71, 1.92) - Vec2(0.23, 0.31)).norm(), 1e-9);
  EXPECT_GT(r->expansions, 0);
  // 8-connected path of cells (2, 3) -> (27, 19): 25 steps along x, 16 of them diagonal.
  EXPECT_EQ(r->cells.size(), 26u);
}

TEST(PlanGuideTest, PassesTheDoorAndKeepsTheCrossing) {
  const CostGrid c = WallWithDoor(true);
  const GuideCrossing door{"d1", Vec2(2.05, 1.4), Vec2(2.05, 1.8)};
  auto r = PlanGuide(c, Vec2(0.55, 0.35), Vec2(3.45, 0.35), {door});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_TRUE(r->found()) << r->message;
  ASSERT_EQ(r->crossing_ids.size(), 1u);
  EXPECT_EQ(r->crossing_ids[0], "d1");
  // The kept vertex is a cell centre on either side of the wall, inside the gap rows.
  EXPECT_NEAR(r->crossings_m[0].x(), 2.05, 0.1 + 1e-9);
  EXPECT_GE(r->crossings_m[0].y(), 1.4);
  EXPECT_LE(r->crossings_m[0].y(), 1.8);
  bool passes = false;
  for (const Vec2& p : r->guide_m) passes = passes || p == r->crossings_m[0];
  EXPECT_TRUE(passes);
  EXPECT_TRUE(PolylineCost(c, r->guide_m, map::kDefaultLethalCost).clear);
  // At least the two legs to and from the gap's lower edge.
  const double lower = (Vec2(2.05, 1.4) - Vec2(0.55, 0.35)).norm() +
                       (Vec2(3.45, 0.35) - Vec2(2.05, 1.4)).norm();
  EXPECT_GT(r->length_m, lower - 0.1);
  EXPECT_LT(r->length_m, lower + 0.8);
}

TEST(PlanGuideTest, BlockedAndUnreachableAreOutcomes) {
  const CostGrid c = WallWithDoor(false);
  auto wall = PlanGuide(c, Vec2(2.05, 0.55), Vec2(3.45, 0.35), {});
  ASSERT_TRUE(wall.ok());
  EXPECT_EQ(wall->termination, GuideTermination::kStartBlocked);
  EXPECT_EQ(wall->message,
            "start (2.05, 0.55) is in a wall or obstacle (cell (20, 5) has cost 254 >= c_lethal "
            "254)");
  auto goal = PlanGuide(c, Vec2(0.55, 0.55), Vec2(0.05, 0.55), {});
  ASSERT_TRUE(goal.ok());
  EXPECT_EQ(goal->termination, GuideTermination::kGoalBlocked);
  auto outside = PlanGuide(c, Vec2(-1, 0.5), Vec2(3.45, 0.35), {});
  ASSERT_TRUE(outside.ok());
  EXPECT_EQ(outside->termination, GuideTermination::kStartOutside);
  EXPECT_EQ(outside->message, "start (-1, 0.5) is outside the map (x 0 .. 4 m, y 0 .. 2 m)");
  auto none = PlanGuide(c, Vec2(0.55, 0.55), Vec2(3.45, 0.35), {});
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(none->termination, GuideTermination::kUnreachable);
  EXPECT_TRUE(none->guide_m.empty());
  EXPECT_EQ(none->message.rfind("goal (3.45, 0.35) is not reachable from start (0.55, 0.55)", 0),
            0u);
  EXPECT_STREQ(ToString(none->termination), "unreachable");
}

TEST(PlanGuideTest, StartEqualsGoalGivesATwoPointGuide) {
  const CostGrid c = Uniform(5, 5, 1.0f, 0.1);
  auto r = PlanGuide(c, Vec2(0.25, 0.25), Vec2(0.25, 0.25), {});
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(r->found()) << r->message;
  ASSERT_EQ(r->guide_m.size(), 2u);
  EXPECT_EQ(r->length_m, 0.0);
}

TEST(PlanGuideTest, NonFinitePointIsBadInput) {
  const CostGrid c = Uniform(5, 5, 1.0f, 0.1);
  auto r = PlanGuide(c, Vec2(NAN, 0.25), Vec2(0.25, 0.25), {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "start (nan, 0.25): not finite");
}

TEST(LethalDistanceTest, DistanceToTheObstacleEdge) {
  CostGrid c = Uniform(10, 1, 1.0f, 0.1);
  c.at(0, 0) = map::kDefaultLethalCost;
  const map::Grid2D<float> d = LethalDistance(c, map::kDefaultLethalCost);
  EXPECT_FLOAT_EQ(d.at(0, 0), 0.0f);
  EXPECT_FLOAT_EQ(d.at(1, 0), 0.05f);  // centre 0.1 m from the obstacle's centre, 0.05 m from its edge
  EXPECT_FLOAT_EQ(d.at(4, 0), 0.35f);
  const map::Grid2D<float> none = LethalDistance(Uniform(3, 3, 1.0f, 0.1), 254);
  EXPECT_TRUE(std::isinf(none.at(1, 1)));
}

TEST(ExtrudedFieldTest, BilinearBetweenCentresAndClampedByFloorAndCeiling) {
  map::GridGeometry g;
  g.resolution_m = 1.0;
  g.width = 2;
  g.height = 2;
  auto grid = std::make_shared<map::Grid2D<float>>(g, 0.0f);
  grid->at(0, 0) = 1.0f;
  grid->at(1, 0) = 3.0f;
  grid->at(0, 1) = 1.0f;
  grid->at(1, 1) = 3.0f;
  const DistanceField f = MakeExtrudedDistanceField(grid, 0.0, 10.0);
  // Centres at 0.5 and 1.5: x = 0.75 is a quarter of the way, d = 1.5, dd/dx = 2.
  DistanceSample s = f(Vec3(0.75, 1.0, 5.0));
  EXPECT_DOUBLE_EQ(s.distance_m, 1.5);
  EXPECT_DOUBLE_EQ(s.gradient.x(), 2.0);
  EXPECT_DOUBLE_EQ(s.gradient.y(), 0.0);
  // Beyond the last centre the border value holds and the gradient along x is 0.
  s = f(Vec3(1.9, 1.0, 5.0));
  EXPECT_DOUBLE_EQ(s.distance_m, 3.0);
  EXPECT_DOUBLE_EQ(s.gradient.x(), 0.0);
  // Near the floor the floor is the nearest obstacle.
  s = f(Vec3(1.5, 1.0, 0.4));
  EXPECT_DOUBLE_EQ(s.distance_m, 0.4);
  EXPECT_EQ(s.gradient, Vec3(0, 0, 1));
  s = f(Vec3(1.5, 1.0, 9.0));
  EXPECT_DOUBLE_EQ(s.distance_m, 1.0);
  EXPECT_EQ(s.gradient, Vec3(0, 0, -1));
  // The same samples in place (the agent's field).
  s = SampleExtrudedDistance(*grid, 0.0, 10.0, Vec3(0.75, 1.0, 5.0));
  EXPECT_DOUBLE_EQ(s.distance_m, 1.5);
  EXPECT_EQ(s.gradient, Vec3(2, 0, 0));
  s = SampleExtrudedDistance(*grid, 0.0, 10.0, Vec3(1.5, 1.0, 0.4));
  EXPECT_DOUBLE_EQ(s.distance_m, 0.4);
  EXPECT_EQ(s.gradient, Vec3(0, 0, 1));
  // A point that is not finite has no distance (before, its cell index was an undefined cast).
  for (const Vec3& bad :
       {Vec3(std::nan(""), 1.0, 5.0), Vec3(1.0, INFINITY, 5.0), Vec3(1.0, 1.0, -INFINITY)}) {
    s = f(bad);
    EXPECT_TRUE(std::isnan(s.distance_m));
    EXPECT_EQ(s.gradient, Vec3::Zero());
  }
}

TEST(ResampleGuideTest, EqualArcLengthsOnAnLShape) {
  const std::vector<Vec2> l = {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1)};
  const Eigen::Matrix3Xd ref = ResampleGuide(l, 1.5, 0.5);
  ASSERT_EQ(ref.cols(), 3);
  EXPECT_TRUE(ref.col(0).isApprox(Vec3(0.5, 0, 1.5)));
  EXPECT_TRUE(ref.col(1).isApprox(Vec3(1, 0, 1.5)));
  EXPECT_TRUE(ref.col(2).isApprox(Vec3(1, 0.5, 1.5)));
  EXPECT_EQ(ResampleGuide({Vec2(0, 0), Vec2(0.2, 0)}, 1.0, 0.5).cols(), 0);
  // The piece count saturates (the cast of 1e300 pieces is defined).
  EXPECT_EQ(ResampleGuide({Vec2(0, 0), Vec2(1, 0)}, 1.0, 1e-300).cols(), kMaxTrajectoryPieces - 1);
}

TEST(SampleTrajectoryTest, FixedStepAndTheEnd) {
  BoundaryState head, tail;
  tail.p_m = Vec3(1, 0, 0);
  Eigen::VectorXd t(1);
  t << 1.05;
  auto traj = MincoS3::Create(head, tail, Eigen::Matrix3Xd(3, 0), t);
  ASSERT_TRUE(traj.ok());
  auto s = SampleTrajectory(*traj, {}, SampleOptions{0.1, 1000});
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  ASSERT_EQ(s->size(), 12u);  // 0, 0.1, .., 1.0 and 1.05
  EXPECT_DOUBLE_EQ(s->back().t_s, 1.05);
  EXPECT_TRUE(s->back().p_m.isApprox(Vec3(1, 0, 0)));
  EXPECT_NEAR(s->front().speed_mps, 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(s->front().clearance_m));
  // Minimum-jerk rest-to-rest: peak speed 1.875 L / T at the middle.
  const TrajectoryStats st = SummariseSamples(*s);
  EXPECT_NEAR(st.max_speed_mps, 1.875 / 1.05, 0.01);
  EXPECT_NEAR(st.length_m, 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(st.duration_s, 1.05);
  auto too_many = SampleTrajectory(*traj, {}, SampleOptions{0.1, 5});
  ASSERT_FALSE(too_many.ok());
  EXPECT_EQ(too_many.status().message(),
            "trajectory of 1.05 s at dt_s = 0.1 needs more than max_samples = 5 samples");
}

TEST(PlanTrajectoryTest, StraightGuideInAnOpenRoomIsAcceptedAndWithinLimits) {
  // 6 m x 3 m room, walls all around.
  CostGrid c = Uniform(60, 30, 1.0f, 0.1);
  for (int y = 0; y < 30; ++y) {
    for (int x = 0; x < 60; ++x) {
      if (x == 0 || y == 0 || x == 59 || y == 29) c.at(x, y) = map::kDefaultLethalCost;
    }
  }
  auto grid = std::make_shared<map::Grid2D<float>>(LethalDistance(c, map::kDefaultLethalCost));
  const DistanceField field = MakeExtrudedDistanceField(grid, 0.0, 3.0);
  const std::vector<Vec2> guide = {Vec2(1, 1.5), Vec2(5, 1.5)};
  BoundaryState head, tail;
  head.p_m = Vec3(1, 1.5, 1.5);
  tail.p_m = Vec3(5, 1.5, 1.5);
  VelocityLimits limits;
  limits.v_max_mps = 1.0;
  limits.a_max_mps2 = 2.0;
  auto r = PlanTrajectory(guide, 1.5, head, tail, field, limits, 0.0);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->reference.cols(), 7);  // 4 m at 0.5 m: 8 pieces
  EXPECT_TRUE(r->accepted()) << r->safety.message;
  EXPECT_NE(r->optimizer.termination, OptimizerTermination::kFailure) << r->optimizer.message;
  auto s = SampleTrajectory(r->trajectory(), field);
  ASSERT_TRUE(s.ok());
  const TrajectoryStats st = SummariseSamples(*s);
  EXPECT_TRUE(s->back().p_m.isApprox(tail.p_m));
  // J_feas is a penalty; the overshoot is removed by stretching time (enforce_limits).
  EXPECT_LE(st.max_speed_mps, 1.0);
  EXPECT_LE(st.max_accel_mps2, 2.0);
  EXPECT_LE(r->optimizer.peaks.speed_mps, 1.0);
  EXPECT_GT(st.max_speed_mps, 0.5);
  EXPECT_NEAR(st.min_clearance_m, 0.9, 0.02);  // at the start: 0.95 m to the wall centre - 0.05
  EXPECT_NEAR(st.length_m, 4.0, 0.05);
}

TEST(PlanTrajectoryTest, BadInputs) {
  const CostGrid c = Uniform(10, 10, 1.0f, 0.1);
  auto grid = std::make_shared<map::Grid2D<float>>(LethalDistance(c, 254));
  const DistanceField field = MakeExtrudedDistanceField(grid, 0.0, 3.0);
  VelocityLimits limits;
  limits.v_max_mps = 1.0;
  limits.a_max_mps2 = 1.0;
  auto one = PlanTrajectory({Vec2(0, 0)}, 1.0, {}, {}, field, limits, 0.0);
  ASSERT_FALSE(one.ok());
  EXPECT_EQ(one.status().message(), "guide: 1 points; a trajectory needs at least 2");
  VelocityLimits hover;
  auto h = PlanTrajectory({Vec2(0, 0), Vec2(1, 0)}, 1.0, {}, {}, field, hover, 0.0);
  ASSERT_FALSE(h.ok());
  EXPECT_EQ(h.status().message(),
            "limits.v_max_mps = 0: must be > 0 and finite (a hovering UAV has no trajectory)");
  auto nofield = PlanTrajectory({Vec2(0, 0), Vec2(1, 0)}, 1.0, {}, {}, {}, limits, 0.0);
  ASSERT_FALSE(nofield.ok());
  EXPECT_EQ(nofield.status().message(), "field: not set");
  // More than kMaxTrajectoryPieces pieces (1 m at 1e-6 m is 1e6): refused before allocating.
  TrajectoryOptions fine;
  fine.waypoint_spacing_m = 1e-6;
  auto many = PlanTrajectory({Vec2(0, 0), Vec2(1, 0)}, 1.0, {}, {}, field, limits, 0.0, fine);
  ASSERT_FALSE(many.ok());
  EXPECT_EQ(many.status().message(),
            "waypoint_spacing_m = 1e-06: gives the 1 m guide more than 100000 trajectory pieces");
  fine.waypoint_spacing_m = 1e-300;
  EXPECT_FALSE(
      PlanTrajectory({Vec2(0, 0), Vec2(1, 0)}, 1.0, {}, {}, field, limits, 0.0, fine).ok());
}

// The static map in a world frame: T_world_sketch = yaw 90 deg, (10, -2, 0.5). A sketch point
// (x, y) is at world (10 - y, -2 + x), z + 0.5. The translation is a multiple of the 5 cm cell
// and the rotation a quarter turn, so the world grid is the sketch grid moved cell for cell.
core::Pose3 QuarterTurn() {
  core::Pose3 T;
  T.translation_m = Vec3(10.0, -2.0, 0.5);
  T.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));
  return T;
}

Vec2 Moved(const Vec2& p) { return Vec2(10.0 - p.y(), -2.0 + p.x()); }

TEST(StaticMapFrameTest, FloorMapInAWorldFrame) {
  const graph::RegionGraph g = graph::testing::TwoByTwo();
  auto sketch = BuildFloorMap(g, "f0", {});
  auto world = BuildFloorMap(g, "f0", {}, QuarterTurn(), StaticMapOptions{});
  ASSERT_TRUE(sketch.ok()) << sketch.status().ToString();
  ASSERT_TRUE(world.ok()) << world.status().ToString();
  EXPECT_TRUE(world->T_world_sketch.Matrix().isApprox(QuarterTurn().Matrix()));
  EXPECT_DOUBLE_EQ(world->floor_z_m, 0.5);
  EXPECT_DOUBLE_EQ(world->flight_z_m, 2.0);   // 0.5 + flight height 1.5
  EXPECT_DOUBLE_EQ(world->ceiling_z_m, 3.5);  // 0.5 + ceiling 3
  // Room centres, door midpoints, the shared edge of r3 and r4 beside d4, next to and outside
  // the outer wall.
  const std::vector<Vec2> points = {Vec2(2, 6),   Vec2(6, 6),   Vec2(2, 2), Vec2(6, 2),
                                    Vec2(4, 6),   Vec2(2, 4),   Vec2(6, 4), Vec2(4, 2),
                                    Vec2(4, 3.2), Vec2(0.1, 1), Vec2(-0.3, 2)};
  for (const Vec2& p : points) {
    const map::Cell cs = sketch->c_plan.geometry().WorldToCell(p);
    const map::Cell cw = world->c_plan.geometry().WorldToCell(Moved(p));
    ASSERT_TRUE(sketch->c_plan.geometry().InBounds(cs)) << p.transpose();
    ASSERT_TRUE(world->c_plan.geometry().InBounds(cw)) << p.transpose();
    EXPECT_EQ(world->c_plan.at(cw), sketch->c_plan.at(cs)) << p.transpose();
    const double ds = sketch->field(Vec3(p.x(), p.y(), 1.5)).distance_m;
    const Vec2 q = Moved(p);
    const double dw = world->field(Vec3(q.x(), q.y(), 2.0)).distance_m;
    EXPECT_NEAR(dw, ds, 1e-6) << p.transpose();
  }
  // Outside the building is lethal, a room centre is not (so the comparison above can fail).
  EXPECT_GE(world->c_plan.at(world->c_plan.geometry().WorldToCell(Moved(Vec2(-0.3, 2)))),
            map::kDefaultLethalCost);
  EXPECT_LT(world->c_plan.at(world->c_plan.geometry().WorldToCell(Moved(Vec2(2, 2)))),
            map::kDefaultLethalCost);
}

TEST(StaticMapFrameTest, TiltedTransformIsBadInput) {
  core::Pose3 T;
  T.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Vec3::UnitX()));
  auto m = BuildFloorMap(graph::testing::TwoByTwo(), "f0", {}, T, StaticMapOptions{});
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.status().message(),
            "T_world_sketch: tilts the floors by 0.1 rad; only rotations about z are allowed");
  auto p = LevelPose2(QuarterTurn());
  ASSERT_TRUE(p.ok());
  EXPECT_NEAR(p->yaw_rad, M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(p->x_m, 10.0);
  EXPECT_DOUBLE_EQ(p->y_m, -2.0);
}

TEST(StaticMapFrameTest, GraphInWorldAndRouteInTheWorldFrame) {
  const graph::RegionGraph g = graph::testing::TwoByTwo();
  auto w = GraphInWorld(g, QuarterTurn());
  ASSERT_TRUE(w.ok());
  EXPECT_TRUE(w->regions[0].task_point.isApprox(Vec2(4.0, 0.0)));  // r1's (2, 6)
  EXPECT_TRUE(w->portals[0].p0.isApprox(Vec2(4.5, 2.0)));          // d1's (4, 5.5)
  EXPECT_NEAR(core::Area(w->regions[0].polygon), 16.0, 1e-9);      // still CCW, same area
  EXPECT_DOUBLE_EQ(w->floors[0].elevation_m, 0.5);
  // A route from r3's centre to r2 planned on the world maps: the same regions, world points.
  std::vector<FloorMap> sketch_maps, world_maps;
  sketch_maps.push_back(*BuildFloorMap(g, "f0", {}));
  world_maps.push_back(*BuildFloorMap(g, "f0", {}, QuarterTurn(), StaticMapOptions{}));
  auto rs = PlanRoute(g, sketch_maps, Vec2(2, 2), "f0", "r2");
  auto rw = PlanRoute(g, world_maps, Moved(Vec2(2, 2)), "f0", "r2");
  ASSERT_TRUE(rs.ok() && rw.ok());
  ASSERT_TRUE(rs->found()) << rs->message;
  ASSERT_TRUE(rw->found()) << rw->message;
  EXPECT_EQ(rw->regions, rs->regions);
  EXPECT_EQ(rw->portals, rs->portals);
  ASSERT_EQ(rw->legs.size(), 1u);
  const Vec3 to = rw->legs[0].to_m;
  const Vec2 expect = Moved(rs->legs[0].to_m.head<2>());
  EXPECT_NEAR(to.x(), expect.x(), 1e-9);
  EXPECT_NEAR(to.y(), expect.y(), 1e-9);
  EXPECT_DOUBLE_EQ(to.z(), 2.0);
  // The same route up to the choice among grid paths of equal cost: A* breaks the last ties by
  // row-major cell index, an order a quarter turn changes, so the two guides may take different
  // but equally cheap steps, which the smoothing leaves a fraction of a millimetre apart.
  EXPECT_NEAR(rw->length_m, rs->length_m, 1e-3);
  // Maps placed differently cannot be mixed.
  std::vector<FloorMap> mixed = {sketch_maps[0], world_maps[0]};
  mixed[1].floor = "f1";
  auto bad = PlanRoute(g, mixed, Vec2(2, 2), "f0", "r2");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(),
            "maps: floor f1 is placed by another T_world_sketch than floor f0");
}

}  // namespace
}  // namespace sketchnav::plan
