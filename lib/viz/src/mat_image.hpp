#pragma once
/// @file
/// cv::Mat <-> io::Image, and the PNG encoding of the pictures lib/viz draws with OpenCV
/// (private to lib/viz). OpenCV stores colour as BGR(A), io::Image as RGB(A).

#include <opencv2/core.hpp>
#include <string>

#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"
#include "sketchnav/io/image.hpp"
#include "sketchnav/viz/render.hpp"

namespace sketchnav::viz {

/// Copies a CV_8UC1, CV_8UC3 (BGR), CV_8UC4 (BGRA) or CV_16UC1 matrix into an io::Image (grey,
/// RGB, RGBA). Precondition (checked): one of those types, not empty.
io::Image ImageFromMat(const cv::Mat& mat);

/// ImageFromMat then io::EncodePng. `kFast` is what every picture of the tools uses.
core::Result<std::string> EncodeMatPng(const cv::Mat& mat,
                                       io::PngEffort effort = io::PngEffort::kFast);

/// The floor picture of RenderGraphPng as a CV_8UC3 (BGR) matrix, before PNG encoding; the
/// overlay and plan pictures draw on it. Errors: those of RenderGraphPng.
core::Result<cv::Mat> RenderGraphMat(const graph::RegionGraph& graph, const RenderOptions& options);

}  // namespace sketchnav::viz
