// The one translation unit with PCL registration headers: planar point-to-point ICP.

#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/correspondence_rejection.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_2D.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "sketchnav/core/check.hpp"
#include "stages.hpp"
#include "stages_internal.hpp"

namespace sketchnav::align {

namespace {

using PointCloud = pcl::PointCloud<pcl::PointXYZ>;

// PCL's k-d tree interface answered from the model's nearest-wall field: the nearest model
// point of a query is the sample of its cell's nearest segment closest to the query's
// projection. FLANN answers single queries through an OpenMP region each (measured: ~6 us per
// query, most of it in libgomp); this lookup is O(1) and single-threaded. A query whose cell has
// no wall within the field's range (or that lies outside the field) is at least
// max_distance_m - resolution_m from every model point: it is answered with model point 0 at its
// true distance, which is no nearer than the nearest, so ICP rejects the pair exactly as it would
// with the true nearest point as long as its correspondence distance stays below that bound
// (RunIcp checks; an outlier otherwise costs a FLANN query, most of ICP's time). The field is the
// model's own array, shared, not copied; no FLANN index is built (ICP asks for one neighbour
// only): k > 1 and radius queries are answered by an exact linear scan (ties by index).
class FieldSearch : public pcl::search::KdTree<pcl::PointXYZ> {
 public:
  explicit FieldSearch(const WallModel& m)
      : origin_(m.origin),
        resolution_(m.resolution_m),
        width_(m.width),
        height_(m.height),
        field_(m.nearest),
        segments_(m.segments),
        points_(m.points),
        first_(m.segments.size(), 0),
        count_(m.segments.size(), 0) {
    SKETCHNAV_CHECK(field_ != nullptr && field_->width == width_ && field_->height == height_);
    for (std::size_t i = m.segment_of.size(); i-- > 0;) {
      const auto k = static_cast<std::size_t>(m.segment_of[i]);
      first_[k] = static_cast<int>(i);
      ++count_[k];
    }
  }

  // The cloud is kept for the interface; the field answers the queries.
  void setInputCloud(const PointCloudConstPtr& cloud,
                     const IndicesConstPtr& indices = IndicesConstPtr()) override {
    input_ = cloud;
    indices_ = indices;
  }

  int nearestKSearch(const pcl::PointXYZ& point, int k, pcl::Indices& k_indices,
                     std::vector<float>& k_sqr_distances) const override {
    if (k == 1) {
      const double fx = (point.x - origin_.x()) / resolution_;
      const double fy = (point.y - origin_.y()) / resolution_;
      if (fx >= 0.0 && fy >= 0.0 && fx < width_ && fy < height_) {
        const int seg = field_->At(static_cast<int>(fx), static_cast<int>(fy));
        if (seg >= 0) {
          const auto s = static_cast<std::size_t>(seg);
          const graph::WallSegment& w = segments_[s];
          const Vec2 q(point.x, point.y);
          const Vec2 d = w.b - w.a;
          const double t = std::clamp(d.dot(q - w.a) / d.squaredNorm(), 0.0, 1.0);
          const int i = first_[s] + static_cast<int>(std::lround(t * (count_[s] - 1)));
          return Answer(i, q, k_indices, k_sqr_distances);
        }
      }
      return Answer(0, Vec2(point.x, point.y), k_indices, k_sqr_distances);  // far: see above
    }
    return Scan(point, std::numeric_limits<double>::infinity(), k < 0 ? 0 : k, k_indices,
                k_sqr_distances);
  }

  int radiusSearch(const pcl::PointXYZ& point, double radius, pcl::Indices& k_indices,
                   std::vector<float>& k_sqr_distances, unsigned int max_nn) const override {
    return Scan(point, radius * radius, static_cast<int>(max_nn), k_indices, k_sqr_distances);
  }

 private:
  // Model point `i` at its distance from `q`, as the single neighbour.
  int Answer(int i, const Vec2& q, pcl::Indices& k_indices,
             std::vector<float>& k_sqr_distances) const {
    k_indices.assign(1, i);
    k_sqr_distances.assign(
        1, static_cast<float>((q - points_[static_cast<std::size_t>(i)]).squaredNorm()));
    return 1;
  }

  // The model points within squared distance `max_d2` of `point` (x, y), nearest first (ties by
  // index), at most `max_n` of them (0: all).
  int Scan(const pcl::PointXYZ& point, double max_d2, int max_n, pcl::Indices& k_indices,
           std::vector<float>& k_sqr_distances) const {
    const Vec2 q(point.x, point.y);
    std::vector<std::pair<double, int>> found;
    for (std::size_t i = 0; i < points_.size(); ++i) {
      const double d2 = (q - points_[i]).squaredNorm();
      if (d2 <= max_d2) found.emplace_back(d2, static_cast<int>(i));
    }
    std::sort(found.begin(), found.end());
    if (max_n > 0 && found.size() > static_cast<std::size_t>(max_n)) {
      found.resize(static_cast<std::size_t>(max_n));
    }
    k_indices.clear();
    k_sqr_distances.clear();
    for (const auto& [d2, i] : found) {
      k_indices.push_back(i);
      k_sqr_distances.push_back(static_cast<float>(d2));
    }
    return static_cast<int>(found.size());
  }

