// AgentOptions::Validate and the strict YAML reader of the mission's `agent:` section.

#include <cmath>
#include <limits>
#include <string>

#include "sketchnav/agent/agent.hpp"
#include "sketchnav/core/format.hpp"
#include "sketchnav/core/json_util.hpp"

namespace sketchnav::agent {
namespace {

core::Status Prefixed(const std::string& section, const core::Status& st) {
  if (st.ok()) return st;
  return core::Status(st.code(), section + "." + st.message());
}

std::string Field(const std::string& field, double value, const std::string& rule) {
  return field + " = " + core::FormatNumber(value) + ": " + rule;
}

bool PositiveFinite(double v) { return v > 0.0 && std::isfinite(v); }
bool NonNegativeFinite(double v) { return v >= 0.0 && std::isfinite(v); }

// Reads the keys of one YAML map into fields, keeping the first error.
class Reader {
 public:
  Reader(const YAML::Node& node, const std::string& path) {
    if (!node || node.IsNull()) {
      empty_ = true;
      return;
    }
    auto m = core::YamlMap::Make(node, path);
    if (!m.ok()) {
      status_ = m.status();
      return;
    }
    map_.emplace(std::move(m).value());
  }

  void Num(const std::string& key, double* v) {
    if (!Live()) return;
    auto r = map_->Number(key, *v);
    if (!r.ok()) status_ = r.status();
    else *v = *r;
  }
  template <typename Int>
  void Integer(const std::string& key, Int* v) {
    if (!Live() || !map_->Has(key)) return;
    double d = static_cast<double>(*v);
    Num(key, &d);
    if (!status_.ok()) return;
    if (std::floor(d) != d || d < static_cast<double>(std::numeric_limits<Int>::min()) ||
        d > static_cast<double>(std::numeric_limits<Int>::max())) {
      status_ = core::BadInput(map_->PathOf(key) + " = " + core::FormatNumber(d) +
                               ": expected an integer");
      return;
    }
    *v = static_cast<Int>(d);
  }
  void Bool(const std::string& key, bool* v) {
    if (!Live()) return;
    auto r = map_->Bool(key, *v);
    if (!r.ok()) status_ = r.status();
    else *v = *r;
  }
  void String(const std::string& key, std::string* v) {
    if (!Live()) return;
    auto r = map_->String(key, *v);
    if (!r.ok()) status_ = r.status();
    else *v = *r;
  }
  /// A nested map: `f(Reader&)` reads its keys.
  template <typename F>
  void Section(const std::string& key, F f) {
    if (!Live() || !map_->Has(key)) return;
    Reader sub(map_->Find(key), map_->PathOf(key));
    if (sub.Live()) {
      f(sub);
      sub.Finish();
    }
    if (!sub.status_.ok()) status_ = sub.status_;
  }
  void Finish() {
    if (Live()) status_ = map_->Finish();
  }
  std::string PathOf(const std::string& key) const { return map_ ? map_->PathOf(key) : key; }
  void Fail(core::Status st) {
    if (status_.ok()) status_ = std::move(st);
  }
  bool Live() const { return status_.ok() && !empty_ && map_.has_value(); }
  const core::Status& status() const { return status_; }

