#include "sketchnav/plan/velocity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace sketchnav::plan {
namespace {

using core::Vec2;

VelocityOptions HandOptions() {
  VelocityOptions o;
  o.c_s = 50.0;
  o.c_stop = 150.0;
  o.gamma_min = 0.2;
  o.v_max_mps = 2.0;
  o.a_max_mps2 = 3.0;
  o.v_min_mps = 0.5;
  o.a_min_mps2 = 1.0;
  return o;
}

void ExpectLimits(const VelocityLimits& l, double gamma, double v, double a, bool hover) {
  EXPECT_NEAR(l.gamma, gamma, 1e-12);
  EXPECT_NEAR(l.v_max_mps, v, 1e-12);
  EXPECT_NEAR(l.a_max_mps2, a, 1e-12);
  EXPECT_EQ(l.hover, hover);
}

TEST(VelocityTest, DefaultOptionsAreValid) { EXPECT_TRUE(VelocityOptions{}.Validate().ok()); }

TEST(VelocityTest, ValidateNamesFieldValueAndRule) {
  VelocityOptions o;
  o.c_stop = 50.0;  // == c_s
  EXPECT_EQ(o.Validate().message(), "c_stop = 50: must be > c_s (50)");
  o = VelocityOptions{};
  o.gamma_min = 0.0;
  EXPECT_EQ(o.Validate().message(), "gamma_min = 0: must be in (0, 1]");
  o.gamma_min = 1.5;
  EXPECT_EQ(o.Validate().message(), "gamma_min = 1.5: must be in (0, 1]");
  o = VelocityOptions{};
  o.v_min_mps = 2.0;
  EXPECT_EQ(o.Validate().message(), "v_min_mps = 2: must be in [0, v_max_mps] = [0, 1.5]");
  o = VelocityOptions{};
  o.a_min_mps2 = -1.0;
  EXPECT_EQ(o.Validate().message(), "a_min_mps2 = -1: must be in [0, a_max_mps2] = [0, 2]");
  o = VelocityOptions{};
  o.sample_spacing_m = 0.0;
  EXPECT_EQ(o.Validate().message(), "sample_spacing_m = 0: must be > 0 and finite");
  o = VelocityOptions{};
  o.lookahead_m = -1.0;
  EXPECT_EQ(o.Validate().message(), "lookahead_m = -1: must be >= 0 and finite");
  // At most 1e6 forward samples: the spacing and the look-ahead together.
  o = VelocityOptions{};
  o.sample_spacing_m = 1e-9;
  EXPECT_EQ(o.Validate().message(),
            "sample_spacing_m = 1e-09: must be >= lookahead_m / 1e6 (2e-06): at most 1e6 forward "
            "samples");
  o.sample_spacing_m = 2e-6;
  EXPECT_TRUE(o.Validate().ok());
  o.lookahead_m = 1e300;
  EXPECT_FALSE(o.Validate().ok());
}

TEST(VelocityTest, RegimeBoundariesHandComputed) {
  const VelocityOptions o = HandOptions();
  ExpectLimits(AdaptLimits(0.0, o), 1.0, 2.0, 3.0, false);
  ExpectLimits(AdaptLimits(49.999, o), 1.0, 2.0, 3.0, false);
  // C_front = C_s opens the scaled regime with gamma = 1: the limits are continuous there.
  ExpectLimits(AdaptLimits(50.0, o), 1.0, 2.0, 3.0, false);
  // Halfway: gamma = 1 - 0.5 * 0.8 = 0.6; v = 1.2, a = 1.8.
  ExpectLimits(AdaptLimits(100.0, o), 0.6, 1.2, 1.8, false);
  // gamma = 1 - 0.9 * 0.8 = 0.28: v = max(0.5, 0.56) = 0.56, a = max(1, 0.84) = 1 (floor).
  ExpectLimits(AdaptLimits(140.0, o), 0.28, 0.56, 1.0, false);
  // Just below C_stop gamma -> gamma_min: v = max(0.5, 0.4) = 0.5 (floor), a = max(1, 0.6) = 1.
  const VelocityLimits near = AdaptLimits(150.0 - 1e-9, o);
  EXPECT_NEAR(near.gamma, 0.2, 1e-9);
  EXPECT_DOUBLE_EQ(near.v_max_mps, 0.5);
  EXPECT_DOUBLE_EQ(near.a_max_mps2, 1.0);
  EXPECT_FALSE(near.hover);
  // C_front = C_stop hovers.
  ExpectLimits(AdaptLimits(150.0, o), 0.0, 0.0, 3.0, true);
  ExpectLimits(AdaptLimits(1e9, o), 0.0, 0.0, 3.0, true);
  ExpectLimits(AdaptLimits(std::nan(""), o), 0.0, 0.0, 3.0, true);
}

map::CostGrid Row(int w, double res) {
  map::GridGeometry g;
  g.resolution_m = res;
  g.width = w;
  g.height = 2;
  return map::CostGrid(g, 0.0f);
}

TEST(ForwardCostTest, MaxOverSamplesWithinLookahead) {
  map::CostGrid c = Row(20, 0.1);
  c.at(12, 0) = 80.0f;  // x in [1.2, 1.3)
  c.at(3, 0) = 200.0f;  // behind the UAV: never sampled
  const std::vector<Vec2> guide{{0.05, 0.05}, {1.95, 0.05}};
  VelocityOptions o;
  o.lookahead_m = 1.0;
  // From x = 0.55 (the UAV is 0.05 m beside the guide): samples 0.55, 0.65, ..., 1.55.
  auto r = ForwardCost(c, guide, {0.55, 0.1}, o);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->samples, 11);
  EXPECT_DOUBLE_EQ(r->c_front, 80.0);
  EXPECT_NEAR(r->worst_m.x(), 1.25, 1e-12);
  o.lookahead_m = 0.5;  // up to 1.05: the obstacle is out of reach
  r = ForwardCost(c, guide, {0.55, 0.1}, o);
  EXPECT_EQ(r->samples, 6);
  EXPECT_DOUBLE_EQ(r->c_front, 0.0);
}

