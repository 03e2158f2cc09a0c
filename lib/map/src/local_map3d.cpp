#include "sketchnav/map/local_map3d.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "edt1d.hpp"
#include "floor_div.hpp"
#include "sketchnav/core/check.hpp"
#include "sketchnav/core/internal/option_format.hpp"

namespace sketchnav::map {
namespace {

using core::internal::FieldMessage;

constexpr double kInf = std::numeric_limits<double>::infinity();

using internal::Floor;
using internal::FloorDiv;

}  // namespace

core::Status LocalMap3DOptions::Validate() const {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    return core::BadInput(FieldMessage("resolution_m", resolution_m, "must be > 0 and finite"));
  }
  if (size_xy < 2 || size_xy > 1024) {
    return core::BadInput(FieldMessage("size_xy", size_xy, "must be in [2, 1024]"));
  }
  if (size_z < 2 || size_z > 1024) {
    return core::BadInput(FieldMessage("size_z", size_z, "must be in [2, 1024]"));
  }
  if (static_cast<long long>(size_xy) * size_xy * size_z > (1LL << 27)) {
    return core::BadInput(
        FieldMessage("size_z", size_z, "size_xy^2 * size_z must be <= 2^27 voxels"));
  }
  if (!(uav_radius_m >= 0.0) || !std::isfinite(uav_radius_m)) {
    return core::BadInput(FieldMessage("uav_radius_m", uav_radius_m, "must be >= 0 and finite"));
  }
  if (!(max_distance_m > 0.0) || !std::isfinite(max_distance_m)) {
    return core::BadInput(FieldMessage("max_distance_m", max_distance_m, "must be > 0 and finite"));
  }
  return core::Status::Ok();
}

LocalMap3D::LocalMap3D(const LocalMap3DOptions& options)
    : options_(options),
      nx_(options.size_xy),
      ny_(options.size_xy),
      nz_(options.size_z),
      occupied_(static_cast<std::size_t>(nx_) * ny_ * nz_, 0),
      distance_m_(occupied_.size(), static_cast<float>(options.max_distance_m)),
      slice_ready_(static_cast<std::size_t>(nz_), 1),
      zslice_any_(static_cast<std::size_t>(nz_), 0) {}

core::Result<LocalMap3D> LocalMap3D::Create(const LocalMap3DOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  return LocalMap3D(options);
}

Eigen::Vector3i LocalMap3D::WorldToVoxel(const Eigen::Vector3d& p_m) const {
  // Clamp far points so the int conversion is defined; they are outside any window anyway.
  Eigen::Vector3i v;
  for (int a = 0; a < 3; ++a) {
    const double f = Floor(p_m[a] / options_.resolution_m);
    v[a] = static_cast<int>(std::clamp(std::isnan(f) ? -1e9 : f, -1e9, 1e9));
  }
  return v;
}

Eigen::Vector3d LocalMap3D::VoxelCenter(const Eigen::Vector3i& v) const {
  return (v.cast<double>() + Eigen::Vector3d::Constant(0.5)) * options_.resolution_m;
}

bool LocalMap3D::InWindow(const Eigen::Vector3i& v) const {
  const Eigen::Vector3i l = v - origin_;
  return l.x() >= 0 && l.y() >= 0 && l.z() >= 0 && l.x() < nx_ && l.y() < ny_ && l.z() < nz_;
}

void LocalMap3D::Recenter(const Eigen::Vector3d& center_m) {
  const Eigen::Vector3i o = WorldToVoxel(center_m) - Eigen::Vector3i(nx_ / 2, ny_ / 2, nz_ / 2);
  if (o == origin_) return;
  field_valid_ = false;
  if (empty_) {  // nothing to carry over: every voxel of the new window is free
    origin_ = o;
    return;
  }
  moved_.assign(occupied_.size(), 0);
  const Eigen::Vector3i shift = o - origin_;  // new local + shift = old local
  // Rows along x overlap in [x_lo, x_hi) of the new window.
  const int x_lo = std::max(0, -shift.x());
  const int x_hi = std::min(nx_, nx_ - shift.x());
  bool any = false;
  if (x_lo < x_hi) {
    for (int z = 0; z < nz_; ++z) {
      const int oz = z + shift.z();
      if (oz < 0 || oz >= nz_) continue;
      for (int y = 0; y < ny_; ++y) {
        const int oy = y + shift.y();
        if (oy < 0 || oy >= ny_) continue;
        const std::uint8_t* src = &occupied_[LocalIndex(x_lo + shift.x(), oy, oz)];
        std::uint8_t* dst = &moved_[LocalIndex(x_lo, y, z)];
        std::copy(src, src + (x_hi - x_lo), dst);
        for (int i = 0; i < x_hi - x_lo; ++i) any = any || dst[i] != 0;
      }
    }
  }
  occupied_.swap(moved_);
  origin_ = o;
  empty_ = !any;
}

