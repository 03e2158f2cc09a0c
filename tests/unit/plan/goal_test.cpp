#include "sketchnav/plan/goal.hpp"

#include <gtest/gtest.h>

namespace sketchnav::plan {
namespace {

using core::Vec2;
using map::Cell;
using map::CostGrid;

// 20 x 10 cells of 0.1 m: a left room x in [0, 1), a wall (column 10, x in [1, 1.1)) with a door
// at rows 4-5 (y in [0.4, 0.6)), and the right room r2 = [1, 2] x [0, 1] beyond it.
CostGrid TwoRooms(bool door_open = true) {
  map::GridGeometry g;
  g.resolution_m = 0.1;
  g.width = 20;
  g.height = 10;
  CostGrid c(g, 1.0f);
  for (int y = 0; y < 10; ++y) {
    if (!door_open || (y != 4 && y != 5)) c.at(10, y) = 254.0f;
  }
  return c;
}

GoalRegion RightRoom() {
  GoalRegion r;
  r.id = "r2";
  r.polygon.outer = {Vec2(1.0, 0.0), Vec2(2.0, 0.0), Vec2(2.0, 1.0), Vec2(1.0, 1.0)};
  r.task_point_m = Vec2(1.55, 0.55);  // centre of cell (15, 5)
  r.entrances.push_back({"d1", Vec2(1.05, 0.4), Vec2(1.05, 0.6)});
  r.exits.push_back({"d5", Vec2(1.95, 0.4), Vec2(1.95, 0.6)});
  return r;
}

TEST(GoalTest, DefaultOptionsAreValid) { EXPECT_TRUE(GoalOptions{}.Validate().ok()); }

TEST(GoalTest, ValidateNamesFieldValueAndRule) {
  GoalOptions o;
  o.c_lethal = 0.0;
  EXPECT_EQ(o.Validate().message(), "c_lethal = 0: must be > 0 and finite");
  o = GoalOptions{};
  o.portal_sample_step_m = -1.0;
  EXPECT_EQ(o.Validate().message(), "portal_sample_step_m = -1: must be > 0 and finite");
  o = GoalOptions{};
  o.task_search_radius_m = -0.5;
  EXPECT_EQ(o.Validate().message(), "task_search_radius_m = -0.5: must be >= 0 and finite");
  GoalRegion r = RightRoom();
  r.polygon.outer.resize(2);
  EXPECT_EQ(SelectGoal(TwoRooms(), {2, 5}, r, false).status().message(),
            "region r2: polygon must have >= 3 outer vertices");
}

// From the left room: the entrance d1. Its two cells cost the same and are equally near the
// midpoint (1.05, 0.5): the smaller index, (10, 4), wins; a dearer (10, 4) loses to (10, 5).
TEST(GoalTest, EntranceFromOutside) {
  CostGrid c = TwoRooms();
  auto r = SelectGoal(c, {2, 5}, RightRoom(), false);
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(r->found) << r->reason;
  EXPECT_EQ(r->kind, GoalKind::kEntrance);
  EXPECT_EQ(r->portal_id, "d1");
  EXPECT_EQ(r->cell, (Cell{10, 4}));
  EXPECT_NEAR((r->point_m - Vec2(1.05, 0.45)).norm(), 0.0, 1e-12);
  EXPECT_EQ(r->reason, "entrance of region r2 d1 at cell (10, 4) (1.05, 0.45)");
  c.at(10, 4) = 20.0f;  // inflation near a jamb
  r = SelectGoal(c, {2, 5}, RightRoom(), false);
  EXPECT_EQ(r->cell, (Cell{10, 5}));
}

// Preference order: a walled-up first entrance is skipped for the next one.
TEST(GoalTest, FirstValidEntranceInOrder) {
  GoalRegion region = RightRoom();
  region.entrances.insert(region.entrances.begin(), {"d2", Vec2(1.05, 0.0), Vec2(1.05, 0.2)});
  auto r = SelectGoal(TwoRooms(), {2, 5}, region, false);
  ASSERT_TRUE(r->found);
  EXPECT_EQ(r->portal_id, "d1");
  region.entrances.pop_back();
  r = SelectGoal(TwoRooms(), {2, 5}, region, false);
  EXPECT_FALSE(r->found);
  EXPECT_EQ(r->reason, "no entrance of region r2: portal d2: every cell on it is lethal");
}

TEST(GoalTest, UnreachableEntranceHasAReason) {
  GoalRegion region = RightRoom();
  region.entrances = {{"d1", Vec2(1.05, 0.4), Vec2(1.05, 0.6)},
                      {"d4", Vec2(1.55, 0.4), Vec2(1.55, 0.6)},
                      {"d9", Vec2(5.0, 5.0), Vec2(6.0, 5.0)}};
  auto r = SelectGoal(TwoRooms(/*door_open=*/false), {2, 5}, region, false);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->found);
  EXPECT_EQ(r->reason,
            "no entrance of region r2: portal d1: every cell on it is lethal; portal d4: not "
            "reachable from the start; portal d9: outside the grid");
  region.entrances.clear();
  r = SelectGoal(TwoRooms(), {2, 5}, region, false);
  EXPECT_EQ(r->reason, "no entrance of region r2: the region has no entrance portal");
}

TEST(GoalTest, TaskPointFromInsideAndItsNearestValidCell) {
  CostGrid c = TwoRooms();
  auto r = SelectGoal(c, {12, 2}, RightRoom(), false);
  ASSERT_TRUE(r->found) << r->reason;
  EXPECT_EQ(r->kind, GoalKind::kTask);
  EXPECT_EQ(r->portal_id, "");
  EXPECT_EQ(r->cell, (Cell{15, 5}));
  // A table on the task point: the four cells 0.1 m away tie; the smallest index is (15, 4).
  c.at(15, 5) = 254.0f;
  r = SelectGoal(c, {12, 2}, RightRoom(), false);
  ASSERT_TRUE(r->found) << r->reason;
  EXPECT_EQ(r->cell, (Cell{15, 4}));
  GoalOptions o;
  o.task_search_radius_m = 0.05;
  r = SelectGoal(c, {12, 2}, RightRoom(), false, o);
  EXPECT_FALSE(r->found);
  EXPECT_EQ(r->reason,
            "no task of region r2: task point (1.55, 0.55): its cell (15, 5) is lethal and no "
            "valid cell inside the region lies within 0.05 m");
}

// The nearest valid cell must lie inside the region: the left room's cells are closer to a task
// point just right of the wall, but do not count.
TEST(GoalTest, TaskFallbackStaysInsideTheRegion) {
  CostGrid c = TwoRooms();
  GoalRegion region = RightRoom();
  region.task_point_m = Vec2(1.15, 0.15);  // cell (11, 1)
  c.at(11, 1) = 254.0f;
  c.at(11, 0) = 254.0f;
  c.at(11, 2) = 254.0f;
  c.at(12, 1) = 254.0f;
  auto r = SelectGoal(c, {15, 5}, region, false);
  ASSERT_TRUE(r->found) << r->reason;
  // Distance sqrt(2) * 0.1 to (12, 0) and (12, 2); (12, 0) has the smaller index.
  EXPECT_EQ(r->cell, (Cell{12, 0}));
}

TEST(GoalTest, ExitWhenTheTaskIsDone) {
  auto r = SelectGoal(TwoRooms(), {15, 5}, RightRoom(), true);
  ASSERT_TRUE(r->found) << r->reason;
  EXPECT_EQ(r->kind, GoalKind::kExit);
  EXPECT_EQ(r->portal_id, "d5");
  EXPECT_EQ(r->cell, (Cell{19, 4}));
}

TEST(GoalTest, BlockedStartIsAnOutcome) {
  auto r = SelectGoal(TwoRooms(), {10, 0}, RightRoom(), false);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->found);
  EXPECT_EQ(r->reason, "no task of region r2: start cell (10, 0) is lethal");  // centre in r2
  r = SelectGoal(TwoRooms(), {-1, 3}, RightRoom(), false);
  EXPECT_EQ(r->reason, "no entrance of region r2: start cell (-1, 3) is outside the grid");
}

}  // namespace
}  // namespace sketchnav::plan
