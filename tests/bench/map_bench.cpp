// Google Benchmark programs for lib/map (issue 4, "Speed"). Not run by `make test`. CPU time,
// one core.
//   BM_DynamicUpdate/<kind>: one DynamicMapUpdater::Update from a 20k-point cloud on a 20 m x 20 m
//   grid at 5 cm, the points inside the 10 m x 10 m square around the sensor (a room's four walls
//   and two pillars, +-1.5 cm noise, inside the +-0.3 m height band). kind 0: steady state (every
//   frame a fresh noisy sample of the same static walls: most points hit cells already occupied);
//   kind 1: as 0 plus a pedestrian-sized blob (0.4 m) that moves 5 cm per frame.
//   BM_DistanceTransform/<n>: exact EDT of an n x n grid at 5 cm with the same walls (the full
//   transform that DistanceTransform(occupancy) computes).
//   BM_ComputeBaseCost: C_base over the 10 m x 10 m window (200 x 200 cells) of that grid.
//   BM_LocalMap3DDistanceField/<reads>: LocalMap3D::UpdateDistanceField after inserting the 20k
//   cloud, then reads: 0 every voxel (the whole field: all z-slices computed), 1 Distance at 400
//   points of a 3 m segment at the sensor's height (as the optimiser and the safety check read it:
//   two slices computed).

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "sketchnav/core/rng.hpp"
#include "sketchnav/map/dynamic_update.hpp"
#include "sketchnav/map/inflation.hpp"
#include "sketchnav/map/local_map3d.hpp"

