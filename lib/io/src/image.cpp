#include "sketchnav/io/image.hpp"

#include <cmath>
#include <string>

#include "codecs.hpp"

namespace sketchnav::io {

namespace internal {

core::Status DecodeError(ImageFormat format, const std::string& reason) {
  return core::BadInput(std::string("cannot decode the ") + ImageFormatName(format) +
                        " image: " + reason);
}

}  // namespace internal

namespace {

// The fixed-point BGR2GRAY weights of OpenCV 4 for 8-bit images (0.299, 0.587, 0.114 times 2^15),
// checked against cv::cvtColor bit for bit (tests/unit/io/image_test.cpp).
constexpr int kR2Y = 9798;
constexpr int kG2Y = 19235;
constexpr int kB2Y = 3735;

inline uint8_t Luma(int r, int g, int b) {
  return static_cast<uint8_t>((r * kR2Y + g * kG2Y + b * kB2Y + (1 << 14)) >> 15);
}

// grey * a / 255 rounded (computed in float as cv::multiply with scale 1/255 did), then
// + (255 - a) saturated: `grey` over white with opacity `a`.
inline uint8_t OverWhite(int grey, int a) {
  const float scaled =
      static_cast<float>(1.0 / 255.0) * static_cast<float>(grey) * static_cast<float>(a);
  const int v = static_cast<int>(std::lrint(scaled)) + (255 - a);
  return static_cast<uint8_t>(v > 255 ? 255 : v);
}

}  // namespace

bool Image::Consistent() const {
  if (width <= 0 || height <= 0 || channels < 1 || channels > 4) return false;
  const size_t n =
      static_cast<size_t>(width) * static_cast<size_t>(height) * static_cast<size_t>(channels);
  if (bit_depth == 8) return samples8.size() == n && samples16.empty();
  if (bit_depth == 16) return samples16.size() == n && samples8.empty();
  return false;
}

core::Result<Image> DecodeImage(const std::string& bytes, const DecodeOptions& options) {
  SKETCHNAV_ASSIGN_OR_RETURN(const ImageHeader header, ReadImageHeader(bytes));
  const int64_t w = header.width;
  const int64_t h = header.height;
  if (w <= 0 || h <= 0) {
    return core::BadInput("image is empty (" + std::to_string(w) + " x " + std::to_string(h) +
                          " px)");
  }
  if (w > 65535 || h > 65535 || w > options.max_pixels / h || w * h > options.max_pixels) {
    return core::BadInput("image is " + std::to_string(w) + " x " + std::to_string(h) +
                          " px, above the limit of " + std::to_string(options.max_pixels) +
                          " pixels");
  }
  core::Result<Image> image = core::InternalError("unreachable");
  switch (header.format) {
    case ImageFormat::kPng:
      image = internal::DecodePng(bytes, options);
      break;
    case ImageFormat::kJpeg:
      image = internal::DecodeJpeg(bytes, options);
      break;
    case ImageFormat::kBmp:
      image = internal::DecodeBmp(bytes, options);
      break;
    case ImageFormat::kTiff:
      image = internal::DecodeTiff(bytes, options);
      break;
    case ImageFormat::kPnm:
      image = internal::DecodePnm(bytes, options);
      break;
  }
  if (!image.ok()) return image.status();
  SKETCHNAV_CHECK(image->Consistent());
  if (image->width != w || image->height != h) {
    return core::BadInput("decoded size " + std::to_string(image->width) + " x " +
                          std::to_string(image->height) + " differs from the header's " +
                          std::to_string(w) + " x " + std::to_string(h));
  }
  return image;
}

Image ToGrey8(const Image& image) {
  SKETCHNAV_CHECK(image.Consistent());
  const size_t n = static_cast<size_t>(image.width) * static_cast<size_t>(image.height);
  const int c = image.channels;
  Image out;
  out.width = image.width;
  out.height = image.height;
  out.channels = 1;
  out.bit_depth = 8;
  out.samples8.resize(n);
  // 16 -> 8 bit: v / 257 never falls on .5, so (v + 128) / 257 is the rounded quotient.
  auto sample = [&image](size_t i) -> int {
    return image.bit_depth == 8 ? image.samples8[i] : (image.samples16[i] + 128) / 257;
  };
  for (size_t p = 0; p < n; ++p) {
    const size_t i = p * static_cast<size_t>(c);
    int grey = c >= 3 ? Luma(sample(i), sample(i + 1), sample(i + 2)) : sample(i);
    if (c == 2 || c == 4) grey = OverWhite(grey, sample(i + static_cast<size_t>(c) - 1));
    out.samples8[p] = static_cast<uint8_t>(grey);
  }
  return out;
}

core::Result<std::string> EncodePgm(const Image& image) {
  if (!image.Consistent() || image.channels != 1 || image.bit_depth != 8) {
    return core::InternalError("EncodePgm: the image is empty, inconsistent or not 8-bit grey");
  }
  std::string out =
      "P5\n" + std::to_string(image.width) + " " + std::to_string(image.height) + "\n255\n";
  out.append(reinterpret_cast<const char*>(image.samples8.data()), image.samples8.size());
  return out;
}

}  // namespace sketchnav::io
