// Point cloud readers and writers (lib/io/src/cloud_io.cpp): round trips of every encoding,
// hand-made files of the other layouts, malformed files with their exact messages, and
// cross-checks against PCL's own PCD writer and reader (pcl_io, linked into this test only).

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "common/temp_dir.hpp"
#include "sketchnav/core/rng.hpp"
#include "sketchnav/io/cloud.hpp"

namespace sketchnav::io {
namespace {

using sketchnav::testing::TempDir;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// `n` points with float32-representable coordinates in [-50, 50) m, from a fixed seed.
Cloud RandomCloud(int n, std::uint64_t seed = 7) {
  core::Rng rng(seed);
  Cloud c;
  for (int i = 0; i < n; ++i) {
    c.points.emplace_back(static_cast<float>(rng.Uniform(-50, 50)),
                          static_cast<float>(rng.Uniform(-50, 50)),
                          static_cast<float>(rng.Uniform(-1, 4)));
  }
  return c;
}

std::string Le32(std::uint32_t v) {
  std::string s(4, '\0');
  for (int i = 0; i < 4; ++i) s[i] = static_cast<char>((v >> (8 * i)) & 0xffu);
  return s;
}
std::string LeF(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  return Le32(u);
}
std::string BeF(float f) {
  std::string s = LeF(f);
  return std::string(s.rbegin(), s.rend());
}
std::string BeD(double d) {
  std::uint64_t u;
  std::memcpy(&u, &d, 8);
  std::string s(8, '\0');
  for (int i = 0; i < 8; ++i) s[7 - i] = static_cast<char>((u >> (8 * i)) & 0xffu);
  return s;
}
std::string LeD(double d) {
  std::string s = BeD(d);
  return std::string(s.rbegin(), s.rend());
}

std::string ErrorOf(const std::string& path) {
  const core::Result<LoadedCloud> r = ReadCloud(path);
  EXPECT_FALSE(r.ok()) << path;
  if (r.ok()) return "";
  EXPECT_EQ(r.status().code(), core::ErrorCode::kBadInput);
  return r.status().ToString();
}

TEST(CloudReadOptions, DefaultOptionsAreValid) { EXPECT_TRUE(CloudReadOptions{}.Validate().ok()); }

TEST(CloudReadOptions, ZeroMaxPointsIsRejected) {
  CloudReadOptions o;
  o.max_points = 0;
  EXPECT_EQ(o.Validate().message(), "max_points = 0: must be > 0");
}

struct EncodingCase {
  CloudEncoding encoding;
  const char* ext;
  const char* format;
};

class CloudRoundTrip : public ::testing::TestWithParam<EncodingCase> {};

TEST_P(CloudRoundTrip, FloatCoordinatesComeBackExactlyAndNonFiniteAreCounted) {
  TempDir tmp;
  Cloud c = RandomCloud(2000);
  c.points.insert(c.points.begin() + 5, Eigen::Vector3d(kNaN, 1, 2));
  c.points.insert(c.points.begin() + 9, Eigen::Vector3d(1, kInf, 2));
  c.points.emplace_back(1, 2, -kInf);
  const std::string bytes = EncodeCloud(c, GetParam().encoding);
  EXPECT_EQ(bytes, EncodeCloud(c, GetParam().encoding));
  const std::string path = tmp.Write(std::string("c.") + GetParam().ext, bytes);
  const core::Result<LoadedCloud> r = ReadCloud(path);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->format, GetParam().format);
  EXPECT_EQ(r->points_in_file, 2003u);
  EXPECT_EQ(r->dropped_non_finite, 3u);
  ASSERT_EQ(r->cloud.points.size(), 2000u);
  const Cloud expected = RandomCloud(2000);
  // xyz text keeps 6 decimals (1e-6 m); the PCD / PLY encodings keep float32 exactly.
  const double tol = GetParam().encoding == CloudEncoding::kXyz ? 0.5e-6 + 1e-12 : 0.0;
  for (std::size_t i = 0; i < expected.points.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_NEAR(r->cloud.points[i][k], expected.points[i][k], tol) << "point " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Encodings, CloudRoundTrip,
    ::testing::Values(EncodingCase{CloudEncoding::kPcdAscii, "pcd", "pcd-ascii"},
                      EncodingCase{CloudEncoding::kPcdBinary, "pcd", "pcd-binary"},
                      EncodingCase{CloudEncoding::kPcdBinaryCompressed, "pcd",
                                   "pcd-binary_compressed"},
                      EncodingCase{CloudEncoding::kPlyAscii, "ply", "ply-ascii"},
                      EncodingCase{CloudEncoding::kPlyBinary, "ply", "ply-binary_little_endian"},
                      EncodingCase{CloudEncoding::kXyz, "xyz", "xyz"}),
    [](const ::testing::TestParamInfo<EncodingCase>& param_info) {
      std::string name = param_info.param.format;
      for (char& ch : name) {
        if (ch == '-') ch = '_';
      }
      return name;
    });

TEST(CloudIo, CompressedEncodingShrinksRepetitiveClouds) {
  Cloud c;
  for (int i = 0; i < 5000; ++i) c.points.emplace_back(i % 10, 0.5, 1.25);
  const std::size_t compressed = EncodeCloud(c, CloudEncoding::kPcdBinaryCompressed).size();
  const std::size_t raw = EncodeCloud(c, CloudEncoding::kPcdBinary).size();
  EXPECT_LT(compressed * 10, raw);
}

TEST(CloudIo, EmptyCloudIsBadInputInEveryEncoding) {
  TempDir tmp;
  for (auto [enc, ext] :
       {std::pair{CloudEncoding::kPcdAscii, "pcd"}, std::pair{CloudEncoding::kPcdBinary, "pcd"},
        std::pair{CloudEncoding::kPcdBinaryCompressed, "pcd"},
        std::pair{CloudEncoding::kPlyAscii, "ply"}, std::pair{CloudEncoding::kPlyBinary, "ply"},
        std::pair{CloudEncoding::kXyz, "xyz"}}) {
    const std::string path = tmp.Write(std::string("e.") + ext, EncodeCloud(Cloud{}, enc));
    EXPECT_EQ(ErrorOf(path), path + ": empty cloud");
  }
}

TEST(CloudIo, AllNaNIsBadInput) {
  TempDir tmp;
  Cloud c;
  c.points = {{kNaN, 0, 0}, {0, kNaN, 0}, {kInf, 0, 0}};
  const std::string path = tmp.Write("n.pcd", EncodeCloud(c, CloudEncoding::kPcdBinary));
  EXPECT_EQ(ErrorOf(path), path + ": no finite points (3 points, all NaN or infinite)");
}

TEST(CloudIo, MissingFile) {
  TempDir tmp;
  const core::Result<LoadedCloud> r = ReadCloud(tmp.File("absent.pcd"));
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().ToString(), ::testing::HasSubstr("absent.pcd"));
}

TEST(CloudIo, WrongMagic) {
  TempDir tmp;
  const std::string pcd = tmp.Write("a.pcd", "hello world\n1 2 3\n");
  EXPECT_EQ(ErrorOf(pcd), pcd + ": not a PCD file (no PCD header)");
  const std::string ply = tmp.Write("a.ply", "PLY\nformat ascii 1.0\n");
  EXPECT_EQ(ErrorOf(ply), ply + ": not a PLY file (no \"ply\" magic line)");
  const std::string png = tmp.Write("a.png", "\x89PNG\r\n");
  EXPECT_EQ(
      ErrorOf(png),
      png + ": not a PCD, PLY or xyz file (extension \"png\"; xyz text needs .xyz, .txt or .csv)");
}

TEST(CloudIo, TruncatedBinaryPcd) {
  TempDir tmp;
  std::string bytes = EncodeCloud(RandomCloud(10), CloudEncoding::kPcdBinary);
  bytes.pop_back();
  const std::string path = tmp.Write("t.pcd", bytes);
  EXPECT_EQ(ErrorOf(path), path +
                               ": PCD: header declares 10 points of 12 bytes (120 bytes) but the "
                               "data holds 119 bytes (truncated file?)");
}

TEST(CloudIo, TrailingBytesInBinaryPcd) {
  TempDir tmp;
  const std::string path =
      tmp.Write("t.pcd", EncodeCloud(RandomCloud(10), CloudEncoding::kPcdBinary) + "xy");
  EXPECT_EQ(ErrorOf(path), path + ": PCD: the data holds 2 bytes after the declared 10 points");
}

TEST(CloudIo, TruncatedCompressedPcd) {
  TempDir tmp;
  const std::string full = EncodeCloud(RandomCloud(100), CloudEncoding::kPcdBinaryCompressed);
  const std::size_t data = full.find("DATA binary_compressed\n") + 23;
  const std::uint32_t compressed = static_cast<unsigned char>(full[data]) |
                                   (static_cast<unsigned char>(full[data + 1]) << 8) |
                                   (static_cast<unsigned char>(full[data + 2]) << 16);
  const std::string path = tmp.Write("t.pcd", full.substr(0, full.size() - 10));
  EXPECT_EQ(ErrorOf(path), path + ": PCD: binary_compressed data declares " +
                               std::to_string(compressed) + " compressed bytes but holds " +
                               std::to_string(compressed - 10) + " (truncated file?)");
  const std::string head = tmp.Write("h.pcd", full.substr(0, data + 5));
  EXPECT_EQ(ErrorOf(head),
            head + ": PCD: binary_compressed data is shorter than its 8-byte size header");
}

TEST(CloudIo, CorruptLzfStream) {
  TempDir tmp;
  const std::string header =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\n"
      "DATA binary_compressed\n";
  // A back reference (ctrl 0x20: length 3, offset 1) with no output before it.
  const std::string ref =
      tmp.Write("r.pcd", header + Le32(2) + Le32(12) + std::string("\x20\x00", 2));
  EXPECT_EQ(ErrorOf(ref),
            ref + ": PCD: binary_compressed: compressed data refers before its start");
  // A literal run of 12 bytes declared, 4 present.
  const std::string lit = tmp.Write("l.pcd", header + Le32(5) + Le32(12) + "\x0b" + "abcd");
  EXPECT_EQ(ErrorOf(lit),
            lit + ": PCD: binary_compressed: compressed data ends inside a literal run");
  // A literal run of 4 bytes where 12 are declared.
  const std::string few = tmp.Write("f.pcd", header + Le32(5) + Le32(12) + "\x03" + "abcd");
  EXPECT_EQ(ErrorOf(few),
            few + ": PCD: binary_compressed: compressed data holds fewer bytes than declared");
  // Uncompressed size that disagrees with POINTS x point size.
  const std::string size = tmp.Write("s.pcd", header + Le32(1) + Le32(24) + std::string(1, '\0'));
  EXPECT_EQ(ErrorOf(size), size +
                               ": PCD: binary_compressed data declares 24 uncompressed bytes but 1 "
                               "points of 12 bytes need 12");
}

TEST(CloudIo, HeaderClaimsMorePointsThanBytes) {
  TempDir tmp;
  const std::string header =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1000000\nHEIGHT 1\n"
      "POINTS 1000000\nDATA binary\n";
  const std::string path = tmp.Write("lie.pcd", header + LeF(1) + LeF(2) + LeF(3));
  EXPECT_EQ(ErrorOf(path), path +
                               ": PCD: header declares 1000000 points of 12 bytes (12000000 bytes) "
                               "but the data holds 12 bytes (truncated file?)");
  // The same lie in a compressed file: the LZF bound refuses it before allocating.
  const std::string z =
      tmp.Write("lie_z.pcd",
                "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 10000000\n"
                "HEIGHT 1\nDATA binary_compressed\n" +
                    Le32(2) + Le32(120000000) + std::string(2, '\0'));
  EXPECT_EQ(ErrorOf(z), z + ": PCD: binary_compressed data declares 120000000 uncompressed bytes, "
                            "more than 2 compressed bytes can hold");
  const std::string ply =
      tmp.Write("lie.ply",
                "ply\nformat binary_little_endian 1.0\nelement vertex 40000000\nproperty float x\n"
                "property float y\nproperty float z\nend_header\n" +
                    LeF(1) + LeF(2) + LeF(3));
  EXPECT_EQ(ErrorOf(ply), ply +
                              ": PLY: element vertex 40000000 needs at least 12 bytes each but "
                              "only 12 bytes are left (truncated file?)");
  const std::string ascii =
      tmp.Write("lie_a.pcd",
                "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nPOINTS 3\n"
                "DATA ascii\n1 2 3\n4 5 6\n");
  EXPECT_EQ(ErrorOf(ascii),
            ascii + ": PCD: header declares 3 points but the data holds 2 (truncated file?)");
  CloudReadOptions small;
  small.max_points = 2;
  const core::Result<LoadedCloud> r = ReadCloud(ascii, small);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().ToString(), ascii + ": PCD: POINTS = 3 exceeds the limit of 2 points");
}

