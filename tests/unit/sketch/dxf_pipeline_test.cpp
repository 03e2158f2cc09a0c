// DxfToGraph on hand-written DXF files and on drawings written by ezdxf (tests/data/dxf/
// make_dxf.py, run once per test program into a temporary folder).

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/temp_dir.hpp"
#include "sketchnav/core/file_io.hpp"
#include "sketchnav/core/json_util.hpp"
#include "sketchnav/graph/io.hpp"
#include "sketchnav/graph/validate.hpp"
#include "sketchnav/sketch/sketch.hpp"

namespace sketchnav::sketch {
namespace {

namespace fs = std::filesystem;
using core::Vec2;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

std::string DataDxf(const std::string& name) {
  return std::string(SKETCHNAV_SOURCE_DIR) + "/tests/data/dxf/" + name;
}

using sketchnav::testing::TempDir;

// A minimal DXF: an ENTITIES section with the given entity groups.
std::string Entities(const std::string& body) {
  return "0\nSECTION\n2\nENTITIES\n" + body + "0\nENDSEC\n0\nEOF\n";
}
// A HEADER section setting $INSUNITS to `code`, then Entities(body).
std::string WithInsunits(int code, const std::string& body) {
  return "0\nSECTION\n2\nHEADER\n9\n$INSUNITS\n70\n" + std::to_string(code) +
         "\n0\nENDSEC\n" + Entities(body);
}
std::string Line(const std::string& layer, double x0, double y0, double x1, double y1) {
  auto n = [](double v) { return std::to_string(v); };
  return "0\nLINE\n8\n" + layer + "\n10\n" + n(x0) + "\n20\n" + n(y0) + "\n11\n" + n(x1) +
         "\n21\n" + n(y1) + "\n";
}
std::string Square(const std::string& layer, double x0, double y0, double side) {
  return Line(layer, x0, y0, x0 + side, y0) + Line(layer, x0 + side, y0, x0 + side, y0 + side) +
         Line(layer, x0 + side, y0 + side, x0, y0 + side) + Line(layer, x0, y0 + side, x0, y0);
}

const graph::Region& RegionById(const graph::RegionGraph& g, const std::string& id) {
  const graph::Region* r = g.FindRegion(id);
  EXPECT_NE(r, nullptr) << id;
  return *r;
}

void ExpectValid(const graph::RegionGraph& g) {
  const graph::ValidationReport report = graph::ValidateGraph(g);
  for (const std::string& e : report.errors) ADD_FAILURE() << e;
  EXPECT_TRUE(report.isolated_regions.empty());
}

// Portal endpoints in either order, within `tol`.
void ExpectSegment(const graph::Portal& p, const Vec2& a, const Vec2& b, double tol) {
  const bool forward = (p.p0 - a).norm() <= tol && (p.p1 - b).norm() <= tol;
  const bool backward = (p.p0 - b).norm() <= tol && (p.p1 - a).norm() <= tol;
  EXPECT_TRUE(forward || backward) << p.id << ": (" << p.p0.transpose() << ") - ("
                                   << p.p1.transpose() << ")";
}

class GeneratedDxf : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = "/tmp/sketchnav_dxf_generated_" + std::to_string(::getpid());
    const std::string cmd = "/usr/bin/python3 " + DataDxf("make_dxf.py") + " " + dir_;
    generated_ = std::system(cmd.c_str()) == 0;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  void SetUp() override { ASSERT_TRUE(generated_) << "make_dxf.py failed"; }

  static std::string Path(const std::string& name) { return dir_ + "/" + name; }
  static SketchResult Convert(const std::string& name, const DxfOptions& options = {}) {
    auto result = DxfToGraph(Path(name), options);
    EXPECT_TRUE(result.ok()) << result.status().ToString();
    return result.ok() ? std::move(result).value() : SketchResult();
  }

