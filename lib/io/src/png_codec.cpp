// PNG through libpng. libpng reports errors by longjmp to the setjmp in the calling function:
// everything with a destructor lives in a heap-allocated state created before setjmp, so the
// jump skips no destructor, and the state outlives it.
#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "codecs.hpp"

namespace sketchnav::io {

namespace {

struct ReadState {
  const std::string* bytes = nullptr;
  size_t pos = 0;
  char message[256] = "";
  png_structp png = nullptr;
  png_infop info = nullptr;
  std::vector<png_bytep> rows;
  Image image;

  ~ReadState() { png_destroy_read_struct(&png, info != nullptr ? &info : nullptr, nullptr); }
};

void OnError(png_structp png, png_const_charp message) {
  char* out = static_cast<char*>(png_get_error_ptr(png));
  std::snprintf(out, 256, "%s", message);
  png_longjmp(png, 1);
}

void OnWarning(png_structp, png_const_charp) {}  // benign (ancillary chunks); never printed

void ReadBytes(png_structp png, png_bytep out, size_t length) {
  auto* s = static_cast<ReadState*>(png_get_io_ptr(png));
  if (length > s->bytes->size() - s->pos) png_error(png, "the file ends inside the image data");
  std::memcpy(out, s->bytes->data() + s->pos, length);
  s->pos += length;
}

struct WriteState {
  std::string out;
  char message[256] = "";
  png_structp png = nullptr;
  png_infop info = nullptr;
  std::vector<png_const_bytep> rows;
  std::vector<uint16_t> big_endian;  // 16-bit samples as PNG stores them

  ~WriteState() { png_destroy_write_struct(&png, info != nullptr ? &info : nullptr); }
};

void WriteBytes(png_structp png, png_bytep data, size_t length) {
  auto* s = static_cast<WriteState*>(png_get_io_ptr(png));
  s->out.append(reinterpret_cast<const char*>(data), length);
}

void Flush(png_structp) {}

// Reads the header, sets the transforms and allocates the image; a libpng error jumps back to
// the caller's setjmp.
void ReadInfo(ReadState& s, const DecodeOptions& options) {
  png_read_info(s.png, s.info);
  png_uint_32 width = 0;
  png_uint_32 height = 0;
  int depth = 0;
  int colour = 0;
  png_get_IHDR(s.png, s.info, &width, &height, &depth, &colour, nullptr, nullptr, nullptr);
  if (static_cast<int64_t>(width) * height > options.max_pixels) {
    png_error(s.png, "image above the pixel limit");
  }
  const bool trns = png_get_valid(s.png, s.info, PNG_INFO_tRNS) != 0;
  if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(s.png);
  if (colour == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(s.png);
  if (trns) png_set_tRNS_to_alpha(s.png);
  if (depth == 16) png_set_swap(s.png);  // PNG is big-endian; x86 and ARM are not
  png_set_interlace_handling(s.png);
  png_read_update_info(s.png, s.info);
  s.image.width = static_cast<int>(width);
  s.image.height = static_cast<int>(height);
  s.image.channels = png_get_channels(s.png, s.info);
  s.image.bit_depth = png_get_bit_depth(s.png, s.info);
  const size_t row_samples = static_cast<size_t>(width) * s.image.channels;
  const size_t row_bytes = row_samples * (s.image.bit_depth / 8);
  if ((s.image.bit_depth != 8 && s.image.bit_depth != 16) || s.image.channels < 1 ||
      s.image.channels > 4 || png_get_rowbytes(s.png, s.info) != row_bytes) {
    png_error(s.png, "unexpected row layout after the transforms");
  }
  s.rows.resize(height);
  if (s.image.bit_depth == 8) {
    s.image.samples8.resize(row_samples * height);
    for (png_uint_32 r = 0; r < height; ++r) s.rows[r] = s.image.samples8.data() + r * row_samples;
  } else {
    s.image.samples16.resize(row_samples * height);
    for (png_uint_32 r = 0; r < height; ++r) {
      s.rows[r] = reinterpret_cast<png_bytep>(s.image.samples16.data() + r * row_samples);
    }
  }
}

}  // namespace

namespace internal {

core::Result<Image> DecodePng(const std::string& bytes, const DecodeOptions& options) {
  auto s = std::make_unique<ReadState>();
  s->bytes = &bytes;
  s->png = png_create_read_struct(PNG_LIBPNG_VER_STRING, s->message, OnError, OnWarning);
  if (s->png == nullptr) return core::InternalError("libpng: cannot create a read struct");
  s->info = png_create_info_struct(s->png);
  if (s->info == nullptr) return core::InternalError("libpng: cannot create an info struct");
  if (setjmp(png_jmpbuf(s->png))) return DecodeError(ImageFormat::kPng, s->message);
  png_set_read_fn(s->png, s.get(), ReadBytes);
  png_set_user_limits(s->png, 65535, 65535);
  // Text, ICC and other ancillary chunks: at most 8 MiB each once inflated.
  png_set_chunk_malloc_max(s->png, 8u << 20);
  ReadInfo(*s, options);
  png_read_image(s->png, s->rows.data());
  png_read_end(s->png, nullptr);
  return std::move(s->image);
}

}  // namespace internal

core::Result<std::string> EncodePng(const Image& image, PngEffort effort) {
  if (!image.Consistent())
    return core::InternalError("EncodePng: the image is empty or inconsistent");
  auto s = std::make_unique<WriteState>();
  s->png = png_create_write_struct(PNG_LIBPNG_VER_STRING, s->message, OnError, OnWarning);
  if (s->png == nullptr) return core::InternalError("libpng: cannot create a write struct");
  s->info = png_create_info_struct(s->png);
  if (s->info == nullptr) return core::InternalError("libpng: cannot create an info struct");
  const size_t row_samples = static_cast<size_t>(image.width) * image.channels;
  s->rows.resize(static_cast<size_t>(image.height));
  if (image.bit_depth == 8) {
    for (int r = 0; r < image.height; ++r) s->rows[r] = image.samples8.data() + r * row_samples;
  } else {
    s->big_endian.resize(image.samples16.size());
    for (size_t i = 0; i < image.samples16.size(); ++i) {
      const uint16_t v = image.samples16[i];
      const uint8_t be[2] = {static_cast<uint8_t>(v >> 8), static_cast<uint8_t>(v & 0xff)};
      std::memcpy(&s->big_endian[i], be, 2);
    }
    for (int r = 0; r < image.height; ++r) {
      s->rows[r] = reinterpret_cast<png_const_bytep>(s->big_endian.data() + r * row_samples);
    }
  }
  if (setjmp(png_jmpbuf(s->png))) {
    return core::InternalError(std::string("PNG encoding failed: ") + s->message);
  }
  png_set_write_fn(s->png, s.get(), WriteBytes, Flush);
  if (effort == PngEffort::kFast) {
    png_set_filter(s->png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    png_set_compression_level(s->png, Z_BEST_SPEED);
    png_set_compression_strategy(s->png, Z_RLE);
  } else {
    png_set_compression_level(s->png, Z_BEST_COMPRESSION);
    png_set_compression_strategy(s->png, Z_DEFAULT_STRATEGY);
  }
  static constexpr int kColourType[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA,
                                        PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGB_ALPHA};
  png_set_IHDR(s->png, s->info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), image.bit_depth,
               kColourType[image.channels - 1], PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(s->png, s->info);
  png_write_image(s->png, const_cast<png_bytepp>(s->rows.data()));
  png_write_end(s->png, s->info);
  return std::move(s->out);
}

}  // namespace sketchnav::io
