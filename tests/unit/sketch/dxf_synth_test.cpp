// DxfToGraph on the synthetic buildings of synth.hpp written as DXF by WriteBuildingDxf (the
// writer behind `sketchnav samples`): every space becomes one region, every interior door or
// passage one portal, and the graph passes validation, for wall outlines and centre lines.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "sketchnav/fixtures/synth.hpp"
#include "sketchnav/graph/validate.hpp"
#include "sketchnav/sketch/sketch.hpp"

namespace sketchnav::sketch {
namespace {

using fixtures::DxfWriteOptions;
using fixtures::GenerateBuilding;
using fixtures::NarrowRoomBuilding;
using fixtures::SixRoomsBuilding;
using fixtures::SynthBuilding;
using fixtures::SynthDoor;
using fixtures::SynthLayout;
using fixtures::SynthParams;
using fixtures::SynthSpace;
using fixtures::ToString;
using fixtures::TwoFloorsBuilding;
using fixtures::WriteBuildingDxf;

namespace fs = std::filesystem;

struct Outcome {
  size_t regions = 0;
  size_t portals = 0;
  std::vector<std::string> errors;
  std::vector<std::string> names;
};

Outcome Convert(const SynthBuilding& b, const DxfWriteOptions& w, const std::string& tag) {
  const fs::path dir = fs::path("/tmp") / ("sketchnav_dxf_synth_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / (tag + ".dxf")).string();
  std::ofstream(path) << WriteBuildingDxf(b, w);
  auto r = DxfToGraph(path, DxfOptions());
  fs::remove_all(dir);
  Outcome out;
  if (!r.ok()) {
    out.errors.push_back(r.status().ToString());
    return out;
  }
  out.regions = r->graph.regions.size();
  out.portals = r->graph.portals.size();
  const graph::ValidationReport report = graph::ValidateGraph(r->graph);
  out.errors = report.errors;
  for (const auto& reg : r->graph.regions) out.names.push_back(reg.name);
  return out;
}

size_t InteriorDoors(const SynthBuilding& b) {
  size_t n = 0;
  for (const SynthDoor& d : b.doors) n += (d.space_a >= 0 && d.space_b >= 0) ? 1 : 0;
  return n;
}

void ExpectBuilding(const SynthBuilding& b, const std::string& tag) {
  for (bool centre : {false, true}) {
    for (bool mm : {false, true}) {
      DxfWriteOptions w;
      w.centre_lines = centre;
      w.millimetres = mm;
      const std::string name = tag + (centre ? "_centre" : "_solid") + (mm ? "_mm" : "_m");
      const Outcome o = Convert(b, w, name);
      EXPECT_EQ(o.regions, b.spaces.size()) << name;
      EXPECT_EQ(o.portals, InteriorDoors(b)) << name;
      for (const std::string& e : o.errors) ADD_FAILURE() << name << ": " << e;
    }
  }
}

TEST(DxfSynthTest, SixRooms) {
  const SynthBuilding b = SixRoomsBuilding();
  ExpectBuilding(b, "six_rooms");
  ASSERT_EQ(b.spaces.size(), 6u);
  EXPECT_GE(InteriorDoors(b), 5u);
  // Names come from the TEXT at each space's label point; regions are r1..r6 in reading order.
  const Outcome o = Convert(b, DxfWriteOptions(), "six_rooms_names");
  ASSERT_EQ(o.names.size(), 6u);
  std::vector<std::string> expected;
  for (const SynthSpace& s : b.spaces) expected.push_back(s.name);
  std::vector<std::string> got = o.names;
  std::sort(expected.begin(), expected.end());
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, expected);
}

TEST(DxfSynthTest, NarrowRoom) { ExpectBuilding(NarrowRoomBuilding(), "narrow_room"); }

TEST(DxfSynthTest, TwoFloors) {
  ExpectBuilding(TwoFloorsBuilding(0), "two_floors_0");
  ExpectBuilding(TwoFloorsBuilding(1), "two_floors_1");
}

TEST(DxfSynthTest, GeneratedLayouts) {
  for (SynthLayout layout : {SynthLayout::kOfficeCorridor, SynthLayout::kOpenHall,
                             SynthLayout::kLShaped, SynthLayout::kHallWithSideRooms,
                             SynthLayout::kStairwellOffices, SynthLayout::kNonConvex}) {
    for (uint64_t seed : {1u, 2u}) {
      SynthParams p;
      p.layout = layout;
      ExpectBuilding(GenerateBuilding(p, seed),
                     std::string(ToString(layout)) + "_" + std::to_string(seed));
    }
  }
}

}  // namespace
}  // namespace sketchnav::sketch
