// sketchnav render: a region graph -> PNG or SVG picture of one floor.
// Flags -> options -> validate -> library call -> write atomically -> print -> exit code.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "sketchnav/core/file_io.hpp"
#include "sketchnav/graph/io.hpp"
#include "sketchnav/viz/render.hpp"

namespace sketchnav::tools {
namespace {

struct RenderArgs {
  std::string graph;
  std::string output;
  bool no_names = false;
  bool no_widths = false;
  viz::RenderOptions options;
};

// Width and height from a PNG's IHDR (bytes 16..23, big-endian), for the summary line.
std::string PngSize(const std::string& png) {
  if (png.size() < 24) return "?";
  auto be32 = [&png](size_t at) {
    uint32_t v = 0;
    for (size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(png[at + i]);
    return v;
  };
  return std::to_string(be32(16)) + " x " + std::to_string(be32(20)) + " px";
}

core::Status Run(RenderArgs args) {
  const std::string ext = core::LowerExtension(args.output);
  if (ext != "png" && ext != "svg") {
    return core::UsageError("-o " + args.output + ": the extension must be .png or .svg" +
                            (ext.empty() ? std::string() : " (not ." + ext + ")"));
  }
  args.options.draw_names = !args.no_names;
  args.options.draw_portal_widths = !args.no_widths;
  const core::Status opt = args.options.Validate();
  if (!opt.ok()) {
    const bool scale = opt.message().rfind("pixels_per_metre", 0) == 0;
    return core::UsageError(std::string(scale ? "--scale" : "--margin") + ": " + opt.message());
  }
  SKETCHNAV_ASSIGN_OR_RETURN(const graph::RegionGraph g, graph::ReadGraphFile(args.graph));
  const core::Status renderable = viz::CheckRenderable(g, args.options);
  if (!renderable.ok()) return renderable.WithFile(args.graph);
  std::string bytes;
  if (ext == "png") {
    SKETCHNAV_ASSIGN_OR_RETURN(bytes, viz::RenderGraphPng(g, args.options));
  } else {
    bytes = viz::RenderGraphSvg(g, args.options);
  }
  SKETCHNAV_RETURN_IF_ERROR(core::WriteFileAtomic(args.output, bytes));
  const std::string floor = args.options.floor.empty() ? g.floors.front().id : args.options.floor;
  size_t regions = 0;
  for (const graph::Region& r : g.regions) regions += r.floor == floor ? 1 : 0;
  std::printf("wrote %s (%s, floor %s, %zu regions, %.0f px/m)\n", args.output.c_str(),
              ext == "png" ? PngSize(bytes).c_str() : "SVG", floor.c_str(), regions,
              args.options.pixels_per_metre);
  return core::Status::Ok();
}

}  // namespace

void RegisterRender(CLI::App& app, Outcome& outcome) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Draw one floor of a region graph as PNG or SVG: regions in distinct colours with id and "
      "kind, walls, portals as thick segments with their widths (north up).");
  cmd->add_option("graph", args->graph, "Region graph file (.graph.json)")->required();
  cmd->add_option("-o,--output", args->output,
                  "Picture to write: .png or .svg (chosen by the extension)")
      ->required();
  cmd->add_option("--floor", args->options.floor, "Floor id to draw (default: the first floor)");
  cmd->add_option("--scale", args->options.pixels_per_metre,
                  "Pixels per metre (0 < s <= 10000; default 40)");
  cmd->add_option("--margin", args->options.margin_px,
                  "Blank border around the floor, pixels (0..10000; default 20)");
  cmd->add_flag("--no-names", args->no_names, "Do not write region ids, kinds and names (default: write them)");
  cmd->add_flag("--no-widths", args->no_widths, "Do not write portal widths (default: write them)");
  cmd->callback([args, &outcome]() { outcome.status = Run(*args); });
}

}  // namespace sketchnav::tools
