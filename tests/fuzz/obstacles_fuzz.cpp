// Fuzz target: an obstacles file (formats/obstacles.md) for a two-floor graph of one 10 m x 8 m
// room per floor, then the static map of each floor with the obstacles read: `sketchnav plan
// --obstacles`. Every outcome is a Status, never a crash or a hang.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_util.hpp"
#include "sketchnav/graph/region_graph.hpp"
#include "sketchnav/plan/static_map.hpp"

namespace {

using namespace sketchnav;

graph::RegionGraph TwoFloors() {
  graph::RegionGraph g;
  for (const char* id : {"f0", "f1"}) {
    graph::Floor f;
    f.id = id;
    f.name = id;
    g.floors.push_back(f);
    graph::Region r;
    r.id = std::string("r_") + id;
    r.name = r.id;
    r.floor = id;
    r.polygon.outer = {{0.0, 0.0}, {10.0, 0.0}, {10.0, 8.0}, {0.0, 8.0}};
    r.task_point = {5.0, 4.0};
    r.area_m2 = 80.0;
    g.regions.push_back(r);
  }
  return g;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const graph::RegionGraph g = TwoFloors();
  const std::string path = fuzz::WriteInput(fuzz::Bytes(data, size), "obstacles.yaml");
  core::Result<std::vector<plan::StaticObstacle>> obstacles = plan::ReadObstaclesFile(path, g);
  if (!obstacles.ok()) return 0;
  for (const plan::StaticObstacle& o : *obstacles) {
    fuzz::Expect(g.FindFloor(o.floor) != nullptr, "an obstacle read is on a floor of the graph");
  }
  for (const graph::Floor& f : g.floors) {
    core::Result<plan::FloorMap> m = plan::BuildFloorMap(g, f.id, *obstacles);
    fuzz::Expect(m.ok(), "the map of a valid graph builds with any obstacles read");
  }
  return 0;
}
