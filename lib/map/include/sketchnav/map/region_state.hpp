#pragma once
/// @file
/// The region-state layer of docs/method.md sec. 3: every step of the mission sequence G = (g1..gM)
/// is unvisited, active or completed; a step completes when enough UAVs (the completion policy)
/// have visited its region (the visit rule) while it was their target; then the next step becomes
/// active. UAVs exchange MissionState (JSON over the radio) and merge what they receive
/// monotonically: visits only accumulate and a completed step never goes back. Without the radio a
/// UAV waits at most max_comm_wait_s for news, then continues on its local state.
///
/// State is kept per step, not per region, so a patrol may list a region more than once.
/// Time is the mission clock in seconds (the mission starts at t = 0); positions are in the frame
/// of the task points (the graph frame, or the world frame if the caller transformed them).
/// Deterministic: ordered containers only.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/json_util.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"

namespace sketchnav::map {

/// State of one mission step (docs/method.md sec. 3).
enum class RegionStatus { kUnvisited, kActive, kCompleted };
/// How many UAVs must visit a step: every UAV (the default for patrol), any one, or k of n.
enum class CompletionPolicy { kAll, kAny, kKOfN };
/// What counts as a visit: within visit_radius_m of the task point, or inside the region for
/// dwell_s without leaving.
enum class VisitRule { kRadius, kDwell };

/// "unvisited" / "active" / "completed"; "all" / "any" / "k_of_n"; "radius" / "dwell".
const char* ToString(RegionStatus s);
const char* ToString(CompletionPolicy p);
const char* ToString(VisitRule r);
/// Inverse of ToString; nullopt if unknown.
std::optional<CompletionPolicy> ParseCompletionPolicy(const std::string& s);
std::optional<VisitRule> ParseVisitRule(const std::string& s);

/// Parameters of the region-state layer.
struct RegionStateOptions {
  /// Completion policy. Default kAll.
  CompletionPolicy policy = CompletionPolicy::kAll;
  /// Visits needed under kKOfN; >= 1 (and <= the team size, checked by the tracker). Default 1.
  int k = 1;
  /// Visit rule. Default kRadius.
  VisitRule visit_rule = VisitRule::kRadius;
  /// Radius around the task point that counts as a visit (kRadius), metres; > 0. Default 0.5 m.
  double visit_radius_m = 0.5;
  /// Time inside the region that counts as a visit (kDwell), seconds; >= 0. Default 2 s.
  double dwell_s = 2.0;
  /// Longest wait for the radio before continuing on local state, seconds; >= 0. Default 5 s.
  double max_comm_wait_s = 5.0;

  /// Ok, or the first violated rule: "<field> = <value>: <rule>".
  core::Status Validate() const;
};

/// The shared, mergeable part of one step.
struct MissionStep {
  /// Region id of the step (g_k).
  std::string region;
  /// First visit time of each UAV that visited the step while it was its target, seconds.
  std::map<int, double> visits;
  /// True once the policy was met (by anyone's knowledge); never goes back.
  bool completed = false;
  /// Earliest known completion time, seconds; meaningful only when completed.
  double completed_at_s = 0.0;

  friend bool operator==(const MissionStep& a, const MissionStep& b) {
    return a.region == b.region && a.visits == b.visits && a.completed == b.completed &&
           (!a.completed || a.completed_at_s == b.completed_at_s);
  }
};

/// The shared mission state: what UAVs send each other.
struct MissionState {
  /// Team size n (UAV ids 0..n-1).
  int num_uavs = 1;
  /// One entry per step of the sequence, in mission order.
  std::vector<MissionStep> steps;

  /// Index of the active step: the first not completed; steps.size() when the mission is done.
  int ActiveStep() const;
  /// docs/method.md sec. 3: completed, active (the first not completed), else unvisited.
  RegionStatus StepStatus(int step) const;
  /// Status of a region: active if one of its steps is active, completed if all its steps are,
  /// else unvisited; nullopt if the region is not in the sequence.
  std::optional<RegionStatus> StatusOf(const std::string& region) const;
  bool Done() const { return ActiveStep() == static_cast<int>(steps.size()); }

  /// Monotone merge of `other` (same team size and sequence, else BadInput): visits united (a
  /// UAV's earliest time kept), completed OR'd, completed_at_s the minimum; then steps whose
  /// united visits meet `policy` complete (at the time the policy was met). Commutative,
  /// associative and idempotent on states the tracker produces.
  core::Status Merge(const MissionState& other, const RegionStateOptions& options);

