#include "sketchnav/map/inflation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "sketchnav/core/rng.hpp"

namespace sketchnav::map {
namespace {

// Costs are stored as float: 24-bit mantissa, so values up to 254 carry ~2e-5 absolute error.
constexpr double kFloatCostTol = 1e-4;

GridGeometry Geometry(int w, int h, double res) {
  GridGeometry g;
  g.resolution_m = res;
  g.width = w;
  g.height = h;
  return g;
}

DynamicLayerOptions HandOptions() {
  DynamicLayerOptions o;
  o.beta = 100.0;
  o.alpha = 2.0;
  o.r_ins_m = 0.5;
  o.r_inf_m = 1.5;
  return o;
}

TEST(DynamicLayerOptionsTest, DefaultOptionsAreValid) {
  EXPECT_TRUE(DynamicLayerOptions{}.Validate().ok());
}

TEST(DynamicLayerOptionsTest, ValidateNamesFieldValueAndRule) {
  DynamicLayerOptions o;
  o.r_ins_m = -0.1;
  EXPECT_EQ(o.Validate().message(), "r_ins_m = -0.1: must be >= 0 and finite");
  o = DynamicLayerOptions{};
  o.r_inf_m = 0.2;
  EXPECT_EQ(o.Validate().message(), "r_inf_m = 0.2: must be >= r_ins_m (0.25)");
  o = DynamicLayerOptions{};
  o.window = 0;
  EXPECT_EQ(o.Validate().message(), "window = 0: must be in [1, 32]");
  o = DynamicLayerOptions{};
  o.beta = -1.0;
  EXPECT_EQ(o.Validate().message(), "beta = -1: must be >= 0 and finite");
  o = DynamicLayerOptions{};
  o.k_t = -2.0;
  EXPECT_EQ(o.Validate().message(), "k_t = -2: must be >= 0 and finite");
  o = DynamicLayerOptions{};
  o.c_lethal = std::numeric_limits<double>::infinity();
  EXPECT_EQ(o.Validate().message(), "c_lethal = inf: must be > 0 and finite");
}

TEST(DistanceTransformTest, SingleObstacleKnownDistances) {
  OccupancyGrid occ(Geometry(5, 5, 1.0), 0);
  occ.at(0, 0) = 1;
  const Grid2D<float> d = DistanceTransform(occ);
  EXPECT_FLOAT_EQ(d.at(0, 0), 0.0f);
  EXPECT_FLOAT_EQ(d.at(3, 4), 5.0f);
  EXPECT_FLOAT_EQ(d.at(1, 1), static_cast<float>(std::sqrt(2.0)));
  EXPECT_FLOAT_EQ(d.at(4, 0), 4.0f);
}

TEST(DistanceTransformTest, ScalesWithResolutionAndPicksNearest) {
  OccupancyGrid occ(Geometry(6, 1, 0.5), 0);
  occ.at(0, 0) = 1;
  occ.at(5, 0) = 1;
  const Grid2D<float> d = DistanceTransform(occ);
  const float expected[] = {0.0f, 0.5f, 1.0f, 1.0f, 0.5f, 0.0f};
  for (int x = 0; x < 6; ++x) EXPECT_FLOAT_EQ(d.at(x, 0), expected[x]) << "x = " << x;
}

TEST(DistanceTransformTest, EmptyGridIsInfinite) {
  OccupancyGrid occ(Geometry(3, 2, 1.0), 0);
  const Grid2D<float> d = DistanceTransform(occ);
  for (std::size_t i = 0; i < d.size(); ++i) EXPECT_TRUE(std::isinf(d[i]));
}

TEST(DistanceTransformTest, MatchesBruteForceOnRandomGrids) {
  core::Rng rng(42, 1);
  for (int trial = 0; trial < 10; ++trial) {
    const int w = static_cast<int>(rng.UniformInt(1, 23));
    const int h = static_cast<int>(rng.UniformInt(1, 17));
    OccupancyGrid occ(Geometry(w, h, 0.1), 0);
    for (std::size_t i = 0; i < occ.size(); ++i) occ[i] = rng.Bernoulli(0.1) ? 1 : 0;
    const Grid2D<float> d = DistanceTransform(occ);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        double best = std::numeric_limits<double>::infinity();
        for (int oy = 0; oy < h; ++oy) {
          for (int ox = 0; ox < w; ++ox) {
            if (occ.at(ox, oy) == 0) continue;
            best = std::min(best, std::hypot(ox - x, oy - y) * 0.1);
          }
        }
        if (std::isinf(best)) {
          EXPECT_TRUE(std::isinf(d.at(x, y)));
        } else {
          EXPECT_NEAR(d.at(x, y), best, 1e-6) << "trial " << trial << " cell " << x << "," << y;
        }
      }
    }
  }
}

