#include "sketchnav/core/format.hpp"
#include "sketchnav/viz/render.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "mat_image.hpp"
#include "sketchnav/sketch/plan_image.hpp"

namespace sketchnav::viz {

using core::BadInput;
using core::Result;
using core::Status;
using graph::Floor;
using graph::Portal;
using graph::Region;
using graph::RegionGraph;
using graph::Vec2;

namespace {

constexpr int64_t kMaxRenderPixels = 100'000'000;
constexpr int kMaxSide = 32767;
// OpenCV drawing with sub-pixel precision: coordinates are multiplied by 2^kShift.
constexpr int kShift = 3;
constexpr double kShiftScale = 1 << kShift;

std::string WidthLabel(double width_m) { return core::FormatFixed(width_m, 2) + " m"; }

cv::Scalar Bgr(uint32_t rgb) {
  return cv::Scalar((rgb >> 0) & 0xff, (rgb >> 8) & 0xff, (rgb >> 16) & 0xff);
}

std::string Hex(uint32_t rgb) {
  char buf[8];
  std::snprintf(buf, sizeof(buf), "#%06x", rgb & 0xffffffu);
  return buf;
}

uint32_t PortalColour(graph::PortalKind kind) {
  if (graph::IsVertical(kind)) return 0x1f5fd0;            // blue
  if (kind == graph::PortalKind::kOpening) return 0xe08a00;  // orange
  return 0xc81e1e;                                           // red
}

// Where one floor lands in the picture: graph metres -> pixels, y down.
struct Layout {
  const Floor* floor = nullptr;
  core::Box2 box;
  double ppm = 40.0;
  int margin = 20;
  int width = 0;
  int height = 0;

