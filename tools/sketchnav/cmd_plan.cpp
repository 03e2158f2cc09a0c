// sketchnav plan: one plan on the static map (region graph + optional extra obstacles) from a
// start point to a region: route across floors, 2D guide per floor, optimised MINCO trajectory,
// sampled velocity profile; plan.json (formats/plan.md) and a PNG.
// Flags -> options -> validate -> library calls -> outputs (atomic, all or none) -> summary.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "sketchnav/align/alignment_io.hpp"
#include "sketchnav/core/file_io.hpp"
#include "sketchnav/core/format.hpp"
#include "sketchnav/core/json_util.hpp"
#include "sketchnav/graph/validate.hpp"
#include "sketchnav/plan/mission.hpp"
#include "sketchnav/plan/multi_floor.hpp"
#include "sketchnav/plan/pipeline.hpp"
#include "sketchnav/plan/static_map.hpp"
#include "sketchnav/plan/velocity.hpp"
#include "sketchnav/viz/plan_render.hpp"

namespace sketchnav::tools {
namespace {

using core::Json;
using core::Vec2;
using core::Vec3;

struct PlanArgs {
  std::string graph;
  std::string from;
  std::string to;
  std::string obstacles;
  std::string align;
  std::string output;
  std::string png;
  std::string goal = "task";
  double dt_s = 0.1;
  double v_max_mps = 1.5;
  double a_max_mps2 = 2.0;
  double scale = 40.0;
  int max_iterations = 1000;
  double resolution_m = map::StructuralLayerOptions{}.resolution_m;
  std::int64_t max_cells = map::StructuralLayerOptions{}.max_cells;
  /// --resolution was given: a floor too large for --max-cells at it is an error, not coarsened.
  bool resolution_given = false;
};

struct FromPoint {
  Vec2 p = Vec2::Zero();
  std::string floor;
};

// "x,y" or "x,y,floor" (metres).
core::Result<FromPoint> ParseFrom(const std::string& text) {
  const std::string usage = "--from \"" + text + "\": expected x,y or x,y,floor (metres)";
  std::vector<std::string> parts;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) parts.push_back(part);
  if (!text.empty() && text.back() == ',') parts.push_back("");
  if (parts.size() != 2 && parts.size() != 3) return core::UsageError(usage);
  FromPoint out;
  for (int i = 0; i < 2; ++i) {
    const std::string& s = parts[static_cast<std::size_t>(i)];
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(s, &used);
    } catch (const std::exception&) {
      return core::UsageError(usage);
    }
    if (used != s.size() || !std::isfinite(v)) return core::UsageError(usage);
    out.p[i] = v;
  }
  if (parts.size() == 3) {
    if (parts[2].empty()) return core::UsageError(usage);
    out.floor = parts[2];
  }
  return out;
}

double R6(double v) {
  if (!std::isfinite(v)) return v;
  const double r = std::round(v * 1e6) / 1e6;
  return r == 0.0 ? 0.0 : r;  // no "-0"
}

Json Num6(double v) { return std::isfinite(v) ? Json(R6(v)) : Json(nullptr); }
Json P2(const Vec2& p) { return Json::array({R6(p.x()), R6(p.y())}); }
Json P3(const Vec3& p) { return Json::array({R6(p.x()), R6(p.y()), R6(p.z())}); }

Json TrajectoryJson(const plan::MincoS3& t, double start_s) {
  Json j;
  j["start_time_s"] = R6(start_s);
  Json durations = Json::array();
  for (int i = 0; i < t.num_pieces(); ++i) durations.push_back(t.durations()[i]);
  j["durations_s"] = durations;
  Json pieces = Json::array();
  for (int i = 0; i < t.num_pieces(); ++i) {
    Json piece = Json::array();
    for (int k = 0; k < 6; ++k) {
      const auto row = t.coefficients().row(6 * i + k);
      piece.push_back(Json::array({row.x(), row.y(), row.z()}));
    }
    pieces.push_back(piece);
  }
  j["coefficients"] = pieces;
  return j;
}

