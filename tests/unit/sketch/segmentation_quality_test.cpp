// Regression test of room-segmentation quality (issue 2, sec. 6): RasterToGraph on every map of
// the labelled synthetic test set, scored as in Bormann et al. 2016 against the generator's ground
// truth. Targets: recall and precision >= 0.95 without furniture clutter, >= 0.90 with.
// Every map must meet its target (the earlier shortfalls: door swings sealing doors in hatched
// plans, stair treads closed into walls, words run together with furniture read as walls, SLAM
// furniture mistaken for thick walls; they are fixed in the pipeline, not listed here).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "sketchnav/sketch/score.hpp"
#include "sketchnav/sketch/sketch.hpp"
#include "sketchnav/sketch/synth.hpp"

namespace sketchnav::sketch {
namespace {

class SegmentationQuality : public ::testing::TestWithParam<int> {};

TEST_P(SegmentationQuality, MeetsTarget) {
  const SynthCase c = QualityTestSet()[static_cast<size_t>(GetParam())];
  SCOPED_TRACE(c.name);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("sketchnav_quality_" + c.name + "_" +
                                     std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const SynthCaseOutput gen = RenderCase(c);
  const core::Result<std::string> path = WriteCasePlan(c, gen.render, dir.string());
  ASSERT_TRUE(path.ok()) << path.status().ToString();

  RasterOptions options;
  if (!c.slam) options.resolution_m = c.resolution_m;
  const core::Result<SketchResult> result = RasterToGraph(*path, options);
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  ASSERT_EQ(result->labels.width, gen.render.labels.width);
  ASSERT_EQ(result->labels.height, gen.render.labels.height);

  const SegmentationScore s = ScoreSegmentation(gen.render.labels, result->labels);
  const double target = c.clutter ? 0.90 : 0.95;
  std::printf("quality %-26s rooms %2d regions %2d recall %.3f precision %.3f (target %.2f)\n",
              c.name.c_str(), s.gt_rooms, s.predicted_regions, s.recall, s.precision, target);
  EXPECT_GE(s.precision, target);
  EXPECT_GE(s.recall, target);
}

INSTANTIATE_TEST_SUITE_P(
    SyntheticSet, SegmentationQuality,
    ::testing::Range(0, static_cast<int>(QualityTestSet().size())),
    [](const ::testing::TestParamInfo<int>& param_info) {
      return QualityTestSet()[static_cast<size_t>(param_info.param)].name;
    });

}  // namespace
}  // namespace sketchnav::sketch
