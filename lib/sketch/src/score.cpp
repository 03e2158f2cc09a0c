#include "sketchnav/sketch/score.hpp"

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "sketchnav/core/check.hpp"

namespace sketchnav::sketch {
namespace {

struct PairCount {
  uint16_t gt = 0;
  uint16_t pred = 0;
  int64_t count = 0;
};

}  // namespace

SegmentationScore ScoreSegmentation(const LabelImage& ground_truth, const LabelImage& predicted) {
  SKETCHNAV_CHECK(ground_truth.width == predicted.width);
  SKETCHNAV_CHECK(ground_truth.height == predicted.height);
  const size_t n = static_cast<size_t>(ground_truth.width) * ground_truth.height;
  SKETCHNAV_CHECK(ground_truth.pixels.size() == n && predicted.pixels.size() == n);

  // Overlap counts per (gt, pred) pair, over pixels with gt != 0. Labels come in long runs, so the
  // last pair is cached; the hash map only gives counts, which are copied and sorted below so no
  // iteration order reaches the result.
  std::unordered_map<uint32_t, int64_t> pairs;
  uint32_t last_key = 0xffffffffu;
  int64_t last_run = 0;
  auto flush = [&]() {
    if (last_run > 0) pairs[last_key] += last_run;
    last_run = 0;
  };
  for (size_t i = 0; i < n; ++i) {
    const uint16_t g = ground_truth.pixels[i];
    if (g == 0) continue;
    const uint32_t key = (static_cast<uint32_t>(g) << 16) | predicted.pixels[i];
    if (key != last_key) {
      flush();
      last_key = key;
    }
    ++last_run;
  }
  flush();

  std::vector<PairCount> counts;
  counts.reserve(pairs.size());
  for (const auto& [key, count] : pairs) {
    counts.push_back({static_cast<uint16_t>(key >> 16), static_cast<uint16_t>(key & 0xffffu), count});
  }
  std::sort(counts.begin(), counts.end(), [](const PairCount& a, const PairCount& b) {
    return a.gt != b.gt ? a.gt < b.gt : a.pred < b.pred;
  });

  // Room areas (all its pixels, including those predicted as 0) and the best region overlap.
  std::vector<int64_t> gt_area(65536, 0), gt_best(65536, 0);
  std::vector<int64_t> pred_area(65536, 0), pred_best(65536, 0);
  for (const PairCount& c : counts) {
    gt_area[c.gt] += c.count;
    if (c.pred != 0) {
      gt_best[c.gt] = std::max(gt_best[c.gt], c.count);
      pred_area[c.pred] += c.count;
      pred_best[c.pred] = std::max(pred_best[c.pred], c.count);
    }
  }

  // Best intersection over union per room (areas over the pixels the ground truth labels).
  std::vector<double> gt_iou(65536, 0.0);
  for (const PairCount& c : counts) {
    if (c.pred == 0) continue;
    const double iou = static_cast<double>(c.count) /
                       static_cast<double>(gt_area[c.gt] + pred_area[c.pred] - c.count);
    gt_iou[c.gt] = std::max(gt_iou[c.gt], iou);
  }

  SegmentationScore score;
  double recall_sum = 0.0;
  double iou_sum = 0.0;
  double precision_sum = 0.0;
  for (int label = 1; label < 65536; ++label) {
    if (gt_area[label] > 0) {
      const double r = static_cast<double>(gt_best[label]) / static_cast<double>(gt_area[label]);
      score.room_recall.push_back(r);
      recall_sum += r;
      score.room_iou.push_back(gt_iou[label]);
      iou_sum += gt_iou[label];
      ++score.gt_rooms;
    }
    if (pred_area[label] > 0) {
      const double p =
          static_cast<double>(pred_best[label]) / static_cast<double>(pred_area[label]);
      score.region_precision.push_back(p);
      precision_sum += p;
      ++score.predicted_regions;
    }
  }
  if (score.gt_rooms > 0) {
    score.recall = recall_sum / score.gt_rooms;
    score.mean_iou = iou_sum / score.gt_rooms;
  }
  if (score.predicted_regions > 0) score.precision = precision_sum / score.predicted_regions;
  return score;
}

}  // namespace sketchnav::sketch
