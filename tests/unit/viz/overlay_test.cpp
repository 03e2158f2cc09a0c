#include "sketchnav/viz/overlay.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "unit/graph/test_graphs.hpp"

namespace sketchnav::viz {
namespace {

using graph::testing::MakeFloor;
using graph::testing::MakeRegion;
using graph::testing::Rect;

graph::RegionGraph OneRoom() {
  graph::RegionGraph g;
  g.floors.push_back(MakeFloor("f0"));
  g.regions.push_back(MakeRegion("r1", "f0", {Rect(0, 0, 4, 4), {}}));
  return g;
}

cv::Mat Decode(const std::string& png) {
  const std::vector<uchar> bytes(png.begin(), png.end());
  return cv::imdecode(bytes, cv::IMREAD_COLOR);
}

TEST(OverlayTest, DefaultOptionsAreValid) { EXPECT_TRUE(OverlayOptions().Validate().ok()); }

TEST(OverlayTest, BadOptionsAreNamed) {
  OverlayOptions o;
  o.point_radius_px = 21;
  EXPECT_EQ(o.Validate().message(), "point_radius_px = 21: must be in [0, 20]");
  o = OverlayOptions();
  o.render.pixels_per_metre = 0;
  EXPECT_EQ(o.Validate().message(), "pixels_per_metre = 0: must be in (0, 10000]");
}

TEST(OverlayTest, InliersAndOutliersInTheirColours) {
  OverlayOptions o;
  o.render.pixels_per_metre = 10.0;
  o.render.margin_px = 5;
  o.render.draw_names = false;
  o.point_radius_px = 0;
  // (2, 2) -> pixel (25, 25); (1, 1) -> (15, 35); (100, 100) is outside the picture.
  const core::Result<std::string> png =
      RenderAlignmentOverlayPng(OneRoom(), {{2, 2}, {1, 1}, {100, 100}}, {true, false, false}, o);
  ASSERT_TRUE(png.ok()) << png.status().ToString();
  const cv::Mat img = Decode(png.value());
  ASSERT_EQ(img.cols, 51);
  ASSERT_EQ(img.rows, 51);
  EXPECT_EQ(img.at<cv::Vec3b>(25, 25), cv::Vec3b(0x41, 0x96, 0x1a));  // BGR of 0x1a9641
  EXPECT_EQ(img.at<cv::Vec3b>(35, 15), cv::Vec3b(0x1c, 0x19, 0xd7));  // BGR of 0xd7191c
  // Same input, same bytes.
  EXPECT_EQ(RenderAlignmentOverlayPng(OneRoom(), {{2, 2}, {1, 1}, {100, 100}},
                                      {true, false, false}, o)
                .value(),
            png.value());
}

TEST(OverlayTest, UnknownFloorIsRenderersError) {
  OverlayOptions o;
  o.render.floor = "f7";
  EXPECT_EQ(RenderAlignmentOverlayPng(OneRoom(), {}, {}, o).status().message(),
            "floor \"f7\" does not exist; floors are f0");
}

}  // namespace
}  // namespace sketchnav::viz