  static std::string dir_;
  static bool generated_;
};
std::string GeneratedDxf::dir_;
bool GeneratedDxf::generated_ = false;

graph::PortalKind KindOf(char c) {
  return c == 'd' ? graph::PortalKind::kDoor : graph::PortalKind::kOpening;
}

// The three-space plan of make_dxf.py: corridor r1 (top), A r2, B r3. `kinds` gives the kinds of
// the portals r1-r2, r1-r3 and r2-r3: 'd' door (a door symbol marks it), 'o' opening (a bare gap).
void ExpectThreeSpacePlan(const graph::RegionGraph& g, double door_ab_y0, double door_ab_y1,
                          const std::string& kinds = "ooo") {
  ASSERT_EQ(g.regions.size(), 3u);
  EXPECT_EQ(g.portals.size(), 3u);
  const graph::Region& corridor = RegionById(g, "r1");
  const graph::Region& a = RegionById(g, "r2");
  const graph::Region& b = RegionById(g, "r3");
  EXPECT_GT(corridor.task_point.y(), 4.0);
  EXPECT_LT(a.task_point.x(), 5.0);
  EXPECT_GT(b.task_point.x(), 5.0);
  for (const graph::Portal& p : g.portals) {
    if (p.a == "r1" && p.b == "r2") {
      EXPECT_NEAR(p.width_m, 1.0, 0.03);
      EXPECT_NEAR(p.Midpoint().x(), 1.5, 0.03);
      EXPECT_EQ(p.kind, KindOf(kinds[0])) << p.id;
    } else if (p.a == "r1" && p.b == "r3") {
      EXPECT_NEAR(p.width_m, 1.2, 0.03);
      EXPECT_NEAR(p.Midpoint().x(), 7.6, 0.03);
      EXPECT_EQ(p.kind, KindOf(kinds[1])) << p.id;
    } else if (p.a == "r2" && p.b == "r3") {
      EXPECT_NEAR(p.width_m, door_ab_y1 - door_ab_y0, 0.03);
      EXPECT_NEAR(p.Midpoint().x(), 5.0, 0.03);
      EXPECT_NEAR(p.Midpoint().y(), 0.5 * (door_ab_y0 + door_ab_y1), 0.03);
      EXPECT_EQ(p.kind, KindOf(kinds[2])) << p.id;
    } else {
      ADD_FAILURE() << "unexpected portal " << p.id << " " << p.a << "-" << p.b;
    }
  }
  ExpectValid(g);
}

TEST(DxfOptionsTest, DefaultOptionsAreValid) { EXPECT_TRUE(DxfOptions().Validate().ok()); }

TEST(DxfOptionsTest, BadOptionsNameFieldValueAndRule) {
  DxfOptions o;
  o.max_door_width_m = 0.4;
  EXPECT_EQ(o.Validate().message(), "max_door_width_m = 0.4: must be > min_door_width_m and finite");
  o = DxfOptions();
  o.unit_scale_m = -1.0;
  EXPECT_EQ(o.Validate().message(),
            "unit_scale_m = -1: must be >= 0 (0 = from $INSUNITS) and finite");
  o = DxfOptions();
  o.wall_layers = {"A-WALL", ""};
  EXPECT_EQ(o.Validate().message(),
            "wall_layers[1] = \"\": must be a non-empty layer name or pattern");
  o = DxfOptions();
  o.max_entities = 0;
  EXPECT_EQ(o.Validate().message(), "max_entities = 0: must be > 0");
}

TEST(IsDxfPathTest, ByExtension) {
  EXPECT_TRUE(IsDxfPath("a/plan.DXF"));
  EXPECT_TRUE(IsDxfPath("plan.dxf"));
  EXPECT_FALSE(IsDxfPath("plan.png"));
  EXPECT_FALSE(IsDxfPath("dxf"));
}

TEST(DxfHandWrittenTest, TwoRoomsAndAnOpening) {
  const std::string path = DataDxf("two_rooms.dxf");
  auto result = DxfToGraph(path, DxfOptions());
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  const graph::RegionGraph& g = result->graph;
  ASSERT_EQ(g.floors.size(), 1u);
  EXPECT_EQ(g.floors[0].id, "f0");
  EXPECT_EQ(g.floors[0].frame.kind, "dxf");
  EXPECT_EQ(g.floors[0].frame.file, path);
  EXPECT_EQ(g.floors[0].frame.unit_scale_m, 1.0);
  EXPECT_EQ(g.floors[0].frame.resolution_m, 0.0);
  EXPECT_EQ(g.floors[0].frame.sha256, core::Sha256Hex(*core::ReadFile(path)));
  ASSERT_EQ(g.regions.size(), 2u);
  const graph::Region& left = RegionById(g, "r1");
  const graph::Region& right = RegionById(g, "r2");
  EXPECT_NEAR(left.area_m2, 12.0, 1e-9);
  EXPECT_NEAR(right.area_m2, 12.0, 1e-9);
  EXPECT_EQ(left.name, "Kitchen");
  EXPECT_EQ(right.name, "r2");
  EXPECT_LT(left.task_point.x(), 4.0);
  EXPECT_GT(right.task_point.x(), 4.0);
  EXPECT_EQ(left.kind, graph::RegionKind::kRoom);
  ASSERT_EQ(g.portals.size(), 1u);
  const graph::Portal& d = g.portals[0];
  EXPECT_EQ(d.id, "d1");
  EXPECT_EQ(d.a, "r1");
  EXPECT_EQ(d.b, "r2");
  EXPECT_EQ(d.kind, graph::PortalKind::kOpening);  // a bare gap: no door symbol
  EXPECT_NEAR(d.width_m, 1.0, 1e-9);
  ExpectSegment(d, Vec2(4, 1), Vec2(4, 2), 1e-9);
  EXPECT_THAT(d.floors, ElementsAre("f0"));
  EXPECT_EQ(g.walls.size(), 6u);
  EXPECT_TRUE(result->warnings.empty());
  EXPECT_EQ(result->stats.entities, 7);
  ExpectValid(g);
}

// Two 4 x 4 m rooms side by side with a 1 m gap at y 1..2 in the wall x = 4, plus `extra`
// entities; converted from a file in `dir`.
core::Result<SketchResult> TwoRoomsWith(const TempDir& dir, const std::string& extra,
                                        const DxfOptions& o = {}) {
  const std::string path =
      dir.Write("plan.dxf", Entities(Line("A-WALL", 0, 0, 8, 0) + Line("A-WALL", 8, 0, 8, 4) +
                                     Line("A-WALL", 8, 4, 0, 4) + Line("A-WALL", 0, 4, 0, 0) +
                                     Line("A-WALL", 4, 0, 4, 1) + Line("A-WALL", 4, 2, 4, 4) +
                                     extra));
  return DxfToGraph(path, o);
}

TEST(DxfHandWrittenTest, DoorSymbolsMakeDoorsBareGapsOpenings) {
  // Entities placed by the cases below: nothing, a closed leaf across the gap, an open leaf
  // hinged at the lower jamb, a door-layer arc; and a leaf far from the gap (no door).
  const std::pair<std::string, graph::PortalKind> cases[] = {
      {"", graph::PortalKind::kOpening},
      {Line("A-DOOR", 4, 1, 4, 2), graph::PortalKind::kDoor},
      {Line("A-DOOR", 4, 1, 5, 1), graph::PortalKind::kDoor},
      {"0\nARC\n8\nDoors\n10\n4\n20\n1\n40\n1\n50\n0\n51\n90\n",
       graph::PortalKind::kDoor},
      {Line("A-DOOR", 6, 3, 7, 3), graph::PortalKind::kOpening},
  };
  const TempDir dir;
  for (const auto& [extra, kind] : cases) {
    auto r = TwoRoomsWith(dir, extra);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    ASSERT_EQ(r->graph.portals.size(), 1u) << extra;
    EXPECT_EQ(r->graph.portals[0].kind, kind) << extra;
    EXPECT_NEAR(r->graph.portals[0].width_m, 1.0, 1e-9);
  }
}

TEST(DxfHandWrittenTest, SameFileTwiceGivesTheSameGraph) {
  auto a = DxfToGraph(DataDxf("two_rooms.dxf"), DxfOptions());
  auto b = DxfToGraph(DataDxf("two_rooms.dxf"), DxfOptions());
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(core::DumpJson(graph::GraphToJson(a->graph)), core::DumpJson(graph::GraphToJson(b->graph)));
}

TEST_F(GeneratedDxf, CentreLineWallsWithNamesAndStairs) {
  const SketchResult r = Convert("centre_lines.dxf");
  const graph::RegionGraph& g = r.graph;
  ExpectThreeSpacePlan(g, 1.0, 1.9);
  if (g.regions.size() != 3) return;
  EXPECT_EQ(RegionById(g, "r1").kind, graph::RegionKind::kCorridor);
  EXPECT_EQ(RegionById(g, "r1").name, "r1");
  EXPECT_EQ(RegionById(g, "r2").name, "Office 1");
  EXPECT_EQ(RegionById(g, "r2").kind, graph::RegionKind::kRoom);
  EXPECT_NEAR(RegionById(g, "r2").area_m2, 20.0, 1e-9);
  EXPECT_EQ(RegionById(g, "r3").name, "Meeting Room");
  EXPECT_EQ(RegionById(g, "r3").kind, graph::RegionKind::kStairwell);
  EXPECT_TRUE(r.warnings.empty());
}

TEST_F(GeneratedDxf, WallSolidOutlines) {
  const SketchResult r = Convert("wall_solids.dxf");
  ExpectThreeSpacePlan(r.graph, 1.0, 1.9);
  if (r.graph.regions.size() != 3) return;
  // Inner faces of 0.2 m walls: A spans 0.1..4.9 x 0.1..3.9 (plus half door slots).
  EXPECT_NEAR(RegionById(r.graph, "r2").area_m2, 4.8 * 3.8, 0.2);
}

TEST_F(GeneratedDxf, WallLinePairsOpenAtTheJambs) {
  const SketchResult r = Convert("wall_lines.dxf");
  ExpectThreeSpacePlan(r.graph, 1.0, 1.9);
}

// Walls 0.2, 0.4 and 0.6 m thick (max_wall_thickness_m), drawn as closed outlines with end caps
// at the jambs and as two face lines open at the jambs: the portal runs jamb to jamb along the
// wall's centre line (x = 5 for A-B), on the shared boundary of the two rooms, which reach into
// their halves of the door slot; the graph validates (portal tolerance 0.15 m).
TEST_F(GeneratedDxf, ThickWallsGivePortalsOnTheSharedBoundary) {
  for (int cm : {20, 40, 60}) {
    for (const char* kind : {"wall_solids_", "wall_lines_"}) {
      const std::string name = kind + std::to_string(cm) + ".dxf";
      SCOPED_TRACE(name);
      const SketchResult r = Convert(name);
      ExpectThreeSpacePlan(r.graph, 1.0, 1.9);
      if (r.graph.regions.size() != 3) continue;
      const double h = 0.005 * cm;
      // Room A: 0+h..5-h x 0+h..4-h, plus half of the A-B slot (h x 0.9) and of the corridor
      // door slot (1.0 x h).
      EXPECT_NEAR(RegionById(r.graph, "r2").area_m2,
                  (5 - 2 * h) * (4 - 2 * h) + h * 0.9 + 1.0 * h, 1e-6);
      for (const graph::Portal& p : r.graph.portals) {
        if (p.a == "r2" && p.b == "r3") ExpectSegment(p, Vec2(5, 1), Vec2(5, 1.9), 1e-6);
      }
    }
  }
}

// Expected areas of curves.dxf (make_dxf.py); flattening with chords of at most 1 cm error loses
// at most 1 cm times the curve's length.
TEST_F(GeneratedDxf, SplinesEllipsesAndMirroredArcs) {
  const SketchResult r = Convert("curves.dxf");
  const graph::RegionGraph& g = r.graph;
  struct Expected {
    Vec2 inside;
    double area;
    double curve_length;
  };
  const Expected expected[] = {
      {{3, 4.5}, 30.0, 6.6},                  // Bezier top: 24 + 6
      {{20, 2}, 8 * kPi, 19.4},               // full ellipse
      {{30, 1}, 2.25 * kPi, 7.3},             // half ellipse above y = 0
      {{40, -1}, 2.25 * kPi, 7.3},            // mirrored (extrusion -z): below y = 0
      {{50, 1}, 2 * kPi, 6.3},                // ARC with extrusion -z: upper half
      {{50, -1}, 2 * kPi, 6.3},               // plain ARC after it: lower half
  };
  ASSERT_EQ(g.regions.size(), 7u);
  for (const Expected& e : expected) {
    const graph::Region* found = nullptr;
    for (const graph::Region& reg : g.regions) {
      if (core::PolygonContains(reg.polygon, e.inside)) found = &reg;
    }
    ASSERT_NE(found, nullptr) << e.inside.transpose();
    EXPECT_LE(found->area_m2, e.area + 1e-9) << e.inside.transpose();
    EXPECT_GE(found->area_m2, e.area - 0.01 * e.curve_length) << e.inside.transpose();
  }
  // The fit-point spline passes through its fit points: the room reaches y = 5 at x 63..67.
  const graph::Region* fit = nullptr;
  for (const graph::Region& reg : g.regions) {
    if (core::PolygonContains(reg.polygon, Vec2(65, 2))) fit = &reg;
  }
  ASSERT_NE(fit, nullptr);
  EXPECT_TRUE(core::PolygonContains(fit->polygon, Vec2(65, 4.95)));
  EXPECT_FALSE(core::PolygonContains(fit->polygon, Vec2(65, 5.3)));
  EXPECT_NEAR(core::PolygonBoundaryDistance(fit->polygon, Vec2(67, 5)), 0.0, 0.01);
  EXPECT_TRUE(r.warnings.empty());
}

TEST_F(GeneratedDxf, HatchesOnWallAndStairLayers) {
  const SketchResult r = Convert("hatches.dxf");
  ASSERT_EQ(r.graph.regions.size(), 1u);
  const graph::Region& room = r.graph.regions[0];
  EXPECT_NEAR(room.area_m2, 9.6 * 5.6, 1e-6);  // inside the hatched wall solid
  EXPECT_EQ(room.kind, graph::RegionKind::kStairwell);  // the hatch on Stairs
  ExpectValid(r.graph);
}

TEST_F(GeneratedDxf, HatchedWallSolidsCountOnce) {
  const SketchResult plain = Convert("wall_solids.dxf");
  const SketchResult hatched = Convert("hatched_walls.dxf");
  ExpectThreeSpacePlan(hatched.graph, 1.0, 1.9);
  ASSERT_EQ(plain.graph.regions.size(), hatched.graph.regions.size());
  for (size_t i = 0; i < plain.graph.regions.size(); ++i) {
    EXPECT_NEAR(plain.graph.regions[i].area_m2, hatched.graph.regions[i].area_m2, 1e-9);
  }
}

TEST_F(GeneratedDxf, DimensionsAreIgnored) {
  const SketchResult plain = Convert("centre_lines.dxf");
  const SketchResult dims = Convert("dimensions.dxf");
  ExpectThreeSpacePlan(dims.graph, 1.0, 1.9);
  ASSERT_EQ(plain.graph.regions.size(), dims.graph.regions.size());
  for (size_t i = 0; i < plain.graph.regions.size(); ++i) {
    EXPECT_EQ(plain.graph.regions[i].polygon.outer, dims.graph.regions[i].polygon.outer);
  }
  EXPECT_EQ(plain.graph.walls.size(), dims.graph.walls.size());
}

TEST_F(GeneratedDxf, RepeatedVerticesLeaveNoZeroLengthWalls) {
  const SketchResult r = Convert("duplicate_vertices.dxf");
  ASSERT_EQ(r.graph.regions.size(), 2u);
  EXPECT_NEAR(r.graph.regions[0].area_m2, 16.0, 1e-9);
  EXPECT_NEAR(r.graph.regions[1].area_m2, 9.0, 1e-9);
  ASSERT_EQ(r.graph.walls.size(), 2u);
  for (const graph::Wall& w : r.graph.walls) {
    EXPECT_EQ(w.points.size(), 5u);  // four corners and the closing point
    for (size_t i = 0; i + 1 < w.points.size(); ++i) {
      EXPECT_GT((w.points[i + 1] - w.points[i]).norm(), 1.0);
    }
  }
}

TEST_F(GeneratedDxf, PolylineBulgesBecomeArcs) {
  const SketchResult r = Convert("bulges.dxf");
  ASSERT_EQ(r.graph.regions.size(), 1u);
  // 24 m^2 plus a semicircle of radius 3; chords within 1 cm lose at most ~0.1 %.
  const double exact = 24.0 + 0.5 * kPi * 9.0;
  EXPECT_NEAR(r.graph.regions[0].area_m2, exact, 0.002 * exact);
  EXPECT_LT(r.graph.regions[0].area_m2, exact);  // chords cut inside the arc
  double top = 0.0;
  for (const Vec2& p : r.graph.regions[0].polygon.outer) top = std::max(top, p.y());
  EXPECT_NEAR(top, 7.0, 0.01);
}

TEST_F(GeneratedDxf, NestedInsertsWithScaleRotationAndMirroring) {
  const SketchResult r = Convert("nested_inserts.dxf");
  const graph::RegionGraph& g = r.graph;
  ASSERT_EQ(g.regions.size(), 4u);
  // Reading order: (10, 32) first (top), then the row y = 20: (10, 20), (34, 20), (40, 20).
  const Vec2 centres[] = {{10, 32}, {10, 20}, {34, 20}, {40, 20}};
  const double areas[] = {64, 64, 16, 16};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR((g.regions[i].task_point - centres[i]).norm(), 0.0, 0.05) << i;
    EXPECT_NEAR(g.regions[i].area_m2, areas[i], 1e-6) << i;
  }
  EXPECT_TRUE(g.portals.empty());
  EXPECT_EQ(r.stats.entities, 2 + 2 * (2 + 2));
}