TEST(CloudIo, MalformedPcdHeaders) {
  TempDir tmp;
  struct Case {
    std::string header;
    std::string message;
  };
  const std::string ok_tail = "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n";
  const std::vector<Case> cases = {
      {"VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\n" + ok_tail,
       "PCD: fields x, y and z are required"},
      {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\n" + ok_tail,
       "PCD: SIZE has 2 entries for 3 fields"},
      {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 3\nTYPE F F F\n" + ok_tail,
       "PCD: SIZE of field z = \"3\": must be 1, 2, 4 or 8"},
      {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 2\nTYPE F F F\n" + ok_tail,
       "PCD: field z is TYPE F with SIZE 2: floats are 4 or 8 bytes"},
      {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F U\n" + ok_tail,
       "PCD: field z must be one F4 or F8 value per point"},
      {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 1\n"
       "DATA ascii\n1 2 3\n",
       "PCD: POINTS = 1 but WIDTH x HEIGHT = 2 x 1"},
      {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA lzma\n",
       "6: PCD: DATA \"lzma\" is not ascii, binary or binary_compressed"},
      {"VERSION 0.9\nFIELDS x y z\n",
       "1: PCD: VERSION \"0.9\" is not supported (0.5, 0.6 and 0.7 are)"},
      {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH -3\n",
       "5: PCD: WIDTH must be one non-negative integer, got \" -3\""},
      {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOLOUR red\n",
       "5: PCD: unknown header line \"COLOUR red\""},
      {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\n",
       "PCD: header ends before its DATA line"},
      {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n" +
           ok_tail.substr(0, ok_tail.size() - 6) + "1 2 x\n",
       "9: PCD: value \"x\" is not a number"},
      {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n" +
           ok_tail.substr(0, ok_tail.size() - 6) + "1 2\n",
       "9: PCD: point 0 has 2 values, the fields need 3"},
      {"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n" + ok_tail + "4 5 6\n",
       "10: PCD: more data lines than the 1 points declared"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string path = tmp.Write("h" + std::to_string(i) + ".pcd", cases[i].header);
    const std::string sep =
        std::isdigit(static_cast<unsigned char>(cases[i].message[0])) ? ":" : ": ";
    EXPECT_EQ(ErrorOf(path), path + sep + cases[i].message) << "case " << i;
  }
}

TEST(CloudIo, PcdWithOtherFieldsF8AndVersion06Header) {
  TempDir tmp;
  // 0.6 header (no VIEWPOINT), intensity before x, a 3-count normal, z as F8, rgb as U4.
  const std::string header =
      "# .PCD v.6\nVERSION .6\nFIELDS intensity x y z normal rgb\nSIZE 2 4 4 8 4 4\n"
      "TYPE U F F F F U\nCOUNT 1 1 1 1 3 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n";
  std::string data;
  for (int i = 0; i < 2; ++i) {
    data += std::string("\x07\x00", 2) + LeF(1.5f + i) + LeF(-2.25f) + LeD(0.1 * (i + 1)) + LeF(0) +
            LeF(0) + LeF(1) + Le32(0xff00ffu);
  }
  const core::Result<LoadedCloud> r = ReadCloud(tmp.Write("f.pcd", header + data));
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->cloud.points.size(), 2u);
  EXPECT_EQ(r->cloud.points[1], Eigen::Vector3d(2.5, -2.25, 0.2));
  EXPECT_EQ(r->cloud.points[0], Eigen::Vector3d(1.5, -2.25, 0.1));
  // The same fields as ascii.
  const std::string ascii =
      "VERSION 0.7\nFIELDS intensity x y z normal rgb\nSIZE 2 4 4 8 4 4\nTYPE U F F F F U\n"
      "COUNT 1 1 1 1 3 1\nWIDTH 1\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n"
      "7 1.5 -2.25 0.1 0 0 1 16711935\n";
  const core::Result<LoadedCloud> a = ReadCloud(tmp.Write("a.pcd", ascii));
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_EQ(a->cloud.points[0], Eigen::Vector3d(1.5, -2.25, 0.1));
}