TEST(DistanceTransformTest, WindowIgnoresObstaclesOutside) {
  OccupancyGrid occ(Geometry(8, 1, 1.0), 0);
  occ.at(0, 0) = 1;
  occ.at(7, 0) = 1;
  const Grid2D<float> d = DistanceTransform(occ, {2, 0, 8, 1});
  EXPECT_TRUE(std::isinf(d.at(0, 0)));  // outside the window
  EXPECT_FLOAT_EQ(d.at(2, 0), 5.0f);    // the obstacle at x = 0 is not seen
  EXPECT_FLOAT_EQ(d.at(6, 0), 1.0f);
}

TEST(InflationTest, ExponentialInsideRadiusZeroBeyond) {
  const DynamicLayerOptions o = HandOptions();
  EXPECT_DOUBLE_EQ(InflationCost(0.5, o), 100.0);                 // d = r_ins: beta
  EXPECT_NEAR(InflationCost(1.0, o), 36.787944117144235, 1e-12);  // 100 e^-1
  EXPECT_NEAR(InflationCost(1.5, o), 13.533528323661270, 1e-12);  // 100 e^-2, d = r_inf kept
  EXPECT_DOUBLE_EQ(InflationCost(1.5000001, o), 0.0);
  EXPECT_NEAR(InflationCost(0.25, o), 164.87212707001282, 1e-11);  // 100 e^0.5 inside r_ins
  EXPECT_DOUBLE_EQ(InflationCost(std::numeric_limits<double>::infinity(), o), 0.0);
}

TEST(InflationTest, BaseCostSaturatesAtLethal) {
  DynamicLayerOptions o = HandOptions();
  EXPECT_DOUBLE_EQ(BaseCost(true, 0.0, o), 254.0);  // C_obs + C_inf > C_lethal
  EXPECT_NEAR(BaseCost(false, 1.0, o), 36.787944117144235, 1e-12);
  o.beta = 200.0;
  EXPECT_DOUBLE_EQ(BaseCost(false, 0.1, o), 254.0);  // 200 e^0.8 = 445 saturated
}

TEST(InflationTest, ComputeBaseCostKnownRow) {
  OccupancyGrid occ(Geometry(5, 1, 0.5), 0);
  occ.at(0, 0) = 1;
  const CostGrid base = ComputeBaseCost(occ, occ.geometry().Full(), HandOptions());
  const double expected[] = {254.0, 100.0, 36.787944117144235, 13.533528323661270, 0.0};
  for (int x = 0; x < 5; ++x) EXPECT_NEAR(base.at(x, 0), expected[x], kFloatCostTol) << x;
}

TEST(InflationTest, ComputeBaseCostWindowSeesObstaclesWithinInflationRadius) {
  OccupancyGrid occ(Geometry(10, 1, 0.5), 0);
  occ.at(0, 0) = 1;
  // Window [2, 4): the obstacle is outside it but within r_inf of x = 2 (1.0 m).
  const CostGrid base = ComputeBaseCost(occ, {2, 0, 4, 1}, HandOptions());
  EXPECT_NEAR(base.at(2, 0), 36.787944117144235, kFloatCostTol);
  EXPECT_NEAR(base.at(3, 0), 13.533528323661270, kFloatCostTol);
  EXPECT_FLOAT_EQ(base.at(1, 0), 0.0f);  // outside the window: untouched
}