TEST_F(GeneratedDxf, DoorSwingArcClosesAnOpeningAgainstAWall) {
  const SketchResult r = Convert("swing_arcs.dxf");
  // A-B and A-corridor carry swing arcs; B-corridor is a bare gap.
  ExpectThreeSpacePlan(r.graph, 3.0, 4.0, "dod");
}

TEST_F(GeneratedDxf, DoorBlocks) {
  const SketchResult r = Convert("door_blocks.dxf");
  ExpectThreeSpacePlan(r.graph, 3.0, 4.0, "ood");
}

TEST_F(GeneratedDxf, DoorBlockByNameOnAWallLayer) {
  const SketchResult r = Convert("door_block_on_wall.dxf");
  ExpectThreeSpacePlan(r.graph, 3.0, 4.0, "ood");
  // Without the block-name rule the swing arc on the wall layer is still a door swing by its
  // shape (a quarter arc of door radius), and the leaf a dangling wall line: the same plan.
  DxfOptions o;
  o.door_blocks = {};
  const SketchResult walls = Convert("door_block_on_wall.dxf", o);
  ExpectThreeSpacePlan(walls.graph, 3.0, 4.0, "ood");
}

TEST_F(GeneratedDxf, WithoutTheDoorSymbolTheRoomsMerge) {
  DxfOptions o;
  o.door_layers = {"NO-SUCH-LAYER"};
  const SketchResult r = Convert("swing_arcs.dxf", o);
  EXPECT_EQ(r.graph.regions.size(), 2u);
}

