#include "sketchnav/map/dynamic_update.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "sketchnav/core/rng.hpp"

namespace sketchnav::map {
namespace {

using Eigen::Vector3d;

GridGeometry Geometry8x4() {
  GridGeometry g;
  g.resolution_m = 0.1;
  g.width = 80;
  g.height = 40;
  return g;
}

DynamicLayerOptions LayerOptions() {
  DynamicLayerOptions o;
  o.r_ins_m = 0.2;
  o.r_inf_m = 0.45;  // margin ceil(4.5) + 1 = 6 cells
  return o;
}

// Points on the line x = `x`, y = y0, y0 + 0.1, ... (n points), at height z.
std::vector<Vector3d> Line(double x, double y0, int n, double z = 1.5) {
  std::vector<Vector3d> p;
  for (int i = 0; i < n; ++i) p.emplace_back(x, y0 + 0.1 * i, z);
  return p;
}

int CountOccupied(const OccupancyGrid& g, std::uint8_t value) {
  int n = 0;
  for (std::size_t i = 0; i < g.size(); ++i) n += g[i] == value ? 1 : 0;
  return n;
}

bool SameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The updater's occupancy against a plain model of its documented rules: ray per hit cell (first
// point of the cell), every ray cell but the hit cell cleared (TraverseCells: one walk at a
// time), then hits marked. The updater dedupes the hits with per-cell stamps and marks them once
// per cell; the occupancy and the counts must be the same.
void ExpectModelOccupancy(const GridGeometry& g, const DynamicUpdateOptions& opt,
                          const std::vector<DynamicObservation>& frames) {
  auto made = DynamicMapUpdater::Create(g, LayerOptions(), opt);
  ASSERT_TRUE(made.ok());
  DynamicMapUpdater& u = *made;
  std::vector<std::uint8_t> model(g.Size(), 0);
  std::vector<Cell> cells;
  const double z_lo = opt.flight_height_m - opt.band_below_m;
  const double z_hi = opt.flight_height_m + opt.band_above_m;
  for (std::size_t frame = 0; frame < frames.size(); ++frame) {
    const DynamicObservation& obs = frames[frame];
    const core::Vec2 o = obs.sensor_origin_m.head<2>();
    std::vector<core::Vec2> used;
    for (const Vector3d& p : obs.points_m) {
      if (p.z() < z_lo || p.z() > z_hi || (p.head<2>() - o).norm() > opt.max_range_m) continue;
      used.push_back(p.head<2>());
    }
    std::vector<Cell> seen;
    int cleared = 0, marked = 0;
    for (const core::Vec2& q : used) {
      const Cell hit = g.WorldToCell(q);  // clamped to the grid's border: not for the dedupe
      const Cell raw{static_cast<int>(std::floor((q.x() - g.origin_m.x()) / g.resolution_m)),
                     static_cast<int>(std::floor((q.y() - g.origin_m.y()) / g.resolution_m))};
      if (std::find(seen.begin(), seen.end(), raw) != seen.end()) continue;
      seen.push_back(raw);
      TraverseCells(g, o, q, &cells);
      if (g.InBounds(hit)) {
        ASSERT_FALSE(cells.empty());
        ASSERT_EQ(cells.back(), hit);
        cells.pop_back();
      }
      for (const Cell& c : cells) {
        if (model[g.Index(c)] != 0) ++cleared;
        model[g.Index(c)] = 0;
      }
    }
    for (const core::Vec2& q : used) {
      const Cell hit = g.WorldToCell(q);
      if (!g.InBounds(hit)) continue;
      if (model[g.Index(hit)] == 0) ++marked;
      model[g.Index(hit)] = 1;
    }
    auto st = u.Update(obs);
    ASSERT_TRUE(st.ok());
    EXPECT_EQ(st->cells_cleared, cleared) << "frame " << frame;
    EXPECT_EQ(st->cells_marked, marked) << "frame " << frame;
    EXPECT_EQ(st->points_used, static_cast<int>(std::count_if(used.begin(), used.end(), [&](
        const core::Vec2& q) { return g.InBounds(g.WorldToCell(q)); })));
    for (std::size_t i = 0; i < g.Size(); ++i) {
      ASSERT_EQ(u.occupancy()[i], model[i]) << "frame " << frame << " cell " << i;
    }
  }
}

// Random clouds with origins inside and outside the grid, 300 frames (past the wrap of the
// one-byte hit stamps at 255).
TEST(DynamicUpdateTest, RayClearingMatchesOneRayAtATime) {
  DynamicUpdateOptions opt;
  opt.max_range_m = 5.0;
  core::Rng rng(31);
  std::vector<DynamicObservation> frames(300);
  for (std::size_t frame = 0; frame < frames.size(); ++frame) {
    DynamicObservation& obs = frames[frame];
    obs.t_s = 0.1 * static_cast<double>(frame);
    // Origins mostly inside the 8 m x 4 m grid, some outside it.
    obs.sensor_origin_m = Vector3d(rng.Uniform(-1.0, 9.0), rng.Uniform(-1.0, 5.0), 1.5);
    const int n = static_cast<int>(rng.UniformInt(0, 400));
    for (int k = 0; k < n; ++k) {
      // Clustered points (many per cell), some out of the band or the grid.
      obs.points_m.emplace_back(rng.Uniform(-1.0, 9.0), rng.Uniform(-1.0, 5.0),
                                rng.Uniform(1.0, 2.0));
      const Vector3d base = obs.points_m.back();
      for (int r = 0; r < 3; ++r) {
        obs.points_m.emplace_back(base.x() + rng.Uniform(-0.05, 0.05),
                                  base.y() + rng.Uniform(-0.05, 0.05), 1.5);
      }
    }
  }
  ExpectModelOccupancy(Geometry8x4(), opt, frames);
}

// Rays whose step keys tie or nearly tie (a ray through cell corners, where the walk's x-first
// rule decides): origins and points on cell corners, centres and edges, slopes 0, +-1, +-2,
// +-1/2, +-1/3, +-3, 5/3, at resolutions 0.125 m (exact in binary) and 0.1 m (rounded), each
// frame after a dense field of hits that its rays then clear.
TEST(DynamicUpdateTest, RayClearingMatchesOneRayAtATimeOnAlignedRays) {
  for (const double res : {0.125, 0.1}) {
    GridGeometry g;
    g.resolution_m = res;
    g.width = 64;
    g.height = 48;
    DynamicUpdateOptions opt;
    opt.max_range_m = 20.0;
    std::vector<DynamicObservation> frames;
    const double offsets[] = {0.0, 0.5, 0.25};  // corner, centre, edge (in cells)
    const int slopes[][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}, {2, 1}, {1, 2}, {-2, 1},
                             {1, -2}, {3, 1}, {1, 3}, {-3, -1}, {-1, -3}, {5, 3}};
    int frame = 0;
    for (const double oo : offsets) {
      for (const double po : offsets) {
        DynamicObservation obs;
        obs.t_s = 0.1 * frame++;
        const double ox = (31 + oo) * res;
        const double oy = (23 + oo) * res;
        obs.sensor_origin_m = Vector3d(ox, oy, 1.5);
        for (const auto& sl : slopes) {
          for (int k = 1; k <= 9; ++k) {
            for (const int sign : {1, -1}) {
              obs.points_m.emplace_back(ox + (sign * sl[0] * k + po - oo) * res,
                                        oy + (sign * sl[1] * k + po - oo) * res, 1.5);
            }
          }
        }
        // First a dense wall of hits in every direction, then the rays of this frame clear it.
        DynamicObservation wall;
        wall.t_s = obs.t_s - 0.05;
        wall.sensor_origin_m = obs.sensor_origin_m;
        for (int y = 0; y < g.height; ++y) {
          for (int x = 0; x < g.width; ++x) {
            if ((x + y) % 3 == 0) wall.points_m.emplace_back((x + 0.5) * res, (y + 0.5) * res, 1.5);
          }
        }
        frames.push_back(wall);
        frames.push_back(obs);
      }
    }
    ExpectModelOccupancy(g, opt, frames);
  }
}

TEST(DynamicUpdateTest, DefaultOptionsAreValid) {
  EXPECT_TRUE(DynamicUpdateOptions{}.Validate().ok());
}

TEST(DynamicUpdateTest, BadOptionsAndInput) {
  DynamicUpdateOptions o;
  o.decay_s = -1.0;
  EXPECT_EQ(o.Validate().message(), "decay_s = -1: must be 0 (no decay) or > 0, and finite");
  o = {};
  o.max_range_m = 0.0;
  EXPECT_EQ(o.Validate().message(), "max_range_m = 0: must be > 0 and finite");
  auto u = DynamicMapUpdater::Create(Geometry8x4(), LayerOptions(), {});
  ASSERT_TRUE(u.ok());
  DynamicObservation obs;
  obs.t_s = 2.0;
  ASSERT_TRUE(u->Update(obs).ok());
  obs.t_s = 1.0;
  EXPECT_EQ(u->Update(obs).status().message(),
            "t_s = 1: must be finite and >= the previous update's t_s (2)");
}

TEST(DynamicUpdateTest, TraverseCellsHandCases) {
  GridGeometry g;
  g.resolution_m = 1.0;
  g.width = 10;
  g.height = 10;
  std::vector<Cell> c;
  // y = 0.5 + (x - 0.5) / 3 crosses x = 1 first, then x = 2 and y = 1 together (x first).
  TraverseCells(g, {0.5, 0.5}, {3.5, 1.5}, &c);
  EXPECT_EQ(c, (std::vector<Cell>{{0, 0}, {1, 0}, {2, 0}, {2, 1}, {3, 1}}));
  TraverseCells(g, {0.5, 3.5}, {0.5, 0.5}, &c);
  EXPECT_EQ(c, (std::vector<Cell>{{0, 3}, {0, 2}, {0, 1}, {0, 0}}));
  // Starting outside the grid: out-of-grid cells are skipped.
  TraverseCells(g, {-1.5, 0.5}, {1.5, 0.5}, &c);
  EXPECT_EQ(c, (std::vector<Cell>{{0, 0}, {1, 0}}));
}

TEST(DynamicUpdateTest, WallMarksThenClearsByRayCastingOnlyInsideTheWindow) {
  auto made = DynamicMapUpdater::Create(Geometry8x4(), LayerOptions(), {});
  ASSERT_TRUE(made.ok());
  DynamicMapUpdater& u = *made;
  // Scan 1 from (0.55, 2.05): a wall at x = 3.05, y = 1.05 .. 2.95 (cells x = 30, y = 10..29),
  // plus a floor point and a ceiling point outside the height band [1.2, 1.8].
  DynamicObservation s1;
  s1.t_s = 0.0;
  s1.sensor_origin_m = {0.55, 2.05, 1.5};
  s1.points_m = Line(3.05, 1.05, 20);
  s1.points_m.emplace_back(2.05, 2.05, 0.2);
  s1.points_m.emplace_back(2.05, 2.05, 2.9);
  auto st = u.Update(s1);
  ASSERT_TRUE(st.ok());
  EXPECT_EQ(st->points_used, 20);
  EXPECT_EQ(st->cells_marked, 20);
  EXPECT_EQ(CountOccupied(u.occupancy(), 1), 20);
  for (int y = 10; y < 30; ++y) EXPECT_EQ(u.occupancy().at(30, y), 1) << y;
  EXPECT_EQ(u.occupancy().at(20, 20), 0);  // the out-of-band points marked nothing
  // Bounds: origin cell (5, 20) and hits (30, 10..29); costs in the bounds grown by 6 cells.
  EXPECT_EQ(st->bounds.x_min, 5);
  EXPECT_EQ(st->bounds.y_min, 10);
  EXPECT_EQ(st->bounds.x_max, 31);
  EXPECT_EQ(st->bounds.y_max, 30);
  EXPECT_EQ(st->cost_window.x_min, 0);
  EXPECT_EQ(st->cost_window.y_min, 4);
  EXPECT_EQ(st->cost_window.x_max, 37);
  EXPECT_EQ(st->cost_window.y_max, 36);
  EXPECT_FLOAT_EQ(u.layer().base().at(30, 20), 254.0f);

  // Scan 2 from (7.55, 2.05): a post at (6.05, 2.05), cell (60, 20), far from the wall.
  DynamicObservation s2;
  s2.t_s = 0.1;
  s2.sensor_origin_m = {7.55, 2.05, 1.5};
  s2.points_m = {Vector3d(6.05, 2.05, 1.5)};
  ASSERT_TRUE(u.Update(s2).ok());
  EXPECT_EQ(u.occupancy().at(60, 20), 1);

  // Scan 3 from (0.55, 2.05): the wall is gone; hits at x = 3.85, y = 0.45 .. 3.65 (cells x = 38,
  // y = 4..36). Their rays cross x = 3.05 at spacing 0.076 m < 0.1 m over y = 0.84 .. 3.26, so
  // every wall cell is traversed and cleared.
  const CostGrid base_before = u.layer().base();
  const CostGrid trend_before = u.layer().trend();
  const CostGrid dyn_before = u.layer().dyn();
  DynamicObservation s3;
  s3.t_s = 0.2;
  s3.sensor_origin_m = {0.55, 2.05, 1.5};
  s3.points_m = Line(3.85, 0.45, 33);
  st = u.Update(s3);
  ASSERT_TRUE(st.ok());
  EXPECT_EQ(st->cells_cleared, 20);
  EXPECT_EQ(st->cells_marked, 33);
  for (int y = 10; y < 30; ++y) EXPECT_EQ(u.occupancy().at(30, y), 0) << y;
  EXPECT_EQ(u.occupancy().at(60, 20), 1);  // the post is not on any ray
  EXPECT_EQ(CountOccupied(u.occupancy(), 1), 34);
  EXPECT_LT(u.layer().base().at(30, 20), 254.0f);
  // Bounds x 5..38, y 4..36; the cost window adds 6 cells: x [0, 45), y [0, 40).
  const CellWindow w = st->cost_window;
  EXPECT_EQ(w.x_min, 0);
  EXPECT_EQ(w.y_min, 0);
  EXPECT_EQ(w.x_max, 45);
  EXPECT_EQ(w.y_max, 40);
  int outside = 0;
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 80; ++x) {
      if (x >= w.x_min && x < w.x_max && y >= w.y_min && y < w.y_max) continue;
      ++outside;
      EXPECT_TRUE(SameBits(u.layer().base().at(x, y), base_before.at(x, y))) << x << "," << y;
      EXPECT_TRUE(SameBits(u.layer().trend().at(x, y), trend_before.at(x, y))) << x << "," << y;
      EXPECT_TRUE(SameBits(u.layer().dyn().at(x, y), dyn_before.at(x, y))) << x << "," << y;
    }
  }
  EXPECT_EQ(outside, 35 * 40);
  EXPECT_FLOAT_EQ(u.layer().base().at(60, 20), 254.0f);  // the post's cost survived
}