std::string PlyHeader(const std::string& format, const std::string& body) {
  return "ply\nformat " + format + " 1.0\ncomment test\n" + body + "end_header\n";
}

TEST(CloudIo, PlyBigEndianWithFacesBeforeAndAfterVertices) {
  TempDir tmp;
  const std::string header =
      PlyHeader("binary_big_endian",
                "element camera 1\nproperty uchar id\nproperty list uchar int idx\n"
                "element vertex 2\nproperty double x\nproperty uchar red\nproperty float y\n"
                "property double z\nelement face 1\nproperty list uchar int vertex_indices\n");
  const std::string camera = std::string("\x05\x02", 2) + std::string(8, '\x01');
  std::string vertices;
  vertices += BeD(1.25) + "\x10" + BeF(-3.5f) + BeD(0.75);
  vertices += BeD(-1.0) + "\x20" + BeF(2.0f) + BeD(2.5);
  const std::string face = std::string("\x03", 1) + std::string(12, '\0');
  const core::Result<LoadedCloud> r =
      ReadCloud(tmp.Write("b.ply", header + camera + vertices + face));
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->format, "ply-binary_big_endian");
  ASSERT_EQ(r->cloud.points.size(), 2u);
  EXPECT_EQ(r->cloud.points[0], Eigen::Vector3d(1.25, -3.5, 0.75));
  EXPECT_EQ(r->cloud.points[1], Eigen::Vector3d(-1.0, 2.0, 2.5));
  // A face list that runs past the end of the file.
  const std::string cut = tmp.Write("c.ply", header + camera + vertices + face.substr(0, 5));
  EXPECT_EQ(ErrorOf(cut), cut + ": PLY: data ends inside face 0 (truncated file?)");
}