TEST_F(GeneratedDxf, MillimetreUnitsFromTheHeader) {
  const SketchResult r = Convert("units_mm.dxf");
  ExpectThreeSpacePlan(r.graph, 1.0, 1.9);
  if (r.graph.regions.size() != 3) return;
  EXPECT_NEAR(RegionById(r.graph, "r2").area_m2, 20.0, 1e-6);
  EXPECT_EQ(r.graph.floors[0].frame.unit_scale_m, 0.001);
  EXPECT_TRUE(r.warnings.empty());
}

TEST_F(GeneratedDxf, WrongUnitsHeaderGivesAWarningAndUnitsFixIt) {
  // Millimetre coordinates read as metres would be a 10 km building: the unit check reads them as
  // millimetres and says why.
  const SketchResult checked = Convert("wrong_units.dxf");
  ExpectThreeSpacePlan(checked.graph, 1.0, 1.9);
  EXPECT_EQ(checked.graph.floors[0].frame.unit_scale_m, 0.001);
  EXPECT_THAT(checked.warnings,
              ElementsAre("units: $INSUNITS = 6 (m) makes walls span 10000 x 6000 m: read as mm "
                          "instead (walls span 10.0 x 6.00 m); --units overrides"));
  // Without the check, 1000 m door gaps are no doors, so the plan is one 6e7 m^2 space, and
  // the areas give the header away.
  DxfOptions raw;
  raw.infer_units = false;
  const SketchResult wrong = Convert("wrong_units.dxf", raw);
  ASSERT_EQ(wrong.graph.regions.size(), 1u);
  EXPECT_NEAR(wrong.graph.regions[0].area_m2, 60.0e6, 1.0);
  EXPECT_THAT(wrong.warnings,
              ElementsAre("room areas look implausible: median 6e+07 m^2 at 1 m per drawing unit "
                          "($INSUNITS = 6); --units mm would make it 60 m^2"));
  DxfOptions o;
  o.unit_scale_m = 0.001;
  const SketchResult fixed = Convert("wrong_units.dxf", o);
  ExpectThreeSpacePlan(fixed.graph, 1.0, 1.9);
  EXPECT_TRUE(fixed.warnings.empty());
}

