#include "sketchnav/map/region_state.hpp"

#include <algorithm>
#include <cmath>

#include "sketchnav/core/internal/option_format.hpp"

namespace sketchnav::map {

using core::internal::FieldMessage;

const char* ToString(RegionStatus s) {
  switch (s) {
    case RegionStatus::kUnvisited:
      return "unvisited";
    case RegionStatus::kActive:
      return "active";
    case RegionStatus::kCompleted:
      return "completed";
  }
  return "?";
}

const char* ToString(CompletionPolicy p) {
  switch (p) {
    case CompletionPolicy::kAll:
      return "all";
    case CompletionPolicy::kAny:
      return "any";
    case CompletionPolicy::kKOfN:
      return "k_of_n";
  }
  return "?";
}

const char* ToString(VisitRule r) { return r == VisitRule::kRadius ? "radius" : "dwell"; }

std::optional<CompletionPolicy> ParseCompletionPolicy(const std::string& s) {
  if (s == "all") return CompletionPolicy::kAll;
  if (s == "any") return CompletionPolicy::kAny;
  if (s == "k_of_n") return CompletionPolicy::kKOfN;
  return std::nullopt;
}

std::optional<VisitRule> ParseVisitRule(const std::string& s) {
  if (s == "radius") return VisitRule::kRadius;
  if (s == "dwell") return VisitRule::kDwell;
  return std::nullopt;
}

core::Status RegionStateOptions::Validate() const {
  if (k < 1) return core::BadInput(FieldMessage("k", k, "must be >= 1"));
  if (!(visit_radius_m > 0.0) || !std::isfinite(visit_radius_m)) {
    return core::BadInput(FieldMessage("visit_radius_m", visit_radius_m, "must be > 0 and finite"));
  }
  if (!(dwell_s >= 0.0) || !std::isfinite(dwell_s)) {
    return core::BadInput(FieldMessage("dwell_s", dwell_s, "must be >= 0 and finite"));
  }
  if (!(max_comm_wait_s >= 0.0) || !std::isfinite(max_comm_wait_s)) {
    return core::BadInput(
        FieldMessage("max_comm_wait_s", max_comm_wait_s, "must be >= 0 and finite"));
  }
  return core::Status::Ok();
}

std::optional<double> PolicyMetAt(const MissionStep& step, int num_uavs,
                                  const RegionStateOptions& options) {
  int needed = 1;
  switch (options.policy) {
    case CompletionPolicy::kAll:
      needed = num_uavs;
      break;
    case CompletionPolicy::kAny:
      needed = 1;
      break;
    case CompletionPolicy::kKOfN:
      needed = options.k;
      break;
  }
  if (static_cast<int>(step.visits.size()) < needed || needed < 1) return std::nullopt;
  std::vector<double> times;
  for (const auto& [uav, t] : step.visits) times.push_back(t);
  std::sort(times.begin(), times.end());
  return times[static_cast<std::size_t>(needed - 1)];  // the needed-th earliest visit
}

bool ShouldWaitForRadio(double since_last_message_s, const RegionStateOptions& options) {
  // docs/method.md sec. 3: wait at most max_comm_wait for the radio.
  return since_last_message_s < options.max_comm_wait_s;
}

// ---- MissionState ----

int MissionState::ActiveStep() const {
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (!steps[k].completed) return static_cast<int>(k);
  }
  return static_cast<int>(steps.size());
}

RegionStatus MissionState::StepStatus(int step) const {
  SKETCHNAV_CHECK(step >= 0 && step < static_cast<int>(steps.size()));
  if (steps[static_cast<std::size_t>(step)].completed) return RegionStatus::kCompleted;
  return step == ActiveStep() ? RegionStatus::kActive : RegionStatus::kUnvisited;
}

std::optional<RegionStatus> MissionState::StatusOf(const std::string& region) const {
  bool found = false;
  bool all_completed = true;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (steps[k].region != region) continue;
    found = true;
    const RegionStatus s = StepStatus(static_cast<int>(k));
    if (s == RegionStatus::kActive) return s;
    all_completed = all_completed && s == RegionStatus::kCompleted;
  }
  if (!found) return std::nullopt;
  return all_completed ? RegionStatus::kCompleted : RegionStatus::kUnvisited;
}

