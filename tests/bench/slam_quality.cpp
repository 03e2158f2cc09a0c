// RasterToGraph on simulated SLAM maps (issue 17): each building of SlamTestSet() mapped by a
// simulated LiDAR run (synth_slam.hpp), exported in every style users hand over (map_server
// trinary PGM + YAML, black-and-white PGM + YAML, grey-unknown PNG), converted exactly as
// `sketchnav sketch2graph` converts it (RasterToGraph, then ValidateGraph), scored against the
// ground truth.
//
// Usage: slam_quality DIR [--small]
//   DIR      an existing folder; the maps, labels and truth JSON are written there and kept.
//   --small  the two maps of the regression test instead of the benchmark set.
// Prints one Markdown row per map and style, a mean row per style, and the error messages.

#include <chrono>
#include <cstdio>
#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sketchnav/graph/validate.hpp"
#include "sketchnav/sketch/sketch.hpp"
#include "sketchnav/fixtures/synth_slam.hpp"

namespace {

using namespace sketchnav;  // NOLINT: a benchmark program

struct Mean {
  double recall = 0, precision = 0, iou = 0, coverage = 0;
  int maps = 0, scored = 0, valid = 0, connected = 0;
};

// The exit code `sketchnav sketch2graph` gives: 0, the error's code, or 5 when the graph made
// fails validation.
int ExitCode(const core::Result<sketch::SketchResult>& r, bool valid) {
  if (!r.ok()) return static_cast<int>(r.status().code());
  return valid ? 0 : 5;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3 || (argc == 3 && std::string(argv[2]) != "--small")) {
    std::fprintf(stderr, "usage: slam_quality DIR [--small]\n");
    return 2;
  }
  cv::setNumThreads(1);
  const std::string dir = argv[1];
  const bool small = argc == 3;
  const fixtures::SlamExportStyle styles[] = {fixtures::SlamExportStyle::kTrinary,
                                            fixtures::SlamExportStyle::kBlackWhite,
                                            fixtures::SlamExportStyle::kGreyPng};
  std::printf(
      "| map | style | size (px) | scans | max drift (cm) | exit | valid | GT rooms | "
      "regions | recall | precision | mean IoU | coverage | connected | time (ms) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::map<std::string, Mean> means;
  std::vector<std::string> notes;
  for (const fixtures::SlamCase& c : fixtures::SlamTestSet(small)) {
    const fixtures::SynthBuilding building = fixtures::GenerateBuilding(c.params, c.seed);
    const core::Result<fixtures::SlamMap> map = fixtures::SimulateSlamMap(building, c.sim, c.seed);
    if (!map.ok()) {
      std::fprintf(stderr, "slam_quality: %s: %s\n", c.name.c_str(),
                   map.status().ToString().c_str());
      return 1;
    }
    for (fixtures::SlamExportStyle style : styles) {
      const std::string stem = c.name + "_" + fixtures::ToString(style);
      const core::Result<fixtures::SlamMapFiles> files = fixtures::WriteSlamMap(*map, style, dir, stem);
      if (!files.ok()) {
        std::fprintf(stderr, "slam_quality: %s\n", files.status().ToString().c_str());
        return 1;
      }
      sketch::RasterOptions options;
      options.resolution_m = files->resolution_m;
      const auto t0 = std::chrono::steady_clock::now();
      const core::Result<sketch::SketchResult> r = sketch::RasterToGraph(files->plan_path, options);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      Mean& m = means[fixtures::ToString(style)];
      ++m.maps;
      const bool valid = r.ok() && graph::ValidateGraph(r->graph).ok();
      const int code = ExitCode(r, valid);
      std::printf("| %s | %s | %dx%d | %zu | %.1f | %d | %s |", c.name.c_str(),
                  fixtures::ToString(style), map->occupancy.width, map->occupancy.height,
                  map->path_m.size(), 100.0 * map->max_drift_m, code,
                  r.ok() ? (valid ? "yes" : "**no**") : "-");
      if (!r.ok()) {
        int rooms = 0;
        for (bool t : map->is_truth_room) rooms += t ? 1 : 0;
        std::printf(" %d | - | - | - | - | - | - | %.0f |\n", rooms, ms);
        notes.push_back(stem + ": " + r.status().ToString());
        continue;
      }
      if (!valid) {
        const graph::ValidationReport report = graph::ValidateGraph(r->graph);
        notes.push_back(stem + ": invalid graph (" + std::to_string(report.errors.size()) +
                        " errors; first: " + report.errors.front() + ")");
      }
      const fixtures::SlamScore s = fixtures::ScoreSlamMap(*map, *r);
      std::printf(" %d | %d | %.3f | %.3f | %.3f | %.3f | %s | %.0f |\n", s.truth_rooms, s.regions,
                  s.segmentation.recall, s.segmentation.precision, s.mean_iou, s.coverage,
                  s.connected ? "yes" : "**no**", ms);
      std::fflush(stdout);
      ++m.scored;
      m.valid += valid ? 1 : 0;
      m.connected += s.connected ? 1 : 0;
      m.recall += s.segmentation.recall;
      m.precision += s.segmentation.precision;
      m.iou += s.mean_iou;
      m.coverage += s.coverage;
    }
  }
  for (fixtures::SlamExportStyle style : styles) {
    const Mean& m = means[fixtures::ToString(style)];
    if (m.scored == 0) {
      std::printf("| **mean, %s** | | | | | %d of %d converted | | | | | | | | | |\n",
                  fixtures::ToString(style), m.scored, m.maps);
      continue;
    }
    std::printf(
        "| **mean, %s** | | | | | %d of %d converted | %d valid | | | %.3f | %.3f | %.3f "
        "| %.3f | %d connected | |\n",
        fixtures::ToString(style), m.scored, m.maps, m.valid, m.recall / m.scored,
        m.precision / m.scored, m.iou / m.scored, m.coverage / m.scored, m.connected);
  }
  if (!notes.empty()) {
    std::printf("\n");
    for (const std::string& n : notes) std::printf("- %s\n", n.c_str());
  }
  return 0;
}