 private:
  std::optional<core::YamlMap> map_;
  core::Status status_;
  bool empty_ = false;
};

void ReadStructural(Reader& r, map::StructuralLayerOptions* o) {
  r.Num("resolution_m", &o->resolution_m);
  r.Num("margin_m", &o->margin_m);
  r.Num("portal_cost", &o->portal_cost);
  r.Num("c_lethal", &o->c_lethal);
  r.Num("max_wall_thickness_m", &o->max_wall_thickness_m);
  r.Integer("max_cells", &o->max_cells);
  r.Section("region_kind_cost", [&](Reader& k) {
    for (int i = 0; i < map::kNumRegionKinds; ++i) {
      k.Num(graph::ToString(static_cast<graph::RegionKind>(i)),
            &o->region_kind_cost[static_cast<std::size_t>(i)]);
    }
  });
}

void ReadDynamicLayer(Reader& r, map::DynamicLayerOptions* o) {
  r.Num("beta", &o->beta);
  r.Num("alpha", &o->alpha);
  r.Num("r_ins_m", &o->r_ins_m);
  r.Num("r_inf_m", &o->r_inf_m);
  r.Num("c_lethal", &o->c_lethal);
  r.Num("k_d", &o->k_d);
  r.Num("k_t", &o->k_t);
  r.Integer("window", &o->window);
}

void ReadDynamicUpdate(Reader& r, map::DynamicUpdateOptions* o) {
  r.Num("band_below_m", &o->band_below_m);
  r.Num("band_above_m", &o->band_above_m);
  r.Num("max_range_m", &o->max_range_m);
  r.Bool("clear_by_raycast", &o->clear_by_raycast);
  r.Num("decay_s", &o->decay_s);
  r.Num("neighbour_radius_m", &o->neighbour_radius_m);
}

void ReadLocalMap(Reader& r, map::LocalMap3DOptions* o) {
  r.Num("resolution_m", &o->resolution_m);
  r.Integer("size_xy", &o->size_xy);
  r.Integer("size_z", &o->size_z);
  r.Num("uav_radius_m", &o->uav_radius_m);
  r.Num("max_distance_m", &o->max_distance_m);
}

void ReadPlanCost(Reader& r, map::PlanCostOptions* o) {
  r.Num("w_s", &o->w_s);
  r.Num("w_d", &o->w_d);
  r.Num("c_n", &o->c_n);
  r.Num("c_lethal", &o->c_lethal);
}

void ReadRegionState(Reader& r, map::RegionStateOptions* o) {
  std::string policy = map::ToString(o->policy);
  r.String("policy", &policy);
  if (r.Live()) {
    auto p = map::ParseCompletionPolicy(policy);
    if (!p) {
      r.Fail(core::BadInput(r.PathOf("policy") + " = \"" + policy +
                            "\": must be one of all, any, k_of_n"));
    } else {
      o->policy = *p;
    }
  }
  r.Integer("k", &o->k);
  std::string rule = map::ToString(o->visit_rule);
  r.String("visit_rule", &rule);
  if (r.Live()) {
    auto v = map::ParseVisitRule(rule);
    if (!v) {
      r.Fail(core::BadInput(r.PathOf("visit_rule") + " = \"" + rule +
                            "\": must be one of radius, dwell"));
    } else {
      o->visit_rule = *v;
    }
  }
  r.Num("visit_radius_m", &o->visit_radius_m);
  r.Num("dwell_s", &o->dwell_s);
  r.Num("max_comm_wait_s", &o->max_comm_wait_s);
}

void ReadGoal(Reader& r, plan::GoalOptions* o) {
  r.Num("c_lethal", &o->c_lethal);
  r.Num("portal_sample_step_m", &o->portal_sample_step_m);
  r.Num("task_search_radius_m", &o->task_search_radius_m);
}

void ReadAStar(Reader& r, plan::AStarOptions* o) {
  r.Num("eps", &o->eps);
  r.Num("c_lethal", &o->c_lethal);
  r.Integer("max_expansions", &o->max_expansions);
}

void ReadPrune(Reader& r, plan::PruneOptions* o) {
  r.Num("cost_tolerance", &o->cost_tolerance);
  r.Num("c_lethal", &o->c_lethal);
}

void ReadSmooth(Reader& r, plan::SmoothOptions* o) {
  r.Num("spacing_m", &o->spacing_m);
  r.Integer("iterations", &o->iterations);
  r.Num("w_data", &o->w_data);
  r.Num("w_smooth", &o->w_smooth);
  r.Num("snap_tolerance_m", &o->snap_tolerance_m);
  r.Num("c_lethal", &o->c_lethal);
}

void ReadVelocity(Reader& r, plan::VelocityOptions* o) {
  r.Num("c_s", &o->c_s);
  r.Num("c_stop", &o->c_stop);
  r.Num("gamma_min", &o->gamma_min);
  r.Num("v_max_mps", &o->v_max_mps);
  r.Num("a_max_mps2", &o->a_max_mps2);
  r.Num("v_min_mps", &o->v_min_mps);
  r.Num("a_min_mps2", &o->a_min_mps2);
  r.Num("sample_spacing_m", &o->sample_spacing_m);
  r.Num("lookahead_m", &o->lookahead_m);
}

void ReadOptimizer(Reader& r, plan::OptimizerOptions* o) {
  r.Num("lambda_obs", &o->lambda_obs);
  r.Num("lambda_soft", &o->lambda_soft);
  r.Num("lambda_feas", &o->lambda_feas);
  r.Num("lambda_var", &o->lambda_var);
  r.Num("lambda_wp", &o->lambda_wp);
  r.Num("lambda_t", &o->lambda_t);
  r.Num("d_safe_m", &o->d_safe_m);
  r.Num("d_soft_m", &o->d_soft_m);
  r.Integer("samples_per_piece", &o->samples_per_piece);
  r.Num("initial_speed_mps", &o->initial_speed_mps);
  r.Integer("max_iterations", &o->max_iterations);
  r.Num("function_tolerance", &o->function_tolerance);
  r.Num("gradient_tolerance", &o->gradient_tolerance);
}

void ReadSafety(Reader& r, plan::SafetyOptions* o) {
  r.Num("emergency_clearance_m", &o->emergency_clearance_m);
  r.Num("max_time_step_s", &o->max_time_step_s);
  r.Num("max_space_step_m", &o->max_space_step_m);
  r.Integer("max_samples", &o->max_samples);
}

}  // namespace

core::Status AgentOptions::Validate() const {
  SKETCHNAV_RETURN_IF_ERROR(Prefixed("structural", structural.Validate()));
  SKETCHNAV_RETURN_IF_ERROR(Prefixed("dynamic_layer", dynamic_layer.Validate()));
  SKETCHNAV_RETURN_IF_ERROR(Prefixed("dynamic_update", dynamic_update.Validate()));
  SKETCHNAV_RETURN_IF_ERROR(Prefixed("local_map", local_map.Validate()));
  SKETCHNAV_RETURN_IF_ERROR(Prefixed("plan_cost", plan_cost.Validate()));
  SKETCHNAV_RETURN_IF_ERROR(Prefixed("region_state", region_state.Validate()));
  SKETCHNAV_RETURN_IF_ERROR(Prefixed("goal", goal.Validate()));
  SKETCHNAV_RETURN_IF_ERROR(Prefixed("astar", astar.Validate()));
  SKETCHNAV_RETURN_IF_ERROR(Prefixed("prune", prune.Validate()));
  SKETCHNAV_RETURN_IF_ERROR(Prefixed("smooth", smooth.Validate()));
  SKETCHNAV_RETURN_IF_ERROR(Prefixed("velocity", velocity.Validate()));
  SKETCHNAV_RETURN_IF_ERROR(Prefixed("optimizer", optimizer.Validate()));
  plan::SafetyOptions safety_checked = safety;
  safety_checked.velocity = velocity;  // the agent's thresholds, checked above
  SKETCHNAV_RETURN_IF_ERROR(Prefixed("safety", safety_checked.Validate()));

  // One lethal cost for every layer and search: a cell lethal in one is lethal in all.
  const double lethal = plan_cost.c_lethal;
  const std::pair<const char*, double> lethals[] = {
      {"structural.c_lethal", structural.c_lethal}, {"dynamic_layer.c_lethal", dynamic_layer.c_lethal},
      {"goal.c_lethal", goal.c_lethal},             {"astar.c_lethal", astar.c_lethal},
      {"prune.c_lethal", prune.c_lethal},           {"smooth.c_lethal", smooth.c_lethal}};
  for (const auto& [name, value] : lethals) {
    if (value != lethal) {
      return core::BadInput(Field(name, value, "must equal plan_cost.c_lethal (" +
                                                   core::FormatNumber(lethal) + ")"));
    }
  }
  if (!PositiveFinite(replan_period_s)) {
    return core::BadInput(Field("replan_period_s", replan_period_s, "must be > 0 and finite"));
  }
  if (!NonNegativeFinite(wall_beta)) {
    return core::BadInput(Field("wall_beta", wall_beta, "must be >= 0 and finite"));
  }
  if (!NonNegativeFinite(wall_alpha)) {
    return core::BadInput(Field("wall_alpha", wall_alpha, "must be >= 0 and finite"));
  }
  if (!(wall_r_inf_m >= dynamic_layer.r_ins_m) || !std::isfinite(wall_r_inf_m)) {
    return core::BadInput(Field("wall_r_inf_m", wall_r_inf_m,
                                "must be >= dynamic_layer.r_ins_m (" +
                                    core::FormatNumber(dynamic_layer.r_ins_m) + ") and finite"));
  }
  if (!NonNegativeFinite(guide_period_s)) {
    return core::BadInput(Field("guide_period_s", guide_period_s, "must be >= 0 and finite"));
  }
  if (!NonNegativeFinite(new_data_cost_increase)) {
    return core::BadInput(
        Field("new_data_cost_increase", new_data_cost_increase, "must be >= 0 and finite"));
  }
  if (!PositiveFinite(horizon_m)) {
    return core::BadInput(Field("horizon_m", horizon_m, "must be > 0 and finite"));
  }
  if (!PositiveFinite(waypoint_spacing_m)) {
    return core::BadInput(
        Field("waypoint_spacing_m", waypoint_spacing_m, "must be > 0 and finite"));
  }
  if (!NonNegativeFinite(max_tracking_error_m)) {
    return core::BadInput(
        Field("max_tracking_error_m", max_tracking_error_m, "must be >= 0 and finite"));
  }
  if (!NonNegativeFinite(new_data_margin_m)) {
    return core::BadInput(Field("new_data_margin_m", new_data_margin_m, "must be >= 0 and finite"));
  }
  if (!PositiveFinite(neighbour_timeout_s)) {
    return core::BadInput(
        Field("neighbour_timeout_s", neighbour_timeout_s, "must be > 0 and finite"));
  }
  if (!NonNegativeFinite(hover_min_s)) {
    return core::BadInput(Field("hover_min_s", hover_min_s, "must be >= 0 and finite"));
  }
  if (!NonNegativeFinite(yaw_min_speed_mps)) {
    return core::BadInput(Field("yaw_min_speed_mps", yaw_min_speed_mps, "must be >= 0 and finite"));
  }
  // The work of one replan, which no option bounds alone: the local trajectory's pieces, and the
  // samples of its safety check (a trajectory the check cannot sample is never published, so
  // options under which no trajectory over the horizon could be are refused here).
  if (!(horizon_m / waypoint_spacing_m <= kMaxLocalPieces)) {
    return core::BadInput(Field("waypoint_spacing_m", waypoint_spacing_m,
                                "must be >= horizon_m / " + core::FormatNumber(kMaxLocalPieces) +
                                    " (" + core::FormatNumber(horizon_m / kMaxLocalPieces) +
                                    "): at most " + core::FormatNumber(kMaxLocalPieces) +
                                    " trajectory pieces per replan"));
  }
  const double max_samples = static_cast<double>(safety.max_samples);
  if (!(horizon_m / safety.max_space_step_m + 1.0 <= max_samples)) {
    return core::BadInput(Field("safety.max_space_step_m", safety.max_space_step_m,
                                "must be >= horizon_m / (safety.max_samples - 1) (" +
                                    core::FormatNumber(horizon_m / (max_samples - 1.0)) +
                                    "): a trajectory over the horizon could not be checked"));
  }
  const double min_duration_s = horizon_m / velocity.v_max_mps;
  if (!(min_duration_s / safety.max_time_step_s + 1.0 <= max_samples)) {
    return core::BadInput(
        Field("safety.max_time_step_s", safety.max_time_step_s,
              "must be >= horizon_m / velocity.v_max_mps / (safety.max_samples - 1) (" +
                  core::FormatNumber(min_duration_s / (max_samples - 1.0)) +
                  "): a trajectory over the horizon could not be checked"));
  }
  return core::Status::Ok();
}

core::Result<AgentOptions> LoadAgentOptions(const YAML::Node& node, const std::string& path) {
  AgentOptions o;
  Reader r(node, path);
  r.Section("structural", [&](Reader& s) { ReadStructural(s, &o.structural); });
  r.Section("dynamic_layer", [&](Reader& s) { ReadDynamicLayer(s, &o.dynamic_layer); });
  r.Section("dynamic_update", [&](Reader& s) { ReadDynamicUpdate(s, &o.dynamic_update); });
  r.Section("local_map", [&](Reader& s) { ReadLocalMap(s, &o.local_map); });
  r.Section("plan_cost", [&](Reader& s) { ReadPlanCost(s, &o.plan_cost); });
  r.Section("region_state", [&](Reader& s) { ReadRegionState(s, &o.region_state); });
  r.Section("goal", [&](Reader& s) { ReadGoal(s, &o.goal); });
  r.Section("astar", [&](Reader& s) { ReadAStar(s, &o.astar); });
  r.Section("prune", [&](Reader& s) { ReadPrune(s, &o.prune); });
  r.Section("smooth", [&](Reader& s) { ReadSmooth(s, &o.smooth); });
  r.Section("velocity", [&](Reader& s) { ReadVelocity(s, &o.velocity); });
  r.Section("optimizer", [&](Reader& s) { ReadOptimizer(s, &o.optimizer); });
  r.Section("safety", [&](Reader& s) { ReadSafety(s, &o.safety); });
  r.Num("wall_beta", &o.wall_beta);
  r.Num("wall_alpha", &o.wall_alpha);
  r.Num("wall_r_inf_m", &o.wall_r_inf_m);
  r.Num("replan_period_s", &o.replan_period_s);
  r.Num("guide_period_s", &o.guide_period_s);
  r.Num("new_data_cost_increase", &o.new_data_cost_increase);
  r.Num("horizon_m", &o.horizon_m);
  r.Num("waypoint_spacing_m", &o.waypoint_spacing_m);
  r.Num("max_tracking_error_m", &o.max_tracking_error_m);
  r.Num("new_data_margin_m", &o.new_data_margin_m);
  r.Num("neighbour_timeout_s", &o.neighbour_timeout_s);
  r.Num("hover_min_s", &o.hover_min_s);
  r.Num("yaw_min_speed_mps", &o.yaw_min_speed_mps);
  r.Finish();
  SKETCHNAV_RETURN_IF_ERROR(r.status());
  core::Status st = o.Validate();
  if (!st.ok()) return core::Status(st.code(), path + "." + st.message());
  return o;
}

core::Result<AgentOptions> LoadAgentOptionsFile(const std::string& file) {
  SKETCHNAV_ASSIGN_OR_RETURN(YAML::Node root, core::LoadYamlFile(file));
  if (!root.IsMap()) return core::BadInput(file + ": expected a YAML map at the top level");
  const YAML::Node& croot = root;
  return LoadAgentOptions(croot["agent"], file + ": agent");
}

}  // namespace sketchnav::agent
