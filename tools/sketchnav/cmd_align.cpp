// sketchnav align [locate]: a point cloud -> its pose in the sketch (+ overlay, changes); a
// trajectory in the cloud frame -> the region timeline.
// Flags -> options -> validate -> library call -> outputs (all or none) -> summary -> exit code.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "sketchnav/align/align.hpp"
#include "sketchnav/align/alignment_io.hpp"
#include "sketchnav/align/changes.hpp"
#include "sketchnav/align/locate.hpp"
#include "sketchnav/core/file_io.hpp"
#include "sketchnav/core/format.hpp"
#include "sketchnav/graph/validate.hpp"
#include "sketchnav/graph/walls.hpp"
#include "sketchnav/io/cloud.hpp"
#include "sketchnav/viz/overlay.hpp"

namespace sketchnav::tools {
namespace {

struct AlignArgs {
  std::string graph;
  std::string cloud;
  std::string floor;
  std::string init;
  std::string mode = "se2";
  std::optional<double> band_half_m;
  double voxel_m = align::AlignOptions().voxel_m;
  double inlier_dist_m = align::AlignOptions().inlier_dist_m;
  double min_scale = align::AlignOptions().min_scale;
  double max_scale = align::AlignOptions().max_scale;
  std::string output;
  std::string overlay;
  std::string changes;
  bool merged = false;  // --merged: the cloud is not one scan from its origin
};

struct LocateArgs {
  std::string graph;
  std::string alignment;
  std::string poses;
  align::LocateOptions options;
  std::string output;
  std::string csv;
};

std::string FloorList(const graph::RegionGraph& g) {
  std::string s;
  for (const graph::Floor& f : g.floors) s += (s.empty() ? "" : ", ") + f.id;
  return s;
}

// "x,y,yaw" (metres, metres, radians) -> Pose2.
core::Result<core::Pose2> ParseInit(const std::string& text) {
  double v[3];
  size_t start = 0;
  for (int k = 0; k < 3; ++k) {
    const size_t comma = text.find(',', start);
    const bool last = k == 2;
    if ((comma == std::string::npos) != last) break;
    const std::string field = text.substr(start, last ? std::string::npos : comma - start);
    char* end = nullptr;
    v[k] = std::strtod(field.c_str(), &end);
    if (field.empty() || end != field.c_str() + field.size() || !std::isfinite(v[k])) break;
    if (last) return core::Pose2{v[0], v[1], v[2]};
    start = comma + 1;
  }
  return core::UsageError("--init " + text +
                          ": expected x,y,yaw (three finite numbers: metres, metres, radians)");
}

// An option error from the library names its field; the user knows the flag.
core::Status FlagError(const core::Status& st) {
  static const std::pair<const char*, const char*> kFlags[] = {
      {"band_half_m", "--band"},       {"voxel_m", "--voxel"},   {"inlier_dist_m", "--inlier-dist"},
      {"init", "--init"},              {"hysteresis_m", "--hysteresis"},
      {"min_scale", "--min-scale"},    {"max_scale", "--max-scale"},
      {"floor_margin_m", "--floor-margin"}};
  for (const auto& [field, flag] : kFlags) {
    if (st.message().rfind(field, 0) == 0) return core::UsageError(std::string(flag) + ": " + st.message());
  }
  return core::UsageError("options: " + st.message());
}

core::Result<align::SourceFile> Source(const std::string& path) {
  SKETCHNAV_ASSIGN_OR_RETURN(const std::string bytes, core::ReadFile(path));
  return align::SourceFile{path, core::Sha256Hex(bytes)};
}

std::string PoseText(const align::AlignmentEstimate& e, align::AlignMode mode) {
  std::string s = "x " + core::FormatFixed(e.x_m, 3) + " m, y " + core::FormatFixed(e.y_m, 3) + " m";
  if (mode == align::AlignMode::kXyzYaw) s += ", z " + core::FormatFixed(e.z_m, 3) + " m";
  s += ", yaw " + core::FormatFixed(e.yaw_rad * 180.0 / M_PI, 2) + " deg";
  if (mode == align::AlignMode::kSim2) s += ", scale " + core::FormatFixed(e.scale, 4);
  return s;
}

// "grids: field 0.05 m, W x H cells, N M held near walls (X MB); search 0.1 m, ..." (memory).
std::string GridsText(const align::AlignmentResult::Grids& g) {
  auto millions = [](std::size_t n) { return core::FormatFixed(static_cast<double>(n) / 1e6, 2); };
  auto mb = [](std::size_t bytes) {
    return core::FormatFixed(static_cast<double>(bytes) / 1e6, 1);
  };
  std::string s = "grids: field " + core::FormatNumber(g.field_resolution_m) + " m, " +
                  std::to_string(g.field_width) + " x " + std::to_string(g.field_height) +
                  " cells, " + millions(g.field_cells) + " M held near walls (" +
                  mb(g.field_bytes) + " MB)";
  if (g.search_levels > 0) {
    s += "; search " + core::FormatNumber(g.search_resolution_m) + " m, " +
         std::to_string(g.search_levels) + " levels of " + millions(g.search_cells) + " M cells (" +
         mb(g.search_bytes) + " MB)";
  }
  return s;
}

core::Status RunAlign(const AlignArgs& args) {
  const auto t0 = std::chrono::steady_clock::now();
  if (args.graph.empty()) return core::UsageError("--graph is required");
  if (args.cloud.empty()) return core::UsageError("--cloud is required");
  if (args.output.empty()) return core::UsageError("-o is required (the alignment file to write)");
  if (args.merged && args.changes.empty()) {
    return core::UsageError("--merged describes the cloud for --changes: give --changes too");
  }
  if (!args.overlay.empty() && core::LowerExtension(args.overlay) != "png") {
    return core::UsageError("--overlay " + args.overlay + ": the extension must be .png");
  }
  align::AlignOptions options;
  const std::optional<align::AlignMode> mode = align::ParseAlignMode(args.mode);
  if (!mode) return core::UsageError("--mode " + args.mode + ": must be se2, sim2 or xyz-yaw");
  options.mode = *mode;
  if (!args.init.empty()) {
    SKETCHNAV_ASSIGN_OR_RETURN(options.init, ParseInit(args.init));
  }
  options.band_half_m = args.band_half_m;
  options.voxel_m = args.voxel_m;
  options.inlier_dist_m = args.inlier_dist_m;
  options.min_scale = args.min_scale;
  options.max_scale = args.max_scale;
  const core::Status valid = options.Validate();
  if (!valid.ok()) return FlagError(valid);

  SKETCHNAV_ASSIGN_OR_RETURN(const graph::RegionGraph g,
                             graph::ReadValidGraphFile(args.graph));
  const std::string floor_id = args.floor.empty() ? g.floors.front().id : args.floor;
  const graph::Floor* floor = g.FindFloor(floor_id);
  if (floor == nullptr) {
    return core::BadInput("--floor " + floor_id + ": no such floor in " + args.graph +
                          "; floors are " + FloorList(g));
  }
  SKETCHNAV_ASSIGN_OR_RETURN(const io::LoadedCloud loaded, io::ReadCloud(args.cloud));
  core::Result<align::AlignmentResult> aligned = align::Align(g, floor_id, loaded.cloud, options);
  if (!aligned.ok()) return aligned.status().WithFile(args.cloud);

  align::AlignmentRecord record;
  SKETCHNAV_ASSIGN_OR_RETURN(record.graph, Source(args.graph));
  SKETCHNAV_ASSIGN_OR_RETURN(record.cloud, Source(args.cloud));
  record.inlier_dist_m = options.inlier_dist_m;
  record.voxel_m = options.voxel_m;
  record.band_half_m = options.band_half_m;
  record.init = options.init;
  record.result = std::move(aligned).value();
  const align::AlignmentResult& res = record.result;

  core::OutputSet outputs;
  outputs.Add(args.output, align::WriteAlignmentJson(record));
  size_t inliers = 0;
  size_t overlay_points = 0;
  std::string changes_line;
  if (!args.overlay.empty() || !args.changes.empty()) {
    SKETCHNAV_ASSIGN_OR_RETURN(const std::vector<graph::WallSegment> walls,
                               graph::FloorWallSegments(g, floor_id));
    // The band is the floor's, in the sketch frame: select after the transform (in xyz-yaw mode
    // the cloud's own z is the sensor's, not the floor's).
    const align::Cloud in_sketch = align::SelectBand(
        align::TransformCloud(loaded.cloud, res.best.T_sketch_cloud), *floor, options.band_half_m);
    if (!args.overlay.empty()) {
      const std::vector<bool> flags =
          align::InlierFlags(in_sketch.points, walls, options.inlier_dist_m);
      std::vector<core::Vec2> xy;
      xy.reserve(in_sketch.points.size());
      for (const Eigen::Vector3d& p : in_sketch.points) xy.push_back(p.head<2>());
      for (bool f : flags) inliers += f ? 1 : 0;
      overlay_points = flags.size();
      viz::OverlayOptions overlay;
      overlay.render.floor = floor_id;
      SKETCHNAV_ASSIGN_OR_RETURN(std::string png,
                                 viz::RenderAlignmentOverlayPng(g, xy, flags, overlay));
      outputs.Add(args.overlay, std::move(png));
    }
    if (!args.changes.empty()) {
      align::ChangeOptions change_options;
      change_options.single_scan = !args.merged;
      const Eigen::Vector4d origin = res.best.T_sketch_cloud * Eigen::Vector4d(0, 0, 0, 1);
      SKETCHNAV_ASSIGN_OR_RETURN(
          const align::ChangeReport report,
          align::DetectChanges(g, floor_id, walls, in_sketch, origin.head<2>(), change_options));
      outputs.Add(args.changes, core::DumpJson(align::ChangesToJson(
                                    report, record.graph, record.cloud, floor_id, change_options)));
      changes_line = "changes: " + std::to_string(report.obstacles.size()) + " obstacles, " +
                     std::to_string(report.removed_walls.size()) + " removed walls, " +
                     std::to_string(report.blocked_portals.size()) + " blocked portals\n";
    }
  }
  SKETCHNAV_RETURN_IF_ERROR(outputs.Commit());

  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%s -> %s (floor %s, %s, %s)\n", args.cloud.c_str(), args.output.c_str(),
              floor_id.c_str(), align::ToString(res.mode),
              res.global_search ? ("global search, " + std::to_string(res.hypotheses_tried) +
                                   " hypotheses").c_str()
                                : "from --init");
  std::printf("T_sketch_cloud: %s\n", PoseText(res.best, res.mode).c_str());
  std::printf("fitness %.3f, inlier rmse %.4f m (inlier distance %.3f m)\n", res.best.fitness,
              res.best.inlier_rmse_m, options.inlier_dist_m);
  std::printf("points: %zu in file, %zu non-finite dropped, %zu in band, %zu used\n",
              loaded.points_in_file, loaded.dropped_non_finite, res.points_in_band,
              res.points_used);
  std::printf("iterations: icp %d, refine %d\n", res.icp_iterations, res.refine_iterations);
  std::printf("%s\n", GridsText(res.grids).c_str());
  for (const std::string& note : res.notes) std::printf("note: %s\n", note.c_str());
  if (res.degenerate) {
    std::printf("DEGENERATE: weakly constrained along (%.3f, %.3f) in the sketch frame\n",
                res.weak_direction.x(), res.weak_direction.y());
  }
  if (res.ambiguous) {
    std::printf("AMBIGUOUS: %zu other poses fit nearly as well (evidence z %.2f < 4); do not "
                "trust the best alone:\n",
                res.alternatives.size(), res.evidence_z.value_or(0.0));
    for (const align::AlignmentEstimate& e : res.alternatives) {
      std::printf("  %s, fitness %.3f\n", PoseText(e, res.mode).c_str(), e.fitness);
    }
  }
  if (!args.overlay.empty()) {
    std::printf("overlay: %s (%zu inliers, %zu outliers)\n", args.overlay.c_str(), inliers,
                overlay_points - inliers);
  }
  std::printf("%s", changes_line.c_str());
  std::printf("time: %.3f s\n", seconds);
  return core::Status::Ok();
}

core::Status RunLocate(const LocateArgs& args) {
  if (args.graph.empty()) return core::UsageError("--graph is required");
  if (args.alignment.empty()) return core::UsageError("--align is required");
  if (args.poses.empty()) return core::UsageError("--poses is required");
  if (args.output.empty()) return core::UsageError("-o is required (the timeline file to write)");
  const core::Status valid = args.options.Validate();
  if (!valid.ok()) return FlagError(valid);
  SKETCHNAV_ASSIGN_OR_RETURN(const graph::RegionGraph g,
                             graph::ReadValidGraphFile(args.graph));
  SKETCHNAV_ASSIGN_OR_RETURN(const align::AlignmentRecord rec,
                             align::ReadAlignmentFile(args.alignment));
  SKETCHNAV_ASSIGN_OR_RETURN(const align::SourceFile graph_file, Source(args.graph));
  if (graph_file.sha256 != rec.graph.sha256) {
    return core::BadInput("graph.sha256 = " + rec.graph.sha256.substr(0, 12) +
                          "...: the alignment was made against another graph (" +
                          args.graph + " is " + graph_file.sha256.substr(0, 12) + "...)")
        .WithFile(args.alignment);
  }
  SKETCHNAV_ASSIGN_OR_RETURN(const std::vector<align::PoseSample> poses,
                             align::ReadPosesCsv(args.poses));
  SKETCHNAV_ASSIGN_OR_RETURN(const align::SourceFile align_file, Source(args.alignment));
  SKETCHNAV_ASSIGN_OR_RETURN(const align::SourceFile poses_file, Source(args.poses));
  const align::Timeline tl =
      align::Locate(g, rec.result.best.T_sketch_cloud, poses, args.options);

  core::OutputSet outputs;
  outputs.Add(args.output, core::DumpJson(align::TimelineToJson(tl, graph_file, align_file,
                                                                 poses_file, args.options)));
  if (!args.csv.empty()) outputs.Add(args.csv, align::TimelineCsv(tl));
  SKETCHNAV_RETURN_IF_ERROR(outputs.Commit());

  size_t none = 0;
  for (const align::TimelineEntry& e : tl.entries) none += e.region.empty() ? 1 : 0;
  std::printf("%s -> %s: %zu poses, t %.3f .. %.3f s, %zu events, %zu poses in no region\n",
              args.poses.c_str(), args.output.c_str(), tl.entries.size(), tl.entries.front().t_s,
              tl.entries.back().t_s, tl.events.size(), none);
  for (const align::RegionDwell& d : tl.dwell) {
    std::printf("  %s (floor %s): %.2f s, %d %s\n", d.region.c_str(), d.floor.c_str(),
                d.duration_s, d.visits, d.visits == 1 ? "visit" : "visits");
  }
  if (rec.result.ambiguous) {
    std::printf("warning: %s is ambiguous; the timeline uses its best pose\n",
                args.alignment.c_str());
  }
  return core::Status::Ok();
}

}  // namespace

