// Property test of the raster pipeline: RasterToGraph never emits an invalid graph from a readable
// plan. Generated and perturbed plans (raster_property.hpp: drawings, rendered and simulated SLAM
// maps; rotation by any angle, resolution 0.02-0.2 m/px, wall thickness, noise, clutter, crops
// through rooms, black-and-white and grey-unknown exports) must each convert to a graph that
// passes ValidateGraph, or be refused with a bad-input error (a crop with no enclosed room).
// The repair net must act on at most 2.5 % of the converted plans: openings that no straight
// segment along the regions' shared boundary crosses, even clipped to half the opening, get no
// portal (rotated plans at coarse resolution; seed 1: 2 of the 182 converted in 200 cases).
//
// SKETCHNAV_RASTER_PROPERTY_CASES (default 200) and SKETCHNAV_RASTER_PROPERTY_SEED (default 1)
// select the cases; the bench program raster_property runs thousands.
#include "sketchnav/fixtures/raster_property.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "common/temp_dir.hpp"

namespace sketchnav::fixtures {
namespace {

int64_t EnvOr(const char* name, int64_t fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::atoll(v) : fallback;
}

TEST(RasterPropertyOptions, DefaultOptionsAreValid) {
  EXPECT_TRUE(RasterPropertyOptions{}.Validate().ok());
}

TEST(RasterPropertyOptions, MessagesNameFieldValueAndRule) {
  RasterPropertyOptions o;
  o.max_side_px = 10;
  EXPECT_EQ(o.Validate().message(),
            "RasterPropertyOptions.max_side_px = 10: must be in [64, 4096]");
  o = RasterPropertyOptions{};
  o.min_resolution_m = 0.3;
  EXPECT_EQ(o.Validate().message(),
            "RasterPropertyOptions.min_resolution_m = 0.3: must be in [0.01, max_resolution_m]");
}

TEST(MakeRasterPropertyCase, SameSeedSameBytesWithinBoundsOtherIndexOtherPlan) {
  for (int i = 0; i < 6; ++i) {
    const RasterPropertyCase a = MakeRasterPropertyCase(7, i);
    const RasterPropertyCase b = MakeRasterPropertyCase(7, i);
    SCOPED_TRACE(a.description);
    EXPECT_EQ(a.image.pixels, b.image.pixels);
    EXPECT_EQ(a.description, b.description);
    EXPECT_LE(a.image.width, 300);
    EXPECT_LE(a.image.height, 300);
    EXPECT_GE(a.resolution_m, 0.02);
    EXPECT_LE(a.resolution_m, 0.2);
    EXPECT_NE(a.image.pixels, MakeRasterPropertyCase(7, i + 100).image.pixels);
  }
}

TEST(RasterProperty, EveryGraphValidates) {
  const int cases = static_cast<int>(EnvOr("SKETCHNAV_RASTER_PROPERTY_CASES", 200));
  const uint64_t seed = static_cast<uint64_t>(EnvOr("SKETCHNAV_RASTER_PROPERTY_SEED", 1));
  const testing::TempDir dir;
  int converted = 0, refused = 0, invalid = 0, repaired = 0, with_portals = 0;
  for (int i = 0; i < cases; ++i) {
    const RasterPropertyCase c = MakeRasterPropertyCase(seed, i);
    const core::Result<RasterPropertyOutcome> r =
        RunRasterPropertyCase(c, dir.path().string(), "case");
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    SCOPED_TRACE("case " + std::to_string(i) + ": " + c.description);
    // A refusal is a bad-input error (no enclosed region in a crop, all one class), never an
    // internal one, and never an invalid graph.
    EXPECT_TRUE(r->exit_code == 0 || r->exit_code == 3) << r->exit_code << ": " << r->error;
    converted += r->exit_code == 0 ? 1 : 0;
    refused += r->exit_code == 3 ? 1 : 0;
    invalid += r->exit_code == 5 ? 1 : 0;
    with_portals += r->exit_code == 0 && r->portals > 0 ? 1 : 0;
    if (r->exit_code == 0 && r->Repaired()) {
      ++repaired;
      std::printf(
          "repaired: case %d (%s): %d portals dropped, %d regions exact, %d regions "
          "dropped, %d openings without portal\n",
          i, c.description.c_str(), r->portals_dropped, r->regions_exact, r->regions_dropped,
          r->openings_without_portal);
    }
  }
  std::printf(
      "raster property: %d cases (seed %llu): %d converted (%d with portals), %d refused, "
      "%d invalid, %d repaired\n",
      cases, static_cast<unsigned long long>(seed), converted, with_portals, refused, invalid,
      repaired);
  EXPECT_EQ(invalid, 0);
  // The set exercises the pipeline: most plans have rooms joined by doors (78 % of the default
  // 200 cases, 75 % of 1000).
  EXPECT_GE(3 * with_portals, 2 * cases);
  // The net acts on 1.1 % of the converted default cases (1.3 % of 1000): rotated plans at coarse
  // resolution whose openings no straight segment follows.
  EXPECT_LE(40 * repaired, converted);
}

}  // namespace
}  // namespace sketchnav::fixtures
