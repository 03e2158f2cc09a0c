#include "sketchnav/viz/render.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <set>

#include "common/temp_dir.hpp"
#include "../graph/test_graphs.hpp"
#include "sketchnav/core/file_io.hpp"

namespace sketchnav::viz {
namespace {

using graph::testing::MakeFloor;
using graph::testing::MakeRegion;
using graph::testing::Rect;
using sketchnav::testing::TempDir;
using graph::testing::TwoByTwo;

cv::Mat Decode(const std::string& png) {
  const std::vector<uchar> buf(png.begin(), png.end());
  return cv::imdecode(buf, cv::IMREAD_COLOR);
}

cv::Vec3b BgrOf(uint32_t rgb) {
  return {static_cast<uchar>(rgb & 0xff), static_cast<uchar>((rgb >> 8) & 0xff),
          static_cast<uchar>((rgb >> 16) & 0xff)};
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(RenderOptionsTest, DefaultOptionsAreValid) { EXPECT_TRUE(RenderOptions().Validate().ok()); }

TEST(RenderOptionsTest, BadValuesAreNamed) {
  RenderOptions o;
  o.pixels_per_metre = 0;
  EXPECT_EQ(o.Validate().message(), "pixels_per_metre = 0: must be in (0, 10000]");
  o = {};
  o.margin_px = -1;
  EXPECT_EQ(o.Validate().message(), "margin_px = -1: must be in [0, 10000]");
}

TEST(RegionColourTest, DistinctAndDeterministic) {
  std::set<uint32_t> colours;
  for (size_t i = 0; i < 64; ++i) colours.insert(RegionColour(i));
  EXPECT_EQ(colours.size(), 64u);
  EXPECT_EQ(RegionColour(5), RegionColour(5));
  EXPECT_NE(RegionColour(0), 0xffffffu);
}

TEST(RenderGraphPngTest, DecodesToTheExpectedSizeAndColours) {
  graph::RegionGraph g = TwoByTwo();
  g.regions[3].polygon.holes.push_back({{5.5, 1.5}, {5.5, 2.5}, {6.5, 2.5}, {6.5, 1.5}});
  const core::Result<std::string> png = RenderGraphPng(g, RenderOptions{});
  ASSERT_TRUE(png.ok()) << png.status().ToString();
  const cv::Mat img = Decode(png.value());
  ASSERT_FALSE(img.empty());
  // 8 m x 8 m at 40 px/m, 20 px margins, plus the closing pixel.
  EXPECT_EQ(img.cols, 361);
  EXPECT_EQ(img.rows, 361);
  // (0.5, 7.5) m is inside r1, near its top-left corner: pixel (40, 40); y is flipped.
  EXPECT_EQ(img.at<cv::Vec3b>(40, 40), BgrOf(RegionColour(0)));
  EXPECT_EQ(img.at<cv::Vec3b>(320, 320), BgrOf(RegionColour(3)));  // (7.5, 0.5) m in r4
  RenderOptions bare;
  bare.draw_names = false;  // r4's label sits on the pillar
  bare.draw_portal_widths = false;
  const cv::Mat plain = Decode(RenderGraphPng(g, bare).value());
  EXPECT_EQ(plain.at<cv::Vec3b>(20 + 6 * 40 - 5, 20 + 6 * 40 + 5), cv::Vec3b(255, 255, 255))
      << "inside the pillar";
  EXPECT_EQ(plain.at<cv::Vec3b>(20 + 6 * 40 - 5, 20 + 5 * 40 - 5), BgrOf(RegionColour(3)));
  EXPECT_EQ(img.at<cv::Vec3b>(5, 5), cv::Vec3b(255, 255, 255)) << "margin";
  EXPECT_EQ(RenderGraphPng(g, RenderOptions{}).value(), png.value()) << "deterministic";
}

TEST(RenderGraphPngTest, ScaleAndFloorChooseThePicture) {
  graph::RegionGraph g = TwoByTwo();
  g.floors.push_back(MakeFloor("f1", 3.0));
  g.regions.push_back(MakeRegion("r5", "f1", {Rect(0, 0, 2, 1), {}}, graph::RegionKind::kStairwell));
  RenderOptions o;
  o.floor = "f1";
  o.pixels_per_metre = 100;
  o.margin_px = 0;
  const cv::Mat img = Decode(RenderGraphPng(g, o).value());
  EXPECT_EQ(img.cols, 201);
  EXPECT_EQ(img.rows, 101);
}

TEST(RenderGraphPngTest, Errors) {
  const graph::RegionGraph g = TwoByTwo();
  RenderOptions o;
  o.floor = "attic";
  EXPECT_EQ(RenderGraphPng(g, o).status().message(), "floor \"attic\" does not exist; floors are f0");
  o = {};
  o.pixels_per_metre = 5000;
  EXPECT_EQ(RenderGraphPng(g, o).status().message(),
            "the picture of floor f0 would be 40041 x 40041 px (limit 32767 px a side, 100 "
            "megapixels); lower pixels_per_metre (now 5000)");
  EXPECT_EQ(CheckRenderable(g, o).message(), RenderGraphPng(g, o).status().message());
  graph::RegionGraph empty = g;
  empty.regions.clear();
  EXPECT_EQ(RenderGraphPng(empty, {}).status().message(),
            "floor f0 has no regions or walls to render");
  EXPECT_EQ(RenderGraphPng(graph::RegionGraph{}, {}).status().message(),
            "the graph has no floors to render");
}

TEST(RenderGraphSvgTest, OnePolygonPerRegionYFlipped) {
  graph::RegionGraph g = TwoByTwo();
  g.regions[0].name = "Lab <2>";
  const std::string svg = RenderGraphSvg(g, RenderOptions{});
  EXPECT_EQ(Count(svg, "<path class=\"region "), 4u);
  EXPECT_EQ(Count(svg, "<line class=\"portal "), 4u);
  EXPECT_THAT(svg, ::testing::HasSubstr("width=\"361\" height=\"361\""));
  // r1 = [0,4] x [4,8] m: its first vertex (0, 4) is 4 m above the bottom -> y = 20 + 4 * 40.
  EXPECT_THAT(svg, ::testing::HasSubstr("id=\"region-r1\" fill=\"" ));
  EXPECT_THAT(svg, ::testing::HasSubstr("d=\"M20.00 180.00 L180.00 180.00 L180.00 20.00 L20.00 "
                                        "20.00 Z\""));
  EXPECT_THAT(svg, ::testing::HasSubstr(">0.80 m</text>"));
  EXPECT_THAT(svg, ::testing::HasSubstr(">Lab &lt;2&gt;</text>"));
  EXPECT_EQ(svg, RenderGraphSvg(g, RenderOptions{}));
  RenderOptions other;
  other.floor = "nope";
  EXPECT_THAT(RenderGraphSvg(g, other),
              ::testing::HasSubstr("<!-- sketchnav: cannot render: floor &quot;nope&quot; does "
                                   "not exist; floors are f0 -->"));
}

TEST(RenderPreviewPngTest, TintsLabelledPixelsOfThePlan) {
  TempDir dir;
  // A 160 x 160 px plan at 0.05 m/px (8 m x 8 m): light grey everywhere.
  const std::string plan = dir.File("plan.png");
  cv::Mat grey(160, 160, CV_8UC1, cv::Scalar(200));
  std::vector<uchar> buf;
  ASSERT_TRUE(cv::imencode(".png", grey, buf));
  ASSERT_TRUE(core::WriteFileAtomic(plan, std::string(buf.begin(), buf.end())).ok());

  graph::RegionGraph g = TwoByTwo();
  graph::SourceFrame& f = g.floors[0].frame;
  f.file = plan;
  f.resolution_m = 0.05;
  f.width_px = 160;
  f.height_px = 160;
  sketch::LabelImage labels;
  labels.width = 160;
  labels.height = 160;
  labels.pixels.assign(160 * 160, 0);
  // Row 0 is the top: the top-left quarter is r1 (index 1), bottom-right r4 (index 4).
  for (int row = 0; row < 160; ++row) {
    for (int col = 0; col < 160; ++col) {
      labels.pixels[static_cast<size_t>(row) * 160 + col] =
          static_cast<uint16_t>(1 + (col >= 80 ? 1 : 0) + (row >= 80 ? 2 : 0));
    }
  }
  labels.pixels[0] = 0;
  const core::Result<std::string> png = RenderPreviewPng(g, labels, plan);
  ASSERT_TRUE(png.ok()) << png.status().ToString();
  const cv::Mat img = Decode(png.value());
  ASSERT_EQ(img.cols, 160);
  ASSERT_EQ(img.rows, 160);
  auto tinted = [](uint32_t rgb) {
    const cv::Vec3b c = BgrOf(rgb);
    return cv::Vec3b(static_cast<uchar>((200 + c[0] + 1) / 2), static_cast<uchar>((200 + c[1] + 1) / 2),
                     static_cast<uchar>((200 + c[2] + 1) / 2));
  };
  EXPECT_EQ(img.at<cv::Vec3b>(5, 5), tinted(RegionColour(0)));
  EXPECT_EQ(img.at<cv::Vec3b>(155, 155), tinted(RegionColour(3)));
  EXPECT_EQ(img.at<cv::Vec3b>(0, 0), cv::Vec3b(200, 200, 200)) << "unlabelled pixel keeps the plan";

  sketch::LabelImage small = labels;
  small.width = 80;
  small.pixels.resize(80 * 160);
  const core::Result<std::string> bad = RenderPreviewPng(g, small, plan);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(), "preview: plan is 160 x 160 px but the labels are 80 x 160 px");

  labels.pixels[5] = 9;
  EXPECT_EQ(RenderPreviewPng(g, labels, plan).status().message(),
            "preview: label 9 at pixel (5, 0) is beyond the 4 regions of the graph");
}

}  // namespace
}  // namespace sketchnav::viz