TEST(CloudIo, PlyAsciiWithFaces) {
  TempDir tmp;
  const std::string text = PlyHeader("ascii",
                                     "element vertex 3\nproperty float x\nproperty float y\n"
                                     "property float z\nproperty uchar red\nelement face 1\n"
                                     "property list uchar int vertex_indices\n") +
                           "0 0 0 255\n1 0 0.5 0\n0 1 nan 3\n3 0 1 2\n";
  const core::Result<LoadedCloud> r = ReadCloud(tmp.Write("a.ply", text));
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->points_in_file, 3u);
  EXPECT_EQ(r->dropped_non_finite, 1u);
  ASSERT_EQ(r->cloud.points.size(), 2u);
  EXPECT_EQ(r->cloud.points[1], Eigen::Vector3d(1, 0, 0.5));
  const std::string bad = tmp.Write(
      "b.ply",
      PlyHeader("ascii", "element vertex 1\nproperty float x\nproperty float y\n") + "1 2\n");
  EXPECT_EQ(ErrorOf(bad), bad + ": PLY: vertex properties x, y and z are required");
  const std::string fmt = tmp.Write("f.ply", "ply\nformat binary 1.0\nend_header\n");
  EXPECT_EQ(ErrorOf(fmt),
            fmt +
                ":2: PLY: format line \"format binary 1.0\" is not ascii / binary_little_endian "
                "/ binary_big_endian 1.0");
  const std::string extra =
      tmp.Write("e.ply", PlyHeader("ascii",
                                   "element vertex 1\nproperty float x\nproperty float y\n"
                                   "property float z\n") +
                             "1 2 3 4\n");
  EXPECT_EQ(ErrorOf(extra), extra + ":9: PLY: vertex 0 has 4 values, its properties need 3");
}