namespace {

using Eigen::Vector3d;
using sketchnav::core::Rng;
using sketchnav::map::CellWindow;
using sketchnav::map::DynamicLayerOptions;
using sketchnav::map::DynamicMapUpdater;
using sketchnav::map::DynamicObservation;
using sketchnav::map::DynamicUpdateOptions;
using sketchnav::map::GridGeometry;
using sketchnav::map::OccupancyGrid;

constexpr int kPoints = 20000;
const Vector3d kSensor(10.0, 10.0, 1.5);

GridGeometry Grid(int n) {
  GridGeometry g;
  g.resolution_m = 0.05;
  g.width = n;
  g.height = n;
  return g;
}

// A point on the room's walls (the square of half-size 4.9 m around the sensor) or on one of two
// pillars (radius 0.3 m), noisy, inside the height band; `blob_x` >= 0 adds a pedestrian there.
Vector3d RoomPoint(Rng& rng, double blob_x) {
  const double noise = 0.015;
  const double z = kSensor.z() + rng.Uniform(-0.25, 0.25);
  const double u = rng.Uniform(0.0, 1.0);
  double x = 0.0;
  double y = 0.0;
  if (blob_x >= 0.0 && u < 0.05) {
    const double a = rng.Uniform(0.0, 2.0 * M_PI);
    x = blob_x + 0.2 * std::cos(a);
    y = 12.0 + 0.2 * std::sin(a);
  } else if (u < 0.15) {
    const double a = rng.Uniform(0.0, 2.0 * M_PI);
    const double cx = u < 0.1 ? 7.5 : 12.5;
    x = cx + 0.3 * std::cos(a);
    y = 8.0 + 0.3 * std::sin(a);
  } else {
    const double s = rng.Uniform(-4.9, 4.9);
    const int wall = static_cast<int>(rng.Uniform(0.0, 4.0));
    x = kSensor.x() + (wall == 0 ? -4.9 : wall == 1 ? 4.9 : s);
    y = kSensor.y() + (wall == 2 ? -4.9 : wall == 3 ? 4.9 : s);
  }
  return Vector3d(x + rng.Uniform(-noise, noise), y + rng.Uniform(-noise, noise), z);
}

std::vector<DynamicObservation> Frames(int kind, int n) {
  Rng rng(4, static_cast<std::uint64_t>(kind));
  std::vector<DynamicObservation> frames(static_cast<std::size_t>(n));
  for (int f = 0; f < n; ++f) {
    DynamicObservation& o = frames[static_cast<std::size_t>(f)];
    o.t_s = 0.1 * f;
    o.sensor_origin_m = kSensor;
    const double blob_x = kind == 1 ? 8.0 + 0.05 * f : -1.0;
    for (int k = 0; k < kPoints; ++k) o.points_m.push_back(RoomPoint(rng, blob_x));
  }
  return frames;
}

void BM_DynamicUpdate(benchmark::State& state) {
  const int kind = static_cast<int>(state.range(0));
  const int kFrames = 64;
  std::vector<DynamicObservation> frames = Frames(kind, kFrames);
  auto made = DynamicMapUpdater::Create(Grid(400), DynamicLayerOptions{}, DynamicUpdateOptions{});
  if (!made.ok()) {
    state.SkipWithError("create failed");
    return;
  }
  DynamicMapUpdater& updater = *made;
  (void)updater.Update(frames[0]);  // the first frame marks the walls
  int f = 1;
  double t_s = frames.back().t_s;
  std::int64_t changed = 0;
  std::int64_t updates = 0;
  for (auto _ : state) {
    DynamicObservation& o = frames[static_cast<std::size_t>(f)];
    t_s += 0.1;
    o.t_s = t_s;
    auto st = updater.Update(o);
    if (!st.ok()) {
      state.SkipWithError("update failed");
      return;
    }
    changed += st->cells_marked + st->cells_cleared;
    ++updates;
    f = f + 1 < kFrames ? f + 1 : 1;
  }
  state.counters["changed_cells"] =
      static_cast<double>(changed) / static_cast<double>(updates > 0 ? updates : 1);
}
BENCHMARK(BM_DynamicUpdate)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

OccupancyGrid RoomOccupancy(int n) {
  OccupancyGrid occ(Grid(n), 0);
  Rng rng(5, 0);
  for (int k = 0; k < kPoints; ++k) {
    const Vector3d p = RoomPoint(rng, -1.0);
    const auto c = occ.geometry().WorldToCell(p.head<2>());
    if (occ.InBounds(c)) occ.at(c) = 1;
  }
  return occ;
}

void BM_DistanceTransform(benchmark::State& state) {
  const OccupancyGrid occ = RoomOccupancy(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const auto d = sketchnav::map::DistanceTransform(occ);
    benchmark::DoNotOptimize(d[0]);
  }
}
BENCHMARK(BM_DistanceTransform)->Arg(400)->Unit(benchmark::kMicrosecond);

void BM_ComputeBaseCost(benchmark::State& state) {
  const OccupancyGrid occ = RoomOccupancy(400);
  const CellWindow w{100, 100, 300, 300};
  for (auto _ : state) {
    const auto c = sketchnav::map::ComputeBaseCost(occ, w, DynamicLayerOptions{});
    benchmark::DoNotOptimize(c[0]);
  }
}
BENCHMARK(BM_ComputeBaseCost)->Unit(benchmark::kMicrosecond);

void BM_LocalMap3DDistanceField(benchmark::State& state) {
  auto made = sketchnav::map::LocalMap3D::Create(sketchnav::map::LocalMap3DOptions{});
  if (!made.ok()) {
    state.SkipWithError("create failed");
    return;
  }
  sketchnav::map::LocalMap3D& map = *made;
  map.Recenter(kSensor);
  const std::vector<DynamicObservation> frames = Frames(0, 1);
  map.InsertPoints(frames[0].points_m);
  const bool whole = state.range(0) == 0;
  const Eigen::Vector3i o = map.origin_index();
  const auto& opt = map.options();
  for (auto _ : state) {
    map.UpdateDistanceField();
    double sum = 0.0;
    if (whole) {
      for (int z = 0; z < opt.size_z; ++z) {
        for (int y = 0; y < opt.size_xy; ++y) {
          for (int x = 0; x < opt.size_xy; ++x) sum += map.VoxelDistance(o + Eigen::Vector3i(x, y, z));
        }
      }
    } else {
      for (int k = 0; k < 400; ++k) sum += map.Distance(kSensor + Vector3d(0.0075 * k, 0.3, 0.0));
    }
    benchmark::DoNotOptimize(sum);
  }
}
BENCHMARK(BM_LocalMap3DDistanceField)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
