// Text helpers of the DXF reader (private header lib/sketch/src/dxf_read.hpp) and LoadLayerRoles.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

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
      "walls: [W]\ndoors: [D]\nwindows: [G]\nstairs: [S]\nelevators: [E]\ntexts: [T]\n");
  auto r = LoadLayerRoles(path, DxfOptions());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_THAT(r->elevator_layers, ElementsAre("E"));
  EXPECT_THAT(r->window_layers, ElementsAre("G"));
}

TEST_F(LayerRolesTest, Errors) {
  std::string path = Write("walls: [A-WALL]\nwals: [X]\n");
  EXPECT_EQ(LoadLayerRoles(path, DxfOptions()).status().ToString(),
            path + ": wals: unknown key (known keys: walls, doors, windows, stairs, elevators, "
                   "texts)");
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