void LocalMap3D::Clear() {
  if (!empty_) std::fill(occupied_.begin(), occupied_.end(), 0);
  empty_ = true;
  field_valid_ = false;
}

int LocalMap3D::InsertPoints(const std::vector<Eigen::Vector3d>& points_m) {
  // WorldToVoxel + InWindow per point, inlined: the clamped voxel index minus the origin (exact
  // integers in doubles), tested against the window in integers. Branch-free per point (whether
  // a point is inside is unpredictable): a point outside ORs 0 into voxel 0 instead.
  const double res = options_.resolution_m;
  const double inv_res = 1.0 / res;
  const double o[3] = {static_cast<double>(origin_.x()), static_cast<double>(origin_.y()),
                       static_cast<double>(origin_.z())};
  const std::uint64_t size[3] = {static_cast<std::uint64_t>(nx_), static_cast<std::uint64_t>(ny_),
                                 static_cast<std::uint64_t>(nz_)};
  std::uint8_t* const occ = occupied_.data();
  const std::uint64_t sy = static_cast<std::uint64_t>(nx_);
  const std::uint64_t sz = sy * static_cast<std::uint64_t>(ny_);
  int n = 0;
  for (const Eigen::Vector3d& p : points_m) {
    std::uint64_t l[3];
    std::uint64_t inside = p.allFinite() ? 1 : 0;
    double fl[3];
    internal::FloorDiv2(p.x(), p.y(), res, inv_res, &fl[0], &fl[1]);  // = FloorDiv per axis
    fl[2] = FloorDiv(p.z(), res, inv_res);
    for (int a = 0; a < 3; ++a) {
      // max(-1e9, .) first: a NaN (not finite, already outside) becomes -1e9, so the int
      // conversion is defined.
      const double c = std::min(1e9, std::max(-1e9, fl[a])) - o[a];
      l[a] = static_cast<std::uint64_t>(static_cast<std::int64_t>(c));
      inside &= l[a] < size[a] ? 1 : 0;  // negative values wrap to huge
    }
    const std::uint64_t mask = ~(inside - 1);  // all ones inside, 0 outside
    occ[(l[0] + l[1] * sy + l[2] * sz) & mask] |= static_cast<std::uint8_t>(inside);
    n += static_cast<int>(inside);
  }
  if (n > 0) {
    field_valid_ = false;
    empty_ = false;
  }
  return n;
}

// Squared distances above this (voxel units) end capped whatever else is near: every output of a
// pass is f[p] + (q - p)^2 >= f[p] for some input f[p], all integers, and an integer above
// cut = floor((cap / res)^2) + 2 has sqrt(.) * res > cap. Such entries are made +inf (kFarZ in the
// pass along z) so whole lines can be skipped; the minima below the cut, and so the field, are
// unchanged.
namespace {
constexpr std::int32_t kFarZ = std::numeric_limits<std::int32_t>::max();
double CutOff(const LocalMap3DOptions& o) {
  return std::floor((o.max_distance_m / o.resolution_m) * (o.max_distance_m / o.resolution_m)) +
         2.0;
}
}  // namespace

void LocalMap3D::UpdateDistanceField() {
  // Exact squared EDT by three separable 1D passes in voxel units. The pass along z runs here for
  // the whole window; the passes along x and y of a slice run in ComputeSlice when a query first
  // reads the slice. The squared distances are exact integers (in doubles) through every pass,
  // so this order gives the same field as any other.
  const std::size_t plane = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  zslice_any_.assign(static_cast<std::size_t>(nz_), 0);
  slice_ready_.assign(static_cast<std::size_t>(nz_), 0);
  field_valid_ = true;
  if (empty_) return;  // every slice computes to the cap
  zsq_.resize(occupied_.size());
  run_.resize(plane);
  const double cut = CutOff(options_);
  std::int32_t* const zsq = zsq_.data();
  std::int32_t* const run = run_.data();
  const std::uint8_t* const occ = occupied_.data();
  // Two sweeps along z with a running count per column (slice by slice, so the loops over a
  // slice vectorise): the distance to the nearest occupied voxel below, then above; nz_ = none.
  const std::int32_t none = nz_;
  std::fill(run, run + plane, none);
  for (int k = 0; k < nz_; ++k) {
    const std::uint8_t* o = occ + static_cast<std::size_t>(k) * plane;
    std::int32_t* out = zsq + static_cast<std::size_t>(k) * plane;
    for (std::size_t i = 0; i < plane; ++i) {
      run[i] = o[i] != 0 ? 0 : std::min(run[i] + 1, none);
      out[i] = run[i];
    }
  }
  const std::int32_t cut_i = static_cast<std::int32_t>(std::min(cut, 2.0e9));
  std::fill(run, run + plane, none);
  for (int k = nz_ - 1; k >= 0; --k) {
    const std::uint8_t* o = occ + static_cast<std::size_t>(k) * plane;
    std::int32_t* out = zsq + static_cast<std::size_t>(k) * plane;
    std::int32_t any = 0;
    for (std::size_t i = 0; i < plane; ++i) {
      run[i] = o[i] != 0 ? 0 : std::min(run[i] + 1, none);
      const std::int32_t m = std::min(out[i], run[i]);
      const std::int32_t sq = m * m;
      const std::int32_t value = m >= none || sq > cut_i ? kFarZ : sq;
      out[i] = value;
      any |= value != kFarZ ? 1 : 0;
    }
    zslice_any_[static_cast<std::size_t>(k)] = any != 0 ? 1 : 0;
  }
}

