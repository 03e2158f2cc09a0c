#pragma once
/// @file
/// SLAM-style occupancy maps of synthetic buildings, made the way a SLAM system makes them, with
/// their ground truth: a test and benchmark fixture (issue 17, "Test data").
///
/// `SimulateSlamMap` flies a 2D LiDAR (sim::Lidar) along a path through a `SynthBuilding`: room
/// anchors joined through door midpoints, planned on the ground-truth plan, some rooms only looked
/// into from their doorway. Windows are open to the laser (rays escape outside), furniture is
/// solid (tables as four legs), people walk about. Each scan is inserted at a drifting pose (a
/// slow, mean-reverting random walk of a few centimetres and a few tenths of a degree) into a
/// log-odds grid: free along each ray up to the hit, occupied at the hit, a ray without a return
/// free up to the range limit only; each cell is updated at most once per scan, hits first;
/// log-odds are clamped. The grid is thresholded as map_server's map_saver does (occupied when
/// p > 0.65, free when p < 0.196, else unknown) and cropped to its known cells plus a border.
///
/// Frames: the map frame is the building frame (the drift starts at zero at the first scan); pixel
/// (col, row), row 0 at the top, has its centre at (origin.x + (col + 0.5) res, origin.y +
/// (height - row - 0.5) res), as in synth.hpp and map_server.
///
/// Deterministic: the same building, options and seed give the same bytes (core::Rng streams, no
/// threads, no std::*_distribution). No OpenCV or sim type appears in this header.

#include <cstdint>
#include <string>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/sketch/score.hpp"
#include "sketchnav/sketch/sketch.hpp"
#include "sketchnav/sketch/synth.hpp"

namespace sketchnav::sketch {

/// Options of `SimulateSlamMap`. Lengths in metres, angles in radians.
struct SlamSimOptions {
  // --- path ---
  /// Distance between scans along the path, m, in [0.05, 5]. Default 0.4 (a robot at 0.4 m/s
  /// with a 1 Hz map update).
  double scan_spacing_m = 0.4;
  /// The path keeps at least this far from walls, pillars and furniture (m, in [0.1, 1]); doors
  /// narrower than twice this are not passed. Default 0.25 (doors from 0.5 m).
  double clearance_m = 0.25;
  /// Probability that a room (kind room, a leaf of the tour) is not entered but only scanned from
  /// its doorway, in [0, 1]. Default 0.25.
  double skip_room_probability = 0.25;

  // --- LiDAR (sim::LidarOptions of a 360 deg 2D scanner) ---
  /// Beams over 360 deg, in [36, 7200]. Default 720 (0.5 deg).
  int beams = 720;
  /// No return beyond this range, m, in (min_range_m, 100]. Default 12 (a low-cost scanner; use
  /// 25-30 for a long-range one).
  double max_range_m = 12.0;
  /// Blind zone, m, in [0, 1]. Default 0.1.
  double min_range_m = 0.1;
  /// Range noise standard deviation, m, in [0, 0.2]. Default 0.02.
  double noise_sigma_m = 0.02;
  /// Share of returns replaced by a random shorter range (dust, glass), in [0, 0.2]. Default
  /// 0.002.
  double outlier_fraction = 0.002;
  /// Sensor height above the floor, m, in (0, 2]: furniture lower than this is not seen.
  /// Default 0.3 (below table tops: tables are seen as their legs).
  double sensor_height_m = 0.3;

  // --- pose drift (Ornstein-Uhlenbeck random walk per scan on the insertion pose) ---
  /// Stationary standard deviation of the x and y drift, m, in [0, 0.5]. Default 0.02 (the
  /// largest drift over a run of a few hundred scans is then about 5-8 cm).
  double drift_sigma_m = 0.02;
  /// Stationary standard deviation of the yaw drift, rad, in [0, 0.1]. Default 0.003 (0.17 deg;
  /// 3 cm at 10 m).
  double drift_sigma_rad = 0.003;
  /// Path length over which the drift decorrelates (e^-1), m, in [0.5, 1000]. Default 15.
  double drift_correlation_m = 15.0;