TEST(CloudIo, XyzTextWithCommasAndComments) {
  TempDir tmp;
  const std::string path =
      tmp.Write("p.csv", "# x,y,z\n1.5,2,3\n\n  -1 , 0.25 , 1e-3  # trailing\r\n4 5 6\n");
  const core::Result<LoadedCloud> r = ReadCloud(path);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ(r->cloud.points.size(), 3u);
  EXPECT_EQ(r->cloud.points[1], Eigen::Vector3d(-1, 0.25, 1e-3));
  const std::string bad = tmp.Write("b.xyz", "1 2 3\n1 2 three\n");
  EXPECT_EQ(ErrorOf(bad), bad + ":2: xyz: value \"three\" is not a number");
  const std::string two = tmp.Write("t.xyz", "1 2\n");
  EXPECT_EQ(ErrorOf(two), two + ":1: xyz: line has 2 values, need at least x y z: \"1 2\"");
}

// Every prefix and many single-byte corruptions of every encoding: an error or a cloud, never a
// crash or an out-of-bounds read (this test is what AddressSanitizer exercises).
TEST(CloudIo, TruncatedAndCorruptedFilesNeverCrash) {
  Cloud c = RandomCloud(40, 5);
  for (int i = 0; i < 20; ++i) c.points.push_back(c.points[i % 3]);  // compressible runs
  core::Rng rng(99);
  int errors = 0, clouds = 0;
  for (auto [enc, ext] :
       {std::pair{CloudEncoding::kPcdAscii, "pcd"}, std::pair{CloudEncoding::kPcdBinary, "pcd"},
        std::pair{CloudEncoding::kPcdBinaryCompressed, "pcd"},
        std::pair{CloudEncoding::kPlyAscii, "ply"}, std::pair{CloudEncoding::kPlyBinary, "ply"},
        std::pair{CloudEncoding::kXyz, "xyz"}}) {
    const std::string full = EncodeCloud(c, enc);
    const std::string path = std::string("/nonexistent/x.") + ext;
    for (std::size_t len = 0; len < full.size(); ++len) {
      const core::Result<LoadedCloud> r = ParseCloud(full.substr(0, len), path);
      if (r.ok()) {
        ++clouds;
      } else {
        ++errors;
        ASSERT_EQ(r.status().code(), core::ErrorCode::kBadInput);
      }
    }
    for (int k = 0; k < 2000; ++k) {
      std::string bad = full;
      bad[static_cast<std::size_t>(rng.UniformInt(0, static_cast<int64_t>(bad.size()) - 1))] =
          static_cast<char>(rng.UniformInt(0, 255));
      const core::Result<LoadedCloud> r = ParseCloud(bad, path);
      if (r.ok()) {
        ++clouds;
      } else {
        ++errors;
        ASSERT_EQ(r.status().code(), core::ErrorCode::kBadInput);
      }
    }
  }
  // Binary prefixes are all errors; text prefixes ending at a line end are clouds.
  EXPECT_GT(errors, 1000);
  EXPECT_GT(clouds, 100);
}

