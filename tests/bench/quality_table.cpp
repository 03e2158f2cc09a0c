// Room-segmentation quality of RasterToGraph on synthetic plans (issue 2, sec. 6), scored as in
// Bormann et al. 2016.
//
// Usage:
//   sketch_quality TMP_DIR                      the labelled test set (QualityTestSet): one
//                                               Markdown row per map and a summary, for
//                                               scripts/bench.sh (do not change this output).
//   sketch_quality TMP_DIR --wide N [--seed S]  N varied random cases drawn from seed S (default
//                                               1): every layout, wall thickness 0.05-0.5 m,
//                                               thin / thick / hatched walls and SLAM maps, door
//                                               widths 0.6-1.8 m, 2-8 cm/px, SLAM noise, gaps and
//                                               pockets, furniture on and off. Prints each case's
//                                               parameters, the per-map table, means per drawing
//                                               kind x clutter, the maps below target with their
//                                               parameters, and the accuracy of the portal kinds
//                                               (door / opening) against the generator's truth.
//   sketch_quality TMP_DIR --offices            the office-floor set (OfficeFloorTestSet): long
//                                               corridors lined with small offices, suites and
//                                               halls joined by wide openings, clean black-and-
//                                               white maps at 2-10 cm/px, unfurnished and
//                                               furnished, two SLAM maps; recall, precision and
//                                               mean IoU per map and per group, with the targets.
// TMP_DIR is a folder for the generated plans.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sketchnav/core/rng.hpp"
#include "sketchnav/fixtures/score.hpp"
#include "sketchnav/fixtures/synth.hpp"
#include "sketchnav/sketch/sketch.hpp"

