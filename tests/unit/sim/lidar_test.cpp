// LiDAR simulator (lib/sim/src/lidar.cpp): exact ranges in tiny worlds, occlusion, floor and
// ceiling returns, determinism, option checks.

#include "sketchnav/sim/lidar.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "sketchnav/core/rng.hpp"

namespace sketchnav::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// A 10 m x 6 m box room, corners (0, 0) and (10, 6), floor at z = 2, ceiling at z = 5.
World BoxRoom() {
  World w;
  const core::Vec2 c[4] = {{0, 0}, {10, 0}, {10, 6}, {0, 6}};
  for (int i = 0; i < 4; ++i) w.walls.push_back({c[i], c[(i + 1) % 4]});
  w.floor_z_m = 2.0;
  w.ceiling_z_m = 5.0;
  return w;
}

core::Pose3 PoseAt(double x, double y, double z, double yaw = 0.0) {
  core::Pose3 p;
  p.translation_m = {x, y, z};
  p.rotation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
  return p;
}

LidarOptions Exact() {
  LidarOptions o;
  o.noise_sigma_m = 0.0;
  return o;
}

Lidar Make(World w, const LidarOptions& o) {
  core::Result<Lidar> l = Lidar::Create(std::move(w), o);
  EXPECT_TRUE(l.ok()) << l.status().ToString();
  return std::move(l).value();
}

TEST(LidarOptions, DefaultOptionsAreValid) {
  EXPECT_TRUE(LidarOptions{}.Validate().ok());
  EXPECT_TRUE(Vlp16Options().Validate().ok());
  EXPECT_EQ(Vlp16Options().vertical_angles_rad.size(), 16u);
}

TEST(LidarOptions, BadValuesNameFieldValueAndRule) {
  LidarOptions o;
  o.beams = 0;
  EXPECT_EQ(o.Validate().message(), "beams = 0: must be >= 1");
  o = {};
  o.max_range_m = 0.05;
  EXPECT_EQ(o.Validate().message(), "max_range_m = 0.05: must be > min_range_m and finite");
  o = {};
  o.outlier_fraction = 1.0;
  EXPECT_EQ(o.Validate().message(), "outlier_fraction = 1: must be in [0, 1)");
  o = {};
  o.vertical_angles_rad = {0.0, 2.0};
  EXPECT_EQ(o.Validate().message(), "vertical_angles_rad[1] = 2: must be in (-pi/2, pi/2)");
  o = {};
  o.grid_cell_m = -1;
  EXPECT_EQ(o.Validate().message(), "grid_cell_m = -1: must be > 0 and finite");
  World w = BoxRoom();
  w.ceiling_z_m = 1.0;
  const core::Result<Lidar> l = Lidar::Create(w, LidarOptions{});
  ASSERT_FALSE(l.ok());
  EXPECT_EQ(l.status().message(), "world: ceiling_z_m = 1: must be above floor_z_m = 2");
}

TEST(Lidar, BeamAgainstKnownWallGivesExactRange) {
  // Small cells so the ray crosses many of them before reaching the wall.
  LidarOptions o = Exact();
  o.grid_cell_m = 0.37;
  const Lidar lidar = Make(BoxRoom(), o);
  HitKind kind = HitKind::kOutlier;
  EXPECT_NEAR(lidar.Raycast({3, 2, 3}, {1, 0, 0}, &kind), 7.0, 1e-12);
  EXPECT_EQ(kind, HitKind::kWall);
  EXPECT_NEAR(lidar.Raycast({3, 2, 3}, {-1, 0, 0}), 3.0, 1e-12);
  EXPECT_NEAR(lidar.Raycast({3, 2, 3}, {0, 1, 0}), 4.0, 1e-12);
  // 45 degrees towards +x +y: y = 6 is reached at x = 7, 4 * sqrt(2) m away.
  const Eigen::Vector3d diag = Eigen::Vector3d(1, 1, 0).normalized();
  EXPECT_NEAR(lidar.Raycast({3, 2, 3}, diag), 4.0 * std::sqrt(2.0), 1e-12);
  // From outside the room the first wall met is the near one.
  EXPECT_NEAR(lidar.Raycast({-4, 3, 3}, {1, 0, 0}), 4.0, 1e-12);
  // Nothing within range.
  LidarOptions short_range = o;
  short_range.max_range_m = 2.0;
  EXPECT_LT(Make(BoxRoom(), short_range).Raycast({3, 2, 3}, {1, 0, 0}), 0.0);
}

TEST(Lidar, ScanOfBoxRoomLiesOnItsWalls) {
  LidarOptions o = Exact();
  o.beams = 720;
  const Lidar lidar = Make(BoxRoom(), o);
  const core::Pose3 T = PoseAt(4, 2.5, 3.5, 0.3);
  const Scan scan = lidar.Cast(T);
  ASSERT_EQ(scan.points_sensor.size(), 720u);
  EXPECT_EQ(scan.misses, 0u);
  for (const Eigen::Vector3d& p : scan.points_sensor) {
    const Eigen::Vector3d w = T * p;
    const double d =
        std::min({std::abs(w.x()), std::abs(w.x() - 10), std::abs(w.y()), std::abs(w.y() - 6)});
    ASSERT_LT(d, 1e-9) << w.transpose();
    ASSERT_NEAR(w.z(), 3.5, 1e-12);
  }
}