  Vec2 origin_;
  double resolution_;
  int width_, height_;
  std::shared_ptr<const NearestField> field_;  // the model's WallModel::nearest
  std::vector<graph::WallSegment> segments_;
  std::vector<Vec2> points_;
  std::vector<int> first_, count_;
};

PointCloud::Ptr ToPcl(const std::vector<Vec2>& points) {
  PointCloud::Ptr cloud(new PointCloud);
  cloud->reserve(points.size());
  for (const Vec2& p : points) {
    cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f));
  }
  return cloud;
}

// PCL reports some conditions (e.g. "Not enough correspondences found") on its console; the
// library never prints, so the console is silenced once (thread-safe: a function-local static)
// before the first registration and the condition is reported through IcpResult instead.
void SilencePclConsole() {
  static const bool silenced = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    return true;
  }();
  (void)silenced;
}

// Rejects pairs farther than factor x the median pair distance (PCL's distance field: squared,
// as CorrespondenceRejectorMedianDistance does). Ours because PCL's rejector asks ICP for the
// source points as a PCLPointCloud2 and frees the PointCloud it converts them to with another
// operator delete than the one that allocated it (the library built as C++14 with Eigen's
// aligned operator new, this TU as C++17): AddressSanitizer's alloc-dealloc-mismatch.
class MedianRejector final : public pcl::registration::CorrespondenceRejector {
 public:
  explicit MedianRejector(double factor) : factor_(factor) { rejection_name_ = "MedianRejector"; }

  void getRemainingCorrespondences(const pcl::Correspondences& original,
                                   pcl::Correspondences& remaining) override {
    remaining.clear();
    if (original.empty()) return;
    std::vector<float> d;
    d.reserve(original.size());
    for (const pcl::Correspondence& c : original) d.push_back(c.distance);
    const auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
    std::nth_element(d.begin(), mid, d.end());
    const double threshold = factor_ * static_cast<double>(*mid);
    for (const pcl::Correspondence& c : original) {
      if (static_cast<double>(c.distance) <= threshold) remaining.push_back(c);
    }
  }

 private:
  void applyRejection(pcl::Correspondences& correspondences) override {
    getRemainingCorrespondences(*input_correspondences_, correspondences);
  }

  double factor_;
};

// Exposes the iteration count PCL keeps protected.
class Icp : public pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ, double> {
 public:
  int Iterations() const { return nr_iterations_; }
};

}  // namespace

struct IcpTarget {
  PointCloud::Ptr cloud;
  /// FieldSearch: exact for correspondence distances up to far_bound_m (see FieldSearch).
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree;
  double far_bound_m = 0.0;
};

namespace internal {

std::shared_ptr<const IcpTarget> BuildIcpTarget(const WallModel& model) {
  auto target = std::make_shared<IcpTarget>();
  target->cloud = ToPcl(model.points);
  target->tree.reset(new FieldSearch(model));
  target->tree->setInputCloud(target->cloud);
  target->far_bound_m = model.max_distance_m - model.resolution_m;
  return target;
}

}  // namespace internal

IcpResult RunIcp(const WallModel& model, const std::vector<Vec2>& points_cloud,
                 const core::Pose2& initial, const AlignOptions& options) {
  IcpResult result;
  result.T_sketch_cloud = initial;
  if (points_cloud.size() < 3 || model.icp_target == nullptr) {
    result.too_few_correspondences = true;
    return result;
  }
  SilencePclConsole();
  const std::vector<Vec2> subset = Subsample(points_cloud, options.icp_max_points);
  PointCloud::Ptr source = ToPcl(subset);
  Icp icp;
  icp.setInputSource(source);
  icp.setInputTarget(model.icp_target->cloud);
  if (options.icp_max_correspondence_m < model.icp_target->far_bound_m) {
    icp.setSearchMethodTarget(model.icp_target->tree, true);
  } else {
    // A correspondence distance near the field's range: far pairs need the true nearest point.
    pcl::search::KdTree<pcl::PointXYZ>::Ptr exact(new pcl::search::KdTree<pcl::PointXYZ>);
    exact->setInputCloud(model.icp_target->cloud);
    icp.setSearchMethodTarget(exact, true);
  }
  icp.setTransformationEstimation(
      pcl::registration::TransformationEstimation2D<pcl::PointXYZ, pcl::PointXYZ, double>::Ptr(
          new pcl::registration::TransformationEstimation2D<pcl::PointXYZ, pcl::PointXYZ,
                                                            double>));
  icp.addCorrespondenceRejector(
      pcl::registration::CorrespondenceRejector::Ptr(new MedianRejector(3.0)));
  icp.setMaxCorrespondenceDistance(options.icp_max_correspondence_m);
  icp.setMaximumIterations(options.icp_max_iterations);
  icp.setTransformationEpsilon(1e-8);  // 0.1 mm per iteration: ICP is the coarse stage
  icp.setEuclideanFitnessEpsilon(1e-10);
  Eigen::Matrix4d guess = Eigen::Matrix4d::Identity();
  guess.block<2, 2>(0, 0) = initial.Rotation();
  guess(0, 3) = initial.x_m;
  guess(1, 3) = initial.y_m;
  PointCloud aligned;
  icp.align(aligned, guess);
  result.iterations = icp.Iterations();
  result.converged = icp.hasConverged();
  result.too_few_correspondences =
      icp.getConvergeCriteria()->getConvergenceState() ==
      pcl::registration::DefaultConvergenceCriteria<double>::CONVERGENCE_CRITERIA_NO_CORRESPONDENCES;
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
