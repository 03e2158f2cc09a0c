#include "sketchnav/map/plan_cost.hpp"

#include <gtest/gtest.h>

namespace sketchnav::map {
namespace {

TEST(PlanCostTest, DefaultOptionsAreValid) { EXPECT_TRUE(PlanCostOptions{}.Validate().ok()); }

TEST(PlanCostTest, WeightedSumSaturatesAtLethal) {
  PlanCostOptions o;
  o.w_s = 0.5;
  o.w_d = 2.0;
  o.c_n = 1.0;
  EXPECT_DOUBLE_EQ(PlanCost(10.0, 20.0, o), 46.0);     // 0.5*10 + 2*20 + 1
  EXPECT_DOUBLE_EQ(PlanCost(100.0, 100.0, o), 251.0);  // below lethal
  EXPECT_DOUBLE_EQ(PlanCost(100.0, 110.0, o), 254.0);  // 271 saturated
  EXPECT_DOUBLE_EQ(PlanCost(0.0, 0.0, o), 1.0);        // neutral cost only
}

TEST(PlanCostTest, LethalInEitherLayerStaysLethal) {
  PlanCostOptions o;
  o.w_s = 0.5;
  o.w_d = 0.1;
  EXPECT_DOUBLE_EQ(PlanCost(254.0, 0.0, o), 254.0);
  EXPECT_DOUBLE_EQ(PlanCost(0.0, 254.0, o), 254.0);
}

TEST(PlanCostTest, GridVersionAndGeometryMismatch) {
  GridGeometry g;
  g.resolution_m = 1.0;
  g.width = 2;
  g.height = 1;
  CostGrid s(g, 0.0f), d(g, 0.0f);
  s[0] = 3.0f;
  d[1] = 4.0f;
  auto out = ComputePlanCost(s, d, PlanCostOptions{});
  ASSERT_TRUE(out.ok());
  EXPECT_FLOAT_EQ((*out)[0], 4.0f);
  EXPECT_FLOAT_EQ((*out)[1], 5.0f);
  GridGeometry other = g;
  other.width = 3;
  auto bad = ComputePlanCost(s, CostGrid(other, 0.0f), PlanCostOptions{});
  EXPECT_EQ(bad.status().message(), "c_dyn: grid geometry differs from c_struct's");
}

TEST(PlanCostTest, ValidateNamesFieldValueAndRule) {
  PlanCostOptions o;
  o.w_s = -1.0;
  EXPECT_EQ(o.Validate().message(), "w_s = -1: must be >= 0 and finite");
  o = PlanCostOptions{};
  o.c_n = 300.0;
  EXPECT_EQ(o.Validate().message(), "c_n = 300: must be in [0, c_lethal) = [0, 254)");
  o = PlanCostOptions{};
  o.c_lethal = 0.0;
  EXPECT_EQ(o.Validate().message(), "c_lethal = 0: must be > 0 and finite");
}

}  // namespace
}  // namespace sketchnav::map
