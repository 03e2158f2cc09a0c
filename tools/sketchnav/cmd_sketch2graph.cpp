// sketchnav sketch2graph: floor plans (raster or DXF) -> region graph, plus optional label image,
// preview, GeoJSON and DOT. Flags -> options -> validate -> library -> summary -> exit code.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "sketchnav/core/file_io.hpp"
#include "sketchnav/core/format.hpp"
#include "sketchnav/graph/export.hpp"
#include "sketchnav/graph/floors.hpp"
#include "sketchnav/graph/io.hpp"
#include "sketchnav/graph/query.hpp"
#include "sketchnav/graph/validate.hpp"
#include "sketchnav/sketch/dxf_layers.hpp"
#include "sketchnav/sketch/labels.hpp"
#include "sketchnav/sketch/sketch.hpp"
#include "sketchnav/viz/render.hpp"

namespace sketchnav::tools {
namespace {

struct Sketch2GraphArgs {
  std::vector<std::string> inputs;
  std::string output;
  std::string floors_yaml;
  std::string labels;
  std::string preview;
  std::string geojson;
  std::string dot;
  std::string units;
  std::string layers_yaml;
  std::vector<std::string> wall_layers;
  std::vector<std::string> door_layers;
  bool allow_invalid = false;
  sketch::RasterOptions raster;
  sketch::DxfOptions dxf;
  // Whether --min-door, --max-door, --min-region-area were given: they set the DXF options too
  // (whose defaults differ from the raster ones).
  bool min_door_given = false;
  bool max_door_given = false;
  bool min_region_area_given = false;
};

// --units: a number (metres per drawing unit) or a unit name.
core::Result<double> ParseUnits(const std::string& text) {
  static const std::map<std::string, double> kNames = {
      {"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}, {"in", 0.0254}, {"ft", 0.3048}, {"dm", 0.1}};
  auto it = kNames.find(text);
  if (it != kNames.end()) return it->second;
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && v > 0.0 && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  return core::UsageError("--units " + text +
                          ": expected m, cm, mm, dm, in, ft or metres per unit (> 0)");
}

// Inserts the floor id before the extension when several floors share one output name:
// "labels.png" -> "labels.ground.png".
std::string PerFloorPath(const std::string& path, const std::string& floor, bool several) {
  if (!several) return path;
  const size_t slash = path.find_last_of('/');
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) {
    return path + "." + floor;
  }
  return path.substr(0, dot) + "." + floor + path.substr(dot);
}

// Index in `merged.regions` of each region of `part` (matched by floor and task point, which
// MergeFloors moves by the floor offset exactly like the polygon), or -1.
std::vector<int> RegionMapping(const graph::RegionGraph& part, const graph::Floor& merged_floor,
                               const graph::RegionGraph& merged) {
  const core::Pose2 offset =
      merged_floor.frame.origin * part.floors.front().frame.origin.Inverse();
  std::vector<int> mapping(part.regions.size(), -1);
  for (size_t i = 0; i < part.regions.size(); ++i) {
    const core::Vec2 p = offset * part.regions[i].task_point;
    for (size_t j = 0; j < merged.regions.size(); ++j) {
      const graph::Region& r = merged.regions[j];
      if (r.floor == merged_floor.id && (r.task_point - p).norm() < 1e-6) {
        mapping[i] = static_cast<int>(j);
        break;
      }
    }
  }
  return mapping;
}

std::string Plural(size_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

// Raster floors: the share of the free space inside the building that the regions cover, as
// "97.4 % of 1234.5 m^2"; empty for DXF floors.
std::string CoverageText(const sketch::SketchStats& s) {
  if (!(s.building_free_m2 > 0.0)) return "";
  char buf[96];
  std::snprintf(buf, sizeof(buf), "%.1f %% of %.1f m^2",
                100.0 * s.covered_free_m2 / s.building_free_m2, s.building_free_m2);
  return buf;
}

// Below this share of the building's free space in regions, a floor is warned about.
constexpr double kLowCoverage = 0.9;

// "3 of 43 regions are not reachable from the largest connected component (40 regions): r1, r2,
// r9, r10, r22 and 1 more".
std::string IsolatedRegionsLine(const graph::RegionGraph& g, const std::vector<std::string>& ids) {
  constexpr size_t kShown = 5;
  std::string list;
  for (size_t i = 0; i < ids.size() && i < kShown; ++i) list += (i ? ", " : "") + ids[i];
  if (ids.size() > kShown) list += " and " + std::to_string(ids.size() - kShown) + " more";
  return std::to_string(ids.size()) + " of " + Plural(g.regions.size(), "region") +
         (ids.size() == 1 ? " is" : " are") +
         " not reachable from the largest connected component (" +
         Plural(g.regions.size() - ids.size(), "region") + "): " + list;
}

void PrintSummary(const graph::RegionGraph& g, const std::vector<sketch::SketchResult>& parts,
                  const std::vector<std::string>& written, double seconds) {
  for (size_t i = 0; i < g.floors.size(); ++i) {
    const graph::Floor& f = g.floors[i];
    std::map<std::string, int> kinds;
    size_t regions = 0;
    for (const graph::Region& r : g.regions) {
      if (r.floor != f.id) continue;
      ++regions;
      ++kinds[graph::ToString(r.kind)];
    }
    std::string by_kind;
    for (const auto& [kind, n] : kinds) {
      by_kind += (by_kind.empty() ? "" : ", ") + std::to_string(n) + " " + kind;
    }
    std::printf("floor %s: %s (%s)\n", f.id.c_str(), Plural(regions, "region").c_str(),
                by_kind.c_str());
    const std::string coverage = i < parts.size() ? CoverageText(parts[i].stats) : "";
    if (!coverage.empty()) {
      std::printf("  free space inside the building in regions: %s\n", coverage.c_str());
    }
  }
  std::map<std::string, int> portal_kinds;
  for (const graph::Portal& p : g.portals) ++portal_kinds[graph::ToString(p.kind)];
  std::string by_kind;
  for (const auto& [kind, n] : portal_kinds) {
    by_kind += (by_kind.empty() ? "" : ", ") + std::to_string(n) + " " + kind;
  }
  std::printf("portals: %zu%s%s%s\n", g.portals.size(), by_kind.empty() ? "" : " (",
              by_kind.c_str(), by_kind.empty() ? "" : ")");
  if (const graph::Portal* narrowest = graph::NarrowestDoor(g)) {
    std::printf("narrowest door: %s (%s-%s) %.2f m\n", narrowest->id.c_str(), narrowest->a.c_str(),
                narrowest->b.c_str(), narrowest->width_m);
  }
  for (const std::string& path : written) std::printf("wrote %s\n", path.c_str());
  std::printf("time: %.3f s\n", seconds);
}

core::Status Run(Sketch2GraphArgs args) {
  const auto start = std::chrono::steady_clock::now();
  // Options first: a bad flag is reported before any file is read.
  if (!args.units.empty()) {
    SKETCHNAV_ASSIGN_OR_RETURN(args.dxf.unit_scale_m, ParseUnits(args.units));
  }
  if (!args.layers_yaml.empty()) {
    SKETCHNAV_ASSIGN_OR_RETURN(args.dxf, sketch::LoadLayerRoles(args.layers_yaml, args.dxf));
  }
  if (!args.wall_layers.empty()) args.dxf.wall_layers = args.wall_layers;
  if (!args.door_layers.empty()) args.dxf.door_layers = args.door_layers;
  // An out-of-range option is a bad flag value: a usage error (exit 2).
  if (core::Status st = args.raster.Validate(); !st.ok()) {
    return core::UsageError("options: " + st.message());
  }
  // The door and area flags hold for DXF plans too; DXF's own rules on them (e.g. a door wider
  // than the wall-gap tolerance) are checked only when a DXF is read.
  const bool any_dxf = std::any_of(args.inputs.begin(), args.inputs.end(),
                                   [](const std::string& in) { return sketch::IsDxfPath(in); });
  if (any_dxf) {
    if (args.min_door_given) args.dxf.min_door_width_m = args.raster.min_door_width_m;
    if (args.max_door_given) {
      args.dxf.max_door_width_m = args.raster.max_door_width_m;
      // The widest opening is at least the widest door.
      args.dxf.max_opening_width_m =
          std::max(args.dxf.max_opening_width_m, args.dxf.max_door_width_m);
    }
    if (args.min_region_area_given) args.dxf.min_region_area_m2 = args.raster.min_region_area_m2;
  }
  if (core::Status st = args.dxf.Validate(); !st.ok()) {
    const std::string m = st.message();
    if (args.min_door_given && m.find("min_door_width_m") != std::string::npos) {
      return core::UsageError("--min-door " + core::FormatNumber(args.raster.min_door_width_m) +
                              ": too narrow for a DXF plan (" + m + ")");
    }
    return core::UsageError("options: " + m);
  }
  std::optional<graph::FloorsConfig> floors;
  if (!args.floors_yaml.empty()) {
    SKETCHNAV_ASSIGN_OR_RETURN(floors, graph::LoadFloorsYaml(args.floors_yaml));
  } else if (args.inputs.size() > 1) {
    return core::UsageError(std::to_string(args.inputs.size()) +
                            " plans given: several floors need --floors floors.yaml");
  }

  std::vector<sketch::SketchResult> parts;
  for (const std::string& input : args.inputs) {
    core::Result<sketch::SketchResult> part = sketch::IsDxfPath(input)
                                                  ? sketch::DxfToGraph(input, args.dxf)
                                                  : sketch::RasterToGraph(input, args.raster);
    if (!part.ok()) return part.status().WithFile(input);
    parts.push_back(std::move(part).value());
  }

  graph::RegionGraph merged;
  if (floors) {
    std::vector<graph::RegionGraph> per_floor;
    for (const sketch::SketchResult& p : parts) per_floor.push_back(p.graph);
    SKETCHNAV_ASSIGN_OR_RETURN(merged, graph::MergeFloors(std::move(per_floor), *floors));
  } else {
    merged = parts.front().graph;
  }

  const graph::ValidationReport report = graph::ValidateGraph(merged, graph::ValidationOptions{});
  if (!report.ok() && !args.allow_invalid) {
    return core::InternalError("the graph made from the plan fails validation (" +
                               Plural(report.errors.size(), "error") + "; first: " +
                               report.errors.front() +
                               "); --allow-invalid writes it anyway");
  }

  // Everything is computed in memory, then written together: a failure leaves no outputs.
  core::OutputSet outputs;
  outputs.Add(args.output, graph::WriteGraphJson(merged));
  const bool several = parts.size() > 1;
  for (size_t i = 0; i < parts.size(); ++i) {
    const sketch::SketchResult& part = parts[i];
    const graph::Floor& floor = merged.floors[i];
    const bool raster = part.labels.width > 0;
    std::vector<int> mapping;
    if (raster) mapping = RegionMapping(part.graph, floor, merged);
    if (!args.labels.empty()) {
      if (!raster) {
        if (!several) return core::UsageError("--labels needs a raster plan; " + args.inputs[i] + " is a DXF");
      } else {
        SKETCHNAV_ASSIGN_OR_RETURN(std::string png,
                                   sketch::EncodeLabelsPng(sketch::RemapLabels(part.labels, mapping)));
        outputs.Add(PerFloorPath(args.labels, floor.id, several), std::move(png));
      }
    }
    if (!args.preview.empty()) {
      std::string png;
      if (raster) {
        SKETCHNAV_ASSIGN_OR_RETURN(
            png, viz::RenderPreviewPng(merged, sketch::RemapLabels(part.labels, mapping),
                                       args.inputs[i]));
      } else {
        viz::RenderOptions render;
        render.floor = floor.id;
        SKETCHNAV_ASSIGN_OR_RETURN(png, viz::RenderGraphPng(merged, render));
      }
      outputs.Add(PerFloorPath(args.preview, floor.id, several), std::move(png));
    }
  }
  if (!args.geojson.empty()) outputs.Add(args.geojson, graph::GraphToGeoJson(merged));
  if (!args.dot.empty()) outputs.Add(args.dot, graph::GraphToDot(merged));
  const std::vector<std::string> written = outputs.Paths();
  SKETCHNAV_RETURN_IF_ERROR(outputs.Commit());

  for (size_t i = 0; i < parts.size(); ++i) {
    const sketch::SketchResult& p = parts[i];
    for (const std::string& w : p.warnings) std::fprintf(stderr, "sketchnav: warning: %s\n", w.c_str());
    const sketch::SketchStats& s = p.stats;
    if (s.building_free_m2 > 0.0 && s.covered_free_m2 < kLowCoverage * s.building_free_m2) {
      std::fprintf(stderr,
                   "sketchnav: warning: floor %s: the regions cover only %s of the free space "
                   "inside the building (below %.0f %%); see the preview (--preview)\n",
                   merged.floors[i].id.c_str(), CoverageText(s).c_str(), 100.0 * kLowCoverage);
    }
  }
  // The validation's per-region "not reachable" warnings as one line with a count.
  if (!report.isolated_regions.empty()) {
    std::fprintf(stderr, "sketchnav: warning: %s\n",
                 IsolatedRegionsLine(merged, report.isolated_regions).c_str());
  }
  for (const std::string& e : report.errors) {
    std::fprintf(stderr, "sketchnav: warning: invalid graph written (--allow-invalid): %s\n", e.c_str());
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  PrintSummary(merged, parts, written, seconds);
  return core::Status::Ok();
}

}  // namespace

void RegisterSketch2Graph(CLI::App& app, Outcome& outcome) {
  auto args = std::make_shared<Sketch2GraphArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sketch2graph",
      "Floor plans (PNG/JPEG/BMP/TIFF/PGM, ROS map_server YAML, DXF) -> region graph "
      "(rooms, corridors, halls, stairwells; doors and passages with widths).");
  cmd->add_option("plans", args->inputs,
                  "Floor plan files: images, map_server YAML or DXF; one per floor "
                  "(several need --floors)")
      ->required();
  cmd->add_option("-o,--output", args->output, "Region graph to write (.graph.json)")->required();
  cmd->add_option("--floors", args->floors_yaml,
                  "floors.yaml: floor ids, elevations, heights, offsets, stair/elevator "
                  "connections (formats/floors.md)");
  cmd->add_option("--labels", args->labels,
                  "Write a 16-bit PNG of the plan's size, each pixel the 1-based index of its "
                  "region (formats/labels.md); raster plans only");
  cmd->add_option("--preview", args->preview, "Write a PNG of the plan with regions, names, portals");
  cmd->add_option("--geojson", args->geojson, "Write regions and portals as GeoJSON (for QGIS)");
  cmd->add_option("--dot", args->dot, "Write the region graph as Graphviz DOT");
  cmd->add_flag("--allow-invalid", args->allow_invalid,
                "Write the graph even if it fails validation (errors become warnings)");

  sketch::RasterOptions& r = args->raster;
  const std::string raster = "Raster plans";
  cmd->add_option("--resolution", r.resolution_m,
                  "Metres per pixel (required for plain images; overrides a YAML's; 0 = not given)")
      ->group(raster);
  cmd->add_option("--max-pixels", r.max_pixels,
                  "Refuse images with more pixels than this, before decoding")
      ->group(raster);
  cmd->add_option("--free-min", r.free_min, "Grey level (0-255) from which a pixel is free")
      ->group(raster);
  cmd->add_option("--unknown-min", r.unknown_min, "Lowest grey level of unknown space (0-255)")
      ->group(raster);
  cmd->add_option("--unknown-max", r.unknown_max, "Highest grey level of unknown space (0-255)")
      ->group(raster);
  cmd->add_option("--occupied-max", r.occupied_max, "Grey level below which a pixel is a wall")
      ->group(raster);
  const std::string both = "Raster and DXF plans";
  CLI::Option* min_door =
      cmd->add_option("--min-door", r.min_door_width_m,
                      "Narrower wall gaps are closed, not doors (m; default 0.5)")
          ->group(both);
  CLI::Option* max_door =
      cmd->add_option("--max-door", r.max_door_width_m,
                      "Widest opening that separates two regions as a door (m; default 2 for "
                      "raster plans, 2.5 for DXF)")
          ->group(both);
  CLI::Option* min_region_area =
      cmd->add_option("--min-region-area", r.min_region_area_m2,
                      "Smaller free areas are no region (m^2; default 1)")
          ->group(both);

  const std::string cad = "DXF plans";
  cmd->add_option("--units", args->units,
                  "Drawing units: m, cm, mm, dm, in, ft or metres per unit (default: $INSUNITS)")
      ->group(cad);
  cmd->add_option("--layers", args->layers_yaml,
                  "Layer roles YAML (walls, doors, windows, stairs, elevators, texts; "
                  "formats/layers.md)")
      ->group(cad);
  cmd->add_option("--wall-layers", args->wall_layers,
                  "Wall layer patterns (case-insensitive globs), replacing the defaults")
      ->delimiter(',')
      ->group(cad);
  cmd->add_option("--door-layers", args->door_layers,
                  "Door layer patterns (case-insensitive globs), replacing the defaults")
      ->delimiter(',')
      ->group(cad);

  cmd->callback([args, &outcome, min_door, max_door, min_region_area]() {
    args->min_door_given = min_door->count() > 0;
    args->max_door_given = max_door->count() > 0;
    args->min_region_area_given = min_region_area->count() > 0;
    outcome.status = Run(*args);
  });
}

}  // namespace sketchnav::tools