TEST_F(GeneratedDxf, ImplausibleAreasSuggestTheUnits) {
  // Centimetre coordinates, unitless header: the unit check reads centimetres.
  const SketchResult checked = Convert("units_cm_unitless.dxf");
  ExpectThreeSpacePlan(checked.graph, 1.0, 1.9);
  EXPECT_THAT(checked.warnings, ElementsAre("units: $INSUNITS = 0 (unitless): read as cm (walls "
                                            "span 10.0 x 6.00 m); --units overrides"));
  // Without the check: one 600000 m^2 space; centimetres make it 60 m^2.
  DxfOptions raw;
  raw.infer_units = false;
  const SketchResult cm = Convert("units_cm_unitless.dxf", raw);
  EXPECT_THAT(cm.warnings,
              ElementsAre("room areas look implausible: median 600000 m^2 at 1 m per drawing "
                          "unit ($INSUNITS = 0, unitless: metres); --units cm would make it 60 "
                          "m^2"));
  // A wrong --units is named as the source.
  DxfOptions o;
  o.unit_scale_m = 1.0;
  const SketchResult forced = Convert("units_mm.dxf", o);
  EXPECT_THAT(forced.warnings,
              ElementsAre("room areas look implausible: median 6e+07 m^2 at 1 m per drawing unit "
                          "(as set by --units); --units mm would make it 60 m^2"));
  // Plausible areas give no warning.
  o.unit_scale_m = 0.01;
  EXPECT_TRUE(Convert("units_cm_unitless.dxf", o).warnings.empty());
}

