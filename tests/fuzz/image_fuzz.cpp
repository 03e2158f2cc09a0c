// Fuzz target: the image codecs of lib/io on raw bytes (PNG, JPEG, BMP, TIFF, PGM/PPM/PBM; the
// format is sniffed from the bytes as sketch2graph does). DecodeImage either refuses with a
// BadInput Status or returns an image the size its header gives, within the pixel limit; the
// image converts to grey; an 8- or 16-bit image survives a PNG round trip unchanged.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.hpp"
#include "sketchnav/io/image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sketchnav;
  const std::string bytes = fuzz::Bytes(data, size);
  io::DecodeOptions options;
  options.max_pixels = 1 << 20;  // keeps a run's memory small; the limit is exercised
  const core::Result<io::Image> image = io::DecodeImage(bytes, options);
  if (!image.ok()) {
    fuzz::Expect(image.status().code() == core::ErrorCode::kBadInput, "refusals are BadInput");
    return 0;
  }
  fuzz::Expect(image->Consistent(), "a decoded image is consistent");
  fuzz::Expect(static_cast<int64_t>(image->width) * image->height <= options.max_pixels,
               "a decoded image is within the pixel limit");
  const core::Result<io::ImageHeader> header = io::ReadImageHeader(bytes);
  fuzz::Expect(header.ok() && header->width == image->width && header->height == image->height,
               "a decoded image has its header's size");
  const io::Image grey = io::ToGrey8(*image);
  fuzz::Expect(grey.Consistent() && grey.channels == 1 && grey.width == image->width,
               "ToGrey8 gives an 8-bit grey image of the same size");
  const core::Result<std::string> png = io::EncodePng(*image);
  fuzz::Expect(png.ok(), "a decoded image encodes as PNG");
  const core::Result<io::Image> again = io::DecodeImage(*png, options);
  fuzz::Expect(again.ok() && again->channels == image->channels &&
                   again->bit_depth == image->bit_depth && again->samples8 == image->samples8 &&
                   again->samples16 == image->samples16,
               "PNG round trip keeps every sample");
  return 0;
}
