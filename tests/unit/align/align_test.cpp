#include "sketchnav/align/align.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "stages.hpp"
#include "sketchnav/core/format.hpp"
#include "sketchnav/core/rng.hpp"
#include "sketchnav/graph/walls.hpp"
#include "unit/graph/test_graphs.hpp"

namespace sketchnav::align {
namespace {

using core::Pose2;
using core::Vec2;
using graph::RegionGraph;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

using graph::testing::Rect;

// Test graphs on floor f0 (tests/unit/graph/test_graphs.hpp builds the pieces).
graph::Region Room(const std::string& id, const core::Ring& ring,
                   graph::RegionKind kind = graph::RegionKind::kRoom) {
  return graph::testing::MakeRegion(id, "f0", {ring, {}}, kind);
}

graph::Portal Door(const std::string& id, const std::string& a, const std::string& b, Vec2 p0,
                   Vec2 p1) {
  return graph::testing::MakePortal(id, a, b, p0, p1, (p1 - p0).norm());
}

RegionGraph WithFloor() {
  RegionGraph g;
  graph::Floor f;
  f.id = "f0";
  f.name = "ground";
  g.floors.push_back(f);
  return g;
}

// An asymmetric office floor, 10 x 10 m:
//   r4 [0,3]x[6,10]   r5 [3,10]x[6,9]
//   r3 [0,10]x[4,6] (corridor)
//   r1 [0,6]x[0,4]    r2 [6,10]x[0,4]
RegionGraph Office() {
  RegionGraph g = WithFloor();
  g.regions.push_back(Room("r1", Rect(0, 0, 6, 4)));
  g.regions.push_back(Room("r2", Rect(6, 0, 10, 4)));
  g.regions.push_back(Room("r3", Rect(0, 4, 10, 6), graph::RegionKind::kCorridor));
  g.regions.push_back(Room("r4", Rect(0, 6, 3, 10)));
  g.regions.push_back(Room("r5", Rect(3, 6, 10, 9)));
  g.portals.push_back(Door("d1", "r1", "r3", {1.0, 4}, {2.0, 4}));
  g.portals.push_back(Door("d2", "r2", "r3", {8.0, 4}, {9.0, 4}));
  g.portals.push_back(Door("d3", "r4", "r3", {1.2, 6}, {2.0, 6}));
  g.portals.push_back(Door("d4", "r5", "r3", {6.0, 6}, {7.2, 6}));
  g.portals.push_back(Door("d5", "r1", "r2", {6, 2.5}, {6, 3.4}));
  return g;
}

// Two equal rooms with a central door: the same under a 180 deg turn about (4, 2).
RegionGraph Symmetric() {
  RegionGraph g = WithFloor();
  g.regions.push_back(Room("r1", Rect(0, 0, 4, 4)));
  g.regions.push_back(Room("r2", Rect(4, 0, 8, 4)));
  g.portals.push_back(Door("d1", "r1", "r2", {4, 1.5}, {4, 2.5}));
  return g;
}

RegionGraph Corridor() {
  RegionGraph g = WithFloor();
  g.regions.push_back(Room("r1", Rect(0, 0, 40, 2), graph::RegionKind::kCorridor));
  return g;
}

struct ScanSpec {
  Pose2 T_sketch_cloud;
  double scale = 1.0;
  double noise_m = 0.02;
  double outlier_share = 0.1;
  double spacing_m = 0.02;
  core::Box2 visible;  ///< Sketch-frame box of the walls the scanner saw; empty = everything.
  std::uint64_t seed = 7;
};

// Points on the sketch's walls (noisy), plus uniform outliers, mapped into the cloud frame by
// the inverse of T_sketch_cloud (and 1 / scale).
Cloud MakeScan(const RegionGraph& g, const ScanSpec& spec) {
  core::Rng rng(spec.seed);
  const auto walls = graph::FloorWallSegments(g, "f0");
  EXPECT_TRUE(walls.ok());
  std::vector<Vec2> sketch_pts;
  core::Box2 all;
  for (const graph::WallSegment& s : *walls) {
    const double len = (s.b - s.a).norm();
    const int n = static_cast<int>(len / spec.spacing_m);
    const Vec2 normal = Vec2(-(s.b - s.a).y(), (s.b - s.a).x()) / len;
    for (int i = 0; i < n; ++i) {
      const Vec2 q = s.a + (s.b - s.a) * ((i + 0.5) / n);
      all.Extend(q);
      if (!spec.visible.Empty() && !spec.visible.Contains(q)) continue;
      sketch_pts.push_back(q + normal * rng.Normal(0.0, spec.noise_m));
    }
  }
  const core::Box2 box = spec.visible.Empty() ? all : spec.visible;
  const auto outliers = static_cast<std::size_t>(spec.outlier_share * sketch_pts.size());
  for (std::size_t i = 0; i < outliers; ++i) {
    sketch_pts.emplace_back(rng.Uniform(box.min.x(), box.max.x()),
                            rng.Uniform(box.min.y(), box.max.y()));
  }
  Cloud cloud;
  const Pose2 inv = spec.T_sketch_cloud.Inverse();
  for (const Vec2& q : sketch_pts) {
    const Vec2 p = inv * q / spec.scale;
    cloud.points.emplace_back(p.x(), p.y(), 0.0);
  }
  return cloud;
}

double TranslationError(const AlignmentEstimate& e, const Pose2& truth) {
  return std::hypot(e.x_m - truth.x_m, e.y_m - truth.y_m);
}
double YawError(const AlignmentEstimate& e, const Pose2& truth) {
  return std::abs(core::WrapAngle(e.yaw_rad - truth.yaw_rad));
}

TEST(AlignTest, DefaultOptionsAreValid) { EXPECT_TRUE(AlignOptions{}.Validate().ok()); }

TEST(AlignTest, ValidateNamesFieldValueAndRule) {
  AlignOptions o;
  o.voxel_m = 0.0;
  EXPECT_EQ(o.Validate().message(), "voxel_m = 0: must be >= 0.001 and finite");
  o = AlignOptions{};
  o.band_half_m = -0.2;
  EXPECT_EQ(o.Validate().message(), "band_half_m = -0.2: must be > 0 and finite when set");
  o = AlignOptions{};
  o.wall_column_margin_m = -0.1;
  EXPECT_EQ(o.Validate().message(), "wall_column_margin_m = -0.1: must be >= 0 and finite");
  o = AlignOptions{};
  o.max_hypotheses = 0;
  EXPECT_EQ(o.Validate().message(), "max_hypotheses = 0: must be >= 1");
  o = AlignOptions{};
  o.ambiguity_score_margin = 1.0;
  EXPECT_EQ(o.Validate().message(), "ambiguity_score_margin = 1: must be in [0, 1)");
  o = AlignOptions{};
  o.max_scale = 0.4;
  EXPECT_EQ(o.Validate().message(), "max_scale = 0.4: must be > min_scale (0.5) and finite");
  o = AlignOptions{};
  o.field_max_distance_m = 0.05;
  EXPECT_EQ(o.Validate().message(),
            "field_max_distance_m = 0.05: must be >= inlier_dist_m (0.1) and finite");
  o = AlignOptions{};
  o.init = Pose2{NAN, 0.0, 0.0};
  EXPECT_EQ(o.Validate().message(), "init = (nan, 0, 0): must be finite");
  o = AlignOptions{};
  o.field_resolution_m = 0.0;
  EXPECT_EQ(o.Validate().message(), "field_resolution_m = 0: must be >= 0.001 and finite when set");
  o = AlignOptions{};
  o.field_resolution_m = 0.5;  // a search step finer than the field's sees nothing more
  EXPECT_EQ(o.Validate().message(),
            "search_resolution_m = 0.1: must be >= field_resolution_m (0.5)");
  o = AlignOptions{};
  o.search_angle_bin_rad = 0.5;
  EXPECT_EQ(o.Validate().message(), "search_angle_bin_rad = 0.5: must be in (0, 0.1]");
}

TEST(AlignTest, ModeStrings) {
  EXPECT_EQ(ParseAlignMode("xyz-yaw"), AlignMode::kXyzYaw);
  EXPECT_STREQ(ToString(AlignMode::kSim2), "sim2");
  EXPECT_FALSE(ParseAlignMode("se3").has_value());
}

TEST(AlignTest, RecoversPoseFromInitialGuess) {
  ScanSpec spec;
  spec.T_sketch_cloud = {3.1, -2.4, 0.6};
  const Cloud cloud = MakeScan(Office(), spec);
  AlignOptions o;
  o.init = Pose2{3.4, -2.6, 0.6 + 3.0 * kDeg};
  const auto r = Align(Office(), "f0", cloud, o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_FALSE(r->global_search);
  EXPECT_EQ(r->hypotheses_tried, 1);
  // sigma 2 cm noise over ~1800 wall points: the estimate is good to millimetres.
  EXPECT_LT(TranslationError(r->best, spec.T_sketch_cloud), 0.01);
  EXPECT_LT(YawError(r->best, spec.T_sketch_cloud), 0.1 * kDeg);
  EXPECT_GT(r->best.fitness, 0.85);  // 10 % outliers
  EXPECT_LT(r->best.inlier_rmse_m, 0.03);
  EXPECT_FALSE(r->ambiguous);
  EXPECT_FALSE(r->degenerate);
  ASSERT_EQ(r->best.covariance.rows(), 3);
  EXPECT_GT(r->best.covariance(0, 0), 0.0);
  EXPECT_LT(std::sqrt(r->best.covariance(0, 0)), 0.01);
  EXPECT_NEAR(r->best.T_sketch_cloud(0, 3), r->best.x_m, 1e-12);
  EXPECT_NEAR(r->best.T_sketch_cloud(1, 0), std::sin(r->best.yaw_rad), 1e-12);
}

TEST(AlignTest, RecoversPoseWithoutInitialGuess) {
  for (const Pose2& truth : {Pose2{3.1, -2.4, 0.6}, Pose2{-20.0, 7.5, -2.9}, Pose2{0.2, 0.1, 1.7}}) {
    ScanSpec spec;
    spec.T_sketch_cloud = truth;
    const Cloud cloud = MakeScan(Office(), spec);
    const auto r = Align(Office(), "f0", cloud, AlignOptions{});
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    EXPECT_TRUE(r->global_search);
    EXPECT_LT(TranslationError(r->best, truth), 0.01) << truth.yaw_rad;
    EXPECT_LT(YawError(r->best, truth), 0.1 * kDeg) << truth.yaw_rad;
    EXPECT_FALSE(r->ambiguous) << truth.yaw_rad;
  }
}

// The sketch's frame 1e9 m (and, in x, 3e12 m) from the cloud's: the global search counts cells
// from the scan's centroid, so no cell or translation index overflows (a graph 1e12 m from its
// origin overflowed int in the search, undefined behaviour, and the alignment failed).
TEST(AlignTest, SketchFarFromTheCloudFrame) {
  auto shifted = [](RegionGraph g, const Vec2& d) {
    for (graph::Region& r : g.regions) {
      for (Vec2& p : r.polygon.outer) p += d;
      for (core::Ring& hole : r.polygon.holes) {
        for (Vec2& p : hole) p += d;
      }
      r.task_point += d;
    }
    for (graph::Portal& p : g.portals) {
      p.p0 += d;
      p.p1 += d;
    }
    for (graph::Wall& w : g.walls) {
      for (Vec2& p : w.points) p += d;
    }
    return g;
  };
  const Pose2 truth{3.1, -2.4, 0.6};
  ScanSpec spec;
  spec.T_sketch_cloud = truth;
  const Cloud cloud = MakeScan(Office(), spec);
  for (const Vec2& d : {Vec2(1e9, -1e9), Vec2(3e12, 5.0)}) {
    const auto r = Align(shifted(Office(), d), "f0", cloud, AlignOptions{});
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    const Pose2 moved{truth.x_m + d.x(), truth.y_m + d.y(), truth.yaw_rad};
    EXPECT_LT(TranslationError(r->best, moved), 0.02) << d.transpose();
    EXPECT_LT(YawError(r->best, moved), 0.1 * kDeg) << d.transpose();
  }
}

// A floor too large for the distance field, or walls too long for the sample budget, is refused
// before anything is sampled or allocated (a 1e9 m wall overflowed the sample count's int, and a
// 1e6 m one took 2 GB and 14 s under ASan before the field check refused it).
TEST(AlignTest, FloorsTooLargeAreRefusedBeforeSampling) {
  ScanSpec spec;
  spec.T_sketch_cloud = Pose2{3.1, -2.4, 0.6};
  const Cloud cloud = MakeScan(Office(), spec);
  auto r = Align(graph::ScaledGraph(Office(), 1e8), "f0", cloud, AlignOptions{});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), core::ErrorCode::kBadInput);
  EXPECT_NE(r.status().message().find("distance field of"), std::string::npos)
      << r.status().message();
  AlignOptions coarse_field;
  coarse_field.field_resolution_m = 100.0;
  coarse_field.search_resolution_m = 100.0;
  coarse_field.model_spacing_m = 1e-3;
  r = Align(graph::ScaledGraph(Office(), 300.0), "f0", cloud, coarse_field);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), core::ErrorCode::kBadInput);
  EXPECT_NE(r.status().message().find("wall samples exceed 16 million; raise model_spacing_m"),
            std::string::npos)
      << r.status().message();
}

