#pragma once
/// @file
/// Raster plan input (private to lib/sketch): map_server YAML, decoding to 8-bit grey (through
/// lib/io), and pixel classification into free / unknown / occupied.

#include <opencv2/core.hpp>

#include <string>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/io/image.hpp"
#include "sketchnav/sketch/sketch.hpp"

namespace sketchnav::sketch::raster {

/// Image headers are read by the codec module (lib/io); the raster pipeline refers to them here.
using io::ImageFormat;
using io::ImageHeader;
using io::ReadImageHeader;

/// Pixel classes of the classified plan (values of the CV_8U class image).
enum PixelClass : uint8_t { kFree = 0, kUnknown = 1, kOccupied = 2 };

/// How grey levels map to classes.
struct ClassRule {
  /// map_server thresholds (YAML input): p = (255 - v) / 255, or v / 255 with negate; occupied if
  /// p > occupied_thresh, free if p < free_thresh, else unknown.
  bool map_server = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  bool negate = false;
  /// map_server `mode: raw`: the level is the occupancy in percent, levels above 100 unknown.
  bool raw = false;
  /// Plain images: RasterOptions' grey levels.
  int free_min = 200;
  int unknown_min = 180;
  int unknown_max = 230;
  int occupied_max = 100;
};

/// A loaded plan: grey pixels plus what is needed to place them in metres.
struct RasterInput {
  cv::Mat grey;                ///< CV_8U, row 0 at the top.
  ClassRule rule;              ///< Classification of `grey`.
  double resolution_m = 0.0;   ///< Metres per pixel (> 0).
  core::Pose2 origin;          ///< map_server origin (or identity).
  std::string image_path;      ///< The image file actually decoded.
  std::string sha256;          ///< Of the bytes of the path given (YAML or image).
};

/// Loads `path` (an image or a map_server YAML). Errors name the file: missing, not an image,
/// truncated, too large (before decoding), empty, undecodable, no resolution, bad YAML.
core::Result<RasterInput> LoadRasterInput(const std::string& path, const RasterOptions& options);

/// Classifies grey levels into a CV_8U image of PixelClass values. Unknown is never free.
cv::Mat ClassifyPixels(const cv::Mat& grey, const ClassRule& rule);

/// 255 where a grey level is nearer to free than to occupied (the midpoint of the two classes;
/// map_server: p below the mean of the thresholds), else 0. Decides anti-aliased edges.
cv::Mat LeanFreePixels(const cv::Mat& grey, const ClassRule& rule);

/// The class of one grey level under `rule` (the lookup table behind ClassifyPixels).
PixelClass ClassifyLevel(int level, const ClassRule& rule);

}  // namespace sketchnav::sketch::raster