TEST_F(GeneratedDxf, Deterministic) {
  for (const char* name : {"centre_lines.dxf", "wall_solids.dxf", "door_blocks.dxf"}) {
    const SketchResult a = Convert(name);
    const SketchResult b = Convert(name);
    EXPECT_EQ(core::DumpJson(graph::GraphToJson(a.graph)), core::DumpJson(graph::GraphToJson(b.graph)))
        << name;
  }
}

// --- Bad input ------------------------------------------------------------------------------

std::string ErrorOf(const std::string& path, const DxfOptions& options = {}) {
  auto r = DxfToGraph(path, options);
  EXPECT_FALSE(r.ok());
  if (r.ok()) return "";
  EXPECT_EQ(r.status().code(), core::ErrorCode::kBadInput);
  return r.status().ToString();
}

TEST(DxfBadInputTest, MissingFile) {
  EXPECT_EQ(ErrorOf("/nonexistent/plan.dxf"),
            "/nonexistent/plan.dxf: cannot open: No such file or directory");
}

TEST(DxfBadInputTest, RandomBytes) {
  TempDir tmp;
  std::string bytes;
  uint32_t x = 12345;
  for (int i = 0; i < 4096; ++i) {
    x = x * 1664525u + 1013904223u;
    bytes.push_back(static_cast<char>(x >> 24));
  }
  bytes[0] = '\x01';
  const std::string path = tmp.Write("plan.dxf", bytes);
  EXPECT_EQ(ErrorOf(path), path + ": not a DXF file: it contains binary data (byte 0 is 0x01)");
}

TEST(DxfBadInputTest, PngRenamed) {
  TempDir tmp;
  const std::string path =
      tmp.Write("plan.dxf", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16));
  EXPECT_EQ(ErrorOf(path), path + ": not a DXF file: it is a PNG image");
}

TEST(DxfBadInputTest, TextThatIsNotDxf) {
  TempDir tmp;
  const std::string path = tmp.Write("plan.dxf", "hello\nworld\n");
  EXPECT_EQ(ErrorOf(path),
            path + ": not a DXF file: it does not start with group code 0 / SECTION");
  const std::string empty = tmp.Write("empty.dxf", "");
  EXPECT_EQ(ErrorOf(empty), empty + ": not a DXF file: it is empty");
  const std::string code = tmp.Write("code.dxf", "0\nSECTION\n2\nENTITIES\nLINE\n8\n");
  EXPECT_EQ(ErrorOf(code), code +
                               ":5: not a DXF file: expected a group code (an integer), found "
                               "\"LINE\"");
}

TEST(DxfBadInputTest, LeadingWhitespaceIsFine) {
  TempDir tmp;
  const std::string path = tmp.Write("plan.dxf", "\n  \n" + Entities(Square("A-WALL", 0, 0, 3)));
  auto r = DxfToGraph(path, DxfOptions());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->graph.regions.size(), 1u);
}

TEST(DxfBadInputTest, NoWallLayer) {
  TempDir tmp;
  const std::string path =
      tmp.Write("plan.dxf", Entities(Square("A-ANNO", 0, 0, 3) + Square("A-FURN", 5, 0, 3)));
  DxfOptions o;
  o.wall_layers = {"A-WALL*"};
  EXPECT_EQ(ErrorOf(path, o), path +
                                  ": no wall layer: layers are A-ANNO, A-FURN (wall layer "
                                  "patterns: A-WALL*; never walls by name (ignore_layers): "
                                  "A-ANNO, A-FURN; see --layers)");
}