// Budgets too small for the floor at the default resolutions: Align picks coarser grids, says so
// in notes, reports their sizes, and still finds the pose to the small floors' tolerance (the
// refinement's residuals are exact wall distances; the grids only associate and seed).
TEST(AlignTest, GridsCoarsenedToFitTheirBudgetsAreNotedAndKeepTheAccuracy) {
  const RegionGraph g = graph::ScaledGraph(Office(), 3.0);  // 30 m x 30 m
  ScanSpec spec;
  spec.T_sketch_cloud = Pose2{3.1, -2.4, 0.6};
  const Cloud cloud = MakeScan(g, spec);
  AlignOptions o;
  o.max_field_cells = 64 * 4096;  // at 5 cm the field's 11 x 11 tiles are all near walls
  o.max_search_cells = 65536;     // at 0.1 m: 436 x 436 cells with the pad
  const auto r = Align(g, "f0", cloud, o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_LT(TranslationError(r->best, spec.T_sketch_cloud), 0.02);
  EXPECT_LT(YawError(r->best, spec.T_sketch_cloud), 0.1 * kDeg);
  ASSERT_EQ(r->notes.size(), 2u);
  EXPECT_EQ(
      r->notes[0].rfind("field_resolution_m " + core::FormatNumber(r->grids.field_resolution_m) +
                            " (not 0.05): at 0.05 m the distance field of ",
                        0),
      0u)
      << r->notes[0];
  EXPECT_EQ(r->notes[1].rfind("search_resolution_m " +
                                  core::FormatNumber(r->grids.search_resolution_m) + " (not 0.1)",
                              0),
            0u)
      << r->notes[1];
  EXPECT_GT(r->grids.field_resolution_m, 0.05);
  EXPECT_LE(r->grids.field_cells, o.max_field_cells);
  EXPECT_GT(r->grids.search_resolution_m, 0.1);
  EXPECT_LE(r->grids.search_cells, o.max_search_cells);
  EXPECT_EQ(r->grids.search_levels, 8);
  EXPECT_EQ(r->grids.search_bytes, r->grids.search_cells * 8 * 4);
  // The defaults on the same floor: no notes, the default resolutions.
  const auto d = Align(g, "f0", cloud, AlignOptions{});
  ASSERT_TRUE(d.ok());
  EXPECT_TRUE(d->notes.empty());
  EXPECT_EQ(d->grids.field_resolution_m, 0.05);
  EXPECT_EQ(d->grids.search_resolution_m, 0.1);
}

TEST(AlignTest, TwoRoomPartialScanWithoutInitialGuess) {
  ScanSpec spec;
  spec.T_sketch_cloud = {1.5, 4.0, -1.1};
  spec.visible.Extend({-0.1, -0.1});
  spec.visible.Extend({10.1, 6.1});  // r1, r2 and the corridor
  const Cloud cloud = MakeScan(Office(), spec);
  const auto r = Align(Office(), "f0", cloud, AlignOptions{});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_LT(TranslationError(r->best, spec.T_sketch_cloud), 0.02);
  EXPECT_LT(YawError(r->best, spec.T_sketch_cloud), 0.2 * kDeg);
}

TEST(AlignTest, SymmetricBuildingIsAmbiguous) {
  ScanSpec spec;
  spec.T_sketch_cloud = {2.0, 1.0, 0.3};
  const Cloud cloud = MakeScan(Symmetric(), spec);
  const auto r = Align(Symmetric(), "f0", cloud, AlignOptions{});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE(r->ambiguous);
  // Point by point, the twin explains the scan as well as the truth: no evidence either way.
  ASSERT_TRUE(r->evidence_z.has_value());
  EXPECT_LT(std::abs(*r->evidence_z), 4.0);
  ASSERT_FALSE(r->alternatives.empty());
  // The truth and its 180 deg twin about (4, 2) are the two answers, in some order.
  const Pose2 twin = Pose2{8.0, 4.0, 3.14159265358979323846} * spec.T_sketch_cloud;
  const AlignmentEstimate& a = r->best;
  const AlignmentEstimate& b = r->alternatives.front();
  const bool best_is_truth = TranslationError(a, spec.T_sketch_cloud) < 0.02;
  EXPECT_TRUE(best_is_truth || TranslationError(a, twin) < 0.02);
  EXPECT_LT(TranslationError(b, best_is_truth ? twin : spec.T_sketch_cloud), 0.02);
}

// Two equal 4 x 3 m rooms, A above B, and two 3 x 3 m rooms C, D right of them. A has two
// doorways (to B and to C), B only the one to A:
//   A [0,4]x[3,6]  C [4,7]x[3,6]
//   B [0,4]x[0,3]  D [4,7]x[0,3]
RegionGraph TwinRooms() {
  RegionGraph g = WithFloor();
  g.regions.push_back(Room("r1", Rect(0, 3, 4, 6)));
  g.regions.push_back(Room("r2", Rect(0, 0, 4, 3)));
  g.regions.push_back(Room("r3", Rect(4, 3, 7, 6)));
  g.regions.push_back(Room("r4", Rect(4, 0, 7, 3)));
  g.portals.push_back(Door("d1", "r1", "r2", {1, 3}, {2, 3}));
  g.portals.push_back(Door("d2", "r1", "r3", {4, 4}, {4, 5}));
  g.portals.push_back(Door("d3", "r3", "r4", {5, 3}, {6, 3}));
  return g;
}

// A scan of room A with both its doors shut (points along the two doorways): B, one room down,
// explains it as well (its one doorway lies where A has a wall, A's doors where B has walls), so
// nothing tells A from B. Counted as no wall, the shut doors would make B explain more points
// than the truth and win with confidence.
TEST(AlignTest, ShutDoorsDoNotHandTheScanToATwinWithFewerDoorways) {
  ScanSpec spec;
  spec.T_sketch_cloud = {1.2, 4.1, 0.7};  // the sensor stands in A
  spec.visible.Extend({-0.05, 2.95});
  spec.visible.Extend({4.05, 6.05});
  Cloud cloud = MakeScan(TwinRooms(), spec);
  core::Rng rng(11);
  const Pose2 inv = spec.T_sketch_cloud.Inverse();
  for (int i = 0; i < 50; ++i) {  // the shut doors, 2 cm apart
    const double s = (i + 0.5) / 50.0;
    for (const Vec2& q : {Vec2(1.0 + s, 3.0 + rng.Normal(0.0, 0.02)),
                          Vec2(4.0 + rng.Normal(0.0, 0.02), 4.0 + s)}) {
      const Vec2 p = inv * q;
      cloud.points.emplace_back(p.x(), p.y(), 0.0);
    }
  }
  const auto r = Align(TwinRooms(), "f0", cloud, AlignOptions{});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const bool found = TranslationError(r->best, spec.T_sketch_cloud) < 0.02 &&
                     YawError(r->best, spec.T_sketch_cloud) < 0.2 * kDeg;
  EXPECT_TRUE(found || r->ambiguous) << r->best.x_m << " " << r->best.y_m << " "
                                     << r->best.yaw_rad << " z " << r->evidence_z.value_or(-1);
  // The twin in B is among the answers: the truth moved 3 m down, or the truth itself.
  bool twin = false;
  for (const AlignmentEstimate& e : r->alternatives) {
    twin = twin || TranslationError(e, Pose2{1.2, 1.1, 0.7}) < 0.02 ||
           TranslationError(e, spec.T_sketch_cloud) < 0.02;
  }
  EXPECT_TRUE(twin);
}

// Two equal rooms drawn by their faces, 0.2 m walls: A [0.1,3.9]x[3.1,5.9] above
// B [0.1,3.9]x[0.1,2.9], one door between them (on the wall's centre line y = 3, x 1..2), and a
// window in B's outer wall drawn with its glazing line in the wall's depth (y = 0, x 1..2).
RegionGraph ThickWallTwins() {
  RegionGraph g = WithFloor();
  g.regions.push_back(Room("r1", Rect(0.1, 3.1, 3.9, 5.9)));
  g.regions.push_back(Room("r2", Rect(0.1, 0.1, 3.9, 2.9)));
  g.portals.push_back(Door("d1", "r1", "r2", {1.0, 3.0}, {2.0, 3.0}));
  graph::Wall glazing;
  glazing.floor = "f0";
  glazing.points = {{1.0, 0.0}, {2.0, 0.0}};
  g.walls.push_back(glazing);
  return g;
}

// A scan from inside A (the cloud's origin is the sensor) with the door shut in its frame, 0.1 m
// behind A's face. One room down, B lays A's flush top wall into its doorway and the shut door
// onto its window's glazing line: on distances to the nearest line alone, B explains the scan
// as well as A. But B's reading has the sensor see the door points through B's solid wall face
// (0.1 m behind it): they are no return of the glazing line behind that face, while A's door
// points lie behind a doorway, which is open in the sketch. So A wins, and clearly.
TEST(AlignTest, ReturnsBehindASolidFaceAreNotExplainedByLinesBehindIt) {
  const RegionGraph g = ThickWallTwins();
  const Pose2 truth{1.3, 4.2, 0.4};  // the sensor stands in A
  core::Rng rng(5);
  std::vector<Vec2> sketch_pts;
  auto add_line = [&](Vec2 a, Vec2 b) {
    const int n = static_cast<int>((b - a).norm() / 0.02);
    const Vec2 normal = Vec2(-(b - a).y(), (b - a).x()).normalized();
    for (int i = 0; i < n; ++i) {
      sketch_pts.push_back(a + (b - a) * ((i + 0.5) / n) + normal * rng.Normal(0.0, 0.01));
    }
  };
  add_line({0.1, 5.9}, {3.9, 5.9});  // top face
  add_line({0.1, 3.1}, {0.1, 5.9});  // left face
  add_line({3.9, 3.1}, {3.9, 5.9});  // right face
  add_line({0.1, 3.1}, {1.0, 3.1});  // bottom face left of the door
  add_line({2.0, 3.1}, {3.9, 3.1});  // bottom face right of the door
  add_line({1.0, 3.0}, {2.0, 3.0});  // the shut door in its frame
  Cloud cloud;
  const Pose2 inv = truth.Inverse();
  for (const Vec2& q : sketch_pts) {
    const Vec2 p = inv * q;
    cloud.points.emplace_back(p.x(), p.y(), 0.0);
  }
  const auto r = Align(g, "f0", cloud, AlignOptions{});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_LT(TranslationError(r->best, truth), 0.02)
      << r->best.x_m << " " << r->best.y_m << " " << r->best.yaw_rad;
  EXPECT_LT(YawError(r->best, truth), 0.2 * kDeg);
  EXPECT_FALSE(r->ambiguous) << "z " << r->evidence_z.value_or(-1);
  // B's reading was refined and weighed: it is among the alternatives.
  bool twin = false;
  for (const AlignmentEstimate& e : r->alternatives) {
    twin = twin || TranslationError(e, Pose2{1.3, 1.2, 0.4}) < 0.05;
  }
  EXPECT_TRUE(twin);
  ASSERT_TRUE(r->evidence_z.has_value());
  EXPECT_GT(*r->evidence_z, 4.0);
}

TEST(AlignTest, CorridorIsDegenerateAlongItsAxis) {
  ScanSpec spec;
  spec.T_sketch_cloud = {12.0, 0.5, 0.2};
  spec.visible.Extend({15.0, -1.0});
  spec.visible.Extend({25.0, 3.0});  // side walls only, no end wall
  spec.outlier_share = 0.0;
  const Cloud cloud = MakeScan(Corridor(), spec);
  AlignOptions o;
  o.init = Pose2{12.1, 0.55, 0.2 + 1.0 * kDeg};
  const auto r = Align(Corridor(), "f0", cloud, o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE(r->degenerate);
  EXPECT_NEAR(std::abs(r->weak_direction.x()), 1.0, 1e-3);
  EXPECT_NEAR(r->weak_direction.y(), 0.0, 1e-3);
  // Across the corridor and in yaw it is still well determined.
  EXPECT_NEAR(r->best.y_m, 0.5, 0.01);
  EXPECT_LT(YawError(r->best, spec.T_sketch_cloud), 0.1 * kDeg);
}

TEST(AlignTest, Sim2RecoversThreePercentScale) {
  ScanSpec spec;
  spec.T_sketch_cloud = {1.0, 2.0, 0.4};
  spec.scale = 1.03;
  const Cloud cloud = MakeScan(Office(), spec);
  AlignOptions o;
  o.mode = AlignMode::kSim2;
  o.init = Pose2{1.2, 1.8, 0.4 + 2.0 * kDeg};
  const auto r = Align(Office(), "f0", cloud, o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_NEAR(r->best.scale, 1.03, 0.002);
  EXPECT_LT(TranslationError(r->best, spec.T_sketch_cloud), 0.02);
  ASSERT_EQ(r->best.covariance.rows(), 4);
  EXPECT_NEAR(r->best.T_sketch_cloud(0, 0), 1.03 * std::cos(0.4), 0.003);
  // Without the scale the same cloud fits worse.
  o.mode = AlignMode::kSe2;
  const auto rigid = Align(Office(), "f0", cloud, o);
  ASSERT_TRUE(rigid.ok());
  EXPECT_GT(rigid->best.inlier_rmse_m, r->best.inlier_rmse_m);
}

TEST(AlignTest, DivergingScaleIsInfeasible) {
  ScanSpec spec;
  spec.T_sketch_cloud = {1.0, 2.0, 0.4};
  spec.scale = 1.05;  // the sketch is 5 % off, but only 2 % are allowed
  const Cloud cloud = MakeScan(Office(), spec);
  AlignOptions o;
  o.mode = AlignMode::kSim2;
  o.init = spec.T_sketch_cloud;
  o.max_scale = 1.02;
  const auto r = Align(Office(), "f0", cloud, o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), core::ErrorCode::kInfeasible);
  EXPECT_EQ(r.status().message().rfind("sim2 scale diverged to 1.", 0), 0u) << r.status().message();
  EXPECT_NE(r.status().message().find(", outside [min_scale, max_scale] = [0.5, 1.02]"),
            std::string::npos);
}

TEST(AlignTest, XyzYawFindsHeightFromFloorAndCeiling) {
  const RegionGraph g = Office();
  ScanSpec spec;
  spec.T_sketch_cloud = {2.0, 1.0, 0.3};
  spec.outlier_share = 0.0;
  spec.spacing_m = 0.1;
  const Cloud flat = MakeScan(g, spec);
  const double z_truth = 1.2;  // cloud z = sketch z - 1.2
  Cloud cloud;
  core::Rng rng(3);
  for (const Eigen::Vector3d& p : flat.points) {
    for (double h = 0.1; h < 2.95; h += 0.2) cloud.points.emplace_back(p.x(), p.y(), h - z_truth);
  }
  // Floor and ceiling returns under the whole building.
  const Pose2 inv = spec.T_sketch_cloud.Inverse();
  for (double x = 0.2; x < 9.8; x += 0.25) {
    for (double y = 0.2; y < 8.8; y += 0.25) {
      const Vec2 p = inv * Vec2(x, y);
      cloud.points.emplace_back(p.x(), p.y(), -z_truth + rng.Normal(0.0, 0.01));
      cloud.points.emplace_back(p.x(), p.y(), 3.0 - z_truth + rng.Normal(0.0, 0.01));
    }
  }
  AlignOptions o;
  o.mode = AlignMode::kXyzYaw;
  o.band_half_m = 0.5;
  o.init = Pose2{2.2, 0.9, 0.32};
  const auto r = Align(g, "f0", cloud, o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_NEAR(r->best.z_m, z_truth, 0.01);
  EXPECT_NEAR(r->best.T_sketch_cloud(2, 3), z_truth, 0.01);
  EXPECT_LT(TranslationError(r->best, spec.T_sketch_cloud), 0.02);
  ASSERT_EQ(r->best.covariance.rows(), 4);
  EXPECT_GT(r->best.covariance(2, 2), 0.0);
  EXPECT_LT(r->points_in_band, r->points_input);
}

TEST(AlignTest, SameInputSameOutput) {
  ScanSpec spec;
  spec.T_sketch_cloud = {-3.0, 2.0, 2.2};
  const Cloud cloud = MakeScan(Office(), spec);
  const auto a = Align(Office(), "f0", cloud, AlignOptions{});
  const auto b = Align(Office(), "f0", cloud, AlignOptions{});
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->best.T_sketch_cloud, b->best.T_sketch_cloud);  // bit for bit
  EXPECT_EQ(a->best.covariance, b->best.covariance);
  EXPECT_EQ(a->alternatives.size(), b->alternatives.size());
}

TEST(AlignTest, GlobalSearchProposesTheTruthFirst) {
  const RegionGraph g = Office();
  ScanSpec spec;
  spec.T_sketch_cloud = {4.0, -1.0, -0.7};
  const Cloud cloud = MakeScan(g, spec);
  AlignOptions o;
  const auto model = BuildWallModel(g, "f0", o);
  ASSERT_TRUE(model.ok());
  const auto pre = PreprocessCloud(cloud, g.floors[0], o);
  ASSERT_TRUE(pre.ok());
  const auto hyps = GlobalSearch(*model, *pre, o);
  ASSERT_FALSE(hyps.empty());
  EXPECT_LE(static_cast<int>(hyps.size()), o.max_hypotheses);
  // Within the search's step (0.1 m) and the rotation histogram's bin.
  EXPECT_LT((hyps[0].T_sketch_cloud.Translation() - spec.T_sketch_cloud.Translation()).norm(), 0.25);
  EXPECT_LT(std::abs(core::WrapAngle(hyps[0].T_sketch_cloud.yaw_rad - spec.T_sketch_cloud.yaw_rad)),
            1.0 * kDeg);
  for (std::size_t i = 1; i < hyps.size(); ++i) EXPECT_LE(hyps[i].score, hyps[i - 1].score);
  // Plain ICP from identity does not get there from a 40 deg, 4 m offset.
  const IcpResult from_identity = RunIcp(*model, pre->points, Pose2::Identity(), o);
  EXPECT_GT((from_identity.T_sketch_cloud.Translation() - spec.T_sketch_cloud.Translation()).norm(),
            0.5);
}

TEST(AlignTest, IcpConvergesFromNearby) {
  const RegionGraph g = Office();
  ScanSpec spec;
  spec.T_sketch_cloud = {4.0, -1.0, -0.7};
  const Cloud cloud = MakeScan(g, spec);
  AlignOptions o;
  const auto model = BuildWallModel(g, "f0", o);
  ASSERT_TRUE(model.ok());
  const auto pre = PreprocessCloud(cloud, g.floors[0], o);
  ASSERT_TRUE(pre.ok());
  const Pose2 start{4.15, -1.1, -0.7 + 2.0 * kDeg};
  const IcpResult icp = RunIcp(*model, pre->points, start, o);
  EXPECT_TRUE(icp.converged);
  EXPECT_GE(icp.iterations, 1);
  // Point-to-point against points sampled every 5 cm: a centimetre, not better.
  EXPECT_LT((icp.T_sketch_cloud.Translation() - spec.T_sketch_cloud.Translation()).norm(), 0.03);
  EXPECT_LT(std::abs(core::WrapAngle(icp.T_sketch_cloud.yaw_rad - spec.T_sketch_cloud.yaw_rad)),
            0.3 * kDeg);
}

TEST(AlignTest, IcpReportsTooFewCorrespondencesSilently) {
  const RegionGraph g = Office();
  ScanSpec spec;
  spec.T_sketch_cloud = {4.0, -1.0, -0.7};
  const Cloud cloud = MakeScan(g, spec);
  AlignOptions o;
  const auto model = BuildWallModel(g, "f0", o);
  ASSERT_TRUE(model.ok());
  const auto pre = PreprocessCloud(cloud, g.floors[0], o);
  ASSERT_TRUE(pre.ok());
  const Pose2 far_away{500.0, 500.0, 0.0};  // no model point within icp_max_correspondence_m
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const IcpResult icp = RunIcp(*model, pre->points, far_away, o);
  const std::string out = testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_FALSE(icp.converged);
  EXPECT_TRUE(icp.too_few_correspondences);
  EXPECT_EQ(icp.T_sketch_cloud.x_m, 500.0);
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");  // PCL's "Not enough correspondences found" is not printed
  const IcpResult near = RunIcp(*model, pre->points, spec.T_sketch_cloud, o);
  EXPECT_FALSE(near.too_few_correspondences);
}

TEST(AlignTest, Sim2FromGlobalSearchRecoversThreePercentScale) {
  ScanSpec spec;
  spec.T_sketch_cloud = {1.0, 2.0, 0.4};
  spec.scale = 0.97;  // the building is 3 % larger than the sketch
  const Cloud cloud = MakeScan(Office(), spec);
  AlignOptions o;
  o.mode = AlignMode::kSim2;
  const auto r = Align(Office(), "f0", cloud, o);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE(r->global_search);
  EXPECT_NEAR(r->best.scale, 0.97, 0.002);
  EXPECT_LT(TranslationError(r->best, spec.T_sketch_cloud), 0.02);
}

// The 2D scan WallLevels stacks: no outliers, a point every 0.1 m, T_sketch_cloud (2, 1, 0.3).
ScanSpec WallLevelsSpec() {
  ScanSpec spec;
  spec.T_sketch_cloud = {2.0, 1.0, 0.3};
  spec.outlier_share = 0.0;
  spec.spacing_m = 0.1;
  return spec;
}

// The wall points of a 2D scan stacked at 15 heights, -1.4 .. 1.4 m every 0.2 m about the
// sensor: walls seen from near the floor to near the ceiling, no floor or ceiling returns.
Cloud WallLevels(const Cloud& flat) {
  Cloud cloud;
  for (const Eigen::Vector3d& p : flat.points) {
    for (double h = -1.4; h < 1.45; h += 0.2) cloud.points.emplace_back(p.x(), p.y(), h);
  }
  return cloud;
}

TEST(AlignTest, WallRingsAreNotAFloor) {
  // A 3D scan of walls only (e.g. a VLP-16 in a small room): 15 height levels of 6.7 % of the
  // points each, no floor or ceiling returns. No level may be taken for the floor; the band
  // is then taken about the cloud's origin (the sensor at the flight height).
  const RegionGraph g = Office();
  const ScanSpec spec = WallLevelsSpec();
  const Cloud flat = MakeScan(g, spec);
  Cloud cloud = WallLevels(flat);
  AlignOptions o;
  o.mode = AlignMode::kXyzYaw;
  o.band_half_m = 0.5;
  const auto pre = PreprocessCloud(cloud, g.floors[0], o);
  ASSERT_TRUE(pre.ok()) << pre.status().ToString();
  EXPECT_FALSE(pre->has_floor);
  EXPECT_FALSE(pre->has_ceiling);
  ASSERT_TRUE(pre->band_floor_z_m.has_value());
  EXPECT_DOUBLE_EQ(*pre->band_floor_z_m, -g.floors[0].flight_height_m);
  // Levels -0.4 .. 0.4: 5 of 15.
  EXPECT_EQ(pre->points_in_band, 5 * flat.points.size());
}

TEST(AlignTest, WallColumnsDropFurnitureAndStrayReturns) {
  // Walls seen from floor to near the ceiling (15 levels), a 0.5 x 0.5 m box 1.4 m lower than
  // the walls' top, and single stray returns in the band: only the walls' band points remain.
  const RegionGraph g = Office();
  const ScanSpec spec = WallLevelsSpec();
  const Cloud flat = MakeScan(g, spec);
  Cloud cloud = WallLevels(flat);
  const Pose2 inv = spec.T_sketch_cloud.Inverse();
  std::size_t box_in_band = 0;
  for (double x = 3.0; x < 3.5; x += 0.05) {
    for (double y = 2.0; y < 2.5; y += 0.05) {
      const Vec2 p = inv * Vec2(x, y);
      for (double h = -1.4; h < 0.05; h += 0.2) {
        cloud.points.emplace_back(p.x(), p.y(), h);
        box_in_band += h >= -0.5 ? 1 : 0;
      }
    }
  }
  const std::vector<Vec2> strays = {{4.5, 1.0}, {2.0, 3.0}, {8.0, 2.0}, {5.0, 7.5}, {1.5, 8.0}};
  for (const Vec2& q : strays) {
    const Vec2 p = inv * q;
    cloud.points.emplace_back(p.x(), p.y(), 0.1);
  }
  AlignOptions o;
  o.mode = AlignMode::kXyzYaw;
  o.band_half_m = 0.5;
  const auto pre = PreprocessCloud(cloud, g.floors[0], o);
  ASSERT_TRUE(pre.ok()) << pre.status().ToString();
  EXPECT_EQ(pre->points_in_band, 5 * flat.points.size() + box_in_band + strays.size());
  EXPECT_EQ(pre->points_on_wall_columns, 5 * flat.points.size());
  const WallModel model = BuildWallModel(g, "f0", o).value();
  for (const Vec2& p : pre->points) {
    EXPECT_LT(model.Distance(spec.T_sketch_cloud * p), 0.1) << p.transpose();
  }
  // Margin 0 turns the selection off: box and strays stay.
  o.wall_column_margin_m = 0.0;
  const auto all = PreprocessCloud(cloud, g.floors[0], o);
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all->points_on_wall_columns, 0u);
  EXPECT_GT(all->points.size(), pre->points.size());
}

TEST(AlignTest, BadInputNamesTheProblem) {
  const RegionGraph g = Office();
  Cloud empty;
  auto r = Align(g, "f0", empty, AlignOptions{});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), core::ErrorCode::kBadInput);
  EXPECT_EQ(r.status().message(), "empty cloud");

  Cloud nan_cloud;
  nan_cloud.points.emplace_back(NAN, 0.0, 0.0);
  r = Align(g, "f0", nan_cloud, AlignOptions{});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "no finite points in the cloud");

  Cloud low;
  low.points.emplace_back(1.0, 1.0, 0.0);
  low.points.emplace_back(2.0, 1.0, 0.2);
  AlignOptions band;
  band.band_half_m = 0.5;
  r = Align(g, "f0", low, band);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(),
            "no cloud points in the height band z = [1, 2] m (the cloud spans z = [0, 0.2] m)");

  r = Align(g, "f9", low, AlignOptions{});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), core::ErrorCode::kBadInput);
  EXPECT_EQ(r.status().message(), "floor 'f9': not in the region graph (floors: f0)");

  RegionGraph no_walls = WithFloor();
  r = Align(no_walls, "f0", low, AlignOptions{});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "floor 'f0': the sketch has no walls to align to");

  // Two points pass the band but are too few to fix a pose; a voxel grid larger than the floor
  // leaves a few of many.
  r = Align(g, "f0", low, AlignOptions{});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), core::ErrorCode::kBadInput);
  EXPECT_EQ(r.status().message(),
            "only 2 of the 2 cloud points remain after the height band and the 0.05 m voxel grid; "
            "aligning needs at least 10 (a smaller voxel_m keeps more)");
  Cloud many;
  for (int i = 0; i < 200; ++i) many.points.emplace_back(0.1 * i, 0.05 * (i % 7), 0.0);
  AlignOptions huge_voxel;
  huge_voxel.voxel_m = 1e300;
  r = Align(g, "f0", many, huge_voxel);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), core::ErrorCode::kBadInput);
  EXPECT_EQ(r.status().message().rfind(
                "only 1 of the 200 cloud points remain after the height band and the 1e+300 m "
                "voxel grid",
                0),
            0u)
      << r.status().message();
  many.points.resize(10);
  EXPECT_TRUE(Align(g, "f0", many, AlignOptions{}).status().code() != core::ErrorCode::kBadInput);

  AlignOptions bad;
  bad.refine_rounds = 0;
  r = Align(g, "f0", low, bad);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), "refine_rounds = 0: must be >= 1");
}

}  // namespace
}  // namespace sketchnav::align
