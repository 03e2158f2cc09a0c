#pragma once
/// @file
/// Room-segmentation score of Bormann et al., "Room Segmentation: Survey, Implementation, and
/// Analysis", ICRA 2016: per-room recall and per-region precision from pixel overlaps, and the
/// rooms' intersection over union.

#include <cstdint>
#include <vector>

#include "sketchnav/sketch/sketch.hpp"

namespace sketchnav::sketch {

/// Recall and precision of a predicted segmentation against the ground truth, both in [0, 1].
struct SegmentationScore {
  /// Mean over ground-truth rooms of the share of the room's area covered by the predicted region
  /// that overlaps it most (0 if there are no rooms).
  double recall = 0.0;
  /// Mean over predicted regions of the share of the region's area inside the ground-truth room it
  /// overlaps most (0 if there are no predicted regions).
  double precision = 0.0;
  /// Mean over ground-truth rooms of the intersection over union with the predicted region that
  /// overlaps it best, both areas counted where the ground truth != 0 (0 if there are no rooms).
  double mean_iou = 0.0;
  /// Ground-truth rooms (distinct labels != 0 with at least one pixel).
  int gt_rooms = 0;
  /// Predicted regions (distinct labels != 0 with at least one pixel where the ground truth != 0).
  int predicted_regions = 0;
  /// Per ground-truth room, by ascending label: its recall.
  std::vector<double> room_recall;
  /// Per ground-truth room, by ascending label: its best intersection over union.
  std::vector<double> room_iou;
  /// Per predicted region, by ascending label: its precision.
  std::vector<double> region_precision;
};

/// Scores `predicted` against `ground_truth` (Bormann et al. 2016, sec. V). Pixels whose
/// ground-truth label is 0 (walls, outside, door openings) are ignored in both measures; predicted
/// label 0 (no region) is not a region, so ground-truth pixels it covers count against recall.
/// Precondition: both images have the same size and `width * height` pixels (checked).
/// Deterministic; O(pixels + pairs log pairs).
SegmentationScore ScoreSegmentation(const LabelImage& ground_truth, const LabelImage& predicted);

}  // namespace sketchnav::sketch
