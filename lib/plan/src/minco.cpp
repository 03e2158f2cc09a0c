#include "sketchnav/plan/minco.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "sketchnav/core/internal/option_format.hpp"

namespace sketchnav::plan {
namespace {

// Lower and upper bandwidth of A with the row order below.
constexpr int kBand = 6;
constexpr int kWidth = 2 * kBand + 1;

// Banded storage, row-major: element (i, j), |i - j| <= kBand, at i * kWidth + (j - i + kBand).
inline double& At(std::vector<double>& m, int i, int j) { return m[i * kWidth + (j - i + kBand)]; }
inline double At(const std::vector<double>& m, int i, int j) {
  return m[i * kWidth + (j - i + kBand)];
}

// In-place LU (Doolittle, unit lower triangle, no pivoting) of an n x n band matrix. Without
// pivoting the fill-in stays inside the band.
void FactorBanded(std::vector<double>& m, int n) {
  for (int k = 0; k < n; ++k) {
    const double pivot = At(m, k, k);
    SKETCHNAV_CHECK(pivot != 0.0);
    const int i_end = std::min(k + kBand, n - 1);
    for (int i = k + 1; i <= i_end; ++i) At(m, i, k) /= pivot;
    const int j_end = std::min(k + kBand, n - 1);
    for (int j = k + 1; j <= j_end; ++j) {
      const double akj = At(m, k, j);
      if (akj == 0.0) continue;
      for (int i = k + 1; i <= i_end; ++i) At(m, i, j) -= At(m, i, k) * akj;
    }
  }
}

// Solves (LU) x = b in place, b with 3 columns.
void SolveBanded(const std::vector<double>& m, int n, Eigen::MatrixX3d& b) {
  for (int i = 0; i < n; ++i) {
    for (int j = std::max(0, i - kBand); j < i; ++j) b.row(i) -= At(m, i, j) * b.row(j);
  }
  for (int i = n - 1; i >= 0; --i) {
    for (int j = i + 1; j <= std::min(i + kBand, n - 1); ++j) b.row(i) -= At(m, i, j) * b.row(j);
    b.row(i) /= At(m, i, i);
  }
}

// Solves (LU)^T x = b = U^T L^T x in place: forward with U^T, then backward with L^T.
void SolveBandedTransposed(const std::vector<double>& m, int n, Eigen::MatrixX3d& b) {
  for (int i = 0; i < n; ++i) {
    for (int j = std::max(0, i - kBand); j < i; ++j) b.row(i) -= At(m, j, i) * b.row(j);
    b.row(i) /= At(m, i, i);
  }
  for (int i = n - 1; i >= 0; --i) {
    for (int j = i + 1; j <= std::min(i + kBand, n - 1); ++j) b.row(i) -= At(m, j, i) * b.row(j);
  }
}

bool AllFinite(const BoundaryState& s) {
  return s.p_m.allFinite() && s.v_mps.allFinite() && s.a_mps2.allFinite();
}

}  // namespace

core::Result<MincoS3> MincoS3::Create(const BoundaryState& head, const BoundaryState& tail,
                                      const Eigen::Matrix3Xd& points,
                                      const Eigen::VectorXd& durations) {
  const int m = static_cast<int>(durations.size());
  if (m < 1) return core::BadInput("durations: must have at least one piece");
  if (points.cols() != m - 1) {
    return core::BadInput("points: " + std::to_string(points.cols()) + " columns; must be " +
                          std::to_string(m - 1) + " (one fewer than the " + std::to_string(m) +
                          " durations)");
  }
  for (int i = 0; i < m; ++i) {
    if (!(durations[i] > 0.0) || !std::isfinite(durations[i])) {
      return core::BadInput("durations[" + std::to_string(i) + "] = " +
                            core::internal::Num(durations[i]) + ": must be > 0 and finite");
    }
  }
  if (!points.allFinite()) return core::BadInput("points: must be finite");
  if (!AllFinite(head)) return core::BadInput("head state: must be finite");
  if (!AllFinite(tail)) return core::BadInput("tail state: must be finite");

  MincoS3 traj;
  traj.head_ = head;
  traj.tail_ = tail;
  traj.points_ = points;
  traj.durations_ = durations;
  const int n = 6 * m;
  std::vector<double>& a = traj.lu_;
  a.assign(static_cast<std::size_t>(n) * kWidth, 0.0);
  Eigen::MatrixX3d b = Eigen::MatrixX3d::Zero(n, 3);
  // Head: p(0), v(0), a(0) of piece 0.
  At(a, 0, 0) = 1.0;
  At(a, 1, 1) = 1.0;
  At(a, 2, 2) = 2.0;
  b.row(0) = head.p_m.transpose();
  b.row(1) = head.v_mps.transpose();
  b.row(2) = head.a_mps2.transpose();
  for (int i = 0; i + 1 < m; ++i) {
    const double t1 = durations[i], t2 = t1 * t1, t3 = t2 * t1, t4 = t3 * t1, t5 = t4 * t1;
    const int r = 6 * i;
    // Jerk and snap continuity (first, so that the pivots 6 and 24 sit on the diagonal).
    At(a, r + 3, r + 3) = 6.0;
    At(a, r + 3, r + 4) = 24.0 * t1;
    At(a, r + 3, r + 5) = 60.0 * t2;
    At(a, r + 3, r + 9) = -6.0;
    At(a, r + 4, r + 4) = 24.0;
    At(a, r + 4, r + 5) = 120.0 * t1;
    At(a, r + 4, r + 10) = -24.0;
    // Position = q_i.
    const double pw[6] = {1.0, t1, t2, t3, t4, t5};
    for (int k = 0; k < 6; ++k) At(a, r + 5, r + k) = pw[k];
    b.row(r + 5) = points.col(i).transpose();
    // Position, velocity and acceleration continuity.
    for (int k = 0; k < 6; ++k) At(a, r + 6, r + k) = pw[k];
    At(a, r + 6, r + 6) = -1.0;
    At(a, r + 7, r + 1) = 1.0;
    At(a, r + 7, r + 2) = 2.0 * t1;
    At(a, r + 7, r + 3) = 3.0 * t2;
    At(a, r + 7, r + 4) = 4.0 * t3;
    At(a, r + 7, r + 5) = 5.0 * t4;
    At(a, r + 7, r + 7) = -1.0;
    At(a, r + 8, r + 2) = 2.0;
    At(a, r + 8, r + 3) = 6.0 * t1;
    At(a, r + 8, r + 4) = 12.0 * t2;
    At(a, r + 8, r + 5) = 20.0 * t3;
    At(a, r + 8, r + 8) = -2.0;
  }
  {
    const double t1 = durations[m - 1], t2 = t1 * t1, t3 = t2 * t1, t4 = t3 * t1, t5 = t4 * t1;
    const int r = 6 * (m - 1);
    const double pw[6] = {1.0, t1, t2, t3, t4, t5};
    for (int k = 0; k < 6; ++k) At(a, n - 3, r + k) = pw[k];
    At(a, n - 2, r + 1) = 1.0;
    At(a, n - 2, r + 2) = 2.0 * t1;
    At(a, n - 2, r + 3) = 3.0 * t2;
    At(a, n - 2, r + 4) = 4.0 * t3;
    At(a, n - 2, r + 5) = 5.0 * t4;
    At(a, n - 1, r + 2) = 2.0;
    At(a, n - 1, r + 3) = 6.0 * t1;
    At(a, n - 1, r + 4) = 12.0 * t2;
    At(a, n - 1, r + 5) = 20.0 * t3;
    b.row(n - 3) = tail.p_m.transpose();
    b.row(n - 2) = tail.v_mps.transpose();
    b.row(n - 1) = tail.a_mps2.transpose();
  }
  FactorBanded(a, n);
  SolveBanded(a, n, b);
  traj.coefficients_ = std::move(b);
  return traj;
}

core::Vec3 MincoS3::EvaluatePiece(int piece, double t_s, int derivative) const {
  SKETCHNAV_CHECK(piece >= 0 && piece < num_pieces());
  SKETCHNAV_CHECK(derivative >= 0 && derivative <= 5);
  core::Vec3 out = core::Vec3::Zero();
  // Horner on sum_{k >= d} k! / (k - d)! c_k t^(k - d).
  for (int k = 5; k >= derivative; --k) {
    double factor = 1.0;
    for (int j = 0; j < derivative; ++j) factor *= (k - j);
    out = out * t_s + factor * coefficients_.row(6 * piece + k).transpose();
  }
  return out;
}

core::Vec3 MincoS3::Evaluate(double t_s, int derivative) const {
  const int m = num_pieces();
  SKETCHNAV_CHECK(m > 0);
  double t = std::clamp(t_s, 0.0, total_duration());
  int i = 0;
  while (i + 1 < m && t >= durations_[i]) {
    t -= durations_[i];
    ++i;
  }
  return EvaluatePiece(i, std::min(t, durations_[i]), derivative);
}

double MincoS3::JerkEnergy() const {
  // docs/method.md sec. 6, J_smooth: integral of (6 c3 + 24 c4 t + 60 c5 t^2)^2 over each piece.
  double j = 0.0;
  for (int i = 0; i < num_pieces(); ++i) {
    const double t1 = durations_[i], t2 = t1 * t1, t3 = t2 * t1, t4 = t3 * t1, t5 = t4 * t1;
    const Eigen::RowVector3d c3 = coefficients_.row(6 * i + 3);
    const Eigen::RowVector3d c4 = coefficients_.row(6 * i + 4);
    const Eigen::RowVector3d c5 = coefficients_.row(6 * i + 5);
    j += 36.0 * c3.squaredNorm() * t1 + 144.0 * c3.dot(c4) * t2 +
         (192.0 * c4.squaredNorm() + 240.0 * c3.dot(c5)) * t3 + 720.0 * c4.dot(c5) * t4 +
         720.0 * c5.squaredNorm() * t5;
  }
  return j;
}

CoefficientGradient MincoS3::JerkEnergyPartials() const {
  const int m = num_pieces();
  CoefficientGradient g;
  g.coefficients = Eigen::MatrixX3d::Zero(6 * m, 3);
  g.durations = Eigen::VectorXd::Zero(m);
  for (int i = 0; i < m; ++i) {
    const double t1 = durations_[i], t2 = t1 * t1, t3 = t2 * t1, t4 = t3 * t1, t5 = t4 * t1;
    const Eigen::RowVector3d c3 = coefficients_.row(6 * i + 3);
    const Eigen::RowVector3d c4 = coefficients_.row(6 * i + 4);
    const Eigen::RowVector3d c5 = coefficients_.row(6 * i + 5);
    g.coefficients.row(6 * i + 3) = 72.0 * c3 * t1 + 144.0 * c4 * t2 + 240.0 * c5 * t3;
    g.coefficients.row(6 * i + 4) = 144.0 * c3 * t2 + 384.0 * c4 * t3 + 720.0 * c5 * t4;
    g.coefficients.row(6 * i + 5) = 240.0 * c3 * t3 + 720.0 * c4 * t4 + 1440.0 * c5 * t5;
    // The integrand at t = T.
    g.durations[i] = (6.0 * c3 + 24.0 * c4 * t1 + 60.0 * c5 * t2).squaredNorm();
  }
  return g;
}

ParameterGradient MincoS3::Propagate(const CoefficientGradient& partials) const {
  const int m = num_pieces();
  const int n = 6 * m;
  SKETCHNAV_CHECK(partials.coefficients.rows() == n);
  SKETCHNAV_CHECK(partials.durations.size() == m);
  Eigen::MatrixX3d adj = partials.coefficients;
  SolveBandedTransposed(lu_, n, adj);  // G = A^-T dK/dc
  ParameterGradient out;
  out.points.resize(3, m - 1);
  out.durations = partials.durations;
  for (int i = 0; i < m; ++i) {
    const core::Vec3 vel = EvaluatePiece(i, durations_[i], 1);
    const core::Vec3 acc = EvaluatePiece(i, durations_[i], 2);
    const core::Vec3 jerk = EvaluatePiece(i, durations_[i], 3);
    const int r = 6 * i;
    if (i + 1 < m) {
      out.points.col(i) = adj.row(r + 5).transpose();
      // dA/dT_i c on the joint rows: each row's entries differentiate to the next derivative.
      const core::Vec3 snap = EvaluatePiece(i, durations_[i], 4);
      const core::Vec3 crackle = EvaluatePiece(i, durations_[i], 5);
      out.durations[i] -= adj.row(r + 3).dot(snap) + adj.row(r + 4).dot(crackle) +
                          (adj.row(r + 5) + adj.row(r + 6)).dot(vel) + adj.row(r + 7).dot(acc) +
                          adj.row(r + 8).dot(jerk);
    } else {
      out.durations[i] -=
          adj.row(n - 3).dot(vel) + adj.row(n - 2).dot(acc) + adj.row(n - 1).dot(jerk);
    }
  }
  for (int k = 0; k < 3; ++k) {
    out.head.col(k) = adj.row(k).transpose();
    out.tail.col(k) = adj.row(n - 3 + k).transpose();
  }
  return out;
}

double DurationFromTau(double tau) {
  if (tau > 0.0) return (0.5 * tau + 1.0) * tau + 1.0;
  return 2.0 / ((tau - 2.0) * tau + 2.0);
}

double DurationFromTauDerivative(double tau) {
  if (tau > 0.0) return tau + 1.0;
  const double den = (tau - 2.0) * tau + 2.0;
  return 4.0 * (1.0 - tau) / (den * den);
}

double TauFromDuration(double duration_s) {
  SKETCHNAV_CHECK(duration_s > 0.0);
  if (duration_s > 1.0) return std::sqrt(2.0 * duration_s - 1.0) - 1.0;
  return 1.0 - std::sqrt(2.0 / duration_s - 1.0);
}

}  // namespace sketchnav::plan
