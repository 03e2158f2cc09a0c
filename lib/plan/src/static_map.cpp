#include "sketchnav/plan/static_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "sketchnav/core/format.hpp"
#include "sketchnav/core/internal/option_format.hpp"
#include "sketchnav/core/json_util.hpp"
#include "sketchnav/plan/pipeline.hpp"

namespace sketchnav::plan {
namespace {

using core::internal::Num;

std::string Idx(const std::string& key, std::size_t i) {
  return key + "[" + std::to_string(i) + "]";
}

core::Result<core::Vec2> YamlPoint(const YAML::Node& n, const std::string& path) {
  SKETCHNAV_ASSIGN_OR_RETURN(std::vector<double> v, core::YamlNumbers(n, path));
  if (v.size() != 2) {
    return core::BadInput(path + ": expected [x, y] (2 numbers), got " + std::to_string(v.size()));
  }
  return core::Vec2(v[0], v[1]);
}

std::string FloorList(const graph::RegionGraph& graph) {
  std::string s;
  for (const graph::Floor& f : graph.floors) s += (s.empty() ? "" : ", ") + f.id;
  return s;
}

core::Result<StaticObstacle> ObstacleIn(const YAML::Node& n, const std::string& path,
                                        const graph::RegionGraph& graph) {
  SKETCHNAV_ASSIGN_OR_RETURN(core::YamlMap m, core::YamlMap::Make(n, path));
  StaticObstacle o;
  const bool box = m.Has("box");
  const bool circle = m.Has("circle");
  if (box == circle) return core::BadInput(path + ": give exactly one of box and circle");
  if (box) {
    SKETCHNAV_ASSIGN_OR_RETURN(YAML::Node b, m.Get("box"));
    SKETCHNAV_ASSIGN_OR_RETURN(core::YamlMap bm, core::YamlMap::Make(b, m.PathOf("box")));
    SKETCHNAV_ASSIGN_OR_RETURN(YAML::Node lo, bm.Get("min"));
    SKETCHNAV_ASSIGN_OR_RETURN(o.min_m, YamlPoint(lo, bm.PathOf("min")));
    SKETCHNAV_ASSIGN_OR_RETURN(YAML::Node hi, bm.Get("max"));
    SKETCHNAV_ASSIGN_OR_RETURN(o.max_m, YamlPoint(hi, bm.PathOf("max")));
    SKETCHNAV_RETURN_IF_ERROR(bm.Finish());
    if (!(o.min_m.x() < o.max_m.x() && o.min_m.y() < o.max_m.y())) {
      return core::BadInput(bm.PathOf("max") + ": [" + Num(o.max_m.x()) + ", " + Num(o.max_m.y()) +
                            "] must exceed min [" + Num(o.min_m.x()) + ", " + Num(o.min_m.y()) +
                            "] on both axes");
    }
  } else {
    o.shape = StaticObstacle::Shape::kCircle;
    SKETCHNAV_ASSIGN_OR_RETURN(YAML::Node c, m.Get("circle"));
    SKETCHNAV_ASSIGN_OR_RETURN(core::YamlMap cm, core::YamlMap::Make(c, m.PathOf("circle")));
    SKETCHNAV_ASSIGN_OR_RETURN(YAML::Node ce, cm.Get("center"));
    SKETCHNAV_ASSIGN_OR_RETURN(o.center_m, YamlPoint(ce, cm.PathOf("center")));
    SKETCHNAV_ASSIGN_OR_RETURN(o.radius_m, cm.Number("radius"));
    SKETCHNAV_RETURN_IF_ERROR(cm.Finish());
    if (!(o.radius_m > 0.0)) {
      return core::BadInput(cm.PathOf("radius") + ": " + Num(o.radius_m) + " must be > 0");
    }
  }
  if (m.Has("floor")) {
    SKETCHNAV_ASSIGN_OR_RETURN(o.floor, m.String("floor"));
    if (graph.FindFloor(o.floor) == nullptr) {
      return core::BadInput(m.PathOf("floor") + ": \"" + o.floor +
                            "\" is not a floor of the graph (" + FloorList(graph) + ")");
    }
  } else if (graph.floors.size() == 1) {
    o.floor = graph.floors.front().id;
  } else {
    return core::BadInput(path + ".floor: missing (the graph has floors " + FloorList(graph) + ")");
  }
  SKETCHNAV_RETURN_IF_ERROR(m.Finish());
  return o;
}

}  // namespace

core::Result<std::vector<StaticObstacle>> ReadObstaclesFile(const std::string& path,
                                                            const graph::RegionGraph& graph) {
  auto parse = [&graph](const YAML::Node& root) -> core::Result<std::vector<StaticObstacle>> {
    SKETCHNAV_ASSIGN_OR_RETURN(core::YamlMap m, core::YamlMap::Make(root, ""));
    SKETCHNAV_ASSIGN_OR_RETURN(YAML::Node list, m.Get("obstacles"));
    if (!list.IsSequence()) return core::BadInput("obstacles: expected a list");
    std::vector<StaticObstacle> out;
    for (std::size_t i = 0; i < list.size(); ++i) {
      SKETCHNAV_ASSIGN_OR_RETURN(StaticObstacle o, ObstacleIn(list[i], Idx("obstacles", i), graph));
      out.push_back(std::move(o));
    }
    SKETCHNAV_RETURN_IF_ERROR(m.Finish());
    return out;
  };
  SKETCHNAV_ASSIGN_OR_RETURN(YAML::Node root, core::LoadYamlFile(path));
  core::Result<std::vector<StaticObstacle>> r = parse(root);
  if (!r.ok()) return r.status().WithFile(path);
  return r;
}

core::Status StaticMapOptions::Validate() const {
  if (core::Status s = structural.Validate(); !s.ok()) {
    return core::BadInput("structural." + s.message());
  }
  if (core::Status s = inflation.Validate(); !s.ok()) {
    return core::BadInput("inflation." + s.message());
  }
  if (core::Status s = plan_cost.Validate(); !s.ok()) {
    return core::BadInput("plan_cost." + s.message());
  }
  if (structural.c_lethal != inflation.c_lethal || structural.c_lethal != plan_cost.c_lethal) {
    return core::BadInput("c_lethal: structural, inflation and plan_cost must agree (" +
                          Num(structural.c_lethal) + " / " + Num(inflation.c_lethal) + " / " +
                          Num(plan_cost.c_lethal) + ")");
  }
  return core::Status::Ok();
}

core::Result<core::Pose2> LevelPose2(const core::Pose3& T) {
  const Eigen::Vector4d q = T.rotation.coeffs();
  if (!T.translation_m.allFinite() || !q.allFinite() || !(q.norm() > 0.0)) {
    return core::BadInput("T_world_sketch: not finite");
  }
  const Eigen::Matrix3d R = T.rotation.normalized().toRotationMatrix();
  // The tilt: the angle between the rotated z axis and z.
  const double tilt = std::acos(std::clamp(R(2, 2), -1.0, 1.0));
  if (tilt > 1e-9) {
    return core::BadInput("T_world_sketch: tilts the floors by " + core::FormatNumber(tilt) +
                          " rad; only rotations about z are allowed");
  }
  core::Pose2 p;
  p.x_m = T.translation_m.x();
  p.y_m = T.translation_m.y();
  p.yaw_rad = std::atan2(R(1, 0), R(0, 0));
  return p;
}

core::Result<FloorMap> BuildFloorMap(const graph::RegionGraph& graph, const std::string& floor,
                                     const std::vector<StaticObstacle>& obstacles,
                                     const StaticMapOptions& options) {
  return BuildFloorMap(graph, floor, obstacles, core::Pose3::Identity(), options);
}

core::Result<FloorMap> BuildFloorMap(const graph::RegionGraph& graph, const std::string& floor,
                                     const std::vector<StaticObstacle>& obstacles,
                                     const core::Pose3& T_world_sketch,
                                     const StaticMapOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  SKETCHNAV_ASSIGN_OR_RETURN(const core::Pose2 planar, LevelPose2(T_world_sketch));
  FloorMap m;
  m.floor = floor;
  m.T_world_sketch = T_world_sketch;
  SKETCHNAV_ASSIGN_OR_RETURN(m.structural,
                             map::BuildStructuralLayer(graph, floor, planar, options.structural));
  const graph::Floor* f = graph.FindFloor(floor);
  SKETCHNAV_CHECK(f != nullptr);  // BuildStructuralLayer refused unknown floors
  const double z0 = T_world_sketch.translation_m.z();
  m.floor_z_m = z0 + f->elevation_m;
  m.ceiling_z_m = z0 + f->elevation_m + f->ceiling_m;
  m.flight_z_m = z0 + f->elevation_m + f->flight_height_m;

  const float lethal = static_cast<float>(options.structural.c_lethal);
  m.occupied = m.structural.cost;
  const map::GridGeometry& geo = m.occupied.geometry();
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const StaticObstacle& o = obstacles[i];
    if (o.floor != floor) continue;
    std::size_t cells = 0;  // cell centres the obstacle covers
    if (o.shape == StaticObstacle::Shape::kBox) {
      core::Polygon box;
      box.outer = {o.min_m, core::Vec2(o.max_m.x(), o.min_m.y()), o.max_m,
                   core::Vec2(o.min_m.x(), o.max_m.y())};
      map::FillPolygon(
          box, lethal,
          [&cells](float) {
            ++cells;
            return true;
          },
          &m.occupied);
    } else {
      const core::Vec2 r(o.radius_m, o.radius_m);
      const map::CellWindow w = geo.WindowOf(o.center_m - r, o.center_m + r);
      for (int y = w.y_min; y < w.y_max; ++y) {
        for (int x = w.x_min; x < w.x_max; ++x) {
          if ((geo.CellCenter({x, y}) - o.center_m).norm() <= o.radius_m) {
            m.occupied.at(x, y) = lethal;
            ++cells;
          }
        }
      }
    }
    if (cells == 0) m.obstacles_without_cells.push_back(i);
  }
  map::OccupancyGrid occupancy(geo, 0);
  for (std::size_t i = 0; i < occupancy.size(); ++i) {
    occupancy[i] = m.occupied[i] >= lethal ? 1 : 0;
  }
  // docs/method.md sec. 2: C_base = min(C_lethal, C_obs + C_inf); one time step, so C_dyn = C_base.
  m.c_dyn = map::ComputeBaseCost(occupancy, geo.Full(), options.inflation);
  SKETCHNAV_ASSIGN_OR_RETURN(m.c_plan,
                             map::ComputePlanCost(m.occupied, m.c_dyn, options.plan_cost));
  m.distance_m = std::make_shared<const map::Grid2D<float>>(
      LethalDistance(m.occupied, options.structural.c_lethal));
  m.field = MakeExtrudedDistanceField(m.distance_m, m.floor_z_m, m.ceiling_z_m);

