#pragma once
// Private helpers of the map's point binning: floor and floor of a quotient, exactly as
// std::floor(x) and std::floor(x / d), faster.

#include <emmintrin.h>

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

/// FloorDiv of two values at once, *f0 = FloorDiv(x0, d, inv_d) and *f1 = FloorDiv(x1, d, inv_d)
/// exactly: the same multiply, truncation (to int32, exact below the 1e6 bound), correction and
/// margin test as FloorDiv in the two lanes of SSE2 registers (baseline x86-64); a lane that
/// fails the range or margin test takes the scalar FloorDiv.
inline void FloorDiv2(double x0, double x1, double d, double inv_d, double* f0, double* f1) {
  const __m128d q = _mm_mul_pd(_mm_set_pd(x1, x0), _mm_set1_pd(inv_d));
  const __m128d in_range =
      _mm_and_pd(_mm_cmpgt_pd(q, _mm_set1_pd(-1.0e6)), _mm_cmplt_pd(q, _mm_set1_pd(1.0e6)));
  const __m128d qs = _mm_and_pd(q, in_range);  // out-of-range lanes truncate 0 (unused)
  const __m128d t = _mm_cvtepi32_pd(_mm_cvttpd_epi32(qs));
  const __m128d f = _mm_sub_pd(t, _mm_and_pd(_mm_cmpgt_pd(t, qs), _mm_set1_pd(1.0)));
  const __m128d frac = _mm_sub_pd(q, f);
  const __m128d ok = _mm_and_pd(
      in_range, _mm_and_pd(_mm_cmpgt_pd(frac, _mm_set1_pd(1e-9)),
                           _mm_cmplt_pd(frac, _mm_set1_pd(1.0 - 1e-9))));
  const int m = _mm_movemask_pd(ok);
  double lanes[2];
  _mm_storeu_pd(lanes, f);
  *f0 = (m & 1) != 0 ? lanes[0] : FloorDiv(x0, d, inv_d);
  *f1 = (m & 2) != 0 ? lanes[1] : FloorDiv(x1, d, inv_d);
}

}  // namespace sketchnav::map::internal
