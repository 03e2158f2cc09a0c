#include "sketchnav/sketch/score.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace sketchnav::sketch {
namespace {

// Rows given top to bottom, one digit per pixel.
LabelImage Make(const std::vector<std::vector<uint16_t>>& rows) {
  LabelImage img;
  img.height = static_cast<int>(rows.size());
  img.width = static_cast<int>(rows[0].size());
  for (const auto& r : rows) img.pixels.insert(img.pixels.end(), r.begin(), r.end());
  return img;
}

TEST(ScoreSegmentation, PerfectSegmentationWithOtherLabelsScoresOne) {
  const LabelImage gt = Make({{1, 1, 2, 2}, {1, 1, 2, 2}});
  const LabelImage pred = Make({{7, 7, 3, 3}, {7, 7, 3, 3}});
  const SegmentationScore s = ScoreSegmentation(gt, pred);
  EXPECT_DOUBLE_EQ(s.recall, 1.0);
  EXPECT_DOUBLE_EQ(s.precision, 1.0);
  EXPECT_DOUBLE_EQ(s.mean_iou, 1.0);
  EXPECT_EQ(s.gt_rooms, 2);
  EXPECT_EQ(s.predicted_regions, 2);
}

TEST(ScoreSegmentation, UnderSegmentationKeepsRecallAndHalvesPrecision) {
  // One predicted region over two equal rooms: each room fully covered (recall 1), the region is
  // half inside its best room (precision 0.5).
  const LabelImage gt = Make({{1, 1, 2, 2}, {1, 1, 2, 2}});
  const LabelImage pred = Make({{5, 5, 5, 5}, {5, 5, 5, 5}});
  const SegmentationScore s = ScoreSegmentation(gt, pred);
  EXPECT_DOUBLE_EQ(s.recall, 1.0);
  EXPECT_DOUBLE_EQ(s.precision, 0.5);
  EXPECT_DOUBLE_EQ(s.mean_iou, 0.5);  // each room is half of the region
  EXPECT_EQ(s.gt_rooms, 2);
  EXPECT_EQ(s.predicted_regions, 1);
}

TEST(ScoreSegmentation, OverSegmentationKeepsPrecisionAndLowersRecall) {
  // One room of 8 pixels split 4 / 2 / 2: recall 4/8, precision 1.
  const LabelImage gt = Make({{1, 1, 1, 1}, {1, 1, 1, 1}});
  const LabelImage pred = Make({{1, 1, 2, 3}, {1, 1, 2, 3}});
  const SegmentationScore s = ScoreSegmentation(gt, pred);
  EXPECT_DOUBLE_EQ(s.recall, 0.5);
  EXPECT_DOUBLE_EQ(s.precision, 1.0);
  EXPECT_EQ(s.predicted_regions, 3);
}

TEST(ScoreSegmentation, GroundTruthZeroIsIgnoredInBothMeasures) {
  // Column 2 is wall (0) in the ground truth; the prediction puts region 9 there and spills
  // region 1 into it: neither counts. Region 9 lies only on ignored pixels, so it is no region.
  const LabelImage gt = Make({{1, 1, 0, 2}, {1, 1, 0, 2}});
  const LabelImage pred = Make({{1, 1, 1, 2}, {1, 1, 9, 2}});
  const SegmentationScore s = ScoreSegmentation(gt, pred);
  EXPECT_DOUBLE_EQ(s.recall, 1.0);
  EXPECT_DOUBLE_EQ(s.precision, 1.0);
  EXPECT_EQ(s.predicted_regions, 2);
}

TEST(ScoreSegmentation, UnlabelledPredictionCountsAgainstRecall) {
  const LabelImage gt = Make({{1, 1, 1, 1}});
  const LabelImage pred = Make({{4, 4, 0, 0}});
  const SegmentationScore s = ScoreSegmentation(gt, pred);
  EXPECT_DOUBLE_EQ(s.recall, 0.5);
  EXPECT_DOUBLE_EQ(s.precision, 1.0);
}

TEST(ScoreSegmentation, MixedKnownAnswer) {
  // GT: room 1 = 6 px (rows 0-1, cols 0-2), room 2 = 3 px (row 2, cols 0-2).
  // Pred: region 1 = 5 px of room 1; region 2 = 1 px of room 1 + 2 px of room 2;
  // one px of room 2 unlabelled.
  //   recall:    room 1 best 5/6, room 2 best 2/3             -> (5/6 + 2/3) / 2 = 0.75
  //   precision: region 1 5/5, region 2 best 2/3              -> (1 + 2/3) / 2 = 5/6
  const LabelImage gt = Make({{1, 1, 1}, {1, 1, 1}, {2, 2, 2}});
  const LabelImage pred = Make({{1, 1, 1}, {1, 1, 2}, {2, 2, 0}});
  const SegmentationScore s = ScoreSegmentation(gt, pred);
  EXPECT_NEAR(s.recall, 0.75, 1e-12);
  EXPECT_NEAR(s.precision, 5.0 / 6.0, 1e-12);
  ASSERT_EQ(s.room_recall.size(), 2u);
  EXPECT_NEAR(s.room_recall[0], 5.0 / 6.0, 1e-12);
  EXPECT_NEAR(s.room_recall[1], 2.0 / 3.0, 1e-12);
  ASSERT_EQ(s.region_precision.size(), 2u);
  EXPECT_NEAR(s.region_precision[1], 2.0 / 3.0, 1e-12);
  //   IoU:       room 1 best 5 / (6 + 5 - 5), room 2 best 2 / (3 + 3 - 2) -> (5/6 + 1/2) / 2
  ASSERT_EQ(s.room_iou.size(), 2u);
  EXPECT_NEAR(s.room_iou[0], 5.0 / 6.0, 1e-12);
  EXPECT_NEAR(s.room_iou[1], 0.5, 1e-12);
  EXPECT_NEAR(s.mean_iou, 2.0 / 3.0, 1e-12);
}

TEST(ScoreSegmentation, EmptyPredictionScoresZero) {
  const LabelImage gt = Make({{1, 2}});
  const LabelImage pred = Make({{0, 0}});
  const SegmentationScore s = ScoreSegmentation(gt, pred);
  EXPECT_DOUBLE_EQ(s.recall, 0.0);
  EXPECT_DOUBLE_EQ(s.precision, 0.0);
  EXPECT_EQ(s.gt_rooms, 2);
  EXPECT_EQ(s.predicted_regions, 0);
}

TEST(ScoreSegmentationDeathTest, SizeMismatchIsABug) {
  const LabelImage a = Make({{1, 2}});
  const LabelImage b = Make({{1}, {2}});
  EXPECT_DEATH(ScoreSegmentation(a, b), "check failed");
}

}  // namespace
}  // namespace sketchnav::sketch
