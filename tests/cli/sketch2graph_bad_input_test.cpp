// Every bad input of `sketchnav sketch2graph` gets one clear stderr line, the documented exit
// code, and leaves no output file behind (issue 2, sec. 6).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "cli_util.hpp"

namespace sketchnav::testing {
namespace {

using ::testing::StartsWith;

// A binary PGM (P5) of w x h pixels, each `fill(col, row)`.
template <typename Fill>
std::string Pgm(int w, int h, Fill fill) {
  std::string s = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) s.push_back(static_cast<char>(fill(c, r)));
  }
  return s;
}

uint32_t Crc32(const std::string& data) {
  uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char ch : data) {
    crc ^= ch;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

std::string Be32(uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
          static_cast<char>(v)};
}

std::string PngChunk(const std::string& type, const std::string& data) {
  return Be32(static_cast<uint32_t>(data.size())) + type + data + Be32(Crc32(type + data));
}

// A structurally complete PNG header claiming w x h pixels (no image data).
std::string PngHeaderOnly(uint32_t w, uint32_t h) {
  const std::string ihdr = Be32(w) + Be32(h) + std::string("\x08\x00\x00\x00\x00", 5);
  return std::string("\x89PNG\r\n\x1a\n", 8) + PngChunk("IHDR", ihdr) + PngChunk("IEND", "");
}

class Sketch2GraphBadInput : public CliTest {
 protected:
  // Runs sketch2graph with every output requested and checks the failure contract.
  // `inputs` are passed on the command line; `present` are other files the test wrote.
  RunResult ExpectFailure(const std::vector<std::string>& inputs, std::vector<std::string> extra,
                          int exit_code, std::vector<std::string> present = {}) {
    std::vector<std::string> args = {"sketch2graph"};
    args.insert(args.end(), inputs.begin(), inputs.end());
    for (const char* a : {"-o", "g.graph.json", "--labels", "l.png", "--preview", "p.png",
                          "--geojson", "g.geojson", "--dot", "g.dot"}) {
      args.emplace_back(a);
    }
    args.insert(args.end(), extra.begin(), extra.end());
    const RunResult r = Run(args);
    EXPECT_EQ(r.exit_code, exit_code) << r.err;
    EXPECT_THAT(r.err, StartsWith("sketchnav: error: "));
    EXPECT_EQ(LineCount(r.err), 1) << r.err;
    EXPECT_EQ(r.out, "");
    present.insert(present.end(), inputs.begin(), inputs.end());
    EXPECT_THAT(NewFiles(present), ::testing::IsEmpty());
    return r;
  }
};

TEST_F(Sketch2GraphBadInput, MissingFile) {
  const RunResult r = ExpectFailure({"nope.png"}, {"--resolution", "0.05"}, 3);
  EXPECT_EQ(r.err, "sketchnav: error: nope.png: cannot open: No such file or directory\n");
}

TEST_F(Sketch2GraphBadInput, NotAnImage) {
  Write("plan.png", "this is a text file, not a floor plan\n");
  const RunResult r = ExpectFailure({"plan.png"}, {"--resolution", "0.05"}, 3);
  EXPECT_EQ(r.err, "sketchnav: error: plan.png: not an image (PNG, JPEG, BMP, TIFF, PGM/PPM or a map_server YAML expected)\n");
}

TEST_F(Sketch2GraphBadInput, TruncatedPng) {
  // A complete header, then the file ends before the image data.
  const std::string ihdr = Be32(64) + Be32(64) + std::string("\x08\x00\x00\x00\x00", 5);
  Write("plan.png", std::string("\x89PNG\r\n\x1a\n", 8) + PngChunk("IHDR", ihdr) +
                        Be32(1000) + "IDAT" + std::string(20, '\x01'));
  const RunResult r = ExpectFailure({"plan.png"}, {"--resolution", "0.05"}, 3);
  EXPECT_EQ(r.err, "sketchnav: error: plan.png: truncated PNG: the file ends before its IEND chunk\n");
}

TEST_F(Sketch2GraphBadInput, EmptyImage) {
  Write("plan.pgm", "P5\n0 0\n255\n");
  const RunResult r = ExpectFailure({"plan.pgm"}, {"--resolution", "0.05"}, 3);
  EXPECT_EQ(r.err, "sketchnav: error: plan.pgm: image is empty (0 x 0 px)\n");
}

