// Alignment accuracy, speed and ambiguity (issue 3, "Accuracy, speed and determinism"): simulated
// 2D / 3D LiDAR scans (lib/sim) of the samples at seeded ground-truth poses, aligned from an
// unknown pose by Align() and by the baselines "PCL ICP from identity" and "PCL ICP from our
// global search" (stages.hpp). Prints one Markdown table for scripts/bench.sh.
// Usage: align_quality [POSES_PER_CASE [FILTER]]   (default 25 poses; FILTER: only the cases whose
// "map: case" contains it; samples found via SKETCHNAV_SOURCE_DIR).
//        align_quality --write-large DIR   writes DIR/large.dxf (the 250 m x 200 m office floor of
// tests/common/large_floor.hpp), DIR/large-scan.pcd (a corridor scan in it) and prints the scan's
// true pose "x y yaw" (metres, radians, building frame = the graph's from sketch2graph), then
// exits: scripts/bench.sh times sketch2graph, align and plan on them.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "../common/large_floor.hpp"
#include "bench_util.hpp"
#include "stages.hpp"
#include "sketchnav/align/align.hpp"
#include "sketchnav/core/file_io.hpp"
#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/rng.hpp"
#include "sketchnav/sim/lidar.hpp"
#include "sketchnav/sketch/sketch.hpp"

namespace {

using namespace sketchnav;  // NOLINT: a benchmark program
constexpr double kPi = 3.14159265358979323846;

enum class View { kFull, kOneRoom, kTwoRooms, kCorridor };

struct Case {
  std::string name;
  std::string graph_key;  // which sample graph
  View view = View::kFull;
  bool lidar_3d = false;
  double outliers = 0.1;
  bool obstacles = false;    // boxes and people not in the sketch
  bool moved_wall = false;   // a wall 0.3 m away from where the sketch draws it
  double world_scale = 1.0;  // the building is this much larger than the sketch (sim2)
  bool se2_3d = false;       // 3D scan given at floor level and aligned in se2 (not xyz-yaw)
};

using bench::CpuSeconds;
using bench::PointIn;
using bench::PortalsOf;
using bench::Quantile;
using Sample = bench::SampleGraph;

struct Trial {
  bool ok = false;  // Align returned a result
  double t_err = 0, yaw_err = 0;
  bool ambiguous = false;
  double cpu_s = 0;
  double icp_id_t = 0, icp_id_yaw = 0;
  double icp_gs_t = 0, icp_gs_yaw = 0;
  double search_s = 0, icp_s = 0, refine_s = 0;
  std::size_t points = 0;
};

bool Success(double t, double yaw) { return t < 0.10 && yaw < 1.0 * kPi / 180.0; }

}  // namespace

