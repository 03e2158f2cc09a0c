// Fuzz target: the chain of `sketchnav align --changes` and `align locate` on the six-rooms graph
// (tests/data/agent), from a cloud and options built from the bytes (fuzz::ByteReader):
//
// - the cloud: a simulated LiDAR scan (2D, or 3D with 1-4 channels) from a pose anywhere around
//   the building, with boxes in the world, range noise, outliers and dropouts, then carried into
//   a cloud frame by any pose (and a scale, for sim2); or a scan collapsed onto a point or a line;
//   plus junk points anywhere (non-finite ones included, as a reader never gives them but a
//   caller might);
// - the options: the mode, an initial guess, a height band, and any option set to a value from a
//   list of hostile ones (0, negative, tiny, huge, NaN, infinite).
//
// - the change-detection options (when the flags say so): up to three set to hostile values.
//
// Properties: Align fails only with BadInput (invalid options, too few points) or Infeasible (no
// pose found), and with BadInput whenever the options do not validate; an alignment it returns is
// finite, with fitness in [0, 1], a sim2 scale within its bounds, finite alternatives. Then
// DetectChanges on the aligned cloud is ok with finite obstacles (UsageError when its options do
// not validate), and Locate gives one entry per pose.
//
// Options whose cost is work the user asked for (more hypotheses, points, iterations) are capped
// so that one input stays well below a second: hypotheses 10, rotation peaks 8, search and
// refinement points 3000, ICP points 1000 and iterations 50, refinement rounds 5 of 20
// iterations; the clustering tolerance at 5 m. Sizes the library bounds itself (the field, the
// search grid, wall pieces, portal bins) are not capped.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "fuzz_util.hpp"
#include "sketchnav/align/align.hpp"
#include "sketchnav/align/changes.hpp"
#include "sketchnav/align/locate.hpp"
#include "sketchnav/graph/io.hpp"
#include "sketchnav/graph/walls.hpp"
#include "sketchnav/sim/lidar.hpp"

