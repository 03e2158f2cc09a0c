#include <cctype>
#include <cstdlib>
#include <string>
#include <vector>

#include "bytes.hpp"
#include "sketchnav/io/image.hpp"

namespace sketchnav::io {

namespace {

using core::BadInput;
using core::Result;
using core::Status;
using internal::Be16;
using internal::Be32;
using internal::Le16;
using internal::Le32;
using internal::ProductExceeds;

Result<ImageHeader> PngHeader(const std::string& b) {
  // Signature (8), then IHDR: length (4) "IHDR" (4) width (4) height (4) ...
  if (b.size() < 33 || b.compare(12, 4, "IHDR") != 0) {
    return BadInput("truncated PNG: the file ends inside its header");
  }
  ImageHeader h;
  h.format = ImageFormat::kPng;
  h.width = Be32(b, 16);
  h.height = Be32(b, 20);
  // libpng reports a truncated file on stderr only; walk the chunks so that truncation is ours.
  size_t pos = 8;
  while (true) {
    if (pos + 12 > b.size()) return BadInput("truncated PNG: the file ends before its IEND chunk");
    const uint64_t len = Be32(b, pos);
    if (pos + 12 + len > b.size()) {
      return BadInput("truncated PNG: the file ends before its IEND chunk");
    }
    if (b.compare(pos + 4, 4, "IEND") == 0) break;
    pos += static_cast<size_t>(12 + len);
  }
  return h;
}

bool IsSof(uint8_t m) { return m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC; }

Result<ImageHeader> JpegHeader(const std::string& b) {
  const Status truncated = BadInput("truncated JPEG: the file ends before its end-of-image marker");
  ImageHeader h;
  h.format = ImageFormat::kJpeg;
  bool have_size = false;
  size_t pos = 2;
  while (true) {
    // Fill bytes (0xFF) may precede a marker.
    while (pos < b.size() && static_cast<uint8_t>(b[pos]) == 0xFF && pos + 1 < b.size() &&
           static_cast<uint8_t>(b[pos + 1]) == 0xFF) {
      ++pos;
    }
    if (pos + 2 > b.size()) return truncated;
    if (static_cast<uint8_t>(b[pos]) != 0xFF) return BadInput("corrupt JPEG: marker expected");
    const uint8_t m = static_cast<uint8_t>(b[pos + 1]);
    pos += 2;
    if (m == 0xD8 || m == 0x01 || (m >= 0xD0 && m <= 0xD7)) continue;  // no length
    if (m == 0xD9) return truncated;                                   // EOI before any scan
    if (pos + 2 > b.size()) return truncated;
    const size_t len = Be16(b, pos);
    if (len < 2 || pos + len > b.size()) return truncated;
    if (IsSof(m)) {
      if (len < 7) return BadInput("corrupt JPEG: short frame header");
      h.height = Be16(b, pos + 3);
      h.width = Be16(b, pos + 5);
      have_size = true;
    }
    if (m == 0xDA) {  // start of scan: entropy-coded data follows
      if (!have_size) return BadInput("corrupt JPEG: scan before frame header");
      // In entropy-coded data 0xFF is followed by 0x00 or a restart marker, so the first
      // 0xFF 0xD9 after the first scan is the end of the image (EXIF thumbnails precede it).
      const size_t eoi = b.find("\xFF\xD9", pos + len);
      if (eoi == std::string::npos) return truncated;
      return h;
    }
    pos += len;
  }
}

Result<ImageHeader> BmpHeader(const std::string& b) {
  const Status truncated = BadInput("truncated BMP: the file ends before its last pixel row");
  if (b.size() < 26) return truncated;
  const uint32_t data_offset = Le32(b, 10);
  const uint32_t dib = Le32(b, 14);
  ImageHeader h;
  h.format = ImageFormat::kBmp;
  int64_t bpp = 0;
  int64_t compression = 0;
  if (dib == 12) {
    h.width = Le16(b, 18);
    h.height = Le16(b, 20);
    bpp = Le16(b, 24);
  } else if (dib >= 40) {
    if (b.size() < 34) return truncated;
    h.width = static_cast<int32_t>(Le32(b, 18));
    h.height = std::llabs(static_cast<int64_t>(static_cast<int32_t>(Le32(b, 22))));
    bpp = Le16(b, 28);
    compression = Le32(b, 30);
  } else {
    return BadInput("corrupt BMP: unknown header size " + std::to_string(dib));
  }
  if (h.width < 0) return BadInput("corrupt BMP: negative width");
  if (compression == 0 || compression == 3) {  // uncompressed rows
    // width < 2^31 and bpp < 2^16 keep row_bytes below 2^46.
    const int64_t row_bytes = ((h.width * bpp + 31) / 32) * 4;
    const int64_t available = static_cast<int64_t>(b.size()) - static_cast<int64_t>(data_offset);
    if (ProductExceeds(row_bytes, h.height, 1, available)) return truncated;
  } else if (data_offset >= b.size()) {
    return truncated;
  }
  return h;
}

Result<ImageHeader> TiffHeader(const std::string& b) {
  const Status truncated = BadInput("truncated TIFF: the file ends before its image data");
  const bool le = b[0] == 'I';
  auto u16 = [&](size_t i) { return le ? Le16(b, i) : Be16(b, i); };
  auto u32 = [&](size_t i) { return le ? Le32(b, i) : Be32(b, i); };
  if (b.size() < 8) return truncated;
  if (u16(2) == 43)
    return BadInput("BigTIFF is not supported; save the plan as classic TIFF or PNG");
  const uint64_t ifd = u32(4);
  if (ifd + 2 > b.size()) return truncated;
  const size_t n = u16(static_cast<size_t>(ifd));
  if (ifd + 2 + 12 * n > b.size()) return truncated;
  ImageHeader h;
  h.format = ImageFormat::kTiff;
  // Values of one entry (SHORT or LONG), inline or at an offset; empty if out of the file.
  auto values = [&](size_t entry) {
    std::vector<uint64_t> out;
    const uint16_t type = u16(entry + 2);
    const uint64_t count = u32(entry + 4);
    const uint64_t size = type == 3 ? 2 : 4;
    if ((type != 3 && type != 4) || count == 0 || count > (1u << 24)) return out;
    uint64_t at = entry + 8;
    if (count * size > 4) at = u32(entry + 8);
    if (at + count * size > b.size()) return out;
    for (uint64_t i = 0; i < count; ++i) {
      const size_t p = static_cast<size_t>(at + i * size);
      out.push_back(size == 2 ? u16(p) : u32(p));
    }
    return out;
  };
  std::vector<uint64_t> offsets;
  std::vector<uint64_t> counts;
  bool have_w = false;
  bool have_h = false;
  for (size_t i = 0; i < n; ++i) {
    const size_t e = static_cast<size_t>(ifd + 2 + 12 * i);
    const uint16_t tag = u16(e);
    if (tag == 256 || tag == 257) {
      const std::vector<uint64_t> v = values(e);
      if (v.empty()) return BadInput("corrupt TIFF: bad image size entry");
      (tag == 256 ? h.width : h.height) = static_cast<int64_t>(v[0]);
      (tag == 256 ? have_w : have_h) = true;
    } else if (tag == 273 || tag == 324) {
      offsets = values(e);
      if (offsets.empty()) return truncated;
    } else if (tag == 279 || tag == 325) {
      counts = values(e);
      if (counts.empty()) return truncated;
    }
  }
  if (!have_w || !have_h) return BadInput("corrupt TIFF: no image width or length");
  for (size_t i = 0; i < offsets.size() && i < counts.size(); ++i) {
    if (offsets[i] + counts[i] > b.size()) return truncated;
  }
  return h;
}

Result<ImageHeader> PnmHeader(const std::string& b) {
  const char kind = b[1];
  size_t pos = 2;
  // Whitespace and '#' comments separate the header's numbers.
  auto next_number = [&](int64_t& out) {
    while (pos < b.size()) {
      if (b[pos] == '#') {
        while (pos < b.size() && b[pos] != '\n' && b[pos] != '\r') ++pos;
      } else if (std::isspace(static_cast<unsigned char>(b[pos]))) {
        ++pos;
      } else {
        break;
      }
    }
    if (pos >= b.size() || !std::isdigit(static_cast<unsigned char>(b[pos]))) return false;
    out = 0;
    while (pos < b.size() && std::isdigit(static_cast<unsigned char>(b[pos]))) {
      out = out * 10 + (b[pos] - '0');
      if (out > (1ll << 40)) return false;
      ++pos;
    }
    return true;
  };
  ImageHeader h;
  h.format = ImageFormat::kPnm;
  int64_t maxval = 1;
  if (!next_number(h.width) || !next_number(h.height) ||
      (kind != '1' && kind != '4' && !next_number(maxval))) {
    return BadInput("truncated or corrupt PGM/PPM header");
  }
  if (maxval < 1 || maxval > 65535)
    return BadInput("corrupt PGM/PPM: maxval " + std::to_string(maxval));
  if (kind == '4' || kind == '5' || kind == '6') {
    const int64_t bytes_per_sample = maxval > 255 ? 2 : 1;
    // One whitespace byte ends the header. Width and height are each below 2^40.
    const int64_t available = static_cast<int64_t>(b.size()) - static_cast<int64_t>(pos) - 1;
    const bool short_file =
        kind == '4'   ? ProductExceeds((h.width + 7) / 8, h.height, 1, available)
        : kind == '5' ? ProductExceeds(h.width, h.height, bytes_per_sample, available)
                      : ProductExceeds(h.width, h.height, 3 * bytes_per_sample, available);
    if (short_file) {
      return BadInput("truncated PGM/PPM: the file ends before its last pixel");
    }
  }
  return h;
}

}  // namespace

const char* ImageFormatName(ImageFormat f) {
  switch (f) {
    case ImageFormat::kPng:
      return "PNG";
    case ImageFormat::kJpeg:
      return "JPEG";
    case ImageFormat::kBmp:
      return "BMP";
    case ImageFormat::kTiff:
      return "TIFF";
    case ImageFormat::kPnm:
      return "PGM/PPM";
  }
  return "image";
}

Result<ImageHeader> ReadImageHeader(const std::string& b) {
  if (b.size() >= 8 && b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) return PngHeader(b);
  if (b.size() >= 3 && static_cast<uint8_t>(b[0]) == 0xFF && static_cast<uint8_t>(b[1]) == 0xD8 &&
      static_cast<uint8_t>(b[2]) == 0xFF) {
    return JpegHeader(b);
  }
  if (b.size() >= 2 && b[0] == 'B' && b[1] == 'M') return BmpHeader(b);
  if (b.size() >= 4 && (b.compare(0, 4, "II*\0", 4) == 0 || b.compare(0, 4, "MM\0*", 4) == 0 ||
                        b.compare(0, 4, "II+\0", 4) == 0 || b.compare(0, 4, "MM\0+", 4) == 0)) {
    return TiffHeader(b);
  }
  if (b.size() >= 3 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6' &&
      std::isspace(static_cast<unsigned char>(b[2]))) {
    return PnmHeader(b);
  }
  return BadInput("not an image (PNG, JPEG, BMP, TIFF, PGM/PPM or a map_server YAML expected)");
}

}  // namespace sketchnav::io
