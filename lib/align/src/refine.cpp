// Ceres refinement: point-to-line residuals against the nearest sketch wall, robust loss,
// analytic Jacobians, one thread.

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "stages.hpp"
#include "stages_internal.hpp"

namespace sketchnav::align {
namespace {

// The robust loss is folded into the residuals: each point-to-line distance r becomes
// v = sign(r) sqrt(rho(r^2)), so that the plain sum of squares Ceres minimises is the robust cost
// sum rho(r_i^2) (rho as Ceres' HuberLoss / CauchyLoss with a = refine_loss_scale_m), and
// dv/dr = rho'(r^2) r / v (-> 1 at r = 0). All residuals then form one Ceres residual block,
// evaluated with one sin / cos of the yaw: per-point blocks with a LossFunction each spent most of
// the refinement in Ceres' per-block bookkeeping, allocation and a sin / cos per residual.
struct Robust {
  double value;
  double slope;  // dv / dr
};

inline Robust Robustify(double r, RobustLoss loss, double a) {
  const double s = r * r;
  const double b = a * a;
  double rho = s;
  double rho1 = 1.0;
  if (loss == RobustLoss::kHuber) {
    if (s > b) {
      const double root = std::sqrt(s);
      rho = 2.0 * a * root - b;
      rho1 = a / root;
    }
  } else {
    rho = b * std::log1p(s / b);
    rho1 = 1.0 / (1.0 + s / b);
  }
  if (rho == s) return {r, 1.0};  // Huber's quadratic zone, or r = 0
  const double v = std::copysign(std::sqrt(rho), r);
  return {v, v != 0.0 ? rho1 * r / v : 1.0};
}

struct Association {
  Vec2 p;         // cloud frame, less the scan's centroid
  Vec2 n;         // wall normal, sketch frame
  double offset;  // n . (a point of the wall)
};

// Residual i and its derivatives by (x, y, yaw, s) given R p_i (rp) and the scale.
inline Robust LineResidual(const Association& as, const Vec2& rp, double x, double y, double scale,
                           const AlignOptions& options, double* jacobian4) {
  const double r = as.n.x() * (scale * rp.x() + x) + as.n.y() * (scale * rp.y() + y) - as.offset;
  const Robust v = Robustify(r, options.refine_loss, options.refine_loss_scale_m);
  if (jacobian4 != nullptr) {
    jacobian4[0] = v.slope * as.n.x();
    jacobian4[1] = v.slope * as.n.y();
    jacobian4[2] = v.slope * scale * (as.n.y() * rp.x() - as.n.x() * rp.y());  // n . d(R p)/d yaw
    jacobian4[3] = v.slope * as.n.dot(rp);
  }
  return v;
}

// All point-to-line residuals: parameter blocks pose = (x, y, yaw) and, for sim2, scale = (s).
class PointToLines final : public ceres::CostFunction {
 public:
  PointToLines(const std::vector<Association>& assoc, bool with_scale, const AlignOptions& options)
      : assoc_(assoc), with_scale_(with_scale), options_(options) {
    set_num_residuals(static_cast<int>(assoc_.size()));
    mutable_parameter_block_sizes()->push_back(3);
    if (with_scale_) mutable_parameter_block_sizes()->push_back(1);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* pose = parameters[0];
    const double s = with_scale_ ? parameters[1][0] : 1.0;
    const double c = std::cos(pose[2]);
    const double sn = std::sin(pose[2]);
    double* j_pose = jacobians != nullptr ? jacobians[0] : nullptr;
    double* j_scale = jacobians != nullptr && with_scale_ ? jacobians[1] : nullptr;
    double j[4] = {0.0, 0.0, 0.0, 0.0};
    for (std::size_t i = 0; i < assoc_.size(); ++i) {
      const Vec2& p = assoc_[i].p;
      const Vec2 rp(c * p.x() - sn * p.y(), sn * p.x() + c * p.y());
      const bool need_j = j_pose != nullptr || j_scale != nullptr;
      residuals[i] =
          LineResidual(assoc_[i], rp, pose[0], pose[1], s, options_, need_j ? j : nullptr).value;
      if (j_pose != nullptr) std::copy(j, j + 3, j_pose + 3 * i);
      if (j_scale != nullptr) j_scale[i] = j[3];
    }
    return true;
  }

 private:
  const std::vector<Association>& assoc_;
  bool with_scale_;
  const AlignOptions& options_;
};

// r_i = z_cloud_i + z - z_plane_i (floor / ceiling points against the sketch's floor / ceiling),
// robustified as above; parameter block (z).
class PlaneHeights final : public ceres::CostFunction {
 public:
  PlaneHeights(std::vector<double> offsets, const AlignOptions& options)
      : offsets_(std::move(offsets)), options_(options) {
    set_num_residuals(static_cast<int>(offsets_.size()));
    mutable_parameter_block_sizes()->push_back(1);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    for (std::size_t i = 0; i < offsets_.size(); ++i) {
      const Robust v = Robustify(parameters[0][0] + offsets_[i], options_.refine_loss,
                                 options_.refine_loss_scale_m);
      residuals[i] = v.value;
      if (jacobians != nullptr && jacobians[0] != nullptr) jacobians[0][i] = v.slope;
    }
    return true;
  }

