#include "sketchnav/sketch/labels.hpp"

#include "sketchnav/io/image.hpp"

namespace sketchnav::sketch {

namespace {

// A bound on a label file's pixels before they are allocated: 2^31 (4 GiB of 16-bit labels), far
// above any plan's and below what a forged 65535 x 65535 header would ask for.
constexpr int64_t kMaxLabelPixels = int64_t{1} << 31;

}  // namespace

core::Result<std::string> EncodeLabelsPng(const LabelImage& labels) {
  if (labels.width <= 0 || labels.height <= 0 ||
      labels.pixels.size() != static_cast<size_t>(labels.width) * labels.height) {
    return core::InternalError("label image is empty or inconsistent");
  }
  io::Image image;
  image.width = labels.width;
  image.height = labels.height;
  image.channels = 1;
  image.bit_depth = 16;
  image.samples16 = labels.pixels;
  return io::EncodePng(image, io::PngEffort::kFast);
}

core::Result<LabelImage> DecodeLabelsPng(const std::string& bytes, const std::string& source) {
  io::DecodeOptions options;
  options.max_pixels = kMaxLabelPixels;
  core::Result<io::Image> image = io::DecodeImage(bytes, options);
  if (!image.ok()) {
    return core::BadInput("not a readable PNG label image").WithFile(source);
  }
  if (image->channels != 1) {
    return core::BadInput("label image must have one channel").WithFile(source);
  }
  LabelImage out;
  out.width = image->width;
  out.height = image->height;
  if (image->bit_depth == 16) {
    out.pixels = std::move(image->samples16);
  } else {
    out.pixels.assign(image->samples8.begin(), image->samples8.end());
  }
  return out;
}

LabelImage RemapLabels(const LabelImage& labels, const std::vector<int>& mapping) {
  LabelImage out = labels;
  for (uint16_t& v : out.pixels) {
    if (v == 0) continue;
    const size_t i = static_cast<size_t>(v) - 1;
    v = (i < mapping.size() && mapping[i] >= 0) ? static_cast<uint16_t>(mapping[i] + 1) : 0;
  }
  return out;
}

}  // namespace sketchnav::sketch