// No layer matches the wall patterns: the layers of no other role (here "0"; A-ANNO is an
// ignored annotation layer) hold the walls, and a warning says so.
TEST(DxfBadInputTest, NoWallLayerFallsBackToLayersOfNoRole) {
  TempDir tmp;
  const std::string path =
      tmp.Write("plan.dxf", Entities(Square("A-ANNO", 0, 0, 3) + Square("0", 5, 0, 3)));
  auto r = DxfToGraph(path, DxfOptions());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->graph.regions.size(), 1u);
  EXPECT_THAT(r->warnings, ElementsAre("no layer matches wall_layers: walls taken from the layers "
                                       "of no other role: 0 (see --layers)",
                                       "units: no $INSUNITS: read as m (walls span 3.00 x 3.00 "
                                       "m); --units overrides"));
}

TEST(DxfBadInputTest, NanCoordinate) {
  TempDir tmp;
  const std::string body = Square("A-WALL", 0, 0, 3) +
                           "0\nLINE\n8\nA-WALL\n10\n1.0\n20\nnan\n11\n2.0\n21\n2.0\n";
  const std::string path = tmp.Write("plan.dxf", Entities(body));
  // Line 60 holds the value "nan" (after 4 section lines and the square's 4 x 12 lines).
  EXPECT_EQ(ErrorOf(path), path + ":60: LINE on layer A-WALL: coordinate (group code 20) is nan, "
                                  "not a finite number");
}

TEST(DxfBadInputTest, InfiniteAndHugeCoordinates) {
  TempDir tmp;
  const std::string inf = tmp.Write(
      "inf.dxf", Entities("0\nCIRCLE\n8\nWalls\n10\n1e999\n20\n0\n40\n1\n"));
  EXPECT_EQ(ErrorOf(inf), inf + ":10: CIRCLE on layer Walls: coordinate (group code 10) is "
                                "1e999, not a finite number");
  const std::string huge =
      tmp.Write("huge.dxf", Entities("0\nLINE\n8\nA-WALL\n10\n0\n20\n0\n11\n1e12\n21\n0\n"));
  EXPECT_EQ(ErrorOf(huge), huge + ":14: LINE on layer A-WALL: coordinate (group code 11) is 1e12, "
                                  "beyond the limit of 1e+07 drawing units (max_abs_coordinate)");
  const std::string garbage =
      tmp.Write("garbage.dxf", Entities("0\nLINE\n8\nA-WALL\n10\n1.5x\n20\n0\n11\n1\n21\n0\n"));
  EXPECT_EQ(ErrorOf(garbage), garbage + ":10: LINE on layer A-WALL: coordinate (group code 10) "
                                        "\"1.5x\" is not a number");
}

TEST(DxfBadInputTest, CoordinatesBeyondReachInMetresAfterTheUnit) {
  TempDir tmp;
  // Within max_abs_coordinate in drawing units, but $INSUNITS = 17 (gigametres) puts the room at
  // 8e9 m, where a double has no sub-metre precision left; the snap grid's cell index overflowed
  // there (found by tests/fuzz/sketch_fuzz).
  const std::string path = tmp.Write("plan.dxf", WithInsunits(17, Square("A-WALL", 8, 0, 3)));
  DxfOptions o;
  o.infer_units = false;  // the unit check would read it as metres
  EXPECT_EQ(ErrorOf(path, o), path +
                                  ": a point of a LINE on layer A-WALL at (8e+09, 0) m, beyond "
                                  "1e+08 m at 1e+09 m per drawing unit: is the unit right "
                                  "(--units)?");
}

TEST(DxfBadInputTest, NoEnclosedRegion) {
  TempDir tmp;
  const std::string path = tmp.Write(
      "plan.dxf", Entities(Line("A-WALL", 0, 0, 10, 0) + Line("A-WALL", 0, 0, 0, 10)));
  EXPECT_EQ(ErrorOf(path), path + ": no enclosed region: the walls form no closed room; are door "
                                  "gaps wider than 4 m (max_opening_width_m)?");
}

TEST(DxfBadInputTest, NoEnclosedRegionHintsAtUnits) {
  TempDir tmp;
  // A 5 x 5 room drawn in metres but labelled millimetres: 2.5e-5 m^2; metres make it 25 m^2.
  const std::string path = tmp.Write("plan.dxf", WithInsunits(4, Square("A-WALL", 0, 0, 5)));
  DxfOptions o;
  o.infer_units = false;  // the unit check would read it as metres (next test)
  EXPECT_EQ(ErrorOf(path, o), path +
                                  ": no enclosed region: the walls form no closed room; are door "
                                  "gaps wider than 4 m (max_opening_width_m)? (the walls span "
                                  "0.005 x 0.005 m at 0.001 m per drawing unit ($INSUNITS = 4); "
                                  "--units m would make it 5 x 5 m)");
  // Faces that survive but are tiny: 500 x 500 rooms in centimetres labelled millimetres are
  // 0.25 m^2.
  const std::string big = tmp.Write(
      "big.dxf", WithInsunits(4, Square("A-WALL", 0, 0, 500) + Square("A-WALL", 1000, 0, 500) +
                                     Square("A-WALL", 2000, 0, 500)));
  EXPECT_EQ(ErrorOf(big), big + ": no enclosed region: the walls form no closed room; are door "
                                "gaps wider than 4 m (max_opening_width_m)? (enclosed faces "
                                "look implausible: median 0.25 m^2 at 0.001 m per drawing unit "
                                "($INSUNITS = 4); --units cm would make it 25 m^2)");
}