// --- Cross-checks with PCL's own writer and reader. ---

pcl::PointCloud<pcl::PointXYZI> PclCloud() {
  pcl::PointCloud<pcl::PointXYZI> c;
  const Cloud ours = RandomCloud(3000, 11);
  for (std::size_t i = 0; i < ours.points.size(); ++i) {
    pcl::PointXYZI p;
    p.x = static_cast<float>(ours.points[i].x());
    p.y = static_cast<float>(ours.points[i].y());
    p.z = static_cast<float>(ours.points[i].z());
    p.intensity = static_cast<float>(i % 256);
    c.push_back(p);
  }
  pcl::PointXYZI nan;
  nan.x = std::numeric_limits<float>::quiet_NaN();
  c.push_back(nan);
  return c;
}

class PclWritten : public ::testing::TestWithParam<int> {};

TEST_P(PclWritten, OurReaderReadsWhatPclWrote) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  TempDir tmp;
  const pcl::PointCloud<pcl::PointXYZI> c = PclCloud();
  const std::string path = tmp.File("pcl.pcd");
  pcl::PCDWriter writer;
  const int mode = GetParam();
  const int rc = mode == 0   ? writer.writeASCII(path, c, 9)
                 : mode == 1 ? writer.writeBinary(path, c)
                             : writer.writeBinaryCompressed(path, c);
  ASSERT_EQ(rc, 0);
  const core::Result<LoadedCloud> r = ReadCloud(path);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->format, mode == 0   ? "pcd-ascii"
                       : mode == 1 ? "pcd-binary"
                                   : "pcd-binary_compressed");
  EXPECT_EQ(r->points_in_file, c.size());
  EXPECT_EQ(r->dropped_non_finite, 1u);
  ASSERT_EQ(r->cloud.points.size(), c.size() - 1);
  for (std::size_t i = 0; i + 1 < c.size(); ++i) {
    // Exact: binary data is the float itself, and 9 significant digits identify a float32.
    ASSERT_EQ(static_cast<float>(r->cloud.points[i].x()), c[i].x) << i;
    ASSERT_EQ(static_cast<float>(r->cloud.points[i].y()), c[i].y) << i;
    ASSERT_EQ(static_cast<float>(r->cloud.points[i].z()), c[i].z) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(PclModes, PclWritten, ::testing::Values(0, 1, 2),
                         [](const ::testing::TestParamInfo<int>& param_info) {
                           return std::string(param_info.param == 0   ? "ascii"
                                              : param_info.param == 1 ? "binary"
                                                                      : "binary_compressed");
                         });

TEST(CloudIo, PclReadsWhatWeWrote) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  TempDir tmp;
  const Cloud c = RandomCloud(4000, 3);
  for (CloudEncoding enc :
       {CloudEncoding::kPcdAscii, CloudEncoding::kPcdBinary, CloudEncoding::kPcdBinaryCompressed}) {
    const std::string path = tmp.Write("ours.pcd", EncodeCloud(c, enc));
    pcl::PointCloud<pcl::PointXYZ> back;
    ASSERT_EQ(pcl::io::loadPCDFile(path, back), 0) << static_cast<int>(enc);
    ASSERT_EQ(back.size(), c.points.size());
    for (std::size_t i = 0; i < back.size(); ++i) {
      ASSERT_EQ(back[i].x, static_cast<float>(c.points[i].x())) << i;
      ASSERT_EQ(back[i].y, static_cast<float>(c.points[i].y())) << i;
      ASSERT_EQ(back[i].z, static_cast<float>(c.points[i].z())) << i;
    }
  }
}

}  // namespace
}  // namespace sketchnav::io
