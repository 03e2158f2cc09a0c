// RasterToGraph on small plans drawn with OpenCV: rooms, doors, frames, labels, clutter.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "sketchnav/fixtures/synth.hpp"
#include "sketchnav/graph/validate.hpp"
#include "sketchnav/sketch/sketch.hpp"

namespace sketchnav::sketch {
namespace {

using fixtures::QualityTestSet;
using fixtures::RenderCase;
using fixtures::SynthCase;
using fixtures::SynthCaseOutput;
using fixtures::WriteCasePlan;

namespace fs = std::filesystem;

constexpr double kRes = 0.05;  // m per pixel

class RasterGraphTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (std::string("sketchnav_raster_graph_") + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Save(const std::string& name, const cv::Mat& img) {
    const std::string p = (dir_ / name).string();
    EXPECT_TRUE(cv::imwrite(p, img));
    return p;
  }
  std::string WriteText(const std::string& name, const std::string& text) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }

  fs::path dir_;
};

// Two rooms of about 4.2 m x 4.6 m side by side (10 m x 6 m image, 0.05 m/px), walls `wall` px
// thick, joined by an 18 px (0.9 m) door in the middle wall at rows 50..67.
cv::Mat TwoRooms(int wall) {
  cv::Mat img(120, 200, CV_8U, cv::Scalar(255));
  cv::rectangle(img, cv::Rect(10, 10, 180, 100), cv::Scalar(0), cv::FILLED);
  cv::rectangle(img, cv::Rect(10 + wall, 10 + wall, 180 - 2 * wall, 100 - 2 * wall),
                cv::Scalar(255), cv::FILLED);
  cv::rectangle(img, cv::Rect(100 - wall / 2, 10, wall, 100), cv::Scalar(0), cv::FILLED);
  cv::rectangle(img, cv::Rect(100 - wall / 2, 50, wall, 18), cv::Scalar(255), cv::FILLED);
  return img;
}

// The region (index) whose polygon contains pixel (col, row)'s centre, or -1.
int RegionAtPixel(const SketchResult& r, int col, int row) {
  const core::Vec2 p = r.graph.floors[0].frame.PixelToMetres(col, row);
  for (size_t i = 0; i < r.graph.regions.size(); ++i) {
    if (core::PolygonContains(r.graph.regions[i].polygon, p)) return static_cast<int>(i);
  }
  return -1;
}

// Two regions r1, r2 joined by one 0.9 m portal of `kind`: a door where the plan shows a door
// symbol or is an occupancy grid, an opening where a drawing shows a bare gap.
void ExpectTwoRoomsJoined(const SketchResult& r, graph::PortalKind kind) {
  ASSERT_EQ(r.graph.regions.size(), 2u);
  ASSERT_EQ(r.graph.portals.size(), 1u);
  const graph::Portal& d = r.graph.portals[0];
  EXPECT_EQ(graph::ToString(d.kind), graph::ToString(kind));
  EXPECT_NEAR(d.width_m, 0.9, kRes);  // the clear opening, within one pixel
  EXPECT_EQ(d.a, "r1");
  EXPECT_EQ(d.b, "r2");
}

TEST_F(RasterGraphTest, TwoRoomsOneDoorInMetresWithYamlOrigin) {
  cv::Mat img = TwoRooms(4);
  Save("plan.pgm", img);
  const std::string yaml =
      WriteText("plan.yaml",
                "image: plan.pgm\nresolution: 0.05\norigin: [1.0, 2.0, 0.0]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  auto r = RasterToGraph(yaml, RasterOptions());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ExpectTwoRoomsJoined(*r, graph::PortalKind::kDoor);
  const graph::Floor& f = r->graph.floors[0];
  EXPECT_EQ(f.id, "f0");
  EXPECT_EQ(f.frame.kind, "raster");
  EXPECT_EQ(f.frame.width_px, 200);
  EXPECT_EQ(f.frame.height_px, 120);
  EXPECT_DOUBLE_EQ(f.frame.origin.x_m, 1.0);
  EXPECT_EQ(f.frame.sha256.size(), 64u);
  // The door is the gap at columns 98..101, rows 50..67: x = 1 + 100 * 0.05 = 6 m, y from
  // 2 + (120 - 68) * 0.05 = 4.6 m to 2 + (120 - 50) * 0.05 = 5.5 m. The segment lies where the
  // two regions meet inside the opening, within the graph's 0.15 m portal tolerance.
  const graph::Portal& d = r->graph.portals[0];
  const core::Vec2 mid = d.Midpoint();
  EXPECT_NEAR(mid.x(), 6.0, 0.2);
  EXPECT_NEAR(mid.y(), 5.05, 0.15);
  EXPECT_NEAR(std::min(d.p0.y(), d.p1.y()), 4.6, 0.15);
  EXPECT_NEAR(std::max(d.p0.y(), d.p1.y()), 5.5, 0.15);
  // r1 is the left room (reading order), its task point near the room centre.
  const graph::Region& left = r->graph.regions[0];
  EXPECT_NEAR(left.task_point.x(), 1.0 + 55 * kRes, 0.2);
  EXPECT_NEAR(left.task_point.y(), 2.0 + 60 * kRes, 0.2);
  // 84 x 92 px of free space; the outline runs along the pixel edges, so the area is that of the
  // pixels, plus at most the door channel (3 x 18 px) and one segmentation cell (2 px at the
  // default 0.1 m grid) beyond it, where the split between the rooms runs.
  EXPECT_GE(left.area_m2, 84 * 92 * kRes * kRes - 1e-9);
  EXPECT_LE(left.area_m2, (84 * 92 + (3 + 2) * 18) * kRes * kRes + 1e-9);
  // Labels: same size, the 1-based index of the region that contains the pixel.
  ASSERT_EQ(r->labels.width, 200);
  ASSERT_EQ(r->labels.height, 120);
  EXPECT_EQ(r->labels.at(50, 60), 1);
  EXPECT_EQ(r->labels.at(150, 60), 2);
  EXPECT_EQ(r->labels.at(5, 5), 0);    // outside
  EXPECT_EQ(r->labels.at(11, 60), 0);  // wall
  for (int row = 20; row < 100; row += 7) {
    for (int col = 20; col < 180; col += 7) {
      const int label = r->labels.at(col, row);
      if (label == 0) continue;
      EXPECT_EQ(RegionAtPixel(*r, col, row), label - 1) << col << "," << row;
    }
  }
}

TEST_F(RasterGraphTest, ThinAndThickWalls) {
  RasterOptions o;
  o.resolution_m = kRes;
  for (int wall : {1, 2, 6}) {
    auto r = RasterToGraph(Save("plan" + std::to_string(wall) + ".png", TwoRooms(wall)), o);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    SCOPED_TRACE("wall " + std::to_string(wall) + " px");
    ExpectTwoRoomsJoined(*r, graph::PortalKind::kOpening);
  }
}

TEST_F(RasterGraphTest, DoorArcNeitherSplitsNorMerges) {
  cv::Mat img = TwoRooms(4);
  // Leaf hinged at the upper jamb, opened into the left room, and its swing arc to the other jamb.
  cv::line(img, cv::Point(97, 50), cv::Point(79, 50), cv::Scalar(0), 1);
  cv::ellipse(img, cv::Point(97, 50), cv::Size(18, 18), 0, 90, 180, cv::Scalar(0), 1);
  RasterOptions o;
  o.resolution_m = kRes;
  auto r = RasterToGraph(Save("arc.png", img), o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ExpectTwoRoomsJoined(*r, graph::PortalKind::kDoor);
  // The quarter disc behind the leaf belongs to the left room.
  EXPECT_EQ(r->labels.at(90, 56), 1);
}

TEST_F(RasterGraphTest, FurnitureDoesNotSplitAndPillarIsAHole) {
  cv::Mat img = TwoRooms(4);
  // A 1.4 m x 0.6 m desk across the left room's middle, and a solid 0.4 m pillar in the right.
  cv::rectangle(img, cv::Rect(28, 54, 28, 12), cv::Scalar(0), cv::FILLED);
  cv::rectangle(img, cv::Rect(140, 50, 8, 8), cv::Scalar(0), cv::FILLED);
  RasterOptions o;
  o.resolution_m = kRes;
  auto r = RasterToGraph(Save("clutter.png", img), o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ExpectTwoRoomsJoined(*r, graph::PortalKind::kOpening);
  EXPECT_EQ(r->labels.at(40, 60), 1);   // under the desk: the room
  EXPECT_EQ(r->labels.at(143, 53), 0);  // the pillar: no region
  EXPECT_TRUE(r->graph.regions[0].polygon.holes.empty());
  ASSERT_EQ(r->graph.regions[1].polygon.holes.size(), 1u);
  const core::Vec2 pillar = r->graph.floors[0].frame.PixelToMetres(143.5, 53.5);
  EXPECT_FALSE(core::PolygonContains(r->graph.regions[1].polygon, pillar));
}

// Hatched walls (1 px faces with 1 px diagonal hatching between them) are walls of their full
// thickness: the thin door leaf and swing arc are dropped and the door stays open.
TEST_F(RasterGraphTest, HatchedWallsAreSolidSoDoorArcsDoNotSealDoors) {
  const cv::Mat wall = TwoRooms(6) == 0;
  cv::Mat img(wall.size(), CV_8U, cv::Scalar(255));
  for (int r = 1; r + 1 < img.rows; ++r) {
    for (int c = 1; c + 1 < img.cols; ++c) {
      if (!wall.at<uint8_t>(r, c)) continue;
      const bool face = !wall.at<uint8_t>(r - 1, c) || !wall.at<uint8_t>(r + 1, c) ||
                        !wall.at<uint8_t>(r, c - 1) || !wall.at<uint8_t>(r, c + 1);
      if (face || (r + c) % 3 == 0) img.at<uint8_t>(r, c) = 0;
    }
  }
  cv::line(img, cv::Point(96, 50), cv::Point(78, 50), cv::Scalar(0), 1);
  cv::ellipse(img, cv::Point(96, 50), cv::Size(18, 18), 0, 90, 180, cv::Scalar(0), 1);
  RasterOptions o;
  o.resolution_m = kRes;
  auto r = RasterToGraph(Save("hatched.png", img), o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ExpectTwoRoomsJoined(*r, graph::PortalKind::kDoor);
  EXPECT_EQ(r->labels.at(89, 57), 1);  // behind the leaf: the left room
  EXPECT_EQ(r->labels.at(99, 30), 0);  // inside the hatched middle wall: no region
}

// Stair treads (1 px lines 0.2 m apart over a 2.3 m x 1.6 m flight) are floor, not a solid
// block of wall: the room keeps the flight's area.
TEST_F(RasterGraphTest, StairTreadsAreFloorNotWall) {
  cv::Mat img = TwoRooms(4);
  for (int c = 16; c <= 62; c += 4) cv::line(img, cv::Point(c, 14), cv::Point(c, 46), cv::Scalar(0));
  RasterOptions o;
  o.resolution_m = kRes;
  auto r = RasterToGraph(Save("stairs.png", img), o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ExpectTwoRoomsJoined(*r, graph::PortalKind::kOpening);
  EXPECT_EQ(r->labels.at(30, 30), 1);  // between two treads
  // The left room's 84 x 92 free pixels less the tread lines (at most 12 x 33 px) are its area.
  EXPECT_GE(r->graph.regions[0].area_m2, (84 * 92 - 12 * 33) * kRes * kRes - 1e-9);
}

// A word written across a room, which closing the walls' gaps runs together into a bar longer
// than clutter, is a drawing: it neither splits the room nor becomes a hole.
TEST_F(RasterGraphTest, WordAcrossARoomIsNotAWall) {
  cv::Mat img = TwoRooms(4);
  const std::string word = "Meeting room";
  int baseline = 0;
  const double scale = 0.32;
  const cv::Size size = cv::getTextSize(word, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
  ASSERT_GT(size.width, 52);  // longer than max_clutter_size_m (2.5 m = 50 px)
  ASSERT_LT(size.width, 76);  // and inside the 84 px wide room
  cv::putText(img, word, cv::Point(56 - size.width / 2, 64), cv::FONT_HERSHEY_SIMPLEX, scale,
              cv::Scalar(0), 1, cv::LINE_8);
  RasterOptions o;
  o.resolution_m = kRes;
  auto r = RasterToGraph(Save("word.png", img), o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ExpectTwoRoomsJoined(*r, graph::PortalKind::kOpening);
  EXPECT_TRUE(r->graph.regions[0].polygon.holes.empty());
  EXPECT_EQ(r->labels.at(56, 60), 1);
}

// Portal kinds in drawings: a door where a swing arc, a leaf or a double door's two arcs mark
// the gap, on either side and about either jamb; an opening where the gap is bare, and where a
// thin wall leaves the jamb square to the gap (a leaf is as long as the gap and ends free).
TEST_F(RasterGraphTest, DrawnPortalIsADoorOnlyWithADoorSymbol) {
  RasterOptions o;
  o.resolution_m = kRes;
  struct Case {
    const char* name;
    int wall;
    void (*draw)(cv::Mat&);
    graph::PortalKind kind;
  };
  const Case cases[] = {
      {"bare gap", 4, [](cv::Mat&) {}, graph::PortalKind::kOpening},
      {"arc only, left, upper jamb", 4,
       [](cv::Mat& m) {
         cv::ellipse(m, cv::Point(97, 50), cv::Size(18, 18), 0, 90, 180, cv::Scalar(0), 1);
       },
       graph::PortalKind::kDoor},
      {"leaf only, right, lower jamb", 4,
       [](cv::Mat& m) { cv::line(m, cv::Point(102, 67), cv::Point(120, 67), cv::Scalar(0), 1); },
       graph::PortalKind::kDoor},
      {"leaf and arc, right, lower jamb", 4,
       [](cv::Mat& m) {
         cv::line(m, cv::Point(102, 67), cv::Point(120, 67), cv::Scalar(0), 1);
         cv::ellipse(m, cv::Point(102, 67), cv::Size(18, 18), 0, 270, 360, cv::Scalar(0), 1);
       },
       graph::PortalKind::kDoor},
      {"double door", 4,
       [](cv::Mat& m) {
         cv::ellipse(m, cv::Point(97, 50), cv::Size(9, 9), 0, 90, 180, cv::Scalar(0), 1);
         cv::ellipse(m, cv::Point(97, 67), cv::Size(9, 9), 0, 180, 270, cv::Scalar(0), 1);
       },
       graph::PortalKind::kDoor},
      {"thin wall square to the gap at its jamb", 1,
       [](cv::Mat& m) { cv::line(m, cv::Point(101, 68), cv::Point(160, 68), cv::Scalar(0), 1); },
       graph::PortalKind::kOpening},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    cv::Mat img = TwoRooms(c.wall);
    c.draw(img);
    auto r = RasterToGraph(Save("kind.png", img), o);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    ASSERT_GE(r->graph.portals.size(), 1u);
    EXPECT_EQ(graph::ToString(r->graph.portals[0].kind), graph::ToString(c.kind));
  }
}

// An occupancy grid shows no door symbols: a gap up to grid_door_max_width_m is a door, a wider
// one an opening.
TEST_F(RasterGraphTest, GridPortalKindFollowsWidth) {
  Save("plan.pgm", TwoRooms(4));
  const std::string yaml = WriteText(
      "plan.yaml", "image: plan.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                   "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  RasterOptions o;
  auto r = RasterToGraph(yaml, o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ExpectTwoRoomsJoined(*r, graph::PortalKind::kDoor);
  o.grid_door_max_width_m = 0.8;  // the gap is 0.9 m
  r = RasterToGraph(yaml, o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ExpectTwoRoomsJoined(*r, graph::PortalKind::kOpening);
}

TEST(RasterOptionsTest, GridDoorMaxWidthMustBePositive) {
  RasterOptions o;
  o.grid_door_max_width_m = 0.0;
  EXPECT_EQ(o.Validate().message(), "RasterOptions.grid_door_max_width_m = 0: must be > 0");
  o.grid_door_max_width_m = std::nan("");
  EXPECT_EQ(o.Validate().message(),
            "RasterOptions.grid_door_max_width_m = nan: must be a finite number");
}

// An occupancy grid (unknown 205 around, 10 m x 10 m at 0.05 m/px): a 5 m room with 2 px walls,
// a 0.3 m crack in its right wall, and beyond it a wedge of free space reaching into unknown,
// from the crack's 0.3 m to `fan_end_px` wide 3.4 m out (the laser's view through the crack);
// below the room, a 0.4 m x 4 m strip of free space that touches nothing (a bundle of rays);
// beside it a 1.2 m x 2.5 m patch and a 1.5 m x 4 m patch, both touching nothing.
cv::Mat RoomWithFan(int fan_end_px) {
  cv::Mat img(200, 200, CV_8U, cv::Scalar(205));
  cv::rectangle(img, cv::Rect(18, 18, 104, 104), cv::Scalar(0), cv::FILLED);
  cv::rectangle(img, cv::Rect(20, 20, 100, 100), cv::Scalar(254), cv::FILLED);
  cv::rectangle(img, cv::Rect(120, 67, 2, 6), cv::Scalar(254), cv::FILLED);
  const std::vector<cv::Point> wedge = {{122, 67},
                                        {190, 70 - fan_end_px / 2},
                                        {190, 70 + fan_end_px / 2},
                                        {122, 72}};
  cv::fillConvexPoly(img, wedge, cv::Scalar(254));
  cv::rectangle(img, cv::Rect(30, 150, 80, 8), cv::Scalar(254), cv::FILLED);
  cv::rectangle(img, cv::Rect(140, 125, 50, 24), cv::Scalar(254), cv::FILLED);
  cv::rectangle(img, cv::Rect(100, 165, 80, 30), cv::Scalar(254), cv::FILLED);
  return img;
}

TEST_F(RasterGraphTest, LaserFanStaysWithItsRoom) {
  const std::string yaml = WriteText(
      "fan.yaml", "image: fan.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                  "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  // A fan 1.5 m wide at its end: no portal crosses the crack, so it goes with the room; the
  // strip of rays (narrower than a door) and the smaller patch (under 2 m x 2 m), touching no
  // region, are no region; the larger patch is a space the map shows no way into.
  Save("fan.pgm", RoomWithFan(30));
  auto r = RasterToGraph(yaml, RasterOptions());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE(graph::ValidateGraph(r->graph).ok());
  ASSERT_EQ(r->graph.regions.size(), 2u);
  EXPECT_TRUE(r->graph.portals.empty());
  EXPECT_EQ(r->labels.at(70, 70), 1);    // the room
  EXPECT_EQ(r->labels.at(170, 70), 1);   // the fan
  EXPECT_EQ(r->labels.at(70, 153), 0);   // the strip
  EXPECT_EQ(r->labels.at(165, 137), 0);  // the smaller patch
  EXPECT_EQ(r->labels.at(140, 180), 2);  // the larger patch
  // Kept as segmented: the fan, the strip and the patches are regions of their own, unreachable.
  RasterOptions keep;
  keep.max_fan_width_m = 0.0;
  r = RasterToGraph(yaml, keep);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->graph.regions.size(), 5u);
  EXPECT_TRUE(r->graph.portals.empty());
  // A wedge 4 m wide at its end is wider than a fan: a space of its own that the map shows no
  // way into.
  Save("fan.pgm", RoomWithFan(80));
  r = RasterToGraph(yaml, RasterOptions());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->graph.regions.size(), 3u);
  EXPECT_TRUE(r->graph.portals.empty());
  EXPECT_NE(r->labels.at(70, 70), r->labels.at(170, 70));
}

TEST(RasterOptionsTest, MaxFanWidthMustBeNonNegative) {
  RasterOptions o;
  o.max_fan_width_m = -1.0;
  EXPECT_EQ(o.Validate().message(), "RasterOptions.max_fan_width_m = -1: must be >= 0");
  o.max_fan_width_m = std::nan("");
  EXPECT_EQ(o.Validate().message(), "RasterOptions.max_fan_width_m = nan: must be a finite number");
}

TEST_F(RasterGraphTest, WideOpeningIsNotADoor) {
  cv::Mat img = TwoRooms(4);
  cv::rectangle(img, cv::Rect(98, 14, 4, 70), cv::Scalar(255), cv::FILLED);  // 3.5 m gap
  RasterOptions o;
  o.resolution_m = kRes;
  auto r = RasterToGraph(Save("wide.png", img), o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->graph.regions.size(), 1u);
  EXPECT_TRUE(r->graph.portals.empty());
}

// A 2.6 m opening in the 4.6 m wall between the two rooms narrows the free space hardly at all,
// but it is a gap in a wall: both ends are wall ends with free space on both sides of the wall.
// Without the wall-gap rule (max_jamb_depth_m = 0) the rooms are one region.
TEST_F(RasterGraphTest, GapInAWallSeparatesRoomsThatBarelyNarrow) {
  cv::Mat img = TwoRooms(4);
  cv::rectangle(img, cv::Rect(98, 20, 4, 52), cv::Scalar(255), cv::FILLED);  // rows 20..71
  RasterOptions o;
  o.resolution_m = kRes;
  const std::string path = Save("gap.png", img);
  auto r = RasterToGraph(path, o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->graph.regions.size(), 2u);
  ASSERT_EQ(r->graph.portals.size(), 1u);
  EXPECT_EQ(graph::ToString(r->graph.portals[0].kind), std::string("opening"));
  EXPECT_NEAR(r->graph.portals[0].width_m, 2.6, 2 * kRes);
  o.max_jamb_depth_m = 0.0;
  r = RasterToGraph(path, o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->graph.regions.size(), 1u);
}

// A T of 1.4 m corridors with two offices off the stem, their 1.2 m doors nearly as wide as the
// corridor: each office is a region, and the corridor stays one region where the stem meets the
// bar (its mouth is a gap in the bar's wall, but the stem beyond it is no wider).
TEST_F(RasterGraphTest, OfficesSplitFromANarrowCorridorAndItsJunctionDoesNot) {
  cv::Mat img(260, 260, CV_8U, cv::Scalar(255));
  cv::rectangle(img, cv::Rect(10, 10, 240, 240), cv::Scalar(0), cv::FILLED);
  cv::rectangle(img, cv::Rect(14, 14, 232, 28), cv::Scalar(255), cv::FILLED);   // the bar
  cv::rectangle(img, cv::Rect(116, 42, 28, 204), cv::Scalar(255), cv::FILLED);  // the stem
  cv::rectangle(img, cv::Rect(30, 46, 82, 120), cv::Scalar(255), cv::FILLED);   // west office
  cv::rectangle(img, cv::Rect(148, 90, 82, 120), cv::Scalar(255), cv::FILLED);  // east office
  cv::rectangle(img, cv::Rect(112, 100, 4, 24), cv::Scalar(255), cv::FILLED);   // west door
  cv::rectangle(img, cv::Rect(144, 150, 4, 24), cv::Scalar(255), cv::FILLED);   // east door
  RasterOptions o;
  o.resolution_m = kRes;
  auto r = RasterToGraph(Save("tee.png", img), o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->graph.regions.size(), 3u);
  EXPECT_EQ(r->graph.portals.size(), 2u);
  const int corridor = RegionAtPixel(*r, 130, 28);
  EXPECT_GE(corridor, 0);
  EXPECT_EQ(RegionAtPixel(*r, 130, 200), corridor);
  EXPECT_NE(RegionAtPixel(*r, 70, 100), corridor);
  EXPECT_NE(RegionAtPixel(*r, 190, 150), corridor);
}

TEST_F(RasterGraphTest, Deterministic) {
  cv::Mat img = TwoRooms(3);
  cv::rectangle(img, cv::Rect(30, 30, 10, 20), cv::Scalar(0), cv::FILLED);
  cv::putText(img, "Lab 2", cv::Point(120, 40), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0), 1);
  RasterOptions o;
  o.resolution_m = kRes;
  const std::string path = Save("det.png", img);
  auto a = RasterToGraph(path, o);
  auto b = RasterToGraph(path, o);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->labels.pixels, b->labels.pixels);
  ASSERT_EQ(a->graph.regions.size(), b->graph.regions.size());
  for (size_t i = 0; i < a->graph.regions.size(); ++i) {
    EXPECT_EQ(a->graph.regions[i].id, b->graph.regions[i].id);
    EXPECT_EQ(a->graph.regions[i].polygon.outer, b->graph.regions[i].polygon.outer);
    EXPECT_EQ(a->graph.regions[i].task_point, b->graph.regions[i].task_point);
  }
  ASSERT_EQ(a->graph.portals.size(), b->graph.portals.size());
  for (size_t i = 0; i < a->graph.portals.size(); ++i) {
    EXPECT_EQ(a->graph.portals[i].p0, b->graph.portals[i].p0);
    EXPECT_EQ(a->graph.portals[i].width_m, b->graph.portals[i].width_m);
  }
  EXPECT_EQ(a->graph.walls.size(), b->graph.walls.size());
}

// A single room's polygon runs along pixel edges: it covers exactly its labelled pixels, so its
// area is the pixel count times the pixel area and its box spans the free pixels' outer edges.
TEST_F(RasterGraphTest, PolygonFollowsPixelEdges) {
  cv::Mat img(100, 120, CV_8U, cv::Scalar(255));
  cv::rectangle(img, cv::Rect(10, 10, 100, 80), cv::Scalar(0), cv::FILLED);
  cv::rectangle(img, cv::Rect(13, 13, 94, 74), cv::Scalar(255), cv::FILLED);  // 94 x 74 free px
  RasterOptions o;
  o.resolution_m = kRes;
  auto r = RasterToGraph(Save("room.png", img), o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->graph.regions.size(), 1u);
  const graph::Region& g = r->graph.regions[0];
  EXPECT_NEAR(g.area_m2, 94 * 74 * kRes * kRes, 1e-9);
  const core::Box2 box = core::BoundingBox(g.polygon.outer);
  const graph::SourceFrame& f = r->graph.floors[0].frame;
  EXPECT_NEAR(box.min.x(), f.PixelToMetres(12.5, 0).x(), 1e-9);
  EXPECT_NEAR(box.max.x(), f.PixelToMetres(106.5, 0).x(), 1e-9);
  EXPECT_NEAR(box.max.y(), f.PixelToMetres(0, 12.5).y(), 1e-9);
  EXPECT_NEAR(box.min.y(), f.PixelToMetres(0, 86.5).y(), 1e-9);
  int64_t labelled = 0;
  for (uint16_t v : r->labels.pixels) labelled += v == 1;
  EXPECT_EQ(labelled, 94 * 74);
}

// Two free areas touching only at a pixel corner inside one region give a simple polygon.
TEST_F(RasterGraphTest, DiagonalContactStillGivesAValidPolygon) {
  cv::Mat img = TwoRooms(3);
  // A wall stub whose end leaves free pixels touching diagonally.
  cv::rectangle(img, cv::Rect(40, 13, 1, 30), cv::Scalar(0), cv::FILLED);
  cv::rectangle(img, cv::Rect(41, 43, 1, 1), cv::Scalar(0), cv::FILLED);
  cv::rectangle(img, cv::Rect(39, 44, 1, 1), cv::Scalar(0), cv::FILLED);
  RasterOptions o;
  o.resolution_m = kRes;
  o.simplify_tolerance_m = 0.0;  // the exact pixel outline
  auto r = RasterToGraph(Save("diag.png", img), o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const graph::ValidationReport rep = graph::ValidateGraph(r->graph);
  EXPECT_TRUE(rep.ok()) << (rep.errors.empty() ? "" : rep.errors[0]);
}

// Every graph made from the labelled synthetic set passes graph validation (simple CCW polygons,
// holes inside, no overlaps, portals on both regions' boundaries, task points inside).
TEST_F(RasterGraphTest, SyntheticSetGraphsAreValid) {
  for (const SynthCase& c : QualityTestSet()) {
    SCOPED_TRACE(c.name);
    const SynthCaseOutput gen = RenderCase(c);
    const core::Result<std::string> path = WriteCasePlan(c, gen.render, dir_.string());
    ASSERT_TRUE(path.ok()) << path.status().ToString();
    RasterOptions o;
    if (!c.slam) o.resolution_m = c.resolution_m;
    const core::Result<SketchResult> r = RasterToGraph(*path, o);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    const graph::ValidationReport rep = graph::ValidateGraph(r->graph);
    EXPECT_TRUE(rep.ok()) << (rep.errors.empty() ? "" : rep.errors[0]);
    // Labels are 1-based indices into the regions.
    for (uint16_t v : r->labels.pixels) ASSERT_LE(v, r->graph.regions.size());
  }
}

}  // namespace
}  // namespace sketchnav::sketch