namespace {

using namespace sketchnav;  // NOLINT: a benchmark program

/// One case run: the generated plan written to `dir`, RasterToGraph on it (the drawing's own
/// resolution for plain images; a SLAM map's YAML gives its own), and the conversion's time.
struct CaseRun {
  fixtures::SynthCaseOutput gen;
  core::Result<sketch::SketchResult> result = core::InternalError("not run");
  double ms = 0.0;
  double target = 0.95;  ///< The case's quality target (0.90 with clutter).
};

/// Runs `c`; false (with the error printed) when the plan cannot be written.
bool RunCase(const fixtures::SynthCase& c, const std::string& dir, CaseRun& run) {
  run.gen = fixtures::RenderCase(c);
  const core::Result<std::string> path = fixtures::WriteCasePlan(c, run.gen.render, dir);
  if (!path.ok()) {
    std::fprintf(stderr, "sketch_quality: %s\n", path.status().ToString().c_str());
    return false;
  }
  sketch::RasterOptions options;
  if (!c.slam) options.resolution_m = c.resolution_m;
  const auto t0 = std::chrono::steady_clock::now();
  run.result = sketch::RasterToGraph(*path, options);
  run.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  run.target = c.clutter ? 0.90 : 0.95;
  return true;
}

int DefaultTable(const std::string& dir) {
  std::printf("| map | drawing | clutter | size (px) | GT rooms | regions | recall | precision | "
              "target | met | time (ms) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  double sum_r[2] = {0, 0}, sum_p[2] = {0, 0};
  int count[2] = {0, 0}, met_count = 0, total = 0;
  for (const fixtures::SynthCase& c : fixtures::QualityTestSet()) {
    CaseRun run;
    if (!RunCase(c, dir, run)) return 1;
    const auto& [gen, r, ms, target] = run;
    ++total;
    if (!r.ok()) {
      std::printf("| %s | %s | %s | %dx%d | %zu | error: %s | | | %.2f / %.2f | no | |\n",
                  c.name.c_str(), c.slam ? "SLAM map" : "architectural", c.clutter ? "yes" : "no",
                  gen.render.image.width, gen.render.image.height, gen.building.spaces.size(),
                  r.status().ToString().c_str(), target, target);
      continue;
    }
    const fixtures::SegmentationScore s = fixtures::ScoreSegmentation(gen.render.labels, r->labels);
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

// One random case of the wide set, with its drawing kind and a one-line parameter summary.
struct WideCase {
  fixtures::SynthCase c;
  std::string kind;  // "thin", "thick", "hatched", "slam"
  std::string params;
};

double Round(double v, double step) { return std::round(v / step) * step; }

WideCase MakeWideCase(uint64_t seed, int index) {
  core::Rng rng(seed, static_cast<uint64_t>(index) + 1);
  WideCase w;
  fixtures::SynthCase& c = w.c;
  static const fixtures::SynthLayout kLayouts[] = {
      fixtures::SynthLayout::kOfficeCorridor, fixtures::SynthLayout::kOpenHall,
      fixtures::SynthLayout::kLShaped,        fixtures::SynthLayout::kHallWithSideRooms,
      fixtures::SynthLayout::kStairwellOffices, fixtures::SynthLayout::kNonConvex};
  c.params.layout = kLayouts[rng.UniformInt(0, 5)];
  c.seed = rng.NextU64() % 1000000;
  c.resolution_m = Round(rng.Uniform(0.02, 0.08), 0.005);
  double t = Round(rng.Uniform(0.05, 0.5), 0.01);
  c.params.door_width_min_m = Round(rng.Uniform(0.6, 1.2), 0.05);
  c.params.door_width_max_m = Round(rng.Uniform(c.params.door_width_min_m, 1.8), 0.05);
  c.clutter = rng.Bernoulli(0.5);
  c.params.furniture = c.clutter;
  const double kind_draw = rng.Uniform();
  c.slam = kind_draw < 0.35;
  char buf[512];
  if (c.slam) {
    w.kind = "slam";
    c.slam_style.wall_px = static_cast<int>(rng.UniformInt(1, 3));
    c.slam_style.gaps_per_m = Round(rng.Uniform(0.0, 0.15), 0.01);
    c.slam_style.speckle = Round(rng.Uniform(0.0, 0.004), 0.0005);
    c.slam_style.misaligned_faces = Round(rng.Uniform(0.0, 0.3), 0.05);
    c.slam_style.unexplored_pockets = static_cast<int>(rng.UniformInt(0, 3));
    c.slam_style.furniture = c.clutter;
    c.params.wall_thickness_m = t;
    std::snprintf(buf, sizeof(buf),
                  "%s seed %llu, %.3f m/px, wall %.2f m, doors %.2f-%.2f m, furniture %s, "
                  "wall_px %d, gaps %.2f/m, speckle %.4f, misaligned %.2f, pockets %d",
                  fixtures::ToString(c.params.layout), static_cast<unsigned long long>(c.seed),
                  c.resolution_m, t, c.params.door_width_min_m, c.params.door_width_max_m,
                  c.clutter ? "on" : "off", c.slam_style.wall_px, c.slam_style.gaps_per_m,
                  c.slam_style.speckle, c.slam_style.misaligned_faces,
                  c.slam_style.unexplored_pockets);
  } else {
    const double draw = (kind_draw - 0.35) / 0.65;
    c.arch.thick_walls = draw >= 0.25;
    c.arch.hatched = draw >= 0.625;
    w.kind = !c.arch.thick_walls ? "thin" : (c.arch.hatched ? "hatched" : "thick");
    c.arch.thin_wall_px = static_cast<int>(rng.UniformInt(1, 4));
    c.arch.hatch_spacing_m = Round(rng.Uniform(0.08, 0.2), 0.01);
    c.arch.background = rng.Bernoulli(0.25) ? 235 : 255;
    c.arch.furniture = c.clutter;
    // A drawn solid wall is at least two pixels thick (thinner ones break up at pixel centres).
    if (c.arch.thick_walls) t = std::max(t, Round(2.0 * c.resolution_m + 0.005, 0.01));
    c.params.wall_thickness_m = t;
    std::string style;
    if (!c.arch.thick_walls) {
      style = ", drawn " + std::to_string(c.arch.thin_wall_px) + " px";
    } else if (c.arch.hatched) {
      style = ", hatch " +
              std::to_string(static_cast<int>(std::lround(c.arch.hatch_spacing_m * 100))) + " cm";
    }
    std::snprintf(buf, sizeof(buf),
                  "%s seed %llu, %.3f m/px, wall %.2f m (%.1f px)%s, doors %.2f-%.2f m, "
                  "furniture %s, background %d",
                  fixtures::ToString(c.params.layout), static_cast<unsigned long long>(c.seed),
                  c.resolution_m, t, t / c.resolution_m, style.c_str(),
                  c.params.door_width_min_m, c.params.door_width_max_m, c.clutter ? "on" : "off",
                  c.arch.background);
  }
  w.params = buf;
  std::snprintf(buf, sizeof(buf), "wide_%03d_%s%s", index, w.kind.c_str(),
                c.clutter ? "_clutter" : "");
  c.name = buf;
  return w;
}

// Portal kinds against the truth: every generated door between two spaces is matched to the
// predicted portal nearest its middle (within half its width plus 0.3 m); a matched door is
// right when its kind is door for a door (leaf and swing) and opening for a passage.
struct KindScore {
  int truth = 0;    // doors between two spaces
  int matched = 0;  // found as a portal
  int right = 0;    // of those, with the right kind
};

KindScore ScoreKinds(const fixtures::SynthCaseOutput& gen, const graph::RegionGraph& g) {
  KindScore k;
  const double res = gen.render.resolution_m;
  const int h = gen.render.image.height;
  const graph::SourceFrame& frame = g.floors.front().frame;
  for (const fixtures::SynthDoor& d : gen.building.doors) {
    if (d.space_a < 0 || d.space_b < 0) continue;
    ++k.truth;
    const core::Vec2 mid = 0.5 * (d.p0 + d.p1);
    const core::Vec2 mid_px((mid.x() - gen.render.origin_m.x()) / res - 0.5,
                            h - (mid.y() - gen.render.origin_m.y()) / res - 0.5);
    const graph::Portal* best = nullptr;
    double best_dist = (0.5 * d.width_m + 0.3) / res;
    for (const graph::Portal& p : g.portals) {
      const core::Vec2 q = frame.MetresToPixel(0.5 * (p.p0 + p.p1));
      const double dist = (q - mid_px).norm();
      if (dist <= best_dist) {
        best_dist = dist;
        best = &p;
      }
    }
    if (best == nullptr) continue;
    ++k.matched;
    const graph::PortalKind want = d.passage ? graph::PortalKind::kOpening : graph::PortalKind::kDoor;
    if (best->kind == want) ++k.right;
  }
  return k;
}

int WideTable(const std::string& dir, int n, uint64_t seed) {
  struct Acc {
    double r = 0, p = 0;
    int count = 0, below = 0, errors = 0;
    KindScore kinds;
  };
  std::map<std::string, Acc> by_group;  // "kind, clutter"
  std::map<std::string, KindScore> kinds_by_drawing;
  std::vector<std::string> failing;
  int below = 0;
  std::printf("| map | size (px) | GT rooms | regions | recall | precision | target | met | "
              "kinds right / matched / doors | time (ms) | parameters |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int i = 0; i < n; ++i) {
    const WideCase w = MakeWideCase(seed, i);
    const fixtures::SynthCase& c = w.c;
    CaseRun run;
    if (!RunCase(c, dir, run)) return 1;
    const auto& [gen, r, ms, target] = run;
    const std::string group = w.kind + (c.clutter ? ", clutter" : ", no clutter");
    Acc& acc = by_group[group];
    ++acc.count;
    if (!r.ok()) {
      ++below;
      ++acc.below;
      ++acc.errors;
      std::printf("| %s | %dx%d | %zu | error: %s | | | %.2f | **no** | | | %s |\n", c.name.c_str(),
                  gen.render.image.width, gen.render.image.height, gen.building.spaces.size(),
                  r.status().ToString().c_str(), target, w.params.c_str());
      failing.push_back(c.name + " (error): " + w.params);
      continue;
    }
    const fixtures::SegmentationScore s = fixtures::ScoreSegmentation(gen.render.labels, r->labels);
    const bool met = s.recall >= target && s.precision >= target;
    const KindScore k = ScoreKinds(gen, r->graph);
    acc.r += s.recall;
    acc.p += s.precision;
    acc.kinds.truth += k.truth;
    acc.kinds.matched += k.matched;
    acc.kinds.right += k.right;
    KindScore& kd = kinds_by_drawing[c.slam ? "SLAM maps" : "drawings"];
    kd.truth += k.truth;
    kd.matched += k.matched;
    kd.right += k.right;
    if (!met) {
      ++below;
      ++acc.below;
      char buf[128];
      std::snprintf(buf, sizeof(buf), " (recall %.3f, precision %.3f)", s.recall, s.precision);
      failing.push_back(c.name + buf + ": " + w.params);
    }
    std::printf("| %s | %dx%d | %d | %d | %.3f | %.3f | %.2f | %s | %d / %d / %d | %.0f | %s |\n",
                c.name.c_str(), gen.render.image.width, gen.render.image.height, s.gt_rooms,
                s.predicted_regions, s.recall, s.precision, target, met ? "yes" : "**no**",
                k.right, k.matched, k.truth, ms, w.params.c_str());
    std::fflush(stdout);
  }
  std::printf("\n| drawing, clutter | maps | mean recall | mean precision | below target | "
              "portal kinds right / matched / doors |\n|---|---|---|---|---|---|\n");
  for (const auto& [group, a] : by_group) {
    const int scored = a.count - a.errors;
    std::printf("| %s | %d | %.3f | %.3f | %d | %d / %d / %d |\n", group.c_str(), scored,
                scored ? a.r / scored : 0.0, scored ? a.p / scored : 0.0, a.below, a.kinds.right,
                a.kinds.matched, a.kinds.truth);
  }
  std::printf("\nBelow target: %d of %d maps (seed %llu).\n", below, n,
              static_cast<unsigned long long>(seed));
  for (const std::string& f : failing) std::printf("- %s\n", f.c_str());
  for (const auto& [what, k] : kinds_by_drawing) {
    std::printf("Portal kinds, %s: %d of %d matched doors right (%.1f %%); %d of %d doors found.\n",
                what.c_str(), k.right, k.matched, k.matched ? 100.0 * k.right / k.matched : 0.0,
                k.matched, k.truth);
  }
  return 0;
}

// The office-floor set (OfficeFloorTestSet): one row per map with the mean IoU, then the means
// per group (black-and-white maps unfurnished / furnished, SLAM maps) against the targets.
int OfficeTable(const std::string& dir) {
  std::printf(
      "| map | drawing | furnished | size (px) | resolution (cm/px) | GT rooms | regions | "
      "recall | precision | mean IoU | time (ms) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  struct Acc {
    double r = 0, p = 0, iou = 0, ms = 0;
    int count = 0, rooms = 0, regions = 0, errors = 0;
  };
  std::map<int, Acc> groups;  // 0 unfurnished, 1 furnished, 2 SLAM maps
  for (const fixtures::SynthCase& c : fixtures::OfficeFloorTestSet()) {
    CaseRun run;
    if (!RunCase(c, dir, run)) return 1;
    const auto& [gen, r, ms, target] = run;
    (void)target;
    Acc& acc = groups[c.slam ? 2 : (c.clutter ? 1 : 0)];
    if (!r.ok()) {
      ++acc.errors;
      std::printf("| %s | %s | %s | %dx%d | %.0f | %zu | error: %s | | | | |\n", c.name.c_str(),
                  c.slam ? "SLAM map" : "black and white", c.clutter ? "yes" : "no",
                  gen.render.image.width, gen.render.image.height, 100.0 * c.resolution_m,
                  gen.building.spaces.size(), r.status().ToString().c_str());
      continue;
    }
    const fixtures::SegmentationScore s = fixtures::ScoreSegmentation(gen.render.labels, r->labels);
    acc.r += s.recall;
    acc.p += s.precision;
    acc.iou += s.mean_iou;
    acc.ms += ms;
    acc.rooms += s.gt_rooms;
    acc.regions += s.predicted_regions;
    ++acc.count;
    std::printf("| %s | %s | %s | %dx%d | %.0f | %d | %d | %.3f | %.3f | %.3f | %.0f |\n",
                c.name.c_str(), c.slam ? "SLAM map" : "black and white", c.clutter ? "yes" : "no",
                gen.render.image.width, gen.render.image.height, 100.0 * c.resolution_m, s.gt_rooms,
                s.predicted_regions, s.recall, s.precision, s.mean_iou, ms);
    std::fflush(stdout);
  }
  const char* names[3] = {"black and white, unfurnished", "black and white, furnished",
                          "SLAM maps"};
  const char* targets[3] = {"0.97 / 0.97 / 0.90", "0.90 / 0.96 / 0.85", "-"};
  std::printf(
      "\n| maps | count | GT rooms | regions | mean recall | mean precision | mean IoU | "
      "target (recall / precision / IoU) | mean time (ms) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [k, a] : groups) {
    const int n = std::max(1, a.count);
    std::printf("| %s | %d%s | %d | %d | %.3f | %.3f | %.3f | %s | %.0f |\n", names[k], a.count,
                a.errors ? " (+ errors)" : "", a.rooms, a.regions, a.r / n, a.p / n, a.iou / n,
                targets[k], a.ms / n);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const char* usage = "usage: sketch_quality TMP_DIR [--wide N [--seed S] | --offices]\n";
  if (argc < 2) {
    std::fprintf(stderr, "%s", usage);
    return 2;
  }
  cv::setNumThreads(1);
  const std::string dir = argv[1];
  int wide = 0;
  bool offices = false;
  uint64_t seed = 1;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    char* end = nullptr;
    if (a == "--wide" && i + 1 < argc) {
      const long v = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || v <= 0 || v > 100000) {
        std::fprintf(stderr, "sketch_quality: --wide %s: must be an integer in [1, 100000]\n",
                     argv[i]);
        return 2;
      }
      wide = static_cast<int>(v);
    } else if (a == "--offices") {
      offices = true;
    } else if (a == "--seed" && i + 1 < argc) {
      const unsigned long long v = std::strtoull(argv[++i], &end, 10);
      if (*end != '\0') {
        std::fprintf(stderr, "sketch_quality: --seed %s: must be a non-negative integer\n",
                     argv[i]);
        return 2;
      }
      seed = v;
    } else {
      std::fprintf(stderr, "%s", usage);
      return 2;
    }
  }
  if (offices) return OfficeTable(dir);
  return wide > 0 ? WideTable(dir, wide, seed) : DefaultTable(dir);
}
