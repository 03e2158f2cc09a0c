// Room-segmentation quality of RasterToGraph on the labelled synthetic test set (issue 2, sec. 6),
// scored as in Bormann et al. 2016. Prints one Markdown table row per map (and a summary row) for
// scripts/bench.sh. Usage: sketch_quality TMP_DIR (a folder for the generated plans).

#include <sys/time.h>

#include <chrono>
#include <cstdio>
#include <string>

#include <opencv2/core.hpp>

#include "sketchnav/sketch/score.hpp"
#include "sketchnav/sketch/sketch.hpp"
#include "sketchnav/sketch/synth.hpp"

int main(int argc, char** argv) {
  using namespace sketchnav;  // NOLINT: a benchmark program
  if (argc != 2) {
    std::fprintf(stderr, "usage: sketch_quality TMP_DIR\n");
    return 2;
  }
  cv::setNumThreads(1);
  const std::string dir = argv[1];
  std::printf("| map | drawing | clutter | size (px) | GT rooms | regions | recall | precision | "
              "target | met | time (ms) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  double sum_r[2] = {0, 0}, sum_p[2] = {0, 0};
  int count[2] = {0, 0}, met_count = 0, total = 0;
  for (const sketch::SynthCase& c : sketch::QualityTestSet()) {
    const sketch::SynthCaseOutput gen = sketch::RenderCase(c);
    const core::Result<std::string> path = sketch::WriteCasePlan(c, gen.render, dir);
    if (!path.ok()) {
      std::fprintf(stderr, "sketch_quality: %s\n", path.status().ToString().c_str());
      return 1;
    }
    sketch::RasterOptions options;
    if (!c.slam) options.resolution_m = c.resolution_m;
    const auto t0 = std::chrono::steady_clock::now();
    const core::Result<sketch::SketchResult> r = sketch::RasterToGraph(*path, options);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const double target = c.clutter ? 0.90 : 0.95;
    ++total;
    if (!r.ok()) {
      std::printf("| %s | %s | %s | %dx%d | %zu | error: %s | | | %.2f / %.2f | no | |\n",
                  c.name.c_str(), c.slam ? "SLAM map" : "architectural", c.clutter ? "yes" : "no",
                  gen.render.image.width, gen.render.image.height, gen.building.spaces.size(),
                  r.status().ToString().c_str(), target, target);
      continue;
    }
    const sketch::SegmentationScore s = sketch::ScoreSegmentation(gen.render.labels, r->labels);
    const bool met = s.recall >= target && s.precision >= target;
    met_count += met;
    sum_r[c.clutter] += s.recall;
    sum_p[c.clutter] += s.precision;
    ++count[c.clutter];
    std::printf("| %s | %s | %s | %dx%d | %d | %d | %.3f | %.3f | %.2f / %.2f | %s | %.0f |\n",
                c.name.c_str(), c.slam ? "SLAM map" : "architectural", c.clutter ? "yes" : "no",
                gen.render.image.width, gen.render.image.height, s.gt_rooms, s.predicted_regions,
                s.recall, s.precision, target, target, met ? "yes" : "**no**", ms);
  }
  for (int k = 0; k < 2; ++k) {
    if (count[k] == 0) continue;
    std::printf("| **mean, %s clutter** | | | | | | %.3f | %.3f | %.2f / %.2f | | |\n",
                k ? "with" : "without", sum_r[k] / count[k], sum_p[k] / count[k],
                k ? 0.90 : 0.95, k ? 0.90 : 0.95);
  }
  std::printf("\nTargets met on %d of %d maps.\n", met_count, total);
  return 0;
}
