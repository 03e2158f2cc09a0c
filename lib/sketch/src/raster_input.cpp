#include "raster_input.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "sketchnav/core/file_io.hpp"
#include "sketchnav/core/json_util.hpp"

namespace sketchnav::sketch::raster {

namespace {

using core::BadInput;
using core::Result;
using core::Status;

// Plans are images of at most a few hundred MB; a YAML is tiny.
constexpr uint64_t kMaxImageBytes = 1ull << 31;

uint32_t Be32(const std::string& b, size_t i) {
  return (static_cast<uint32_t>(static_cast<uint8_t>(b[i])) << 24) |
         (static_cast<uint32_t>(static_cast<uint8_t>(b[i + 1])) << 16) |
         (static_cast<uint32_t>(static_cast<uint8_t>(b[i + 2])) << 8) |
         static_cast<uint32_t>(static_cast<uint8_t>(b[i + 3]));
}
uint16_t Be16(const std::string& b, size_t i) {
  return static_cast<uint16_t>((static_cast<uint8_t>(b[i]) << 8) | static_cast<uint8_t>(b[i + 1]));
}
uint32_t Le32(const std::string& b, size_t i) {
  return static_cast<uint32_t>(static_cast<uint8_t>(b[i])) |
         (static_cast<uint32_t>(static_cast<uint8_t>(b[i + 1])) << 8) |
         (static_cast<uint32_t>(static_cast<uint8_t>(b[i + 2])) << 16) |
         (static_cast<uint32_t>(static_cast<uint8_t>(b[i + 3])) << 24);
}
uint16_t Le16(const std::string& b, size_t i) {
  return static_cast<uint16_t>(static_cast<uint8_t>(b[i]) | (static_cast<uint8_t>(b[i + 1]) << 8));
}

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

bool IsSof(uint8_t m) {
  return m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC;
}

Result<ImageHeader> JpegHeader(const std::string& b) {
  const Status truncated = BadInput("truncated JPEG: the file ends before its end-of-image marker");
  ImageHeader h;
  h.format = ImageFormat::kJpeg;
  bool have_size = false;
  size_t pos = 2;
  while (true) {
    // Fill bytes (0xFF) may precede a marker.
    while (pos < b.size() && static_cast<uint8_t>(b[pos]) == 0xFF &&
           pos + 1 < b.size() && static_cast<uint8_t>(b[pos + 1]) == 0xFF) {
      ++pos;
    }
    if (pos + 2 > b.size()) return truncated;
    if (static_cast<uint8_t>(b[pos]) != 0xFF) return BadInput("corrupt JPEG: marker expected");
    const uint8_t m = static_cast<uint8_t>(b[pos + 1]);
    pos += 2;
    if (m == 0xD8 || m == 0x01 || (m >= 0xD0 && m <= 0xD7)) continue;  // no length
    if (m == 0xD9) return truncated;  // EOI before any scan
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

// True when a * b * c > limit (a, b, c >= 0), decided without a product that could overflow:
// the sizes in a forged header multiply past 2^63.
bool ProductExceeds(int64_t a, int64_t b, int64_t c, int64_t limit) {
  if (a == 0 || b == 0 || c == 0) return limit < 0;
  if (a > limit / b) return true;  // a * b > limit
  return a * b > limit / c;        // a * b <= limit here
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
  if (u16(2) == 43) return BadInput("BigTIFF is not supported; save the plan as classic TIFF or PNG");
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
  if (maxval < 1 || maxval > 65535) return BadInput("corrupt PGM/PPM: maxval " + std::to_string(maxval));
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

std::string FormatMegapixels(int64_t pixels) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", static_cast<double>(pixels) / 1e6);
  return buf;
}

const char* FormatName(ImageFormat f) {
  switch (f) {
    case ImageFormat::kPng: return "PNG";
    case ImageFormat::kJpeg: return "JPEG";
    case ImageFormat::kBmp: return "BMP";
    case ImageFormat::kTiff: return "TIFF";
    case ImageFormat::kPnm: return "PGM/PPM";
  }
  return "image";
}

// Decodes bytes already checked by ReadImageHeader into 8-bit grey. Transparent pixels are
// composited over white (paper), so a transparent background is not read as black ink.
Result<cv::Mat> DecodeGrey(const std::string& bytes, const ImageHeader& header) {
  cv::Mat img;
  try {
    const cv::Mat buf(1, static_cast<int>(bytes.size()), CV_8U,
                      const_cast<char*>(bytes.data()));  // imdecode only reads it
    img = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    return BadInput(std::string("cannot decode the ") + FormatName(header.format) +
                    " image: " + e.what());
  }
  if (img.empty()) {
    return BadInput(std::string("cannot decode the ") + FormatName(header.format) +
                    " image (corrupt or unsupported variant)");
  }
  try {
    if (img.depth() == CV_16U) {
      img.convertTo(img, CV_8U, 1.0 / 257.0);
    } else if (img.depth() == CV_32F || img.depth() == CV_64F) {
      img.convertTo(img, CV_8U, 255.0);
    } else if (img.depth() != CV_8U) {
      return BadInput(std::string("unsupported pixel type in the ") + FormatName(header.format) +
                      " image");
    }
    cv::Mat grey;
    if (img.channels() == 1) {
      grey = img;
    } else if (img.channels() == 3) {
      cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
    } else if (img.channels() == 4) {
      cv::Mat bgra[4];
      cv::split(img, bgra);
      cv::Mat bgr;
      cv::merge(bgra, 3, bgr);
      cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
      // grey * a / 255 + 255 * (1 - a / 255)
      cv::Mat inv_alpha;
      cv::subtract(cv::Scalar(255), bgra[3], inv_alpha);
      cv::multiply(grey, bgra[3], grey, 1.0 / 255.0);
      cv::add(grey, inv_alpha, grey);
    } else {
      return BadInput("unsupported channel count " + std::to_string(img.channels()));
    }
    return grey;
  } catch (const cv::Exception& e) {
    return BadInput(std::string("cannot convert the image to grey: ") + e.what());
  }
}

// Reads, checks and decodes one image file.
Result<cv::Mat> LoadImageFile(const std::string& path, const std::string& bytes,
                              const RasterOptions& options) {
  if (bytes.empty()) return BadInput("empty file, not an image").WithFile(path);
  Result<ImageHeader> header = ReadImageHeader(bytes);
  if (!header.ok()) return header.status().WithFile(path);
  const int64_t w = header->width;
  const int64_t h = header->height;
  if (w <= 0 || h <= 0) {
    return BadInput("image is empty (" + std::to_string(w) + " x " + std::to_string(h) + " px)")
        .WithFile(path);
  }
  if (w > options.max_pixels / h || w * h > options.max_pixels || w > 65535 || h > 65535) {
    return BadInput("image is " + std::to_string(w) + " x " + std::to_string(h) +
                    " px, limit is " + FormatMegapixels(options.max_pixels) +
                    " megapixels (--max-pixels)")
        .WithFile(path);
  }
  Result<cv::Mat> grey = DecodeGrey(bytes, *header);
  if (!grey.ok()) return grey.status().WithFile(path);
  if (grey->cols != w || grey->rows != h) {
    return BadInput("decoded size " + std::to_string(grey->cols) + " x " +
                    std::to_string(grey->rows) + " differs from the header's")
        .WithFile(path);
  }
  return grey;
}

Result<RasterInput> LoadYaml(const std::string& path, const std::string& bytes,
                             const RasterOptions& options) {
  YAML::Node root;
  try {
    root = YAML::Load(bytes);
  } catch (const YAML::Exception& e) {
    return BadInput("not valid YAML: " + e.msg)
        .WithFile(path, e.mark.line >= 0 ? e.mark.line + 1 : 0);
  }
  Result<core::YamlMap> map_or = core::YamlMap::Make(root, "");
  if (!map_or.ok()) return map_or.status().WithFile(path);
  core::YamlMap& map = *map_or;
  RasterInput in;
  in.rule.map_server = true;
  // Missing keys are named all at once: a hand-written YAML often lacks several.
  std::string missing;
  for (const char* key : {"image", "resolution", "origin", "negate", "occupied_thresh",
                          "free_thresh"}) {
    if (!map.Has(key)) missing += std::string(missing.empty() ? "" : ", ") + key + ": missing";
  }
  if (!missing.empty()) {
    return BadInput("incomplete map_server YAML: " + missing).WithFile(path);
  }
  auto fail = [&](const Status& s) { return s.WithFile(path); };
  Result<std::string> image = map.String("image");
  if (!image.ok()) return fail(image.status());
  Result<double> res = map.Number("resolution");
  if (!res.ok()) return fail(res.status());
  if (!(*res > 0.0)) {
    return BadInput("resolution: must be > 0 (metres per pixel), got " + root["resolution"].Scalar())
        .WithFile(path);
  }
  Result<YAML::Node> origin_node = map.Get("origin");
  if (!origin_node.ok()) return fail(origin_node.status());
  Result<std::vector<double>> origin = core::YamlNumbers(*origin_node, "origin");
  if (!origin.ok()) return fail(origin.status());
  if (origin->size() != 3) {
    return BadInput("origin: expected [x, y, yaw], got " + std::to_string(origin->size()) +
                    " numbers")
        .WithFile(path);
  }
  Result<bool> negate = map.Bool("negate", false);
  if (!negate.ok()) return fail(negate.status());
  Result<double> occ = map.Number("occupied_thresh");
  if (!occ.ok()) return fail(occ.status());
  Result<double> free = map.Number("free_thresh");
  if (!free.ok()) return fail(free.status());
  Result<std::string> mode = map.String("mode", "trinary");
  if (!mode.ok()) return fail(mode.status());
  SKETCHNAV_RETURN_IF_ERROR(map.Finish().WithFile(path));
  if (*mode != "trinary" && *mode != "scale" && *mode != "raw") {
    return BadInput("mode: \"" + *mode + "\" is not trinary, scale or raw").WithFile(path);
  }
  if (!(*free >= 0.0 && *free <= *occ && *occ <= 1.0)) {
    return BadInput("thresholds: need 0 <= free_thresh <= occupied_thresh <= 1, got free_thresh " +
                    root["free_thresh"].Scalar() + ", occupied_thresh " +
                    root["occupied_thresh"].Scalar())
        .WithFile(path);
  }
  // Raw: the grey level is the occupancy in percent (above 100 = unknown).
  in.rule.raw = *mode == "raw";
  in.rule.negate = *negate;
  in.rule.occupied_thresh = *occ;
  in.rule.free_thresh = *free;
  in.resolution_m = options.resolution_m > 0.0 ? options.resolution_m : *res;
  in.origin = core::Pose2{(*origin)[0], (*origin)[1], (*origin)[2]};
  namespace fs = std::filesystem;
  fs::path image_path(*image);
  if (image->empty()) return BadInput("image: empty file name").WithFile(path);
  if (image_path.is_relative()) image_path = fs::path(path).parent_path() / image_path;
  in.image_path = image_path.lexically_normal().string();
  Result<std::string> image_bytes = core::ReadFile(in.image_path, kMaxImageBytes);
  if (!image_bytes.ok()) return image_bytes.status();
  Result<cv::Mat> grey = LoadImageFile(in.image_path, *image_bytes, options);
  if (!grey.ok()) return grey.status();
  in.grey = std::move(grey).value();
  return in;
}

}  // namespace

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

PixelClass ClassifyLevel(int v, const ClassRule& r) {
  if (r.map_server) {
    if (r.raw && v > 100) return kUnknown;
    const double p = r.raw ? v / 100.0 : r.negate ? v / 255.0 : (255.0 - v) / 255.0;
    if (p > r.occupied_thresh) return kOccupied;
    if (p < r.free_thresh) return kFree;
    return kUnknown;
  }
  if (v >= r.unknown_min && v <= r.unknown_max) return kUnknown;
  if (v >= r.free_min) return kFree;
  if (v < r.occupied_max) return kOccupied;
  // Between the classes: the nearest one; unknown wins ties (it is never free).
  const int d_free = r.free_min - v;
  const int d_occ = v - r.occupied_max + 1;
  int d_unk = 1 << 20;
  if (r.unknown_min <= r.unknown_max) {
    d_unk = v < r.unknown_min ? r.unknown_min - v : v - r.unknown_max;
  }
  if (d_unk <= d_free && d_unk <= d_occ) return kUnknown;
  return d_free < d_occ ? kFree : kOccupied;
}

cv::Mat ClassifyPixels(const cv::Mat& grey, const ClassRule& rule) {
  cv::Mat lut(1, 256, CV_8U);
  for (int v = 0; v < 256; ++v) lut.at<uint8_t>(0, v) = ClassifyLevel(v, rule);
  cv::Mat out;
  cv::LUT(grey, lut, out);
  return out;
}

cv::Mat LeanFreePixels(const cv::Mat& grey, const ClassRule& r) {
  cv::Mat lut(1, 256, CV_8U);
  for (int v = 0; v < 256; ++v) {
    bool lean = false;
    if (r.map_server) {
      const double p = r.raw ? v / 100.0 : r.negate ? v / 255.0 : (255.0 - v) / 255.0;
      lean = (!r.raw || v <= 100) && p < 0.5 * (r.occupied_thresh + r.free_thresh);
    } else {
      lean = 2 * v >= r.occupied_max + r.free_min;
    }
    lut.at<uint8_t>(0, v) = lean ? 255 : 0;
  }
  cv::Mat out;
  cv::LUT(grey, lut, out);
  return out;
}

Result<RasterInput> LoadRasterInput(const std::string& path, const RasterOptions& options) {
  Result<std::string> bytes = core::ReadFile(path, kMaxImageBytes);
  if (!bytes.ok()) return bytes.status();
  const std::string ext = core::LowerExtension(path);
  RasterInput in;
  if (ext == "yaml" || ext == "yml") {
    Result<RasterInput> y = LoadYaml(path, *bytes, options);
    if (!y.ok()) return y.status();
    in = std::move(y).value();
  } else {
    if (!(options.resolution_m > 0.0)) {
      return BadInput("no resolution: a plain image needs --resolution (metres per pixel, > 0)")
          .WithFile(path);
    }
    Result<cv::Mat> grey = LoadImageFile(path, *bytes, options);
    if (!grey.ok()) return grey.status();
    in.grey = std::move(grey).value();
    in.image_path = path;
    in.resolution_m = options.resolution_m;
    in.rule.free_min = options.free_min;
    in.rule.unknown_min = options.unknown_min;
    in.rule.unknown_max = options.unknown_max;
    in.rule.occupied_max = options.occupied_max;
  }
  in.sha256 = core::Sha256Hex(*bytes);
  return in;
}

}  // namespace sketchnav::sketch::raster
