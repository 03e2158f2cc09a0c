#pragma once
/// @file
/// The alignment overlay of `sketchnav align --overlay`: one floor drawn as RenderGraphPng draws
/// it, with the aligned cloud's points on top, inliers and outliers in two colours. Deterministic.
/// No OpenCV type appears here.

#include <cstdint>
#include <string>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"
#include "sketchnav/viz/render.hpp"

namespace sketchnav::viz {

/// How RenderAlignmentOverlayPng draws.
struct OverlayOptions {
  /// The floor picture underneath (floor, scale, margin, labels). Default: RenderOptions{}.
  RenderOptions render;
  /// Radius of a point's dot, pixels, 0..20 (0: one pixel). Default 1.
  int point_radius_px = 1;
  /// Colours, 0xRRGGBB. Defaults: inliers green (0x1a9641), outliers red (0xd7191c).
  uint32_t inlier_rgb = 0x1a9641;
  uint32_t outlier_rgb = 0xd7191c;
  /// Ok, or the first violated rule ("<field> = <value>: <rule>"; render's rules too).
  core::Status Validate() const;
};

/// PNG bytes: `options.render.floor` of `graph` with `points_sketch` (graph frame, metres) drawn
/// as dots, inliers first and outliers on top (so that the few outliers stay visible). Points
/// outside the picture are skipped. Precondition: `inlier.size() == points_sketch.size()`
/// (checked). Errors: invalid options, and RenderGraphPng's (unknown or empty floor, too large).
core::Result<std::string> RenderAlignmentOverlayPng(const graph::RegionGraph& graph,
                                                    const std::vector<core::Vec2>& points_sketch,
                                                    const std::vector<bool>& inlier,
                                                    const OverlayOptions& options);

}  // namespace sketchnav::viz