TEST(DynamicUpdateTest, WithoutRayCastingObstaclesDecay) {
  DynamicUpdateOptions o;
  o.clear_by_raycast = false;
  o.decay_s = 1.0;
  auto made = DynamicMapUpdater::Create(Geometry8x4(), LayerOptions(), o);
  ASSERT_TRUE(made.ok());
  DynamicMapUpdater& u = *made;
  DynamicObservation s;
  s.sensor_origin_m = {0.55, 2.05, 1.5};
  s.points_m = Line(3.05, 1.05, 20);
  ASSERT_TRUE(u.Update(s).ok());
  s.points_m = Line(3.85, 0.45, 33);  // rays through the wall do not clear it
  s.t_s = 0.5;
  auto st = u.Update(s);
  ASSERT_TRUE(st.ok());
  EXPECT_EQ(st->cells_cleared, 0);
  EXPECT_EQ(CountOccupied(u.occupancy(), 1), 53);
  s.points_m.clear();
  s.t_s = 1.0;  // the wall is 1.0 s old: not yet stale (> decay_s clears)
  st = u.Update(s);
  ASSERT_TRUE(st.ok());
  EXPECT_EQ(st->cells_decayed, 0);
  s.t_s = 1.2;  // wall 1.2 s old: decays; the second line is 0.7 s old and stays
  st = u.Update(s);
  ASSERT_TRUE(st.ok());
  EXPECT_EQ(st->cells_decayed, 20);
  EXPECT_EQ(CountOccupied(u.occupancy(), 1), 33);
  EXPECT_EQ(u.occupancy().at(30, 20), 0);
  EXPECT_EQ(st->bounds.x_min, 30);  // only the decayed cells bound this update
  EXPECT_EQ(st->bounds.x_max, 31);
}

