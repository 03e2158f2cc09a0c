// The per-hypothesis refinement stages: RefineCeres (one Ceres residual block with the robust
// loss folded into the residuals; its analytic Jacobian against finite differences) and RunIcp's
// field-backed nearest-point search (far queries answered without the k-d tree).

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "stages.hpp"
#include "sketchnav/align/align.hpp"
#include "sketchnav/core/rng.hpp"
#include "sketchnav/graph/walls.hpp"
#include "unit/graph/test_graphs.hpp"

namespace sketchnav::align {
namespace {

using core::Pose2;
using core::Vec2;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Two rooms of different sizes side by side with a door: every pose is pinned by the walls.
//   r1 [0,5]x[0,4]   r2 [5,8]x[0,6]
graph::RegionGraph TwoRooms() {
  graph::RegionGraph g;
  g.floors.push_back(graph::testing::MakeFloor("f0"));
  g.regions.push_back(
      graph::testing::MakeRegion("r1", "f0", {graph::testing::Rect(0, 0, 5, 4), {}}));
  g.regions.push_back(
      graph::testing::MakeRegion("r2", "f0", {graph::testing::Rect(5, 0, 8, 6), {}}));
  g.portals.push_back(graph::testing::MakePortal("d1", "r1", "r2", {5, 1}, {5, 2}, 1.0));
  return g;
}

// Points every 5 cm on the walls (sketch frame), noise sigma `noise_m` across the wall, plus
// `outliers` uniform points over [0,8]x[0,6]; mapped into the cloud frame by the inverse of
// T_sketch_cloud and 1 / scale.
PreprocessedCloud WallPoints(const graph::RegionGraph& g, const Pose2& T_sketch_cloud, double scale,
                             double noise_m, int outliers) {
  core::Rng rng(11);
  std::vector<Vec2> sketch;
  const auto walls = graph::FloorWallSegments(g, "f0");
  EXPECT_TRUE(walls.ok());
  for (const graph::WallSegment& s : *walls) {
    const double len = (s.b - s.a).norm();
    const Vec2 normal = Vec2(-(s.b - s.a).y(), (s.b - s.a).x()) / len;
    const int n = static_cast<int>(len / 0.05);
    for (int i = 0; i < n; ++i) {
      const double noise = noise_m > 0.0 ? rng.Normal(0.0, noise_m) : 0.0;
      sketch.push_back(s.a + (s.b - s.a) * ((i + 0.5) / n) + normal * noise);
    }
  }
  for (int i = 0; i < outliers; ++i) sketch.emplace_back(rng.Uniform(0, 8), rng.Uniform(0, 6));
  PreprocessedCloud cloud;
  const Pose2 inv = T_sketch_cloud.Inverse();
  for (const Vec2& q : sketch) cloud.points.push_back(inv * q / scale);
  cloud.normals.assign(cloud.points.size(), Vec2::Zero());
  cloud.points_input = cloud.points_in_band = cloud.points.size();
  return cloud;
}

double TranslationError(const AlignmentEstimate& e, const Pose2& truth) {
  return std::hypot(e.x_m - truth.x_m, e.y_m - truth.y_m);
}

// Central differences of EvaluateRefineResidual's value by each of (x, y, yaw, s).
Eigen::Vector4d NumericJacobian(const Vec2& p, const Vec2& n, const Vec2& a,
                                const Eigen::Vector4d& x, const AlignOptions& o) {
  constexpr double kStep = 1e-6;
  Eigen::Vector4d j;
  for (int k = 0; k < 4; ++k) {
    Eigen::Vector4d hi = x;
    Eigen::Vector4d lo = x;
    hi(k) += kStep;
    lo(k) -= kStep;
    j(k) = (EvaluateRefineResidual(p, n, a, hi, o).value -
            EvaluateRefineResidual(p, n, a, lo, o).value) /
           (2.0 * kStep);
  }
  return j;
}

TEST(RefineTest, ResidualJacobianMatchesFiniteDifferences) {
  const Vec2 n = Vec2(0.6, 0.8);  // unit
  const Vec2 a(1.0, 2.0);
  const std::vector<Vec2> points = {{0.3, -1.2}, {2.5, 0.4}, {-3.0, 1.7}, {0.0, 0.05}};
  // Poses that put the points inside and well outside the loss scale (|r| from ~0 to metres;
  // none within 1e-4 of Huber's kink at |r| = 0.05, where the second derivative jumps).
  const std::vector<Eigen::Vector4d> params = {Eigen::Vector4d(1.2, 2.1, 0.3, 1.0),
                                               Eigen::Vector4d(-0.4, 3.0, -2.0, 1.03),
                                               Eigen::Vector4d(0.7, 1.5, 1.1, 0.97)};
  for (const RobustLoss loss : {RobustLoss::kHuber, RobustLoss::kCauchy}) {
    AlignOptions o;
    o.refine_loss = loss;
    int outside = 0;
    for (const Vec2& p : points) {
      for (const Eigen::Vector4d& x : params) {
        const RefineResidual r = EvaluateRefineResidual(p, n, a, x, o);
        outside += std::abs(r.value) > o.refine_loss_scale_m;
        const Eigen::Vector4d numeric = NumericJacobian(p, n, a, x, o);
        // Central differences with a 1e-6 step: truncation ~1e-12 x third derivative, rounding
        // ~1e-10 / 1e-6; 1e-6 leaves a margin of 100 over both.
        for (int k = 0; k < 4; ++k) {
          EXPECT_NEAR(r.jacobian(k), numeric(k), 1e-6)
              << "loss " << static_cast<int>(loss) << " p (" << p.transpose() << ") k " << k;
        }
      }
    }
    EXPECT_GT(outside, 3);  // the robust branch is exercised
  }
}

TEST(RefineTest, ResidualSquareIsTheRobustCost) {
  AlignOptions o;  // refine_loss_scale_m = 0.05
  const Vec2 n(1.0, 0.0);
  const Vec2 a(0.0, 0.0);
  const auto at = [&](double x_m) {
    return EvaluateRefineResidual({0.0, 0.0}, n, a, Eigen::Vector4d(x_m, 0.0, 0.0, 1.0), o);
  };
  o.refine_loss = RobustLoss::kHuber;
  EXPECT_EQ(at(0.02).value, 0.02);  // quadratic zone: the distance itself
  EXPECT_EQ(at(0.02).jacobian(0), 1.0);
  // 2 a |r| - a^2 = 2 * 0.05 * 0.2 - 0.0025 = 0.0175; slope a / |v|.
  EXPECT_NEAR(at(0.2).value, std::sqrt(0.0175), 1e-15);
  EXPECT_NEAR(at(-0.2).value, -std::sqrt(0.0175), 1e-15);
  EXPECT_NEAR(at(0.2).jacobian(0), 0.05 / std::sqrt(0.0175), 1e-12);
  o.refine_loss = RobustLoss::kCauchy;
  // a^2 log(1 + r^2 / a^2) = 0.0025 log(5) at r = 0.1.
  EXPECT_NEAR(at(0.1).value, std::sqrt(0.0025 * std::log(5.0)), 1e-15);
  EXPECT_EQ(at(0.0).value, 0.0);
  EXPECT_EQ(at(0.0).jacobian(0), 1.0);
}

TEST(RefineTest, Se2RecoversNoiseFreePoseFromSeveralStarts) {
  const graph::RegionGraph g = TwoRooms();
  const AlignOptions o;
  const WallModel model = BuildWallModel(g, "f0", o).value();
  const Pose2 truth{3.0, -2.0, 0.6};
  const PreprocessedCloud cloud = WallPoints(g, truth, 1.0, 0.0, 0);
  for (const Pose2& delta :
       {Pose2{0.05, -0.03, 1.0 * kDeg}, Pose2{-0.1, 0.08, -2.0 * kDeg}, Pose2{0.0, 0.0, 0.0}}) {
    const Pose2 start{truth.x_m + delta.x_m, truth.y_m + delta.y_m, truth.yaw_rad + delta.yaw_rad};
    const RefineResult r = RefineCeres(model, cloud, start, o);
    ASSERT_TRUE(r.converged);
    EXPECT_GT(r.residuals, 400);
    // Noise-free points on the walls; what is left comes from points within a field cell
    // (5 cm) of a corner or door jamb paired with the perpendicular wall: below a millimetre.
    EXPECT_LT(TranslationError(r.estimate, truth), 1e-3) << "start " << start.x_m;
    EXPECT_LT(std::abs(core::WrapAngle(r.estimate.yaw_rad - truth.yaw_rad)), 1e-4);
    EXPECT_EQ(r.estimate.scale, 1.0);
    EXPECT_NEAR(r.estimate.T_sketch_cloud(0, 3), truth.x_m, 1e-3);
    EXPECT_NEAR(r.estimate.T_sketch_cloud(1, 0), std::sin(truth.yaw_rad), 1e-4);
  }
}

TEST(RefineTest, NoisyScanWithOutliersBothLosses) {
  const graph::RegionGraph g = TwoRooms();
  const Pose2 truth{-1.0, 4.0, -2.5};
  const PreprocessedCloud cloud = WallPoints(g, truth, 1.0, 0.02, 120);
  for (const RobustLoss loss : {RobustLoss::kHuber, RobustLoss::kCauchy}) {
    AlignOptions o;
    o.refine_loss = loss;
    const WallModel model = BuildWallModel(g, "f0", o).value();
    const Pose2 start{truth.x_m + 0.08, truth.y_m - 0.06, truth.yaw_rad + 1.5 * kDeg};
    const RefineResult r = RefineCeres(model, cloud, start, o);
    ASSERT_TRUE(r.converged);
    // ~550 points with sigma 2 cm: the mean error is ~1 mm; 5 mm / 0.1 deg is the 2 cm
    // target with margin for the outliers inside the gate.
    EXPECT_LT(TranslationError(r.estimate, truth), 0.005) << static_cast<int>(loss);
    EXPECT_LT(std::abs(core::WrapAngle(r.estimate.yaw_rad - truth.yaw_rad)), 0.1 * kDeg);
    // Covariance: positive variances of x, y, yaw, roughly sigma^2 / points.
    for (int k = 0; k < 3; ++k) EXPECT_GT(r.estimate.covariance(k, k), 0.0);
    EXPECT_LT(r.estimate.covariance(0, 0), 1e-4);
    EXPECT_GT(r.translation_information.determinant(), 0.0);
  }
}

TEST(RefineTest, Sim2RecoversThreePercentScale) {
  const graph::RegionGraph g = TwoRooms();
  AlignOptions o;
  o.mode = AlignMode::kSim2;
  const WallModel model = BuildWallModel(g, "f0", o).value();
  const Pose2 truth{1.0, 0.5, 0.2};
  const PreprocessedCloud cloud = WallPoints(g, truth, 1.03, 0.0, 0);
  const RefineResult r = RefineCeres(model, cloud, {1.02, 0.48, 0.2 + kDeg}, o);
  ASSERT_TRUE(r.converged);
  // Corner pairs as in the se2 case: 1 mm over the 10 m lever of the scale.
  EXPECT_NEAR(r.estimate.scale, 1.03, 1e-4);
  EXPECT_LT(TranslationError(r.estimate, truth), 1e-3);
  EXPECT_NEAR(r.estimate.yaw_rad, truth.yaw_rad, 1e-4);
  EXPECT_NEAR(r.estimate.T_sketch_cloud(2, 2), r.estimate.scale, 1e-15);
  EXPECT_GT(r.estimate.covariance(3, 3), 0.0);  // (x, y, yaw, s)
}

TEST(RefineTest, XyzYawMovesHeightToTheFloorSamples) {
  const graph::RegionGraph g = TwoRooms();
  AlignOptions o;
  o.mode = AlignMode::kXyzYaw;
  const WallModel model = BuildWallModel(g, "f0", o).value();
  const Pose2 truth{2.0, 1.0, -0.4};
  PreprocessedCloud cloud = WallPoints(g, truth, 1.0, 0.0, 0);
  // The detected plane says z = -1.0 (start z = 1.0); its samples lie at -1.2: z goes to 1.2.
  cloud.has_floor = true;
  cloud.floor_z_m = -1.0;
  cloud.floor_z_samples.assign(200, -1.2);
  const RefineResult r = RefineCeres(model, cloud, {2.03, 1.0, -0.4}, o);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.estimate.z_m, 1.2, 1e-6);
  EXPECT_NEAR(r.estimate.T_sketch_cloud(2, 3), 1.2, 1e-6);
  EXPECT_LT(TranslationError(r.estimate, truth), 1e-3);  // corner pairs, as in the se2 case
  EXPECT_GT(r.estimate.covariance(2, 2), 0.0);           // (x, y, z, yaw)
  EXPECT_GT(r.estimate.covariance(3, 3), 0.0);
}

TEST(RefineTest, SameInputSameOutput) {
  const graph::RegionGraph g = TwoRooms();
  const AlignOptions o;
  const WallModel model = BuildWallModel(g, "f0", o).value();
  const PreprocessedCloud cloud = WallPoints(g, {0.5, 0.5, 1.0}, 1.0, 0.02, 50);
  const RefineResult a = RefineCeres(model, cloud, {0.55, 0.45, 1.01}, o);
  const RefineResult b = RefineCeres(model, cloud, {0.55, 0.45, 1.01}, o);
  EXPECT_EQ(a.estimate.T_sketch_cloud, b.estimate.T_sketch_cloud);
  EXPECT_EQ(a.estimate.covariance, b.estimate.covariance);
  EXPECT_EQ(a.iterations, b.iterations);
}

// Mismatches of the nearest-wall field against a brute-force minimum over all segments per cell
// centre (double comparisons, ties to the lower index; the nearest index where the minimum is
// below the cap, else -1; Distance = that minimum as float); counts the cells with a wall in
// `near_cells`.
int FieldMismatches(const WallModel& m, int* near_cells) {
  int mismatched = 0;
  *near_cells = 0;
  for (int j = 0; j < m.height; ++j) {
    for (int i = 0; i < m.width; ++i) {
      const Vec2 c = m.origin + Vec2(i + 0.5, j + 0.5) * m.resolution_m;
      double best = m.max_distance_m;
      int best_k = -1;
      for (std::size_t k = 0; k < m.segments.size(); ++k) {
        const double d = core::PointSegmentDistance(c, m.segments[k].a, m.segments[k].b);
        if (d < best) {
          best = d;
          best_k = static_cast<int>(k);
        }
      }
      mismatched += m.Distance(c) != static_cast<double>(static_cast<float>(best)) ||
                    m.nearest->At(i, j) != best_k || m.Nearest(c) != best_k;
      *near_cells += best_k >= 0;
    }
  }
  return mismatched;
}

TEST(WallModelTest, FieldMatchesBruteForce) {
  const graph::RegionGraph g = TwoRooms();
  const AlignOptions o;
  const WallModel m = BuildWallModel(g, "f0", o).value();
  ASSERT_GT(m.width, 150);  // several of the builder's 64-cell tiles, the last ones partial
  ASSERT_GT(m.height, 120);
  ASSERT_NE(m.nearest, nullptr);
  ASSERT_EQ(m.nearest->width, m.width);
  ASSERT_EQ(m.nearest->height, m.height);
  int near_cells = 0;
  EXPECT_EQ(FieldMismatches(m, &near_cells), 0);
  EXPECT_GT(near_cells, 10000);  // the walls' 1 m bands: most of the field
  EXPECT_EQ(m.Nearest({-5.0, -5.0}), -1);
  EXPECT_EQ(m.Distance({-5.0, -5.0}), m.max_distance_m);
  EXPECT_NEAR(m.Distance({2.5, 0.3}), 0.3, 0.036);  // r1's south wall; cell half-diagonal 3.5 cm
}

// Oblique walls (segment boxes much larger than their 1 m bands, overlapping over many tiles), a
// resolution and range that put tile and box edges elsewhere.
TEST(WallModelTest, FieldMatchesBruteForceObliqueWalls) {
  graph::RegionGraph g;
  g.floors.push_back(graph::testing::MakeFloor("f0"));
  g.regions.push_back(graph::testing::MakeRegion(
      "r1", "f0", {core::Ring{{0, 0}, {6, 1.5}, {4.5, 7}, {-1.3, 4.1}}, {}}));
  g.regions.push_back(graph::testing::MakeRegion(
      "r2", "f0", {core::Ring{{6, 1.5}, {11, 0.2}, {9.7, 6.1}, {4.5, 7}}, {}}));
  AlignOptions o;
  o.field_resolution_m = 0.037;
  o.field_max_distance_m = 0.83;
  const WallModel m = BuildWallModel(g, "f0", o).value();
  ASSERT_GT(m.width, 3 * 64);
  int near_cells = 0;
  EXPECT_EQ(FieldMismatches(m, &near_cells), 0);
  EXPECT_GT(near_cells, 20000);
}

// Two rooms 40 m apart: most of the field's box is far from every wall. Only the tiles near walls
// hold cells, and every cell, held or not, answers as the brute-force minimum.
TEST(WallModelTest, FieldHoldsOnlyTilesNearWallsAndAnswersEverywhere) {
  graph::RegionGraph g;
  g.floors.push_back(graph::testing::MakeFloor("f0"));
  g.regions.push_back(
      graph::testing::MakeRegion("r1", "f0", {graph::testing::Rect(0, 0, 4, 4), {}}));
  g.regions.push_back(
      graph::testing::MakeRegion("r2", "f0", {graph::testing::Rect(40, 40, 44, 44), {}}));
  const WallModel m = BuildWallModel(g, "f0", AlignOptions{}).value();
  EXPECT_EQ(m.resolution_m, 0.05);
  EXPECT_EQ(m.resolution_note, "");
  ASSERT_EQ(m.width, 922);  // (44 + 2 x 1.05) / 0.05
  ASSERT_EQ(m.height, 922);
  // A room of 4 m with its 1 m band spans 6 m: at most 3 x 3 tiles of 3.2 m, or 4 x 4 where the
  // band straddles tile edges; 15 x 15 tiles in all.
  EXPECT_LE(m.nearest->CellsHeld(), 2u * 16 * 4096);
  EXPECT_GE(m.nearest->CellsHeld(), 2u * 4 * 4096);
  int near_cells = 0;
  EXPECT_EQ(FieldMismatches(m, &near_cells), 0);
  // Per room 120 x 120 cells less the 2 x 2 m core (1600) and the rounded outer corners (343).
  EXPECT_GT(near_cells, 24000);
}

// A floor too large for max_field_cells at 5 cm: unset, the field takes the finest resolution
// that fits and says so; set, the resolution is refused with the sizes and the field to raise.
TEST(WallModelTest, FieldTooLargeAtTheDefaultIsCoarsenedOrRefusedWhenSet) {
  const graph::RegionGraph g = TwoRooms();
  AlignOptions o;
  o.max_field_cells = 4 * 4096;
  const WallModel m = BuildWallModel(g, "f0", o).value();
  // 203 x 162 cells at 5 cm: 11 of 4 x 3 tiles near walls. At 0.079 m 2 x 2 tiles (0.078 m:
  // 130 x 104 cells, 3 x 2 tiles).
  EXPECT_EQ(m.resolution_m, 0.079);
  EXPECT_LE(m.nearest->CellsHeld(), o.max_field_cells);
  EXPECT_EQ(m.resolution_note,
            "field_resolution_m 0.079 (not 0.05): at 0.05 m the distance field of 203 x 162 cells "
            "needs 45056 cells near walls, more than max_field_cells 16384");
  int near_cells = 0;
  EXPECT_EQ(FieldMismatches(m, &near_cells), 0);
  o.field_resolution_m = 0.05;
  const core::Result<WallModel> fixed = BuildWallModel(g, "f0", o);
  ASSERT_FALSE(fixed.ok());
  EXPECT_EQ(fixed.status().code(), core::ErrorCode::kBadInput);
  EXPECT_EQ(fixed.status().message(),
            "floor 'f0': distance field of 203 x 162 cells needs 45056 cells near walls, more "
            "than max_field_cells 16384; raise field_resolution_m (now 0.05) or max_field_cells");
}

// A copy of the model shares the field with the original and its ICP search; the copy stays
// valid (and RunIcp answers the same) after the original is gone.
TEST(WallModelTest, CopySharesTheFieldAndOutlivesTheOriginal) {
  const graph::RegionGraph g = TwoRooms();
  const AlignOptions o;
  const Pose2 truth{0.4, 0.3, 0.2};
  const PreprocessedCloud cloud = WallPoints(g, truth, 1.0, 0.01, 20);
  const Pose2 start{truth.x_m + 0.1, truth.y_m - 0.05, truth.yaw_rad + kDeg};
  auto original = std::make_unique<WallModel>(BuildWallModel(g, "f0", o).value());
  const IcpResult before = RunIcp(*original, cloud.points, start, o);
  const WallModel copy = *original;
  EXPECT_EQ(copy.nearest.get(), original->nearest.get());
  original.reset();
  const IcpResult after = RunIcp(copy, cloud.points, start, o);
  ASSERT_TRUE(before.converged);
  EXPECT_EQ(after.T_sketch_cloud.x_m, before.T_sketch_cloud.x_m);
  EXPECT_EQ(after.T_sketch_cloud.y_m, before.T_sketch_cloud.y_m);
  EXPECT_EQ(after.T_sketch_cloud.yaw_rad, before.T_sketch_cloud.yaw_rad);
  EXPECT_EQ(after.iterations, before.iterations);
  EXPECT_LT((after.T_sketch_cloud.Translation() - truth.Translation()).norm(),
            (start.Translation() - truth.Translation()).norm());
}

// Far queries (outliers a metre or more from every wall) get model point 0 at its true distance
// instead of a k-d tree search; ICP must end where it ends with the exact k-d tree, which RunIcp
// uses when icp_max_correspondence_m reaches the field's range (field_max_distance_m 0.55 ->
// bound 0.5 = icp_max_correspondence_m).
TEST(IcpFieldSearchTest, FarQueriesChangeNothing) {
  const graph::RegionGraph g = TwoRooms();
  const Pose2 truth{3.0, -2.0, 0.6};
  PreprocessedCloud cloud = WallPoints(g, truth, 1.0, 0.02, 0);
  // Outliers 1.5 .. 3 m outside the building's walls (beyond every field cell's range).
  core::Rng rng(5);
  const Pose2 inv = truth.Inverse();
  for (int i = 0; i < 150; ++i) {
    cloud.points.push_back(inv * Vec2(rng.Uniform(-3.0, 11.0), rng.Uniform(7.5, 9.0)));
  }
  AlignOptions field;
  AlignOptions exact;
  exact.field_max_distance_m = 0.55;
  const WallModel field_model = BuildWallModel(g, "f0", field).value();
  const WallModel exact_model = BuildWallModel(g, "f0", exact).value();
  const Pose2 start{truth.x_m + 0.1, truth.y_m - 0.05, truth.yaw_rad + kDeg};
  const IcpResult a = RunIcp(field_model, cloud.points, start, field);
  const IcpResult b = RunIcp(exact_model, cloud.points, start, exact);
  ASSERT_TRUE(a.converged);
  ASSERT_TRUE(b.converged);
  // Near queries differ only where the field's nearest sample is not the exact one (corners,
  // within half the 5 cm model spacing): a millimetre.
  EXPECT_LT((a.T_sketch_cloud.Translation() - b.T_sketch_cloud.Translation()).norm(), 1e-3);
  EXPECT_LT(std::abs(a.T_sketch_cloud.yaw_rad - b.T_sketch_cloud.yaw_rad), 0.02 * kDeg);
  // Point-to-point ICP slides slowly along the walls; it must still have come closer.
  EXPECT_LT((a.T_sketch_cloud.Translation() - truth.Translation()).norm(),
            (start.Translation() - truth.Translation()).norm());
  EXPECT_NEAR(a.mean_squared_distance_m2, b.mean_squared_distance_m2, 1e-5);
}

}  // namespace
}  // namespace sketchnav::align
