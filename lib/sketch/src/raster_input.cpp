#include "raster_input.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "sketchnav/core/file_io.hpp"
#include "sketchnav/core/json_util.hpp"
#include "sketchnav/io/image.hpp"

namespace sketchnav::sketch::raster {

namespace {

using core::BadInput;
using core::Result;
using core::Status;

// Plans are images of at most a few hundred MB; a YAML is tiny.
constexpr uint64_t kMaxImageBytes = 1ull << 31;

std::string FormatMegapixels(int64_t pixels) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", static_cast<double>(pixels) / 1e6);
  return buf;
}

// Decodes bytes already checked by ReadImageHeader into 8-bit grey (io::ToGrey8: 16-bit scaled,
// colour to luma, transparent pixels over white, so a transparent background is not black ink).
Result<cv::Mat> DecodeGrey(const std::string& bytes, int64_t max_pixels) {
  io::DecodeOptions decode;
  decode.max_pixels = max_pixels;
  SKETCHNAV_ASSIGN_OR_RETURN(io::Image image, io::DecodeImage(bytes, decode));
  if (image.channels != 1 || image.bit_depth != 8) image = io::ToGrey8(image);
  cv::Mat grey(image.height, image.width, CV_8U);
  std::memcpy(grey.data, image.samples8.data(), image.samples8.size());
  return grey;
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
  Result<cv::Mat> grey = DecodeGrey(bytes, options.max_pixels);
  if (!grey.ok()) return grey.status().WithFile(path);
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