Json MatrixJson(const Eigen::Matrix4d& m) {
  Json rows = Json::array();
  for (int r = 0; r < 4; ++r) {
    Json row = Json::array();
    for (int c = 0; c < 4; ++c) row.push_back(R6(m(r, c)));
    rows.push_back(row);
  }
  return rows;
}

// Where the sketch lies in the world (the cloud frame of an alignment file): the inverse of
// T_sketch_cloud. A sim2 alignment (T_sketch_cloud = [s R | t]) places the sketch by a
// similarity, T_world_sketch = [R^T / s | -R^T t / s]: the graph is first scaled by 1 / s about
// its origin (graph::ScaledGraph, so every length, width and the map's resolution are in world
// metres), then moved by the rigid part [R^T | -R^T t / s]. se2 and xyz-yaw have s = 1.
struct Placement {
  core::Pose3 T_world_sketch = core::Pose3::Identity();  ///< the rigid part
  double sketch_scale = 1.0;                             ///< 1 / s, applied to the graph first
  std::string file;
  std::string sha256;

  /// The whole similarity, graph-frame points -> world (what plan.json records).
  Eigen::Matrix4d Matrix() const {
    Eigen::Matrix4d m = T_world_sketch.Matrix();
    m.block<3, 2>(0, 0) *= sketch_scale;
    return m;
  }
};

core::Result<Placement> ReadPlacement(const std::string& path, const std::string& graph_path,
                                      const std::string& graph_sha256) {
  SKETCHNAV_ASSIGN_OR_RETURN(const std::string bytes, core::ReadFile(path));
  SKETCHNAV_ASSIGN_OR_RETURN(const align::AlignmentRecord record, align::ReadAlignmentFile(path));
  if (record.graph.sha256 != graph_sha256) {
    return core::BadInput(path + ": aligned to another graph (" + record.graph.file + ", sha256 " +
                          record.graph.sha256.substr(0, 12) + "...), not " + graph_path +
                          " (sha256 " + graph_sha256.substr(0, 12) + "...)");
  }
  const align::AlignmentEstimate& best = record.result.best;
  // ReadAlignmentFile checks scale > 0; the scaled sketch's translation is t / s.
  core::Pose3 T_sketch_cloud;
  T_sketch_cloud.translation_m = Vec3(best.x_m / best.scale, best.y_m / best.scale, best.z_m);
  T_sketch_cloud.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(best.yaw_rad, Vec3::UnitZ()));
  Placement p;
  p.T_world_sketch = T_sketch_cloud.Inverse();
  p.sketch_scale = 1.0 / best.scale;
  p.file = path;
  p.sha256 = core::Sha256Hex(bytes);
  return p;
}

// Polygon outline of an obstacle for the picture.
core::Ring ObstacleRing(const plan::StaticObstacle& o) {
  core::Ring ring;
  if (o.shape == plan::StaticObstacle::Shape::kBox) {
    ring = {o.min_m, Vec2(o.max_m.x(), o.min_m.y()), o.max_m, Vec2(o.min_m.x(), o.max_m.y())};
  } else {
    for (int i = 0; i < 48; ++i) {
      const double a = 2.0 * M_PI * i / 48.0;
      ring.push_back(o.center_m + o.radius_m * Vec2(std::cos(a), std::sin(a)));
    }
  }
  return ring;
}

// A door or opening fewer than two cells wide may be closed, or open, by rasterisation alone:
// say so for the narrowest horizontal portal of `g` (world metres) when the grid is that coarse.
void WarnIfCellsAreTooCoarse(const graph::RegionGraph& g, double resolution_m) {
  const graph::Portal* narrowest = nullptr;
  double narrowest_m = 0.0;
  for (const graph::Portal& p : g.portals) {
    if (graph::IsVertical(p.kind)) continue;
    const double w = p.width_m > 0.0 ? p.width_m : (p.p1 - p.p0).norm();
    if (narrowest == nullptr || w < narrowest_m) {
      narrowest = &p;
      narrowest_m = w;
    }
  }
  if (narrowest == nullptr || !(resolution_m > 0.5 * narrowest_m)) return;
  std::fprintf(stderr,
               "sketchnav: warning: --resolution %s m leaves portal %s (%s m wide, the narrowest) "
               "fewer than 2 cells across: the grid may close or open it by rasterisation alone "
               "(--resolution %s or finer keeps it)\n",
               core::FormatNumber(resolution_m).c_str(), narrowest->id.c_str(),
               core::FormatNumber(narrowest_m).c_str(),
               core::FormatNumber(0.5 * narrowest_m).c_str());
}

