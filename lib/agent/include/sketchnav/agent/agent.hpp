#pragma once
/// @file
/// One UAV's navigation stack wired together (docs/method.md secs. 2-6):
/// `Agent::Step(inputs at time t) -> outputs`. Per step:
///   1. dynamic layer from the point cloud (and neighbour positions when the radio works), the
///      local 3D map from the same cloud;
///   2. region states: merge received states, the visit rule and completion policy, comm-loss wait;
///   3. the goal of the active (target) region;
///   4. C_plan over the cells the map update touched;
///   5. replanning decision (first plan / new data near the guide / trajectory unsafe / goal
///      changed / period elapsed); when replanning: guide by A* + pruning + smoothing, forward
///      risk -> adaptive velocity limits, hover condition, local guide segment lifted to flight
///      height -> optimised MINCO trajectory, safety check (reject -> replan or hover);
///   6. the command sampled at t.
/// No I/O, no clock of its own (time comes only from the inputs), no randomness: the same
/// sequence of inputs gives the same outputs, bit for bit. Everything is in the world frame
/// (metres, seconds, radians; REP 103), placed from the sketch by `T_world_sketch`.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"
#include "sketchnav/map/dynamic_update.hpp"
#include "sketchnav/map/inflation.hpp"
#include "sketchnav/map/local_map3d.hpp"
#include "sketchnav/map/plan_cost.hpp"
#include "sketchnav/map/region_state.hpp"
#include "sketchnav/map/structural_layer.hpp"
#include "sketchnav/plan/astar.hpp"
#include "sketchnav/plan/goal.hpp"
#include "sketchnav/plan/guide.hpp"
#include "sketchnav/plan/minco.hpp"
#include "sketchnav/plan/optimizer.hpp"
#include "sketchnav/plan/pipeline.hpp"
#include "sketchnav/plan/safety.hpp"
#include "sketchnav/plan/velocity.hpp"

namespace sketchnav::agent {

/// The most pieces a local trajectory may have (AgentOptions::Validate checks horizon_m /
/// waypoint_spacing_m against it): 1000, a 500 m horizon at the default 0.5 m spacing. One
/// optimisation costs O(pieces) per iteration.
inline constexpr double kMaxLocalPieces = 1000;

/// Every parameter of one UAV's stack: the components' option structs (their defaults and ranges
/// are documented with each struct) and the agent's own. Defaults that differ from a component's
/// own default are set here and say why. Loaded from the `agent:` section of a mission YAML by
/// LoadAgentOptions (formats/mission.md).
struct AgentOptions {
  /// Static structural layer (resolution, margin, region-kind costs).
  map::StructuralLayerOptions structural;
  /// Dynamic layer: inflation (beta, alpha, r_ins, r_inf), trend (k_d, k_t, W). Its r_ins_m is
  /// also the inscribed radius of the walls' inflation (wall_* below).
  map::DynamicLayerOptions dynamic_layer;
  /// Cloud -> dynamic layer (height band, range, ray-cast clearing, decay, neighbour discs).
  /// `flight_height_m` is not read: the agent uses its floor's world flight height
  /// (Floor::elevation_m + Floor::flight_height_m).
  map::DynamicUpdateOptions dynamic_update;
  /// Local 3D voxel map with distance field (trajectory costs and the safety check), rebuilt
  /// from each cloud (the latest scan; the 2D dynamic layer keeps the memory). Default
  /// 64 x 64 x 16 voxels of 0.1 m (6.4 m x 6.4 m x 1.6 m, smaller than LocalMap3DOptions' 8 m x
  /// 4 m: its distance field is recomputed for every cloud, a third of a replanning cycle at the
  /// larger size, and the local trajectory spans horizon_m = 3 m at a near-constant height).
  map::LocalMap3DOptions local_map = [] {
    map::LocalMap3DOptions o;
    o.size_xy = 64;
    o.size_z = 16;
    return o;
  }();
  /// Planning cost weights (w_s, w_d, c_n, C_lethal).
  map::PlanCostOptions plan_cost;
  /// Region-state layer (policy, visit rule, visit radius, dwell, max_comm_wait).
  map::RegionStateOptions region_state;
  /// Goal selection (task-point search radius).
  plan::GoalOptions goal;
  /// Weighted A*. Default eps = 1.5 (AStarOptions' default is 1): a guide at most 1.5 x the
  /// optimal cost for a fraction of the expansions, which keeps the replanning cycle in budget.
  plan::AStarOptions astar = [] {
    plan::AStarOptions o;
    o.eps = 1.5;
    return o;
  }();
  /// Line-of-sight pruning of the A* path.
  plan::PruneOptions prune;
  /// Smoothing of the pruned guide (plan::PlanGuide keeps the portal crossings). Default 30
  /// sweeps (SmoothOptions' default is 100): the guide is a reference for the optimiser, which
  /// smooths again.
  plan::SmoothOptions smooth = [] {
    plan::SmoothOptions o;
    o.iterations = 30;
    return o;
  }();
  /// Adaptive velocity limits (C_s, C_stop, gamma_min, nominal and floor limits, look-ahead).
  plan::VelocityOptions velocity;
  /// Trajectory optimiser weights. `v_max_mps`, `a_max_mps2` and `initial_speed_mps` are not
  /// read: the adapted limits of `velocity` are used (plan::PlanTrajectory). Defaults differ from
  /// OptimizerOptions' in max_iterations 30 (200) and samples_per_piece 8 (16): the trajectory is
  /// re-optimised every replan_period_s from the last one's state, and the safety check samples
  /// it every 2.5 cm anyway; on six-rooms this halves the cycle's optimisation time and the
  /// mission takes 39 s instead of 37.5 s (tests/bench/agent_bench.cpp, agent_test).
  plan::OptimizerOptions optimizer = [] {
    plan::OptimizerOptions o;
    o.max_iterations = 30;
    o.samples_per_piece = 8;
    return o;
  }();
  /// Safety check (emergency clearance, sampling). `velocity` is not read: the agent's
  /// `velocity` thresholds decide replan vs hover.
  plan::SafetyOptions safety;

