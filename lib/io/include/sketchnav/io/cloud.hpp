#pragma once
/// @file
/// Point clouds as sketchnav reads and writes them: PCD (ascii, binary, binary_compressed), PLY
/// (ascii, binary little / big endian) and xyz text (`x y z` or `x,y,z` per line, `#` comments).
/// Points are metres. Every file is untrusted: its header is checked against its size before any
/// allocation, and a malformed file is a BadInput naming the file and what is wrong with it.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "sketchnav/core/status.hpp"

namespace sketchnav::io {

/// A set of 3D points, metres, in the frame of its source (sensor or map).
struct Cloud {
  std::vector<Eigen::Vector3d> points;
};

/// What ReadCloud found.
struct LoadedCloud {
  Cloud cloud;                         ///< Finite points only, in file order.
  std::size_t points_in_file = 0;      ///< Points the file declared / held.
  std::size_t dropped_non_finite = 0;  ///< Points with a NaN or infinite coordinate, dropped.
  std::string format;                  ///< "pcd-ascii", "pcd-binary", "pcd-binary_compressed",
                                       ///< "ply-ascii", "ply-binary_little_endian", ..., "xyz".
};

/// Parameters of ReadCloud.
struct CloudReadOptions {
  /// Files declaring more points than this are refused before reading them; > 0.
  /// Default 50 million.
  std::size_t max_points = 50'000'000;
  /// Ok, or the first violated rule: "<field> = <value>: <rule>".
  core::Status Validate() const;
};

/// Reads `path`; the format is chosen by content (PCD and PLY by their magic line), else by the
/// extension (.xyz, .txt, .csv as xyz text). A file with no finite point is BadInput ("no finite
/// points", or "empty cloud" when it holds none at all).
core::Result<LoadedCloud> ReadCloud(const std::string& path, const CloudReadOptions& options = {});

/// ReadCloud on bytes already in memory: `path` names them in errors and its extension selects
/// xyz text when the content is neither PCD nor PLY.
core::Result<LoadedCloud> ParseCloud(const std::string& bytes, const std::string& path,
                                     const CloudReadOptions& options = {});

/// File encodings the writers produce.
enum class CloudEncoding {
  kPcdAscii,             ///< PCD v0.7, DATA ascii.
  kPcdBinary,            ///< PCD v0.7, DATA binary (little-endian records).
  kPcdBinaryCompressed,  ///< PCD v0.7, DATA binary_compressed (LZF of the field columns).
  kPlyAscii,             ///< PLY ascii 1.0, one `vertex` element.
  kPlyBinary,            ///< PLY binary_little_endian 1.0, one `vertex` element.
  kXyz,                  ///< `x y z` per line.
};

/// The bytes of `cloud` in `encoding`: fields x y z as float32 for PCD / PLY (text encodings with
/// the shortest digits that read back as the same float32, so every PCD / PLY encoding reads back
/// the same coordinates), 6 decimals (1e-6 m) for xyz text. NaN / Inf are written as such.
/// binary_compressed uses our own LZF compressor (readable by PCL). Deterministic: the same cloud
/// gives the same bytes.
std::string EncodeCloud(const Cloud& cloud, CloudEncoding encoding);

}  // namespace sketchnav::io