TEST(ForwardCostTest, FollowsTurnsAndStopsAtTheGuideEnd) {
  map::GridGeometry g;
  g.resolution_m = 0.1;
  g.width = 10;
  g.height = 10;
  map::CostGrid c(g, 1.0f);
  c.at(5, 3) = 120.0f;  // after the corner at (0.55, 0.05)
  const std::vector<Vec2> guide{{0.05, 0.05}, {0.55, 0.05}, {0.55, 0.95}};
  VelocityOptions o;
  o.lookahead_m = 0.8;
  auto r = ForwardCost(c, guide, {0.05, 0.05}, o);
  ASSERT_TRUE(r.ok());
  EXPECT_DOUBLE_EQ(r->c_front, 120.0);
  EXPECT_NEAR(r->worst_m.x(), 0.55, 1e-12);
  EXPECT_NEAR(r->worst_m.y(), 0.35, 1e-12);
  // The guide is 1.4 m long: from its start with a 5 m look-ahead, samples 0..1.4 (15).
  o.lookahead_m = 5.0;
  r = ForwardCost(c, guide, {0.05, 0.05}, o);
  EXPECT_EQ(r->samples, 15);
  // A guide leaving the grid makes the forward risk infinite (hover).
  const std::vector<Vec2> out{{0.05, 0.05}, {2.0, 0.05}};
  r = ForwardCost(c, out, {0.05, 0.05}, o);
  EXPECT_TRUE(std::isinf(r->c_front));
  EXPECT_TRUE(AdaptLimits(r->c_front, o).hover);
}

TEST(ForwardCostTest, RefusesEmptyGuide) {
  auto r = ForwardCost(Row(3, 0.1), {}, {0.0, 0.0}, VelocityOptions{});
  EXPECT_EQ(r.status().message(), "guide: must have at least one point");
}

}  // namespace
}  // namespace sketchnav::plan
