// Image codecs: decoding against OpenCV's imgcodecs (the reference the product used before lib/io;
// tests may link it), PNG bytes identical to OpenCV's encoder, and bad input.
#include "sketchnav/io/image.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

namespace sketchnav::io {
namespace {

using ::testing::StartsWith;

std::string Encode(const cv::Mat& img, const std::string& ext,
                   const std::vector<int>& params = {}) {
  std::vector<uint8_t> buf;
  EXPECT_TRUE(cv::imencode(ext, img, buf, params)) << ext;
  return std::string(buf.begin(), buf.end());
}

// A 37 x 23 picture with every grey level band, a colour patch and a diagonal.
cv::Mat Picture() {
  cv::Mat img(23, 37, CV_8UC3);
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      img.at<cv::Vec3b>(r, c) = cv::Vec3b(static_cast<uint8_t>(7 * c), static_cast<uint8_t>(11 * r),
                                          static_cast<uint8_t>(3 * (r + c)));
    }
  }
  cv::line(img, {0, 0}, {36, 22}, cv::Scalar(0, 0, 0), 2);
  return img;
}

cv::Mat Grey(const cv::Mat& bgr) {
  cv::Mat g;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  return g;
}

// What the raster input computed with OpenCV before lib/io: imdecode(IMREAD_UNCHANGED), 16 -> 8
// bit, BGR2GRAY, alpha over white.
cv::Mat OpenCvGrey(const std::string& bytes) {
  const cv::Mat buf(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data()));
  cv::Mat img = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
  if (img.depth() == CV_16U) img.convertTo(img, CV_8U, 1.0 / 257.0);
  if (img.channels() == 1) return img;
  cv::Mat grey;
  if (img.channels() == 3) {
    cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
    return grey;
  }
  cv::Mat bgra[4];
  cv::split(img, bgra);
  cv::Mat bgr;
  cv::merge(bgra, 3, bgr);
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::Mat inv_alpha;
  cv::subtract(cv::Scalar(255), bgra[3], inv_alpha);
  cv::multiply(grey, bgra[3], grey, 1.0 / 255.0);
  cv::add(grey, inv_alpha, grey);
  return grey;
}

cv::Mat AsMat(const Image& grey) {
  EXPECT_EQ(grey.channels, 1);
  EXPECT_EQ(grey.bit_depth, 8);
  return cv::Mat(grey.height, grey.width, CV_8U, const_cast<uint8_t*>(grey.samples8.data()))
      .clone();
}

int MaxDifference(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return 1000;
  double max = 0.0;
  cv::minMaxLoc(cv::abs(a - b) + cv::abs(b - a), nullptr, &max);
  return static_cast<int>(max);
}

Image FromMat(const cv::Mat& m) {  // BGR(A) -> RGB(A)
  cv::Mat rgb;                     // not `= m`: cvtColor would then swap the channels of `m` itself
  if (m.channels() == 1) rgb = m;
  if (m.channels() == 3) cv::cvtColor(m, rgb, cv::COLOR_BGR2RGB);
  if (m.channels() == 4) cv::cvtColor(m, rgb, cv::COLOR_BGRA2RGBA);
  Image image;
  image.width = m.cols;
  image.height = m.rows;
  image.channels = m.channels();
  image.bit_depth = m.depth() == CV_16U ? 16 : 8;
  const size_t n = static_cast<size_t>(m.cols) * m.rows * m.channels();
  if (image.bit_depth == 8) {
    image.samples8.assign(rgb.data, rgb.data + n);
  } else {
    const auto* p = reinterpret_cast<const uint16_t*>(rgb.data);
    image.samples16.assign(p, p + n);
  }
  return image;
}