void LocalMap3D::ComputeSlice(int k) const {
  const std::size_t plane = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  const float cap_f = static_cast<float>(options_.max_distance_m);
  float* const out = distance_m_.data() + static_cast<std::size_t>(k) * plane;
  slice_ready_[static_cast<std::size_t>(k)] = 1;
  if (zslice_any_[static_cast<std::size_t>(k)] == 0) {
    std::fill(out, out + plane, cap_f);
    return;
  }
  const double cap = options_.max_distance_m;
  const double res = options_.resolution_m;
  const double cut = CutOff(options_);
  const std::size_t n = static_cast<std::size_t>(std::max(nx_, ny_));
  f_.resize(n);
  d_.resize(n);
  v_.resize(n);
  z_.resize(n + 1);
  plane_.resize(plane);
  double* const f = f_.data();
  double* const d = d_.data();
  int* const v = v_.data();
  double* const z = z_.data();
  double* const sq = plane_.data();
  const std::int32_t* const g = zsq_.data() + static_cast<std::size_t>(k) * plane;
  // Pass along x, row by row; a row without a finite entry stays +inf.
  for (int j = 0; j < ny_; ++j) {
    const std::size_t row = static_cast<std::size_t>(j) * static_cast<std::size_t>(nx_);
    bool finite = false;
    for (int i = 0; i < nx_; ++i) {
      const std::int32_t gi = g[row + static_cast<std::size_t>(i)];
      f[i] = gi == kFarZ ? kInf : static_cast<double>(gi);
      finite = finite || gi != kFarZ;
    }
    double* r = sq + row;
    if (!finite) {
      std::fill(r, r + nx_, kInf);
      continue;
    }
    internal::SquaredDistance1D(f, nx_, d, v, z);
    for (int i = 0; i < nx_; ++i) r[i] = d[i] > cut ? kInf : d[i];
  }
  // Pass along y, column by column, into the field.
  const std::size_t sy = static_cast<std::size_t>(nx_);
  for (int i = 0; i < nx_; ++i) {
    bool finite = false;
    for (int j = 0; j < ny_; ++j) {
      f[j] = sq[static_cast<std::size_t>(i) + static_cast<std::size_t>(j) * sy];
      finite = finite || f[j] != kInf;
    }
    if (!finite) {
      for (int j = 0; j < ny_; ++j) out[static_cast<std::size_t>(i) + j * sy] = cap_f;
      continue;
    }
    internal::SquaredDistance1D(f, ny_, d, v, z);
    for (int j = 0; j < ny_; ++j) {
      out[static_cast<std::size_t>(i) + j * sy] =
          static_cast<float>(d[j] == kInf ? cap : std::min(cap, std::sqrt(d[j]) * res));
    }
  }
}

bool LocalMap3D::IsOccupied(const Eigen::Vector3d& p_m) const {
  const Eigen::Vector3i v = WorldToVoxel(p_m);
  if (!InWindow(v)) return false;
  const Eigen::Vector3i l = v - origin_;
  return occupied_[LocalIndex(l.x(), l.y(), l.z())] != 0;
}

bool LocalMap3D::IsInflatedOccupied(const Eigen::Vector3d& p_m) const {
  return Distance(p_m) <= options_.uav_radius_m;
}

double LocalMap3D::VoxelDistance(const Eigen::Vector3i& v) const {
  SKETCHNAV_CHECK(field_valid_);
  if (!InWindow(v)) return options_.max_distance_m;
  const Eigen::Vector3i l = v - origin_;
  EnsureSlice(l.z());
  return distance_m_[LocalIndex(l.x(), l.y(), l.z())];
}