  // --- people (vertical cylinders walking inside spaces; they leave traces) ---
  /// Number of people, in [0, 100]. Default 2.
  int people = 2;
  /// Their radius, m, in [0.1, 0.5]. Default 0.22.
  double person_radius_m = 0.22;
  /// Distance a person walks per scan, m, in [0, 2]. Default 0.3.
  double person_step_m = 0.3;

  // --- obstacles and windows ---
  /// Furniture with both sides at least 0.8 m (tables, desks) is seen as four 5 cm legs; smaller
  /// pieces (cabinets) as solid boxes. false: every piece solid. Default true.
  bool table_legs = true;
  /// Add a window every this many metres along the outer walls (m, 0 or in [1.5, 50]; 0 = only
  /// the building's own windows), `added_window_width_m` wide, away from corners, doors and
  /// existing windows. Default 0.
  double added_window_spacing_m = 0.0;
  /// Width of the added windows, m, in [0.5, 3]. Default 1.2.
  double added_window_width_m = 1.2;

  // --- occupancy grid ---
  /// Cell size, m, in [0.01, 0.2]. Default 0.05 (gmapping, slam_toolbox).
  double resolution_m = 0.05;
  /// Log-odds added at a hit (> 0) and along a ray before it (< 0), and the clamp range
  /// (clamp_min < 0 < clamp_max). Defaults 0.85 (p 0.70), -0.4 (p 0.40), [-2, 3.5] (p 0.12 ..
  /// 0.97), as in octomap-like mappers: a cell needs four free passes to be exported free.
  double hit_log_odds = 0.85;
  double miss_log_odds = -0.4;
  double clamp_min_log_odds = -2.0;
  double clamp_max_log_odds = 3.5;
  /// Unknown cells kept around the known ones when the grid is cropped, in [0, 1000]. 0: cropped
  /// to the known cells, as slam_toolbox and cartographer maps come (laser fans reach the image
  /// border). Default 20 (a gmapping-like margin of unknown).
  int border_cells = 20;

  // --- ground truth ---
  /// A space is a ground-truth room only if at least this much of it is known in the map (m^2,
  /// >= 0): a room seen through a door as a sliver is not asked of the segmentation. Default 1.
  double min_observed_area_m2 = 1.0;

