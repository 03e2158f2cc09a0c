#pragma once
// Private helpers of the map's point binning: floor and floor of a quotient, exactly as
// std::floor(x) and std::floor(x / d), faster.

#include <cmath>

namespace sketchnav::map::internal {

/// std::floor without the libm call (the build targets baseline x86-64, which has no rounding
/// instruction): truncation is exact for |x| < 2^52 and is one too high for negative
/// non-integers. Other values (huge, infinite, NaN) go to std::floor. Equal to std::floor except
/// for -0.0 -> +0.0, which no caller can tell apart (each converts to int or compares).
inline double Floor(double x) {
  if (!(x > -4.0e15 && x < 4.0e15)) return std::floor(x);
  const double t = static_cast<double>(static_cast<long long>(x));
  return t > x ? t - 1.0 : t;
}

/// Floor(x / d) with a multiplication by inv_d = 1 / d (rounded) instead of the division, and
/// the division only when the result could differ. Both x * inv_d and the rounded quotient lie
/// within 3.01 u |x / d| of the exact quotient (u = 2^-53), so they floor alike unless x * inv_d
/// is that close to an integer; for |x * inv_d| < 1e6 that is below 1e-9, the margin checked
/// here. Equal to Floor(x / d) for every x (NaN and infinities take the division).
inline double FloorDiv(double x, double d, double inv_d) {
  const double q = x * inv_d;
  if (q > -1.0e6 && q < 1.0e6) {
    const double f = Floor(q);
    const double frac = q - f;  // exact: f is q with its fraction cleared
    if (frac > 1e-9 && frac < 1.0 - 1e-9) return f;
  }
  return Floor(x / d);
}

}  // namespace sketchnav::map::internal