 private:
  std::vector<double> offsets_;
  const AlignOptions& options_;
};

// IRLS weight of the robust loss at residual r (what Ceres' loss does to J^T J).
double RobustWeight(double r, const AlignOptions& options) {
  const double d = options.refine_loss_scale_m;
  if (options.refine_loss == RobustLoss::kHuber) return std::abs(r) <= d ? 1.0 : d / std::abs(r);
  return 1.0 / (1.0 + (r / d) * (r / d));
}

// Rotation and scale changes are judged by what they move a point this far away, metres.
constexpr double kLeverM = 10.0;

}  // namespace

RefineResidual EvaluateRefineResidual(const Vec2& p, const Vec2& n, const Vec2& a,
                                      const Eigen::Vector4d& x_y_yaw_s,
                                      const AlignOptions& options) {
  const double c = std::cos(x_y_yaw_s(2));
  const double sn = std::sin(x_y_yaw_s(2));
  const Vec2 rp(c * p.x() - sn * p.y(), sn * p.x() + c * p.y());
  RefineResidual out;
  out.value = LineResidual({p, n, n.dot(a)}, rp, x_y_yaw_s(0), x_y_yaw_s(1), x_y_yaw_s(3), options,
                           out.jacobian.data())
                  .value;
  return out;
}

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
  std::vector<Vec2> wall_normals;
  wall_normals.reserve(model.segments.size());
  for (const graph::WallSegment& s : model.segments) {
    const Vec2 d = (s.b - s.a).normalized();
    wall_normals.emplace_back(-d.y(), d.x());
  }
  std::vector<double> z_offsets;
  if (z_free) {
    for (double zc : cloud.floor_z_samples) z_offsets.push_back(zc - model.elevation_m);
    for (double zc : cloud.ceiling_z_samples) {
      z_offsets.push_back(zc - (model.elevation_m + model.ceiling_m));
    }
  }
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
      const Vec2& n = wall_normals[static_cast<std::size_t>(k)];
      assoc.push_back({p, n, n.dot(s.a)});
    }
    if (assoc.size() < 3) {
      usable = false;
      break;
    }
    ceres::Problem problem;
    auto* lines = new PointToLines(assoc, with_scale, options);
    if (with_scale) {
      problem.AddResidualBlock(lines, nullptr, pose, &scale);
    } else {
      problem.AddResidualBlock(lines, nullptr, pose);
    }
    if (with_scale) {
      // Wide bounds only keep the solver finite; leaving [min_scale, max_scale] is judged by
      // Align (Infeasible), not clipped here.
      problem.SetParameterLowerBound(&scale, 0, 0.25 * options.min_scale);
      problem.SetParameterUpperBound(&scale, 0, 4.0 * options.max_scale);
    }
    if (z_free && !z_offsets.empty()) {
      problem.AddResidualBlock(new PlaneHeights(z_offsets, options), nullptr, &z);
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
  Eigen::Matrix4d H4 = Eigen::Matrix4d::Zero();
  double weighted_sq = 0.0;
  int count = 0;
  if (result.converged) {
    const double c = std::cos(pose[2]);
    const double sn = std::sin(pose[2]);
    for (const Association& as : assoc) {
      const Vec2 rp(c * as.p.x() - sn * as.p.y(), sn * as.p.x() + c * as.p.y());
      const double r = as.n.dot(scale * rp + Vec2(pose[0], pose[1])) - as.offset;
      const double w = RobustWeight(r, options);
      Eigen::Vector4d J = Eigen::Vector4d::Zero();
      J(0) = as.n.x();
      J(1) = as.n.y();
      J(iyaw) = scale * as.n.dot(Vec2(-rp.y(), rp.x()));
      if (with_scale) J(3) = as.n.dot(rp);
      H4.selfadjointView<Eigen::Lower>().rankUpdate(J, w);
      weighted_sq += w * r * r;
      ++count;
    }
    if (z_free) {
      for (double offset : z_offsets) {
        const double r = z + offset;
        const double w = RobustWeight(r, options);
        H4(2, 2) += w;
        weighted_sq += w * r * r;
        ++count;
      }
    }
  }
  const Eigen::Matrix4d H_full = H4.selfadjointView<Eigen::Lower>();
  const Eigen::MatrixXd H = H_full.topLeftCorner(dim, dim);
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