TEST(DecodeImage, GreyMatchesOpenCvForEveryFormat) {
  const cv::Mat colour = Picture();
  const cv::Mat grey = Grey(colour);
  cv::Mat grey16;
  grey.convertTo(grey16, CV_16U, 257.0);
  grey16 += 40;  // not a multiple of 257: the rounding of 16 -> 8 bit is exercised
  cv::Mat bgra;
  cv::cvtColor(colour, bgra, cv::COLOR_BGR2BGRA);
  for (int r = 0; r < bgra.rows; ++r) {
    for (int c = 0; c < bgra.cols; ++c) bgra.at<cv::Vec4b>(r, c)[3] = static_cast<uint8_t>(c * 7);
  }
  cv::Mat bgra16;
  bgra.convertTo(bgra16, CV_16U, 257.0);
  const std::vector<std::pair<std::string, std::string>> files = {
      {"grey png", Encode(grey, ".png")},
      {"colour png", Encode(colour, ".png")},
      {"16-bit grey png", Encode(grey16, ".png")},
      {"rgba png", Encode(bgra, ".png")},
      {"16-bit rgba png", Encode(bgra16, ".png")},
      {"grey jpeg", Encode(grey, ".jpg")},
      {"colour jpeg", Encode(colour, ".jpg")},
      {"progressive jpeg", Encode(colour, ".jpg", {cv::IMWRITE_JPEG_PROGRESSIVE, 1})},
      {"grey bmp", Encode(grey, ".bmp")},
      {"colour bmp", Encode(colour, ".bmp")},
      {"grey tiff", Encode(grey, ".tif")},
      {"colour tiff", Encode(colour, ".tif")},
      {"pgm", Encode(grey, ".pgm")},
      {"16-bit pgm", Encode(grey16, ".pgm")},
      {"ppm", Encode(colour, ".ppm")},
  };
  for (const auto& [name, bytes] : files) {
    const core::Result<Image> image = DecodeImage(bytes);
    ASSERT_TRUE(image.ok()) << name << ": " << image.status().ToString();
    EXPECT_EQ(image->width, 37) << name;
    EXPECT_EQ(image->height, 23) << name;
    // Bit for bit, as before (alpha over white included).
    EXPECT_EQ(MaxDifference(AsMat(ToGrey8(*image)), OpenCvGrey(bytes)), 0) << name;
  }
}

// The seeds of the image fuzz target, one per variant the decoders handle (palette + tRNS +
// Adam7 PNG, V4 bit-field BMP with alpha, 1-bit BMP, plain and raw PBM / PGM / PPM, ...): each is
// the same 8 x 6 drawing of a room, so its walls come out dark whatever the format.
TEST(DecodeImage, EverySeedOfTheFuzzCorpusDecodes) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(SKETCHNAV_SOURCE_DIR) / "tests/fuzz/corpus/image";
  auto slurp = [](const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const core::Result<Image> reference = DecodeImage(slurp(dir / "grey.png"));
  ASSERT_TRUE(reference.ok());
  int decoded = 0;
  // Named, not listed from the folder: findings added there later may be refusals.
  for (const char* seed :
       {"bitfields-alpha.bmp", "colour-progressive.jpg", "colour.ppm", "colour.tif", "colour24.bmp",
        "grey.jpg", "grey.pgm", "grey.png", "grey16.pgm", "grey16.png", "grey8.bmp", "mono.bmp",
        "palette-trns-interlaced.png", "plain.pbm", "plain.pgm", "plain.ppm", "raw.pbm",
        "rgba.png"}) {
    const fs::path path = dir / seed;
    const core::Result<Image> image = DecodeImage(slurp(path));
    ASSERT_TRUE(image.ok()) << path.filename() << ": " << image.status().ToString();
    EXPECT_EQ(image->width, 8) << path.filename();
    EXPECT_EQ(image->height, 6) << path.filename();
    const cv::Mat grey = AsMat(ToGrey8(*image));
    const cv::Mat expected = AsMat(*reference);
    // Wall pixels (0 in the reference) stay dark: < 128. The seeds with alpha make columns 0..3
    // fully transparent (white over paper) and columns 4..7 at least half opaque.
    const std::string name = seed;
    const int first_col = name.find("alpha") != std::string::npos || name == "rgba.png" ? 4 : 0;
    for (int r = 0; r < 6; ++r) {
      for (int c = first_col; c < 8; ++c) {
        if (expected.at<uint8_t>(r, c) != 0) continue;
        EXPECT_LT(grey.at<uint8_t>(r, c), 128) << name << " (" << c << ", " << r << ")";
      }
    }
    ++decoded;
  }
  EXPECT_EQ(decoded, 18);
}