TEST(DynamicUpdateTest, NeighbourDiscsMoveWithTheNeighbour) {
  DynamicUpdateOptions o;
  o.neighbour_radius_m = 0.25;
  auto made = DynamicMapUpdater::Create(Geometry8x4(), LayerOptions(), o);
  ASSERT_TRUE(made.ok());
  DynamicMapUpdater& u = *made;
  DynamicObservation s;
  s.neighbours_m = {{2.05, 2.05}};
  ASSERT_TRUE(u.Update(s).ok());
  // Cells with i^2 + j^2 <= 6.25 (offsets in cells): 5 + 2 * 5 + 2 * 3 = 21.
  EXPECT_EQ(CountOccupied(u.occupancy(), 2), 21);
  EXPECT_EQ(u.occupancy().at(20, 20), 2);
  EXPECT_EQ(u.occupancy().at(22, 21), 2);
  EXPECT_EQ(u.occupancy().at(22, 22), 0);
  EXPECT_FLOAT_EQ(u.layer().base().at(20, 20), 254.0f);
  s.t_s = 0.1;
  s.neighbours_m = {{5.05, 3.05}};
  ASSERT_TRUE(u.Update(s).ok());
  EXPECT_EQ(CountOccupied(u.occupancy(), 2), 21);
  EXPECT_EQ(u.occupancy().at(20, 20), 0);
  EXPECT_EQ(u.occupancy().at(50, 30), 2);
  EXPECT_LT(u.layer().base().at(20, 20), 254.0f);
}

