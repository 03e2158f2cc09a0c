#pragma once
/// @file
/// Image files: headers read without decoding, decoding of PNG, JPEG, BMP, TIFF and PGM/PPM/PBM
/// into plain pixel buffers, conversion to 8-bit grey, and PNG / binary PGM encoding.
///
/// PNG goes through libpng, JPEG through libjpeg-turbo, TIFF through libtiff; BMP and PGM/PPM/PBM
/// are decoded here. No codec header and no OpenCV type appears in this header. Every input is
/// untrusted: a truncated, corrupt or oversized file gives one BadInput Status and the codecs'
/// own diagnostics are swallowed (nothing is printed). All functions are deterministic and
/// thread-safe (no global state is touched).

#include <cstdint>
#include <string>
#include <vector>

#include "sketchnav/core/status.hpp"

namespace sketchnav::io {

/// Image container formats recognised from their first bytes.
enum class ImageFormat { kPng, kJpeg, kBmp, kTiff, kPnm };

/// "PNG", "JPEG", "BMP", "TIFF" or "PGM/PPM" (PBM included), as used in messages.
const char* ImageFormatName(ImageFormat format);

/// What a header says, before any decoding.
struct ImageHeader {
  ImageFormat format = ImageFormat::kPng;
  int64_t width = 0;   ///< Pixels, as the header states them (not yet checked against limits).
  int64_t height = 0;  ///< Pixels.
};

/// Reads width x height from the header of a PNG (IHDR), JPEG (SOFn), BMP, TIFF (first IFD) or
/// PGM/PPM/PBM, and checks that the file is complete (PNG: chunks up to IEND; JPEG: an EOI marker
/// after the first scan; BMP / binary PNM: enough pixel bytes; TIFF: strips inside the file).
/// Errors (BadInput, without a file name): not an image, truncated, corrupt header, BigTIFF.
core::Result<ImageHeader> ReadImageHeader(const std::string& bytes);

/// A decoded image: interleaved samples, rows top to bottom, no padding between rows.
/// Exactly one of `samples8` / `samples16` holds width * height * channels samples, the one of
/// `bit_depth`.
struct Image {
  int width = 0;                    ///< Pixels, > 0 in a decoded image.
  int height = 0;                   ///< Pixels, > 0 in a decoded image.
  int channels = 1;                 ///< 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA (in that order).
  int bit_depth = 8;                ///< 8 or 16 bits per sample.
  std::vector<uint8_t> samples8;    ///< The samples when bit_depth == 8.
  std::vector<uint16_t> samples16;  ///< The samples when bit_depth == 16 (native byte order).

  /// True when the sizes, channel count, depth and sample count agree and the image is not empty.
  bool Consistent() const;
};

/// Limits applied before any pixel memory is allocated.
struct DecodeOptions {
  /// Largest width * height accepted. Default 50 megapixels (the default of
  /// `sketch2graph --max-pixels`); valid range [1, 65535^2]. Raise it for huge scans only: a
  /// decoded 16-bit RGBA image takes 8 bytes per pixel.
  int64_t max_pixels = 50'000'000;
};

/// Decodes a PNG, JPEG, BMP, TIFF or PGM/PPM/PBM file (format sniffed from the bytes) as stored:
/// - PNG: grey, grey + alpha, RGB or RGBA at 8 or 16 bits; palettes become RGB, tRNS becomes
///   alpha, 1/2/4-bit grey becomes 8-bit, interlacing is undone.
/// - JPEG: grey or RGB (8 bit); CMYK / YCCK (Adobe, inverted) becomes RGB. Any libjpeg warning
///   (corrupt or missing entropy-coded data) is an error, not a grey patch.
/// - BMP: 1/4/8-bit palettes (all-grey palettes give grey), 16/24/32-bit RGB, bit fields
///   (BITFIELDS, V4/V5 alpha masks give alpha), bottom-up or top-down. RLE is refused.
/// - TIFF: the first directory, any photometric interpretation libtiff's RGBA interface reads,
///   as RGBA (16-bit samples keep their high byte).
/// - PGM/PPM/PBM, ASCII or binary: samples scaled from maxval to 255 (maxval <= 255: floor of
///   v * 255 / maxval) or to 65535 (maxval > 255); PBM 1 = black.
/// Errors (BadInput, without a file name): those of ReadImageHeader; width or height 0, above
/// 65535, or width * height above `options.max_pixels`; corrupt data; unsupported variants.
core::Result<Image> DecodeImage(const std::string& bytes, const DecodeOptions& options = {});

/// The image as 8-bit grey (channels 1, bit_depth 8):
/// - 16-bit samples become round(v / 257);
/// - RGB becomes (9798 R + 19235 G + 3735 B + 2^14) >> 15 (ITU-R BT.601 luma in the fixed point
///   of OpenCV 4's BGR2GRAY, so results match OpenCV's bit for bit);
/// - alpha is composited over white (paper): round(grey * a / 255) + 255 - a, saturated.
/// Precondition: `image.Consistent()`.
Image ToGrey8(const Image& image);

/// How hard the PNG encoder works. Both settings are deterministic: the same pixels give the same
/// bytes (with Debian 12's libpng 1.6 and zlib 1.2.13).
enum class PngEffort {
  /// zlib level 1, run-length strategy, the Sub filter on every row: fast, good on flat pictures.
  kFast,
  /// zlib level 9, default strategy, libpng's adaptive filter choice: small committed files.
  kSmallest,
};

/// Encodes an 8- or 16-bit grey, grey + alpha, RGB or RGBA image as a non-interlaced PNG with no
/// ancillary chunks. Errors: InternalError when the image is not Consistent() or libpng fails.
core::Result<std::string> EncodePng(const Image& image, PngEffort effort = PngEffort::kFast);

/// Encodes an 8-bit grey image as binary PGM ("P5\n<w> <h>\n255\n" then the rows).
/// Errors: InternalError when the image is not Consistent(), not 1 channel or not 8 bit.
core::Result<std::string> EncodePgm(const Image& image);

}  // namespace sketchnav::io
