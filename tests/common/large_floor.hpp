#pragma once
// A large synthetic office floor and a simulated 2D scan in it, for the tests and benchmarks of
// floors far larger than the samples (issue 17: a 250 m x 200 m building aligned and planned with
// default options). Header-only; the target links sketchnav::sketch, sketchnav::sim and
// sketchnav::align.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/fixtures/synth.hpp"
#include "sketchnav/graph/region_graph.hpp"
#include "sketchnav/io/cloud.hpp"
#include "sketchnav/sim/lidar.hpp"

namespace sketchnav::testing {

/// An office floor of `wings` corridor wings with `rooms_per_side` offices (3 to 6 m wide) on each
/// side, joined by a spine corridor (fixtures::GenerateBuilding, layout office_corridor, 0.15 m
/// walls, seed 17). 16 wings of 55 rooms: about 250 m x 200 m, 1800 offices.
inline fixtures::SynthBuilding LargeOffice(int wings, int rooms_per_side) {
  fixtures::SynthParams p;
  p.layout = fixtures::SynthLayout::kOfficeCorridor;
  p.wings = wings;
  p.rooms_per_side = rooms_per_side;
  p.wall_thickness_m = 0.15;
  return fixtures::GenerateBuilding(p, 17);
}

/// The building's wall faces (fixtures::BuildingWallFaces: what a range sensor sees) as the walls
/// of floor f0 of a region graph without regions: all that align needs of a sketch.
inline graph::RegionGraph WallGraph(const fixtures::SynthBuilding& b) {
  graph::RegionGraph g;
  graph::Floor f;
  f.id = "f0";
  f.name = "ground";
  g.floors.push_back(f);
  for (const graph::WallSegment& s : fixtures::BuildingWallFaces(b)) {
    g.walls.push_back({"f0", {s.a, s.b}});
  }
  return g;
}

/// A scan of `b` with its true pose.
struct LargeFloorScan {
  io::Cloud cloud;                ///< Sensor frame (z = 0: the scan plane).
  core::Pose2 T_building_sensor;  ///< Ground truth (building = sketch frame).
};

/// A 2D LiDAR scan (1440 beams, 30 m range, 2 cm noise, 10 % outliers, seed 7) from the middle of
/// the corridor of wing `wing` (its centre line, at x = `x_share` of the corridor's length),
/// heading `yaw_rad`. A corridor shows 30 m of doors each way: a pattern no other place of the
/// floor repeats (room widths are random), unlike the inside of one office.
inline LargeFloorScan ScanFromCorridor(const fixtures::SynthBuilding& b, int wing, double x_share,
                                       double yaw_rad) {
  const std::string name = "Corridor " + std::to_string(wing + 1);
  const fixtures::SynthSpace* corridor = nullptr;
  for (const fixtures::SynthSpace& s : b.spaces) {
    if (s.name == name) corridor = &s;
  }
  LargeFloorScan scan;
  if (corridor == nullptr) return scan;
  const core::Box2 box = core::BoundingBox(corridor->outline);
  const core::Vec2 at(box.min.x() + x_share * (box.max.x() - box.min.x()),
                      0.5 * (box.min.y() + box.max.y()));
  sim::World world;
  world.walls = fixtures::BuildingWallFaces(b);
  world.floor_z_m = -1.5;
  world.ceiling_z_m = 1.5;
  sim::LidarOptions lidar;
  lidar.outlier_fraction = 0.10;
  lidar.seed = 7;
  core::Result<sim::Lidar> sensor = sim::Lidar::Create(world, lidar);
  if (!sensor.ok()) return scan;
  const core::Pose3 T_world_sensor{
      Eigen::Vector3d(at.x(), at.y(), 0.0),
      Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()))};
  scan.cloud.points = sensor->Cast(T_world_sensor).points_sensor;
  scan.T_building_sensor = core::Pose2{at.x(), at.y(), yaw_rad};
  return scan;
}

}  // namespace sketchnav::testing
