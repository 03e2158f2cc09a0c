// Raster input: headers read without decoding, map_server YAML, pixel classes, bad input.
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "raster_input.hpp"
#include "common/temp_dir.hpp"
#include "sketchnav/sketch/sketch.hpp"

namespace sketchnav::sketch {
namespace {

namespace fs = std::filesystem;

using sketchnav::testing::TempDir;

std::string Encode(const cv::Mat& img, const std::string& ext) {
  std::vector<uint8_t> buf;
  EXPECT_TRUE(cv::imencode(ext, img, buf));
  return std::string(buf.begin(), buf.end());
}

// A PNG that claims `w` x `h` pixels: signature, IHDR and IEND, no pixel data.
std::string FakePng(uint32_t w, uint32_t h) {
  std::string s("\x89PNG\r\n\x1a\n", 8);
  auto be32 = [&](uint32_t v) {
    for (int i = 3; i >= 0; --i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  };
  be32(13);
  s += "IHDR";
  be32(w);
  be32(h);
  s += std::string("\x08\x00\x00\x00\x00", 5);
  be32(0);  // CRC (not checked by the header reader)
  be32(0);
  s += "IEND";
  be32(0);
  return s;
}

// A small plan: a walled 3 m x 2 m room at 0.05 m/px.
cv::Mat RoomPlan() {
  cv::Mat img(50, 70, CV_8U, cv::Scalar(255));
  cv::rectangle(img, cv::Rect(5, 5, 60, 40), cv::Scalar(0), 3);
  return img;
}

TEST(RasterOptions, DefaultOptionsAreValid) { EXPECT_TRUE(RasterOptions().Validate().ok()); }

TEST(RasterOptions, InvalidFieldsAreNamed) {
  RasterOptions o;
  o.resolution_m = -1.0;
  EXPECT_EQ(o.Validate().message(), "RasterOptions.resolution_m = -1: must be > 0 (0 = not given)");
  o = RasterOptions();
  o.max_door_width_m = 0.4;
  EXPECT_EQ(o.Validate().message(),
            "RasterOptions.max_door_width_m = 0.4: must be > min_door_width_m (0.5)");
  o = RasterOptions();
  o.door_narrowing_ratio = 1.5;
  EXPECT_EQ(o.Validate().message(), "RasterOptions.door_narrowing_ratio = 1.5: must be in (0, 1]");
  o = RasterOptions();
  o.max_opening_width_m = -1.0;
  EXPECT_EQ(o.Validate().message(), "RasterOptions.max_opening_width_m = -1: must be >= 0");
  o = RasterOptions();
  o.max_jamb_depth_m = std::nan("");
  EXPECT_EQ(o.Validate().message(),
            "RasterOptions.max_jamb_depth_m = nan: must be a finite number");
  o = RasterOptions();
  o.free_min = 300;
  EXPECT_EQ(o.Validate().message(), "RasterOptions.free_min = 300: must be a grey level in [0, 255]");
}

TEST(ReadImageHeader, SizesOfEveryFormatWithoutDecoding) {
  const cv::Mat grey(37, 53, CV_8U, cv::Scalar(128));
  cv::Mat colour;
  cv::cvtColor(grey, colour, cv::COLOR_GRAY2BGR);
  for (const char* ext : {".png", ".jpg", ".bmp", ".pgm", ".ppm", ".tif"}) {
    const cv::Mat& img = std::string(ext) == ".ppm" ? colour : grey;
    auto h = raster::ReadImageHeader(Encode(img, ext));
    ASSERT_TRUE(h.ok()) << ext << ": " << h.status().ToString();
    EXPECT_EQ(h->width, 53) << ext;
    EXPECT_EQ(h->height, 37) << ext;
  }
  // A header alone is enough: the size of a 120000 x 90000 PNG is read without pixel data.
  auto big = raster::ReadImageHeader(FakePng(120000, 90000));
  ASSERT_TRUE(big.ok());
  EXPECT_EQ(big->width, 120000);
  EXPECT_EQ(big->height, 90000);
}

TEST(ReadImageHeader, TruncatedFilesAreRefused) {
  const std::string png = Encode(RoomPlan(), ".png");
  EXPECT_EQ(raster::ReadImageHeader(png.substr(0, png.size() - 20)).status().message(),
            "truncated PNG: the file ends before its IEND chunk");
  const std::string jpg = Encode(RoomPlan(), ".jpg");
  EXPECT_EQ(raster::ReadImageHeader(jpg.substr(0, jpg.size() / 2)).status().message(),
            "truncated JPEG: the file ends before its end-of-image marker");
  const std::string bmp = Encode(RoomPlan(), ".bmp");
  EXPECT_EQ(raster::ReadImageHeader(bmp.substr(0, bmp.size() - 100)).status().message(),
            "truncated BMP: the file ends before its last pixel row");
  // A forged BMP header whose pixel data would need ~4e19 bytes: the size check compared
  // row_bytes * height, which overflowed int64 (found by tests/fuzz/sketch_fuzz).
  std::string forged = bmp.substr(0, 54);
  auto put32 = [&](std::size_t at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) forged[at + k] = static_cast<char>((v >> (8 * k)) & 0xffu);
  };
  put32(18, 0x7fffffffu);  // width
  put32(22, 200000000u);   // height
  forged[28] = static_cast<char>(0xff);  // 65535 bits per pixel
  forged[29] = static_cast<char>(0xff);
  put32(30, 0);  // uncompressed
  EXPECT_EQ(raster::ReadImageHeader(forged).status().message(),
            "truncated BMP: the file ends before its last pixel row");
  const std::string pgm = Encode(RoomPlan(), ".pgm");
  EXPECT_EQ(raster::ReadImageHeader(pgm.substr(0, pgm.size() - 1)).status().message(),
            "truncated PGM/PPM: the file ends before its last pixel");
  // 2^40 x 2^40 x 6 bytes overflowed int64 the same way.
  EXPECT_EQ(raster::ReadImageHeader("P6\n1099511627776 1099511627776\n65535\n").status().message(),
            "truncated PGM/PPM: the file ends before its last pixel");
  EXPECT_EQ(raster::ReadImageHeader("hello world").status().message(),
            "not an image (PNG, JPEG, BMP, TIFF, PGM/PPM or a map_server YAML expected)");
}

TEST(Classify, PlainImageLevels) {
  raster::ClassRule r;  // free >= 200, unknown 180..230, occupied < 100
  EXPECT_EQ(raster::ClassifyLevel(255, r), raster::kFree);
  EXPECT_EQ(raster::ClassifyLevel(231, r), raster::kFree);
  EXPECT_EQ(raster::ClassifyLevel(205, r), raster::kUnknown);  // unknown is never free
  EXPECT_EQ(raster::ClassifyLevel(180, r), raster::kUnknown);
  EXPECT_EQ(raster::ClassifyLevel(99, r), raster::kOccupied);
  EXPECT_EQ(raster::ClassifyLevel(0, r), raster::kOccupied);
  EXPECT_EQ(raster::ClassifyLevel(110, r), raster::kOccupied);  // nearest class
  EXPECT_EQ(raster::ClassifyLevel(170, r), raster::kUnknown);
  r.unknown_min = 1;
  r.unknown_max = 0;  // disabled
  EXPECT_EQ(raster::ClassifyLevel(205, r), raster::kFree);
  EXPECT_EQ(raster::ClassifyLevel(160, r), raster::kFree);
}

TEST(Classify, MapServerThresholdsAndNegate) {
  raster::ClassRule r;
  r.map_server = true;
  r.occupied_thresh = 0.65;
  r.free_thresh = 0.196;
  EXPECT_EQ(raster::ClassifyLevel(254, r), raster::kFree);      // p = 0.004
  EXPECT_EQ(raster::ClassifyLevel(205, r), raster::kUnknown);   // p = 0.196: not < free_thresh
  EXPECT_EQ(raster::ClassifyLevel(0, r), raster::kOccupied);    // p = 1
  EXPECT_EQ(raster::ClassifyLevel(89, r), raster::kOccupied);   // p = 0.651
  EXPECT_EQ(raster::ClassifyLevel(90, r), raster::kUnknown);    // p = 0.647
  r.negate = true;
  EXPECT_EQ(raster::ClassifyLevel(254, r), raster::kOccupied);
  EXPECT_EQ(raster::ClassifyLevel(0, r), raster::kFree);
}

TEST(LoadRasterInput, MapServerYaml) {
  TempDir dir;
  dir.Write("map.pgm", Encode(RoomPlan(), ".pgm"));
  const std::string yaml = dir.Write(
      "map.yaml",
      "image: map.pgm\nresolution: 0.05\norigin: [1.5, -2.0, 0.0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n");
  auto in = raster::LoadRasterInput(yaml, RasterOptions());
  ASSERT_TRUE(in.ok()) << in.status().ToString();
  EXPECT_EQ(in->grey.cols, 70);
  EXPECT_EQ(in->grey.rows, 50);
  EXPECT_DOUBLE_EQ(in->resolution_m, 0.05);
  EXPECT_DOUBLE_EQ(in->origin.x_m, 1.5);
  EXPECT_DOUBLE_EQ(in->origin.y_m, -2.0);
  EXPECT_TRUE(in->rule.map_server);
  EXPECT_FALSE(in->rule.negate);
  EXPECT_DOUBLE_EQ(in->rule.occupied_thresh, 0.65);
  EXPECT_EQ(in->image_path, dir.File("map.pgm"));
}

TEST(LoadRasterInput, YamlErrorsNameTheKeys) {
  TempDir dir;
  dir.Write("map.pgm", Encode(RoomPlan(), ".pgm"));
  const std::string missing = dir.Write("missing.yaml", "image: map.pgm\nresolution: 0.05\n");
  EXPECT_EQ(raster::LoadRasterInput(missing, RasterOptions()).status().ToString(),
            missing + ": incomplete map_server YAML: origin: missing, negate: missing, "
                      "occupied_thresh: missing, free_thresh: missing");
  const std::string unknown = dir.Write(
      "unknown.yaml",
      "image: map.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
      "free_thresh: 0.196\ncolour: red\n");
  EXPECT_EQ(raster::LoadRasterInput(unknown, RasterOptions()).status().ToString(),
            unknown + ": colour: unknown key");
  const std::string bad_res = dir.Write(
      "res.yaml",
      "image: map.pgm\nresolution: 0\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
      "free_thresh: 0.196\n");
  EXPECT_EQ(raster::LoadRasterInput(bad_res, RasterOptions()).status().ToString(),
            bad_res + ": resolution: must be > 0 (metres per pixel), got 0");
}

TEST(RasterToGraph, BadInputMessages) {
  TempDir dir;
  RasterOptions o;
  o.resolution_m = 0.05;
  auto message = [&](const std::string& path, const RasterOptions& opts) {
    auto r = RasterToGraph(path, opts);
    EXPECT_FALSE(r.ok());
    if (r.ok()) return std::string();
    EXPECT_EQ(r.status().code(), core::ErrorCode::kBadInput);
    return r.status().ToString();
  };
  const std::string missing = dir.File("missing.png");
  EXPECT_EQ(message(missing, o), missing + ": cannot open: No such file or directory");
  const std::string text = dir.Write("text.png", "this is not an image\n");
  EXPECT_EQ(message(text, o),
            text + ": not an image (PNG, JPEG, BMP, TIFF, PGM/PPM or a map_server YAML expected)");
  const std::string good = Encode(RoomPlan(), ".png");
  const std::string cut = dir.Write("cut.png", good.substr(0, good.size() / 2));
  EXPECT_EQ(message(cut, o), cut + ": truncated PNG: the file ends before its IEND chunk");
  const std::string empty = dir.Write("empty.png", FakePng(0, 5));
  EXPECT_EQ(message(empty, o), empty + ": image is empty (0 x 5 px)");
  const std::string zero = dir.Write("zero.png", "");
  EXPECT_EQ(message(zero, o), zero + ": empty file, not an image");
  const std::string huge = dir.Write("plan.png", FakePng(120000, 90000));
  EXPECT_EQ(message(huge, o),
            huge + ": image is 120000 x 90000 px, limit is 50 megapixels (--max-pixels)");
  const std::string black = dir.Write("black.png", Encode(cv::Mat(20, 20, CV_8U, cv::Scalar(0)), ".png"));
  EXPECT_EQ(message(black, o),
            black + ": no free space: every pixel is occupied or unknown (an all-black plan?)");
  const std::string white =
      dir.Write("white.png", Encode(cv::Mat(20, 20, CV_8U, cv::Scalar(255)), ".png"));
  EXPECT_EQ(message(white, o),
            white + ": no walls: no pixel is occupied (an all-white or blank plan?)");
  const std::string plan = dir.Write("plan2.png", good);
  EXPECT_EQ(message(plan, RasterOptions()),
            plan + ": no resolution: a plain image needs --resolution (metres per pixel, > 0)");
  RasterOptions negative = o;
  negative.resolution_m = -0.1;
  EXPECT_EQ(message(plan, negative),
            "RasterOptions.resolution_m = -0.1: must be > 0 (0 = not given)");
  cv::Mat open_plan(60, 60, CV_8U, cv::Scalar(255));
  cv::line(open_plan, cv::Point(10, 30), cv::Point(50, 30), cv::Scalar(0), 3);
  const std::string open = dir.Write("open.png", Encode(open_plan, ".png"));
  EXPECT_EQ(message(open, o),
            open + ": no enclosed region: all free space touches the image border or is smaller "
                   "than min_region_area_m2 (1 m^2)");
}

}  // namespace
}  // namespace sketchnav::sketch
