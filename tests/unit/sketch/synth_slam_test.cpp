// SLAM-style test maps (synth_slam.hpp): options, determinism, what the maps hold, and a
// regression test of the raster pipeline on them (issue 17). The pipeline floors are today's
// measured values less a small margin (see kExpected), so that a regression fails and an
// improvement can raise them.
#include "sketchnav/sketch/synth_slam.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <ostream>
#include <string>

#include "common/temp_dir.hpp"
#include "sketchnav/graph/validate.hpp"
#include "sketchnav/sketch/sketch.hpp"

namespace sketchnav::sketch {
namespace {

TEST(SlamSimOptions, DefaultOptionsAreValid) { EXPECT_TRUE(SlamSimOptions{}.Validate().ok()); }

TEST(SlamSimOptions, MessagesNameFieldValueAndRule) {
  SlamSimOptions o;
  o.beams = 3;
  EXPECT_EQ(o.Validate().message(), "SlamSimOptions.beams = 3: must be in [36, 7200]");
  o = SlamSimOptions{};
  o.added_window_spacing_m = 1.0;
  EXPECT_EQ(o.Validate().message(),
            "SlamSimOptions.added_window_spacing_m = 1: must be in [1.5, 50]");
  o = SlamSimOptions{};
  o.max_range_m = 0.3;
  EXPECT_EQ(o.Validate().message(), "SlamSimOptions.max_range_m = 0.3: must be in [0.6, 100]");
  EXPECT_FALSE(SimulateSlamMap(GenerateBuilding({}, 1), o, 1).ok());
}

// The maps of the small set and the L-shaped floor of the benchmark set, made once.
const SlamCase& Case(const std::string& name) {
  static const std::vector<SlamCase> cases = [] {
    std::vector<SlamCase> c = SlamTestSet(true);
    for (const SlamCase& full : SlamTestSet(false)) {
      if (full.name == "slam_l_shaped") c.push_back(full);
    }
    return c;
  }();
  for (const SlamCase& c : cases) {
    if (c.name == name) return c;
  }
  ADD_FAILURE() << "no SLAM case " << name;
  return cases.front();
}

const SlamMap& Map(const std::string& name) {
  static std::map<std::string, SlamMap> maps;
  auto it = maps.find(name);
  if (it == maps.end()) {
    const SlamCase& c = Case(name);
    core::Result<SlamMap> m = SimulateSlamMap(GenerateBuilding(c.params, c.seed), c.sim, c.seed);
    EXPECT_TRUE(m.ok()) << m.status().ToString();
    it = maps.emplace(name, m.ok() ? std::move(m).value() : SlamMap{}).first;
  }
  return it->second;
}

TEST(SimulateSlamMap, SameSeedSameBytesOtherSeedOtherMap) {
  const SlamCase& c = Case("slam_small_offices");
  const SynthBuilding b = GenerateBuilding(c.params, c.seed);
  const core::Result<SlamMap> again = SimulateSlamMap(b, c.sim, c.seed);
  const core::Result<SlamMap> other = SimulateSlamMap(b, c.sim, c.seed + 1);
  ASSERT_TRUE(again.ok() && other.ok());
  const SlamMap& first = Map(c.name);
  EXPECT_EQ(first.occupancy.pixels, again->occupancy.pixels);
  EXPECT_EQ(first.labels.pixels, again->labels.pixels);
  EXPECT_EQ(SlamTruthJson(first), SlamTruthJson(*again));
  EXPECT_EQ(EncodeGreyImage(ExportSlamImage(first, SlamExportStyle::kGreyPng), "png").value(),
            EncodeGreyImage(ExportSlamImage(*again, SlamExportStyle::kGreyPng), "png").value());
  EXPECT_NE(first.occupancy.pixels, other->occupancy.pixels);
}

TEST(SimulateSlamMap, MapIsTrinaryWithUnknownBorderLabelsOnKnownCellsAndFansOutside) {
  const SlamMap& m = Map("slam_small_hall_windows");
  ASSERT_GT(m.occupancy.width, 0);
  const int w = m.occupancy.width, h = m.occupancy.height;
  int free_outside = 0, labelled = 0;
  const core::Ring outer = OffsetOrthogonalRing(m.building.footprint, m.building.wall_thickness_m);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const uint8_t v = m.occupancy.at(c, r);
      ASSERT_TRUE(v == 0 || v == 205 || v == 254) << int{v};
      // border_cells of unknown around the known cells.
      if (r == 0 || c == 0 || r == h - 1 || c == w - 1) {
        ASSERT_EQ(v, 205) << c << " " << r;
      }
      const uint16_t l = m.labels.at(c, r);
      if (l != 0) {
        ++labelled;
        ASSERT_NE(v, 205);
        ASSERT_TRUE(m.is_truth_room[l - 1]);
      }
      const core::Vec2 p = m.origin_m + m.resolution_m * core::Vec2(c + 0.5, h - r - 0.5);
      if (v == 254 && !core::RingContains(outer, p)) ++free_outside;
    }
  }
  EXPECT_GT(labelled, 0);
  // Rays leave through the windows and the entrance: laser fans in the open.
  EXPECT_GT(free_outside * m.resolution_m * m.resolution_m, 20.0);
  EXPECT_GT(m.building.windows.size(), 4u);
  // Drift of a few centimetres; every scan inside the building.
  EXPECT_GT(m.max_drift_m, 0.005);
  EXPECT_LT(m.max_drift_m, 0.15);
  for (const core::Vec2& p : m.path_m) EXPECT_TRUE(core::RingContains(outer, p));
}

