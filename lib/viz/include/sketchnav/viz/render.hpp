#pragma once
/// @file
/// Pictures of a region graph: a PNG or SVG of one floor (`sketchnav render`), and the preview of
/// `sketchnav sketch2graph --preview` (the plan with its regions tinted). Regions are filled with
/// distinct colours chosen by their index in `graph.regions`, so the same graph always gives the
/// same picture. No OpenCV type appears here.

#include <string>

#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"
#include "sketchnav/sketch/sketch.hpp"

namespace sketchnav::viz {

/// How RenderGraphPng / RenderGraphSvg draw one floor.
struct RenderOptions {
  /// Scale (px per m, finite, in (0, 10000]). Default 40 (a 25 m floor is 1000 px wide).
  double pixels_per_metre = 40.0;
  /// Blank border around the floor's extent (px, 0..10000). Default 20.
  int margin_px = 20;
  /// Write each region's id and kind (and its name when it differs from the id) at its task point.
  bool draw_names = true;
  /// Write each portal's width ("0.80 m") beside it.
  bool draw_portal_widths = true;
  /// Floor id to draw; "" = the first floor of the graph.
  std::string floor;

  /// Error naming the field, value and rule, or ok.
  core::Status Validate() const;
};

/// The RGB colour (0xRRGGBB) of the region with index `index`: golden-ratio hues, pastel, so that
/// neighbours in index order differ. Deterministic.
uint32_t RegionColour(size_t index);

/// PNG bytes of one floor, y up (north at the top): regions filled and outlined, walls, portals as
/// thick segments (doors red, openings orange, vertical portals blue), labels per `options`. The
/// image covers the floor's regions, walls and portals plus the margin. Errors: invalid options,
/// unknown floor (names the floors), a floor with nothing to draw, an image over 100 megapixels
/// or 32767 px on a side (lower pixels_per_metre).
core::Result<std::string> RenderGraphPng(const graph::RegionGraph& graph,
                                         const RenderOptions& options);

/// PNG bytes of the preview of `sketchnav sketch2graph --preview`: the plan image at `plan_path`
/// (an image, or a map_server YAML naming one) in grey, each pixel with a non-zero label tinted by
/// its region's colour (`labels` holds 1-based indices into `graph.regions`), region names at the
/// task points and portals with their widths, in the plan's pixel frame (floor.frame.MetresToPixel).
/// The floor drawn is the one whose frame.file equals `plan_path`, else the floor of the first
/// labelled region. Errors: unreadable plan, plan size differing from `labels`, a label beyond the
/// region count, a floor without a raster frame.
core::Result<std::string> RenderPreviewPng(const graph::RegionGraph& graph,
                                           const sketch::LabelImage& labels,
                                           const std::string& plan_path);

/// Ok if RenderGraphPng / RenderGraphSvg can draw `options.floor` of `graph`; otherwise the error
/// RenderGraphPng would return (invalid options, unknown or empty floor, image too large).
core::Status CheckRenderable(const graph::RegionGraph& graph, const RenderOptions& options);

/// Where RenderGraphPng puts one floor: pixel (u, v) of graph point p is
/// u = margin_px + (p.x - min_x_m) * pixels_per_metre, v = margin_px + (max_y_m - p.y) *
/// pixels_per_metre (y down), in a width_px x height_px picture. For drawing on top of it.
struct FloorPixelFrame {
  std::string floor;
  double min_x_m = 0.0;
  double max_y_m = 0.0;
  double pixels_per_metre = 40.0;
  int margin_px = 20;
  int width_px = 0;
  int height_px = 0;
};

/// The pixel frame RenderGraphPng uses for `options.floor`; its errors are CheckRenderable's.
core::Result<FloorPixelFrame> FloorFrame(const graph::RegionGraph& graph,
                                         const RenderOptions& options);

/// SVG text of one floor with the same layout and colours as RenderGraphPng (y flipped so north
/// is up): one `<path class="region">` per region of the floor (holes by even-odd fill), one
/// `<line class="portal ...">` per portal, walls as polylines, labels as `<text>`. Deterministic
/// (coordinates with 2 decimals). When CheckRenderable fails, the SVG holds only a comment with
/// its message: call CheckRenderable first to report the error properly.
std::string RenderGraphSvg(const graph::RegionGraph& graph, const RenderOptions& options);

}  // namespace sketchnav::viz