  /// Inflation of the structural layer's walls, computed once (nav2's inflation layer over the
  /// static map): a cell whose distance to the nearest wall cell's edge is below
  /// dynamic_layer.r_ins_m is lethal (the UAV does not fit); up to wall_r_inf_m it costs
  /// wall_beta * exp(-wall_alpha * (d - r_ins)). wall_beta >= 0, default 20: a tenth of the
  /// dynamic layer's beta, so that a door costs a few metres of free flight, not fifty (with 200
  /// A* floods every room before it accepts a door). wall_alpha >= 0, 1/m, default 5.
  /// wall_r_inf_m >= dynamic_layer.r_ins_m, metres, default 1.0.
  double wall_beta = 20.0;
  double wall_alpha = 5.0;
  double wall_r_inf_m = 1.0;

  /// Time between two replans of the local trajectory when nothing else triggers one, seconds;
  /// > 0. Default 0.2 s.
  double replan_period_s = 0.2;
  /// Time between two A* guide replans when nothing else triggers one, seconds; >= 0. A replan
  /// in between re-optimises the local trajectory on the current guide (as EGO-Planner does).
  /// A changed goal, new data on the guide ahead, a hover or a rejected trajectory always
  /// replan the guide. 0 replans the guide at every replan. Default 1 s.
  double guide_period_s = 1.0;
  /// Length of the local guide segment optimised per replan, from the guide point nearest the
  /// planning start, metres; > 0. Default 3 m (about two seconds at the nominal 1.5 m/s).
  /// A trajectory over it must be one the safety check can sample: horizon_m /
  /// safety.max_space_step_m and horizon_m / velocity.v_max_mps / safety.max_time_step_s below
  /// safety.max_samples.
  double horizon_m = 3.0;
  /// Spacing of the reference points q_ref_k on the local segment (one MINCO joint each; see
  /// plan::TrajectoryOptions), metres; > 0 and at least horizon_m / kMaxLocalPieces. Default
  /// 0.5 m.
  double waypoint_spacing_m = 0.5;
  /// The planning start comes from the active trajectory while the measured position is within
  /// this distance of it, else from the measured state (docs/method.md sec. 6), metres; >= 0.
  /// Default 0.3 m.
  double max_tracking_error_m = 0.3;
  /// A dynamic-map change is "new data" (a replan of the guide) when its cost window comes
  /// within new_data_margin_m of the guide ahead (metres; >= 0; default 0.5 m) and on the new
  /// C_plan the guide ahead is blocked or its mean cost per metre rose by more than
  /// new_data_cost_increase times its value when it was planned (>= 0; default 0.25). Without
  /// the second rule every LiDAR frame (which re-marks and re-clears cells) would replan.
  double new_data_margin_m = 0.5;
  double new_data_cost_increase = 0.25;
  /// Neighbour positions older than this are dropped from the dynamic layer, seconds; > 0.
  /// Default 1 s.
  double neighbour_timeout_s = 1.0;
  /// Hover rule: once hovering, stay at least this long before flying on, seconds; >= 0.
  /// Default 0.5 s (the forward risk must stay below C_stop for a moment, not flicker).
  double hover_min_s = 0.5;
  /// Below this speed the commanded yaw holds, m/s; >= 0. Default 0.1 m/s.
  double yaw_min_speed_mps = 0.1;

