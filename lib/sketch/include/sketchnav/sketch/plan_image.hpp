#pragma once
/// @file
/// The pixels of a raster plan as the raster pipeline reads them, for pictures drawn on the plan
/// (the preview of `sketchnav sketch2graph --preview`). No OpenCV type appears here.

#include <string>

#include "sketchnav/core/status.hpp"
#include "sketchnav/io/image.hpp"
#include "sketchnav/sketch/sketch.hpp"

namespace sketchnav::sketch {

/// The plan at `path` (an image, or a map_server YAML naming one) as RasterToGraph decodes it:
/// 8-bit grey (one channel), row 0 at the top. Errors: RasterToGraph's for the file (missing,
/// not an image, truncated, over options.max_pixels, undecodable, bad YAML).
core::Result<io::Image> LoadPlanGrey(const std::string& path, const RasterOptions& options);

}  // namespace sketchnav::sketch
