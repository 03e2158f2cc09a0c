// Fuzz target: a region graph file (formats/region_graph.md), through everything `sketchnav plan`
// does with it before the trajectory: parse, read, write -> read -> write (promised byte-exact),
// validate, the static map of every floor, and the region route from the first region's task
// point to the last region. Every outcome is a Status or a termination, never a crash or a hang.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_util.hpp"
#include "sketchnav/core/json_util.hpp"
#include "sketchnav/graph/io.hpp"
#include "sketchnav/graph/validate.hpp"
#include "sketchnav/plan/multi_floor.hpp"
#include "sketchnav/plan/static_map.hpp"

namespace {

using namespace sketchnav;

void PlanOnValidGraph(const graph::RegionGraph& g) {
  plan::StaticMapOptions map_options;
  // 2^18 cells (25 m x 25 m at 5 cm): bigger graphs stop at the cap, which keeps runs fast
  // and still exercises the refusal.
  map_options.structural.max_cells = std::int64_t{1} << 18;
  std::vector<plan::FloorMap> maps;
  for (const graph::Floor& f : g.floors) {
    core::Result<plan::FloorMap> m = plan::BuildFloorMap(g, f.id, {}, map_options);
    if (!m.ok()) return;
    maps.push_back(std::move(*m));
  }
  if (g.regions.empty()) return;
  const graph::Region& from = g.regions.front();
  core::Result<plan::RoutePlan> route =
      plan::PlanRoute(g, maps, from.task_point, from.floor, g.regions.back().id);
  if (route.ok() && route->found()) fuzz::Expect(!route->legs.empty(), "a found route has legs");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  core::Result<core::Json> json = core::ParseJson(fuzz::Bytes(data, size), "fuzz.graph.json");
  if (!json.ok()) return 0;
  core::Result<graph::RegionGraph> g = graph::GraphFromJson(*json, "fuzz.graph.json");
  if (!g.ok()) return 0;
  const graph::ValidationReport report = graph::ValidateGraph(*g);
  if (!report.ok()) return 0;
  // io.hpp: "write -> read -> write reproduces the bytes exactly".
  const std::string once = graph::WriteGraphJson(*g);
  core::Result<core::Json> reparsed = core::ParseJson(once, "");
  fuzz::Expect(reparsed.ok(), "a written graph parses");
  core::Result<graph::RegionGraph> again = graph::GraphFromJson(*reparsed, "");
  fuzz::Expect(again.ok(), "a written graph reads");
  fuzz::Expect(graph::WriteGraphJson(*again) == once, "write -> read -> write is byte-exact");
  PlanOnValidGraph(*g);
  return 0;
}
