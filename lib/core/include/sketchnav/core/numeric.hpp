#pragma once
/// @file
/// Conversions of doubles to integers that are defined for every double. Casting a double outside
/// an integer type's range (or a NaN) is undefined behaviour, and option values, coordinates and
/// quotients made from untrusted input can be anything finite; these saturate instead.

#include <cmath>
#include <cstdint>
#include <type_traits>

namespace sketchnav::core {

/// v rounded toward zero, then clamped to [lo, hi]; NaN gives lo. Precondition: lo <= hi.
/// Exact at the ends even where a limit does not convert to double exactly (e.g. INT64_MAX).
template <typename Int>
constexpr Int SaturatingCast(double v, Int lo, Int hi) {
  static_assert(std::is_integral_v<Int>, "SaturatingCast converts to an integer type");
  if (!(v > static_cast<double>(lo))) return lo;  // also NaN
  if (v >= static_cast<double>(hi)) return hi;
  return static_cast<Int>(v);
}

/// The bound of SaturatingFloor: 2^62, so that a cell index one step beyond it (a neighbour, a
/// range end plus one) still fits in int64.
inline constexpr std::int64_t kSaturatingFloorLimit = std::int64_t{1} << 62;

/// floor(q) as an integer index (a hash-grid cell, say), saturated at +-2^62; NaN gives -2^62.
/// Quotients beyond the bound share the end cells, so lookups must check real distances.
inline std::int64_t SaturatingFloor(double q) {
  return SaturatingCast<std::int64_t>(std::floor(q), -kSaturatingFloorLimit, kSaturatingFloorLimit);
}

}  // namespace sketchnav::core