  /// Deterministic JSON: {"num_uavs", "steps": [{"region", "visits": [{"uav", "t_s"}],
  /// "completed", "completed_at_s" (only when completed)}]}.
  core::Json ToJson() const;
  /// Inverse of ToJson, strict (unknown keys, bad types, uav ids out of range are BadInput naming
  /// the path).
  static core::Result<MissionState> FromJson(const core::Json& j,
                                             const std::string& path = "mission_state");

  friend bool operator==(const MissionState& a, const MissionState& b) {
    return a.num_uavs == b.num_uavs && a.steps == b.steps;
  }
};

/// When the visits of a step meet the policy: the latest visit (all), the earliest (any), the
/// k-th earliest (k_of_n); nullopt while not met.
std::optional<double> PolicyMetAt(const MissionStep& step, int num_uavs,
                                  const RegionStateOptions& options);

/// The comm-loss rule (docs/method.md sec. 3): wait while the last message is less than
/// max_comm_wait_s old.
bool ShouldWaitForRadio(double since_last_message_s, const RegionStateOptions& options);

/// What a UAV blocked on a step others must still visit should do.
enum class CommDecision {
  kNotBlocked,  ///< It has not visited its target step yet (or the mission is done): fly on.
  kWait,        ///< It visited, the step is not complete, the radio was heard recently: wait.
  kContinue,    ///< The wait expired: the step was skipped for this UAV, fly to the next one.
};

/// One UAV's view of the mission: the shared MissionState plus its local visit timers and the
/// steps it skipped after a comm-loss timeout (local only, never sent).
class RegionStateTracker {
 public:
  /// `sequence` of region ids (non-empty), `task_points` one per step, team of `num_uavs`
  /// (>= 1, >= options.k under kKOfN). BadInput naming the rule otherwise.
  static core::Result<RegionStateTracker> Create(const std::vector<std::string>& sequence,
                                                 const std::vector<core::Vec2>& task_points,
                                                 int num_uavs, const RegionStateOptions& options);
  /// As Create, task points from `graph` (every id must be a region of the graph).
  static core::Result<RegionStateTracker> FromGraph(const graph::RegionGraph& graph,
                                                    const std::vector<std::string>& sequence,
                                                    int num_uavs,
                                                    const RegionStateOptions& options);

  /// UAV `uav` is at `position_m`, inside region `region` ("" when in none), at time t_s. If that
  /// is a visit of its target step (the visit rule), records it and completes the step when the
  /// policy is met, which makes the next step active. Returns whether the shared state changed.
  /// BadInput for a uav id out of range or a non-finite time.
  core::Result<bool> Update(int uav, const core::Vec2& position_m, const std::string& region,
                            double t_s);

  /// Merges a received state (MissionState::Merge) and notes t_received_s as the last time the
  /// radio was heard.
  core::Status Merge(const MissionState& received, double t_received_s);

  /// The comm-loss rule for `uav` at t_s (see CommDecision). On kContinue the target step is
  /// marked skipped for this UAV, so TargetStep(uav) moves on; the shared state does not change.
  CommDecision ResolveCommWait(int uav, double t_s);

  /// The step `uav` flies to: the first step neither completed nor skipped by it locally;
  /// steps().size() when none is left. Precondition: 0 <= uav < num_uavs (checked).
  int TargetStep(int uav) const;
  /// The task point of `step`.
  const core::Vec2& TaskPoint(int step) const { return task_points_.at(static_cast<size_t>(step)); }

  const MissionState& state() const { return state_; }
  const RegionStateOptions& options() const { return options_; }
  double last_message_s() const { return last_message_s_; }

 private:
  RegionStateTracker(MissionState state, std::vector<core::Vec2> task_points,
                     const RegionStateOptions& options);
  void Complete(MissionStep* step) const;

  RegionStateOptions options_;
  MissionState state_;
  std::vector<core::Vec2> task_points_;
  std::vector<int> dwell_step_;             // per UAV: step its dwell timer runs for, -1 none
  std::vector<double> dwell_start_s_;       // per UAV
  std::vector<std::vector<bool>> skipped_;  // per UAV, per step
  double last_message_s_ = 0.0;
};

}  // namespace sketchnav::map