  auto index = std::make_shared<graph::WallSegmentIndex>();
  for (const graph::Wall& w : graph.walls) {
    if (w.floor != floor) continue;
    for (std::size_t i = 0; i + 1 < w.points.size(); ++i) {
      index->Add({planar * w.points[i], planar * w.points[i + 1]});
    }
  }
  m.walls = index;
  for (const StaticObstacle& o : obstacles) {
    if (o.floor == floor) m.floor_obstacles.push_back(o);
  }
  m.wall_clearance = [walls = m.walls, obstacles = m.floor_obstacles, z0 = m.floor_z_m,
                      z1 = m.ceiling_z_m](const core::Vec3& p) {
    DistanceSample s;
    s.distance_m =
        std::min({ExactPlanarClearance(*walls, obstacles, p.head<2>()), p.z() - z0, z1 - p.z()});
    if (!p.allFinite()) s.distance_m = std::numeric_limits<double>::quiet_NaN();
    return s;
  };
  return m;
}

double ExactPlanarClearance(const graph::WallSegmentIndex& walls,
                            const std::vector<StaticObstacle>& obstacles, const core::Vec2& p) {
  double d = walls.Distance(p);
  for (const StaticObstacle& o : obstacles) {
    if (o.shape == StaticObstacle::Shape::kBox) {
      const core::Vec2 out = (o.min_m - p).cwiseMax(p - o.max_m).cwiseMax(0.0);
      d = std::min(d, out.norm());
    } else {
      d = std::min(d, std::max(0.0, (p - o.center_m).norm() - o.radius_m));
    }
  }
  return d;
}

}  // namespace sketchnav::plan
