#pragma once
/// @file
/// The decoders behind io::DecodeImage, one per format (private to lib/io). Each is called only
/// after ReadImageHeader accepted the bytes and the header's size passed the limits, and each
/// still checks what it reads itself: it must not crash, hang or over-allocate on any input.

#include <string>

#include "sketchnav/core/status.hpp"
#include "sketchnav/io/image.hpp"

namespace sketchnav::io::internal {

/// libpng. 16-bit samples in native byte order.
core::Result<Image> DecodePng(const std::string& bytes, const DecodeOptions& options);
/// libjpeg-turbo.
core::Result<Image> DecodeJpeg(const std::string& bytes, const DecodeOptions& options);
/// libtiff's RGBA interface, first directory.
core::Result<Image> DecodeTiff(const std::string& bytes, const DecodeOptions& options);
/// Own decoder: uncompressed and bit-field BMPs.
core::Result<Image> DecodeBmp(const std::string& bytes, const DecodeOptions& options);
/// Own decoder: P1..P6.
core::Result<Image> DecodePnm(const std::string& bytes, const DecodeOptions& options);

/// The BadInput message for a decoder of `format` that failed for `reason`:
/// "cannot decode the PNG image: <reason>".
core::Status DecodeError(ImageFormat format, const std::string& reason);

}  // namespace sketchnav::io::internal
