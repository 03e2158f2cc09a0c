// TIFF through libtiff, reading from memory. Its messages go to handlers of this call (libtiff
// 4.5 open options), never to stderr; the first error becomes the Status.
#include <tiffio.h>

#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "codecs.hpp"

namespace sketchnav::io {

namespace {

struct Source {
  const std::string* bytes = nullptr;
  toff_t pos = 0;
  std::string error;  // the first error libtiff reported
};

tmsize_t Read(thandle_t h, void* out, tmsize_t size) {
  auto* s = static_cast<Source*>(h);
  const toff_t end = s->bytes->size();
  if (size < 0 || s->pos >= end) return 0;
  const toff_t n = std::min<toff_t>(static_cast<toff_t>(size), end - s->pos);
  std::memcpy(out, s->bytes->data() + s->pos, static_cast<size_t>(n));
  s->pos += n;
  return static_cast<tmsize_t>(n);
}

tmsize_t Write(thandle_t, void*, tmsize_t) { return 0; }

toff_t Seek(thandle_t h, toff_t offset, int whence) {
  auto* s = static_cast<Source*>(h);
  const toff_t end = s->bytes->size();
  toff_t base = 0;
  if (whence == SEEK_CUR) base = s->pos;
  if (whence == SEEK_END) base = end;
  // libtiff passes negative SEEK_CUR / SEEK_END offsets as large unsigned values.
  s->pos = base + offset;
  return s->pos;
}

int Close(thandle_t) { return 0; }

toff_t Size(thandle_t h) { return static_cast<Source*>(h)->bytes->size(); }

int OnError(TIFF*, void* user, const char* module, const char* format, va_list args) {
  auto* s = static_cast<Source*>(user);
  if (s->error.empty()) {
    char buf[512];
    std::vsnprintf(buf, sizeof(buf), format, args);
    s->error = (module != nullptr && *module != '\0') ? std::string(module) + ": " + buf : buf;
  }
  return 1;  // handled: libtiff's default stderr handler does not run
}

int OnWarning(TIFF*, void*, const char*, const char*, va_list) { return 1; }

struct TiffCloser {
  void operator()(TIFF* t) const { TIFFClose(t); }
};
struct OptionsFree {
  void operator()(TIFFOpenOptions* o) const { TIFFOpenOptionsFree(o); }
};

}  // namespace

namespace internal {

core::Result<Image> DecodeTiff(const std::string& bytes, const DecodeOptions& options) {
  Source source;
  source.bytes = &bytes;
  auto fail = [&source](const std::string& what) {
    return DecodeError(ImageFormat::kTiff, source.error.empty() ? what : source.error);
  };
  std::unique_ptr<TIFFOpenOptions, OptionsFree> open_options(TIFFOpenOptionsAlloc());
  if (!open_options) return core::InternalError("libtiff: cannot allocate open options");
  TIFFOpenOptionsSetErrorHandlerExtR(open_options.get(), OnError, &source);
  TIFFOpenOptionsSetWarningHandlerExtR(open_options.get(), OnWarning, &source);
  // One allocation of libtiff (a strip, a tile, a tag array) is at most the RGBA raster's size.
  TIFFOpenOptionsSetMaxSingleMemAlloc(open_options.get(),
                                      static_cast<tmsize_t>(options.max_pixels) * 4 + (1 << 20));
  // "m": no memory mapping (the bytes are ours), "r": read.
  std::unique_ptr<TIFF, TiffCloser> tif(TIFFClientOpenExt("image.tif", "rm", &source, Read, Write,
                                                          Seek, Close, Size, nullptr, nullptr,
                                                          open_options.get()));
  if (!tif) return fail("not a readable TIFF");
  uint32_t width = 0;
  uint32_t height = 0;
  if (TIFFGetField(tif.get(), TIFFTAG_IMAGEWIDTH, &width) != 1 ||
      TIFFGetField(tif.get(), TIFFTAG_IMAGELENGTH, &height) != 1 || width == 0 || height == 0) {
    return fail("no image size");
  }
  if (static_cast<int64_t>(width) * height > options.max_pixels) {
    return fail("image above the pixel limit");
  }
  char reason[1024] = "";
  if (TIFFRGBAImageOK(tif.get(), reason) != 1) return fail(std::string("unsupported: ") + reason);
  std::vector<uint32_t> raster(static_cast<size_t>(width) * height);
  if (TIFFReadRGBAImageOriented(tif.get(), width, height, raster.data(), ORIENTATION_TOPLEFT,
                                /*stop_on_error=*/1) != 1 ||
      !source.error.empty()) {
    return fail("corrupt image data");
  }
  // RGBA for every photometric interpretation; kept as grey and / or without alpha when the
  // pixels allow, so a grey plan takes one byte a pixel.
  bool grey = true;
  bool opaque = true;
  for (const uint32_t p : raster) {
    grey = grey && TIFFGetR(p) == TIFFGetG(p) && TIFFGetG(p) == TIFFGetB(p);
    opaque = opaque && TIFFGetA(p) == 255;
  }
  Image image;
  image.width = static_cast<int>(width);
  image.height = static_cast<int>(height);
  image.channels = (grey ? 1 : 3) + (opaque ? 0 : 1);
  image.bit_depth = 8;
  image.samples8.resize(raster.size() * static_cast<size_t>(image.channels));
  uint8_t* out = image.samples8.data();
  for (const uint32_t p : raster) {
    *out++ = static_cast<uint8_t>(TIFFGetR(p));
    if (!grey) {
      *out++ = static_cast<uint8_t>(TIFFGetG(p));
      *out++ = static_cast<uint8_t>(TIFFGetB(p));
    }
    if (!opaque) *out++ = static_cast<uint8_t>(TIFFGetA(p));
  }
  return image;
}

}  // namespace internal

}  // namespace sketchnav::io