void RegisterAlign(CLI::App& app, Outcome& outcome) {
  auto args = std::make_shared<AlignArgs>();
  auto largs = std::make_shared<LocateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "align",
      "Align one floor of a region graph to a point cloud (PCD, PLY, xyz text): T_sketch_cloud, "
      "fitness, covariance, degeneracy and ambiguity (formats/alignment.md); optionally an "
      "overlay picture and the changes the cloud shows (formats/changes.md). Exit 3 on a bad "
      "input, 4 when no pose is found or sim2's scale diverges; nothing is written then.");
  cmd->require_subcommand(0, 1);
  cmd->add_option("--graph", args->graph, "Region graph file (.graph.json); required");
  cmd->add_option("--cloud", args->cloud,
                  "Point cloud, metres: PCD (ascii, binary, binary_compressed), PLY, or xyz text "
                  "(.xyz/.txt/.csv); required");
  cmd->add_option("--floor", args->floor, "Floor id to align to (default: the first floor)");
  cmd->add_option("--init", args->init,
                  "Initial guess x,y,yaw of T_sketch_cloud (metres, metres, radians); default: "
                  "a global search over the whole floor");
  cmd->add_option("--mode", args->mode,
                  "se2 (x, y, yaw), sim2 (+ uniform scale, sketches not to scale) or xyz-yaw "
                  "(3D clouds)");
  cmd->add_option("--band", args->band_half_m,
                  "Half-height of the band of wall points kept around the floor's flight height, "
                  "metres (> 0); default: every point (2D scans)");
  cmd->add_option("--voxel", args->voxel_m, "Voxel grid leaf, metres (>= 0.001)");
  cmd->add_option("--inlier-dist", args->inlier_dist_m,
                  "A point this close to a sketch wall is an inlier, metres (> 0)");
  cmd->add_option("--min-scale", args->min_scale,
                  "sim2: smallest scale accepted; a refinement leaving [min, max] has diverged "
                  "(exit 4, nothing written) (> 0)");
  cmd->add_option("--max-scale", args->max_scale, "sim2: largest scale accepted (> --min-scale)");
  cmd->add_option("-o,--output", args->output, "Alignment file to write (.align.json); required");
  cmd->add_option("--overlay", args->overlay,
                  "Also write the floor picture with the aligned points (.png; inliers green, "
                  "outliers red)");
  cmd->add_option("--changes", args->changes,
                  "Also write the changes: obstacles, removed walls, blocked portals (.json)");
  cmd->add_flag("--merged", args->merged,
                "With --changes: the cloud is a map merged from several poses, not one scan from "
                "its origin (no removed-wall or occlusion tests; formats/changes.md)");

  CLI::App* locate = cmd->add_subcommand(
      "locate",
      "Region timeline of a trajectory: poses (t, x, y, z, yaw in the cloud frame) mapped "
      "through an alignment, floor by height, region with hysteresis at doorways "
      "(formats/timeline.md).");
  locate->add_option("--graph", largs->graph,
                     "Region graph file the alignment was made against; required");
  locate->add_option("--align", largs->alignment, "Alignment file (.align.json); required");
  locate->add_option("--poses", largs->poses,
                     "Poses CSV: t,x,y,z,yaw per line (s, m, m, m, rad), optional header; "
                     "required");
  locate->add_option("--hysteresis", largs->options.hysteresis_m,
                     "Distance inside a new region before entering it (and outside before "
                     "leaving into none), metres (0..10)");
  locate->add_option("--floor-margin", largs->options.floor_margin_m,
                     "Height tolerance around a floor's [elevation, elevation + ceiling], metres "
                     "(0..100)");
  locate->add_option("-o,--output", largs->output, "Timeline file to write (.json); required");
  locate->add_option("--csv", largs->csv, "Also write the timeline as CSV");
  locate->callback([largs, &outcome]() { outcome.status = RunLocate(*largs); });
  cmd->callback([args, locate, &outcome]() {
    if (locate->parsed()) return;
    outcome.status = RunAlign(*args);
  });
}

}  // namespace sketchnav::tools