TEST_F(Sketch2GraphBadInput, AllBlackPlan) {
  Write("plan.pgm", Pgm(100, 80, [](int, int) { return 0; }));
  const RunResult r = ExpectFailure({"plan.pgm"}, {"--resolution", "0.05"}, 3);
  EXPECT_EQ(r.err, "sketchnav: error: plan.pgm: no free space: every pixel is occupied or unknown (an all-black plan?)\n");
}

TEST_F(Sketch2GraphBadInput, AllWhitePlan) {
  Write("plan.pgm", Pgm(100, 80, [](int, int) { return 255; }));
  const RunResult r = ExpectFailure({"plan.pgm"}, {"--resolution", "0.05"}, 3);
  EXPECT_EQ(r.err, "sketchnav: error: plan.pgm: no walls: no pixel is occupied (an all-white or blank plan?)\n");
}

// Option lengths and areas are turned into pixels saturated just past the image: a minimum
// region area larger than any plan leaves no region (the cast of 1e300 / pixel area to an
// integer was undefined, and the plan came out as if there were no minimum), and a widest door
// larger than the plan works as the whole plan.
TEST_F(Sketch2GraphBadInput, HugeOptionValuesActLikeThePlanSize) {
  Write("plan.pgm", TwoRoomPgm());
  const RunResult r =
      ExpectFailure({"plan.pgm"}, {"--resolution", "0.05", "--min-region-area", "1e300"}, 3);
  EXPECT_EQ(r.err,
            "sketchnav: error: plan.pgm: no enclosed region: all free space touches the image "
            "border or is smaller than min_region_area_m2 (1e+300 m^2)\n");
  const RunResult wide = Run({"sketch2graph", "plan.pgm", "--resolution", "0.05", "--max-door",
                              "1e300", "-o", "wide.graph.json"});
  EXPECT_EQ(wide.exit_code, 0) << wide.err;
  const RunResult usual =
      Run({"sketch2graph", "plan.pgm", "--resolution", "0.05", "-o", "usual.graph.json"});
  EXPECT_EQ(usual.exit_code, 0) << usual.err;
  EXPECT_THAT(wide.out, ::testing::HasSubstr("2 regions"));
  EXPECT_THAT(usual.out, ::testing::HasSubstr("2 regions"));
}

TEST_F(Sketch2GraphBadInput, ResolutionAbsent) {
  Write("plan.pgm", TwoRoomPgm());
  const RunResult r = ExpectFailure({"plan.pgm"}, {}, 3);
  EXPECT_EQ(r.err, "sketchnav: error: plan.pgm: no resolution: a plain image needs --resolution (metres per pixel, > 0)\n");
}

TEST_F(Sketch2GraphBadInput, ResolutionNotPositive) {
  Write("plan.pgm", TwoRoomPgm());
  // 0 means "not given"; a negative value is a bad flag value, refused before the plan is read.
  const RunResult zero = ExpectFailure({"plan.pgm"}, {"--resolution", "0"}, 3);
  EXPECT_EQ(zero.err, "sketchnav: error: plan.pgm: no resolution: a plain image needs --resolution (metres per pixel, > 0)\n");
  const RunResult negative = ExpectFailure({"plan.pgm"}, {"--resolution", "-0.05"}, 2);
  EXPECT_EQ(negative.err, "sketchnav: error: options: RasterOptions.resolution_m = -0.05: must be > 0 (0 = not given)\n");
}

TEST_F(Sketch2GraphBadInput, OverMaxPixelsRefusedBeforeDecoding) {
  Write("plan.png", PngHeaderOnly(60000, 60000));
  const RunResult r = ExpectFailure({"plan.png"}, {"--resolution", "0.05"}, 3);
  EXPECT_EQ(r.err, "sketchnav: error: plan.png: image is 60000 x 60000 px, limit is 50 megapixels (--max-pixels)\n");
}

