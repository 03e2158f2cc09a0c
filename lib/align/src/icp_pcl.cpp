// The one translation unit with PCL registration headers: planar point-to-point ICP.

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/correspondence_rejection_median_distance.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_2D.h>
#include <pcl/search/kdtree.h>

#include <cmath>

#include "sketchnav/align/stages.hpp"
#include "stages_internal.hpp"

namespace sketchnav::align {

struct IcpTarget {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud;
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree;
};

namespace {

using PointCloud = pcl::PointCloud<pcl::PointXYZ>;

// Exposes the iteration count PCL keeps protected.
class Icp : public pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ, double> {
 public:
  int Iterations() const { return nr_iterations_; }
};

PointCloud::Ptr ToPcl(const std::vector<Vec2>& points) {
  PointCloud::Ptr cloud(new PointCloud);
  cloud->reserve(points.size());
  for (const Vec2& p : points) {
    cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f));
  }
  return cloud;
}

}  // namespace

namespace internal {

std::shared_ptr<const IcpTarget> BuildIcpTarget(const std::vector<Vec2>& model_points) {
  auto target = std::make_shared<IcpTarget>();
  target->cloud = ToPcl(model_points);
  target->tree.reset(new pcl::search::KdTree<pcl::PointXYZ>);
  target->tree->setInputCloud(target->cloud);
  return target;
}

}  // namespace internal

IcpResult RunIcp(const WallModel& model, const std::vector<Vec2>& points_cloud,
                 const core::Pose2& initial, const AlignOptions& options) {
  IcpResult result;
  result.T_sketch_cloud = initial;
  if (points_cloud.size() < 3 || model.icp_target == nullptr) return result;
  const std::vector<Vec2> subset = Subsample(points_cloud, options.icp_max_points);
  PointCloud::Ptr source = ToPcl(subset);
  Icp icp;
  icp.setInputSource(source);
  icp.setInputTarget(model.icp_target->cloud);
  icp.setSearchMethodTarget(model.icp_target->tree, true);
  icp.setTransformationEstimation(
      pcl::registration::TransformationEstimation2D<pcl::PointXYZ, pcl::PointXYZ, double>::Ptr(
          new pcl::registration::TransformationEstimation2D<pcl::PointXYZ, pcl::PointXYZ,
                                                            double>));
  auto rejector = pcl::registration::CorrespondenceRejectorMedianDistance::Ptr(
      new pcl::registration::CorrespondenceRejectorMedianDistance);
  rejector->setMedianFactor(3.0);
  icp.addCorrespondenceRejector(rejector);
  icp.setMaxCorrespondenceDistance(options.icp_max_correspondence_m);
  icp.setMaximumIterations(options.icp_max_iterations);
  icp.setTransformationEpsilon(1e-10);
  icp.setEuclideanFitnessEpsilon(1e-10);
  Eigen::Matrix4d guess = Eigen::Matrix4d::Identity();
  guess.block<2, 2>(0, 0) = initial.Rotation();
  guess(0, 3) = initial.x_m;
  guess(1, 3) = initial.y_m;
  PointCloud aligned;
  icp.align(aligned, guess);
  result.iterations = icp.Iterations();
  result.converged = icp.hasConverged();
  if (!result.converged) return result;
  const Eigen::Matrix4d T = icp.getFinalTransformation();
  if (!T.allFinite()) {
    result.converged = false;
    return result;
  }
  result.T_sketch_cloud = {T(0, 3), T(1, 3), std::atan2(T(1, 0), T(0, 0))};
  result.mean_squared_distance_m2 = icp.getFitnessScore(options.icp_max_correspondence_m);
  return result;
}

}  // namespace sketchnav::align