// The grid resolution: --resolution when given (a floor too large for --max-cells at it is then
// BuildStructuralLayer's error), else the default or, for a floor whose grid would exceed
// --max-cells at it, the finest resolution at which every floor fits, with a warning that names it.
core::Result<double> FittingResolution(const graph::RegionGraph& g,
                                       const core::Pose2& T_world_sketch,
                                       const map::StructuralLayerOptions& options,
                                       const PlanArgs& args) {
  if (args.resolution_given) return options.resolution_m;
  double chosen = options.resolution_m;
  const graph::Floor* widest = nullptr;
  for (const graph::Floor& f : g.floors) {
    SKETCHNAV_ASSIGN_OR_RETURN(const double r,
                               map::FinestFittingResolution(g, f.id, T_world_sketch, options));
    if (r > chosen) {
      chosen = r;
      widest = &f;
    }
  }
  if (widest != nullptr) {
    SKETCHNAV_ASSIGN_OR_RETURN(const map::StructuralGridSize size,
                               map::StructuralGridSizeOf(g, widest->id, T_world_sketch, options));
    std::fprintf(stderr,
                 "sketchnav: warning: floor %s needs a grid of %s x %s cells at the default "
                 "resolution %s m, more than --max-cells %s: planning at %s m (--resolution sets "
                 "the resolution; a larger --max-cells keeps %s m)\n",
                 widest->id.c_str(), core::FormatNumber(size.width).c_str(),
                 core::FormatNumber(size.height).c_str(),
                 core::FormatNumber(options.resolution_m).c_str(),
                 std::to_string(options.max_cells).c_str(), core::FormatNumber(chosen).c_str(),
                 core::FormatNumber(options.resolution_m).c_str());
  }
  return chosen;
}

