#pragma once
/// @file
/// Room segmentation of a classified raster plan (private to lib/sketch).

#include <cstdint>
#include <opencv2/core.hpp>

#include "sketchnav/core/numeric.hpp"
#include "sketchnav/sketch/sketch.hpp"

namespace sketchnav::sketch::raster {

/// v (a pixel count made from an option in metres or square metres, whole already: a ceil or
/// floor) clamped to [0, limit]; NaN gives 0. Options may be any finite value; callers pass a
/// limit just past the image (its longer side or its area, plus one), where a larger count
/// changes nothing.
template <typename Int>
Int PixelCount(double v, Int limit) {
  return core::SaturatingCast<Int>(v, 0, limit);
}

/// The segmentation of one plan.
struct Segmentation {
  /// CV_32S, same size as the plan: 0 = no region (walls, unknown, outside, pillars, dropped
  /// pieces), k = region k (1-based, numbered by first pixel in row-major order).
  cv::Mat labels;
  int region_count = 0;
  /// CV_8U 0/255: the cleaned wall ink (after specks, thin drawing lines and clutter are removed).
  cv::Mat walls;
  /// CV_8U 0/255: what a vehicle cannot pass. In a drawing: the walls, pillars and solid furniture
  /// (clutter drawn solid that is not text), not text, door swings or other thin lines. In an
  /// occupancy grid: every occupied cell the laser saw (specks and clutter included), less the
  /// occupied cells read as unknown (deep inside an all-black export).
  cv::Mat obstacles;
  /// Estimated main wall thickness, pixels (median of the ink's local stroke width).
  int wall_thickness_px = 0;
  /// CV_8U 0/255: the building's footprint (RasterOptions::max_facade_gap_m) less the free pieces
  /// that reach the image border; free pixels outside it are in no region.
  cv::Mat footprint;
};

/// Exact Euclidean distance (pixels, CV_32F) from each pixel to the nearest zero pixel of `mask`
/// (CV_8U); 0 on zero pixels. Linear time. (OpenCV 4.6's DIST_MASK_PRECISE is wrong on images
/// wider than 4096 px.)
cv::Mat ExactDistance(const cv::Mat& mask);

/// The building's footprint (CV_8U 0/255) of `occupied` (CV_8U nonzero = occupied): the pixels
/// that are occupied, or enclosed by occupied pixels once every gap up to `gap_px` wide between
/// them is closed (a morphological closing by a disc of diameter `gap_px`, exact, by two distance
/// transforms), holes filled. `gap_px` <= 0: every pixel. Linear time.
cv::Mat BuildingFootprint(const cv::Mat& occupied, double gap_px);

/// Segments `classes` (CV_8U PixelClass values) at `resolution_m` metres per pixel; `lean_free`
/// (CV_8U 0/255) marks pixels nearer to free than to occupied, used for small unknown pieces;
/// `drawing` is true for a drawn plan (a plain image: lines are at least one pixel wide at any
/// resolution), false for an occupancy grid (map_server YAML: pixels are measured cells):
/// unknown fringes and specks are cleaned, thin drawing lines dropped when walls are thicker,
/// free-standing clutter filled, then the free space is flooded from its distance-transform maxima
/// in decreasing clearance (a max-tree), keeping two basins apart where they meet through a
/// passage that is at most `max_door_width_m` wide and narrower than both by
/// `door_narrowing_ratio` (a door), through a gap in a wall up to `max_opening_width_m` wide
/// (both ends wall ends at most `max_jamb_depth_m` thick, the spaces on both sides wider), or
/// through a door-wide passage to the outside (the basin that reaches the image border) that
/// narrows at all. In an occupancy grid, free space outside the building's footprint is not
/// flooded (BuildingFootprint of the non-free cells over `max_facade_gap_m`), and occupied cells
/// far from free space are unknown. Pieces below `min_region_area_m2` merge into the neighbour
/// they share most boundary with; pieces touching the image border are outside. Furniture against
/// the walls (ink thicker than the walls, less the wall behind it, at most `max_clutter_size_m`
/// long, touching one region) takes its region's label; `walls` keeps it.
/// Deterministic; O(pixels) apart from the counting sort over clearance levels.
Segmentation SegmentPlan(const cv::Mat& classes, const cv::Mat& lean_free, double resolution_m,
                         bool drawing, const RasterOptions& options);

}  // namespace sketchnav::sketch::raster
