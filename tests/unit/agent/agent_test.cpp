#include "sketchnav/agent/agent.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/temp_dir.hpp"
#include "sketchnav/graph/io.hpp"
#include "sketchnav/map/inflation.hpp"
#include "sketchnav/map/plan_cost.hpp"
#include "sketchnav/map/structural_layer.hpp"

namespace sketchnav::agent {
namespace {

using core::Vec2;
using core::Vec3;

const graph::RegionGraph& SixRooms() {
  static const graph::RegionGraph g = [] {
    auto r = graph::ReadGraphFile(std::string(SKETCHNAV_TEST_DATA_DIR) +
                                  "/agent/six-rooms.graph.json");
    SKETCHNAV_CHECK(r.ok());
    return std::move(r).value();
  }();
  return g;
}

Vec3 TaskPoint3(const std::string& region) {
  const Vec2 p = SixRooms().FindRegion(region)->task_point;
  return Vec3(p.x(), p.y(), 1.5);
}

Agent MakeAgent(const std::vector<std::string>& sequence, const AgentOptions& options = {},
                int uav = 0, int num_uavs = 1) {
  AgentMission m;
  m.uav = uav;
  m.num_uavs = num_uavs;
  m.sequence = sequence;
  auto a = Agent::Create(SixRooms(), core::Pose2::Identity(), m, options);
  SKETCHNAV_CHECK(a.ok());
  return std::move(a).value();
}

// Points of a vertical box [x0, x1] x [y0, y1] x [1.2, 1.8] m on a 5 cm lattice (its surface and
// inside: a LiDAR would see the surface only, which marks the same 2D cells at this spacing).
std::vector<Eigen::Vector3d> BoxPoints(double x0, double x1, double y0, double y1) {
  std::vector<Eigen::Vector3d> pts;
  for (double z = 1.2; z <= 1.8 + 1e-9; z += 0.1) {
    for (double x = x0; x <= x1 + 1e-9; x += 0.05) {
      for (double y = y0; y <= y1 + 1e-9; y += 0.05) pts.emplace_back(x, y, z);
    }
  }
  return pts;
}

struct Flight {
  std::vector<AgentOutputs> outputs;
  std::vector<Vec3> positions;
  bool done = false;
  double t_end = 0.0;
};

// Steps the agent every dt with perfect tracking: the odometry at t + dt is the published
// trajectory at t + dt (the hover point when hovering).
Flight Fly(Agent* agent, const Vec3& start, double dt, double t_max,
           const std::vector<Eigen::Vector3d>& cloud = {}) {
  Flight f;
  Odometry odo;
  odo.p_m = start;
  for (int k = 0; k * dt <= t_max; ++k) {
    AgentInputs in;
    in.t_s = k * dt;
    in.odometry = odo;
    if (!cloud.empty()) in.cloud = CloudInput{odo.p_m, cloud};
    auto out = agent->Step(in);
    EXPECT_TRUE(out.ok()) << out.status().ToString();
    if (!out.ok()) return f;
    f.positions.push_back(odo.p_m);
    f.t_end = in.t_s;
    const AgentOutputs& o = *out;
    if (o.mission_done) {
      f.done = true;
      f.outputs.push_back(o);
      return f;
    }
    const double tn = (k + 1) * dt;
    if (!o.hover) {
      odo.p_m = o.trajectory.Evaluate(tn - o.trajectory_t0_s, 0);
      odo.v_mps = o.trajectory.Evaluate(tn - o.trajectory_t0_s, 1);
      odo.a_mps2 = o.trajectory.Evaluate(tn - o.trajectory_t0_s, 2);
    } else {
      odo.p_m = o.command.p_m;
      odo.v_mps = Vec3::Zero();
      odo.a_mps2 = Vec3::Zero();
    }
    odo.yaw_rad = o.command.yaw_rad;
    f.outputs.push_back(o);
  }
  return f;
}

// Distance (m) to the nearest wall cell of the raw structural layer at each position.
std::vector<double> WallDistances(const std::vector<Vec3>& positions) {
  auto layer = map::BuildStructuralLayer(SixRooms(), "f0", core::Pose2::Identity(), {});
  SKETCHNAV_CHECK(layer.ok());
  map::OccupancyGrid walls(layer->cost.geometry(), 0);
  for (std::size_t i = 0; i < walls.size(); ++i) walls[i] = layer->cost[i] >= 254.0f ? 1 : 0;
  const map::Grid2D<float> d = map::DistanceTransform(walls);
  std::vector<double> out;
  for (const Vec3& p : positions) {
    const map::Cell c = d.geometry().WorldToCell(p.head<2>());
    out.push_back(d.InBounds(c) ? d.at(c) : 0.0);
  }
  return out;
}

TEST(AgentOptionsTest, DefaultOptionsAreValid) { EXPECT_TRUE(AgentOptions().Validate().ok()); }

TEST(AgentOptionsTest, OutOfRangeOptionsNameFieldValueAndRule) {
  {
    AgentOptions o;
    o.astar.eps = 0.5;
    EXPECT_EQ(o.Validate().message(), "astar.eps = 0.5: must be >= 1");
  }
  {
    AgentOptions o;
    o.dynamic_layer.r_ins_m = -0.1;
    EXPECT_EQ(o.Validate().message(), "dynamic_layer.r_ins_m = -0.1: must be >= 0 and finite");
  }
  {
    AgentOptions o;
    o.local_map.uav_radius_m = -1;
    EXPECT_EQ(o.Validate().message(), "local_map.uav_radius_m = -1: must be >= 0 and finite");
  }
  {
    AgentOptions o;
    o.velocity.c_s = 200.0;
    EXPECT_EQ(o.Validate().message(), "velocity.c_stop = 200: must be > c_s (200)");
  }
  {
    AgentOptions o;
    o.velocity.gamma_min = 0.0;
    EXPECT_EQ(o.Validate().message(), "velocity.gamma_min = 0: must be in (0, 1]");
    o.velocity.gamma_min = 1.5;
    EXPECT_EQ(o.Validate().message(), "velocity.gamma_min = 1.5: must be in (0, 1]");
  }
  {
    AgentOptions o;
    o.horizon_m = 0.0;
    EXPECT_EQ(o.Validate().message(), "horizon_m = 0: must be > 0 and finite");
  }
  {
    // Budgets of one replan: trajectory pieces and safety-check samples over the horizon.
    AgentOptions o;
    o.waypoint_spacing_m = 1e-3;
    EXPECT_EQ(o.Validate().message(),
              "waypoint_spacing_m = 0.001: must be >= horizon_m / 1000 (0.003): at most 1000 "
              "trajectory pieces per replan");
    o.waypoint_spacing_m = 0.003;
    EXPECT_TRUE(o.Validate().ok());
    o = AgentOptions{};
    o.safety.max_space_step_m = 1e-9;
    EXPECT_EQ(o.Validate().message(),
              "safety.max_space_step_m = 1e-09: must be >= horizon_m / (safety.max_samples - 1) "
              "(3e-06): a trajectory over the horizon could not be checked");
    o = AgentOptions{};
    o.safety.max_time_step_s = 1e-300;
    EXPECT_EQ(o.Validate().message(),
              "safety.max_time_step_s = 1e-300: must be >= horizon_m / velocity.v_max_mps / "
              "(safety.max_samples - 1) (2e-06): a trajectory over the horizon could not "
              "be checked");
  }
  {
    AgentOptions o;
    o.astar.c_lethal = 100.0;
    EXPECT_EQ(o.Validate().message(), "astar.c_lethal = 100: must equal plan_cost.c_lethal (254)");
  }
  {
    AgentOptions o;
    o.astar.eps = 0.5;
    AgentMission m;
    m.sequence = {"r1"};
    auto a = Agent::Create(SixRooms(), core::Pose2::Identity(), m, o);
    ASSERT_FALSE(a.ok());
    EXPECT_EQ(a.status().message(), "astar.eps = 0.5: must be >= 1");
    EXPECT_EQ(a.status().code(), core::ErrorCode::kBadInput);
  }
}

TEST(AgentOptionsTest, BadMissionIsRefused) {
  AgentMission m;
  m.sequence = {"r1", "r9"};
  auto a = Agent::Create(SixRooms(), core::Pose2::Identity(), m, {});
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().message(),
            "mission.sequence[1] = \"r9\": no such region on floor f0; regions are r1, r2, r3, r4, "
            "r5, r6");
  m.sequence = {"r1"};
  m.uav = 2;
  m.num_uavs = 2;
  EXPECT_EQ(Agent::Create(SixRooms(), core::Pose2::Identity(), m, {}).status().message(),
            "mission.uav = 2: must be in [0, 2)");
}

TEST(AgentOptionsTest, LoadsTheAgentSectionStrictly) {
  sketchnav::testing::TempDir dir;
  const std::string file = dir.File("mission.yaml");
  auto write = [&](const std::string& text) { dir.Write("mission.yaml", text); };
  write(
      "sequence: [r1, r2]\n"
      "agent:\n"
      "  replan_period_s: 0.5\n"
      "  astar: {eps: 2}\n"
      "  region_state: {policy: any, max_comm_wait_s: 3}\n"
      "  structural: {region_kind_cost: {corridor: 5}}\n");
  auto o = LoadAgentOptionsFile(file);
  ASSERT_TRUE(o.ok()) << o.status().ToString();
  EXPECT_EQ(o->replan_period_s, 0.5);
  EXPECT_EQ(o->astar.eps, 2.0);
  EXPECT_EQ(o->region_state.policy, map::CompletionPolicy::kAny);
  EXPECT_EQ(o->region_state.max_comm_wait_s, 3.0);
  EXPECT_EQ(o->structural.region_kind_cost[1], 5.0);
  EXPECT_EQ(o->horizon_m, AgentOptions().horizon_m);

  write("agent:\n  astar: {epsilon: 2}\n");
  EXPECT_EQ(LoadAgentOptionsFile(file).status().message(),
            file + ": agent.astar.epsilon: unknown key");
  write("agent:\n  velocity: {gamma_min: 0}\n");
  EXPECT_EQ(LoadAgentOptionsFile(file).status().message(),
            file + ": agent.velocity.gamma_min = 0: must be in (0, 1]");
  write("agent:\n  astar: {max_expansions: 2.5}\n");
  EXPECT_EQ(LoadAgentOptionsFile(file).status().message(),
            file + ": agent.astar.max_expansions = 2.5: expected an integer");
  write("agent:\n  region_state: {policy: most}\n");
  EXPECT_EQ(LoadAgentOptionsFile(file).status().message(),
            file + ": agent.region_state.policy = \"most\": must be one of all, any, k_of_n");
  write("mission: {}\n");
  EXPECT_TRUE(LoadAgentOptionsFile(file).ok());
}

TEST(AgentTest, FliesTheSixRoomsMissionWithoutEnteringAWall) {
  Agent agent = MakeAgent({"r1", "r4", "r2", "r5", "r3", "r6"});
  const Flight f = Fly(&agent, TaskPoint3("r3"), 0.1, 400.0);
  ASSERT_TRUE(f.done) << "not done at t = " << f.t_end << ": " << f.outputs.back().trace.reason;
  // Every step completed, in mission order.
  const map::MissionState& st = f.outputs.back().region_states;
  ASSERT_EQ(st.steps.size(), 6u);
  for (std::size_t k = 0; k < st.steps.size(); ++k) {
    EXPECT_TRUE(st.steps[k].completed) << k;
    if (k > 0) {
      EXPECT_LT(st.steps[k - 1].completed_at_s, st.steps[k].completed_at_s) << k;
    }
  }
  // Never in a wall; the airframe (r_ins = 0.25 m) never touches one.
  const std::vector<double> d = WallDistances(f.positions);
  double min_d = 1e9;
  for (double v : d) min_d = std::min(min_d, v);
  EXPECT_GT(min_d, 0.25);
  // It flew most of the time (hover only while replanning after a rejection, if ever).
  int flying = 0;
  for (const AgentOutputs& o : f.outputs) flying += o.hover ? 0 : 1;
  EXPECT_GT(flying, static_cast<int>(0.9 * f.outputs.size()));
  EXPECT_LT(f.t_end, 200.0);
  double length = 0.0;
  for (std::size_t i = 1; i < f.positions.size(); ++i) {
    length += (f.positions[i] - f.positions[i - 1]).norm();
  }
  std::printf("six-rooms mission: %.1f s, %.1f m, %zu steps, min wall distance %.3f m\n",
              f.t_end, length, f.outputs.size(), min_d);
}

TEST(AgentTest, ReplansAroundAnObstacleOnTheGuide) {
  // From r3's task point to r2: the guide runs west to door d3 (x = 13.1, y 7..8).
  const Vec3 start = TaskPoint3("r3");
  Agent clean = MakeAgent({"r2"});
  AgentInputs in;
  in.odometry.p_m = start;
  auto first = clean.Step(in);
  ASSERT_TRUE(first.ok());
  ASSERT_FALSE(first->hover) << first->trace.reason;
  // An obstacle box across the straight guide, 1.5 m ahead.
  const std::vector<Eigen::Vector3d> box = BoxPoints(14.8, 15.0, 6.9, 8.0);
  auto near_box = [](const Vec2& p) {
    return p.x() > 14.8 - 0.3 && p.x() < 15.0 + 0.3 && p.y() > 6.9 - 0.3 && p.y() < 8.0 + 0.3;
  };
  // Without new data, the period re-optimises the local trajectory on the same guide.
  AgentInputs later = in;
  later.t_s = 0.25;
  later.odometry.p_m = first->trajectory.Evaluate(0.25, 0);
  later.odometry.v_mps = first->trajectory.Evaluate(0.25, 1);
  auto third = clean.Step(later);
  ASSERT_TRUE(third.ok());
  EXPECT_TRUE(third->trace.replanned);
  EXPECT_EQ(third->trace.replan_reasons, std::vector<ReplanReason>{ReplanReason::kPeriodElapsed});
  EXPECT_FALSE(third->trace.guide_replanned);
  EXPECT_EQ(third->guide_m, first->guide_m);
  EXPECT_FALSE(third->hover) << third->trace.reason;
  bool crosses = false;
  for (const Vec2& p : first->guide_m) crosses = crosses || near_box(p);
  ASSERT_TRUE(crosses) << "the obstacle must lie on the obstacle-free guide";

  Agent agent = MakeAgent({"r2"});
  ASSERT_TRUE(agent.Step(in).ok());
  AgentInputs in2 = in;
  in2.t_s = 0.05;  // before the period: only the new data triggers the replan
  in2.cloud = CloudInput{start, box};
  auto second = agent.Step(in2);
  ASSERT_TRUE(second.ok());
  EXPECT_TRUE(second->trace.replanned);
  const auto& why = second->trace.replan_reasons;
  EXPECT_NE(std::find(why.begin(), why.end(), ReplanReason::kNewData), why.end());
  EXPECT_EQ(std::find(why.begin(), why.end(), ReplanReason::kPeriodElapsed), why.end());
  // The first trajectory runs through the box: unsafe on the new map; a new guide was planned.
  EXPECT_NE(std::find(why.begin(), why.end(), ReplanReason::kTrajectoryUnsafe), why.end());
  EXPECT_TRUE(second->trace.guide_replanned);
  ASSERT_FALSE(second->guide_m.empty());
  for (const Vec2& p : second->guide_m) EXPECT_FALSE(near_box(p)) << p.transpose();

  // Flying on with the obstacle in every cloud reaches r2, keeping off the box.
  Agent flyer = MakeAgent({"r2"});
  const Flight f = Fly(&flyer, start, 0.1, 60.0, box);
  ASSERT_TRUE(f.done) << f.outputs.back().trace.reason;
  for (const Vec3& p : f.positions) {
    const double dx = std::max({14.8 - p.x(), 0.0, p.x() - 15.0});
    const double dy = std::max({6.9 - p.y(), 0.0, p.y() - 8.0});
    EXPECT_GT(std::hypot(dx, dy), 0.25) << p.transpose();
  }
}

// The plan cost the agent keeps up to date window by window equals map::PlanCost of the
// structural and dynamic layers on every cell, bit for bit, with obstacles in the clouds (non-zero
// C_dyn, lethal cells) and with non-default weights.
TEST(AgentTest, PlanCostEqualsPlanCostOfTheLayersEverywhere) {
  AgentOptions o;
  o.plan_cost.w_s = 0.7;
  o.plan_cost.w_d = 1.3;
  o.plan_cost.c_n = 0.5;
  Agent agent = MakeAgent({"r2"}, o);
  const Vec3 start = TaskPoint3("r3");
  Fly(&agent, start, 0.1, 0.6, BoxPoints(13.05, 13.15, 7.0, 7.15));
  const map::CostGrid& cs = agent.structural_cost();
  const map::CostGrid& cd = agent.dynamic_map().layer().dyn();
  const map::CostGrid& cp = agent.plan_cost();
  int dyn_cells = 0;
  for (std::size_t i = 0; i < cp.data().size(); ++i) {
    dyn_cells += cd[i] > 0.0f ? 1 : 0;
    ASSERT_EQ(cp[i], static_cast<float>(map::PlanCost(cs[i], cd[i], o.plan_cost))) << i;
  }
  EXPECT_GT(dyn_cells, 0);
}

TEST(AgentTest, HoverFlagRisesWhenTheForwardRiskIsLethal) {
  AgentOptions o;
  o.velocity.c_s = 1.0;
  o.velocity.c_stop = 5.0;  // any inflation of a sensed obstacle on the guide ahead stops it
  const Vec3 start(14.6, 7.5, 1.5);
  AgentInputs in;
  in.odometry.p_m = start;
  {
    Agent agent = MakeAgent({"r2"}, o);
    auto out = agent.Step(in);
    ASSERT_TRUE(out.ok());
    EXPECT_FALSE(out->hover) << out->trace.reason;
    EXPECT_EQ(out->velocity_ratio, 1.0);
  }
  Agent agent = MakeAgent({"r2"}, o);
  // Something in the lower part of door d3: every way through passes within r_inf of it.
  in.cloud = CloudInput{start, BoxPoints(13.05, 13.15, 7.0, 7.15)};
  auto out = agent.Step(in);
  ASSERT_TRUE(out.ok());
  EXPECT_TRUE(out->hover);
  EXPECT_EQ(out->trace.mode, AgentMode::kHover);
  EXPECT_TRUE(out->trace.limits.hover);
  EXPECT_GE(out->trace.c_front, 5.0);
  EXPECT_EQ(out->velocity_ratio, 0.0);
  EXPECT_EQ(out->trace.reason.rfind("forward risk C_front = ", 0), 0u) << out->trace.reason;
  EXPECT_EQ(out->command.p_m, start);
  EXPECT_EQ(out->command.v_mps, Vec3::Zero());
}

TEST(AgentTest, MergesRegionStatesFromANeighbour) {
  AgentOptions o;
  o.region_state.policy = map::CompletionPolicy::kAny;
  Agent agent = MakeAgent({"r1", "r4"}, o, 0, 2);
  AgentInputs in;
  in.odometry.p_m = TaskPoint3("r3");
  auto out = agent.Step(in);
  ASSERT_TRUE(out.ok());
  EXPECT_EQ(out->trace.target_region, "r1");
  map::MissionState theirs = out->region_states;
  theirs.steps[0].visits[1] = 0.5;  // UAV 1 visited r1 at t = 0.5 s
  in.t_s = 1.0;
  in.messages.push_back(NeighbourMessage{1, Vec2(3.0, 7.0), theirs});
  out = agent.Step(in);
  ASSERT_TRUE(out.ok());
  EXPECT_TRUE(out->region_states_changed);
  EXPECT_TRUE(out->region_states.steps[0].completed);
  EXPECT_EQ(out->region_states.steps[0].completed_at_s, 0.5);
  EXPECT_EQ(out->trace.target_region, "r4");
  // The neighbour's position entered the dynamic layer as an occupied disc.
  const auto& occ = agent.dynamic_map().occupancy();
  EXPECT_NE(occ.at(occ.geometry().WorldToCell(Vec2(3.0, 7.0))), 0);

  // A state of another team size is a bad message.
  map::MissionState wrong = theirs;
  wrong.num_uavs = 3;
  in.t_s = 1.1;
  in.messages = {NeighbourMessage{1, std::nullopt, wrong}};
  EXPECT_EQ(agent.Step(in).status().code(), core::ErrorCode::kBadInput);
  in.messages = {NeighbourMessage{0, std::nullopt, std::nullopt}};
  EXPECT_EQ(agent.Step(in).status().message(),
            "inputs.messages[0].uav = 0: must be another UAV of the team [0, 2)");
}

TEST(AgentTest, CommLossWaitsAtMostMaxCommWait) {
  AgentOptions o;
  o.region_state.max_comm_wait_s = 3.0;
  Agent agent = MakeAgent({"r3", "r2"}, o, 0, 2);  // policy all: UAV 1 must visit r3 too
  const Vec3 start = TaskPoint3("r3");
  double first_move = -1.0;
  int waits = 0;
  for (int k = 0; k <= 60; ++k) {
    AgentInputs in;
    in.t_s = 0.1 * k;
    in.odometry.p_m = start;
    in.radio_up = false;
    auto out = agent.Step(in);
    ASSERT_TRUE(out.ok());
    if (out->trace.mode == AgentMode::kWaiting) {
      ++waits;
      EXPECT_EQ(out->trace.target_region, "r3");
      EXPECT_TRUE(out->hover);
      continue;
    }
    first_move = in.t_s;
    EXPECT_EQ(out->trace.comm, map::CommDecision::kContinue);
    EXPECT_EQ(out->trace.target_region, "r2");
    EXPECT_FALSE(out->region_states.steps[0].completed);  // skipped locally, not completed
    break;
  }
  EXPECT_GT(waits, 0);
  EXPECT_GE(first_move, 3.0 - 1e-9);
  EXPECT_LE(first_move, 3.0 + 0.1 + 1e-9);
}

TEST(AgentTest, SameInputsGiveIdenticalOutputs) {
  auto run = [] {
    Agent agent = MakeAgent({"r2", "r5"});
    return Fly(&agent, TaskPoint3("r3"), 0.1, 8.0, BoxPoints(14.8, 15.0, 6.9, 8.0));
  };
  const Flight a = run();
  const Flight b = run();
  ASSERT_EQ(a.outputs.size(), b.outputs.size());
  for (std::size_t i = 0; i < a.outputs.size(); ++i) {
    const AgentOutputs& x = a.outputs[i];
    const AgentOutputs& y = b.outputs[i];
    ASSERT_EQ(x.command.p_m, y.command.p_m) << i;
    ASSERT_EQ(x.command.v_mps, y.command.v_mps) << i;
    ASSERT_EQ(x.command.yaw_rad, y.command.yaw_rad) << i;
    ASSERT_EQ(x.guide_m, y.guide_m) << i;
    ASSERT_EQ(x.trajectory.coefficients(), y.trajectory.coefficients()) << i;
    ASSERT_EQ(x.trace.reason, y.trace.reason) << i;
    ASSERT_EQ(x.trace.astar_expansions, y.trace.astar_expansions) << i;
    ASSERT_EQ(x.trace.optimizer_iterations, y.trace.optimizer_iterations) << i;
  }
}

TEST(AgentTest, StartInAWallIsAnOutcomeWithAReason) {
  Agent agent = MakeAgent({"r1"});
  AgentInputs in;
  in.odometry.p_m = Vec3(5.0, 4.9, 1.5);  // in the wall between r1 and r4
  auto out = agent.Step(in);
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  EXPECT_TRUE(out->hover);
  EXPECT_EQ(out->trace.guide_termination, plan::GuideTermination::kStartBlocked);
  EXPECT_EQ(out->trace.reason,
            "start (5.00, 4.90) is in a wall or outside every region (cell (" +
                std::to_string(agent.plan_cost().geometry().WorldToCell(Vec2(5.0, 4.9)).x) +
                ", " +
                std::to_string(agent.plan_cost().geometry().WorldToCell(Vec2(5.0, 4.9)).y) +
                "))");
  EXPECT_TRUE(out->guide_m.empty());
  EXPECT_EQ(out->trajectory.num_pieces(), 0);
}

// A trajectory the safety check cannot sample within safety.max_samples is never published:
// the agent hovers and says why (before, the check's error failed the step).
TEST(AgentTest, TrajectoryTooLongToCheckIsAHoverWithAReason) {
  AgentOptions o;
  o.safety.max_samples = 150;  // a 3 m horizon at 2.5 cm needs 121: valid, but tight
  ASSERT_TRUE(o.Validate().ok());
  Agent agent = MakeAgent({"r1"}, o);
  AgentInputs in;
  in.odometry.p_m = TaskPoint3("r3");
  auto out = agent.Step(in);
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  EXPECT_TRUE(out->hover);
  EXPECT_EQ(out->trace.safety_verdict, plan::SafetyVerdict::kReject);
  EXPECT_EQ(out->trace.safety_action, plan::SafetyAction::kHover);
  EXPECT_EQ(out->trace.safety_samples, 0);
  EXPECT_NE(out->trace.reason.find("not checked: the trajectory ("), std::string::npos)
      << out->trace.reason;
  EXPECT_NE(out->trace.reason.find("needs more than max_samples = 150 samples"), std::string::npos)
      << out->trace.reason;
  EXPECT_EQ(out->trajectory.num_pieces(), 0);
}

TEST(AgentTest, UnreachableRegionIsAnOutcomeWithAReason) {
  // r6's only door (d5, x 16.05..16.95 at y = 4.9) blocked by a sensed obstacle.
  Agent agent = MakeAgent({"r6"});
  const Vec3 start = TaskPoint3("r3");
  AgentInputs in;
  in.odometry.p_m = start;
  in.cloud = CloudInput{start, BoxPoints(15.9, 17.1, 4.85, 4.95)};
  auto out = agent.Step(in);
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  EXPECT_TRUE(out->hover);
  EXPECT_EQ(out->trace.guide_termination, plan::GuideTermination::kUnreachable);
  EXPECT_EQ(out->trace.reason.rfind("region r6 unreachable from (16.48, 7.42): ", 0), 0u)
      << out->trace.reason;
}

TEST(AgentTest, BadInputsAreRefused) {
  Agent agent = MakeAgent({"r1"});
  AgentInputs in;
  in.odometry.p_m = TaskPoint3("r3");
  in.t_s = 1.0;
  ASSERT_TRUE(agent.Step(in).ok());
  in.t_s = 0.5;
  EXPECT_EQ(agent.Step(in).status().message(),
            "inputs.t_s = 0.5: goes back in time (last step at 1)");
  in.t_s = 2.0;
  in.odometry.v_mps.x() = std::nan("");
  EXPECT_EQ(agent.Step(in).status().message(), "inputs.odometry: must be finite");
  // Finite but past any UAV (a corrupted log): refused, and the agent stays usable. Before,
  // a position of 1e300 reached the distance field as NaN and failed an internal check.
  const std::string beyond =
      "inputs.odometry: beyond the bounds of a UAV's state (|x|, |y|, |z| and |yaw| <= 1e6, "
      "speeds <= 1e3 m/s, accelerations <= 1e4 m/s^2 per axis)";
  in.odometry.v_mps = Vec3::Zero();
  in.odometry.p_m.x() = 1e300;
  EXPECT_EQ(agent.Step(in).status().message(), beyond);
  in.odometry.p_m = TaskPoint3("r3");
  in.odometry.v_mps.y() = 2e3;
  EXPECT_EQ(agent.Step(in).status().message(), beyond);
  in.odometry.v_mps = Vec3::Zero();
  in.odometry.a_mps2.z() = -1e5;
  EXPECT_EQ(agent.Step(in).status().message(), beyond);
  in.odometry.a_mps2 = Vec3::Zero();
  in.t_s = 1e300;
  EXPECT_EQ(agent.Step(in).status().message(),
            "inputs.t_s = 1e+300: must be finite, at most 1e9 s in magnitude");
  in.t_s = 2.0;
  in.cloud = CloudInput{Vec3(0.0, 0.0, 1e7), {}};
  EXPECT_EQ(agent.Step(in).status().message(),
            "inputs.cloud.origin_m: must be finite, within 1e6 m per axis");
  in.cloud.reset();
  NeighbourMessage far;
  far.uav = 1;
  far.position_m = Vec2(1e300, 0.0);
  AgentInputs with_far = in;
  with_far.messages = {far};
  Agent team = MakeAgent({"r1"}, {}, 0, 2);
  EXPECT_EQ(team.Step(with_far).status().message(),
            "inputs.messages[0].position_m: must be finite, within 1e6 m per axis");
  auto ok = agent.Step(in);
  ASSERT_TRUE(ok.ok()) << ok.status().ToString();
  EXPECT_TRUE(ok->command.p_m.allFinite());
}

}  // namespace
}  // namespace sketchnav::agent