core::Status MissionState::Merge(const MissionState& other, const RegionStateOptions& options) {
  if (other.num_uavs != num_uavs) {
    return core::BadInput("received mission state: num_uavs = " + std::to_string(other.num_uavs) +
                          ": must equal ours (" + std::to_string(num_uavs) + ")");
  }
  bool same = other.steps.size() == steps.size();
  for (std::size_t k = 0; same && k < steps.size(); ++k) {
    same = other.steps[k].region == steps[k].region;
  }
  if (!same) return core::BadInput("received mission state: its sequence differs from ours");
  for (std::size_t k = 0; k < steps.size(); ++k) {
    MissionStep& s = steps[k];
    const MissionStep& o = other.steps[k];
    for (const auto& [uav, t] : o.visits) {
      auto it = s.visits.find(uav);
      if (it == s.visits.end()) {
        s.visits.emplace(uav, t);
      } else {
        it->second = std::min(it->second, t);
      }
    }
    if (o.completed) {
      s.completed_at_s =
          s.completed ? std::min(s.completed_at_s, o.completed_at_s) : o.completed_at_s;
      s.completed = true;
    }
    if (!s.completed) {
      const std::optional<double> met = PolicyMetAt(s, num_uavs, options);
      if (met) {
        s.completed = true;
        s.completed_at_s = *met;
      }
    }
  }
  return core::Status::Ok();
}

core::Json MissionState::ToJson() const {
  core::Json j = core::Json::object();
  j["num_uavs"] = num_uavs;
  core::Json arr = core::Json::array();
  for (const MissionStep& s : steps) {
    core::Json js = core::Json::object();
    js["region"] = s.region;
    core::Json visits = core::Json::array();
    for (const auto& [uav, t] : s.visits) {
      core::Json v = core::Json::object();
      v["uav"] = uav;
      v["t_s"] = t;
      visits.push_back(std::move(v));
    }
    js["visits"] = std::move(visits);
    js["completed"] = s.completed;
    if (s.completed) js["completed_at_s"] = s.completed_at_s;
    arr.push_back(std::move(js));
  }
  j["steps"] = std::move(arr);
  return j;
}

core::Result<MissionState> MissionState::FromJson(const core::Json& j, const std::string& path) {
  SKETCHNAV_ASSIGN_OR_RETURN(core::JsonObject o, core::JsonObject::Make(j, path));
  MissionState st;
  SKETCHNAV_ASSIGN_OR_RETURN(const int64_t n, o.Integer("num_uavs"));
  if (n < 1 || n > 1000000) return core::BadInput(o.PathOf("num_uavs") + ": must be >= 1");
  st.num_uavs = static_cast<int>(n);
  SKETCHNAV_ASSIGN_OR_RETURN(const core::Json* steps, o.Get("steps"));
  if (!steps->is_array()) return core::BadInput(o.PathOf("steps") + ": expected an array");
  for (std::size_t k = 0; k < steps->size(); ++k) {
    const std::string sp = o.PathOf("steps") + "[" + std::to_string(k) + "]";
    SKETCHNAV_ASSIGN_OR_RETURN(core::JsonObject so, core::JsonObject::Make((*steps)[k], sp));
    MissionStep s;
    SKETCHNAV_ASSIGN_OR_RETURN(s.region, so.String("region"));
    SKETCHNAV_ASSIGN_OR_RETURN(s.completed, so.Bool("completed", false));
    if (s.completed) {
      SKETCHNAV_ASSIGN_OR_RETURN(s.completed_at_s, so.Number("completed_at_s"));
    }
    SKETCHNAV_ASSIGN_OR_RETURN(const core::Json* visits, so.Get("visits"));
    if (!visits->is_array()) return core::BadInput(so.PathOf("visits") + ": expected an array");
    for (std::size_t v = 0; v < visits->size(); ++v) {
      const std::string vp = so.PathOf("visits") + "[" + std::to_string(v) + "]";
      SKETCHNAV_ASSIGN_OR_RETURN(core::JsonObject vo, core::JsonObject::Make((*visits)[v], vp));
      SKETCHNAV_ASSIGN_OR_RETURN(const int64_t uav, vo.Integer("uav"));
      SKETCHNAV_ASSIGN_OR_RETURN(const double t, vo.Number("t_s"));
      SKETCHNAV_RETURN_IF_ERROR(vo.Finish());
      if (uav < 0 || uav >= n) {
        return core::BadInput(vo.PathOf("uav") + " = " + std::to_string(uav) +
                              ": must be in [0, num_uavs) = [0, " + std::to_string(n) + ")");
      }
      if (!s.visits.emplace(static_cast<int>(uav), t).second) {
        return core::BadInput(vo.PathOf("uav") + " = " + std::to_string(uav) + ": listed twice");
      }
    }
    SKETCHNAV_RETURN_IF_ERROR(so.Finish());
    st.steps.push_back(std::move(s));
  }
  SKETCHNAV_RETURN_IF_ERROR(o.Finish());
  return st;
}

// ---- RegionStateTracker ----

RegionStateTracker::RegionStateTracker(MissionState state, std::vector<core::Vec2> task_points,
                                       const RegionStateOptions& options)
    : options_(options),
      state_(std::move(state)),
      task_points_(std::move(task_points)),
      dwell_step_(static_cast<std::size_t>(state_.num_uavs), -1),
      dwell_start_s_(static_cast<std::size_t>(state_.num_uavs), 0.0),
      skipped_(static_cast<std::size_t>(state_.num_uavs),
               std::vector<bool>(state_.steps.size(), false)) {}