// The grid walk must find the same first wall as testing every segment: random walls at every
// angle, rays from inside and outside the grid, several cell sizes.
TEST(Lidar, GridWalkAgreesWithBruteForce) {
  core::Rng rng(3);
  World w;
  w.floor_z_m = -10;
  w.ceiling_z_m = 10;
  for (int i = 0; i < 150; ++i) {
    const core::Vec2 a(rng.Uniform(-20, 20), rng.Uniform(-15, 15));
    const double len = rng.Uniform(0.1, 8.0), th = rng.Uniform(-kPi, kPi);
    w.walls.push_back({a, a + len * core::Vec2(std::cos(th), std::sin(th))});
  }
  for (double cell : {0.3, 1.0, 4.0}) {
    LidarOptions o = Exact();
    o.grid_cell_m = cell;
    o.max_range_m = 60;
    const Lidar lidar = Make(w, o);
    for (int k = 0; k < 3000; ++k) {
      const Eigen::Vector3d origin(rng.Uniform(-30, 30), rng.Uniform(-25, 25), 0.0);
      const double th = rng.Uniform(-kPi, kPi);
      const Eigen::Vector3d dir(std::cos(th), std::sin(th), 0.0);
      double best = -1.0;
      for (const graph::WallSegment& s : w.walls) {
        const core::Vec2 e = s.b - s.a, h(dir.x(), dir.y()), ao = s.a - origin.head<2>();
        const double den = h.x() * e.y() - h.y() * e.x();
        if (std::abs(den) < 1e-15) continue;
        const double t = (ao.x() * e.y() - ao.y() * e.x()) / den;
        const double u = (ao.x() * h.y() - ao.y() * h.x()) / den;
        if (t >= 0 && t <= 60 && u >= 0 && u <= 1 && (best < 0 || t < best)) best = t;
      }
      const double got = lidar.Raycast(origin, dir);
      ASSERT_NEAR(got, best, 1e-9) << "cell " << cell << " ray " << k;
    }
  }
}

TEST(Lidar, BoxAndCylinderOcclude) {
  World w = BoxRoom();
  w.boxes.push_back({{5, 1, 2}, {6, 3, 3.5}});
  w.cylinders.push_back({{3, 5}, 0.25, 2.0, 3.8});
  const Lidar lidar = Make(w, Exact());
  HitKind kind = HitKind::kWall;
  EXPECT_NEAR(lidar.Raycast({3, 2, 3}, {1, 0, 0}, &kind), 2.0, 1e-12);
  EXPECT_EQ(kind, HitKind::kBox);
  // Above the box the wall is visible again.
  EXPECT_NEAR(lidar.Raycast({3, 2, 4}, {1, 0, 0}, &kind), 7.0, 1e-12);
  EXPECT_EQ(kind, HitKind::kWall);
  // The person 3 m north of the sensor, radius 0.25.
  EXPECT_NEAR(lidar.Raycast({3, 2, 3}, {0, 1, 0}, &kind), 2.75, 1e-12);
  EXPECT_EQ(kind, HitKind::kCylinder);
  // Looking down onto the person's head (cap at z = 3.8).
  EXPECT_NEAR(lidar.Raycast({3, 5, 4.8}, {0, 0, -1}, &kind), 1.0, 1e-12);
  EXPECT_EQ(kind, HitKind::kCylinder);
}

TEST(Lidar, ThreeDimensionalLidarHitsFloorAndCeilingAtTheirHeights) {
  World w = BoxRoom();
  // A large room so the steep channels reach floor and ceiling before the walls.
  for (graph::WallSegment& s : w.walls) {
    s.a *= 10.0;
    s.b *= 10.0;
  }
  LidarOptions o = Vlp16Options();
  o.noise_sigma_m = 0.0;
  o.beams = 360;
  const Lidar lidar = Make(w, o);
  const core::Pose3 T = PoseAt(50, 30, 3.2);
  const Scan scan = lidar.Cast(T);
  int floor = 0, ceiling = 0;
  for (std::size_t i = 0; i < scan.points_sensor.size(); ++i) {
    const Eigen::Vector3d p = T * scan.points_sensor[i];
    if (scan.kinds[i] == HitKind::kFloor) {
      ++floor;
      ASSERT_NEAR(p.z(), 2.0, 1e-9);
    } else if (scan.kinds[i] == HitKind::kCeiling) {
      ++ceiling;
      ASSERT_NEAR(p.z(), 5.0, 1e-9);
    }
  }
  // Channel -15 deg meets the floor 1.2 / tan(15 deg) = 4.48 m away, well inside the room;
  // +15 deg meets the ceiling 1.8 / tan(15 deg) = 6.7 m away. Every beam of those channels does.
  EXPECT_GE(floor, 360);
  EXPECT_GE(ceiling, 360);
  HitKind kind = HitKind::kWall;
  const double el = -15.0 * kPi / 180.0;
  EXPECT_NEAR(lidar.Raycast({50, 30, 3.2}, {std::cos(el), 0, std::sin(el)}, &kind),
              1.2 / std::sin(15.0 * kPi / 180.0), 1e-9);
  EXPECT_EQ(kind, HitKind::kFloor);
}