core::Status Run(const PlanArgs& args) {
  SKETCHNAV_ASSIGN_OR_RETURN(const FromPoint from, ParseFrom(args.from));
  if (!args.png.empty() && core::LowerExtension(args.png) != "png") {
    return core::UsageError("--png " + args.png + ": the extension must be .png");
  }
  if (args.goal != "task" && args.goal != "entrance") {
    return core::UsageError("--goal " + args.goal + ": must be task or entrance");
  }
  plan::SampleOptions sample_options;
  sample_options.dt_s = args.dt_s;
  if (core::Status s = sample_options.Validate(); !s.ok()) {
    return core::UsageError("--dt: " + s.message());
  }
  plan::VelocityOptions velocity;
  velocity.v_max_mps = args.v_max_mps;
  velocity.a_max_mps2 = args.a_max_mps2;
  if (core::Status s = velocity.Validate(); !s.ok()) {
    return core::UsageError((s.message().rfind("v_max", 0) == 0 ? "--v-max: " : "--a-max: ") +
                            s.message());
  }
  if (args.max_iterations < 1) {
    return core::UsageError("--max-iterations " + std::to_string(args.max_iterations) +
                            ": must be >= 1");
  }
  viz::RenderOptions render;
  render.pixels_per_metre = args.scale;
  if (core::Status s = render.Validate(); !s.ok())
    return core::UsageError("--scale: " + s.message());
  plan::StaticMapOptions map_options;
  map_options.structural.resolution_m = args.resolution_m;
  map_options.structural.max_cells = args.max_cells;
  if (core::Status s = map_options.structural.Validate(); !s.ok()) {
    return core::UsageError(
        (s.message().rfind("resolution_m", 0) == 0 ? "--resolution: " : "--max-cells: ") +
        s.message());
  }

  SKETCHNAV_ASSIGN_OR_RETURN(const std::string graph_bytes, core::ReadFile(args.graph));
  SKETCHNAV_ASSIGN_OR_RETURN(const graph::RegionGraph g_file,
                             graph::ReadValidGraphFile(args.graph));
  if (g_file.floors.empty()) return core::BadInput(args.graph + ": the graph has no floors");
  const std::string start_floor = from.floor.empty() ? g_file.floors.front().id : from.floor;
  if (g_file.FindFloor(start_floor) == nullptr) {
    std::string floors;
    for (const graph::Floor& f : g_file.floors) floors += (floors.empty() ? "" : ", ") + f.id;
    return core::BadInput("--from: floor \"" + start_floor + "\" is not in " + args.graph +
                          " (floors: " + floors + ")");
  }
  const std::string graph_sha256 = core::Sha256Hex(graph_bytes);
  Placement placement;
  if (!args.align.empty()) {
    SKETCHNAV_ASSIGN_OR_RETURN(placement, ReadPlacement(args.align, args.graph, graph_sha256));
  }
  // The graph in world metres (only a sim2 placement changes it), placed by the rigid part.
  const graph::RegionGraph g =
      placement.sketch_scale == 1.0 ? g_file : graph::ScaledGraph(g_file, placement.sketch_scale);
  std::vector<plan::StaticObstacle> obstacles;
  if (!args.obstacles.empty()) {
    SKETCHNAV_ASSIGN_OR_RETURN(obstacles, plan::ReadObstaclesFile(args.obstacles, g));
  }
  SKETCHNAV_ASSIGN_OR_RETURN(const core::Pose2 T_world_sketch_2d,
                             plan::LevelPose2(placement.T_world_sketch));
  SKETCHNAV_ASSIGN_OR_RETURN(map_options.structural.resolution_m,
                             FittingResolution(g, T_world_sketch_2d, map_options.structural, args));
  const double resolution_m = map_options.structural.resolution_m;
  WarnIfCellsAreTooCoarse(g, resolution_m);
  std::vector<plan::FloorMap> maps;
  for (const graph::Floor& f : g.floors) {
    SKETCHNAV_ASSIGN_OR_RETURN(
        plan::FloorMap m,
        plan::BuildFloorMap(g, f.id, obstacles, placement.T_world_sketch, map_options));
    // An obstacle that covers no cell does nothing: say so (most often the file is in another
    // frame than the map, e.g. the graph frame while --align places the map in the world).
    for (const std::size_t i : m.obstacles_without_cells) {
      std::fprintf(stderr,
                   "sketchnav: warning: %s: obstacles[%zu] covers no cell of floor %s's map %s "
                   "and has no effect\n",
                   args.obstacles.c_str(), i, f.id.c_str(),
                   m.occupied.geometry().ExtentText().c_str());
    }
    maps.push_back(std::move(m));
  }
  plan::MissionOptions mission_options;
  mission_options.route.aim =
      args.goal == "task" ? plan::RouteGoal::kTask : plan::RouteGoal::kEntrance;
  mission_options.velocity = velocity;
  mission_options.trajectory.optimizer.max_iterations = args.max_iterations;
  mission_options.sample = sample_options;
  core::Result<plan::MissionPlan> mission_r =
      plan::PlanMission(g, maps, from.p, start_floor, args.to, mission_options);
  if (!mission_r.ok()) {
    const std::string m = mission_r.status().message();
    return core::BadInput((m.rfind("region", 0) == 0 ? "--to: " : "--from: ") + m);
  }
  const plan::MissionPlan& mission = *mission_r;
  const plan::RoutePlan& route = mission.route;
  switch (mission.termination) {
    case plan::MissionTermination::kPlanned:
      break;
    case plan::MissionTermination::kStartBlocked:
      return core::BadInput("--from: " + mission.message);
    case plan::MissionTermination::kNoRoute:
      return core::Infeasible("cannot reach " + args.to + ": " + mission.message);
    case plan::MissionTermination::kTrajectoryRejected:
      return core::Infeasible(mission.message);
  }

  Json legs = Json::array();
  std::string termination_summary;
  for (const plan::FlownLeg& flown : mission.legs) {
    const plan::RouteLeg& leg = flown.route;
    Json lj;
    if (leg.kind == plan::RouteLeg::Kind::kGuide) {
      lj["kind"] = "guide";
      lj["floor"] = leg.floor;
      Json guide = Json::array();
      for (const Vec2& p : leg.guide.guide_m) guide.push_back(P2(p));
      lj["guide"] = guide;
      Json crossings = Json::array();
      for (std::size_t i = 0; i < leg.guide.crossing_ids.size(); ++i) {
        crossings.push_back(
            {{"portal", leg.guide.crossing_ids[i]}, {"point", P2(leg.guide.crossings_m[i])}});
      }
      lj["crossings"] = crossings;
      lj["guide_length_m"] = R6(leg.guide.length_m);
      lj["astar"] = {{"cells", leg.guide.cells.size()},
                     {"expansions", leg.guide.expansions},
                     {"cost", R6(leg.guide.astar_cost)}};
      const plan::OptimizerResult& o = flown.optimizer;
      lj["optimizer"] = {{"termination", plan::ToString(o.termination)},
                         {"iterations", o.iterations},
                         {"evaluations", o.evaluations},
                         {"initial_cost", R6(o.initial.total)},
                         {"final_cost", R6(o.final.total)},
                         {"time_scaled", o.time_scaled},
                         {"time_scale", R6(o.time_scale)},
                         {"peak_speed_before_mps", R6(o.peaks_before.speed_mps)},
                         {"peak_accel_before_mps2", R6(o.peaks_before.accel_mps2)}};
      lj["safety"] = {{"verdict", plan::ToString(flown.safety.verdict)},
                      {"min_clearance_m", Num6(flown.safety.min_clearance_m)},
                      {"forward_risk", Num6(flown.forward_risk)}};
      termination_summary +=
          (termination_summary.empty() ? "" : ", ") + std::string(plan::ToString(o.termination)) +
          " after " + std::to_string(o.iterations) + " iterations" +
          (o.time_scaled ? ", time x " + core::FormatFixed(o.time_scale, 3) : std::string());
    } else {
      lj["kind"] = "vertical";
      lj["floor"] = leg.floor;
      lj["to_floor"] = leg.to_floor;
      lj["portal"] = leg.portal_id;
    }
    lj["from"] = P3(leg.from_m);
    lj["to"] = P3(leg.to_m);
    lj["trajectory"] = TrajectoryJson(flown.trajectory, flown.start_time_s);
    legs.push_back(lj);
  }
  const std::vector<plan::TrajectorySample>& profile = mission.profile;
  const std::vector<std::string>& profile_floor = mission.profile_floor;
  const std::vector<double>& wall_clearance = mission.wall_clearance_m;
  const plan::TrajectoryStats& stats = mission.stats;
  const double min_wall_clearance = mission.min_wall_clearance_m;
  const int iterations = mission.optimizer_iterations;

  Json j;
  j["format"] = "sketchnav.plan";
  j["version"] = 1;
  j["graph"] = {{"file", args.graph}, {"sha256", graph_sha256}};
  // Everything below is in this frame: the graph's, or the world (cloud) frame of --align.
  j["frame"] = {{"name", args.align.empty() ? "graph" : "world"},
                {"T_world_sketch", MatrixJson(placement.Matrix())},
                {"scale", R6(placement.sketch_scale)},
                {"alignment", args.align.empty()
                                  ? Json(nullptr)
                                  : Json{{"file", placement.file}, {"sha256", placement.sha256}}}};
  j["request"] = {{"from", P2(from.p)},
                  {"floor", start_floor},
                  {"to", args.to},
                  {"goal", args.goal},
                  {"obstacles", obstacles.size()},
                  {"v_max_mps", R6(args.v_max_mps)},
                  {"a_max_mps2", R6(args.a_max_mps2)},
                  {"resolution_m", resolution_m}};
  // The route aims at the task point unless --goal entrance; SelectGoal's entrance (when the start
  // is outside the region) is then the door the guide enters by.
  const Vec2 goal_point = route.legs.back().guide.guide_m.back();
  const std::string goal_kind = route.goal.kind == plan::GoalKind::kEntrance && args.goal == "task"
                                    ? "task"
                                    : std::string(plan::ToString(route.goal.kind));
  Json goal = {{"kind", goal_kind}, {"point", P2(goal_point)}};
  if (!route.goal.portal_id.empty()) goal["entrance"] = route.goal.portal_id;
  j["route"] = {{"start_region", route.start_region},
                {"regions", route.regions},
                {"portals", route.portals},
                {"goal", goal},
                {"length_m", R6(route.length_m)}};
  j["legs"] = legs;
  Json rows = Json::array();
  for (std::size_t i = 0; i < profile.size(); ++i) {
    const plan::TrajectorySample& s = profile[i];
    rows.push_back(
        Json::array({R6(s.t_s), R6(s.p_m.x()), R6(s.p_m.y()), R6(s.p_m.z()), R6(s.speed_mps),
                     R6(s.accel_mps2), Num6(s.clearance_m), Num6(wall_clearance[i])}));
  }
  j["profile"] = {
      {"dt_s", R6(args.dt_s)},
      {"columns",
       {"t_s", "x_m", "y_m", "z_m", "speed_mps", "accel_mps2", "clearance_m", "wall_clearance_m"}},
      {"samples", rows}};
  j["summary"] = {{"length_m", R6(stats.length_m)},
                  {"duration_s", R6(stats.duration_s)},
                  {"max_speed_mps", R6(stats.max_speed_mps)},
                  {"max_accel_mps2", R6(stats.max_accel_mps2)},
                  {"min_clearance_m", Num6(stats.min_clearance_m)},
                  {"min_wall_clearance_m", Num6(min_wall_clearance)},
                  {"optimizer_iterations", iterations}};

  core::OutputSet outputs;
  outputs.Add(args.output, core::DumpJson(j));
  if (!args.png.empty()) {
    viz::PlanPicture pic;
    pic.speed_scale_mps = args.v_max_mps;
    auto overlay_of = [&pic](const std::string& floor) -> viz::PlanFloorOverlay& {
      for (viz::PlanFloorOverlay& o : pic.floors) {
        if (o.floor == floor) return o;
      }
      pic.floors.push_back({});
      pic.floors.back().floor = floor;
      return pic.floors.back();
    };
    for (const plan::RouteLeg& leg : route.legs) {
      viz::PlanFloorOverlay& o = overlay_of(leg.floor);
      if (leg.kind == plan::RouteLeg::Kind::kGuide) {
        o.guides.push_back(leg.guide.guide_m);
      } else {
        o.transitions.push_back(leg.from_m.head<2>());
        overlay_of(leg.to_floor).transitions.push_back(leg.to_m.head<2>());
      }
    }
    overlay_of(start_floor).starts.push_back(from.p);
    overlay_of(route.legs.back().floor).goals.push_back(route.legs.back().guide.guide_m.back());
    for (std::size_t i = 0; i < profile.size(); ++i) {
      viz::PlanFloorOverlay& o = overlay_of(profile_floor[i]);
      if (i > 0 && profile_floor[i - 1] != profile_floor[i]) {
        o.breaks.push_back(o.trajectory.size());
      }
      o.trajectory.push_back(profile[i].p_m.head<2>());
      o.speeds_mps.push_back(profile[i].speed_mps);
    }
    for (const plan::StaticObstacle& ob : obstacles) {
      for (viz::PlanFloorOverlay& o : pic.floors) {
        if (o.floor == ob.floor) o.obstacles.push_back(ObstacleRing(ob));
      }
    }
    // The picture in the plan's frame: the graph placed like the maps.
    SKETCHNAV_ASSIGN_OR_RETURN(const graph::RegionGraph g_world,
                               plan::GraphInWorld(g, placement.T_world_sketch));
    SKETCHNAV_ASSIGN_OR_RETURN(std::string png, viz::RenderPlanPng(g_world, pic, render));
    outputs.Add(args.png, std::move(png));
  }
  const std::vector<std::string> written = outputs.Paths();
  SKETCHNAV_RETURN_IF_ERROR(outputs.Commit());

  std::string path;
  for (std::size_t i = 0; i < route.regions.size(); ++i) {
    path += (i ? " -> " : "") + route.regions[i];
  }
  std::printf("route: %s (%zu legs)\n", path.c_str(), route.legs.size());
  std::printf(
      "goal: %s of %s at (%s, %s)%s\n", goal_kind.c_str(), args.to.c_str(),
      core::FormatFixed(goal_point.x(), 2).c_str(), core::FormatFixed(goal_point.y(), 2).c_str(),
      route.goal.portal_id.empty() ? "" : (", entering through " + route.goal.portal_id).c_str());
  std::printf("length %s m, duration %s s, max speed %s m/s, min clearance %s m\n",
              core::FormatFixed(stats.length_m, 2).c_str(),
              core::FormatFixed(stats.duration_s, 2).c_str(),
              core::FormatFixed(stats.max_speed_mps, 2).c_str(),
              core::FormatFixed(stats.min_clearance_m, 2).c_str());
  if (std::isfinite(min_wall_clearance)) {
    std::printf("min clearance to the drawn walls: %s m\n",
                core::FormatFixed(min_wall_clearance, 2).c_str());
  }
  std::printf("optimiser: %s\n", termination_summary.c_str());
  std::string wrote;
  for (const std::string& p : written) wrote += (wrote.empty() ? "" : ", ") + p;
  std::printf("wrote %s\n", wrote.c_str());
  return core::Status::Ok();
}

}  // namespace

