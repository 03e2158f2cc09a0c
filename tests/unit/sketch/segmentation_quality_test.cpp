// Regression test of room-segmentation quality (issue 2, sec. 6): RasterToGraph on every map of
// the labelled synthetic test set, scored as in Bormann et al. 2016 against the generator's ground
// truth. Targets: recall and precision >= 0.95 without furniture clutter, >= 0.90 with.
//
// Four maps do not reach the target yet (docs/benchmarks.md lists them, with what fails: door
// swings sealing thin-wall doors, stair treads and hatching splitting rooms, furniture touching
// walls). For those the test holds the measured recall as a floor, so the pipeline cannot get
// worse on them unnoticed, and it fails once a map meets its target, so the entry is removed then.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include "sketchnav/sketch/score.hpp"
#include "sketchnav/sketch/sketch.hpp"
#include "sketchnav/sketch/synth.hpp"

namespace sketchnav::sketch {
namespace {

// Recall measured on the maps below target (commit of this table), minus 0.01 for platform noise.
const std::map<std::string, double>& KnownRecallShortfalls() {
  static const std::map<std::string, double> kFloors = {
      {"arch_l_shaped_hatched", 0.81},
      {"arch_stairwell", 0.88},
      {"arch_offices_furnished", 0.83},
      {"slam_side_rooms_clutter", 0.87},
  };
  return kFloors;
}

class SegmentationQuality : public ::testing::TestWithParam<int> {};

TEST_P(SegmentationQuality, MeetsTargetOrRecordedFloor) {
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
  const auto shortfall = KnownRecallShortfalls().find(c.name);
  if (shortfall == KnownRecallShortfalls().end()) {
    EXPECT_GE(s.recall, target);
  } else {
    EXPECT_GE(s.recall, shortfall->second) << "recall fell below its recorded floor";
    EXPECT_LT(s.recall, target) << "this map now meets its target: remove it from the shortfall list";
  }
}

INSTANTIATE_TEST_SUITE_P(
    SyntheticSet, SegmentationQuality,
    ::testing::Range(0, static_cast<int>(QualityTestSet().size())),
    [](const ::testing::TestParamInfo<int>& param_info) {
      return QualityTestSet()[static_cast<size_t>(param_info.param)].name;
    });

}  // namespace
}  // namespace sketchnav::sketch
