// JPEG through libjpeg-turbo. Its fatal errors leave through error_exit, which jumps back to the
// setjmp in DecodeJpeg; what has a destructor lives in a state allocated before setjmp.
#include <cstddef>
#include <cstdio>
// jpeglib.h needs size_t and FILE declared first.
#include <jpeglib.h>

#include <csetjmp>
#include <memory>
#include <string>
#include <vector>

#include "codecs.hpp"

namespace sketchnav::io {

namespace {

// A progressive file may hold any number of scans, each a full pass over the coefficients; real
// encoders write about 10. More is refused, so a small file cannot take minutes.
constexpr int kMaxScans = 200;

struct Errors {
  jpeg_error_mgr pub;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX] = "";
};

struct State {
  jpeg_decompress_struct cinfo{};
  Errors errors{};
  jpeg_progress_mgr progress{};
  bool created = false;
  std::vector<uint8_t> cmyk_row;
  Image image;

  ~State() {
    if (created) jpeg_destroy_decompress(&cinfo);
  }
};

void ErrorExit(j_common_ptr cinfo) {
  auto* e = reinterpret_cast<Errors*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, e->message);
  std::longjmp(e->jump, 1);
}

// Warnings (level -1) are corrupt or missing data, which libjpeg would fill with grey: fatal here.
// Trace messages (level >= 0) are ignored. Nothing is printed.
void EmitMessage(j_common_ptr cinfo, int level) {
  if (level < 0) ErrorExit(cinfo);
}

void OutputMessage(j_common_ptr) {}

void Progress(j_common_ptr common) {
  auto* cinfo = reinterpret_cast<j_decompress_ptr>(common);
  if (cinfo->input_scan_number > kMaxScans) {
    auto* e = reinterpret_cast<Errors*>(common->err);
    std::snprintf(e->message, sizeof(e->message), "more than %d scans", kMaxScans);
    std::longjmp(e->jump, 1);
  }
}

// Adobe's inverted CMYK (what Photoshop writes, and what OpenCV assumes) to RGB.
void CmykRowToRgb(const uint8_t* cmyk, int width, uint8_t* rgb) {
  for (int x = 0; x < width; ++x, cmyk += 4, rgb += 3) {
    const int k = cmyk[3];
    for (int i = 0; i < 3; ++i) rgb[i] = static_cast<uint8_t>(k - (((255 - cmyk[i]) * k) >> 8));
  }
}

// Header to pixels; a libjpeg error jumps back to DecodeJpeg.
void Decode(State& s, const std::string& bytes, const DecodeOptions& options) {
  jpeg_decompress_struct& cinfo = s.cinfo;
  jpeg_mem_src(&cinfo, reinterpret_cast<const unsigned char*>(bytes.data()),
               static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&cinfo, TRUE);
  if (static_cast<int64_t>(cinfo.image_width) * cinfo.image_height > options.max_pixels) {
    std::snprintf(s.errors.message, sizeof(s.errors.message), "image above the pixel limit");
    std::longjmp(s.errors.jump, 1);
  }
  const bool cmyk = cinfo.jpeg_color_space == JCS_CMYK || cinfo.jpeg_color_space == JCS_YCCK;
  const bool grey = cinfo.jpeg_color_space == JCS_GRAYSCALE;
  cinfo.out_color_space = cmyk ? JCS_CMYK : grey ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_start_decompress(&cinfo);
  const int width = static_cast<int>(cinfo.output_width);
  const int height = static_cast<int>(cinfo.output_height);
  s.image.width = width;
  s.image.height = height;
  s.image.channels = grey ? 1 : 3;
  s.image.bit_depth = 8;
  s.image.samples8.resize(static_cast<size_t>(width) * height * s.image.channels);
  if (cmyk) s.cmyk_row.resize(static_cast<size_t>(width) * 4);
  while (cinfo.output_scanline < cinfo.output_height) {
    uint8_t* out = s.image.samples8.data() +
                   static_cast<size_t>(cinfo.output_scanline) * width * s.image.channels;
    JSAMPROW row = cmyk ? s.cmyk_row.data() : out;
    if (jpeg_read_scanlines(&cinfo, &row, 1) != 1) {
      std::snprintf(s.errors.message, sizeof(s.errors.message), "no progress reading rows");
      std::longjmp(s.errors.jump, 1);
    }
    if (cmyk) CmykRowToRgb(s.cmyk_row.data(), width, out);
  }
  jpeg_finish_decompress(&cinfo);
}

}  // namespace

namespace internal {

core::Result<Image> DecodeJpeg(const std::string& bytes, const DecodeOptions& options) {
  auto s = std::make_unique<State>();
  s->cinfo.err = jpeg_std_error(&s->errors.pub);
  s->errors.pub.error_exit = ErrorExit;
  s->errors.pub.emit_message = EmitMessage;
  s->errors.pub.output_message = OutputMessage;
  if (setjmp(s->errors.jump)) return DecodeError(ImageFormat::kJpeg, s->errors.message);
  jpeg_create_decompress(&s->cinfo);
  s->created = true;
  s->progress.progress_monitor = Progress;
  s->cinfo.progress = &s->progress;
  Decode(*s, bytes, options);
  return std::move(s->image);
}

}  // namespace internal

}  // namespace sketchnav::io