// The unit check: a 5 x 5 room labelled millimetres spans 5 mm, no building; metres make it
// one, and the warning says which unit was read and why.
TEST(DxfUnitCheckTest, MislabelledPlanIsReadInThePlausibleUnit) {
  TempDir tmp;
  const std::string path = tmp.Write("plan.dxf", WithInsunits(4, Square("A-WALL", 0, 0, 5)));
  auto r = DxfToGraph(path, DxfOptions());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->graph.regions.size(), 1u);
  EXPECT_NEAR(r->graph.regions[0].area_m2, 25.0, 1e-9);
  EXPECT_EQ(r->graph.floors[0].frame.unit_scale_m, 1.0);
  EXPECT_THAT(r->warnings, ElementsAre("units: $INSUNITS = 4 (mm) makes walls span 0.01 x 0.01 m: "
                                       "read as m instead (walls span 5.00 x 5.00 m); --units "
                                       "overrides"));
}

TEST(DxfBadInputTest, TooManyEntities) {
  TempDir tmp;
  DxfOptions o;
  o.max_entities = 3;
  const std::string path = tmp.Write("plan.dxf", Entities(Square("A-WALL", 0, 0, 3)));
  EXPECT_EQ(ErrorOf(path, o), path + ": too many entities: more than 3 (max_entities)");
}

// Block B0 holds 10 inserts of B1, B1 10 of B2, ...: 10^6 lines from a small file.
TEST(DxfBadInputTest, BlockExplosion) {
  TempDir tmp;
  std::string blocks = "0\nSECTION\n2\nBLOCKS\n";
  for (int level = 0; level < 6; ++level) {
    blocks += "0\nBLOCK\n8\n0\n2\nB" + std::to_string(level) + "\n70\n0\n10\n0\n20\n0\n";
    for (int k = 0; k < 10; ++k) {
      if (level == 5) {
        blocks += Line("0", k, 0, k, 1);
      } else {
        blocks += "0\nINSERT\n8\n0\n2\nB" + std::to_string(level + 1) + "\n10\n" +
                  std::to_string(k) + "\n20\n0\n";
      }
    }
    blocks += "0\nENDBLK\n8\n0\n";
  }
  blocks += "0\nENDSEC\n";
  DxfOptions o;
  o.max_entities = 10000;
  const std::string path = tmp.Write(
      "plan.dxf", blocks + Entities("0\nINSERT\n8\nA-WALL\n2\nB0\n10\n0\n20\n0\n"));
  EXPECT_EQ(ErrorOf(path, o),
            path + ": too many entities: more than 10000 after block expansion (max_entities)");
}

TEST(DxfBadInputTest, RecursiveBlocks) {
  TempDir tmp;
  const std::string blocks =
      "0\nSECTION\n2\nBLOCKS\n"
      "0\nBLOCK\n8\n0\n2\nLOOP\n70\n0\n10\n0\n20\n0\n"
      "0\nINSERT\n8\n0\n2\nOTHER\n10\n1\n20\n0\n0\nENDBLK\n8\n0\n"
      "0\nBLOCK\n8\n0\n2\nOTHER\n70\n0\n10\n0\n20\n0\n"
      "0\nINSERT\n8\n0\n2\nloop\n10\n1\n20\n0\n0\nENDBLK\n8\n0\n0\nENDSEC\n";
  const std::string path = tmp.Write(
      "plan.dxf", blocks + Entities("0\nINSERT\n8\nA-WALL\n2\nLOOP\n10\n0\n20\n0\n"));
  EXPECT_EQ(ErrorOf(path),
            path + ": block \"loop\" inserts itself (recursive block definition)");
}

TEST(DxfBadInputTest, LwpolylineCountMismatch) {
  TempDir tmp;
  const std::string path = tmp.Write(
      "plan.dxf", Entities("0\nLWPOLYLINE\n8\nA-WALL\n90\n1000000000\n70\n1\n10\n0\n20\n0\n10\n1\n"
                           "20\n0\n"));
  EXPECT_EQ(ErrorOf(path), path + ":5: LWPOLYLINE on layer A-WALL: vertex count (group code 90) "
                                  "is 1000000000 but it has 2 vertices");
}

TEST(DxfBadInputTest, BadOptions) {
  DxfOptions o;
  o.min_door_width_m = -1;
  auto r = DxfToGraph(DataDxf("two_rooms.dxf"), o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().ToString(),
            "DXF options: min_door_width_m = -1: must be > 0 and finite");
}

}  // namespace
}  // namespace sketchnav::sketch
