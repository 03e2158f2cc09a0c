// Text helpers of the DXF reader (private header lib/sketch/src/dxf_read.hpp) and LoadLayerRoles.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "../../../lib/sketch/src/dxf_read.hpp"
#include "sketchnav/sketch/dxf_layers.hpp"

namespace sketchnav::sketch {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;

TEST(StripMTextTest, FormattingCodes) {
  EXPECT_EQ(dxf::StripMText("{\\fArial|b1|i0;Meeting}\\PRoom"), "Meeting Room");
  EXPECT_EQ(dxf::StripMText("\\H2.5x;Lab\\~2.14"), "Lab 2.14");
  EXPECT_EQ(dxf::StripMText("\\A1;{\\C1;red} \\Lunder\\l"), "red under");
  EXPECT_EQ(dxf::StripMText("Area 12 m\\U+00B2"), "Area 12 m\xC2\xB2");
  EXPECT_EQ(dxf::StripMText("\\S1^2; in"), "1/2 in");
  EXPECT_EQ(dxf::StripMText("a\\\\b \\{c\\}"), "a\\b {c}");
  EXPECT_EQ(dxf::StripMText("  \\P\\P  "), "");
}

TEST(StripTextTest, ControlCodes) {
  EXPECT_EQ(dxf::StripText("%%c50"), "\xC3\x98" "50");
  EXPECT_EQ(dxf::StripText("%%uLab%%u  1 "), "Lab 1");
  EXPECT_EQ(dxf::StripText("20%%d"), "20\xC2\xB0");
}

TEST(ToUtf8Test, Latin1IsReencoded) {
  EXPECT_EQ(dxf::ToUtf8("B\xFCro"), "B\xC3\xBCro");
  EXPECT_EQ(dxf::ToUtf8("B\xC3\xBCro"), "B\xC3\xBCro");
  EXPECT_EQ(dxf::ToUtf8("end\xC3"), "end\xC3\x83");
}

// A clamped cubic B-spline with one knot span is the Bezier curve of its control points.
TEST(FlattenBSplineTest, BezierKnownPoints) {
  const std::vector<core::Vec2> control = {{6, 4}, {4, 6}, {2, 6}, {0, 4}};
  const auto pts = dxf::FlattenBSpline(3, {0, 0, 0, 0, 1, 1, 1, 1}, control, {}, 0.001);
  ASSERT_GE(pts.size(), 8u);
  EXPECT_NEAR((pts.front() - core::Vec2(6, 4)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((pts.back() - core::Vec2(0, 4)).norm(), 0.0, 1e-12);
  for (const core::Vec2& p : pts) {
    // x = 6 - 6t, y = 4 + 6t - 6t^2: every point lies on the curve.
    const double t = (6.0 - p.x()) / 6.0;
    EXPECT_NEAR(p.y(), 4 + 6 * t - 6 * t * t, 1e-9);
  }
  // Chord error: the curve's midpoint (3, 5.5) is within the tolerance of the polyline.
  double best = 1e9;
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    best = std::min(best, core::PointSegmentDistance(core::Vec2(3, 5.5), pts[i], pts[i + 1]));
  }
  EXPECT_LE(best, 0.001);
}

// The rational quadratic with weights 1, sqrt(2)/2, 1 is an exact quarter circle.
TEST(FlattenBSplineTest, RationalQuarterCircle) {
  const std::vector<core::Vec2> control = {{1, 0}, {1, 1}, {0, 1}};
  const double w = std::sqrt(0.5);
  const auto pts = dxf::FlattenBSpline(2, {0, 0, 0, 1, 1, 1}, control, {1, w, 1}, 0.0005);
  ASSERT_GE(pts.size(), 8u);
  for (const core::Vec2& p : pts) EXPECT_NEAR(p.norm(), 1.0, 1e-12);
  // Without weights it is a parabola: its midpoint lies at (0.75, 0.75), inside the circle.
  const auto plain = dxf::FlattenBSpline(2, {0, 0, 0, 1, 1, 1}, control, {}, 0.0005);
  double max_r = 0.0;
  for (const core::Vec2& p : plain) max_r = std::max(max_r, p.norm());
  EXPECT_NEAR(max_r, std::sqrt(1.125), 1e-12);  // (0.75, 0.75), at t = 0.5
}

// Bad knot vectors (wrong count, decreasing) fall back to clamped uniform knots; a degree above
// the number of control points allows is lowered.
TEST(FlattenBSplineTest, BadKnotsAndDegree) {
  const std::vector<core::Vec2> control = {{0, 0}, {1, 1}, {2, 0}};
  const auto good = dxf::FlattenBSpline(2, {0, 0, 0, 1, 1, 1}, control, {}, 0.001);
  EXPECT_EQ(dxf::FlattenBSpline(2, {0, 1}, control, {}, 0.001), good);
  EXPECT_EQ(dxf::FlattenBSpline(2, {0, 0, 0, 1, 0.5, 1}, control, {}, 0.001), good);
  EXPECT_EQ(dxf::FlattenBSpline(7, {}, control, {}, 0.001), good);
  // Degree 1: the control polygon itself.
  const auto lin = dxf::FlattenBSpline(1, {0, 0, 0.5, 1, 1}, control, {}, 0.001);
  EXPECT_EQ(lin.front(), control[0]);
  EXPECT_EQ(lin.back(), control[2]);
  for (const core::Vec2& p : lin) EXPECT_NEAR(p.y(), 1.0 - std::fabs(p.x() - 1.0), 1e-12);
  // Non-positive weights are ignored.
  EXPECT_EQ(dxf::FlattenBSpline(2, {0, 0, 0, 1, 1, 1}, control, {1, 0, 1}, 0.001), good);
}

TEST(FlattenFitPointsTest, PassesThroughEveryFitPoint) {
  const std::vector<core::Vec2> fit = {{0, 0}, {1, 1}, {3, 1}, {4, 0}};
  const auto pts = dxf::FlattenFitPoints(fit);
  ASSERT_EQ(pts.size(), 1u + 3u * 8u);
  for (size_t i = 0; i < fit.size(); ++i) EXPECT_EQ(pts[8 * i], fit[i]) << i;
  EXPECT_EQ(dxf::FlattenFitPoints({{0, 0}, {1, 0}}).size(), 2u);
}

TEST(InsunitsTest, CommonCodes) {
  EXPECT_EQ(dxf::InsunitsToMetres(1), 0.0254);
  EXPECT_EQ(dxf::InsunitsToMetres(2), 0.3048);
  EXPECT_EQ(dxf::InsunitsToMetres(4), 0.001);
  EXPECT_EQ(dxf::InsunitsToMetres(5), 0.01);
  EXPECT_EQ(dxf::InsunitsToMetres(6), 1.0);
  EXPECT_EQ(dxf::InsunitsToMetres(0), 0.0);
  EXPECT_EQ(dxf::InsunitsToMetres(99), 0.0);
}

TEST(LayerGlobTest, CaseInsensitiveWildcards) {
  EXPECT_TRUE(LayerGlobMatch("A-WALL*", "a-wall-ext"));
  EXPECT_TRUE(LayerGlobMatch("*WALLS*", "Walls"));
  EXPECT_TRUE(LayerGlobMatch("WALL?", "wall1"));
  EXPECT_FALSE(LayerGlobMatch("WALL?", "wall"));
  EXPECT_FALSE(LayerGlobMatch("A-WALL", "A-WALL-EXT"));
  EXPECT_TRUE(LayerGlobMatch("*", ""));
  EXPECT_TRUE(LayerGlobMatch("a*b*c", "aXXbYYc"));
  EXPECT_FALSE(LayerGlobMatch("a*b*c", "aXXbYY"));
  EXPECT_TRUE(LayerMatchesAny({"X", "Doors"}, "DOORS"));
  EXPECT_FALSE(LayerMatchesAny({}, "DOORS"));
}

// Latin-1 letters in UTF-8 fold like ASCII ones: German and French layer names match either case.
TEST(LayerGlobTest, Latin1LettersFoldCase) {
  EXPECT_TRUE(LayerGlobMatch("*WÄNDE*", "Wände"));
  EXPECT_TRUE(LayerGlobMatch("*wände*", "AUSSENWÄNDE"));
  EXPECT_TRUE(LayerGlobMatch("*FENÊTRE*", "fenêtres"));
  EXPECT_FALSE(LayerGlobMatch("*WÄNDE*", "Wande"));
}

// The default roles of layers as architects name them, by what the pipeline keeps out of walls.
TEST(LayerGlobTest, DefaultRolesKeepFurnitureOutOfWalls) {
  const DxfOptions o;
  for (const char* furniture :
       {"A-FURN", "Möbel", "MOBILIER-CHAISES", "Einrichtung", "Stühle", "A-ANNO-DIMS", "Bemaßung",
        "A-WALL-PATT", "Schraffur", "P-SANR-FIXT", "WC-Details", "Achsen", "Wandschrank"}) {
    EXPECT_TRUE(LayerMatchesAny(o.ignore_layers, furniture)) << furniture;
  }
  for (const char* wall : {"A-WALL", "Wände", "MURS", "Wand", "Innenwand"}) {
    EXPECT_TRUE(LayerMatchesAny(o.wall_layers, wall)) << wall;
    EXPECT_FALSE(LayerMatchesAny(o.ignore_layers, wall)) << wall;
  }
  for (const char* room : {"Offices", "Meeting rooms", "Rooms", "Raum", "Räume", "Space", "A-AREA",
                           "RAUMPOLYGON", "ROOM-NUMBERS"}) {
    EXPECT_TRUE(LayerMatchesAny(o.room_layers, room)) << room;
  }
  for (const char* door : {"Türen", "TUER", "PORTES", "doors_marker"}) {
    EXPECT_TRUE(LayerMatchesAny(o.door_layers, door)) << door;
  }
}

class LayerRolesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path("/tmp") / ("sketchnav_dxf_roles_" + std::to_string(::getpid()) + "_" +
                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& text) {
    const std::string path = (dir_ / "roles.yaml").string();
    std::ofstream(path) << text;
    return path;
  }
  fs::path dir_;
};

TEST_F(LayerRolesTest, ReplacesListedRolesOnly) {
  const std::string path = Write("walls: [A-WALL, \"WALL*\"]\ndoors: []\ntexts: [A-ANNO-RMNM]\n");
  auto r = LoadLayerRoles(path, DxfOptions());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_THAT(r->wall_layers, ElementsAre("A-WALL", "WALL*"));
  EXPECT_TRUE(r->door_layers.empty());
  EXPECT_THAT(r->text_layers, ElementsAre("A-ANNO-RMNM"));
  EXPECT_EQ(r->stair_layers, DxfOptions().stair_layers);
  EXPECT_EQ(r->window_layers, DxfOptions().window_layers);
}

TEST_F(LayerRolesTest, AllKeys) {
  const std::string path = Write(
      "walls: [W]\ndoors: [D]\nwindows: [G]\nstairs: [S]\nelevators: [E]\ntexts: [T]\n"
      "door_blocks: [B*]\n");
  auto r = LoadLayerRoles(path, DxfOptions());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_THAT(r->elevator_layers, ElementsAre("E"));
  EXPECT_THAT(r->door_blocks, ElementsAre("B*"));
  EXPECT_THAT(r->window_layers, ElementsAre("G"));
}

TEST_F(LayerRolesTest, Errors) {
  std::string path = Write("walls: [A-WALL]\nwals: [X]\n");
  EXPECT_EQ(LoadLayerRoles(path, DxfOptions()).status().ToString(),
            path +
                ": wals: unknown key (known keys: walls, doors, windows, stairs, elevators, "
                "texts, rooms, ignore, door_blocks)");
  path = Write("walls: A-WALL\n");
  EXPECT_EQ(LoadLayerRoles(path, DxfOptions()).status().ToString(),
            path + ":1: walls: expected a list of layer patterns, e.g. walls: [A-WALL, \"WALL*\"]");
  path = Write("doors:\n  - A-DOOR\n  - [x]\n");
  EXPECT_EQ(LoadLayerRoles(path, DxfOptions()).status().ToString(),
            path + ":2: doors[1]: expected a layer name or pattern");
  path = Write("- walls\n");
  EXPECT_EQ(LoadLayerRoles(path, DxfOptions()).status().ToString(),
            path + ": document: expected a map of keys");
  EXPECT_FALSE(LoadLayerRoles("/nonexistent/roles.yaml", DxfOptions()).ok());
}

}  // namespace
}  // namespace sketchnav::sketch