// Random obstacles (a few static posts seen with noise, a moving blob, a neighbour UAV that
// comes and goes, decay on) from sensor origins that wander: after every update the layer's
// C_base equals the whole grid's recomputation cell for cell, and C_trend / C_dyn equal those of
// a reference layer that recomputes C_base over the whole cost window at every update (the
// windowed EDT and the change window are exact, also at the window borders).
TEST(DynamicUpdateTest, WindowedUpdatesEqualFullRecomputationOnRandomSequences) {
  for (int seed = 0; seed < 6; ++seed) {
    DynamicUpdateOptions o;
    o.decay_s = seed % 2 == 0 ? 0.35 : 0.0;
    o.max_range_m = 3.0;  // small views: windows move and overlap
    DynamicLayerOptions lo = LayerOptions();
    lo.window = 1 + seed % 4;
    lo.k_d = seed == 3 ? -0.5 : 1.0;
    auto made = DynamicMapUpdater::Create(Geometry8x4(), lo, o);
    auto ref = DynamicLayer::Create(Geometry8x4(), lo);
    ASSERT_TRUE(made.ok() && ref.ok());
    DynamicMapUpdater& u = *made;
    core::Rng rng(17, static_cast<std::uint64_t>(seed));
    int recomputed = 0;
    for (int t = 0; t < 40; ++t) {
      DynamicObservation obs;
      obs.t_s = 0.1 * t;
      obs.sensor_origin_m = {rng.Uniform(0.0, 8.0), rng.Uniform(0.0, 4.0), 1.5};
      const int n = static_cast<int>(rng.UniformInt(0, 60));
      for (int k = 0; k < n; ++k) {
        const int which = static_cast<int>(rng.UniformInt(0, 3));
        const double cx = which == 0 ? 2.0 : which == 1 ? 5.5 : 1.0 + 0.15 * t;
        const double cy = which == 0 ? 1.0 : which == 1 ? 3.0 : 2.0;
        obs.points_m.emplace_back(cx + rng.Uniform(-0.3, 0.3), cy + rng.Uniform(-0.3, 0.3),
                                  rng.Uniform(1.0, 2.0));
      }
      if (rng.Bernoulli(0.5)) obs.neighbours_m.push_back({rng.Uniform(0.0, 8.0), 0.5});
      auto st = u.Update(obs);
      ASSERT_TRUE(st.ok()) << st.status().message();
      if (!st->cost_window.Empty()) {
        ASSERT_TRUE(ref->Update(u.occupancy(), st->cost_window).ok());
      }
      if (!st->changed.Empty()) ++recomputed;
      const CostGrid full = ComputeBaseCost(u.occupancy(), u.occupancy().geometry().Full(), lo);
      for (std::size_t i = 0; i < full.size(); ++i) {
        ASSERT_TRUE(SameBits(u.layer().base()[i], full[i]))
            << "seed " << seed << " t " << t << " cell " << i << ": " << u.layer().base()[i]
            << " vs " << full[i];
        ASSERT_TRUE(SameBits(u.layer().base()[i], ref->base()[i])) << seed << " " << t << " " << i;
        ASSERT_TRUE(SameBits(u.layer().trend()[i], ref->trend()[i])) << seed << " " << t << " " << i;
        ASSERT_TRUE(SameBits(u.layer().dyn()[i], ref->dyn()[i])) << seed << " " << t << " " << i;
      }
    }
    EXPECT_GT(recomputed, 10) << "seed " << seed << ": the sequence must change the map";
  }
}

