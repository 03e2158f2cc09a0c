// Change detection quality (issue 3, "Changes"): simulated scans (lib/sim) of the samples in
// which the building differs from the sketch - boxes and people that the sketch does not have,
// an interior wall that is gone, a doorway closed by a box - analysed by DetectChanges from the
// true pose (the stage alone) and from Align's pose (no initial guess: the whole chain of
// `sketchnav align --changes`). Prints one Markdown table for scripts/bench.sh.
// Usage: changes_quality [SCANS_PER_CASE]   (default 20; samples via SKETCHNAV_SOURCE_DIR).
// CHANGES_QUALITY_VERBOSE=1 in the environment prints every false report to stderr.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_util.hpp"
#include "sketchnav/align/align.hpp"
#include "sketchnav/align/changes.hpp"
#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/rng.hpp"
#include "sketchnav/graph/walls.hpp"
#include "sketchnav/sim/lidar.hpp"

namespace {

using namespace sketchnav;  // NOLINT: a benchmark program
constexpr double kPi = 3.14159265358979323846;

enum class Change { kObstacles, kRemovedWall, kBlockedPortal };

struct Case {
  std::string name;
  std::string sample;
  Change change = Change::kObstacles;
  bool lidar_3d = false;
};

/// A truth obstacle's footprint (axis-aligned box of the box or the person's cylinder).
struct Footprint {
  core::Vec2 min = core::Vec2::Zero();
  core::Vec2 max = core::Vec2::Zero();
};

/// Distance (m) from `p` to the footprint rectangle; 0 inside.
double DistanceTo(const Footprint& f, const core::Vec2& p) {
  const double dx = std::max({f.min.x() - p.x(), 0.0, p.x() - f.max.x()});
  const double dy = std::max({f.min.y() - p.y(), 0.0, p.y() - f.max.y()});
  return std::hypot(dx, dy);
}

bool Overlaps(const Footprint& f, const align::Obstacle& o, double margin) {
  return o.min_m.x() - margin <= f.max.x() && o.max_m.x() + margin >= f.min.x() &&
         o.min_m.y() - margin <= f.max.y() && o.max_m.y() + margin >= f.min.y();
}

/// Tallies of one case and one pose source over all scans.
struct Tally {
  int scans = 0;
  int visible = 0;         // truth obstacles with >= min_cluster_points returns
  int found = 0;           // ... of them matched by a reported obstacle
  int reported = 0;        // reported obstacles
  int reported_true = 0;   // ... of them overlapping a truth obstacle
  int changed = 0;         // scans with a removed wall / blocked portal to find
  int changed_found = 0;   // ... where it was found
  int false_walls = 0;     // removed walls reported where the wall stands
  int false_portals = 0;   // blocked portals reported where the opening is free
  int failed = 0;          // Align or DetectChanges returned an error
  int ambiguous = 0;       // Align flagged its pose ambiguous
  std::vector<double> cpu_ms;
};

/// Wall pieces of the sketch with a region of `floor` on both sides, one of them `room`, at least
/// 1 m long: the walls that can be gone in the building.
std::vector<std::size_t> InteriorWallsOf(const graph::RegionGraph& g, const std::string& floor,
                                         const graph::Region& room,
                                         const std::vector<graph::WallSegment>& walls) {
  auto region_at = [&](const core::Vec2& p) -> const graph::Region* {
    for (const graph::Region& r : g.regions) {
      if (r.floor == floor && core::PolygonContains(r.polygon, p)) return &r;
    }
    return nullptr;
  };
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const core::Vec2 d = walls[i].b - walls[i].a;
    if (d.norm() < 1.0) continue;
    const core::Vec2 mid = 0.5 * (walls[i].a + walls[i].b);
    const core::Vec2 n = core::Vec2(-d.y(), d.x()).normalized();
    const graph::Region* left = region_at(mid + 0.3 * n);
    const graph::Region* right = region_at(mid - 0.3 * n);
    if (left != nullptr && right != nullptr && left != right && (left == &room || right == &room)) {
      out.push_back(i);
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const int scans = argc > 1 ? std::atoi(argv[1]) : 20;
  if (scans < 1) {
    std::fprintf(stderr, "usage: changes_quality [SCANS_PER_CASE >= 1]\n");
    return 2;
  }
  const std::string root = std::string(SKETCHNAV_SOURCE_DIR) + "/samples";
  std::vector<bench::SampleGraph> samples;
  for (const auto& [key, path] : std::vector<std::pair<std::string, std::string>>{
           {"six-rooms", "six-rooms/six-rooms.dxf"},
           {"two-floors/first", "two-floors/first.dxf"},
           {"slam-office", "slam-office/slam-office.yaml"}}) {
    core::Result<bench::SampleGraph> s = bench::LoadSampleGraph(root, key, path);
    if (!s.ok()) {
      std::fprintf(stderr, "changes_quality: %s\n", s.status().ToString().c_str());
      return 1;
    }
    samples.push_back(std::move(s).value());
  }
  std::vector<Case> cases;
  for (const bench::SampleGraph& s : samples) {
    cases.push_back({"boxes + people", s.key, Change::kObstacles});
    cases.push_back({"interior wall gone", s.key, Change::kRemovedWall});
    cases.push_back({"doorway closed by a box", s.key, Change::kBlockedPortal});
  }
  cases.push_back({"boxes + people, 3D VLP-16", "six-rooms", Change::kObstacles, true});

  std::printf(
      "| map | case | pose | scans | visible obstacles | obstacle recall | obstacle precision | "
      "change found | false removed walls / scan | false blocked portals / scan | "
      "Align flagged ambiguous | DetectChanges CPU median (ms) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  const align::ChangeOptions change_options;
  int case_index = 0;
  for (const Case& c : cases) {
    ++case_index;
    const bench::SampleGraph* sample = nullptr;
    for (const bench::SampleGraph& s : samples) {
      if (s.key == c.sample) sample = &s;
    }
    const graph::RegionGraph& g = sample->graph;
    const graph::Floor& floor = *g.FindFloor(sample->floor);
    const core::Result<std::vector<graph::WallSegment>> walls =
        graph::FloorWallSegments(g, sample->floor);
    const core::Result<sim::World> base = sim::WorldFromGraph(g, sample->floor);
    if (!walls.ok() || !base.ok()) {
      std::fprintf(stderr, "changes_quality: %s\n",
                   (walls.ok() ? base.status() : walls.status()).ToString().c_str());
      return 1;
    }
    align::AlignOptions align_options;
    if (c.lidar_3d) {
      align_options.mode = align::AlignMode::kXyzYaw;
      align_options.band_half_m = 0.5;
    }
    Tally tally[2];  // [0]: true pose, [1]: Align's pose
    for (int k = 0; k < scans; ++k) {
      core::Rng rng(5000u * case_index + k, 11);
      sim::World world = *base;
      std::vector<const graph::Region*> rooms;
      for (const graph::Region& r : g.regions) {
        if (r.floor != sample->floor) continue;
        if (c.change == Change::kRemovedWall && InteriorWallsOf(g, sample->floor, r, *walls).empty()) {
          continue;
        }
        if (c.change == Change::kBlockedPortal && bench::PortalsOf(g, r.id).empty()) continue;
        rooms.push_back(&r);
      }
      const graph::Region& room =
          *rooms[static_cast<std::size_t>(rng.UniformInt(0, rooms.size() - 1))];
      // Truth obstacles: one box and two people per region, apart from each other and >= 0.4 m
      // from the region's boundary.
      std::vector<Footprint> truth;
      if (c.change == Change::kObstacles) {
        for (const graph::Region& r : g.regions) {
          if (r.floor != sample->floor) continue;
          const double hx = rng.Uniform(0.2, 0.6), hy = rng.Uniform(0.2, 0.6);
          const core::Vec2 p = bench::PointIn(r, rng, std::max(hx, hy) + 0.4);
          world.boxes.push_back({{p.x() - hx, p.y() - hy, world.floor_z_m},
                                 {p.x() + hx, p.y() + hy, world.floor_z_m + rng.Uniform(0.8, 2.0)}});
          truth.push_back({{p.x() - hx, p.y() - hy}, {p.x() + hx, p.y() + hy}});
          for (int q = 0; q < 2; ++q) {
            const double radius = rng.Uniform(0.2, 0.3);
            core::Vec2 pp = bench::PointIn(r, rng, radius + 0.4);
            for (int tries = 0; tries < 20; ++tries) {
              bool apart = true;
              for (const Footprint& f : truth) apart = apart && DistanceTo(f, pp) > radius + 0.3;
              if (apart) break;
              pp = bench::PointIn(r, rng, radius + 0.4);
            }
            world.cylinders.push_back({pp, radius, world.floor_z_m, world.floor_z_m + 1.75});
            truth.push_back({pp - core::Vec2(radius, radius), pp + core::Vec2(radius, radius)});
          }
        }
      }
      std::vector<std::size_t> gone;  // sketch wall pieces absent from the building
      std::string blocked;
      if (c.change == Change::kRemovedWall) {
        const std::vector<std::size_t> candidates =
            InteriorWallsOf(g, sample->floor, room, *walls);
        const std::size_t chosen =
            candidates[static_cast<std::size_t>(rng.UniformInt(0, candidates.size() - 1))];
        // The whole wall goes: every sketch wall piece parallel to the chosen one (within 5 deg:
        // the edges of raster polygons traced from a scan are a little off each other), within
        // a wall thickness of it at both ends and overlapping it along its length (a thick
        // wall's other face, the pieces a raster edge was broken into).
        const graph::WallSegment& w = (*walls)[chosen];
        const core::Vec2 u = (w.b - w.a).normalized();
        const core::Vec2 n(-u.y(), u.x());
        const double len = (w.b - w.a).norm();
        world.walls.clear();
        for (std::size_t i = 0; i < walls->size(); ++i) {
          const graph::WallSegment& o = (*walls)[i];
          const core::Vec2 ou = (o.b - o.a).normalized();
          const double ta = u.dot(o.a - w.a), tb = u.dot(o.b - w.a);
          const bool same_wall = std::abs(ou.dot(n)) < std::sin(5.0 * kPi / 180.0) &&
                                 std::abs(n.dot(o.a - w.a)) < 0.45 &&
                                 std::abs(n.dot(o.b - w.a)) < 0.45 && std::max(ta, tb) > 0.05 &&
                                 std::min(ta, tb) < len - 0.05;
          if (same_wall) {
            gone.push_back(i);
          } else {
            world.walls.push_back(o);
          }
        }
      }
      if (c.change == Change::kBlockedPortal) {
        const std::vector<const graph::Portal*> ps = bench::PortalsOf(g, room.id);
        const graph::Portal& p = *ps[static_cast<std::size_t>(rng.UniformInt(0, ps.size() - 1))];
        blocked = p.id;
        const core::Vec2 lo = p.p0.cwiseMin(p.p1), hi = p.p0.cwiseMax(p.p1);
        world.boxes.push_back({{lo.x() - 0.1, lo.y() - 0.1, world.floor_z_m},
                               {hi.x() + 0.1, hi.y() + 0.1, world.floor_z_m + 2.0}});
      }
      // The sensor: in the room, clear of the obstacles.
      core::Vec2 xy = bench::PointIn(room, rng, 0.5);
      for (int tries = 0; tries < 50; ++tries) {
        bool clear = true;
        for (const Footprint& f : truth) clear = clear && DistanceTo(f, xy) > 0.5;
        for (const sim::BoxObstacle& b : world.boxes) {
          clear = clear && DistanceTo({b.min.head<2>(), b.max.head<2>()}, xy) > 0.5;
        }
        if (clear) break;
        xy = bench::PointIn(room, rng, 0.5);
      }
      const double yaw = rng.Uniform(-kPi, kPi);
      sim::LidarOptions lo = c.lidar_3d ? sim::Vlp16Options() : sim::LidarOptions{};
      lo.max_range_m = 30.0;
      lo.outlier_fraction = 0.1;
      lo.seed = 5000u * case_index + k;
      const core::Result<sim::Lidar> lidar = sim::Lidar::Create(world, lo);
      if (!lidar.ok()) {
        std::fprintf(stderr, "changes_quality: %s\n", lidar.status().ToString().c_str());
        return 1;
      }
      core::Pose3 T_world_sensor;
      T_world_sensor.translation_m = {xy.x(), xy.y(), world.floor_z_m + floor.flight_height_m};
      T_world_sensor.rotation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
      const sim::Scan scan = lidar->Cast(T_world_sensor);
      // Which truth obstacles the scan saw (returns on them, in the analysed height band).
      std::vector<int> hits(truth.size(), 0);
      align::Cloud world_cloud;
      for (std::size_t i = 0; i < scan.points_sensor.size(); ++i) {
        const Eigen::Vector3d w = T_world_sensor.translation_m +
                                  T_world_sensor.rotation * scan.points_sensor[i];
        world_cloud.points.push_back(w);
        if (scan.kinds[i] != sim::HitKind::kBox && scan.kinds[i] != sim::HitKind::kCylinder) {
          continue;
        }
        if (c.lidar_3d && std::abs(w.z() - world.floor_z_m - floor.flight_height_m) >
                              *align_options.band_half_m) {
          continue;
        }
        for (std::size_t t = 0; t < truth.size(); ++t) {
          if (DistanceTo(truth[t], w.head<2>()) < 0.05) ++hits[t];
        }
      }
      // The cloud as a recording gives it: 2D scans in a frame at floor level, 3D ones in the
      // sensor frame (xyz-yaw finds z).
      align::Cloud sensor_cloud;
      sensor_cloud.points = scan.points_sensor;
      if (!c.lidar_3d) {
        for (Eigen::Vector3d& p : sensor_cloud.points) p.z() += floor.elevation_m + floor.flight_height_m;
      }
      for (int source = 0; source < 2; ++source) {
        Tally& t = tally[source];
        ++t.scans;
        Eigen::Matrix4d T_sketch_cloud = Eigen::Matrix4d::Identity();
        const align::Cloud* cloud = &world_cloud;
        if (source == 1) {
          const core::Result<align::AlignmentResult> a =
              align::Align(g, sample->floor, sensor_cloud, align_options);
          if (!a.ok()) {
            if (std::getenv("CHANGES_QUALITY_VERBOSE") != nullptr) {
              std::fprintf(stderr, "changes_quality: %s\n", a.status().ToString().c_str());
            }
            ++t.failed;
            continue;
          }
          T_sketch_cloud = a->best.T_sketch_cloud;
          t.ambiguous += a->ambiguous ? 1 : 0;
          cloud = &sensor_cloud;
        }
        // The scan origin in the sketch frame: the sensor (the world cloud's frame is the
        // sketch's; a recorded cloud's origin is the sensor).
        const Eigen::Vector4d origin =
            source == 0 ? Eigen::Vector4d(xy.x(), xy.y(), 0, 1)
                        : Eigen::Vector4d(T_sketch_cloud * Eigen::Vector4d(0, 0, 0, 1));
        // Band after the transform: xyz-yaw finds the cloud's height, the band is the floor's.
        const align::Cloud in_sketch = align::SelectBand(
            align::TransformCloud(*cloud, T_sketch_cloud), floor, align_options.band_half_m);
        const double t0 = bench::CpuSeconds();
        const core::Result<align::ChangeReport> report = align::DetectChanges(
            g, sample->floor, *walls, in_sketch, origin.head<2>(), change_options);
        t.cpu_ms.push_back(1e3 * (bench::CpuSeconds() - t0));
        if (!report.ok()) {
          ++t.failed;
          continue;
        }
        for (std::size_t i = 0; i < truth.size(); ++i) {
          if (hits[i] < change_options.min_cluster_points) continue;
          ++t.visible;
          for (const align::Obstacle& o : report->obstacles) {
            if (Overlaps(truth[i], o, 0.1)) {
              ++t.found;
              break;
            }
          }
        }
        for (const align::Obstacle& o : report->obstacles) {
          ++t.reported;
          bool real = false;
          for (const Footprint& f : truth) real = real || Overlaps(f, o, 0.1);
          t.reported_true += real ? 1 : 0;
          if (!real && std::getenv("CHANGES_QUALITY_VERBOSE") != nullptr) {
            std::fprintf(stderr,
                         "%s %s scan %d: false obstacle at %.2f %.2f (%.2f x %.2f m, %zu points, "
                         "%.2f m from the sensor)\n",
                         c.sample.c_str(), c.name.c_str(), k, o.centroid_m.x(), o.centroid_m.y(),
                         o.max_m.x() - o.min_m.x(), o.max_m.y() - o.min_m.y(), o.points,
                         (o.centroid_m - origin.head<2>()).norm());
          }
        }
        bool found = false;
        for (const align::RemovedWall& w : report->removed_walls) {
          if (std::find(gone.begin(), gone.end(), w.wall_index) != gone.end()) {
            found = true;
          } else {
            ++t.false_walls;
            if (std::getenv("CHANGES_QUALITY_VERBOSE") != nullptr) {
              std::fprintf(stderr,
                           "%s %s scan %d: false removed wall (%.2f %.2f)-(%.2f %.2f); sensor at "
                           "%.3f %.3f (true %.3f %.3f)\n",
                           c.sample.c_str(), c.name.c_str(), k, w.a.x(), w.a.y(), w.b.x(),
                           w.b.y(), origin.x(), origin.y(), xy.x(), xy.y());
            }
          }
        }
        for (const align::BlockedPortal& p : report->blocked_portals) {
          if (p.portal == blocked) {
            found = true;
          } else {
            if (std::getenv("CHANGES_QUALITY_VERBOSE") != nullptr) {
              std::fprintf(stderr, "%s %s scan %d: false blocked portal %s (%.2f covered)\n",
                           c.sample.c_str(), c.name.c_str(), k, p.portal.c_str(),
                           p.covered_fraction);
            }
            ++t.false_portals;
          }
        }
        if (c.change != Change::kObstacles) {
          ++t.changed;
          t.changed_found += found ? 1 : 0;
          if (!found && std::getenv("CHANGES_QUALITY_VERBOSE") != nullptr) {
            std::fprintf(stderr, "%s %s scan %d: missed; sensor at %.2f %.2f;", c.sample.c_str(),
                         c.name.c_str(), k, origin.x(), origin.y());
            for (std::size_t i : gone) {
              std::fprintf(stderr, " gone (%.2f %.2f)-(%.2f %.2f)", (*walls)[i].a.x(),
                           (*walls)[i].a.y(), (*walls)[i].b.x(), (*walls)[i].b.y());
            }
            if (!blocked.empty()) std::fprintf(stderr, " portal %s", blocked.c_str());
            std::fprintf(stderr, "\n");
          }
        }
      }
    }
    for (int source = 0; source < 2; ++source) {
      const Tally& t = tally[source];
      auto pct = [](int a, int b) -> std::string {
        if (b == 0) return "-";
        char buf[32];
        std::snprintf(buf, sizeof(buf), "%.0f %%", 100.0 * a / b);
        return buf;
      };
      std::string pose = source == 0 ? "true" : "Align";
      if (t.failed > 0) pose += " (" + std::to_string(t.failed) + " failed)";
      std::printf("| %s | %s | %s | %d | %d | %s | %s | %s | %.2f | %.2f | %s | %.1f |\n",
                  c.sample.c_str(), c.name.c_str(), pose.c_str(), t.scans, t.visible,
                  pct(t.found, t.visible).c_str(), pct(t.reported_true, t.reported).c_str(),
                  pct(t.changed_found, t.changed).c_str(),
                  static_cast<double>(t.false_walls) / t.scans,
                  static_cast<double>(t.false_portals) / t.scans,
                  source == 0 ? "-" : pct(t.ambiguous, t.scans).c_str(),
                  bench::Quantile(t.cpu_ms, 0.5));
    }
    std::fflush(stdout);
  }
  return 0;
}