double LocalMap3D::Distance(const Eigen::Vector3d& p_m, Eigen::Vector3d* gradient) const {
  SKETCHNAV_CHECK_MSG(field_valid_, "LocalMap3D::Distance before UpdateDistanceField");
  if (gradient != nullptr) gradient->setZero();
  const double res = options_.resolution_m;
  const int size[3] = {nx_, ny_, nz_};
  int i0[3];
  double fr[3];
  bool clamped[3];
  for (int a = 0; a < 3; ++a) {
    const double w = p_m[a] / res - origin_[a];  // window coordinate, voxel units
    if (!(w >= 0.0 && w <= size[a])) return options_.max_distance_m;
    // Continuous index between voxel centres, clamped to the outermost centres.
    const double u = std::clamp(w - 0.5, 0.0, static_cast<double>(size[a] - 1));
    clamped[a] = u != w - 0.5;
    i0[a] = std::min(static_cast<int>(Floor(u)), size[a] - 2);
    fr[a] = u - i0[a];
  }
  EnsureSlice(i0[2]);
  EnsureSlice(i0[2] + 1);
  double c[2][2][2];
  for (int dz = 0; dz < 2; ++dz) {
    for (int dy = 0; dy < 2; ++dy) {
      for (int dx = 0; dx < 2; ++dx) {
        c[dx][dy][dz] = distance_m_[LocalIndex(i0[0] + dx, i0[1] + dy, i0[2] + dz)];
      }
    }
  }
  const double fx = fr[0], fy = fr[1], fz = fr[2];
  // Trilinear interpolation and its partial derivatives (per voxel, then / res for per metre).
  const double c00 = c[0][0][0] * (1 - fx) + c[1][0][0] * fx;
  const double c10 = c[0][1][0] * (1 - fx) + c[1][1][0] * fx;
  const double c01 = c[0][0][1] * (1 - fx) + c[1][0][1] * fx;
  const double c11 = c[0][1][1] * (1 - fx) + c[1][1][1] * fx;
  const double c0 = c00 * (1 - fy) + c10 * fy;
  const double c1 = c01 * (1 - fy) + c11 * fy;
  const double value = c0 * (1 - fz) + c1 * fz;
  if (gradient != nullptr) {
    const double gx =
        ((c[1][0][0] - c[0][0][0]) * (1 - fy) + (c[1][1][0] - c[0][1][0]) * fy) * (1 - fz) +
        ((c[1][0][1] - c[0][0][1]) * (1 - fy) + (c[1][1][1] - c[0][1][1]) * fy) * fz;
    const double gy = (c10 - c00) * (1 - fz) + (c11 - c01) * fz;
    const double gz = c1 - c0;
    *gradient =
        Eigen::Vector3d(clamped[0] ? 0.0 : gx, clamped[1] ? 0.0 : gy, clamped[2] ? 0.0 : gz) / res;
  }
  return value;
}

core::Result<ClearanceResult> LocalMap3D::CheckClearance(
    const std::vector<Eigen::Vector3d>& polyline, double step_m) const {
  if (polyline.empty()) return core::BadInput("polyline: must have at least one point");
  if (!(step_m > 0.0) || !std::isfinite(step_m)) {
    return core::BadInput(FieldMessage("step_m", step_m, "must be > 0 and finite"));
  }
  ClearanceResult r;
  r.min_distance_m = kInf;
  auto sample = [&](const Eigen::Vector3d& p, int segment) {
    const double d = Distance(p);
    ++r.samples;
    if (d < r.min_distance_m) {
      r.min_distance_m = d;
      r.at_m = p;
      r.segment = segment;
    }
  };
  sample(polyline.front(), 0);
  for (std::size_t s = 0; s + 1 < polyline.size(); ++s) {
    const Eigen::Vector3d& a = polyline[s];
    const Eigen::Vector3d& b = polyline[s + 1];
    const double pieces = std::ceil((b - a).norm() / step_m);
    if (!(pieces <= 1e7)) {
      return core::BadInput(FieldMessage("step_m", step_m,
                                         "gives more than 1e7 samples on segment " +
                                             std::to_string(s) +
                                             " (or the polyline is not finite)"));
    }
    const int n = std::max(1, static_cast<int>(pieces));
    for (int k = 1; k <= n; ++k) {
      sample(a + (b - a) * (static_cast<double>(k) / n), static_cast<int>(s));
    }
  }
  r.clearance_m = r.min_distance_m - options_.uav_radius_m;
  return r;
}

int LocalMap3D::OccupiedCount() const {
  int n = 0;
  for (std::uint8_t o : occupied_) n += o != 0 ? 1 : 0;
  return n;
}

}  // namespace sketchnav::map