// The change window: an update that sees only cells already occupied changes nothing, so its
// `changed` is empty while its cost window still takes a time step (the trend decays).
TEST(DynamicUpdateTest, RepeatedScanChangesNothingButStepsTheTrend) {
  DynamicLayerOptions lo = LayerOptions();
  lo.window = 2;
  auto made = DynamicMapUpdater::Create(Geometry8x4(), lo, {});
  ASSERT_TRUE(made.ok());
  DynamicMapUpdater& u = *made;
  DynamicObservation s;
  s.sensor_origin_m = {0.55, 2.05, 1.5};
  s.points_m = Line(3.05, 1.05, 20);
  auto st = u.Update(s);  // first observation of every cell: no score yet
  ASSERT_TRUE(st.ok());
  EXPECT_EQ(st->changed.x_min, 30);
  EXPECT_EQ(st->changed.x_max, 31);
  EXPECT_EQ(st->changed.y_min, 10);
  EXPECT_EQ(st->changed.y_max, 30);
  EXPECT_FLOAT_EQ(u.layer().trend().at(30, 20), 0.0f);
  s.t_s = 0.1;
  st = u.Update(s);
  ASSERT_TRUE(st.ok());
  EXPECT_TRUE(st->changed.Empty());
  EXPECT_EQ(st->cells_marked + st->cells_cleared, 0);
  EXPECT_FALSE(st->cost_window.Empty());
  EXPECT_EQ(u.layer().ValidScores({30, 20}), 1);
  EXPECT_DOUBLE_EQ(u.layer().Score({30, 20}), 0.0);
  EXPECT_FLOAT_EQ(u.layer().dyn().at(30, 20), 254.0f);
}

