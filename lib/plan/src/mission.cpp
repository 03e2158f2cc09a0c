#include "sketchnav/plan/mission.hpp"

#include <algorithm>
#include <limits>
#include <utility>

#include "sketchnav/core/check.hpp"

namespace sketchnav::plan {

const char* ToString(MissionTermination t) {
  switch (t) {
    case MissionTermination::kPlanned:
      return "planned";
    case MissionTermination::kStartBlocked:
      return "start_blocked";
    case MissionTermination::kNoRoute:
      return "no_route";
    case MissionTermination::kTrajectoryRejected:
      return "trajectory_rejected";
  }
  return "unknown";
}

core::Status MissionOptions::Validate() const {
  if (core::Status s = route.Validate(); !s.ok()) return core::BadInput("route." + s.message());
  if (core::Status s = velocity.Validate(); !s.ok()) {
    return core::BadInput("velocity." + s.message());
  }
  if (core::Status s = trajectory.Validate(); !s.ok()) {
    return core::BadInput("trajectory." + s.message());
  }
  if (core::Status s = sample.Validate(); !s.ok()) return core::BadInput("sample." + s.message());
  return core::Status::Ok();
}

core::Result<MissionPlan> PlanMission(const graph::RegionGraph& graph,
                                      const std::vector<FloorMap>& maps, const core::Vec2& start_m,
                                      const std::string& start_floor,
                                      const std::string& goal_region,
                                      const MissionOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  MissionPlan plan;
  SKETCHNAV_ASSIGN_OR_RETURN(
      plan.route, PlanRoute(graph, maps, start_m, start_floor, goal_region, options.route));
  plan.message = plan.route.message;
  if (plan.route.termination == RouteTermination::kStartBlocked) {
    plan.termination = MissionTermination::kStartBlocked;
    return plan;
  }
  if (!plan.route.found()) {
    plan.termination = MissionTermination::kNoRoute;
    return plan;
  }
  auto map_of = [&maps](const std::string& floor) -> const FloorMap& {
    const auto it = std::find_if(maps.begin(), maps.end(),
                                 [&floor](const FloorMap& m) { return m.floor == floor; });
    SKETCHNAV_CHECK(it != maps.end());  // PlanRoute planned on this floor's map
    return *it;
  };

  // Rest to rest per leg: a guide leg optimised at the nominal limits, a vertical leg as the
  // shortest minimum-jerk piece within them.
  const VelocityLimits nominal = AdaptLimits(0.0, options.velocity);
  TrajectoryOptions trajectory_options = options.trajectory;
  trajectory_options.safety.velocity = options.velocity;
  double t0 = 0.0;
  for (const RouteLeg& leg : plan.route.legs) {
    FlownLeg flown;
    flown.route = leg;
    flown.start_time_s = t0;
    const FloorMap& m = map_of(leg.floor);
    DistanceField field;
    if (leg.kind == RouteLeg::Kind::kGuide) {
      BoundaryState head;
      BoundaryState tail;
      head.p_m = leg.from_m;
      tail.p_m = leg.to_m;
      SKETCHNAV_ASSIGN_OR_RETURN(
          const ForwardRisk risk,
          ForwardCost(m.c_dyn, leg.guide.guide_m, leg.guide.guide_m.front(), options.velocity));
      SKETCHNAV_ASSIGN_OR_RETURN(
          TrajectoryResult tr, PlanTrajectory(leg.guide.guide_m, m.flight_z_m, head, tail, m.field,
                                              nominal, risk.c_front, trajectory_options));
      if (!tr.accepted()) {
        plan.termination = MissionTermination::kTrajectoryRejected;
        plan.message =
            "floor " + leg.floor + ": the optimised trajectory was rejected: " + tr.safety.message;
        plan.legs.clear();
        return plan;
      }
      flown.trajectory = tr.trajectory();
      flown.optimizer = std::move(tr.optimizer);
      flown.safety = std::move(tr.safety);
      flown.forward_risk = risk.c_front;
      plan.optimizer_iterations += flown.optimizer.iterations;
      field = m.field;
    } else {
      flown.trajectory =
          RestToRestTrajectory(leg.from_m, leg.to_m, nominal.v_max_mps, nominal.a_max_mps2);
      // Between floors only the horizontal clearance of the stairwell means something.
      field = MakeExtrudedDistanceField(m.distance_m, -1e9, 1e9);
    }
    SKETCHNAV_ASSIGN_OR_RETURN(const std::vector<TrajectorySample> samples,
                               SampleTrajectory(flown.trajectory, field, options.sample));
    for (std::size_t i = plan.profile.empty() ? 0 : 1; i < samples.size(); ++i) {
      TrajectorySample s = samples[i];
      s.t_s += t0;
      plan.wall_clearance_m.push_back(
          leg.kind == RouteLeg::Kind::kGuide
              ? m.wall_clearance(s.p_m).distance_m
              : ExactPlanarClearance(*m.walls, m.floor_obstacles, s.p_m.head<2>()));
      plan.profile.push_back(s);
      plan.profile_floor.push_back(leg.floor);
    }
    t0 += flown.trajectory.total_duration();
    plan.legs.push_back(std::move(flown));
  }
  plan.stats = SummariseSamples(plan.profile);
  plan.min_wall_clearance_m = std::numeric_limits<double>::infinity();
  for (const double c : plan.wall_clearance_m) {
    plan.min_wall_clearance_m = std::min(plan.min_wall_clearance_m, c);
  }
  plan.termination = MissionTermination::kPlanned;
  return plan;
}

}  // namespace sketchnav::plan
