#include "sketchnav/viz/plan_render.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "mat_image.hpp"
#include "sketchnav/core/format.hpp"

namespace sketchnav::viz {
namespace {

constexpr int kShift = 4;  // OpenCV fixed-point drawing: coordinates x 2^kShift
constexpr int kLegendPx = 64;
constexpr double kMaxPixels = 100'000'000.0;
constexpr int kMaxSide = 32767;

cv::Point Fixed(const core::Vec2& px) {
  return {static_cast<int>(std::lround(px.x() * (1 << kShift))),
          static_cast<int>(std::lround(px.y() * (1 << kShift)))};
}

// Speed colour: blue (0) -> cyan -> green -> yellow -> red (1), as BGR.
cv::Scalar SpeedColour(double ratio) {
  const double r = std::clamp(ratio, 0.0, 1.0) * 4.0;
  const int seg = std::min(3, static_cast<int>(r));
  const double f = r - seg;
  double b = 0, g = 0, red = 0;
  switch (seg) {
    case 0: b = 1; g = f; break;            // blue -> cyan
    case 1: b = 1 - f; g = 1; break;        // cyan -> green
    case 2: g = 1; red = f; break;          // green -> yellow
    default: g = 1 - f; red = 1; break;     // yellow -> red
  }
  return cv::Scalar(std::lround(220 * b), std::lround(200 * g), std::lround(235 * red));
}

void Text(cv::Mat& img, const std::string& text, cv::Point org, double scale) {
  cv::putText(img, text, org, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(30, 30, 30), 1,
              cv::LINE_AA);
}

}  // namespace

core::Result<std::string> RenderPlanPng(const graph::RegionGraph& graph, const PlanPicture& picture,
                                        const RenderOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  if (picture.floors.empty()) return core::BadInput("plan picture: no floors to draw");
  if (!(picture.speed_scale_mps > 0.0) || !std::isfinite(picture.speed_scale_mps)) {
    return core::BadInput("speed_scale_mps = " + core::FormatNumber(picture.speed_scale_mps) +
                          ": must be > 0 and finite");
  }
  std::vector<FloorPixelFrame> frames;
  std::vector<cv::Mat> bases;
  double width = 0, height = 0;
  for (const PlanFloorOverlay& f : picture.floors) {
    if (f.trajectory.size() != f.speeds_mps.size()) {
      return core::BadInput("floor " + f.floor + ": " + std::to_string(f.trajectory.size()) +
                            " trajectory samples but " + std::to_string(f.speeds_mps.size()) +
                            " speeds");
    }
    RenderOptions o = options;
    o.floor = f.floor;
    SKETCHNAV_ASSIGN_OR_RETURN(FloorPixelFrame frame, FloorFrame(graph, o));
    width += frame.width_px;
    height = std::max(height, static_cast<double>(frame.height_px));
    frames.push_back(frame);
  }
  height += kLegendPx;
  width = std::max(width, 420.0);
  if (!(width <= kMaxSide && height <= kMaxSide && width * height <= kMaxPixels)) {
    return core::BadInput("the plan picture would be " + core::FormatNumber(width) + " x " +
                          core::FormatNumber(height) + " px (limit " + std::to_string(kMaxSide) +
                          " px a side, 100 megapixels); lower pixels_per_metre (now " +
                          core::FormatNumber(options.pixels_per_metre) + ")");
  }
  try {
    cv::Mat img(static_cast<int>(height), static_cast<int>(width), CV_8UC3,
                cv::Scalar(255, 255, 255));
    int x0 = 0;
    for (std::size_t k = 0; k < picture.floors.size(); ++k) {
      const PlanFloorOverlay& f = picture.floors[k];
      const FloorPixelFrame& fr = frames[k];
      RenderOptions o = options;
      o.floor = f.floor;
      SKETCHNAV_ASSIGN_OR_RETURN(const cv::Mat base, RenderGraphMat(graph, o));
      base.copyTo(img(cv::Rect(x0, 0, base.cols, base.rows)));
      auto px = [&fr, x0](const core::Vec2& p) {
        return core::Vec2(x0 + fr.margin_px + (p.x() - fr.min_x_m) * fr.pixels_per_metre,
                          fr.margin_px + (fr.max_y_m - p.y()) * fr.pixels_per_metre);
      };
      const double ppm = fr.pixels_per_metre;
      for (const core::Ring& ring : f.obstacles) {
        std::vector<cv::Point> pts;
        for (const core::Vec2& p : ring) pts.push_back(Fixed(px(p)));
        cv::fillPoly(img, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(70, 70, 70),
                     cv::LINE_AA, kShift);
      }
      for (const auto& guide : f.guides) {
        for (std::size_t i = 1; i < guide.size(); ++i) {
          cv::line(img, Fixed(px(guide[i - 1])), Fixed(px(guide[i])), cv::Scalar(0, 0, 0), 1,
                   cv::LINE_AA, kShift);
        }
      }
      const int traj_px = std::max(2, static_cast<int>(std::lround(0.08 * ppm)));
      for (std::size_t i = 1; i < f.trajectory.size(); ++i) {
        if (std::find(f.breaks.begin(), f.breaks.end(), i) != f.breaks.end()) continue;
        const double v = 0.5 * (f.speeds_mps[i - 1] + f.speeds_mps[i]);
        cv::line(img, Fixed(px(f.trajectory[i - 1])), Fixed(px(f.trajectory[i])),
                 SpeedColour(v / picture.speed_scale_mps), traj_px, cv::LINE_AA, kShift);
      }
      const int mark = std::max(4, static_cast<int>(std::lround(0.15 * ppm)));
      for (const core::Vec2& p : f.transitions) {
        cv::circle(img, Fixed(px(p)), mark << kShift, cv::Scalar(200, 80, 0), 2, cv::LINE_AA,
                   kShift);
      }
      for (const core::Vec2& p : f.starts) {
        cv::circle(img, Fixed(px(p)), mark << kShift, cv::Scalar(255, 255, 255), cv::FILLED,
                   cv::LINE_AA, kShift);
        cv::circle(img, Fixed(px(p)), mark << kShift, cv::Scalar(0, 0, 0), 2, cv::LINE_AA, kShift);
      }
      for (const core::Vec2& p : f.goals) {
        const core::Vec2 c = px(p);
        const core::Vec2 a(mark, mark), b(mark, -mark);
        cv::line(img, Fixed(c - a), Fixed(c + a), cv::Scalar(0, 0, 0), 3, cv::LINE_AA, kShift);
        cv::line(img, Fixed(c - b), Fixed(c + b), cv::Scalar(0, 0, 0), 3, cv::LINE_AA, kShift);
      }
      Text(img, "floor " + f.floor, cv::Point(x0 + 6, 16), 0.5);
      x0 += fr.width_px;
    }
    // Legend: colour bar with its scale, then the symbols.
    const int top = img.rows - kLegendPx + 14;
    const int bar_x = 12, bar_w = 200, bar_h = 12;
    for (int i = 0; i < bar_w; ++i) {
      cv::line(img, cv::Point(bar_x + i, top), cv::Point(bar_x + i, top + bar_h),
               SpeedColour(static_cast<double>(i) / (bar_w - 1)), 1);
    }
    Text(img, "0", cv::Point(bar_x, top + bar_h + 16), 0.45);
    const std::string top_label = core::FormatFixed(picture.speed_scale_mps, 2) + " m/s";
    Text(img, top_label, cv::Point(bar_x + bar_w - 60, top + bar_h + 16), 0.45);
    Text(img, "speed", cv::Point(bar_x + 80, top + bar_h + 16), 0.45);
    const int sx = bar_x + bar_w + 24;
    cv::line(img, cv::Point(sx, top + 6), cv::Point(sx + 24, top + 6), cv::Scalar(0, 0, 0), 1,
             cv::LINE_AA);
    Text(img, "guide", cv::Point(sx + 30, top + 11), 0.45);
    cv::circle(img, cv::Point(sx + 12, top + 30), 6, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
    Text(img, "start", cv::Point(sx + 30, top + 35), 0.45);
    cv::line(img, cv::Point(sx + 96, top), cv::Point(sx + 108, top + 12), cv::Scalar(0, 0, 0), 2);
    cv::line(img, cv::Point(sx + 96, top + 12), cv::Point(sx + 108, top), cv::Scalar(0, 0, 0), 2);
    Text(img, "goal", cv::Point(sx + 114, top + 11), 0.45);
    cv::circle(img, cv::Point(sx + 102, top + 30), 6, cv::Scalar(200, 80, 0), 2, cv::LINE_AA);
    Text(img, "stairs", cv::Point(sx + 114, top + 35), 0.45);
    return EncodeMatPng(img);
  } catch (const cv::Exception& e) {
    return core::InternalError(std::string("rendering the plan failed: ") + e.what());
  }
}

}  // namespace sketchnav::viz