TEST(DecodeImage, KeepsChannelsAndDepthAsStored) {
  const cv::Mat colour = Picture();
  cv::Mat grey16;
  Grey(colour).convertTo(grey16, CV_16U, 257.0);
  const core::Result<Image> g16 = DecodeImage(Encode(grey16, ".png"));
  ASSERT_TRUE(g16.ok());
  EXPECT_EQ(g16->channels, 1);
  EXPECT_EQ(g16->bit_depth, 16);
  EXPECT_EQ(g16->samples16[0], grey16.at<uint16_t>(0, 0));
  const core::Result<Image> rgb = DecodeImage(Encode(colour, ".png"));
  ASSERT_TRUE(rgb.ok());
  EXPECT_EQ(rgb->channels, 3);
  const cv::Vec3b bgr = colour.at<cv::Vec3b>(0, 5);
  EXPECT_EQ(rgb->samples8[15], bgr[2]);  // pixel (5, 0), red first
  EXPECT_EQ(rgb->samples8[17], bgr[0]);
  // A grey-palette BMP (OpenCV writes 8-bit grey as one) decodes to one channel.
  const core::Result<Image> bmp = DecodeImage(Encode(Grey(colour), ".bmp"));
  ASSERT_TRUE(bmp.ok());
  EXPECT_EQ(bmp->channels, 1);
}

TEST(DecodeImage, NetpbmPlainRawAndMaxval) {
  // PBM: 1 is black. Plain PGM with maxval 15: v * 255 / 15.
  const core::Result<Image> pbm = DecodeImage("P1\n# c\n3 2\n101\n0 1 0\n");
  ASSERT_TRUE(pbm.ok()) << pbm.status().ToString();
  EXPECT_EQ(pbm->samples8, (std::vector<uint8_t>{0, 255, 0, 255, 0, 255}));
  const core::Result<Image> pgm = DecodeImage("P2 2 1 15 15 5\n");
  ASSERT_TRUE(pgm.ok()) << pgm.status().ToString();
  EXPECT_EQ(pgm->samples8, (std::vector<uint8_t>{255, 85}));
  const core::Result<Image> p4 = DecodeImage(std::string("P4\n10 1\n\xC0\x40", 10));
  ASSERT_TRUE(p4.ok()) << p4.status().ToString();
  EXPECT_EQ(p4->samples8, (std::vector<uint8_t>{0, 0, 255, 255, 255, 255, 255, 255, 255, 0}));
  const core::Result<Image> deep = DecodeImage(std::string("P5 1 1 1023\n\x03\xff", 14));
  ASSERT_TRUE(deep.ok()) << deep.status().ToString();
  EXPECT_EQ(deep->bit_depth, 16);
  EXPECT_EQ(deep->samples16[0], 65535);
}

TEST(EncodePng, BytesIdenticalToOpenCv) {
  const cv::Mat colour = Picture();
  cv::Mat bgra;
  cv::cvtColor(colour, bgra, cv::COLOR_BGR2BGRA);
  cv::Mat labels(23, 37, CV_16U);
  for (int r = 0; r < labels.rows; ++r) {
    for (int c = 0; c < labels.cols; ++c)
      labels.at<uint16_t>(r, c) = static_cast<uint16_t>(r * 300 + c);
  }
  for (const cv::Mat& m : {Grey(colour), colour, bgra, labels}) {
    const core::Result<std::string> fast = EncodePng(FromMat(m), PngEffort::kFast);
    ASSERT_TRUE(fast.ok());
    EXPECT_EQ(*fast, Encode(m, ".png")) << m.channels() << " channels";
    const core::Result<std::string> small = EncodePng(FromMat(m), PngEffort::kSmallest);
    ASSERT_TRUE(small.ok());
    EXPECT_EQ(*small, Encode(m, ".png", {cv::IMWRITE_PNG_COMPRESSION, 9}));
  }
  const core::Result<std::string> pgm = EncodePgm(FromMat(Grey(colour)));
  ASSERT_TRUE(pgm.ok());
  EXPECT_EQ(*pgm, Encode(Grey(colour), ".pgm", {cv::IMWRITE_PXM_BINARY, 1}));
  EXPECT_EQ(EncodePng(Image()).status().code(), core::ErrorCode::kInternal);
  EXPECT_EQ(EncodePgm(FromMat(colour)).status().code(), core::ErrorCode::kInternal);
}

