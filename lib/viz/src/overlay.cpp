#include "sketchnav/viz/overlay.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "mat_image.hpp"

namespace sketchnav::viz {

using core::Result;
using core::Status;
using core::Vec2;

Status OverlayOptions::Validate() const {
  SKETCHNAV_RETURN_IF_ERROR(render.Validate());
  if (point_radius_px < 0 || point_radius_px > 20) {
    return core::BadInput("point_radius_px = " + std::to_string(point_radius_px) +
                          ": must be in [0, 20]");
  }
  if (inlier_rgb > 0xffffffu) {
    return core::BadInput("inlier_rgb = " + std::to_string(inlier_rgb) + ": must be <= 0xffffff");
  }
  if (outlier_rgb > 0xffffffu) {
    return core::BadInput("outlier_rgb = " + std::to_string(outlier_rgb) +
                          ": must be <= 0xffffff");
  }
  return Status::Ok();
}

namespace {

cv::Scalar Bgr(uint32_t rgb) {
  return cv::Scalar(rgb & 0xff, (rgb >> 8) & 0xff, (rgb >> 16) & 0xff);
}

}  // namespace

Result<std::string> RenderAlignmentOverlayPng(const graph::RegionGraph& graph,
                                              const std::vector<Vec2>& points_sketch,
                                              const std::vector<bool>& inlier,
                                              const OverlayOptions& options) {
  SKETCHNAV_CHECK(inlier.size() == points_sketch.size());
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  SKETCHNAV_ASSIGN_OR_RETURN(cv::Mat img, RenderGraphMat(graph, options.render));
  SKETCHNAV_ASSIGN_OR_RETURN(const FloorPixelFrame frame, FloorFrame(graph, options.render));
  const double ppm = frame.pixels_per_metre;
  const double margin = frame.margin_px;
  try {
    SKETCHNAV_CHECK(img.cols == frame.width_px && img.rows == frame.height_px);
    for (int pass = 0; pass < 2; ++pass) {
      const bool want_inliers = pass == 0;
      const cv::Scalar colour = Bgr(want_inliers ? options.inlier_rgb : options.outlier_rgb);
      for (size_t i = 0; i < points_sketch.size(); ++i) {
        if (inlier[i] != want_inliers) continue;
        const Vec2& p = points_sketch[i];
        if (!p.allFinite()) continue;
        const double u = margin + (p.x() - frame.min_x_m) * ppm;
        const double v = margin + (frame.max_y_m - p.y()) * ppm;
        if (!(u >= 0.0 && v >= 0.0 && u < img.cols && v < img.rows)) continue;
        const cv::Point px(static_cast<int>(u), static_cast<int>(v));
        if (options.point_radius_px == 0) {
          img.at<cv::Vec3b>(px) = cv::Vec3b(static_cast<uchar>(colour[0]),
                                            static_cast<uchar>(colour[1]),
                                            static_cast<uchar>(colour[2]));
        } else {
          cv::circle(img, px, options.point_radius_px, colour, cv::FILLED, cv::LINE_8);
        }
      }
    }
    return EncodeMatPng(img);
  } catch (const cv::Exception& e) {
    return core::InternalError(std::string("overlay rendering failed: ") + e.what());
  }
}

}  // namespace sketchnav::viz
