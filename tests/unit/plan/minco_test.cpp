#include "sketchnav/plan/minco.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "sketchnav/core/rng.hpp"

namespace sketchnav::plan {
namespace {

using core::Vec3;

Vec3 RandomVec(core::Rng& rng, double scale) {
  return Vec3(rng.Uniform(-scale, scale), rng.Uniform(-scale, scale), rng.Uniform(-scale, scale));
}

struct Instance {
  BoundaryState head, tail;
  Eigen::Matrix3Xd points;
  Eigen::VectorXd durations;
};

Instance RandomInstance(core::Rng& rng, int m) {
  Instance in;
  in.head = {RandomVec(rng, 2.0), RandomVec(rng, 1.0), RandomVec(rng, 1.0)};
  in.tail = {RandomVec(rng, 2.0), RandomVec(rng, 1.0), RandomVec(rng, 1.0)};
  in.points.resize(3, m - 1);
  for (int j = 0; j < m - 1; ++j) in.points.col(j) = RandomVec(rng, 3.0);
  in.durations.resize(m);
  for (int i = 0; i < m; ++i) in.durations[i] = rng.Uniform(0.3, 2.0);
  return in;
}

MincoS3 Solve(const Instance& in) {
  auto t = MincoS3::Create(in.head, in.tail, in.points, in.durations);
  SKETCHNAV_CHECK(t.ok());
  return *t;
}

// Vector-wise relative error, the measure of the "<= 1e-6" gradient checks.
double RelativeError(const Eigen::VectorXd& analytic, const Eigen::VectorXd& numeric) {
  return (analytic - numeric).norm() / std::max(numeric.norm(), 1e-12);
}

// Central differences of f over the points and durations of `in`, flattened (points first).
Eigen::VectorXd NumericGradient(const Instance& in,
                                const std::function<double(const MincoS3&)>& f) {
  const int m = static_cast<int>(in.durations.size());
  Eigen::VectorXd g(3 * (m - 1) + m);
  int k = 0;
  for (int j = 0; j < m - 1; ++j) {
    for (int d = 0; d < 3; ++d) {
      const double h = 1e-6 * std::max(1.0, std::abs(in.points(d, j)));
      Instance a = in, b = in;
      a.points(d, j) += h;
      b.points(d, j) -= h;
      g[k++] = (f(Solve(a)) - f(Solve(b))) / (2 * h);
    }
  }
  for (int i = 0; i < m; ++i) {
    const double h = 1e-6 * in.durations[i];
    Instance a = in, b = in;
    a.durations[i] += h;
    b.durations[i] -= h;
    g[k++] = (f(Solve(a)) - f(Solve(b))) / (2 * h);
  }
  return g;
}

Eigen::VectorXd Flatten(const ParameterGradient& g) {
  const int m = static_cast<int>(g.durations.size());
  Eigen::VectorXd v(3 * (m - 1) + m);
  int k = 0;
  for (int j = 0; j < m - 1; ++j) {
    for (int d = 0; d < 3; ++d) v[k++] = g.points(d, j);
  }
  for (int i = 0; i < m; ++i) v[k++] = g.durations[i];
  return v;
}

// A test cost that depends on both c and T: K = sum_i |p_i(alpha T_i)|^2.
constexpr double kAlpha = 0.3;
double SampleCost(const MincoS3& t) {
  double k = 0.0;
  for (int i = 0; i < t.num_pieces(); ++i) {
    k += t.EvaluatePiece(i, kAlpha * t.durations()[i], 0).squaredNorm();
  }
  return k;
}
CoefficientGradient SampleCostPartials(const MincoS3& t) {
  const int m = t.num_pieces();
  CoefficientGradient g{Eigen::MatrixX3d::Zero(6 * m, 3), Eigen::VectorXd::Zero(m)};
  for (int i = 0; i < m; ++i) {
    const double s = kAlpha * t.durations()[i];
    const Vec3 p = t.EvaluatePiece(i, s, 0);
    double pw = 1.0;
    for (int k = 0; k < 6; ++k, pw *= s) g.coefficients.row(6 * i + k) = 2.0 * pw * p.transpose();
    g.durations[i] = 2.0 * p.dot(t.EvaluatePiece(i, s, 1)) * kAlpha;
  }
  return g;
}

TEST(MincoTest, RefusesBadInput) {
  BoundaryState s;
  EXPECT_EQ(MincoS3::Create(s, s, Eigen::Matrix3Xd(3, 0), Eigen::VectorXd()).status().message(),
            "durations: must have at least one piece");
  EXPECT_EQ(MincoS3::Create(s, s, Eigen::Matrix3Xd::Zero(3, 2), Eigen::VectorXd::Ones(2))
                .status()
                .message(),
            "points: 2 columns; must be 1 (one fewer than the 2 durations)");
  Eigen::VectorXd t(2);
  t << 1.0, -0.5;
  EXPECT_EQ(MincoS3::Create(s, s, Eigen::Matrix3Xd::Zero(3, 1), t).status().message(),
            "durations[1] = -0.5: must be > 0 and finite");
}

TEST(MincoTest, SinglePieceIsTheClosedFormQuintic) {
  core::Rng rng(11, 0);
  for (int trial = 0; trial < 5; ++trial) {
    const Instance in = RandomInstance(rng, 1);
    const MincoS3 t = Solve(in);
    const double T = in.durations[0];
    const Vec3 p0 = in.head.p_m, v0 = in.head.v_mps, a0 = in.head.a_mps2;
    const Vec3 p1 = in.tail.p_m, v1 = in.tail.v_mps, a1 = in.tail.a_mps2;
    // The textbook quintic through (p, v, a) at both ends.
    const Vec3 c3 =
        (20 * (p1 - p0) - (8 * v1 + 12 * v0) * T - (3 * a0 - a1) * T * T) / (2 * T * T * T);
    const Vec3 c4 = (30 * (p0 - p1) + (14 * v1 + 16 * v0) * T + (3 * a0 - 2 * a1) * T * T) /
                    (2 * T * T * T * T);
    const Vec3 c5 =
        (12 * (p1 - p0) - 6 * (v1 + v0) * T - (a0 - a1) * T * T) / (2 * T * T * T * T * T);
    const Vec3 expected[6] = {p0, v0, 0.5 * a0, c3, c4, c5};
    for (int k = 0; k < 6; ++k) {
      EXPECT_LT((t.coefficients().row(k).transpose() - expected[k]).norm(),
                1e-9 * (1.0 + expected[k].norm()))
          << "trial " << trial << " k " << k;
    }
  }
}

TEST(MincoTest, RestToRestEnergyIsHandComputed) {
  // Rest to rest over D = 2 m in T = 2 s: c3 = 10 D/T^3, c4 = -15 D/T^4, c5 = 6 D/T^5, and
  // J = 720 D^2 / T^5 = 90 m^2/s^5.
  BoundaryState head, tail;
  tail.p_m = Vec3(2.0, 0.0, 0.0);
  auto t = MincoS3::Create(head, tail, Eigen::Matrix3Xd(3, 0), Eigen::VectorXd::Constant(1, 2.0));
  ASSERT_TRUE(t.ok());
  EXPECT_NEAR(t->JerkEnergy(), 90.0, 1e-9);
  EXPECT_NEAR(t->Evaluate(1.0).x(), 1.0, 1e-12);  // symmetric: halfway at half time
  EXPECT_NEAR(t->Evaluate(1.0, 1).x(), 15.0 * 2.0 / (8.0 * 2.0), 1e-12);  // peak 15 D / (8 T)
}

TEST(MincoTest, PassesThroughPointsWithContinuousDerivativesUpToSnap) {
  core::Rng rng(12, 0);
  for (int m : {2, 3, 7, 20}) {
    const Instance in = RandomInstance(rng, m);
    const MincoS3 t = Solve(in);
    EXPECT_LT((t.Evaluate(0.0, 0) - in.head.p_m).norm(), 1e-9);
    EXPECT_LT((t.Evaluate(0.0, 1) - in.head.v_mps).norm(), 1e-9);
    EXPECT_LT((t.Evaluate(0.0, 2) - in.head.a_mps2).norm(), 1e-9);
    const double end = t.total_duration();
    EXPECT_LT((t.Evaluate(end, 0) - in.tail.p_m).norm(), 1e-8);
    EXPECT_LT((t.Evaluate(end, 1) - in.tail.v_mps).norm(), 1e-8);
    EXPECT_LT((t.Evaluate(end, 2) - in.tail.a_mps2).norm(), 1e-8);
    for (int i = 0; i + 1 < m; ++i) {
      const double T = in.durations[i];
      EXPECT_LT((t.EvaluatePiece(i, T, 0) - in.points.col(i)).norm(), 1e-8) << "m " << m;
      // Minimum jerk (s = 3) is C^(2s-2) = C^4 at the joints.
      for (int d = 0; d <= 4; ++d) {
        const Vec3 left = t.EvaluatePiece(i, T, d);
        const Vec3 right = t.EvaluatePiece(i + 1, 0.0, d);
        EXPECT_LT((left - right).norm(), 1e-7 * (1.0 + left.norm()))
            << "m " << m << " joint " << i << " derivative " << d;
      }
    }
  }
}

TEST(MincoTest, JerkEnergyPartialsMatchFiniteDifferences) {
  core::Rng rng(13, 0);
  const Instance in = RandomInstance(rng, 4);
  const MincoS3 t = Solve(in);
  const CoefficientGradient g = t.JerkEnergyPartials();
  // Only the duration partial can be checked without re-solving: perturb T with c fixed by
  // integrating the same coefficients over a longer interval (closed form in JerkEnergy).
  for (int i = 0; i < 4; ++i) {
    const double T = in.durations[i], h = 1e-6 * T;
    auto energy_piece = [&](double dur) {
      const Eigen::RowVector3d c3 = t.coefficients().row(6 * i + 3);
      const Eigen::RowVector3d c4 = t.coefficients().row(6 * i + 4);
      const Eigen::RowVector3d c5 = t.coefficients().row(6 * i + 5);
      return 36 * c3.squaredNorm() * dur + 144 * c3.dot(c4) * std::pow(dur, 2) +
             (192 * c4.squaredNorm() + 240 * c3.dot(c5)) * std::pow(dur, 3) +
             720 * c4.dot(c5) * std::pow(dur, 4) + 720 * c5.squaredNorm() * std::pow(dur, 5);
    };
    const double fd = (energy_piece(T + h) - energy_piece(T - h)) / (2 * h);
    EXPECT_NEAR(g.durations[i], fd, 1e-6 * std::abs(fd));
  }
}

TEST(MincoTest, JerkEnergyGradientMatchesFiniteDifferences) {
  core::Rng rng(14, 0);
  for (int trial = 0; trial < 10; ++trial) {
    const int m = static_cast<int>(rng.UniformInt(1, 8));
    const Instance in = RandomInstance(rng, m);
    const MincoS3 t = Solve(in);
    const Eigen::VectorXd analytic = Flatten(t.Propagate(t.JerkEnergyPartials()));
    const Eigen::VectorXd numeric =
        NumericGradient(in, [](const MincoS3& x) { return x.JerkEnergy(); });
    EXPECT_LE(RelativeError(analytic, numeric), 1e-6) << "trial " << trial << " m " << m;
  }
}

TEST(MincoTest, PropagatedGradientOfAnyCostMatchesFiniteDifferences) {
  core::Rng rng(15, 0);
  for (int trial = 0; trial < 10; ++trial) {
    const int m = static_cast<int>(rng.UniformInt(1, 8));
    const Instance in = RandomInstance(rng, m);
    const MincoS3 t = Solve(in);
    const ParameterGradient g = t.Propagate(SampleCostPartials(t));
    const Eigen::VectorXd numeric = NumericGradient(in, SampleCost);
    EXPECT_LE(RelativeError(Flatten(g), numeric), 1e-6) << "trial " << trial << " m " << m;
    // Boundary states: the tail position, by central differences.
    Eigen::Vector3d fd;
    for (int d = 0; d < 3; ++d) {
      Instance a = in, b = in;
      a.tail.p_m[d] += 1e-6;
      b.tail.p_m[d] -= 1e-6;
      fd[d] = (SampleCost(Solve(a)) - SampleCost(Solve(b))) / 2e-6;
    }
    EXPECT_LE((g.tail.col(0) - fd).norm() / std::max(fd.norm(), 1e-12), 1e-6) << trial;
    // And the head velocity.
    for (int d = 0; d < 3; ++d) {
      Instance a = in, b = in;
      a.head.v_mps[d] += 1e-6;
      b.head.v_mps[d] -= 1e-6;
      fd[d] = (SampleCost(Solve(a)) - SampleCost(Solve(b))) / 2e-6;
    }
    EXPECT_LE((g.head.col(1) - fd).norm() / std::max(fd.norm(), 1e-12), 1e-6) << trial;
  }
}

TEST(MincoTest, DurationChangeOfVariables) {
  EXPECT_DOUBLE_EQ(DurationFromTau(0.0), 1.0);
  EXPECT_DOUBLE_EQ(DurationFromTau(2.0), 5.0);   // 0.5*4 + 2 + 1
  EXPECT_DOUBLE_EQ(DurationFromTau(-2.0), 0.2);  // 2 / (4 + 4 + 2)
  EXPECT_DOUBLE_EQ(DurationFromTauDerivative(2.0), 3.0);
  EXPECT_DOUBLE_EQ(DurationFromTauDerivative(-2.0), 0.12);  // 4 * 3 / 100
  EXPECT_GT(DurationFromTau(-1e6), 0.0);
  for (double tau : {-3.0, -0.7, -1e-3, 1e-3, 0.4, 5.0}) {
    const double h = 1e-6;
    const double fd = (DurationFromTau(tau + h) - DurationFromTau(tau - h)) / (2 * h);
    EXPECT_NEAR(DurationFromTauDerivative(tau), fd, 1e-6 * std::abs(fd)) << tau;
    EXPECT_NEAR(TauFromDuration(DurationFromTau(tau)), tau, 1e-9) << tau;
  }
  // C^1 at tau = 0: both branches have slope 1.
  EXPECT_DOUBLE_EQ(DurationFromTauDerivative(0.0), 1.0);
  EXPECT_DOUBLE_EQ(DurationFromTauDerivative(1e-300), 1.0);
}

}  // namespace
}  // namespace sketchnav::plan
