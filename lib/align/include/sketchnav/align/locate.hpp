#pragma once
/// @file
/// Localisation on the region graph (`sketchnav align locate`): a trajectory recorded in the
/// cloud frame is mapped through T_sketch_cloud, each pose gets a floor (by height) and a region
/// (graph::GraphIndex), with hysteresis at doorways, and the result is a region timeline with
/// enter / leave events (`formats/timeline.md`, `formats/timeline.schema.json`).
/// Deterministic: the same inputs give the same bytes.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "sketchnav/align/alignment_io.hpp"
#include "sketchnav/core/json_util.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"

namespace sketchnav::align {

/// One pose of a trajectory in the cloud frame.
struct PoseSample {
  double t_s = 0.0;                                 ///< Time, seconds (any origin).
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< Cloud frame, metres.
  double yaw_rad = 0.0;                             ///< Heading about +z, cloud frame.
  int line = 0;                                     ///< 1-based line in the CSV (0 if none).
};

/// Files larger than this are refused by ReadPosesCsv (bytes).
inline constexpr uint64_t kMaxPosesFileBytes = 512ull << 20;

/// Parses poses CSV text: one pose per line, `t,x,y,z,yaw` (seconds, metres, radians; commas,
/// optional spaces around them). An optional first line of column names (`t,x,y,z,yaw`, any
/// spelling that does not start with a number) is skipped; empty lines and lines starting with
/// `#` are ignored. Errors name `source`, the 1-based line and the rule: a wrong number of fields,
/// a field that is not a finite number, t decreasing, no pose at all.
core::Result<std::vector<PoseSample>> ParsePosesCsv(const std::string& text,
                                                    const std::string& source);
/// Reads a poses file (at most kMaxPosesFileBytes) with ParsePosesCsv. Errors name the file.
core::Result<std::vector<PoseSample>> ReadPosesCsv(const std::string& path);

/// Parameters of Locate.
struct LocateOptions {
  /// A pose changes region only once it lies at least this far inside the new region (distance
  /// from the new region's boundary), and leaves into "no region" only once it lies this far
  /// outside the current one. 0 switches at the boundary. Metres, in [0, 10]. Default 0.3 m
  /// (about a UAV's radius plus position noise); raise it for noisy trajectories.
  double hysteresis_m = 0.3;
  /// A pose at height z (sketch frame) belongs to the highest floor with
  /// elevation_m - floor_margin_m <= z <= elevation_m + ceiling_m + floor_margin_m; none when no
  /// floor qualifies. Metres, in [0, 100]. Default 0.5 m (a UAV on the ground, or just under a
  /// ceiling).
  double floor_margin_m = 0.5;
  /// Ok, or the first violated rule: "<field> = <value>: <rule>".
  core::Status Validate() const;
};

/// The state at one pose.
struct TimelineEntry {
  double t_s = 0.0;
  Eigen::Vector2d xy_m = Eigen::Vector2d::Zero();  ///< Sketch frame.
  double z_m = 0.0;                                ///< Sketch frame (building datum).
  double yaw_rad = 0.0;                            ///< Sketch frame, wrapped to (-pi, pi].
  std::string floor;   ///< Floor id, "" when none.
  std::string region;  ///< Region id after hysteresis, "" when none.
  std::string at;      ///< Region id containing the point (no hysteresis), "" when none.
};

/// An enter or leave event.
struct RegionEvent {
  double t_s = 0.0;
  bool enter = true;  ///< False: leave.
  std::string floor;
  std::string region;
};

/// Time spent per region (entries are in first-entered order).
struct RegionDwell {
  std::string region;
  std::string floor;
  double duration_s = 0.0;  ///< Sum over the pose intervals [t_i, t_{i+1}) spent in the region.
  int visits = 0;           ///< Number of enter events.
};

/// The outcome of Locate.
struct Timeline {
  std::vector<TimelineEntry> entries;  ///< One per pose, in input order.
  std::vector<RegionEvent> events;     ///< In time order; a leave precedes the enter it causes.
  std::vector<RegionDwell> dwell;
};

/// Maps `poses` through `T_sketch_cloud` and assigns floors and regions. The hysteresis rule:
/// the first pose takes the region it is in; later, a pose in region B while the state is A
/// switches to B (leave A, enter B) only if it lies >= hysteresis_m inside B; a pose in no region
/// while the state is A leaves A only if it lies >= hysteresis_m outside A (on another floor it
/// leaves at once); from no region, entering B needs >= hysteresis_m inside B.
/// Precondition: options valid and `graph` valid (checked / not checked respectively).
Timeline Locate(const graph::RegionGraph& graph, const Eigen::Matrix4d& T_sketch_cloud,
                const std::vector<PoseSample>& poses, const LocateOptions& options);

/// CSV text: header `t_s,x_m,y_m,z_m,yaw_rad,floor,region,at`, one line per entry, empty fields
/// for none, numbers "%.6f" (times "%.6f" s, angles "%.9f"). Deterministic.
std::string TimelineCsv(const Timeline& timeline);

/// The JSON document (`"format": "sketchnav.timeline"`, `"version": 1`) naming the graph, the
/// alignment and the poses files, the options, the entries, events and dwell.
core::Json TimelineToJson(const Timeline& timeline, const SourceFile& graph,
                          const SourceFile& alignment, const SourceFile& poses,
                          const LocateOptions& options);

}  // namespace sketchnav::align
