#include "sketchnav/map/local_map3d.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include "sketchnav/core/rng.hpp"

namespace sketchnav::map {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3i;

LocalMap3D Small() {
  LocalMap3DOptions o;
  o.size_xy = 20;
  o.size_z = 20;  // window [0, 2)^3 m at 0.1 m
  auto m = LocalMap3D::Create(o);
  SKETCHNAV_CHECK(m.ok());
  return std::move(m).value();
}

TEST(LocalMap3DTest, DefaultOptionsAreValid) { EXPECT_TRUE(LocalMap3DOptions{}.Validate().ok()); }

TEST(LocalMap3DTest, BadOptionsAndInput) {
  LocalMap3DOptions o;
  o.size_xy = 1;
  EXPECT_EQ(o.Validate().message(), "size_xy = 1: must be in [2, 1024]");
  o = {};
  o.max_distance_m = 0.0;
  EXPECT_EQ(o.Validate().message(), "max_distance_m = 0: must be > 0 and finite");
  LocalMap3D m = Small();
  EXPECT_EQ(m.CheckClearance({}, 0.1).status().message(), "polyline: must have at least one point");
  EXPECT_EQ(m.CheckClearance({Vector3d::Zero()}, 0.0).status().message(),
            "step_m = 0: must be > 0 and finite");
}

TEST(LocalMap3DTest, EmptyMapIsCappedEverywhere) {
  LocalMap3D m = Small();
  Vector3d g;
  EXPECT_DOUBLE_EQ(m.Distance({1.0, 1.0, 1.0}, &g), 3.0);
  EXPECT_EQ(g, Vector3d::Zero());
  EXPECT_DOUBLE_EQ(m.Distance({-5.0, 1.0, 1.0}, &g), 3.0);  // outside the window
}

TEST(LocalMap3DTest, SingleVoxelDistanceAndGradient) {
  LocalMap3D m = Small();
  const Vector3d c(1.05, 1.05, 1.05);                          // centre of voxel (10, 10, 10)
  ASSERT_EQ(m.InsertPoints({c, Vector3d(7.0, 0.0, 0.0)}), 1);  // the second is outside
  EXPECT_FALSE(m.distance_field_valid());
  m.UpdateDistanceField();
  // Exact at voxel centres: (13, 14, 10) is (3, 4, 0) voxels away: 0.5 m.
  EXPECT_NEAR(m.VoxelDistance({13, 14, 10}), 0.5, 1e-6);
  EXPECT_NEAR(m.VoxelDistance({10, 10, 10}), 0.0, 0.0);
  EXPECT_NEAR(m.VoxelDistance({11, 11, 11}), 0.1 * std::sqrt(3.0), 1e-6);
  // Interpolated distance within half a voxel of |p - c| on a lattice of points around c; the
  // gradient points away from c.
  int checked = 0;
  for (int a = -10; a <= 10; ++a) {
    for (int b = -10; b <= 10; ++b) {
      for (int k = -10; k <= 10; k += 5) {
        const Vector3d p = c + 0.037 * Vector3d(a, b, k);
        Vector3d g;
        const double d = m.Distance(p, &g);
        const double r = (p - c).norm();
        EXPECT_NEAR(d, r, 0.05) << p.transpose();
        if (r > 0.02) {
          EXPECT_GT(g.dot(p - c), 0.0) << p.transpose();
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 21 * 21 * 5 - 1);
  // The gradient is the derivative of the interpolant: central differences inside one cell.
  const Vector3d p(1.33, 0.87, 1.21);
  Vector3d g;
  m.Distance(p, &g);
  const double h = 1e-6;
  for (int a = 0; a < 3; ++a) {
    Vector3d e = Vector3d::Zero();
    e[a] = h;
    const double fd = (m.Distance(p + e) - m.Distance(p - e)) / (2 * h);
    EXPECT_NEAR(g[a], fd, 1e-6 * std::max(1.0, std::abs(fd)));
  }
  // Inflation by the UAV radius (0.25 m).
  EXPECT_TRUE(m.IsInflatedOccupied({1.25, 1.05, 1.05}));   // 0.2 m
  EXPECT_FALSE(m.IsInflatedOccupied({1.45, 1.05, 1.05}));  // 0.4 m
  EXPECT_TRUE(m.IsOccupied({1.01, 1.09, 1.0}));
}

TEST(LocalMap3DTest, DistanceFieldMatchesBruteForce) {
  LocalMap3DOptions o;
  o.size_xy = 12;
  o.size_z = 7;
  o.max_distance_m = 100.0;  // no cap inside this window
  auto made = LocalMap3D::Create(o);
  ASSERT_TRUE(made.ok());
  LocalMap3D& m = *made;
  m.Recenter({-0.3, 0.2, 0.1});  // a window with negative indices
  core::Rng rng(7);
  std::vector<Vector3i> occ;
  std::vector<Vector3d> pts;
  const Vector3i o0 = m.origin_index();
  for (int k = 0; k < 15; ++k) {
    const Vector3i v = o0 + Vector3i(static_cast<int>(rng.UniformInt(0, 11)),
                                     static_cast<int>(rng.UniformInt(0, 11)),
                                     static_cast<int>(rng.UniformInt(0, 6)));
    occ.push_back(v);
    pts.push_back(m.VoxelCenter(v));
  }
  ASSERT_EQ(m.InsertPoints(pts), 15);
  m.UpdateDistanceField();
  for (int z = 0; z < 7; ++z) {
    for (int y = 0; y < 12; ++y) {
      for (int x = 0; x < 12; ++x) {
        const Vector3i v = o0 + Vector3i(x, y, z);
        double best = 1e9;
        for (const Vector3i& c : occ) best = std::min(best, 0.1 * (v - c).cast<double>().norm());
        ASSERT_NEAR(m.VoxelDistance(v), best, 1e-6) << v.transpose();
      }
    }
  }
}

TEST(LocalMap3DTest, ClearanceOfAPolyline) {
  LocalMap3D m = Small();
  m.InsertPoints({Vector3d(1.05, 1.05, 1.05)});
  m.UpdateDistanceField();
  // A line 0.5 m from the voxel, sampled every 0.05 m: 24 pieces, 25 samples; the nearest sample
  // is at y = 1.05.
  auto r = m.CheckClearance({{0.55, 0.45, 1.05}, {0.55, 1.65, 1.05}}, 0.05);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->samples, 25);
  EXPECT_NEAR(r->min_distance_m, 0.5, 1e-6);
  EXPECT_NEAR(r->clearance_m, 0.25, 1e-6);
  EXPECT_NEAR(r->at_m.y(), 1.05, 1e-9);
  EXPECT_EQ(r->segment, 0);
  // A second segment through the voxel: clearance negative, found on segment 1.
  r = m.CheckClearance({{0.55, 0.45, 1.05}, {0.55, 1.05, 1.05}, {1.55, 1.05, 1.05}}, 0.05);
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->min_distance_m, 0.0, 1e-6);
  EXPECT_LT(r->clearance_m, 0.0);
  EXPECT_EQ(r->segment, 1);
}

TEST(LocalMap3DTest, WindowMovesKeepVoxelsInWorldCoordinates) {
  LocalMap3D m = Small();
  const Vector3d p(1.05, 1.05, 1.05);
  m.InsertPoints({p});
  // Centre (2, 1, 1) is world voxel (20, 10, 10): origin (20, 10, 10) - (10, 10, 10).
  m.Recenter({2.0, 1.0, 1.0});
  EXPECT_EQ(m.origin_index(), Vector3i(10, 0, 0));
  EXPECT_TRUE(m.IsOccupied(p));
  EXPECT_EQ(m.OccupiedCount(), 1);
  EXPECT_FALSE(m.distance_field_valid());
  m.UpdateDistanceField();
  EXPECT_NEAR(m.VoxelDistance({13, 10, 10}), 0.3, 1e-6);  // still measured from world voxel 10
  EXPECT_NEAR(m.Distance({1.35, 1.05, 1.05}), 0.3, 1e-6);
  // Far away: the voxel leaves the window and is forgotten.
  m.Recenter({4.0, 1.0, 1.0});
  EXPECT_EQ(m.origin_index(), Vector3i(30, 0, 0));
  EXPECT_EQ(m.OccupiedCount(), 0);
  m.Recenter({1.0, 1.0, 1.0});
  EXPECT_EQ(m.origin_index(), Vector3i(0, 0, 0));
  EXPECT_FALSE(m.IsOccupied(p));
  // Negative coordinates floor downwards: -0.05 m is world voxel -1.
  m.Recenter({-0.05, 1.0, 1.0});
  EXPECT_EQ(m.origin_index(), Vector3i(-11, 0, 0));
  m.InsertPoints({Vector3d(-0.05, 0.05, 0.05)});
  EXPECT_TRUE(m.IsOccupied({-0.01, 0.01, 0.01}));
  EXPECT_FALSE(m.IsOccupied({0.01, 0.01, 0.01}));
}

// The capped field is bit-identical to min(cap, sqrt(D) * res) with D the exact squared voxel
// distance (what the uncut three-pass transform stores), also with empty z-slices and rows, after
// the window moved with voxels carried over, and after Clear + Recenter.
TEST(LocalMap3DTest, WorldToVoxelFloorsExactly) {
  LocalMap3D m = Small();
  EXPECT_EQ(m.WorldToVoxel({0.0, -0.0, 1e-300}), Vector3i(0, 0, 0));
  EXPECT_EQ(m.WorldToVoxel({-1e-300, -0.1, -0.25}), Vector3i(-1, -1, -3));  // -0.1 / 0.1 = -1
  EXPECT_EQ(m.WorldToVoxel({0.3, 2.0, -2.0}), Vector3i(2, 20, -20));  // 0.3 / 0.1 = 2.9999..
  EXPECT_EQ(m.WorldToVoxel({1e20, -1e20, 123456.78}), Vector3i(1000000000, -1000000000, 1234567));
  EXPECT_EQ(m.WorldToVoxel({-1e14 - 0.05, 1e14 + 0.05, 0.0}).head<2>(),
            Eigen::Vector2i(-1000000000, 1000000000));
}

// Dense random fills (many parabolas popped from the envelopes), several caps: bit-identical to
// min(cap, sqrt(D) * res) with D the exact squared voxel distance.
TEST(LocalMap3DTest, DenseRandomFieldsAreExact) {
  for (const double cap : {0.25, 0.7, 50.0}) {
    for (int seed = 1; seed <= 4; ++seed) {
      LocalMap3DOptions o;
      o.size_xy = 20;
      o.size_z = 6;
      o.max_distance_m = cap;
      auto made = LocalMap3D::Create(o);
      ASSERT_TRUE(made.ok());
      LocalMap3D& m = *made;
      m.Recenter({-0.45, 0.3, 0.0});
      core::Rng rng(static_cast<std::uint64_t>(seed));
      std::vector<Vector3i> occ;
      std::vector<Vector3d> pts;
      const Vector3i o0 = m.origin_index();
      for (int k = 0; k < 25 * seed; ++k) {
        const Vector3i v = o0 + Vector3i(static_cast<int>(rng.UniformInt(0, 19)),
                                         static_cast<int>(rng.UniformInt(0, 19)),
                                         static_cast<int>(rng.UniformInt(0, 5)));
        occ.push_back(v);
        pts.push_back(m.VoxelCenter(v));
      }
      m.InsertPoints(pts);
      m.UpdateDistanceField();
      for (int z = 0; z < 6; ++z) {
        for (int y = 0; y < 20; ++y) {
          for (int x = 0; x < 20; ++x) {
            const Vector3i v = o0 + Vector3i(x, y, z);
            long long best = -1;
            for (const Vector3i& c : occ) {
              const long long d2 = (v - c).cast<long long>().squaredNorm();
              if (best < 0 || d2 < best) best = d2;
            }
            const float want =
                static_cast<float>(std::min(cap, std::sqrt(static_cast<double>(best)) * 0.1));
            ASSERT_EQ(static_cast<float>(m.VoxelDistance(v)), want)
                << "cap " << cap << " seed " << seed << " at " << v.transpose();
          }
        }
      }
    }
  }
}

TEST(LocalMap3DTest, CappedFieldIsExactWithEmptySlicesAndMoves) {
  LocalMap3DOptions o;
  o.size_xy = 16;
  o.size_z = 9;
  o.max_distance_m = 0.35;  // cap of 3.5 voxels: most of the window is capped
  auto made = LocalMap3D::Create(o);
  ASSERT_TRUE(made.ok());
  LocalMap3D& m = *made;
  // Voxels that left the window are forgotten: `occ` keeps only those still in it.
  auto check = [&](std::vector<Vector3i>& occ) {
    occ.erase(std::remove_if(occ.begin(), occ.end(),
                             [&](const Vector3i& c) { return !m.InWindow(c); }),
              occ.end());
    m.UpdateDistanceField();
    const Vector3i o0 = m.origin_index();
    for (int z = 0; z < 9; ++z) {
      for (int y = 0; y < 16; ++y) {
        for (int x = 0; x < 16; ++x) {
          const Vector3i v = o0 + Vector3i(x, y, z);
          long long best = -1;
          for (const Vector3i& c : occ) {
            const long long d2 = (v - c).cast<long long>().squaredNorm();
            if (best < 0 || d2 < best) best = d2;
          }
          const float want = static_cast<float>(
              best < 0 ? 0.35 : std::min(0.35, std::sqrt(static_cast<double>(best)) * 0.1));
          ASSERT_EQ(static_cast<float>(m.VoxelDistance(v)), want) << v.transpose();
        }
      }
    }
  };
  std::vector<Vector3i> occ;
  check(occ);  // empty map: capped everywhere
  core::Rng rng(11);
  std::vector<Vector3d> pts;
  for (int k = 0; k < 12; ++k) {
    // z only in local layers 3..5: layers 0-2 and 6-8 hold no voxel.
    const Vector3i v = m.origin_index() + Vector3i(static_cast<int>(rng.UniformInt(0, 15)),
                                                   static_cast<int>(rng.UniformInt(0, 15)),
                                                   static_cast<int>(rng.UniformInt(3, 5)));
    occ.push_back(v);
    pts.push_back(m.VoxelCenter(v));
  }
  ASSERT_EQ(m.InsertPoints(pts), 12);
  check(occ);
  m.Recenter({0.93, 0.42, 0.75});  // shift by (1, -4, 3) voxels: some voxels leave
  EXPECT_EQ(m.origin_index(), Vector3i(1, -4, 3));
  check(occ);
  const std::size_t before = occ.size();
  m.Recenter({-0.6, 0.8, 0.2});  // shift in x, y and z at once
  check(occ);
  EXPECT_GT(occ.size(), 0u);
  EXPECT_LT(occ.size(), before);
  EXPECT_EQ(m.OccupiedCount(), static_cast<int>(occ.size()));
  m.Clear();
  m.Recenter({5.0, 5.0, 5.0});
  EXPECT_EQ(m.OccupiedCount(), 0);
  occ.clear();
  check(occ);
  m.InsertPoints({Vector3d(5.01, 5.01, 5.01)});
  occ = {m.WorldToVoxel(Vector3d(5.01, 5.01, 5.01))};
  check(occ);
}

// The field is computed lazily per z-slice: queries that read a few slices (in any order, before
// or after other slices were computed, across updates) see exactly the values of the whole field.
TEST(LocalMap3DTest, LazySlicesGiveTheWholeField) {
  LocalMap3DOptions o;
  o.size_xy = 18;
  o.size_z = 10;
  o.max_distance_m = 0.6;
  auto a = LocalMap3D::Create(o);
  auto b = LocalMap3D::Create(o);
  ASSERT_TRUE(a.ok() && b.ok());
  core::Rng rng(21);
  for (int round = 0; round < 3; ++round) {
    std::vector<Vector3d> pts;
    for (int k = 0; k < 40; ++k) {
      pts.emplace_back(rng.Uniform(0.0, 1.8), rng.Uniform(0.0, 1.8), rng.Uniform(0.2, 0.8));
    }
    for (LocalMap3D* m : {&*a, &*b}) {
      m->Clear();
      m->InsertPoints(pts);
      m->UpdateDistanceField();
    }
    // a: every slice first (through VoxelDistance), as the eager field was.
    std::vector<float> whole;
    for (int z = 0; z < o.size_z; ++z) {
      for (int y = 0; y < o.size_xy; ++y) {
        for (int x = 0; x < o.size_xy; ++x) {
          whole.push_back(static_cast<float>(a->VoxelDistance(Vector3i(x, y, z))));
        }
      }
    }
    // b: interpolated queries first, at heights that read two or three slices only.
    for (int k = 0; k < 200; ++k) {
      const Vector3d p(rng.Uniform(-0.1, 1.9), rng.Uniform(-0.1, 1.9),
                       0.45 + 0.1 * round + rng.Uniform(0.0, 0.08));
      Vector3d ga, gb;
      const double da = a->Distance(p, &ga);
      const double db = b->Distance(p, &gb);
      ASSERT_EQ(da, db) << "round " << round << " at " << p.transpose();
      ASSERT_EQ(ga, gb) << "round " << round << " at " << p.transpose();
    }
    std::size_t i = 0;
    for (int z = 0; z < o.size_z; ++z) {
      for (int y = 0; y < o.size_xy; ++y) {
        for (int x = 0; x < o.size_xy; ++x) {
          ASSERT_EQ(static_cast<float>(b->VoxelDistance(Vector3i(x, y, z))), whole[i++])
              << "round " << round << " at " << x << " " << y << " " << z;
        }
      }
    }
  }
}

}  // namespace
}  // namespace sketchnav::map
