// Speed of RasterToGraph on one core (issue 2, sec. 6): generated architectural plans of
// 1000 x 1000 px and 4000 x 4000 px. Run by scripts/bench.sh (`make bench`).
//
//   sketch_bench --write-plans DIR     writes DIR/plan_1000.png and DIR/plan_4000.png, then exits
//   sketch_bench --plans DIR [google benchmark flags]
//
// The plans are written by a separate process so that the peak resident memory reported
// (getrusage ru_maxrss, counter peak_rss_MB) is that of reading and converting a plan, not of
// drawing it; run one size per process (--benchmark_filter) for a per-size peak.
// Timings include reading and decoding the PNG.

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sketchnav/core/file_io.hpp"
#include "sketchnav/fixtures/score.hpp"
#include "sketchnav/fixtures/synth.hpp"
#include "sketchnav/sketch/sketch.hpp"

namespace {

using namespace sketchnav;  // NOLINT: a benchmark program

std::string g_plans_dir;

// An office building of `wings` corridor wings with `rooms` offices per side, on a square canvas
// of `size` pixels; the resolution makes the building fill about 90 % of the canvas.
struct PlanSpec {
  fixtures::SynthBuilding building;
  fixtures::ArchStyle style;
  double resolution_m = 0.05;
};

PlanSpec MakeSpec(int size) {
  fixtures::SynthParams p;
  p.layout = fixtures::SynthLayout::kOfficeCorridor;
  p.wings = size >= 4000 ? 12 : 3;
  p.rooms_per_side = size >= 4000 ? 28 : 7;
  PlanSpec spec;
  spec.building = fixtures::GenerateBuilding(p, 4242);
  const core::Box2 box = core::BoundingBox(spec.building.footprint);
  const double extent = std::max(box.max.x() - box.min.x(), box.max.y() - box.min.y()) + 0.5;
  spec.resolution_m = std::ceil(extent / (0.9 * size) * 1000.0) / 1000.0;
  spec.style.canvas_width_px = size;
  spec.style.canvas_height_px = size;
  return spec;
}

std::string PlanPath(int size) { return g_plans_dir + "/plan_" + std::to_string(size) + ".png"; }

double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

void BM_RasterToGraph(benchmark::State& state) {
  const int size = static_cast<int>(state.range(0));
  const PlanSpec spec = MakeSpec(size);
  sketch::RasterOptions options;
  options.resolution_m = spec.resolution_m;
  int regions = 0;
  sketch::LabelImage labels;
  for (auto _ : state) {
    core::Result<sketch::SketchResult> r = sketch::RasterToGraph(PlanPath(size), options);
    if (!r.ok()) {
      state.SkipWithError(r.status().ToString().c_str());
      return;
    }
    regions = static_cast<int>(r->graph.regions.size());
    labels = std::move(r->labels);
    benchmark::DoNotOptimize(labels.pixels.data());
  }
  state.counters["peak_rss_MB"] = PeakRssMb();
  state.counters["regions"] = regions;
  state.counters["resolution_cm"] = spec.resolution_m * 100.0;
  const fixtures::SynthRender gt =
      fixtures::RenderArchitectural(spec.building, spec.resolution_m, spec.style);
  state.counters["gt_rooms"] = static_cast<double>(spec.building.spaces.size());
  const fixtures::SegmentationScore s = fixtures::ScoreSegmentation(gt.labels, labels);
  state.counters["recall"] = s.recall;
  state.counters["precision"] = s.precision;
}
BENCHMARK(BM_RasterToGraph)->Arg(1000)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_RasterToGraph)->Arg(4000)->Unit(benchmark::kMillisecond)->Iterations(3);

int WritePlans(const std::string& dir) {
  for (int size : {1000, 4000}) {
    const PlanSpec spec = MakeSpec(size);
    const fixtures::SynthRender r =
        fixtures::RenderArchitectural(spec.building, spec.resolution_m, spec.style);
    core::Result<std::string> png = fixtures::EncodeGreyImage(r.image, "png");
    if (!png.ok()) {
      std::fprintf(stderr, "sketch_bench: %s\n", png.status().ToString().c_str());
      return 1;
    }
    const core::Status st = core::WriteFileAtomic(dir + "/plan_" + std::to_string(size) + ".png", *png);
    if (!st.ok()) {
      std::fprintf(stderr, "sketch_bench: %s\n", st.ToString().c_str());
      return 1;
    }
    std::printf("plan_%d.png: %d x %d px, %.3f m/px, %zu spaces\n", size, r.image.width,
                r.image.height, spec.resolution_m, spec.building.spaces.size());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);  // one core, as the speed targets say
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--write-plans") == 0 && i + 1 < argc) return WritePlans(argv[i + 1]);
    if (std::strcmp(argv[i], "--plans") == 0 && i + 1 < argc) {
      g_plans_dir = argv[++i];
      continue;
    }
    rest.push_back(argv[i]);
  }
  if (g_plans_dir.empty()) {
    std::fprintf(stderr, "usage: sketch_bench --write-plans DIR | --plans DIR [benchmark flags]\n");
    return 2;
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  if (benchmark::ReportUnrecognizedArguments(n, rest.data())) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
