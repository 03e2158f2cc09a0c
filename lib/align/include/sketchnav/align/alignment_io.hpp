#pragma once
/// @file
/// Alignment files (`formats/alignment.md`, `formats/alignment.schema.json`):
/// `"format": "sketchnav.alignment"`, `"version": 1`. They hold an AlignmentResult together with
/// the inputs it came from (the graph file's and the cloud file's SHA-256) and the options that
/// shape how it may be reused (mode, inlier distance, voxel, height band).
///
/// Writing is deterministic: the same record gives the same bytes, and no wall-clock time is
/// written. Lengths are rounded to 1e-6 m, angles and dimensionless numbers (rotation entries,
/// scale, fitness) to 1e-9, covariance entries to 9 significant digits, so that
/// write -> read -> write reproduces the bytes exactly.
///
/// Reading is strict (every key checked, unknown keys rejected with their path) and checks that
/// the matrix and the pose parameters of each estimate agree, so `align locate` can trust them.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sketchnav/align/align.hpp"
#include "sketchnav/core/json_util.hpp"
#include "sketchnav/core/status.hpp"

namespace sketchnav::align {

/// The `"format"` value of an alignment file.
inline constexpr const char* kAlignmentFormat = "sketchnav.alignment";
/// The only `"version"` this code reads and writes.
inline constexpr int kAlignmentVersion = 1;
/// ReadAlignmentFile refuses files larger than this (bytes).
inline constexpr uint64_t kMaxAlignmentFileBytes = 64ull << 20;

/// A source file named in an output: the path as given on the command line and its SHA-256.
struct SourceFile {
  std::string file;
  std::string sha256;  ///< 64 lowercase hex digits.
};

/// Everything an alignment file holds.
struct AlignmentRecord {
  SourceFile graph;  ///< The region graph aligned to.
  SourceFile cloud;  ///< The point cloud aligned.
  /// Options that shaped the result (written so a reader knows what "inlier" meant).
  double inlier_dist_m = 0.10;
  double voxel_m = 0.05;
  std::optional<double> band_half_m;  ///< Absent: every point was used.
  std::optional<core::Pose2> init;    ///< Absent: global search.
  AlignmentResult result;
};

/// The names of the refined parameters of `mode` in covariance order (align.hpp):
/// se2 {x_m, y_m, yaw_rad}, sim2 {x_m, y_m, yaw_rad, scale}, xyz-yaw {x_m, y_m, z_m, yaw_rad}.
std::vector<std::string> ParameterNames(AlignMode mode);

/// The homogeneous T_sketch_cloud of a pose (x, y, z, yaw, scale): the upper-left 3x3 block is
/// scale * R_z(yaw) with 1 at (2, 2), the last column (x, y, z).
Eigen::Matrix4d PoseMatrix(double x_m, double y_m, double z_m, double yaw_rad, double scale);

/// The JSON document of `record` (rounded as described in the file comment). Deterministic.
/// Precondition: every estimate's covariance is empty or square with ParameterNames(mode).size() rows (checked).
core::Json AlignmentToJson(const AlignmentRecord& record);

/// The file text: AlignmentToJson dumped with 2-space indentation and a final newline.
std::string WriteAlignmentJson(const AlignmentRecord& record);

/// Parses an alignment document. `source` (a file name or "") is attached to errors as their
/// file. Errors name the JSON path: not an object, wrong format or version, missing or mistyped
/// fields, unknown keys, unknown mode, a matrix that is not 4x4 or disagrees with the pose
/// (by more than 1e-5), a covariance of the wrong size, a malformed SHA-256, fitness outside
/// [0, 1], a scale <= 0.
core::Result<AlignmentRecord> AlignmentFromJson(const core::Json& json, const std::string& source);

/// Reads and parses an alignment file (at most kMaxAlignmentFileBytes). Errors name the file.
core::Result<AlignmentRecord> ReadAlignmentFile(const std::string& path);

/// Rounds to `digits` significant decimal digits (and -0 to 0); non-finite values unchanged.
double RoundSignificant(double v, int digits);

}  // namespace sketchnav::align