// The large floor's plan and scan for scripts/bench.sh (see the usage above).
int WriteLarge(const std::string& dir) {
  const fixtures::SynthBuilding b = testing::LargeOffice(16, 55);
  const testing::LargeFloorScan scan = testing::ScanFromCorridor(b, 9, 0.37, 0.4);
  for (const auto& [name, bytes] : std::vector<std::pair<std::string, std::string>>{
           {"large.dxf", fixtures::WriteBuildingDxf(b)},
           {"large-scan.pcd",
            io::EncodeCloud(scan.cloud, io::CloudEncoding::kPcdBinaryCompressed)}}) {
    const core::Status st = core::WriteFileAtomic(dir + "/" + name, bytes);
    if (!st.ok()) {
      std::fprintf(stderr, "align_quality: %s\n", st.ToString().c_str());
      return 1;
    }
  }
  const core::Box2 box = core::BoundingBox(b.footprint);
  std::printf("%.6f %.6f %.9f %.1f %.1f\n", scan.T_building_sensor.x_m, scan.T_building_sensor.y_m,
              scan.T_building_sensor.yaw_rad, box.max.x() - box.min.x(), box.max.y() - box.min.y());
  return 0;
}

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--write-large") return WriteLarge(argv[2]);
  const int poses = argc > 1 ? std::atoi(argv[1]) : 25;
  const std::string filter = argc > 2 ? argv[2] : "";
  const bool verbose = std::getenv("ALIGN_QUALITY_VERBOSE") != nullptr;  // per-scan lines
  if (poses < 1) {
    std::fprintf(stderr, "usage: align_quality [POSES_PER_CASE >= 1]\n");
    return 2;
  }
  const std::string root = std::string(SKETCHNAV_SOURCE_DIR) + "/samples";
  std::vector<Sample> samples;
  for (const auto& [key, path] : std::vector<std::pair<std::string, std::string>>{
           {"six-rooms", "six-rooms/six-rooms.dxf"},
           {"narrow-room", "narrow-room/narrow-room.dxf"},
           {"two-floors/first", "two-floors/first.dxf"},
           {"slam-office", "slam-office/slam-office.yaml"}}) {
    core::Result<Sample> s = bench::LoadSampleGraph(root, key, path);
    if (!s.ok()) {
      std::fprintf(stderr, "align_quality: %s\n", s.status().ToString().c_str());
      return 1;
    }
    samples.push_back(std::move(s).value());
  }
  auto find_sample = [&](const std::string& key) -> const Sample& {
    for (const Sample& s : samples) {
      if (s.key == key) return s;
    }
    std::abort();
  };

  std::vector<Case> cases;
  cases.push_back({"full view, 10 % outliers", "six-rooms"});
  cases.push_back({"full view, 30 % outliers", "six-rooms", View::kFull, false, 0.3});
  cases.push_back({"3D VLP-16 (xyz-yaw), 10 % outliers", "six-rooms", View::kFull, true, 0.1});
  Case se2_3d{"3D VLP-16 (se2, cloud at floor level), 10 % outliers", "six-rooms", View::kFull,
              true, 0.1};
  se2_3d.se2_3d = true;
  cases.push_back(se2_3d);
  cases.push_back({"one room (doors closed)", "six-rooms", View::kOneRoom});
  cases.push_back({"two rooms", "six-rooms", View::kTwoRooms});
  cases.push_back(
      {"obstacles + people, 20 % outliers", "six-rooms", View::kFull, false, 0.2, true});
  cases.push_back({"wall moved 0.3 m", "six-rooms", View::kFull, false, 0.1, false, true});
  cases.push_back(
      {"scale off 3 % (sim2)", "six-rooms", View::kFull, false, 0.1, false, false, 1.03});
  cases.push_back({"full view", "narrow-room"});
  cases.push_back({"corridor (doors closed)", "two-floors/first", View::kCorridor});
  cases.push_back({"two rooms", "two-floors/first", View::kTwoRooms});
  cases.push_back({"full view", "slam-office"});
  cases.push_back({"3D VLP-16, obstacles + people", "slam-office", View::kFull, true, 0.1, true});
  cases.push_back({"3D VLP-16, empty", "slam-office", View::kFull, true, 0.1});
  cases.push_back({"obstacles + people", "slam-office", View::kFull, false, 0.1, true});

  std::printf(
      "| map | case | scans | points (median) | success | ambiguous | confident wrong | "
      "t err median / p95 (cm) | yaw err median / p95 (deg) | CPU median / p95 (ms) | "
      "search / ICP / refine median (ms) | ICP from identity: success, t median (cm) | "
      "ICP from our search: success, t median (cm) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  int case_index = 0;
  for (const Case& c : cases) {
    ++case_index;
    const std::string label = c.graph_key + ": " + c.name;
    if (!filter.empty() && label.find(filter) == std::string::npos) continue;
    const Sample& s = find_sample(c.graph_key);
    const graph::Floor* floor = s.graph.FindFloor(s.floor);
    core::Result<sim::World> base = sim::WorldFromGraph(s.graph, s.floor);
    if (!base.ok()) {
      std::fprintf(stderr, "align_quality: %s\n", base.status().ToString().c_str());
      return 1;
    }
    align::AlignOptions options;
    if (c.world_scale != 1.0) options.mode = align::AlignMode::kSim2;
    if (c.lidar_3d) {
      options.mode = c.se2_3d ? align::AlignMode::kSe2 : align::AlignMode::kXyzYaw;
      options.band_half_m = 0.5;
    }
    core::Result<align::WallModel> model = align::BuildWallModel(s.graph, s.floor, options);
    if (!model.ok()) {
      std::fprintf(stderr, "align_quality: %s\n", model.status().ToString().c_str());
      return 1;
    }
    std::vector<Trial> trials;
    for (int k = 0; k < poses; ++k) {
      core::Rng rng(1000u * case_index + k, 7);
      sim::World world = *base;
      // Where the sensor stands, and which portals are closed for a partial view.
      std::vector<const graph::Region*> candidates;
      for (const graph::Region& r : s.graph.regions) {
        if (r.floor != s.floor) continue;
        if (c.view == View::kCorridor && r.kind != graph::RegionKind::kCorridor) continue;
        if (c.view == View::kTwoRooms && PortalsOf(s.graph, r.id).empty()) continue;
        candidates.push_back(&r);
      }
      if (candidates.empty()) {
        std::fprintf(stderr, "align_quality: no region for case %s\n", c.name.c_str());
        return 1;
      }
      const graph::Region& room =
          *candidates[static_cast<std::size_t>(rng.UniformInt(0, candidates.size() - 1))];
      if (c.view != View::kFull) {
        const graph::Portal* keep = nullptr;
        std::string other;
        if (c.view == View::kTwoRooms) {
          const std::vector<const graph::Portal*> ps = PortalsOf(s.graph, room.id);
          keep = ps[static_cast<std::size_t>(rng.UniformInt(0, ps.size() - 1))];
          other = keep->a == room.id ? keep->b : keep->a;
        }
        for (const graph::Portal& p : s.graph.portals) {
          if (graph::IsVertical(p.kind) || &p == keep) continue;
          const bool touches = p.a == room.id || p.b == room.id ||
                               (!other.empty() && (p.a == other || p.b == other));
          if (touches) world.walls.push_back({p.p0, p.p1});
        }
      }
      if (c.moved_wall) {
        // The longest wall piece is 0.3 m off in the building.
        std::size_t longest = 0;
        for (std::size_t i = 0; i < world.walls.size(); ++i) {
          if ((world.walls[i].b - world.walls[i].a).norm() >
              (world.walls[longest].b - world.walls[longest].a).norm()) {
            longest = i;
          }
        }
        graph::WallSegment& w = world.walls[longest];
        const core::Vec2 d = (w.b - w.a).normalized();
        const core::Vec2 n(-d.y(), d.x());
        w.a += 0.3 * n;
        w.b += 0.3 * n;
      }
      if (c.obstacles) {
        for (const graph::Region& r : s.graph.regions) {
          if (r.floor != s.floor) continue;
          const core::Vec2 p = PointIn(r, rng, 0.6);
          const double hx = rng.Uniform(0.3, 0.8), hy = rng.Uniform(0.3, 0.8);
          world.boxes.push_back(
              {{p.x() - hx, p.y() - hy, world.floor_z_m},
               {p.x() + hx, p.y() + hy, world.floor_z_m + rng.Uniform(0.7, 2.0)}});
          for (int q = 0; q < 2; ++q) {
            const core::Vec2 pp = PointIn(r, rng, 0.4);
            world.cylinders.push_back({pp, 0.25, world.floor_z_m, world.floor_z_m + 1.75});
          }
        }
      }
      if (c.world_scale != 1.0) {
        for (graph::WallSegment& w : world.walls) {
          w.a *= c.world_scale;
          w.b *= c.world_scale;
        }
      }
      sim::LidarOptions lo = c.lidar_3d ? sim::Vlp16Options() : sim::LidarOptions{};
      lo.max_range_m = 30.0;
      lo.noise_sigma_m = 0.02;
      lo.outlier_fraction = c.outliers;
      lo.seed = 1000u * case_index + k;
      core::Result<sim::Lidar> lidar = sim::Lidar::Create(world, lo);
      if (!lidar.ok()) {
        std::fprintf(stderr, "align_quality: %s\n", lidar.status().ToString().c_str());
        return 1;
      }
      // Ground truth: the sensor pose in the sketch frame (the sensor stands in the sketch's
      // room; the building is world_scale times the sketch).
      core::Vec2 xy = PointIn(room, rng, 0.5);
      // The sensor must not stand inside an obstacle.
      for (int tries = 0; tries < 50; ++tries) {
        bool inside = false;
        for (const sim::BoxObstacle& b : world.boxes) {
          inside = inside || (xy.x() > b.min.x() - 0.3 && xy.x() < b.max.x() + 0.3 &&
                              xy.y() > b.min.y() - 0.3 && xy.y() < b.max.y() + 0.3);
        }
        for (const sim::CylinderObstacle& cy : world.cylinders) {
          inside = inside || (xy - cy.center).norm() < cy.radius_m + 0.3;
        }
        if (!inside) break;
        xy = PointIn(room, rng, 0.5);
      }
      const double yaw = rng.Uniform(-kPi, kPi);
      const double height = floor->flight_height_m;
      core::Pose3 T_world_sensor;
      T_world_sensor.translation_m = {c.world_scale * xy.x(), c.world_scale * xy.y(),
                                      world.floor_z_m + height};
      T_world_sensor.rotation = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
      const sim::Scan scan = lidar->Cast(T_world_sensor);
      align::Cloud cloud;
      cloud.points = scan.points_sensor;
      // 2D scans (and se2_3d) are given in a frame at floor level (z = flight height), 3D ones
      // in the sensor frame (xyz-yaw finds z).
      if (!c.lidar_3d || c.se2_3d) {
        for (Eigen::Vector3d& p : cloud.points) p.z() += floor->elevation_m + height;
      }
      const double true_x = xy.x(), true_y = xy.y();
      Trial t;
      t.points = cloud.points.size();
      auto pose_err = [&](double x, double y, double th, double& te, double& ye) {
        te = std::hypot(x - true_x, y - true_y);
        ye = std::abs(core::WrapAngle(th - yaw));
      };
      const double t0 = CpuSeconds();
      const core::Result<align::AlignmentResult> r = align::Align(s.graph, s.floor, cloud, options);
      t.cpu_s = CpuSeconds() - t0;
      if (r.ok()) {
        t.ok = true;
        t.ambiguous = r->ambiguous;
        pose_err(r->best.x_m, r->best.y_m, r->best.yaw_rad, t.t_err, t.yaw_err);
      } else {
        t.t_err = t.yaw_err = 1e9;
      }
      // The stages one by one: timing and the baselines.
      const core::Result<align::PreprocessedCloud> pre =
          align::PreprocessCloud(cloud, *floor, options);
      if (pre.ok()) {
        double a = CpuSeconds();
        const std::vector<align::PoseHypothesis> hyps = align::GlobalSearch(*model, *pre, options);
        t.search_s = CpuSeconds() - a;
        const core::Pose2 guess = hyps.empty() ? core::Pose2::Identity() : hyps[0].T_sketch_cloud;
        a = CpuSeconds();
        const align::IcpResult icp_gs = align::RunIcp(*model, pre->points, guess, options);
        t.icp_s = CpuSeconds() - a;
        pose_err(icp_gs.T_sketch_cloud.x_m, icp_gs.T_sketch_cloud.y_m,
                 icp_gs.T_sketch_cloud.yaw_rad, t.icp_gs_t, t.icp_gs_yaw);
        a = CpuSeconds();
        (void)align::RefineCeres(*model, *pre, icp_gs.T_sketch_cloud, options);
        t.refine_s = CpuSeconds() - a;
        const align::IcpResult icp_id =
            align::RunIcp(*model, pre->points, core::Pose2::Identity(), options);
        pose_err(icp_id.T_sketch_cloud.x_m, icp_id.T_sketch_cloud.y_m,
                 icp_id.T_sketch_cloud.yaw_rad, t.icp_id_t, t.icp_id_yaw);
      } else {
        t.icp_gs_t = t.icp_id_t = 1e9;
      }
      if (verbose) {
        std::fprintf(stderr, "%s #%d: truth (%.2f, %.2f, %.1f deg) points %zu band %zu walls %zu",
                     label.c_str(), k, true_x, true_y, yaw * 180 / kPi, cloud.points.size(),
                     pre.ok() ? pre->points_in_band : 0, pre.ok() ? pre->points_on_wall_columns : 0);
        if (pre.ok() && std::getenv("ALIGN_QUALITY_DUMP") != nullptr) {
          // Distance to the nearest wall at the true pose, by range from the sensor.
          const core::Pose2 truth{true_x, true_y, yaw};
          int near_in = 0, near_out = 0, far_in = 0, far_out = 0;
          for (const core::Vec2& p : pre->points) {
            const bool in = model->Distance(truth * p) <= 0.1;
            const bool near = p.norm() < 2.0;
            (near ? (in ? near_in : near_out) : (in ? far_in : far_out))++;
          }
          std::fprintf(stderr, " [voxels %zu: <2m in %d out %d, >=2m in %d out %d]",
                       pre->points.size(), near_in, near_out, far_in, far_out);
        }
        if (r.ok()) {
          std::fprintf(stderr, " -> (%.2f, %.2f, %.1f deg) fit %.3f%s z %.1f, %zu alternatives",
                       r->best.x_m, r->best.y_m, r->best.yaw_rad * 180 / kPi, r->best.fitness,
                       r->ambiguous ? " AMBIGUOUS" : "", r->evidence_z.value_or(-1.0),
                       r->alternatives.size());
          for (const align::AlignmentEstimate& e : r->alternatives) {
            std::fprintf(stderr, " [(%.2f, %.2f, %.1f) fit %.3f]", e.x_m, e.y_m,
                         e.yaw_rad * 180 / kPi, e.fitness);
          }
        } else {
          std::fprintf(stderr, " -> %s", r.status().ToString().c_str());
        }
        std::fprintf(stderr, "\n");
      }
      trials.push_back(t);
    }
    int success = 0, ambiguous = 0, wrong = 0, icp_id_ok = 0, icp_gs_ok = 0;
    std::vector<double> te, ye, cpu, srch, icp, ref, pts, id_t, gs_t;
    for (const Trial& t : trials) {
      const bool good = t.ok && Success(t.t_err, t.yaw_err);
      success += good;
      ambiguous += t.ambiguous;
      wrong += !good && !t.ambiguous;
      if (t.ok) {
        te.push_back(100 * t.t_err);
        ye.push_back(t.yaw_err * 180 / kPi);
      }
      cpu.push_back(1e3 * t.cpu_s);
      srch.push_back(1e3 * t.search_s);
      icp.push_back(1e3 * t.icp_s);
      ref.push_back(1e3 * t.refine_s);
      pts.push_back(static_cast<double>(t.points));
      icp_id_ok += Success(t.icp_id_t, t.icp_id_yaw);
      icp_gs_ok += Success(t.icp_gs_t, t.icp_gs_yaw);
      id_t.push_back(100 * t.icp_id_t);
      gs_t.push_back(100 * t.icp_gs_t);
    }
    const double n = static_cast<double>(trials.size());
    std::printf(
        "| %s | %s | %zu | %.0f | %.0f %% | %.0f %% | %.0f %% | %.1f / %.1f | %.2f / %.2f | "
        "%.0f / %.0f | %.0f / %.1f / %.1f | %.0f %%, %.1f | %.0f %%, %.1f |\n",
        c.graph_key.c_str(), c.name.c_str(), trials.size(), Quantile(pts, 0.5), 100 * success / n,
        100 * ambiguous / n, 100 * wrong / n, Quantile(te, 0.5), Quantile(te, 0.95),
        Quantile(ye, 0.5), Quantile(ye, 0.95), Quantile(cpu, 0.5), Quantile(cpu, 0.95),
        Quantile(srch, 0.5), Quantile(icp, 0.5), Quantile(ref, 0.5), 100 * icp_id_ok / n,
        Quantile(id_t, 0.5), 100 * icp_gs_ok / n, Quantile(gs_t, 0.5));
    std::fflush(stdout);
  }
  // Simulator speed: one VLP-16 scan (28800 rays) and one 100k-ray 2D scan of six-rooms.
  if (filter.empty()) {
    const Sample& s = find_sample("six-rooms");
    const core::Result<sim::World> world = sim::WorldFromGraph(s.graph, s.floor);
    const graph::Region& room = s.graph.regions.front();
    core::Pose3 T;
    T.translation_m = {room.task_point.x(), room.task_point.y(), world->floor_z_m + 1.5};
    std::printf("\n| simulated scan | rays | returns | CPU per scan (ms) |\n|---|---|---|---|\n");
    for (int kind = 0; kind < 2; ++kind) {
      sim::LidarOptions lo = kind == 0 ? sim::Vlp16Options() : sim::LidarOptions{};
      if (kind == 1) lo.beams = 100000;
      const core::Result<sim::Lidar> lidar = sim::Lidar::Create(*world, lo);
      const int reps = 20;
      std::size_t returns = 0, rays = 0;
      const double t0 = CpuSeconds();
      for (int r = 0; r < reps; ++r) {
        const sim::Scan scan = lidar->Cast(T, static_cast<std::uint64_t>(r));
        returns = scan.points_sensor.size();
        rays = scan.rays;
      }
      std::printf("| %s | %zu | %zu | %.2f |\n", kind == 0 ? "3D, 16 x 1800" : "2D, 100000 beams",
                  rays, returns, 1e3 * (CpuSeconds() - t0) / reps);
    }
  }
  return 0;
}
