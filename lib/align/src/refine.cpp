// Ceres refinement: point-to-line residuals against the nearest sketch wall, robust loss,
// analytic Jacobians, one thread.

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>

#include "sketchnav/align/stages.hpp"
#include "stages_internal.hpp"

namespace sketchnav::align {
namespace {

// r = n . (s R(yaw) p + t - a): signed distance of the mapped point to the wall's line.
// Parameters: pose = (x, y, yaw), and for sim2 scale = (s).
class PointToLine final : public ceres::CostFunction {
 public:
  PointToLine(const Vec2& p, const Vec2& n, const Vec2& a, bool with_scale)
      : p_(p), n_(n), a_(a), with_scale_(with_scale) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(3);
    if (with_scale_) mutable_parameter_block_sizes()->push_back(1);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* pose = parameters[0];
    const double s = with_scale_ ? parameters[1][0] : 1.0;
    const double c = std::cos(pose[2]);
    const double sn = std::sin(pose[2]);
    const Vec2 rp(c * p_.x() - sn * p_.y(), sn * p_.x() + c * p_.y());
    const Vec2 q = s * rp + Vec2(pose[0], pose[1]);
    residuals[0] = n_.dot(q - a_);
    if (jacobians != nullptr) {
      if (jacobians[0] != nullptr) {
        const Vec2 drp(-rp.y(), rp.x());  // d(R p) / d yaw
        jacobians[0][0] = n_.x();
        jacobians[0][1] = n_.y();
        jacobians[0][2] = s * n_.dot(drp);
      }
      if (with_scale_ && jacobians[1] != nullptr) jacobians[1][0] = n_.dot(rp);
    }
    return true;
  }

 private:
  Vec2 p_, n_, a_;
  bool with_scale_;
};

// r = z_cloud + z - z_plane: a floor / ceiling point against the sketch's floor / ceiling.
class PlaneHeight final : public ceres::SizedCostFunction<1, 1> {
 public:
  PlaneHeight(double z_cloud, double z_plane) : offset_(z_cloud - z_plane) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    residuals[0] = parameters[0][0] + offset_;
    if (jacobians != nullptr && jacobians[0] != nullptr) jacobians[0][0] = 1.0;
    return true;
  }

 private:
  double offset_;
};

// IRLS weight of the robust loss at residual r (what Ceres' loss does to J^T J).
double RobustWeight(double r, const AlignOptions& options) {
  const double d = options.refine_loss_scale_m;
  if (options.refine_loss == RobustLoss::kHuber) return std::abs(r) <= d ? 1.0 : d / std::abs(r);
  return 1.0 / (1.0 + (r / d) * (r / d));
}

std::unique_ptr<ceres::LossFunction> MakeLoss(const AlignOptions& options) {
  if (options.refine_loss == RobustLoss::kHuber) {
    return std::make_unique<ceres::HuberLoss>(options.refine_loss_scale_m);
  }
  return std::make_unique<ceres::CauchyLoss>(options.refine_loss_scale_m);
}

// Rotation and scale changes are judged by what they move a point this far away, metres.
constexpr double kLeverM = 10.0;

struct Association {
  Vec2 p;  // cloud frame
  Vec2 n;  // wall normal, sketch frame
  Vec2 a;  // a point of the wall
};

}  // namespace