core::Result<RegionStateTracker> RegionStateTracker::Create(
    const std::vector<std::string>& sequence, const std::vector<core::Vec2>& task_points,
    int num_uavs, const RegionStateOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  if (num_uavs < 1) return core::BadInput(FieldMessage("num_uavs", num_uavs, "must be >= 1"));
  if (options.policy == CompletionPolicy::kKOfN && options.k > num_uavs) {
    return core::BadInput(
        FieldMessage("k", options.k, "must be <= num_uavs (" + std::to_string(num_uavs) + ")"));
  }
  if (sequence.empty()) return core::BadInput("sequence: must list at least one region");
  if (task_points.size() != sequence.size()) {
    return core::BadInput("task_points: " + std::to_string(task_points.size()) + " points for " +
                          std::to_string(sequence.size()) + " steps");
  }
  MissionState st;
  st.num_uavs = num_uavs;
  for (const std::string& id : sequence) {
    MissionStep s;
    s.region = id;
    st.steps.push_back(std::move(s));
  }
  return RegionStateTracker(std::move(st), task_points, options);
}

core::Result<RegionStateTracker> RegionStateTracker::FromGraph(
    const graph::RegionGraph& graph, const std::vector<std::string>& sequence, int num_uavs,
    const RegionStateOptions& options) {
  std::vector<core::Vec2> points;
  for (std::size_t k = 0; k < sequence.size(); ++k) {
    const graph::Region* r = graph.FindRegion(sequence[k]);
    if (r == nullptr) {
      return core::BadInput("sequence[" + std::to_string(k) + "] = '" + sequence[k] +
                            "': not a region of the graph");
    }
    points.push_back(r->task_point);
  }
  return Create(sequence, points, num_uavs, options);
}

int RegionStateTracker::TargetStep(int uav) const {
  SKETCHNAV_CHECK(uav >= 0 && uav < state_.num_uavs);
  const std::vector<bool>& skip = skipped_[static_cast<std::size_t>(uav)];
  for (std::size_t k = 0; k < state_.steps.size(); ++k) {
    if (!state_.steps[k].completed && !skip[k]) return static_cast<int>(k);
  }
  return static_cast<int>(state_.steps.size());
}

void RegionStateTracker::Complete(MissionStep* step) const {
  if (step->completed) return;
  const std::optional<double> met = PolicyMetAt(*step, state_.num_uavs, options_);
  if (met) {
    step->completed = true;
    step->completed_at_s = *met;
  }
}

core::Result<bool> RegionStateTracker::Update(int uav, const core::Vec2& position_m,
                                              const std::string& region, double t_s) {
  if (uav < 0 || uav >= state_.num_uavs) {
    return core::BadInput("uav = " + std::to_string(uav) + ": must be in [0, num_uavs) = [0, " +
                          std::to_string(state_.num_uavs) + ")");
  }
  if (!std::isfinite(t_s)) return core::BadInput(FieldMessage("t_s", t_s, "must be finite"));
  const int target = TargetStep(uav);
  if (target == static_cast<int>(state_.steps.size())) return false;
  const auto u = static_cast<std::size_t>(uav);
  MissionStep& step = state_.steps[static_cast<std::size_t>(target)];
  bool visited = false;
  if (options_.visit_rule == VisitRule::kRadius) {
    visited = (position_m - task_points_[static_cast<std::size_t>(target)]).norm() <=
              options_.visit_radius_m;
  } else {
    // Dwell: the timer starts on entering the target region and resets on leaving it.
    if (region == step.region) {
      if (dwell_step_[u] != target) {
        dwell_step_[u] = target;
        dwell_start_s_[u] = t_s;
      }
      visited = t_s - dwell_start_s_[u] >= options_.dwell_s;
    } else {
      dwell_step_[u] = -1;
    }
  }
  if (!visited || step.visits.count(uav) != 0) return false;
  step.visits.emplace(uav, t_s);
  Complete(&step);
  return true;
}

core::Status RegionStateTracker::Merge(const MissionState& received, double t_received_s) {
  SKETCHNAV_RETURN_IF_ERROR(state_.Merge(received, options_));
  if (std::isfinite(t_received_s)) last_message_s_ = std::max(last_message_s_, t_received_s);
  return core::Status::Ok();
}

CommDecision RegionStateTracker::ResolveCommWait(int uav, double t_s) {
  const int target = TargetStep(uav);
  if (target == static_cast<int>(state_.steps.size())) return CommDecision::kNotBlocked;
  const MissionStep& step = state_.steps[static_cast<std::size_t>(target)];
  if (step.visits.count(uav) == 0) return CommDecision::kNotBlocked;
  if (ShouldWaitForRadio(t_s - last_message_s_, options_)) return CommDecision::kWait;
  skipped_[static_cast<std::size_t>(uav)][static_cast<std::size_t>(target)] = true;
  return CommDecision::kContinue;
}

}  // namespace sketchnav::map
