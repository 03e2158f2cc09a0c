// PGM / PPM / PBM (Netpbm P1..P6), plain (ASCII) and raw (binary).
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bytes.hpp"
#include "codecs.hpp"

namespace sketchnav::io::internal {

namespace {

core::Status Corrupt(const std::string& why) { return DecodeError(ImageFormat::kPnm, why); }

// Reads the file left to right: header numbers and plain samples separated by whitespace and
// '#' comments.
class Reader {
 public:
  explicit Reader(const std::string& b) : b_(b) {}

  size_t pos() const { return pos_; }
  void Advance(size_t n) { pos_ += n; }

  void SkipSpaceAndComments() {
    while (pos_ < b_.size()) {
      if (b_[pos_] == '#') {
        while (pos_ < b_.size() && b_[pos_] != '\n' && b_[pos_] != '\r') ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(b_[pos_]))) {
        ++pos_;
      } else {
        return;
      }
    }
  }

  // A decimal number of at most 9 digits' value range (< 2^31); false at the end or a non-digit.
  bool Number(int64_t& out) {
    SkipSpaceAndComments();
    if (pos_ >= b_.size() || !std::isdigit(static_cast<unsigned char>(b_[pos_]))) return false;
    out = 0;
    while (pos_ < b_.size() && std::isdigit(static_cast<unsigned char>(b_[pos_]))) {
      out = out * 10 + (b_[pos_] - '0');
      if (out > (1ll << 31)) return false;
      ++pos_;
    }
    return true;
  }

  // One plain-PBM sample: '0' or '1', digits need no separator.
  bool Bit(int64_t& out) {
    SkipSpaceAndComments();
    if (pos_ >= b_.size() || (b_[pos_] != '0' && b_[pos_] != '1')) return false;
    out = b_[pos_++] - '0';
    return true;
  }

 private:
  const std::string& b_;
  size_t pos_ = 0;
};

}  // namespace

core::Result<Image> DecodePnm(const std::string& b, const DecodeOptions& options) {
  if (b.size() < 3 || b[0] != 'P' || b[1] < '1' || b[1] > '6') return Corrupt("bad magic number");
  const char kind = b[1];
  const bool bitmap = kind == '1' || kind == '4';
  const bool plain = kind <= '3';
  const int channels = (kind == '3' || kind == '6') ? 3 : 1;
  Reader in(b);
  in.Advance(2);
  int64_t width = 0;
  int64_t height = 0;
  int64_t maxval = 1;
  if (!in.Number(width) || !in.Number(height) || (!bitmap && !in.Number(maxval))) {
    return Corrupt("truncated or corrupt header");
  }
  if (width <= 0 || height <= 0 || width > 65535 || height > 65535 ||
      width * height > options.max_pixels) {
    return Corrupt("bad image size " + std::to_string(width) + " x " + std::to_string(height));
  }
  if (maxval < 1 || maxval > 65535) return Corrupt("maxval " + std::to_string(maxval));
  Image image;
  image.width = static_cast<int>(width);
  image.height = static_cast<int>(height);
  image.channels = channels;
  image.bit_depth = maxval > 255 ? 16 : 8;
  const size_t n = static_cast<size_t>(width * height) * static_cast<size_t>(channels);
  // Samples scale from 0..maxval to the full range of the output depth.
  auto put = [&](size_t i, int64_t v) {
    if (image.bit_depth == 8) {
      image.samples8[i] = static_cast<uint8_t>(v * 255 / maxval);
    } else {
      image.samples16[i] = static_cast<uint16_t>((v * 65535 + maxval / 2) / maxval);
    }
  };
  if (image.bit_depth == 8) {
    image.samples8.resize(n);
  } else {
    image.samples16.resize(n);
  }
  if (plain) {
    for (size_t i = 0; i < n; ++i) {
      int64_t v = 0;
      if (!(bitmap ? in.Bit(v) : in.Number(v))) {
        return Corrupt("sample " + std::to_string(i) + " of " + std::to_string(n) +
                       " is missing or not a number");
      }
      if (v > maxval) {
        return Corrupt("sample " + std::to_string(v) + " above maxval " + std::to_string(maxval));
      }
      put(i, bitmap ? 1 - v : v);  // PBM: 1 is black
    }
    return image;
  }
  // Raw: exactly one whitespace byte ends the header.
  if (in.pos() >= b.size() || !std::isspace(static_cast<unsigned char>(b[in.pos()]))) {
    return Corrupt("no whitespace after the header");
  }
  const size_t data = in.pos() + 1;
  if (bitmap) {
    const size_t row_bytes = static_cast<size_t>((width + 7) / 8);
    if (data + row_bytes * static_cast<size_t>(height) > b.size()) {
      return Corrupt("the file ends before its last pixel");
    }
    for (int64_t y = 0; y < height; ++y) {
      for (int64_t x = 0; x < width; ++x) {
        const uint8_t byte = U8(b, data + static_cast<size_t>(y) * row_bytes + x / 8);
        const int bit = (byte >> (7 - x % 8)) & 1;
        put(static_cast<size_t>(y * width + x), 1 - bit);
      }
    }
    return image;
  }
  const size_t bytes_per_sample = image.bit_depth / 8;
  if (data + n * bytes_per_sample > b.size()) return Corrupt("the file ends before its last pixel");
  if (maxval == 255) {  // the common case: the bytes are the samples
    image.samples8.assign(b.begin() + static_cast<std::ptrdiff_t>(data),
                          b.begin() + static_cast<std::ptrdiff_t>(data + n));
    return image;
  }
  for (size_t i = 0; i < n; ++i) {
    const int64_t v = bytes_per_sample == 1 ? U8(b, data + i) : Be16(b, data + 2 * i);
    if (v > maxval) {
      return Corrupt("sample " + std::to_string(v) + " above maxval " + std::to_string(maxval));
    }
    put(i, v);
  }
  return image;
}

}  // namespace sketchnav::io::internal