RefineResult RefineCeres(const WallModel& model, const PreprocessedCloud& cloud,
                         const core::Pose2& initial, const AlignOptions& options,
                         double initial_scale) {
  RefineResult result;
  const bool with_scale = options.mode == AlignMode::kSim2;
  const bool with_z = options.mode == AlignMode::kXyzYaw;
  // Parameterised about the scan's centroid c (q = s R (p - c) + t'): a scan far from its
  // frame's origin otherwise couples yaw and translation strongly (ill-conditioned steps).
  const std::vector<Vec2> raw = Subsample(cloud.points, options.refine_max_points);
  Vec2 centroid = Vec2::Zero();
  for (const Vec2& p : raw) centroid += p;
  if (!raw.empty()) centroid /= static_cast<double>(raw.size());
  std::vector<Vec2> pts;
  pts.reserve(raw.size());
  for (const Vec2& p : raw) pts.push_back(p - centroid);
  const Vec2 t_centred = initial * centroid;
  double pose[3] = {t_centred.x(), t_centred.y(), initial.yaw_rad};
  double scale =
      with_scale && initial_scale > 0.0 && std::isfinite(initial_scale) ? initial_scale : 1.0;
  double z = 0.0;
  bool z_free = false;
  if (with_z) {
    if (cloud.has_floor) {
      z = model.elevation_m - cloud.floor_z_m;
      z_free = true;
    } else if (cloud.has_ceiling) {
      z = model.elevation_m + model.ceiling_m - cloud.ceiling_z_m;
      z_free = true;
    } else if (cloud.band_floor_z_m.has_value()) {
      z = model.elevation_m - *cloud.band_floor_z_m;  // no plane: held at the assumed offset
    }
  }
  const std::unique_ptr<ceres::LossFunction> loss = MakeLoss(options);
  std::vector<Association> assoc;
  bool usable = true;
  for (int round = 0; round < options.refine_rounds; ++round) {
    const Eigen::Matrix2d sr = scale * Eigen::Rotation2Dd(pose[2]).matrix();
    const Vec2 t(pose[0], pose[1]);
    assoc.clear();
    for (const Vec2& p : pts) {
      const Vec2 q = sr * p + t;
      const int k = model.Nearest(q);
      if (k < 0) continue;
      const graph::WallSegment& s = model.segments[static_cast<std::size_t>(k)];
      if (core::PointSegmentDistance(q, s.a, s.b) > options.refine_gate_m) continue;
      const Vec2 d = (s.b - s.a).normalized();
      assoc.push_back({p, Vec2(-d.y(), d.x()), s.a});
    }
    if (assoc.size() < 3) {
      usable = false;
      break;
    }
    ceres::Problem::Options problem_options;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    for (const Association& as : assoc) {
      auto* cost = new PointToLine(as.p, as.n, as.a, with_scale);
      if (with_scale) {
        problem.AddResidualBlock(cost, loss.get(), pose, &scale);
      } else {
        problem.AddResidualBlock(cost, loss.get(), pose);
      }
    }
    if (with_scale) {
      // Wide bounds only keep the solver finite; leaving [min_scale, max_scale] is judged by
      // Align (Infeasible), not clipped here.
      problem.SetParameterLowerBound(&scale, 0, 0.25 * options.min_scale);
      problem.SetParameterUpperBound(&scale, 0, 4.0 * options.max_scale);
    }
    if (z_free) {
      for (double zc : cloud.floor_z_samples) {
        problem.AddResidualBlock(new PlaneHeight(zc, model.elevation_m), loss.get(), &z);
      }
      for (double zc : cloud.ceiling_z_samples) {
        problem.AddResidualBlock(new PlaneHeight(zc, model.elevation_m + model.ceiling_m),
                                 loss.get(), &z);
      }
    }
    ceres::Solver::Options solver_options;
    solver_options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;  // 3 or 4 parameters
    solver_options.num_threads = 1;
    solver_options.max_num_iterations = options.refine_max_iterations;
    solver_options.logging_type = ceres::SILENT;
    solver_options.minimizer_progress_to_stdout = false;
    solver_options.function_tolerance = 1e-10;
    solver_options.parameter_tolerance = 1e-10;
    const double before[3] = {pose[0], pose[1], pose[2]};
    const double scale_before = scale;
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &problem, &summary);
    result.iterations += static_cast<int>(summary.iterations.size());
    if (!summary.IsSolutionUsable()) {
      usable = false;
      break;
    }
    // The association is settled once a round moves the scan by less than 0.1 mm.
    const double moved = std::hypot(pose[0] - before[0], pose[1] - before[1]) +
                         std::abs(pose[2] - before[2]) * kLeverM +
                         std::abs(scale - scale_before) * kLeverM;
    if (moved < 1e-4) break;
  }
  pose[2] = core::WrapAngle(pose[2]);
  result.converged = usable && std::isfinite(pose[0]) && std::isfinite(pose[1]) &&
                     std::isfinite(pose[2]) && std::isfinite(scale) && std::isfinite(z);
  result.residuals = static_cast<int>(assoc.size());

  AlignmentEstimate& e = result.estimate;
  const Vec2 rc = scale * (Eigen::Rotation2Dd(pose[2]).matrix() * centroid);
  e.x_m = pose[0] - rc.x();
  e.y_m = pose[1] - rc.y();
  e.yaw_rad = pose[2];
  e.scale = scale;
  e.z_m = z;
  e.T_sketch_cloud = Eigen::Matrix4d::Identity();
  e.T_sketch_cloud.block<2, 2>(0, 0) = scale * Eigen::Rotation2Dd(pose[2]).matrix();
  e.T_sketch_cloud(2, 2) = scale;
  e.T_sketch_cloud(0, 3) = e.x_m;
  e.T_sketch_cloud(1, 3) = e.y_m;
  e.T_sketch_cloud(2, 3) = z;

  // Covariance sigma^2 (J^T W J)^-1 at the solution, W the robust weights, in the order of
  // AlignmentEstimate::covariance: se2 (x, y, yaw), sim2 (x, y, yaw, s), xyz-yaw (x, y, z, yaw).
  const int dim = with_scale || with_z ? 4 : 3;
  const int iyaw = with_z ? 3 : 2;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(dim, dim);
  double weighted_sq = 0.0;
  int count = 0;
  if (result.converged) {
    const double c = std::cos(pose[2]);
    const double sn = std::sin(pose[2]);
    for (const Association& as : assoc) {
      const Vec2 rp(c * as.p.x() - sn * as.p.y(), sn * as.p.x() + c * as.p.y());
      const double r = as.n.dot(scale * rp + Vec2(pose[0], pose[1]) - as.a);
      const double w = RobustWeight(r, options);
      Eigen::VectorXd J = Eigen::VectorXd::Zero(dim);
      J(0) = as.n.x();
      J(1) = as.n.y();
      J(iyaw) = scale * as.n.dot(Vec2(-rp.y(), rp.x()));
      if (with_scale) J(3) = as.n.dot(rp);
      H += w * J * J.transpose();
      weighted_sq += w * r * r;
      ++count;
    }
    if (z_free) {
      auto add_z = [&](double zc, double plane) {
        const double r = zc + z - plane;
        const double w = RobustWeight(r, options);
        H(2, 2) += w;
        weighted_sq += w * r * r;
        ++count;
      };
      for (double zc : cloud.floor_z_samples) add_z(zc, model.elevation_m);
      for (double zc : cloud.ceiling_z_samples) add_z(zc, model.elevation_m + model.ceiling_m);
    }
  }
  const int free_params = dim - (with_z && !z_free ? 1 : 0);
  const double sigma2 = count > free_params ? weighted_sq / (count - free_params) : 1.0;
  // Pseudo-inverse through the eigen decomposition: a direction without information gets the
  // largest representable-in-practice variance instead of an Inf or NaN.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H);
  const double lmax = std::max(eig.eigenvalues().maxCoeff(), 1e-300);
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(dim);
  for (int i = 0; i < dim; ++i) {
    const double l = eig.eigenvalues()(i);
    inv(i) = l > 1e-12 * lmax ? 1.0 / l : 0.0;
  }
  const Eigen::MatrixXd cov_centred =
      sigma2 * eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
  // Back to the parameters of T_sketch_cloud: t = t' - s R c.
  Eigen::MatrixXd J = Eigen::MatrixXd::Identity(dim, dim);
  J(0, iyaw) = rc.y();  // d t / d yaw = -s R' c = (s (R c).y, -s (R c).x)
  J(1, iyaw) = -rc.x();
  if (with_scale) {
    J(0, 3) = -rc.x() / scale;  // d t / d s = -R c
    J(1, 3) = -rc.y() / scale;
  }
  e.covariance = J * cov_centred * J.transpose();
  if (with_z && !z_free) e.covariance(2, 2) = 0.0;  // held fixed

  // Information of the scan centroid's position (x, y), the other parameters marginalised
  // (Schur complement).
  const Eigen::Matrix2d Htt = H.block<2, 2>(0, 0);
  const int rest = dim - 2;
  const Eigen::MatrixXd Hto = H.block(0, 2, 2, rest);
  Eigen::MatrixXd Hoo = H.block(2, 2, rest, rest);
  for (int i = 0; i < rest; ++i) Hoo(i, i) += 1e-12 * (1.0 + Hoo(i, i));
  result.translation_information = Htt - Hto * Hoo.ldlt().solve(Hto.transpose());
  return result;
}

}  // namespace sketchnav::align
