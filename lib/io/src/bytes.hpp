#pragma once
/// @file
/// Little- and big-endian reads from a byte string and an overflow-free size test (private to
/// lib/io). Callers check the bounds first.

#include <cstddef>
#include <cstdint>
#include <string>

namespace sketchnav::io::internal {

inline uint8_t U8(const std::string& b, size_t i) { return static_cast<uint8_t>(b[i]); }

inline uint32_t Be32(const std::string& b, size_t i) {
  return (static_cast<uint32_t>(U8(b, i)) << 24) | (static_cast<uint32_t>(U8(b, i + 1)) << 16) |
         (static_cast<uint32_t>(U8(b, i + 2)) << 8) | static_cast<uint32_t>(U8(b, i + 3));
}
inline uint16_t Be16(const std::string& b, size_t i) {
  return static_cast<uint16_t>((U8(b, i) << 8) | U8(b, i + 1));
}
inline uint32_t Le32(const std::string& b, size_t i) {
  return static_cast<uint32_t>(U8(b, i)) | (static_cast<uint32_t>(U8(b, i + 1)) << 8) |
         (static_cast<uint32_t>(U8(b, i + 2)) << 16) | (static_cast<uint32_t>(U8(b, i + 3)) << 24);
}
inline uint16_t Le16(const std::string& b, size_t i) {
  return static_cast<uint16_t>(U8(b, i) | (U8(b, i + 1) << 8));
}

/// True when a * b * c > limit (a, b, c >= 0), decided without a product that could overflow:
/// the sizes in a forged header multiply past 2^63.
inline bool ProductExceeds(int64_t a, int64_t b, int64_t c, int64_t limit) {
  if (a == 0 || b == 0 || c == 0) return limit < 0;
  if (a > limit / b) return true;  // a * b > limit
  return a * b > limit / c;        // a * b <= limit here
}

}  // namespace sketchnav::io::internal
