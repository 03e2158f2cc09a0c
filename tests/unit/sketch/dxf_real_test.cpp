// DxfToGraph on DXF plans drawn the way architects' CAD programs write them (tests/tools/
// make_real_dxf.py, committed under tests/data/dxf/real/ with a ground-truth sidecar JSON each):
// double-line walls with door gaps, door blocks or swing arcs, furniture, chairs and sanitary
// layers, dimensions, hatching, room outlines with names, $INSUNITS missing / 0 / wrong. Then the
// same generator with perturbations (rotation, unit, jitter, a dropped wall line): every graph
// must validate.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/graph/validate.hpp"
#include "sketchnav/sketch/sketch.hpp"

namespace sketchnav::sketch {
namespace {

namespace fs = std::filesystem;
using core::Vec2;
using ::testing::HasSubstr;

std::string RealDxfPath(const std::string& name) {
  return std::string(SKETCHNAV_SOURCE_DIR) + "/tests/data/dxf/real/" + name;
}

nlohmann::json ReadTruth(const std::string& path) {
  std::ifstream in(path);
  nlohmann::json j;
  in >> j;
  return j;
}

// Every committed plan, with the unit warning its header calls for ("" = none expected).
struct Case {
  const char* name;
  const char* unit_warning;
};
const Case kCases[] = {
    {"factory_furniture", ""},
    {"hospital_mm_marked_m", "units: $INSUNITS = 6 (m) makes walls span"},
    {"lab_ft", ""},
    {"office_mm_nounits", "units: no $INSUNITS: read as mm"},
    {"school_cm_units0", "units: $INSUNITS = 0 (unitless): read as cm"},
};

class RealDxf : public ::testing::TestWithParam<Case> {};

// Room names and areas from the drawing; the graph validates and is connected; the unit is the
// one the plan is drawn in; no furniture among the walls. Tolerances: region count exact (the
// generator's rooms and corridor are all closed by walls and door chords), room area within
// 3 % + 0.5 m^2 of the drawn interior (a region reaches half a wall into each door opening).
TEST_P(RealDxf, ConvertsToTheDrawnBuilding) {
  const Case& c = GetParam();
  const nlohmann::json truth = ReadTruth(RealDxfPath(std::string(c.name) + ".json"));
  auto result = DxfToGraph(RealDxfPath(std::string(c.name) + ".dxf"), DxfOptions());
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  const graph::RegionGraph& g = result->graph;
  const graph::ValidationReport report = graph::ValidateGraph(g);
  for (const std::string& e : report.errors) ADD_FAILURE() << e;
  EXPECT_TRUE(report.isolated_regions.empty())
      << report.isolated_regions.size() << " isolated, first " << report.isolated_regions.front();
  EXPECT_NEAR(g.floors.front().frame.unit_scale_m, truth["metres_per_unit"].get<double>(), 1e-12);
  EXPECT_EQ(g.regions.size(), truth["regions"].get<size_t>());

  std::string warnings;
  for (const std::string& w : result->warnings) warnings += w + "\n";
  if (std::string(c.unit_warning).empty()) {
    EXPECT_THAT(warnings, ::testing::Not(HasSubstr("units:"))) << warnings;
  } else {
    EXPECT_THAT(warnings, HasSubstr(c.unit_warning)) << warnings;
  }
  EXPECT_THAT(warnings, ::testing::Not(HasSubstr("implausible"))) << warnings;

  for (const nlohmann::json& room : truth["rooms"]) {
    const std::string name = room["name"];
    const graph::Region* found = nullptr;
    for (const graph::Region& r : g.regions) {
      if (r.name == name) found = &r;
    }
    ASSERT_NE(found, nullptr) << "no region named \"" << name << "\"";
    const double area = room["area_m2"];
    EXPECT_NEAR(found->area_m2, area, 0.03 * area + 0.5) << name;
  }
  // Furniture is no wall: no wall polyline lies wholly inside a drawn room, more than 10 cm
  // from its outline (the outline is the rooms' inner wall faces).
  for (const nlohmann::json& room : truth["rooms"]) {
    core::Ring ring;
    for (const nlohmann::json& p : room["ring"])
      ring.emplace_back(p[0].get<double>(), p[1].get<double>());
    core::Polygon outline;
    outline.outer = ring;
    for (const graph::Wall& w : g.walls) {
      bool inside = true;
      for (const Vec2& p : w.points) {
        inside = inside && core::PolygonContains(outline, p) &&
                 core::PolygonBoundaryDistance(outline, p) > 0.1;
      }
      EXPECT_FALSE(inside) << "a wall polyline inside " << room["name"] << ", from ("
                           << w.points[0].x() << ", " << w.points[0].y() << ")";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Plans, RealDxf, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& param) {
                           return std::string(param.param.name);
                         });

// The furniture is reported in one line, not per shape, and the drawing's own unit warnings are
// one line each.
TEST(RealDxfWarnings, OneLinePerKind) {
  auto result = DxfToGraph(RealDxfPath("factory_furniture.dxf"), DxfOptions());
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  int furniture = 0;
  for (const std::string& w : result->warnings)
    furniture += w.rfind("furniture by shape: ", 0) == 0;
  EXPECT_EQ(furniture, 1);
  EXPECT_LE(result->warnings.size(), 3u);
}

// Furniture by shape, whatever the layer: the office with its desks and chairs moved onto the
// wall layer (as some drawings have them) still gives its 16 regions, and one warning line
// counts the pieces. Desks touching each other or a chair stay furniture.
TEST(RealDxfFurniture, FurnitureOnTheWallLayerIsDroppedByShape) {
  std::ifstream in(RealDxfPath("office_mm_nounits.dxf"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const std::string layer : {"\nA-FURN-CHAR\n", "\nA-FURN\n"}) {
    for (size_t at = text.find(layer); at != std::string::npos; at = text.find(layer, at)) {
      text.replace(at, layer.size(), "\nA-WALL\n");
    }
  }
  const std::string path = "/tmp/sketchnav_dxf_furniture_" + std::to_string(::getpid()) + ".dxf";
  std::ofstream(path) << text;
  auto result = DxfToGraph(path, DxfOptions());
  fs::remove(path);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_EQ(result->graph.regions.size(), 16u);
  EXPECT_TRUE(graph::ValidateGraph(result->graph).ok());
  int furniture = 0;
  for (const std::string& w : result->warnings) {
    if (w.rfind("furniture by shape: ", 0) == 0) {
      ++furniture;
      EXPECT_THAT(w, HasSubstr("free-standing pieces on wall layers, at most 2.5 m"));
    }
  }
  EXPECT_EQ(furniture, 1);
}

// --units (unit_scale_m) overrides the unit check; without the check the unitless school is
// read as metres, a 4.8 km building whose faces the area check calls implausible.
TEST(RealDxfUnits, ExplicitUnitOverrides) {
  DxfOptions options;
  options.unit_scale_m = 0.01;
  auto cm = DxfToGraph(RealDxfPath("school_cm_units0.dxf"), options);
  ASSERT_TRUE(cm.ok()) << cm.status().ToString();
  for (const std::string& w : cm->warnings) EXPECT_THAT(w, ::testing::Not(HasSubstr("units:")));
  EXPECT_EQ(cm->graph.regions.size(), 12u);
  options.infer_units = false;
  options.unit_scale_m = 0.0;
  auto raw = DxfToGraph(RealDxfPath("school_cm_units0.dxf"), options);
  ASSERT_FALSE(raw.ok());
  EXPECT_THAT(raw.status().message(), HasSubstr("--units cm would make it"));
}

// Property: perturbed drawings (any rotation, another unit, endpoints jittered by a few mm, one
// wall line dropped) all give graphs that validate; without a dropped wall they stay connected
// and keep their room count.
class PerturbedDxf : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = "/tmp/sketchnav_dxf_perturbed_" + std::to_string(::getpid());
    fs::create_directories(dir_);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  // Writes `building` with `flags` into its own folder; returns the DXF path ("" on failure).
  static std::string Make(const std::string& building, const std::string& flags, int n) {
    const std::string out = dir_ + "/" + std::to_string(n);
    const std::string cmd = "/usr/bin/python3 " + std::string(SKETCHNAV_SOURCE_DIR) +
                            "/tests/tools/make_real_dxf.py " + out + " --only " + building + " " +
                            flags;
    if (std::system(cmd.c_str()) != 0) return "";
    return out + "/" + building + ".dxf";
  }

  static std::string dir_;
};
std::string PerturbedDxf::dir_;

TEST_F(PerturbedDxf, EveryGraphValidates) {
  struct Perturbation {
    const char* flags;
    bool keeps_walls;
  };
  const Perturbation kPerturbations[] = {
      {"--rotate 33.3", true},
      {"--rotate 197 --scale-unit in", true},
      {"--jitter 3 --seed 5", true},
      {"--rotate 71 --jitter 2 --scale-unit cm --seed 9", true},
      {"--drop-wall 17 --seed 2", false},
      {"--drop-wall 40 --rotate 12 --jitter 1", false},
  };
  const char* kBuildings[] = {"office_mm_nounits", "school_cm_units0", "hospital_mm_marked_m"};
  int n = 0;
  for (const char* building : kBuildings) {
    const nlohmann::json truth = ReadTruth(RealDxfPath(std::string(building) + ".json"));
    for (const Perturbation& p : kPerturbations) {
      SCOPED_TRACE(std::string(building) + " " + p.flags);
      const std::string path = Make(building, p.flags, n++);
      ASSERT_FALSE(path.empty()) << "make_real_dxf.py failed";
      auto result = DxfToGraph(path, DxfOptions());
      ASSERT_TRUE(result.ok()) << result.status().ToString();
      const graph::ValidationReport report = graph::ValidateGraph(result->graph);
      for (const std::string& e : report.errors) ADD_FAILURE() << e;
      if (p.keeps_walls) {
        EXPECT_TRUE(report.isolated_regions.empty());
        EXPECT_EQ(result->graph.regions.size(), truth["regions"].get<size_t>());
      } else {
        EXPECT_NEAR(static_cast<double>(result->graph.regions.size()),
                    truth["regions"].get<double>(), 2.0);
      }
    }
  }
}

}  // namespace
}  // namespace sketchnav::sketch