namespace {

using namespace sketchnav;

const graph::RegionGraph& SixRooms() {
  static const graph::RegionGraph g = fuzz::ReadSceneGraph(SKETCHNAV_FUZZ_ALIGN_GRAPH);
  return g;
}

const std::string& FloorId() { return SixRooms().floors.front().id; }

core::Pose3 PoseXyzYaw(const Eigen::Vector3d& t, double yaw) {
  core::Pose3 p;
  p.translation_m = t;
  p.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return p;
}

// A value no caller should pass, or now and then a plausible one.
double HostileValue(fuzz::ByteReader& r) {
  static constexpr double kValues[] = {0.0,
                                       -1.0,
                                       1e-300,
                                       1e-9,
                                       1e-3,
                                       0.01,
                                       0.05,
                                       0.5,
                                       0.999,
                                       1.0,
                                       2.0,
                                       10.0,
                                       1e3,
                                       1e9,
                                       1e300,
                                       -1e300,
                                       std::numeric_limits<double>::quiet_NaN(),
                                       std::numeric_limits<double>::infinity(),
                                       -std::numeric_limits<double>::infinity(),
                                       std::numeric_limits<double>::denorm_min()};
  constexpr std::size_t kCount = sizeof kValues / sizeof kValues[0];
  const std::uint8_t k = r.U8();
  return k < kCount ? kValues[k] : r.Value(0.0, 4.0);
}

// Sets one option, picked by the reader, to a hostile value.
void MutateOption(align::AlignOptions& o, fuzz::ByteReader& r) {
  // field_resolution_m is optional (unset: chosen by the model); a mutation sets it.
  double field_resolution = o.field_resolution_m.value_or(align::kDefaultFieldResolutionM);
  double* const doubles[] = {&o.wall_column_margin_m,
                             &o.voxel_m,
                             &o.inlier_dist_m,
                             &o.model_spacing_m,
                             &o.ambiguity_score_margin,
                             &o.ambiguity_min_distance_m,
                             &o.ambiguity_min_angle_rad,
                             &o.min_scale,
                             &o.max_scale,
                             &field_resolution,
                             &o.field_max_distance_m,
                             &o.search_resolution_m,
                             &o.search_sigma_m,
                             &o.search_angle_bin_rad,
                             &o.icp_max_correspondence_m,
                             &o.refine_loss_scale_m,
                             &o.refine_gate_m,
                             &o.degeneracy_ratio};
  int* const ints[] = {&o.max_hypotheses,     &o.search_max_points,    &o.search_max_rotation_peaks,
                       &o.icp_max_iterations, &o.icp_max_points,       &o.refine_max_points,
                       &o.refine_rounds,      &o.refine_max_iterations};
  constexpr std::size_t kDoubles = sizeof doubles / sizeof doubles[0];
  constexpr std::size_t kInts = sizeof ints / sizeof ints[0];
  const std::size_t field = r.U8() % (kDoubles + kInts + 2);
  if (field < kDoubles) {
    *doubles[field] = HostileValue(r);
    if (doubles[field] == &field_resolution) o.field_resolution_m = field_resolution;
  } else if (field < kDoubles + kInts) {
    static constexpr int kIntValues[] = {0,  -1, 1,       2,
                                         10, 11, 1000000, std::numeric_limits<int>::max()};
    *ints[field - kDoubles] = kIntValues[r.U8() % 8];
  } else if (field == kDoubles + kInts) {
    o.refine_loss = (r.U8() & 1) ? align::RobustLoss::kCauchy : align::RobustLoss::kHuber;
  } else {
    o.seed = r.U8();
  }
}

// Sets one change-detection option, picked by the reader, to a hostile value.
void MutateOption(align::ChangeOptions& o, fuzz::ByteReader& r) {
  double* const doubles[] = {&o.wall_clearance_m, &o.cluster_tolerance_m,     &o.wall_piece_m,
                             &o.wall_support_m,   &o.min_removed_length_m,    &o.portal_band_m,
                             &o.portal_bin_m,     &o.portal_blocked_fraction, &o.max_see_through};
  constexpr std::size_t kDoubles = sizeof doubles / sizeof doubles[0];
  const std::size_t field = r.U8() % (kDoubles + 2);
  static constexpr int kIntValues[] = {0, -1, 1, 2, 5, 1000, std::numeric_limits<int>::max(), 10};
  if (field < kDoubles) {
    *doubles[field] = HostileValue(r);
  } else if (field == kDoubles) {
    o.min_cluster_points = kIntValues[r.U8() % 8];
  } else {
    o.min_rays_through = kIntValues[r.U8() % 8];
  }
}

void CapWork(align::AlignOptions& o) {
  o.max_hypotheses = std::min(o.max_hypotheses, 10);
  o.search_max_rotation_peaks = std::min(o.search_max_rotation_peaks, 8);
  o.search_max_points = std::min(o.search_max_points, 3000);
  o.refine_max_points = std::min(o.refine_max_points, 3000);
  o.icp_max_points = std::min(o.icp_max_points, 1000);
  o.icp_max_iterations = std::min(o.icp_max_iterations, 50);
  o.refine_rounds = std::min(o.refine_rounds, 5);
  o.refine_max_iterations = std::min(o.refine_max_iterations, 20);
}

// The scan, in the world (sketch) frame: a LiDAR from a pose the reader picks.
std::vector<Eigen::Vector3d> WorldScan(fuzz::ByteReader& r, bool three_d, bool boxes) {
  const graph::RegionGraph& g = SixRooms();
  core::Result<sim::World> world = sim::WorldFromGraph(g, FloorId());
  fuzz::Expect(world.ok(), "six-rooms has a world");
  if (boxes) {
    const int n = 1 + r.U8() % 3;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d lo(r.Value(6.0, 8.0), r.Value(4.0, 6.0), 0.0);
      const Eigen::Vector3d size(0.05 + std::fabs(r.Value(0.0, 1.0)),
                                 0.05 + std::fabs(r.Value(0.0, 1.0)), 0.3 + (r.U8() % 4) * 0.5);
      if (lo.allFinite() && size.allFinite()) world->boxes.push_back({lo, lo + size});
    }
  }
  sim::LidarOptions lidar = three_d ? sim::Vlp16Options() : sim::LidarOptions{};
  if (three_d) {
    const int channels = 1 + r.U8() % 4;
    lidar.vertical_angles_rad.clear();
    for (int c = 0; c < channels; ++c) lidar.vertical_angles_rad.push_back(-0.26 + 0.17 * c);
    lidar.beams = 16 + 8 * (r.U8() % 64);
    lidar.max_range_m = 30.0;
  } else {
    lidar.beams = 16 + 8 * r.U8();
  }
  lidar.noise_sigma_m = (r.U8() % 16) * 0.005;
  lidar.outlier_fraction = (r.U8() % 10) * 0.1;
  lidar.dropout_fraction = (r.U8() % 10) * 0.1;
  lidar.seed = r.U8();
  core::Result<sim::Lidar> sensor = sim::Lidar::Create(*world, lidar);
  if (!sensor.ok()) return {};  // a box the reader made degenerate
  const core::Vec2 task = g.regions[r.U8() % g.regions.size()].task_point;
  const Eigen::Vector3d at(r.Value(task.x(), 3.0), r.Value(task.y(), 3.0), r.Value(1.5, 1.5));
  const double yaw = r.Value(0.0, 4.0);
  if (!at.allFinite() || !std::isfinite(yaw) || at.cwiseAbs().maxCoeff() > 1e3) return {};
  const core::Pose3 T_world_sensor = PoseXyzYaw(at, yaw);
  const sim::Scan scan = sensor->Cast(T_world_sensor);
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(scan.points_sensor.size());
  for (const Eigen::Vector3d& p : scan.points_sensor) pts.push_back(T_world_sensor * p);
  return pts;
}