// One cell, W = 3, k_d = 2, k_t = 0.5; C_base over time 10, 20, 50, 50, 20, 20.
TEST(DynamicLayerTest, TrendTermHandSequence) {
  DynamicLayerOptions o;
  o.window = 3;
  o.k_d = 2.0;
  o.k_t = 0.5;
  auto layer = DynamicLayer::Create(Geometry(1, 1, 1.0), o);
  ASSERT_TRUE(layer.ok());
  CostGrid base(layer->geometry(), 0.0f);
  struct Step {
    float base;
    double s, trend, dyn;
    int valid;
  };
  const Step steps[] = {
      {10.0f, 0.0, 0.0, 10.0, 0},                       // first observation: no valid score
      {20.0f, 20.0, 10.0, 30.0, 1},                     // score 2*10; Sbar 20; trend 10
      {50.0f, 80.0, 20.0, 70.0, 2},                     // scores 20, 60; Sbar 40
      {50.0f, 80.0, 40.0 / 3.0, 50.0 + 40.0 / 3.0, 3},  // 20, 60, 0; Sbar 80/3
      {20.0f, 0.0, 0.0, 20.0, 3},                       // 60, 0, -60 (the 20 left the window)
      {20.0f, -60.0, 0.0, 20.0, 3},                     // 0, -60, 0: Sbar -20, clamped at 0
  };
  int t = 0;
  for (const Step& s : steps) {
    base[0] = s.base;
    ASSERT_TRUE(layer->UpdateFromBase(base, layer->geometry().Full()).ok());
    EXPECT_NEAR(layer->Score({0, 0}), s.s, kFloatCostTol) << "t = " << t;
    EXPECT_EQ(layer->ValidScores({0, 0}), s.valid) << "t = " << t;
    EXPECT_NEAR(layer->trend().at(0, 0), s.trend, kFloatCostTol) << "t = " << t;
    EXPECT_NEAR(layer->dyn().at(0, 0), s.dyn, kFloatCostTol) << "t = " << t;
    ++t;
  }
}

TEST(DynamicLayerTest, DynSaturatesAtLethal) {
  auto layer = DynamicLayer::Create(Geometry(1, 1, 1.0), DynamicLayerOptions{});
  ASSERT_TRUE(layer.ok());
  CostGrid base(layer->geometry(), 100.0f);
  ASSERT_TRUE(layer->UpdateFromBase(base, base.geometry().Full()).ok());
  base[0] = 250.0f;  // score 150, trend 150: 400 -> 254
  ASSERT_TRUE(layer->UpdateFromBase(base, base.geometry().Full()).ok());
  EXPECT_FLOAT_EQ(layer->trend()[0], 150.0f);
  EXPECT_FLOAT_EQ(layer->dyn()[0], 254.0f);
}

TEST(DynamicLayerTest, UpdateTouchesOnlyTheWindow) {
  auto layer = DynamicLayer::Create(Geometry(4, 1, 0.5), HandOptions());
  ASSERT_TRUE(layer.ok());
  OccupancyGrid occ(layer->geometry(), 0);
  occ.at(0, 0) = 1;
  ASSERT_TRUE(layer->Update(occ, {0, 0, 2, 1}).ok());
  EXPECT_FLOAT_EQ(layer->dyn().at(0, 0), 254.0f);
  EXPECT_NEAR(layer->dyn().at(1, 0), 100.0, kFloatCostTol);
  EXPECT_FLOAT_EQ(layer->dyn().at(2, 0), 0.0f);  // in reach of the inflation, outside the window
  // The obstacle moves to x = 1; only cells [1, 3) update. Cell 2 is observed for the first
  // time, cell 1 rises from 100 to 254 (score 154, trend 154 -> C_dyn saturated).
  occ.at(0, 0) = 0;
  occ.at(1, 0) = 1;
  ASSERT_TRUE(layer->Update(occ, {1, 0, 3, 1}).ok());
  EXPECT_FLOAT_EQ(layer->dyn().at(0, 0), 254.0f);  // stale, untouched
  EXPECT_EQ(layer->ValidScores({0, 0}), 0);
  EXPECT_EQ(layer->ValidScores({1, 0}), 1);
  EXPECT_NEAR(layer->Score({1, 0}), 154.0, kFloatCostTol);
  EXPECT_FLOAT_EQ(layer->dyn().at(1, 0), 254.0f);
  EXPECT_EQ(layer->ValidScores({2, 0}), 0);
  EXPECT_NEAR(layer->dyn().at(2, 0), 100.0, kFloatCostTol);
}