  /// Ok, or the first violated rule as "<section>.<field> = <value>: <rule>" (e.g.
  /// "astar.eps = 0.5: must be >= 1", "velocity.c_stop = 50: must be > c_s (60)") or, for the
  /// agent's own fields, "<field> = <value>: <rule>". Also checks that every component uses the
  /// same C_lethal as plan_cost.
  core::Status Validate() const;
};

/// Reads an `agent:` mapping (a YAML node) into options: every key optional, defaults as above;
/// unknown keys, wrong types and out-of-range values are BadInput naming the key's path (`path`
/// is the node's own, e.g. "mission.yaml: agent"). The result is validated.
core::Result<AgentOptions> LoadAgentOptions(const YAML::Node& node,
                                            const std::string& path = "agent");
/// Reads the `agent:` section of the mission YAML file at `file` (the default options if the
/// file has none). Other top-level keys belong to the mission reader and are not checked here.
/// Errors name the file.
core::Result<AgentOptions> LoadAgentOptionsFile(const std::string& file);

/// What the UAV is to do: its place in the team and the mission sequence.
struct AgentMission {
  /// This UAV's id, in [0, num_uavs).
  int uav = 0;
  /// Team size, >= 1.
  int num_uavs = 1;
  /// Floor the UAV flies on (a Floor id of the graph); "" = the graph's first floor.
  std::string floor;
  /// Mission sequence G = (g1..gM) of region ids on that floor; non-empty.
  std::vector<std::string> sequence;
};

/// Measured state of the UAV, world frame.
struct Odometry {
  core::Vec3 p_m = core::Vec3::Zero();
  core::Vec3 v_mps = core::Vec3::Zero();
  core::Vec3 a_mps2 = core::Vec3::Zero();
  /// Heading about +z, radians.
  double yaw_rad = 0.0;
};

/// One point cloud, world frame.
struct CloudInput {
  /// Sensor origin, metres (ray casting clears from here).
  core::Vec3 origin_m = core::Vec3::Zero();
  /// Points, metres. Non-finite points are ignored.
  std::vector<Eigen::Vector3d> points_m;
};

/// One message received from a neighbour over the radio.
struct NeighbourMessage {
  /// Sender's UAV id, in [0, num_uavs), not this UAV's.
  int uav = 0;
  /// Its position (x, y), world frame, metres, if it sent one.
  std::optional<core::Vec2> position_m;
  /// Its region states, if it sent them.
  std::optional<map::MissionState> mission_state;
};

/// Bounds of AgentInputs past any UAV's data (finite values beyond them would overflow the
/// trajectory arithmetic); Agent::Step refuses inputs outside them (BadInput). Positions and
/// yaw as the cloud readers bound coordinates (1e6 m).
inline constexpr double kMaxInputTimeS = 1e9;      ///< |t_s|: 31 years
inline constexpr double kMaxInputPositionM = 1e6;  ///< per axis: odometry, cloud origin, messages
inline constexpr double kMaxInputSpeedMps = 1e3;   ///< per axis
inline constexpr double kMaxInputAccelerationMps2 = 1e4;  ///< per axis

/// Everything the agent gets at one step.
struct AgentInputs {
  /// Mission time, seconds; |t_s| <= kMaxInputTimeS, never decreasing from step to step.
  double t_s = 0.0;
  /// Measured state; finite, within the kMaxInput* bounds.
  Odometry odometry;
  /// The latest point cloud, if a new one arrived since the last step.
  std::optional<CloudInput> cloud;
  /// Messages received since the last step (ignored while the radio is down).
  std::vector<NeighbourMessage> messages;
  /// Whether the radio works now.
  bool radio_up = true;
};

/// Why a replan happened (several may hold at once).
enum class ReplanReason {
  kFirstPlan,          ///< No trajectory yet (first step, or after a hover).
  kNewData,            ///< The dynamic map changed near the guide ahead.
  kTrajectoryUnsafe,   ///< The active trajectory failed the safety check on the new map.
  kGoalChanged,        ///< The target step or goal kind changed.
  kPeriodElapsed,      ///< replan_period_s since the last replan.
};
/// "first_plan", "new_data", "trajectory_unsafe", "goal_changed", "period_elapsed".
const char* ToString(ReplanReason reason);

/// What the agent is doing after a step.
enum class AgentMode {
  kFlying,   ///< Tracking a published trajectory.
  kHover,    ///< Holding position: forward risk >= C_stop, no safe trajectory, no guide, ...
  kWaiting,  ///< Holding at the visited target: waiting for the team (comm-loss rule).
  kDone,     ///< Mission complete (for this UAV): holding position.
};
/// "flying", "hover", "waiting", "done".
const char* ToString(AgentMode mode);

/// The command at t, world frame.
struct Command {
  core::Vec3 p_m = core::Vec3::Zero();
  core::Vec3 v_mps = core::Vec3::Zero();
  core::Vec3 a_mps2 = core::Vec3::Zero();
  double yaw_rad = 0.0;
};

/// Why the agent did what it did at one step.
struct AgentTrace {
  AgentMode mode = AgentMode::kHover;
  /// One sentence: the decision and its cause (e.g. the hover reason, the A* failure).
  std::string reason;
  /// Whether this step replanned, and why.
  bool replanned = false;
  std::vector<ReplanReason> replan_reasons;
  /// Target step index (mission_state steps) and its region ("" when done).
  int target_step = 0;
  std::string target_region;
  /// Region containing the UAV ("" when in none, e.g. in a door).
  std::string current_region;
  /// The comm-loss rule's decision this step.
  map::CommDecision comm = map::CommDecision::kNotBlocked;
  /// Goal of the active region: kind (entrance when outside it, task inside) and point.
  plan::GoalKind goal_kind = plan::GoalKind::kTask;
  core::Vec2 goal_m = core::Vec2::Zero();
  /// Map update of this step.
  map::DynamicUpdateStats map_update;
  /// Whether the guide was replanned (A*) this step, how that ended, and the search statistics.
  bool guide_replanned = false;
  plan::GuideTermination guide_termination = plan::GuideTermination::kFound;
  std::int64_t astar_expansions = 0;
  double astar_cost = 0.0;
  /// Forward risk on the guide and the resulting limits.
  double c_front = 0.0;
  plan::VelocityLimits limits;
  /// The last optimisation (meaningful when an optimisation ran this step).
  bool optimized = false;
  plan::OptimizerTermination optimizer_termination = plan::OptimizerTermination::kFailure;
  int optimizer_iterations = 0;
  int optimizer_evaluations = 0;
  plan::TermCosts optimizer_costs;
  /// The last safety check (of the new trajectory, or of the active one on new data).
  bool safety_checked = false;
  plan::SafetyVerdict safety_verdict = plan::SafetyVerdict::kAccept;
  plan::SafetyAction safety_action = plan::SafetyAction::kPublish;
  double min_clearance_m = 0.0;
  /// Distance-field samples the safety checks of this step took.
  std::int64_t safety_samples = 0;
};

/// What the agent publishes after one step.
struct AgentOutputs {
  /// The 2D guide P_2D from the UAV to the goal, world frame, metres (empty when none).
  std::vector<core::Vec2> guide_m;
  /// The local reference q_ref_k (the lifted local guide segment), metres.
  std::vector<core::Vec3> reference_m;
  /// The active trajectory (empty: 0 pieces, when hovering) and its start time, seconds.
  plan::MincoS3 trajectory;
  double trajectory_t0_s = 0.0;
  /// The command at t.
  Command command;
  /// The velocity ratio gamma (docs/method.md sec. 5): 1 nominal, 0 hovering.
  double velocity_ratio = 1.0;
  /// Hover flag: true when the mode is not kFlying.
  bool hover = false;
  /// Region states to send to the team (the tracker's shared state), and whether they changed
  /// this step.
  map::MissionState region_states;
  bool region_states_changed = false;
  /// True when every step of the mission is completed or skipped by this UAV.
  bool mission_done = false;
  AgentTrace trace;
};

/// One UAV's stack. Deterministic; not thread-safe (one Agent per thread).
class Agent {
 public:
  /// Builds the static layers of `mission.floor` of `graph` placed by `T_world_sketch`, the
  /// dynamic layer, the local map and the region-state tracker. BadInput for invalid options, an
  /// unknown floor, a sequence that is empty or names a region not on that floor, or a uav id out
  /// of range.
  static core::Result<Agent> Create(const graph::RegionGraph& graph,
                                    const core::Pose2& T_world_sketch, const AgentMission& mission,
                                    const AgentOptions& options);

  Agent(Agent&&) noexcept;
  Agent& operator=(Agent&&) noexcept;
  ~Agent();

  /// One cycle at inputs.t_s (see the file comment). BadInput for non-finite inputs, time going
  /// back, or a malformed message (sender out of range, a mission state of another team or
  /// sequence). A start in a wall, an unreachable region, an empty guide or an unsafe trajectory
  /// are not errors: the outputs hover and trace.reason says why.
  core::Result<AgentOutputs> Step(const AgentInputs& inputs);

  /// World flight height of the floor, metres.
  double flight_height_m() const;
  /// C_struct with the walls' inflation (what the planning cost uses), world frame.
  const map::CostGrid& structural_cost() const;
  /// The planning cost C_plan after the last step.
  const map::CostGrid& plan_cost() const;
  /// The dynamic map (occupancy and layer).
  const map::DynamicMapUpdater& dynamic_map() const;
  /// The region-state tracker.
  const map::RegionStateTracker& tracker() const;

 private:
  struct State;
  explicit Agent(std::unique_ptr<State> state);
  std::unique_ptr<State> s_;
};

}  // namespace sketchnav::agent