void RegisterPlan(CLI::App& app, Outcome& outcome) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plan",
      "Plan once on the static map: region route across floors, 2D guide per floor, optimised "
      "MINCO trajectory and its velocity profile (plan.json, formats/plan.md; optional PNG).");
  cmd->add_option("--graph", args->graph, "Region graph file (.graph.json)")->required();
  cmd->add_option("--from", args->from, "Start x,y[,floor] in metres (default floor: the first)")
      ->required();
  cmd->add_option("--to", args->to, "Goal region id (e.g. r4)")->required();
  cmd->add_option("--obstacles", args->obstacles, "Extra obstacles, YAML (formats/obstacles.md)");
  cmd->add_option(
      "--align", args->align,
      "Alignment file (formats/alignment.md): plan in its world (cloud) frame, "
      "T_world_sketch = T_sketch_cloud^-1; --from, obstacles and outputs in that frame");
  cmd->add_option("-o,--output", args->output, "Plan to write (JSON, formats/plan.md)")->required();
  cmd->add_option("--png", args->png, "Picture of the plan to write (.png)");
  cmd->add_option("--goal", args->goal,
                  "Aim at the region's task point or its entrance: task | entrance (default task)");
  cmd->add_option("--dt", args->dt_s, "Time step of the velocity profile, s (default 0.1)");
  cmd->add_option("--v-max", args->v_max_mps, "Speed limit, m/s (default 1.5)");
  cmd->add_option("--a-max", args->a_max_mps2, "Acceleration limit, m/s^2 (default 2)");
  cmd->add_option("--scale", args->scale, "PNG pixels per metre (default 40)");
  cmd->add_option("--max-iterations", args->max_iterations,
                  "L-BFGS iteration limit per floor (default 1000)");
  CLI::Option* resolution =
      cmd->add_option("--resolution", args->resolution_m,
                      "Cell size of the planning grid, m (default 0.05, or for a floor too large "
                      "for --max-cells at 0.05 the finest that fits, with a warning); coarser "
                      "plans large floors faster and in less memory");
  cmd->add_option("--max-cells", args->max_cells,
                  "Largest planning grid per floor, cells (default 134217728 = 2^27, about 6.5 "
                  "GB); a floor needing more at the default resolution is planned coarser, at "
                  "a given --resolution it is refused");
  cmd->callback([args, resolution, &outcome]() {
    args->resolution_given = resolution->count() > 0;
    outcome.status = Run(*args);
  });
}

}  // namespace sketchnav::tools