  /// Ok, or an error naming the field, its value and the rule ("SlamSimOptions.beams = 3: must
  /// be in [36, 7200]").
  core::Status Validate() const;
};

/// A simulated SLAM map with its ground truth.
struct SlamMap {
  /// The exported map_server picture: occupied 0, free 254, unknown 205 (trinary).
  GreyImage occupancy;
  /// Ground truth, same size: 1-based index into `SynthBuilding::spaces` for every pixel whose
  /// centre is in a space's free area (pillars excluded; furniture included) and that is known
  /// (free or occupied) in `occupancy`; 0 elsewhere, and for spaces whose known area is below
  /// `min_observed_area_m2`.
  LabelImage labels;
  double resolution_m = 0.05;
  /// Map-frame position of the lower-left corner of the lower-left pixel (map_server `origin`).
  core::Vec2 origin_m = core::Vec2::Zero();
  /// The building the map was made of, with any windows added by the options.
  SynthBuilding building;
  /// The true sensor positions of the scans, in order, m.
  std::vector<core::Vec2> path_m;
  /// Per space (index into building.spaces): known area in the map (m^2), whether the robot
  /// entered it, and whether it is a ground-truth room (label kept).
  std::vector<double> observed_area_m2;
  std::vector<bool> entered;
  std::vector<bool> is_truth_room;
  /// Largest |translation drift| over the scans, m.
  double max_drift_m = 0.0;
};

/// Adds windows to the outer walls of `building` (on the footprint's centre line): one every
/// `spacing_m` along each outer wall, `width_m` wide, at least 0.5 m plus half a wall from its
/// corners and clear (0.3 m) of doors and existing windows. Deterministic (no random draws).
void AddOuterWindows(SynthBuilding& building, double spacing_m, double width_m);

/// Simulates a SLAM run through `building` and returns the map and its ground truth.
/// Errors: invalid options; a building in which no path can be planned (no space wider than
/// twice `clearance_m`). Deterministic in (building, options, seed).
core::Result<SlamMap> SimulateSlamMap(const SynthBuilding& building, const SlamSimOptions& options,
                                      uint64_t seed);

/// How a SLAM map is exported, as users hand them over.
enum class SlamExportStyle {
  kTrinary,     ///< map_server trinary PGM (0 / 254 / 205) + YAML.
  kBlackWhite,  ///< PGM + YAML: free 255, everything else (occupied and unknown) 0.
  kGreyPng,     ///< A plain PNG: free 255, unknown `unknown_grey`, occupied 0; no YAML.
};

/// "trinary", "bw", "grey_png".
const char* ToString(SlamExportStyle style);

/// The picture of `map` in `style` (`unknown_grey`, 0-255, is the unknown level of kGreyPng).
GreyImage ExportSlamImage(const SlamMap& map, SlamExportStyle style, int unknown_grey = 128);

/// The files of one exported SLAM map.
struct SlamMapFiles {
  /// What to give RasterToGraph (the YAML, or the PNG).
  std::string plan_path;
  /// RasterOptions::resolution_m to pass: 0 for a YAML (it carries its own), the map's for a PNG.
  double resolution_m = 0.0;
  std::string labels_path;  ///< 16-bit PNG ground truth (EncodeLabelsPng), same size.
  std::string truth_path;   ///< JSON ground truth (SlamTruthJson).
};

/// Writes `<dir>/<stem>.pgm|.png` (+ `.yaml` for map_server styles; kGreyPng with unknown 128),
/// `<stem>.labels.png` and `<stem>.truth.json` into the existing folder `dir`. Errors: encoding
/// or writing failures.
core::Result<SlamMapFiles> WriteSlamMap(const SlamMap& map, SlamExportStyle style,
                                        const std::string& dir, const std::string& stem);

/// The ground truth as JSON (`"format": "sketchnav.synth_slam_truth"`, version 1): resolution,
/// origin and size of the map, `room_count` (ground-truth rooms), `rooms` (label, name, kind,
/// free-area outline, area, known area, entered), `doors` (p0, p1, width, the labels of both
/// sides, 0 = outside or not a room, passage), `windows`, the scan path. Metres, map frame.
/// Deterministic (fixed key order, numbers rounded to 1e-6).
std::string SlamTruthJson(const SlamMap& map);

/// How well a raster-pipeline result fits a SLAM map.
struct SlamScore {
  /// Bormann et al. 2016 recall / precision against `map.labels` (score.hpp).
  SegmentationScore segmentation;
  /// Mean over ground-truth rooms of the IoU with the best-overlapping region (pixels whose
  /// truth label is 0 ignored), in [0, 1].
  double mean_iou = 0.0;
  /// Share of the building's free cells that some region's polygon covers, in [0, 1]. The
  /// building's free cells: the map's free cells inside the footprint, which is the map's
  /// occupied cells closed with a disc of radius 1.5 m and their holes filled (free cells outside
  /// it are laser fans into the open, not asked of the graph).
  double coverage = 0.0;
  int building_free_cells = 0;
  /// The region graph is connected through its portals (false for an empty graph).
  bool connected = false;
  /// Regions of the graph; ground-truth rooms of the map.
  int regions = 0;
  int truth_rooms = 0;
};

/// Scores `result` (RasterToGraph of an export of `map`; its labels must be the map's size,
/// checked) against the map's ground truth. Deterministic.
SlamScore ScoreSlamMap(const SlamMap& map, const SketchResult& result);

/// One map of the SLAM test set.
struct SlamCase {
  std::string name;  ///< "slam_offices", ...
  SynthParams params;
  uint64_t seed = 0;
  SlamSimOptions sim;
};

/// The SLAM benchmark set (fixed seeds): offices along a corridor (also cropped to its known
/// cells, border_cells 0), two office wings, a hall with side rooms and furniture, a large open
/// hall with windows and a long-range scanner, an L-shaped floor. `small`: two quick maps for the
/// regression test (small offices, a small hall with windows).
std::vector<SlamCase> SlamTestSet(bool small = false);

}  // namespace sketchnav::sketch
