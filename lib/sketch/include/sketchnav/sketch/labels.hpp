#pragma once
/// @file
/// The label image of `sketch2graph --labels` as a 16-bit single-channel PNG (formats/labels.md).

#include <string>

#include "sketchnav/core/status.hpp"
#include "sketchnav/sketch/sketch.hpp"

namespace sketchnav::sketch {

/// Encodes `labels` as a 16-bit greyscale PNG (bytes). Error if the image is empty.
core::Result<std::string> EncodeLabelsPng(const LabelImage& labels);

/// Decodes a 16-bit (or 8-bit) single-channel PNG into a LabelImage; `source` names it in errors.
core::Result<LabelImage> DecodeLabelsPng(const std::string& bytes, const std::string& source);

/// Rewrites every non-zero label l as `mapping[l - 1] + 1` (0 stays 0); labels outside the mapping
/// become 0. Used when regions are renumbered after floors are merged.
LabelImage RemapLabels(const LabelImage& labels, const std::vector<int>& mapping);

}  // namespace sketchnav::sketch