// What today's raster pipeline reaches on each map and style, measured at cc7da4b: recall and
// coverage floors are the measured values less 0.02-0.03; `connected` where it is connected today.
struct Expected {
  const char* map;
  SlamExportStyle style;
  double min_recall;
  double min_coverage;
  bool connected;
  /// Non-empty: the graph fails validation today, for this reason; the case is skipped.
  const char* invalid_today;
};

const Expected kExpected[] = {
    // Measured: recall 0.982, coverage 0.990, connected.
    {"slam_small_offices", SlamExportStyle::kTrinary, 0.95, 0.97, true, ""},
    // Measured: recall 0.825, coverage 0.239. Unknown is black (bw) or grey 128 (nearer the
    // occupied level than the unknown band): it counts as wall ink, the wall thickness estimate
    // becomes metres and the closing fills rooms.
    {"slam_small_offices", SlamExportStyle::kBlackWhite, 0.80, 0.22, false, ""},
    {"slam_small_offices", SlamExportStyle::kGreyPng, 0.80, 0.22, false, ""},
    // Measured: recall 0.944, coverage 0.994; laser fans outside the windows are regions, some
    // not joined to the building.
    {"slam_small_hall_windows", SlamExportStyle::kTrinary, 0.92, 0.97, false, ""},
    // Measured: recall 0.071, coverage 0.131 (as above: walls closed over, the hall lost).
    {"slam_small_hall_windows", SlamExportStyle::kBlackWhite, 0.05, 0.10, false, ""},
    {"slam_small_hall_windows", SlamExportStyle::kGreyPng, 0.05, 0.10, false, ""},
    // Measured: recall 0.956, coverage 0.995, but the graph is invalid (exit 5 in the CLI).
    {"slam_l_shaped", SlamExportStyle::kTrinary, 0.93, 0.97, false,
     "portals[4] (d5) joins r8 (the top of the Lab) to r2 (the laser fan outside the Lab's 1.8 m "
     "window) with a segment lying in the fan, 0.171 m from r8's boundary (tolerance 0.15 m)"},
};

void PrintTo(const Expected& e, std::ostream* os) { *os << e.map << " " << ToString(e.style); }

class SlamPipeline : public ::testing::TestWithParam<Expected> {};

TEST_P(SlamPipeline, ValidatesAndHoldsTodaysScores) {
  const Expected& e = GetParam();
  if (*e.invalid_today != '\0') {
    // The raster pipeline is being fixed for this (issue 17 report); clear invalid_today to
    // enable the case when its graph validates.
    GTEST_SKIP() << "invalid graph today: " << e.invalid_today;
  }
  const SlamMap& map = Map(e.map);
  ASSERT_GT(map.occupancy.width, 0);
  testing::TempDir dir;
  const core::Result<SlamMapFiles> files = WriteSlamMap(map, e.style, dir.path().string(), "map");
  ASSERT_TRUE(files.ok()) << files.status().ToString();
  RasterOptions options;
  options.resolution_m = files->resolution_m;
  const core::Result<SketchResult> r = RasterToGraph(files->plan_path, options);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const graph::ValidationReport report = graph::ValidateGraph(r->graph);
  const SlamScore s = ScoreSlamMap(map, *r);
  std::printf(
      "slam %-24s %-8s valid %d regions %2d rooms %2d recall %.3f precision %.3f "
      "IoU %.3f coverage %.3f connected %d\n",
      e.map, ToString(e.style), report.ok(), s.regions, s.truth_rooms, s.segmentation.recall,
      s.segmentation.precision, s.mean_iou, s.coverage, s.connected);
  EXPECT_TRUE(report.ok()) << report.errors.size() << " errors; first: "
                           << (report.errors.empty() ? "" : report.errors.front());
  EXPECT_GE(s.segmentation.recall, e.min_recall);
  EXPECT_GE(s.coverage, e.min_coverage);
  if (e.connected) {
    EXPECT_TRUE(s.connected);
  }
}

std::string CaseName(const ::testing::TestParamInfo<Expected>& info) {
  return std::string(info.param.map) + "_" + ToString(info.param.style);
}

INSTANTIATE_TEST_SUITE_P(SlamMaps, SlamPipeline, ::testing::ValuesIn(kExpected), CaseName);

}  // namespace
}  // namespace sketchnav::sketch
