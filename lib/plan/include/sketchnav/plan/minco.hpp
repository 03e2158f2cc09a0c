#pragma once
/// @file
/// MINCO minimum-jerk trajectories (s = 3; Wang et al., "Geometrically constrained trajectory
/// optimization for multicopters", IEEE T-RO 2022), docs/method.md sec. 6.
///
/// A trajectory of M pieces in 3D, piece i a quintic p_i(t) = sum_k c_{i,k} t^k for t in
/// [0, T_i]. Given the head state (p, v, a) at t = 0, the tail state at the end, the intermediate
/// points q_1..q_{M-1} (passed at the joints) and the durations T_1..T_M, the minimum-jerk
/// trajectory is the unique one with p, v, a, jerk and snap continuous at the joints (C^4, 2s - 2
/// = 4): a 6M x 6M banded linear system A(T) c = b(q, head, tail), lower and upper bandwidth 6,
/// solved in O(M) by an LU factorisation without pivoting (every pivot is a non-zero multiple of
/// a power of T). The same factors give the adjoint solve A^T G = dK/dc that maps the gradient
/// of any cost K(c, T) to the points and durations (`Propagate`).
///
/// Coefficients are stored as a 6M x 3 matrix, row 6i + k holding c_{i,k} (x, y, z). Units:
/// metres and seconds. Everything here is deterministic.

#include <Eigen/Core>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"

namespace sketchnav::plan {

/// Position, velocity and acceleration at one end of a trajectory.
struct BoundaryState {
  core::Vec3 p_m = core::Vec3::Zero();
  core::Vec3 v_mps = core::Vec3::Zero();
  core::Vec3 a_mps2 = core::Vec3::Zero();
};

/// The gradient of a cost with respect to the coefficients and durations (partial derivatives:
/// the other argument held fixed).
struct CoefficientGradient {
  /// dK/dc, 6M x 3, laid out like MincoS3::coefficients().
  Eigen::MatrixX3d coefficients;
  /// dK/dT, M.
  Eigen::VectorXd durations;
};

/// The total gradient of a cost with respect to the trajectory's parameters.
struct ParameterGradient {
  /// dK/dq, 3 x (M - 1): column j for intermediate point j.
  Eigen::Matrix3Xd points;
  /// dK/dT, M.
  Eigen::VectorXd durations;
  /// dK/d(head p, v, a): columns p, v, a.
  Eigen::Matrix3d head;
  /// dK/d(tail p, v, a): columns p, v, a.
  Eigen::Matrix3d tail;
};

/// A solved minimum-jerk trajectory. Cheap to copy (O(M) storage).
class MincoS3 {
 public:
  /// An empty trajectory (0 pieces): a placeholder to assign to; evaluating it is a bug.
  MincoS3() = default;

  /// Builds and solves the system. BadInput when durations is empty, points does not have
  /// durations.size() - 1 columns, a duration is not > 0 and finite, or an input is not finite.
  static core::Result<MincoS3> Create(const BoundaryState& head, const BoundaryState& tail,
                                      const Eigen::Matrix3Xd& points,
                                      const Eigen::VectorXd& durations);

  int num_pieces() const { return static_cast<int>(durations_.size()); }
  /// 6M x 3; row 6i + k is c_{i,k}.
  const Eigen::MatrixX3d& coefficients() const { return coefficients_; }
  const Eigen::VectorXd& durations() const { return durations_; }
  /// Sum of the durations, seconds.
  double total_duration() const { return durations_.sum(); }

  /// The `derivative`-th time derivative (0 position .. 5) at global time t_s, clamped to
  /// [0, total_duration()]. At a joint the later piece is used. Precondition: 0 <= derivative
  /// <= 5 (checked).
  core::Vec3 Evaluate(double t_s, int derivative = 0) const;
  /// The `derivative`-th derivative of piece `piece` at its local time t_s (not clamped).
  core::Vec3 EvaluatePiece(int piece, double t_s, int derivative) const;

  /// J_smooth = sum_i integral_0^{T_i} |p_i'''(t)|^2 dt (docs/method.md sec. 6), m^2 / s^5.
  double JerkEnergy() const;
  /// Partial derivatives of JerkEnergy with respect to coefficients and durations.
  CoefficientGradient JerkEnergyPartials() const;

  /// Maps the partials (dK/dc, dK/dT) of a cost K(c, T) to its total gradient with respect to
  /// the points, durations and boundary states, through c = A(T)^-1 b(q, head, tail):
  ///   G = A^-T dK/dc;  dK/dq_j = G_(row of q_j);  dK/dT_i = dK/dT_i - sum_r G_r . (dA/dT_i c)_r.
  /// One banded solve, O(M). Precondition: sizes 6M x 3 and M (checked).
  ParameterGradient Propagate(const CoefficientGradient& partials) const;

 private:
  BoundaryState head_;
  BoundaryState tail_;
  Eigen::Matrix3Xd points_;
  Eigen::VectorXd durations_;
  Eigen::MatrixX3d coefficients_;
  std::vector<double> lu_;  // banded LU factors of A, (2 * kBand + 1) x 6M, see minco.cpp
};

/// GCOPTER's change of variables keeping durations positive, C^2 at tau = 0:
/// T = 0.5 tau^2 + tau + 1 for tau > 0, T = 2 / (tau^2 - 2 tau + 2) otherwise. T in (0, inf).
double DurationFromTau(double tau);
/// dT/dtau of DurationFromTau: tau + 1 for tau > 0, 4 (1 - tau) / (tau^2 - 2 tau + 2)^2 otherwise.
double DurationFromTauDerivative(double tau);
/// Inverse of DurationFromTau. Precondition: duration_s > 0 (checked).
double TauFromDuration(double duration_s);

}  // namespace sketchnav::plan