  Vec2 ToPx(const Vec2& p) const {
    return {margin + (p.x() - box.min.x()) * ppm, margin + (box.max.y() - p.y()) * ppm};
  }
};

std::string FloorList(const RegionGraph& g) {
  std::string s;
  for (const Floor& f : g.floors) s += (s.empty() ? "" : ", ") + f.id;
  return s;
}

Result<Layout> MakeLayout(const RegionGraph& g, const RenderOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  if (g.floors.empty()) return BadInput("the graph has no floors to render");
  Layout l;
  l.ppm = options.pixels_per_metre;
  l.margin = options.margin_px;
  if (options.floor.empty()) {
    l.floor = &g.floors.front();
  } else {
    l.floor = g.FindFloor(options.floor);
    if (l.floor == nullptr) {
      return BadInput("floor \"" + options.floor + "\" does not exist; floors are " + FloorList(g));
    }
  }
  const std::string& id = l.floor->id;
  for (const Region& r : g.regions) {
    if (r.floor != id) continue;
    for (const Vec2& p : r.polygon.outer) {
      if (p.allFinite()) l.box.Extend(p);
    }
  }
  for (const graph::Wall& w : g.walls) {
    if (w.floor != id) continue;
    for (const Vec2& p : w.points) {
      if (p.allFinite()) l.box.Extend(p);
    }
  }
  if (l.box.Empty()) return BadInput("floor " + id + " has no regions or walls to render");
  const Vec2 ext = l.box.max - l.box.min;
  const double w = std::ceil(ext.x() * l.ppm) + 2.0 * l.margin + 1.0;
  const double h = std::ceil(ext.y() * l.ppm) + 2.0 * l.margin + 1.0;
  if (!(w <= kMaxSide && h <= kMaxSide && w * h <= static_cast<double>(kMaxRenderPixels))) {
    return BadInput("the picture of floor " + id + " would be " + core::FormatNumber(w) + " x " + core::FormatNumber(h) +
                    " px (limit " + std::to_string(kMaxSide) + " px a side, " +
                    std::to_string(kMaxRenderPixels / 1'000'000) +
                    " megapixels); lower pixels_per_metre (now " + core::FormatNumber(l.ppm) + ")");
  }
  l.width = static_cast<int>(w);
  l.height = static_cast<int>(h);
  return l;
}

// Converts a polyline in some pixel frame to OpenCV's fixed-point points.
template <typename F>
std::vector<cv::Point> ToCv(const std::vector<Vec2>& pts, const F& to_px) {
  std::vector<cv::Point> out;
  out.reserve(pts.size());
  for (const Vec2& p : pts) {
    const Vec2 q = to_px(p);
    out.emplace_back(static_cast<int>(std::lround(q.x() * kShiftScale)),
                     static_cast<int>(std::lround(q.y() * kShiftScale)));
  }
  return out;
}

bool Finite(const core::Polygon& poly) {
  for (const Vec2& p : poly.outer) {
    if (!p.allFinite()) return false;
  }
  for (const core::Ring& h : poly.holes) {
    for (const Vec2& p : h) {
      if (!p.allFinite()) return false;
    }
  }
  return !poly.outer.empty();
}

// Centre (pixels, y down) of an h px high width label for the segment a-b: beside a mostly
// horizontal segment (above it), beyond the upper end of a mostly vertical one, so the label sits
// over the wall the door is cut into rather than over the rooms' own labels.
Vec2 LabelPosition(const Vec2& a, const Vec2& b, double h, double gap) {
  const Vec2 d = b - a;
  if (std::abs(d.x()) >= std::abs(d.y())) {
    return 0.5 * (a + b) - Vec2(0.0, h / 2.0 + gap);
  }
  const Vec2& top = a.y() < b.y() ? a : b;
  return top - Vec2(0.0, h / 2.0 + gap);
}

// Text centred on `at` (pixels) with a white halo, so it stays readable on any fill.
void CentredText(cv::Mat& img, const std::string& text, const Vec2& at, double scale,
                 const cv::Scalar& colour) {
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const int thickness = std::max(1, static_cast<int>(std::lround(scale * 1.6)));
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, font, scale, thickness, &baseline);
  const cv::Point org(static_cast<int>(std::lround(at.x() - size.width / 2.0)),
                      static_cast<int>(std::lround(at.y() + size.height / 2.0)));
  cv::putText(img, text, org, font, scale, cv::Scalar(255, 255, 255), thickness + 2, cv::LINE_AA);
  cv::putText(img, text, org, font, scale, colour, thickness, cv::LINE_AA);
}

// Region labels, portals and widths on top of an image whose pixel frame is `to_px`.
template <typename F>
void DrawOverlay(cv::Mat& img, const RegionGraph& g, const std::string& floor, const F& to_px,
                 double px_per_m, bool names, bool widths) {
  const double text_scale = std::clamp(px_per_m / 80.0, 0.35, 1.2);
  for (const Portal& p : g.portals) {
    const Region* a = g.FindRegion(p.a);
    const Region* b = g.FindRegion(p.b);
    const bool here = (a != nullptr && a->floor == floor) || (b != nullptr && b->floor == floor);
    if (!here || !p.p0.allFinite() || !p.p1.allFinite()) continue;
    const std::vector<cv::Point> seg = ToCv({p.p0, p.p1}, to_px);
    const int thickness = std::max(3, static_cast<int>(std::lround(0.15 * px_per_m)));
    cv::line(img, seg[0], seg[1], Bgr(PortalColour(p.kind)), thickness, cv::LINE_AA, kShift);
  }
  if (widths) {
    for (const Portal& p : g.portals) {
      const Region* a = g.FindRegion(p.a);
      if (a == nullptr || a->floor != floor || !p.p0.allFinite() || !p.p1.allFinite()) continue;
      const std::string text = WidthLabel(p.width_m);
      const double scale = 0.8 * text_scale;
      int baseline = 0;
      const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
      CentredText(img, text, LabelPosition(to_px(p.p0), to_px(p.p1), size.height,
                                           4.0 + 0.1 * px_per_m),
                  scale, Bgr(PortalColour(p.kind)));
    }
  }
  if (names) {
    for (const Region& r : g.regions) {
      if (r.floor != floor || !r.task_point.allFinite()) continue;
      const Vec2 at = to_px(r.task_point);
      const double line = 22.0 * text_scale;
      const bool named = !r.name.empty() && r.name != r.id;
      CentredText(img, r.id + " " + graph::ToString(r.kind), at - Vec2(0, named ? line / 2 : 0),
                  text_scale, cv::Scalar(20, 20, 20));
      if (named) CentredText(img, r.name, at + Vec2(0, line / 2), 0.8 * text_scale,
                             cv::Scalar(60, 60, 60));
    }
  }
}

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

Status RenderOptions::Validate() const {
  if (!std::isfinite(pixels_per_metre) || pixels_per_metre <= 0.0 || pixels_per_metre > 10000.0) {
    return BadInput("pixels_per_metre = " + core::FormatNumber(pixels_per_metre) + ": must be in (0, 10000]");
  }
  if (margin_px < 0 || margin_px > 10000) {
    return BadInput("margin_px = " + std::to_string(margin_px) + ": must be in [0, 10000]");
  }
  return Status::Ok();
}

uint32_t RegionColour(size_t index) {
  // Golden-ratio hue steps; saturation alternates a little so that hues close in value differ.
  const double h = std::fmod(0.12 + static_cast<double>(index) * 0.6180339887498949, 1.0) * 6.0;
  const double s = (index % 2 == 0) ? 0.42 : 0.32;
  const double v = 0.96;
  const int sector = static_cast<int>(h) % 6;
  const double f = h - std::floor(h);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (sector) {
    case 0: r = v; g = t; b = p; break;
    case 1: r = q; g = v; b = p; break;
    case 2: r = p; g = v; b = t; break;
    case 3: r = p; g = q; b = v; break;
    case 4: r = t; g = p; b = v; break;
    default: r = v; g = p; b = q; break;
  }
  auto byte = [](double c) { return static_cast<uint32_t>(std::lround(std::clamp(c, 0.0, 1.0) * 255)); };
  return (byte(r) << 16) | (byte(g) << 8) | byte(b);
}

Status CheckRenderable(const RegionGraph& graph, const RenderOptions& options) {
  return MakeLayout(graph, options).status();
}

Result<FloorPixelFrame> FloorFrame(const RegionGraph& graph, const RenderOptions& options) {
  SKETCHNAV_ASSIGN_OR_RETURN(const Layout l, MakeLayout(graph, options));
  FloorPixelFrame f;
  f.floor = l.floor->id;
  f.min_x_m = l.box.min.x();
  f.max_y_m = l.box.max.y();
  f.pixels_per_metre = l.ppm;
  f.margin_px = l.margin;
  f.width_px = l.width;
  f.height_px = l.height;
  return f;
}

Result<cv::Mat> RenderGraphMat(const RegionGraph& graph, const RenderOptions& options) {
  SKETCHNAV_ASSIGN_OR_RETURN(const Layout l, MakeLayout(graph, options));
  const std::string& floor = l.floor->id;
  auto to_px = [&l](const Vec2& p) { return l.ToPx(p); };
  try {
    cv::Mat img(l.height, l.width, CV_8UC3, cv::Scalar(255, 255, 255));
    for (size_t i = 0; i < graph.regions.size(); ++i) {
      const Region& r = graph.regions[i];
      if (r.floor != floor || !Finite(r.polygon)) continue;
      std::vector<std::vector<cv::Point>> rings = {ToCv(r.polygon.outer, to_px)};
      for (const core::Ring& h : r.polygon.holes) rings.push_back(ToCv(h, to_px));
      cv::fillPoly(img, rings, Bgr(RegionColour(i)), cv::LINE_8, kShift);
      cv::polylines(img, rings, true, cv::Scalar(80, 80, 80), 1, cv::LINE_AA, kShift);
    }
    const int wall_px = std::max(2, static_cast<int>(std::lround(0.08 * l.ppm)));
    for (const graph::Wall& w : graph.walls) {
      if (w.floor != floor || w.points.size() < 2) continue;
      bool finite = true;
      for (const Vec2& p : w.points) finite = finite && p.allFinite();
      if (!finite) continue;
      cv::polylines(img, std::vector<std::vector<cv::Point>>{ToCv(w.points, to_px)}, false,
                    cv::Scalar(0, 0, 0), wall_px, cv::LINE_AA, kShift);
    }
    DrawOverlay(img, graph, floor, to_px, l.ppm, options.draw_names, options.draw_portal_widths);
    return img;
  } catch (const cv::Exception& e) {
    return core::InternalError(std::string("rendering failed: ") + e.what());
  }
}

Result<std::string> RenderGraphPng(const RegionGraph& graph, const RenderOptions& options) {
  SKETCHNAV_ASSIGN_OR_RETURN(const cv::Mat img, RenderGraphMat(graph, options));
  return EncodeMatPng(img);
}

Result<std::string> RenderPreviewPng(const RegionGraph& graph,
                                     const sketch::LabelImage& labels,
                                     const std::string& plan_path) {
  if (labels.width <= 0 || labels.height <= 0 ||
      labels.pixels.size() != static_cast<size_t>(labels.width) * labels.height) {
    return BadInput("preview: the label image is empty or inconsistent (" +
                    std::to_string(labels.width) + " x " + std::to_string(labels.height) + " px, " +
                    std::to_string(labels.pixels.size()) + " labels)");
  }
  const Floor* floor = nullptr;
  for (const Floor& f : graph.floors) {
    if (f.frame.file == plan_path) {
      floor = &f;
      break;
    }
  }
  for (size_t i = 0; i < labels.pixels.size() && floor == nullptr; ++i) {
    const uint16_t k = labels.pixels[i];
    if (k > 0 && k <= graph.regions.size()) floor = graph.FindFloor(graph.regions[k - 1u].floor);
  }
  if (floor == nullptr) {
    return BadInput("preview: no floor of the graph comes from " + plan_path +
                    " and no labelled region names one");
  }
  const graph::SourceFrame& frame = floor->frame;
  if (frame.kind != "raster" || !(frame.resolution_m > 0.0)) {
    return BadInput("preview: floor " + floor->id + " has no raster frame (kind " + frame.kind +
                    ", resolution_m " + core::FormatNumber(frame.resolution_m) + ")");
  }
  sketch::RasterOptions load;
  load.resolution_m = frame.resolution_m;
  SKETCHNAV_ASSIGN_OR_RETURN(const io::Image plan, sketch::LoadPlanGrey(plan_path, load));
  if (plan.width != labels.width || plan.height != labels.height) {
    return BadInput("preview: plan is " + std::to_string(plan.width) + " x " +
                    std::to_string(plan.height) + " px but the labels are " +
                    std::to_string(labels.width) + " x " + std::to_string(labels.height) + " px")
        .WithFile(plan_path);
  }
  try {
    const cv::Mat grey(plan.height, plan.width, CV_8U,
                       const_cast<uint8_t*>(plan.samples8.data()));
    cv::Mat img;
    cv::cvtColor(grey, img, cv::COLOR_GRAY2BGR);
    std::vector<cv::Vec3b> tint(graph.regions.size() + 1);
    for (size_t i = 0; i < graph.regions.size(); ++i) {
      const cv::Scalar c = Bgr(RegionColour(i));
      tint[i + 1] = cv::Vec3b(static_cast<uchar>(c[0]), static_cast<uchar>(c[1]),
                              static_cast<uchar>(c[2]));
    }
    for (int row = 0; row < labels.height; ++row) {
      cv::Vec3b* out = img.ptr<cv::Vec3b>(row);
      for (int col = 0; col < labels.width; ++col) {
        const uint16_t k = labels.at(col, row);
        if (k == 0) continue;
        if (k > graph.regions.size()) {
          return BadInput("preview: label " + std::to_string(k) + " at pixel (" +
                          std::to_string(col) + ", " + std::to_string(row) + ") is beyond the " +
                          std::to_string(graph.regions.size()) + " regions of the graph");
        }
        // Half plan grey, half region colour: walls and text of the plan stay visible.
        for (int c = 0; c < 3; ++c) out[col][c] = static_cast<uchar>((out[col][c] + tint[k][c] + 1) / 2);
      }
    }
    // OpenCV puts pixel centres at integer coordinates, as MetresToPixel does.
    auto to_px = [&frame](const Vec2& p) { return frame.MetresToPixel(p); };
    DrawOverlay(img, graph, floor->id, to_px, 1.0 / frame.resolution_m, true, true);
    return EncodeMatPng(img);
  } catch (const cv::Exception& e) {
    return core::InternalError(std::string("preview rendering failed: ") + e.what());
  }
}

std::string RenderGraphSvg(const RegionGraph& graph, const RenderOptions& options) {
  const Result<Layout> layout = MakeLayout(graph, options);
  if (!layout.ok()) {
    std::string msg = layout.status().message();
    std::replace(msg.begin(), msg.end(), '-', '_');  // "--" may not appear in an XML comment
    return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- sketchnav: cannot render: " +
           XmlEscape(msg) + " -->\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"0\" height=\"0\"/>\n";
  }
  const Layout& l = layout.value();
  const std::string& floor = l.floor->id;
  auto px = [&l](const Vec2& p) {
    const Vec2 q = l.ToPx(p);
    return core::FormatFixed(q.x(), 2) + " " + core::FormatFixed(q.y(), 2);
  };
  const double text_px = std::clamp(l.ppm * 0.35, 8.0, 28.0);
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << l.width << "\" height=\""
      << l.height << "\" viewBox=\"0 0 " << l.width << " " << l.height << "\">\n";
  out << "<title>sketchnav region graph, floor " << XmlEscape(floor) << "</title>\n";
  out << "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  out << "<g id=\"regions\" stroke=\"#505050\" stroke-width=\"1\" fill-rule=\"evenodd\">\n";
  for (size_t i = 0; i < graph.regions.size(); ++i) {
    const Region& r = graph.regions[i];
    if (r.floor != floor || !Finite(r.polygon)) continue;
    out << "<path class=\"region " << graph::ToString(r.kind) << "\" id=\"region-"
        << XmlEscape(r.id) << "\" fill=\"" << Hex(RegionColour(i)) << "\" d=\"";
    auto ring = [&](const core::Ring& rr) {
      for (size_t k = 0; k < rr.size(); ++k) out << (k == 0 ? "M" : " L") << px(rr[k]);
      out << " Z";
    };
    ring(r.polygon.outer);
    for (const core::Ring& h : r.polygon.holes) {
      out << " ";
      ring(h);
    }
    out << "\"/>\n";
  }
  out << "</g>\n";
  out << "<g id=\"walls\" stroke=\"#000000\" stroke-width=\""
      << core::FormatFixed(std::max(2.0, 0.08 * l.ppm), 2) << "\" fill=\"none\">\n";
  for (const graph::Wall& w : graph.walls) {
    if (w.floor != floor || w.points.size() < 2) continue;
    out << "<polyline points=\"";
    for (size_t k = 0; k < w.points.size(); ++k) {
      const Vec2 q = l.ToPx(w.points[k]);
      out << (k == 0 ? "" : " ") << core::FormatFixed(q.x(), 2) << "," << core::FormatFixed(q.y(), 2);
    }
    out << "\"/>\n";
  }
  out << "</g>\n";
  out << "<g id=\"portals\" stroke-linecap=\"round\">\n";
  for (const Portal& p : graph.portals) {
    const Region* a = graph.FindRegion(p.a);
    const Region* b = graph.FindRegion(p.b);
    const bool here = (a != nullptr && a->floor == floor) || (b != nullptr && b->floor == floor);
    if (!here || !p.p0.allFinite() || !p.p1.allFinite()) continue;
    const Vec2 q0 = l.ToPx(p.p0), q1 = l.ToPx(p.p1);
    out << "<line class=\"portal " << graph::ToString(p.kind) << "\" id=\"portal-"
        << XmlEscape(p.id) << "\" x1=\"" << core::FormatFixed(q0.x(), 2) << "\" y1=\"" << core::FormatFixed(q0.y(), 2)
        << "\" x2=\"" << core::FormatFixed(q1.x(), 2) << "\" y2=\"" << core::FormatFixed(q1.y(), 2) << "\" stroke=\""
        << Hex(PortalColour(p.kind)) << "\" stroke-width=\"" << core::FormatFixed(std::max(3.0, 0.15 * l.ppm), 2)
        << "\"" << (graph::IsVertical(p.kind) ? " stroke-dasharray=\"6 4\"" : "") << "/>\n";
  }
  out << "</g>\n";
  out << "<g id=\"labels\" font-family=\"sans-serif\" text-anchor=\"middle\" "
         "dominant-baseline=\"middle\" fill=\"#141414\">\n";
  if (options.draw_portal_widths) {
    for (const Portal& p : graph.portals) {
      const Region* a = graph.FindRegion(p.a);
      if (a == nullptr || a->floor != floor || !p.p0.allFinite() || !p.p1.allFinite()) continue;
      const double font = 0.8 * text_px;
      const Vec2 at = LabelPosition(l.ToPx(p.p0), l.ToPx(p.p1), font, 4.0 + 0.1 * l.ppm);
      out << "<text class=\"width\" x=\"" << core::FormatFixed(at.x(), 2) << "\" y=\"" << core::FormatFixed(at.y(), 2)
          << "\" font-size=\"" << core::FormatFixed(0.8 * text_px, 1) << "\" fill=\""
          << Hex(PortalColour(p.kind)) << "\">" << WidthLabel(p.width_m) << "</text>\n";
    }
  }
  if (options.draw_names) {
    for (const Region& r : graph.regions) {
      if (r.floor != floor || !r.task_point.allFinite()) continue;
      const Vec2 at = l.ToPx(r.task_point);
      const bool named = !r.name.empty() && r.name != r.id;
      out << "<text class=\"region-label\" x=\"" << core::FormatFixed(at.x(), 2) << "\" y=\""
          << core::FormatFixed(at.y() - (named ? 0.6 * text_px : 0.0), 2) << "\" font-size=\""
          << core::FormatFixed(text_px, 1) << "\">" << XmlEscape(r.id) << " " << graph::ToString(r.kind)
          << "</text>\n";
      if (named) {
        out << "<text class=\"region-name\" x=\"" << core::FormatFixed(at.x(), 2) << "\" y=\""
            << core::FormatFixed(at.y() + 0.6 * text_px, 2) << "\" font-size=\"" << core::FormatFixed(0.8 * text_px, 1)
            << "\">" << XmlEscape(r.name) << "</text>\n";
      }
    }
  }
  out << "</g>\n</svg>\n";
  return out.str();
}

}  // namespace sketchnav::viz