TEST(Lidar, SameSeedSameCloudOtherSeedOtherCloud) {
  LidarOptions o;  // 2 cm noise
  o.outlier_fraction = 0.2;
  o.dropout_fraction = 0.05;
  const Lidar a = Make(BoxRoom(), o);
  const Scan s1 = a.Cast(PoseAt(4, 3, 3), 5);
  const Scan s2 = a.Cast(PoseAt(4, 3, 3), 5);
  ASSERT_EQ(s1.points_sensor.size(), s2.points_sensor.size());
  EXPECT_EQ(0, std::memcmp(s1.points_sensor.data(), s2.points_sensor.data(),
                           s1.points_sensor.size() * sizeof(Eigen::Vector3d)));
  const Scan s3 = a.Cast(PoseAt(4, 3, 3), 6);
  EXPECT_NE(s1.points_sensor.front(), s3.points_sensor.front());
  o.seed = 2;
  const Scan s4 = Make(BoxRoom(), o).Cast(PoseAt(4, 3, 3), 5);
  EXPECT_NE(s1.points_sensor.front(), s4.points_sensor.front());
}

TEST(Lidar, NoiseOutliersAndDropoutHaveTheRequestedRates) {
  LidarOptions o;
  o.beams = 20000;
  o.outlier_fraction = 0.25;
  o.dropout_fraction = 0.1;
  const Lidar lidar = Make(BoxRoom(), o);
  const core::Pose3 T = PoseAt(4, 3, 3);
  const Scan scan = lidar.Cast(T);
  // Binomial standard deviations: dropout sqrt(20000 * 0.1 * 0.9) = 42, outliers about 55.
  EXPECT_NEAR(static_cast<double>(scan.dropped), 2000.0, 5 * 42.0);
  std::size_t outliers = 0;
  double sum_sq = 0.0;
  std::size_t wall = 0;
  for (std::size_t i = 0; i < scan.points_sensor.size(); ++i) {
    if (scan.kinds[i] == HitKind::kOutlier) {
      ++outliers;
      continue;
    }
    const Eigen::Vector3d d = scan.points_sensor[i].normalized();
    const double truth = lidar.Raycast(T.translation_m, d);
    const double e = scan.points_sensor[i].norm() - truth;
    sum_sq += e * e;
    ++wall;
  }
  EXPECT_NEAR(static_cast<double>(outliers) / scan.points_sensor.size(), 0.25, 0.015);
  // Sample sigma of ~13500 normals: within 3 % of 0.02 m.
  EXPECT_NEAR(std::sqrt(sum_sq / wall), 0.02, 0.0006);
}

TEST(Lidar, LimitedFieldOfViewSeesOnlyAhead) {
  LidarOptions o = Exact();
  o.beams = 91;
  o.fov_rad = kPi / 2;  // -45 .. +45 deg
  const Lidar lidar = Make(BoxRoom(), o);
  const Scan scan = lidar.Cast(PoseAt(3, 3, 3, kPi));  // facing -x
  ASSERT_EQ(scan.points_sensor.size(), 91u);
  for (const Eigen::Vector3d& p : scan.points_sensor) ASSERT_GT(p.x(), 0.0);
  // The middle beam looks straight ahead onto the wall x = 0, 3 m away.
  EXPECT_NEAR(scan.points_sensor[45].x(), 3.0, 1e-12);
}

TEST(Lidar, WorldFromGraphUsesFloorHeights) {
  graph::RegionGraph g;
  graph::Floor f;
  f.id = "f1";
  f.elevation_m = 3.0;
  f.ceiling_m = 2.5;
  g.floors.push_back(f);
  graph::Region r;
  r.id = "r1";
  r.floor = "f1";
  r.polygon.outer = {{0, 0}, {4, 0}, {4, 3}, {0, 3}};
  r.area_m2 = 12;
  r.task_point = {2, 1.5};
  g.regions.push_back(r);
  const core::Result<World> w = WorldFromGraph(g, "f1");
  ASSERT_TRUE(w.ok()) << w.status().ToString();
  EXPECT_EQ(w->walls.size(), 4u);
  EXPECT_EQ(w->floor_z_m, 3.0);
  EXPECT_EQ(w->ceiling_z_m, 5.5);
  EXPECT_FALSE(WorldFromGraph(g, "nope").ok());
}

}  // namespace
}  // namespace sketchnav::sim