TEST(DynamicLayerTest, RefusesBadOptionsAndMismatchedGrids) {
  DynamicLayerOptions o;
  o.alpha = -1.0;
  auto bad = DynamicLayer::Create(Geometry(2, 2, 1.0), o);
  EXPECT_EQ(bad.status().message(), "alpha = -1: must be >= 0 and finite");
  auto layer = DynamicLayer::Create(Geometry(2, 2, 1.0), DynamicLayerOptions{});
  ASSERT_TRUE(layer.ok());
  OccupancyGrid other(Geometry(3, 2, 1.0), 0);
  EXPECT_EQ(layer->Update(other, other.geometry().Full()).message(),
            "occupancy grid: geometry differs from the dynamic layer's");
}

// ComputeBaseCost of a window (bounded transform, table of C_base by squared distance) against
// brute-force distances over the whole grid, bit for bit, on random grids and windows that touch
// the grid's borders.
TEST(InflationTest, ComputeBaseCostWindowMatchesBruteForceBitForBit) {
  core::Rng rng(23, 0);
  DynamicLayerOptions o;
  o.r_ins_m = 0.1;
  o.r_inf_m = 0.7;
  for (int trial = 0; trial < 20; ++trial) {
    const int w = static_cast<int>(rng.UniformInt(1, 40));
    const int h = static_cast<int>(rng.UniformInt(1, 40));
    OccupancyGrid occ(Geometry(w, h, 0.1), 0);
    const double p = rng.Uniform(0.0, 0.08);
    for (std::size_t i = 0; i < occ.size(); ++i) occ[i] = rng.Bernoulli(p) ? 1 : 0;
    const int x0 = static_cast<int>(rng.UniformInt(-5, w));
    const int y0 = static_cast<int>(rng.UniformInt(-5, h));
    const CellWindow win{x0, y0, x0 + static_cast<int>(rng.UniformInt(1, 30)),
                         y0 + static_cast<int>(rng.UniformInt(1, 30))};
    const CostGrid base = ComputeBaseCost(occ, win, o);
    const CellWindow c = occ.geometry().Clip(win);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        float expected = 0.0f;
        if (x >= c.x_min && x < c.x_max && y >= c.y_min && y < c.y_max) {
          double best = std::numeric_limits<double>::infinity();
          for (int yy = 0; yy < h; ++yy) {
            for (int xx = 0; xx < w; ++xx) {
              if (occ.at(xx, yy) == 0) continue;
              best = std::min(best, static_cast<double>((x - xx) * (x - xx) + (y - yy) * (y - yy)));
            }
          }
          const float d = best == std::numeric_limits<double>::infinity()
                              ? std::numeric_limits<float>::infinity()
                              : static_cast<float>(std::sqrt(best) * 0.1);
          expected = static_cast<float>(BaseCost(occ.at(x, y) != 0, d, o));
        }
        ASSERT_EQ(base.at(x, y), expected) << "trial " << trial << " cell " << x << ", " << y;
      }
    }
  }
}

TEST(InflationTest, InflationMarginCells) {
  DynamicLayerOptions o;
  o.r_inf_m = 1.0;
  EXPECT_EQ(InflationMarginCells(Geometry(40, 40, 0.05), o), 21);
  o.r_inf_m = 0.45;
  EXPECT_EQ(InflationMarginCells(Geometry(40, 40, 0.1), o), 6);
  // No wider than the grid's diagonal (ceil(hypot(30, 40)) = 50) + 1, for any finite r_inf.
  EXPECT_EQ(InflationMarginCells(Geometry(30, 40, 0.1), o), 6);
  o.r_inf_m = 1e3;
  EXPECT_EQ(InflationMarginCells(Geometry(30, 40, 0.1), o), 51);
  o.r_inf_m = 1e300;
  EXPECT_EQ(InflationMarginCells(Geometry(30, 40, 0.1), o), 51);
}

