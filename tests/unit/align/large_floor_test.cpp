// A floor far larger than the samples (issue 17): an office floor of about 250 m x 200 m aligned
// from no guess with default options, its nearest-wall field and search grids sized to the floor.
#include "common/large_floor.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sketchnav/align/align.hpp"
#include "sketchnav/core/geometry.hpp"

namespace sketchnav::align {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// The scan: a corridor in the middle of the floor (2D, 2 cm noise, 10 % outliers). Tolerances:
// 2 cm and 0.1 deg, those of the small-floor known answers (align_test): the refinement's
// residuals are exact point-to-wall distances, so the floor's size changes what the search must
// find, not how exactly the pose is fitted.
TEST(LargeFloorTest, OfficeFloorOf250By200MetresAlignsFromNoGuessWithDefaultOptions) {
  const fixtures::SynthBuilding b = testing::LargeOffice(16, 55);
  const core::Box2 box = core::BoundingBox(b.footprint);
  ASSERT_GT(box.max.x() - box.min.x(), 240.0);
  ASSERT_GT(box.max.y() - box.min.y(), 190.0);
  const graph::RegionGraph g = testing::WallGraph(b);
  const testing::LargeFloorScan scan = testing::ScanFromCorridor(b, 9, 0.37, 0.4);
  ASSERT_GT(scan.cloud.points.size(), 1000u);
  const core::Result<AlignmentResult> r = Align(g, "f0", scan.cloud, AlignOptions{});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const core::Pose2& truth = scan.T_building_sensor;
  EXPECT_LT(std::hypot(r->best.x_m - truth.x_m, r->best.y_m - truth.y_m), 0.02);
  EXPECT_LT(std::abs(core::WrapAngle(r->best.yaw_rad - truth.yaw_rad)), 0.1 * kDeg);
  EXPECT_FALSE(r->ambiguous);
  // Default resolutions: the floor fits the default budgets (no note). Offices of 3-6 m leave no
  // 3.2 m tile without a wall within 1 m: the field holds every tile of its box (20.3 million
  // cells, 81 MB), within max_field_cells.
  EXPECT_TRUE(r->notes.empty());
  EXPECT_EQ(r->grids.field_resolution_m, 0.05);
  EXPECT_EQ(r->grids.search_resolution_m, 0.1);
  EXPECT_LE(r->grids.field_cells, AlignOptions{}.max_field_cells);
  EXPECT_LE(r->grids.search_cells, AlignOptions{}.max_search_cells);
}

}  // namespace
}  // namespace sketchnav::align