void ExpectFinite(const align::AlignmentEstimate& e, const align::AlignOptions& o) {
  fuzz::Expect(e.T_sketch_cloud.allFinite(), "the transform is finite");
  fuzz::Expect(std::isfinite(e.x_m) && std::isfinite(e.y_m) && std::isfinite(e.z_m) &&
                   std::isfinite(e.yaw_rad) && std::isfinite(e.scale),
               "the pose is finite");
  fuzz::Expect(e.fitness >= 0.0 && e.fitness <= 1.0, "fitness is in [0, 1]");
  fuzz::Expect(e.inlier_rmse_m >= 0.0 && std::isfinite(e.inlier_rmse_m), "the rmse is finite");
  if (o.mode == align::AlignMode::kSim2) {
    fuzz::Expect(e.scale >= o.min_scale && e.scale <= o.max_scale, "scale within its bounds");
  } else {
    fuzz::Expect(e.scale == 1.0, "scale 1 outside sim2");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::ByteReader r(data, size);
  const std::uint8_t flags = r.U8();
  align::AlignOptions options;
  options.mode = (flags & 3) == 1   ? align::AlignMode::kSim2
                 : (flags & 3) == 2 ? align::AlignMode::kXyzYaw
                                    : align::AlignMode::kSe2;
  const bool three_d = (flags & 4) != 0;

  std::vector<Eigen::Vector3d> world = WorldScan(r, three_d, (flags & 8) != 0);
  // The cloud frame: T_cloud_world, any pose and (sim2) scale.
  const Eigen::Vector3d t(r.Value(0.0, 20.0), r.Value(0.0, 20.0), r.Value(0.0, 2.0));
  const double yaw = r.Value(0.0, 4.0);
  const double scale = options.mode == align::AlignMode::kSim2 ? r.Value(1.0, 0.5) : 1.0;
  align::Cloud cloud;
  if (t.allFinite() && std::isfinite(yaw) && std::isfinite(scale)) {
    const core::Pose3 T_cloud_world = PoseXyzYaw(t, yaw);
    for (const Eigen::Vector3d& p : world) cloud.points.push_back(T_cloud_world * (scale * p));
  }
  const std::uint8_t shape = r.U8();
  if (shape == 1 && !cloud.points.empty()) {  // every point at one place
    std::fill(cloud.points.begin(), cloud.points.end(), cloud.points.front());
  } else if (shape == 2) {  // on a line
    for (std::size_t i = 0; i < cloud.points.size(); ++i) {
      cloud.points[i] = Eigen::Vector3d(0.01 * static_cast<double>(i), 0.0, 1.5);
    }
  }
  const int junk = r.U8();
  for (int i = 0; i < junk; ++i) {
    cloud.points.emplace_back(r.Value(0.0, 30.0), r.Value(0.0, 30.0), r.Value(1.5, 3.0));
  }

  if (flags & 16) options.init = core::Pose2{r.Value(0.0, 20.0), r.Value(0.0, 20.0), r.Value(0, 4)};
  if (flags & 32) options.band_half_m = HostileValue(r);
  const int mutations = r.U8() % 6;
  for (int i = 0; i < mutations; ++i) MutateOption(options, r);
  CapWork(options);
  const bool valid = options.Validate().ok();

  const graph::RegionGraph& g = SixRooms();
  core::Result<align::AlignmentResult> aligned = align::Align(g, FloorId(), cloud, options);
  if (!aligned.ok()) {
    const core::ErrorCode code = aligned.status().code();
    fuzz::Expect(valid
                     ? (code == core::ErrorCode::kBadInput || code == core::ErrorCode::kInfeasible)
                     : code == core::ErrorCode::kBadInput,
                 "Align fails with BadInput (Infeasible when the options are valid)");
    return 0;
  }
  fuzz::Expect(valid, "Align refuses options that do not validate");
  const align::AlignmentResult& res = *aligned;
  ExpectFinite(res.best, options);
  for (const align::AlignmentEstimate& e : res.alternatives) ExpectFinite(e, options);
  fuzz::Expect(res.points_used <= res.points_in_band && res.points_in_band <= res.points_input,
               "point counts shrink along the stages");

  // What `align --changes` does next.
  core::Result<std::vector<graph::WallSegment>> walls = graph::FloorWallSegments(g, FloorId());
  fuzz::Expect(walls.ok(), "six-rooms has walls");
  const align::Cloud in_sketch =
      align::SelectBand(align::TransformCloud(cloud, res.best.T_sketch_cloud),
                        *g.FindFloor(FloorId()), options.band_half_m);
  align::ChangeOptions change_options;
  change_options.single_scan = (flags & 64) == 0;
  if (flags & 128) {
    const int n = 1 + r.U8() % 3;
    for (int i = 0; i < n; ++i) MutateOption(change_options, r);
    // Clustering with a tolerance around the whole cloud is quadratic in its points.
    change_options.cluster_tolerance_m = std::min(change_options.cluster_tolerance_m, 5.0);
  }
  const bool changes_valid = change_options.Validate().ok();
  const Eigen::Vector4d origin = res.best.T_sketch_cloud * Eigen::Vector4d(0, 0, 0, 1);
  core::Result<align::ChangeReport> changes =
      align::DetectChanges(g, FloorId(), *walls, in_sketch, origin.head<2>(), change_options);
  if (!changes_valid) {
    fuzz::Expect(!changes.ok() && changes.status().code() == core::ErrorCode::kUsage,
                 "DetectChanges refuses invalid options with UsageError");
    return 0;
  }
  if (!changes.ok()) std::fprintf(stderr, "%s\n", changes.status().ToString().c_str());
  fuzz::Expect(changes.ok(), "DetectChanges on an aligned cloud with valid options is ok");
  for (const align::Obstacle& ob : changes->obstacles) {
    fuzz::Expect(ob.min_m.allFinite() && ob.max_m.allFinite() && ob.centroid_m.allFinite(),
                 "obstacles are finite");
  }

  // What `align locate` does with the alignment: poses along the cloud's frame.
  std::vector<align::PoseSample> poses;
  for (int i = 0; i < 8; ++i) {
    align::PoseSample p;
    p.t_s = 0.5 * i;
    p.position_m = Eigen::Vector3d(r.Value(0.0, 20.0), r.Value(0.0, 20.0), r.Value(1.5, 2.0));
    p.yaw_rad = r.Value(0.0, 4.0);
    if (p.position_m.allFinite() && std::isfinite(p.yaw_rad)) poses.push_back(p);
  }
  const align::Timeline timeline =
      align::Locate(g, res.best.T_sketch_cloud, poses, align::LocateOptions{});
  fuzz::Expect(timeline.entries.size() == poses.size(), "one timeline entry per pose");
  return 0;
}