// An inflation radius past the grid (any finite r_inf_m is valid) gives the costs of the formula
// at every distance, also beyond the squared distances the cost table holds (2^20: 1024 cells).
TEST(InflationTest, RadiusWiderThanTheGridMatchesTheFormulaBitForBit) {
  DynamicLayerOptions o;
  o.beta = 100.0;
  o.alpha = 0.002;  // 1/m: still 13.6 cost units 999 m away
  o.r_ins_m = 0.0;
  for (double r_inf : {1e3, 1e9, 1e300}) {
    o.r_inf_m = r_inf;
    ASSERT_TRUE(o.Validate().ok());
    OccupancyGrid occ(Geometry(1100, 3, 1.0), 0);
    occ.at(0, 1) = 1;
    const CostGrid base = ComputeBaseCost(occ, occ.geometry().Full(), o);
    auto layer = DynamicLayer::Create(occ.geometry(), o);
    ASSERT_TRUE(layer.ok());
    ASSERT_TRUE(layer->Update(occ, occ.geometry().Full()).ok());
    for (int y = 0; y < 3; ++y) {
      for (int x = 0; x < 1100; ++x) {
        const double d2 = static_cast<double>(x * x + (y - 1) * (y - 1));
        const float expected =
            static_cast<float>(BaseCost(d2 == 0.0, static_cast<float>(std::sqrt(d2)), o));
        ASSERT_EQ(base.at(x, y), expected) << "r_inf " << r_inf << " cell " << x << ", " << y;
        ASSERT_EQ(layer->base().at(x, y), expected) << "r_inf " << r_inf << " cell " << x;
      }
    }
    EXPECT_GT(base.at(999, 1), 10.0f);  // 999 m away, past the table
  }
}

// An empty change window recomputes no C_base: the cells step with dC = 0, so a rise in C_base
// leaves the trend after W further steps.
TEST(DynamicLayerTest, EmptyChangeWindowStepsWithUnchangedBase) {
  DynamicLayerOptions o = HandOptions();
  o.window = 2;
  auto layer = DynamicLayer::Create(Geometry(3, 1, 0.5), o);
  ASSERT_TRUE(layer.ok());
  OccupancyGrid occ(layer->geometry(), 0);
  const CellWindow all = occ.geometry().Full();
  ASSERT_TRUE(layer->Update(occ, all).ok());  // C_base 0 everywhere, first observation
  occ.at(0, 0) = 1;
  ASSERT_TRUE(layer->Update(occ, all, {0, 0, 1, 1}).ok());
  EXPECT_NEAR(layer->base().at(1, 0), 100.0, kFloatCostTol);
  EXPECT_NEAR(layer->trend().at(1, 0), 100.0, kFloatCostTol);  // scores {100}: Sbar 100
  ASSERT_TRUE(layer->Update(occ, all, CellWindow{}).ok());
  EXPECT_NEAR(layer->trend().at(1, 0), 50.0, kFloatCostTol);  // scores {100, 0}
  EXPECT_EQ(layer->ValidScores({1, 0}), 2);
  ASSERT_TRUE(layer->Update(occ, all, CellWindow{}).ok());
  EXPECT_FLOAT_EQ(layer->trend().at(1, 0), 0.0f);  // scores {0, 0}
  EXPECT_NEAR(layer->dyn().at(1, 0), 100.0, kFloatCostTol);
  EXPECT_FLOAT_EQ(layer->dyn().at(0, 0), 254.0f);
}

