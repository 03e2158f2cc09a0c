#pragma once
// Private helper shared by the 2D and 3D distance transforms.

namespace sketchnav::map::internal {

/// Felzenszwalb-Huttenlocher (2012) 1D squared distance transform of f[0..n) in sample units:
/// d[q] = min_p (q - p)^2 + f[p], where f[p] = +infinity means "no sample". v and z are scratch
/// arrays of n and n + 1 entries. Defined in inflation.cpp.
void SquaredDistance1D(const double* f, int n, double* d, int* v, double* z);

}  // namespace sketchnav::map::internal