TEST(DecodeImage, CorruptDataIsOneError) {
  const cv::Mat grey = Grey(Picture());
  // PNG: complete chunks, but the compressed pixel data is garbage.
  std::string png = Encode(grey, ".png");
  const size_t idat = png.find("IDAT");
  ASSERT_NE(idat, std::string::npos);
  for (size_t i = idat + 6; i < idat + 30; ++i) png[i] = static_cast<char>(png[i] ^ 0x5a);
  core::Result<Image> r = DecodeImage(png);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), core::ErrorCode::kBadInput);
  EXPECT_THAT(r.status().message(), StartsWith("cannot decode the PNG image: "));
  // JPEG: the entropy-coded data cut short (the end-of-image marker kept): libjpeg would fill the
  // rest with grey and warn; that is an error here.
  const std::string jpg = Encode(Picture(), ".jpg");
  const size_t sos = jpg.find("\xFF\xDA");
  ASSERT_NE(sos, std::string::npos);
  const std::string cut = jpg.substr(0, sos + 40) + "\xFF\xD9";
  r = DecodeImage(cut);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), StartsWith("cannot decode the JPEG image: "));
  // PGM: a sample above maxval.
  EXPECT_EQ(DecodeImage("P2 2 1 15 15 16\n").status().message(),
            "cannot decode the PGM/PPM image: sample 16 above maxval 15");
  EXPECT_EQ(DecodeImage("P2 2 1 15 15\n").status().message(),
            "cannot decode the PGM/PPM image: sample 1 of 2 is missing or not a number");
  // BMP: RLE is refused by name.
  std::string bmp = Encode(grey, ".bmp");
  bmp[30] = 1;
  EXPECT_EQ(DecodeImage(bmp).status().message(),
            "cannot decode the BMP image: RLE compression is not supported (save the plan as PNG "
            "or uncompressed BMP)");
  // Header errors are ReadImageHeader's.
  EXPECT_EQ(DecodeImage(png.substr(0, png.size() - 20)).status().message(),
            "truncated PNG: the file ends before its IEND chunk");
  EXPECT_EQ(DecodeImage("hello").status().message(),
            "not an image (PNG, JPEG, BMP, TIFF, PGM/PPM or a map_server YAML expected)");
  // TIFF: a strip offset pointing into the header's own bytes decodes as garbage or fails, never
  // crashes; a directory that lies about its size fails.
  std::string tif = Encode(grey, ".tif");
  for (size_t i = 8; i + 1 < tif.size() && i < 40; ++i) tif[i] = static_cast<char>(tif[i] ^ 0x33);
  r = DecodeImage(tif);
  if (!r.ok()) {
    EXPECT_EQ(r.status().code(), core::ErrorCode::kBadInput);
  }
}

TEST(DecodeImage, PixelLimitBeforeDecoding) {
  DecodeOptions small;
  small.max_pixels = 100;
  const core::Result<Image> r = DecodeImage(Encode(Grey(Picture()), ".png"), small);
  EXPECT_EQ(r.status().message(), "image is 37 x 23 px, above the limit of 100 pixels");
  EXPECT_EQ(DecodeImage("P5 0 4 255\n").status().message(), "image is empty (0 x 4 px)");
}

TEST(ToGrey8, LumaAndAlphaOverWhite) {
  Image rgba;
  rgba.width = 3;
  rgba.height = 1;
  rgba.channels = 4;
  rgba.samples8 = {255, 0, 0, 255, /**/ 0, 0, 0, 0, /**/ 0, 0, 0, 128};
  const Image g = ToGrey8(rgba);
  // Red: (9798 * 255 + 2^14) >> 15 = 76; transparent black: white; half-transparent black: 127.
  EXPECT_EQ(g.samples8, (std::vector<uint8_t>{76, 255, 127}));
  Image grey16;
  grey16.width = 2;
  grey16.height = 1;
  grey16.bit_depth = 16;
  grey16.samples16 = {128, 129};  // 128 / 257 = 0.498, 129 / 257 = 0.502
  EXPECT_EQ(ToGrey8(grey16).samples8, (std::vector<uint8_t>{0, 1}));
}

}  // namespace
}  // namespace sketchnav::io