// points_view reads the cloud in place and ignores points_m; over 300 updates (the per-update
// hit stamps wrap at 255) the occupancy, the stats and C_dyn equal an updater given the copy.
TEST(DynamicUpdateTest, PointsViewGivesTheSameUpdatesAsACopy) {
  DynamicUpdateOptions opt;
  opt.decay_s = 0.35;
  auto a = DynamicMapUpdater::Create(Geometry8x4(), LayerOptions(), opt);
  auto b = DynamicMapUpdater::Create(Geometry8x4(), LayerOptions(), opt);
  ASSERT_TRUE(a.ok() && b.ok());
  core::Rng rng(77);
  for (int frame = 0; frame < 300; ++frame) {
    DynamicObservation copy;
    copy.t_s = 0.1 * frame;
    copy.sensor_origin_m = Vector3d(rng.Uniform(0.0, 8.0), rng.Uniform(0.0, 4.0), 1.5);
    const int n = static_cast<int>(rng.UniformInt(0, 40));
    for (int k = 0; k < n; ++k) {
      copy.points_m.emplace_back(rng.Uniform(-1.0, 9.0), rng.Uniform(-1.0, 5.0),
                                 rng.Uniform(1.1, 1.9));
    }
    if (frame % 7 == 0) copy.points_m.emplace_back(std::nan(""), 1.0, 1.5);
    DynamicObservation view = copy;
    const std::vector<Vector3d> cloud = copy.points_m;
    view.points_m = Line(1.05, 0.05, 30);  // ignored
    view.points_view = &cloud;
    auto sa = a->Update(copy);
    auto sb = b->Update(view);
    ASSERT_TRUE(sa.ok() && sb.ok());
    EXPECT_EQ(sa->points_used, sb->points_used) << "frame " << frame;
    EXPECT_EQ(sa->cells_marked, sb->cells_marked) << "frame " << frame;
    EXPECT_EQ(sa->cells_cleared, sb->cells_cleared) << "frame " << frame;
    EXPECT_EQ(sa->cells_decayed, sb->cells_decayed) << "frame " << frame;
    for (std::size_t i = 0; i < a->occupancy().size(); ++i) {
      ASSERT_EQ(a->occupancy()[i], b->occupancy()[i]) << "frame " << frame << " cell " << i;
      ASSERT_TRUE(SameBits(a->layer().dyn()[i], b->layer().dyn()[i]));
    }
  }
}

}  // namespace
}  // namespace sketchnav::map
