// BMP (Windows DIB and OS/2 1.x headers). Every offset and count of the file is checked against
// its size before use.
#include <cstdint>
#include <string>
#include <vector>

#include "bytes.hpp"
#include "codecs.hpp"

namespace sketchnav::io::internal {

namespace {

constexpr uint32_t kBiRgb = 0;
constexpr uint32_t kBiRle8 = 1;
constexpr uint32_t kBiRle4 = 2;
constexpr uint32_t kBiBitfields = 3;
constexpr uint32_t kBiAlphaBitfields = 6;

// One channel of a bit-field pixel: its mask, shifted down and scaled to 0..255.
struct Field {
  uint32_t mask = 0;
  int shift = 0;
  uint32_t max = 0;  // mask >> shift

  explicit Field(uint32_t m) : mask(m) {
    if (mask == 0) return;
    while (((mask >> shift) & 1u) == 0) ++shift;
    max = mask >> shift;
  }
  uint8_t Get(uint32_t px) const {
    if (max == 0) return 0;
    const uint64_t v = (px & mask) >> shift;
    return static_cast<uint8_t>((v * 255 + max / 2) / max);
  }
};

struct Layout {
  int64_t width = 0;
  int64_t height = 0;  // positive
  bool top_down = false;
  int bpp = 0;
  uint32_t compression = kBiRgb;
  uint32_t data_offset = 0;
  size_t palette_at = 0;
  size_t palette_entry = 4;  // bytes per palette entry (3 for OS/2 1.x)
  size_t palette_size = 0;
  uint32_t masks[4] = {0, 0, 0, 0};  // R, G, B, A
};

core::Status Corrupt(const std::string& why) { return DecodeError(ImageFormat::kBmp, why); }

core::Result<Layout> ReadLayout(const std::string& b) {
  Layout l;
  if (b.size() < 26) return Corrupt("the file ends inside its header");
  l.data_offset = Le32(b, 10);
  const uint32_t dib = Le32(b, 14);
  if (dib == 12) {
    l.width = Le16(b, 18);
    l.height = Le16(b, 20);
    l.bpp = Le16(b, 24);
    l.palette_entry = 3;
  } else if (dib >= 40 && dib <= 124) {
    if (b.size() < 14 + static_cast<size_t>(dib)) return Corrupt("the file ends inside its header");
    l.width = static_cast<int32_t>(Le32(b, 18));
    const int64_t h = static_cast<int32_t>(Le32(b, 22));
    l.top_down = h < 0;
    l.height = h < 0 ? -h : h;
    l.bpp = Le16(b, 28);
    l.compression = Le32(b, 30);
  } else {
    return Corrupt("unknown header size " + std::to_string(dib));
  }
  if (l.compression == kBiRle8 || l.compression == kBiRle4) {
    return Corrupt("RLE compression is not supported (save the plan as PNG or uncompressed BMP)");
  }
  const bool fields = l.compression == kBiBitfields || l.compression == kBiAlphaBitfields;
  if (l.compression != kBiRgb && !fields) {
    return Corrupt("compression " + std::to_string(l.compression) + " is not supported");
  }
  const bool bpp_ok = fields ? (l.bpp == 16 || l.bpp == 32)
                             : (l.bpp == 1 || l.bpp == 4 || l.bpp == 8 || l.bpp == 16 ||
                                l.bpp == 24 || l.bpp == 32);
  if (!bpp_ok) return Corrupt(std::to_string(l.bpp) + " bits per pixel is not supported");
  size_t after_header = 14 + static_cast<size_t>(dib);
  if (fields) {
    // The masks follow a 40-byte header, or are part of a longer one, at offset 54 either way.
    const bool alpha = l.compression == kBiAlphaBitfields || dib >= 56;
    const size_t n = alpha ? 4 : 3;
    if (b.size() < 54 + 4 * n) return Corrupt("the file ends inside its bit masks");
    for (size_t i = 0; i < n; ++i) l.masks[i] = Le32(b, 54 + 4 * i);
    if (dib == 40) after_header += 4 * n;
  } else if (l.bpp == 16) {
    l.masks[0] = 0x7C00;  // 5-5-5
    l.masks[1] = 0x03E0;
    l.masks[2] = 0x001F;
  } else if (l.bpp <= 8) {
    uint32_t colours = dib >= 40 ? Le32(b, 46) : 0;
    const uint32_t full = 1u << l.bpp;
    if (colours == 0 || colours > full) colours = full;
    l.palette_at = after_header;
    l.palette_size = colours;
    if (l.palette_at + l.palette_entry * colours > b.size()) {
      return Corrupt("the file ends inside its palette");
    }
  }
  return l;
}

}  // namespace

core::Result<Image> DecodeBmp(const std::string& b, const DecodeOptions& options) {
  SKETCHNAV_ASSIGN_OR_RETURN(const Layout l, ReadLayout(b));
  if (l.width <= 0 || l.height <= 0 || l.width > 65535 || l.height > 65535 ||
      l.width * l.height > options.max_pixels) {
    return Corrupt("bad image size " + std::to_string(l.width) + " x " + std::to_string(l.height));
  }
  const int64_t stride = ((l.width * l.bpp + 31) / 32) * 4;
  if (static_cast<int64_t>(l.data_offset) + stride * l.height > static_cast<int64_t>(b.size())) {
    return Corrupt("the file ends before its last pixel row");
  }
  // Palette images whose colours are all grey decode to grey.
  bool grey = l.palette_size > 0;
  for (size_t i = 0; i < l.palette_size; ++i) {
    const size_t at = l.palette_at + i * l.palette_entry;
    grey = grey && U8(b, at) == U8(b, at + 1) && U8(b, at + 1) == U8(b, at + 2);
  }
  const bool alpha = l.masks[3] != 0;
  Image image;
  image.width = static_cast<int>(l.width);
  image.height = static_cast<int>(l.height);
  image.channels = grey ? 1 : alpha ? 4 : 3;
  image.bit_depth = 8;
  image.samples8.resize(static_cast<size_t>(l.width * l.height) * image.channels);
  const Field fields[4] = {Field(l.masks[0]), Field(l.masks[1]), Field(l.masks[2]),
                           Field(l.masks[3])};
  const size_t c = static_cast<size_t>(image.channels);
  for (int64_t y = 0; y < l.height; ++y) {
    const size_t row =
        l.data_offset + static_cast<size_t>((l.top_down ? y : l.height - 1 - y) * stride);
    uint8_t* out = image.samples8.data() + static_cast<size_t>(y * l.width) * c;
    for (int64_t x = 0; x < l.width; ++x, out += c) {
      if (l.bpp <= 8) {
        const size_t bit = static_cast<size_t>(x * l.bpp);
        const int shift = 8 - l.bpp - static_cast<int>(bit % 8);
        const uint32_t index = (U8(b, row + bit / 8) >> shift) & ((1u << l.bpp) - 1);
        if (index >= l.palette_size) {
          return Corrupt("pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                         ") uses colour " + std::to_string(index) + " of a palette of " +
                         std::to_string(l.palette_size));
        }
        const size_t at = l.palette_at + index * l.palette_entry;  // B, G, R
        out[0] = U8(b, at + 2);
        if (!grey) {
          out[1] = U8(b, at + 1);
          out[2] = U8(b, at);
        }
      } else if (l.bpp == 24 || (l.bpp == 32 && l.compression == kBiRgb)) {
        const size_t at = row + static_cast<size_t>(x * (l.bpp / 8));  // B, G, R[, unused]
        out[0] = U8(b, at + 2);
        out[1] = U8(b, at + 1);
        out[2] = U8(b, at);
      } else {
        const size_t at = row + static_cast<size_t>(x * (l.bpp / 8));
        const uint32_t px = l.bpp == 16 ? Le16(b, at) : Le32(b, at);
        for (size_t i = 0; i < c; ++i) out[i] = fields[i].Get(px);
      }
    }
  }
  return image;
}

}  // namespace sketchnav::io::internal