TEST_F(Sketch2GraphBadInput, YamlMissingKeys) {
  Write("plan.pgm", TwoRoomPgm());
  Write("map.yaml", "image: plan.pgm\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const RunResult r = ExpectFailure({"map.yaml"}, {}, 3, {"plan.pgm"});
  EXPECT_EQ(r.err, "sketchnav: error: map.yaml: incomplete map_server YAML: resolution: missing\n");
}

TEST_F(Sketch2GraphBadInput, NoEnclosedRegion) {
  // Walls that enclose nothing: a single line across a white page.
  Write("plan.pgm", Pgm(200, 100, [](int, int r) { return (r >= 48 && r < 52) ? 0 : 255; }));
  const RunResult r = ExpectFailure({"plan.pgm"}, {"--resolution", "0.05"}, 3);
  EXPECT_EQ(r.err, "sketchnav: error: plan.pgm: no enclosed region: all free space touches the image border or is smaller than min_region_area_m2 (1 m^2)\n");
}

TEST_F(Sketch2GraphBadInput, DxfThatIsNotDxf) {
  std::string junk;
  for (int i = 0; i < 4096; ++i) junk.push_back(static_cast<char>((i * 7919) % 251));
  Write("plan.dxf", junk);
  const RunResult r = ExpectFailure({"plan.dxf"}, {}, 3);
  EXPECT_EQ(r.err, "sketchnav: error: plan.dxf: not a DXF file: it contains binary data (byte 0 is 0x00)\n");
}

// A minimal ASCII DXF with LINE entities on `layer`, coordinates as given.
std::string DxfLines(const std::string& layer, const std::vector<std::vector<std::string>>& lines) {
  std::string s = "0\nSECTION\n2\nENTITIES\n";
  for (const auto& l : lines) {
    s += "0\nLINE\n8\n" + layer + "\n10\n" + l[0] + "\n20\n" + l[1] + "\n30\n0\n11\n" + l[2] +
         "\n21\n" + l[3] + "\n31\n0\n";
  }
  return s + "0\nENDSEC\n0\nEOF\n";
}

TEST_F(Sketch2GraphBadInput, DxfWithoutWallLayer) {
  Write("plan.dxf", DxfLines("FURNITURE", {{"0", "0", "5", "0"}, {"5", "0", "5", "5"},
                                           {"5", "5", "0", "5"}, {"0", "5", "0", "0"}}));
  const RunResult r = ExpectFailure({"plan.dxf"}, {}, 3);
  EXPECT_EQ(r.err,
            "sketchnav: error: plan.dxf: no wall layer: layers are FURNITURE (wall layer "
            "patterns: A-WALL*, WALL*, *WALLS*, MAUER*, 0-WALL*, ... (11 more); never walls "
            "by name (ignore_layers): FURNITURE; see --layers)\n");
}

TEST_F(Sketch2GraphBadInput, DxfWithNanCoordinates) {
  Write("plan.dxf", DxfLines("A-WALL", {{"0", "0", "5", "0"}, {"5", "0", "nan", "5"},
                                        {"5", "5", "0", "5"}, {"0", "5", "0", "0"}}));
  const RunResult r = ExpectFailure({"plan.dxf"}, {}, 3);
  EXPECT_EQ(r.err, "sketchnav: error: plan.dxf:32: LINE on layer A-WALL: coordinate (group code 11) is nan, not a finite number\n");
}

TEST_F(Sketch2GraphBadInput, UnknownFlagIsAUsageError) {
  Write("plan.pgm", TwoRoomPgm());
  const RunResult r = ExpectFailure({"plan.pgm"}, {"--resolution", "0.05", "--frobnicate"}, 2);
  EXPECT_EQ(r.err, "sketchnav: error: The following argument was not expected: --frobnicate (see --help)\n");
}

TEST_F(Sketch2GraphBadInput, SeveralPlansNeedFloorsYaml) {
  Write("a.pgm", TwoRoomPgm());
  Write("b.pgm", TwoRoomPgm());
  const RunResult r = ExpectFailure({"a.pgm", "b.pgm"}, {"--resolution", "0.05"}, 2);
  EXPECT_EQ(r.err, "sketchnav: error: 2 plans given: several floors need --floors floors.yaml\n");
}

TEST_F(Sketch2GraphBadInput, OutputFolderMissingLeavesNothing) {
  Write("plan.pgm", TwoRoomPgm());
  const RunResult r = Run({"sketch2graph", "plan.pgm", "--resolution", "0.05", "-o",
                           "g.graph.json", "--labels", "no/such/dir/l.png"});
  EXPECT_EQ(r.exit_code, 5) << r.err;
  EXPECT_EQ(LineCount(r.err), 1) << r.err;
  EXPECT_THAT(NewFiles({"plan.pgm"}), ::testing::IsEmpty());
}

}  // namespace
}  // namespace sketchnav::testing