// The time step against a per-cell model written from the equations (docs/method.md sec. 2): a
// queue of the last W scores with validity, S summed oldest first. Random windows and C_base
// sequences that mostly stay put, so cells come to rest (all scores valid and zero) and are
// skipped, then change again: trend, dyn, S and the valid count equal the model's bit for bit.
TEST(DynamicLayerTest, StepsMatchPerCellModelOnRandomSequences) {
  struct Model {
    bool observed = false;
    float base = 0.0f;
    std::vector<std::pair<bool, float>> ring;  // oldest first, at most W
    float trend = 0.0f;
    float dyn = 0.0f;
    double s = 0.0;
    int valid = 0;
  };
  const float kValues[] = {0.0f, 10.0f, 37.5f, 100.0f, 254.0f};
  int stepped_with_scores = 0;
  for (int seed = 0; seed < 8; ++seed) {
    core::Rng rng(31, static_cast<std::uint64_t>(seed));
    DynamicLayerOptions o = HandOptions();
    o.window = 1 + seed % 6;
    o.k_d = seed % 3 == 0 ? 1.0 : (seed % 3 == 1 ? -0.5 : 0.3);
    o.k_t = seed % 2 == 0 ? 1.0 : 0.5;
    const GridGeometry g = Geometry(7, 5, 0.1);
    auto layer = DynamicLayer::Create(g, o);
    ASSERT_TRUE(layer.ok());
    CostGrid base(g, 0.0f);
    std::vector<Model> model(g.Size());
    for (int t = 0; t < 80; ++t) {
      for (std::size_t i = 0; i < base.size(); ++i) {
        if (rng.Bernoulli(0.15)) base[i] = kValues[rng.UniformInt(0, 4)];
      }
      const int x0 = static_cast<int>(rng.UniformInt(0, 6));
      const int y0 = static_cast<int>(rng.UniformInt(0, 4));
      const CellWindow w{x0, y0, static_cast<int>(rng.UniformInt(x0 + 1, 7)),
                         static_cast<int>(rng.UniformInt(y0 + 1, 5))};
      const CostGrid base_before = layer->base();
      const CostGrid trend_before = layer->trend();
      const CostGrid dyn_before = layer->dyn();
      ASSERT_TRUE(layer->UpdateFromBase(base, w).ok());
      // Outside written_rows() (one-row windows inside w, increasing y) nothing changed.
      std::vector<std::uint8_t> written(g.Size(), 0);
      int prev_y = -1;
      for (const CellWindow& r : layer->written_rows()) {
        ASSERT_EQ(r.y_max, r.y_min + 1);
        ASSERT_GT(r.y_min, prev_y);
        ASSERT_TRUE(r.x_min >= w.x_min && r.x_max <= w.x_max && r.y_min >= w.y_min &&
                    r.y_max <= w.y_max && r.x_min < r.x_max);
        prev_y = r.y_min;
        for (int x = r.x_min; x < r.x_max; ++x) written[g.Index({x, r.y_min})] = 1;
      }
      for (std::size_t i = 0; i < g.Size(); ++i) {
        if (written[i] != 0) continue;
        ASSERT_EQ(layer->base()[i], base_before[i]) << seed << " " << t << " " << i;
        ASSERT_EQ(layer->trend()[i], trend_before[i]) << seed << " " << t << " " << i;
        ASSERT_EQ(layer->dyn()[i], dyn_before[i]) << seed << " " << t << " " << i;
      }
      for (int y = w.y_min; y < w.y_max; ++y) {
        for (int x = w.x_min; x < w.x_max; ++x) {
          Model& m = model[g.Index({x, y})];
          const float c = base.at(x, y);
          m.ring.emplace_back(m.observed,
                              m.observed ? static_cast<float>(o.k_d * (static_cast<double>(c) -
                                                                       m.base))
                                         : 0.0f);
          if (static_cast<int>(m.ring.size()) > o.window) m.ring.erase(m.ring.begin());
          m.observed = true;
          m.base = c;
          m.s = 0.0;
          m.valid = 0;
          for (const auto& [valid, score] : m.ring) {
            if (!valid) continue;
            m.s += score;
            ++m.valid;
            if (score != 0.0f) ++stepped_with_scores;
          }
          const double trend = m.valid == 0 ? 0.0 : std::max(0.0, o.k_t * (m.s / m.valid));
          m.trend = static_cast<float>(trend);
          m.dyn = static_cast<float>(std::min(o.c_lethal, static_cast<double>(c) + trend));
        }
      }
      for (int y = 0; y < g.height; ++y) {
        for (int x = 0; x < g.width; ++x) {
          const Model& m = model[g.Index({x, y})];
          ASSERT_EQ(layer->trend().at(x, y), m.trend) << seed << " " << t << " " << x << " " << y;
          ASSERT_EQ(layer->dyn().at(x, y), m.dyn) << seed << " " << t << " " << x << " " << y;
          ASSERT_EQ(layer->Score({x, y}), m.s) << seed << " " << t << " " << x << " " << y;
          ASSERT_EQ(layer->ValidScores({x, y}), m.valid) << seed << " " << t;
        }
      }
    }
  }
  EXPECT_GT(stepped_with_scores, 1000);
}

}  // namespace
}  // namespace sketchnav::map
