// RasterToGraph: load -> classify -> segment -> polygons, portals, task points, walls -> graph.

#include <opencv2/imgproc.hpp>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "raster_input.hpp"
#include "raster_segment.hpp"
#include "sketchnav/core/check.hpp"
#include "sketchnav/graph/naming.hpp"
#include "sketchnav/sketch/classify.hpp"
#include "sketchnav/sketch/sketch.hpp"

namespace sketchnav::sketch {

namespace {

using core::BadInput;
using core::Result;
using core::Vec2;
using graph::SourceFrame;

std::string FormatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

// A pixel-centre contour (OpenCV, row down) as a ring in metres, simplified, counter-clockwise
// when `ccw` (else clockwise). Empty if degenerate.
core::Ring ContourToRing(const std::vector<cv::Point>& contour, const cv::Point& offset,
                         const SourceFrame& frame, double tolerance_m, bool ccw) {
  core::Ring ring;
  ring.reserve(contour.size());
  for (const cv::Point& p : contour) {
    const Vec2 v = frame.PixelToMetres(p.x + offset.x, p.y + offset.y);
    if (!ring.empty() && (ring.back() - v).norm() < 1e-12) continue;
    ring.push_back(v);
  }
  while (ring.size() > 1 && (ring.front() - ring.back()).norm() < 1e-12) ring.pop_back();
  if (ring.size() < 3) return {};
  core::Ring out = tolerance_m > 0.0 ? core::SimplifyRing(ring, tolerance_m) : ring;
  if (!core::IsSimple(out)) {
    // Simplification can fold a narrow part over itself; retry finer, then unsimplified.
    out = core::SimplifyRing(ring, 0.25 * tolerance_m);
    if (!core::IsSimple(out)) out = ring;
  }
  if (std::abs(core::SignedArea(out)) < 1e-12) return {};
  if ((core::SignedArea(out) > 0.0) != ccw) std::reverse(out.begin(), out.end());
  return out;
}

struct RegionPixels {
  cv::Rect box;
  int64_t count = 0;
  cv::Point task_px{-1, -1};
  float task_dt = -1.0f;
};

// One opening: the pixel-edge midpoints between two regions that touch.
struct EdgePoint {
  int a;   // smaller label
  int b;   // larger label
  int y2;  // doubled pixel coordinates of the edge midpoint (row-major order key)
  int x2;
  bool operator<(const EdgePoint& o) const {
    return std::tie(a, b, y2, x2) < std::tie(o.a, o.b, o.y2, o.x2);
  }
};

// Groups the edge points of one region pair [first, last) into openings (edges within one pixel).
std::vector<std::vector<Vec2>> ClusterOpenings(const std::vector<EdgePoint>& pts, size_t first,
                                               size_t last) {
  const size_t n = last - first;
  std::vector<int> parent(n);
  for (size_t i = 0; i < n; ++i) parent[i] = static_cast<int>(i);
  auto find = [&](int x) {
    while (parent[static_cast<size_t>(x)] != x) x = parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
    return x;
  };
  for (size_t i = 0; i < n; ++i) {
    const EdgePoint& p = pts[first + i];
    for (size_t j = i + 1; j < n; ++j) {
      const EdgePoint& q = pts[first + j];
      if (q.y2 > p.y2 + 3) break;  // sorted by y2
      if (std::abs(q.x2 - p.x2) <= 3) {
        const int ri = find(static_cast<int>(i));
        const int rj = find(static_cast<int>(j));
        if (ri != rj) parent[static_cast<size_t>(std::max(ri, rj))] = std::min(ri, rj);
      }
    }
  }
  std::map<int, std::vector<Vec2>> groups;  // keyed by smallest member: deterministic order
  for (size_t i = 0; i < n; ++i) {
    const EdgePoint& p = pts[first + i];
    groups[find(static_cast<int>(i))].push_back(Vec2(0.5 * p.x2, 0.5 * p.y2));
  }
  std::vector<std::vector<Vec2>> out;
  for (auto& [k, v] : groups) out.push_back(std::move(v));
  return out;
}

// Fits the segment across an opening (points in pixel-centre coordinates, col/row): principal
// direction of the edge midpoints, extended by half a pixel at each end (each edge is a pixel
// long). Returns {p0, p1} in pixel coordinates.
std::pair<Vec2, Vec2> FitOpening(const std::vector<Vec2>& pts, const std::vector<Vec2>& along) {
  Vec2 mean = Vec2::Zero();
  for (const Vec2& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (size_t i = 0; i < pts.size(); ++i) {
    const Vec2 d = pts[i] - mean;
    // Each edge is a unit segment along `along[i]`: its own spread is 1/12 px^2.
    cov += d * d.transpose() + along[i] * along[i].transpose() / 12.0;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  Vec2 u = eig.eigenvectors().col(1);
  if (u.x() < 0.0 || (u.x() == 0.0 && u.y() < 0.0)) u = -u;
  double tmin = 1e300;
  double tmax = -1e300;
  for (size_t i = 0; i < pts.size(); ++i) {
    // The edge's own extent along u.
    const double t = (pts[i] - mean).dot(u);
    const double half = 0.5 * std::abs(along[i].dot(u));
    tmin = std::min(tmin, t - half);
    tmax = std::max(tmax, t + half);
  }
  return {mean + tmin * u, mean + tmax * u};
}

}  // namespace

Result<SketchResult> RasterToGraph(const std::string& path, const RasterOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate());
  Result<raster::RasterInput> input_or = raster::LoadRasterInput(path, options);
  if (!input_or.ok()) return input_or.status();
  raster::RasterInput& in = *input_or;
  const int rows = in.grey.rows;
  const int cols = in.grey.cols;
  const double res = in.resolution_m;

  cv::Mat classes;
  raster::Segmentation seg;
  try {
    classes = raster::ClassifyPixels(in.grey, in.rule);
    const int free_px = cv::countNonZero(classes == raster::kFree);
    const int occ_px = cv::countNonZero(classes == raster::kOccupied);
    if (free_px == 0) {
      return BadInput("no free space: every pixel is occupied or unknown (an all-black plan?)")
          .WithFile(path);
    }
    if (occ_px == 0) {
      return BadInput("no walls: no pixel is occupied (an all-white or blank plan?)")
          .WithFile(path);
    }
    seg = raster::SegmentPlan(classes, raster::LeanFreePixels(in.grey, in.rule), res, options);
  } catch (const cv::Exception& e) {
    return core::InternalError(std::string("OpenCV failed while segmenting: ") + e.what())
        .WithFile(path);
  }
  if (seg.region_count == 0) {
    return BadInput("no enclosed region: all free space touches the image border or is smaller "
                    "than min_region_area_m2 (" +
                    FormatNumber(options.min_region_area_m2) + " m^2)")
        .WithFile(path);
  }
  if (seg.region_count > 65535) {
    return BadInput("too many regions (" + std::to_string(seg.region_count) +
                    "); the label image holds at most 65535")
        .WithFile(path);
  }

  SourceFrame frame;
  frame.file = path;
  frame.sha256 = in.sha256;
  frame.kind = "raster";
  frame.resolution_m = res;
  frame.width_px = cols;
  frame.height_px = rows;
  frame.origin = in.origin;
  frame.unit_scale_m = 1.0;

  const int n = seg.region_count;
  // Per-region boxes and task points: the labelled pixel farthest from any unlabelled pixel
  // (walls, pillars, unknown, outside); ties go to the first in row-major order.
  cv::Mat labelled = seg.labels > 0;
  const cv::Mat clearance = raster::ExactDistance(labelled);
  std::vector<RegionPixels> px(static_cast<size_t>(n) + 1);
  std::vector<cv::Point> lo(static_cast<size_t>(n) + 1, cv::Point(cols, rows));
  std::vector<cv::Point> hi(static_cast<size_t>(n) + 1, cv::Point(-1, -1));
  std::vector<EdgePoint> edges;
  for (int r = 0; r < rows; ++r) {
    const int* l = seg.labels.ptr<int>(r);
    const int* below = r + 1 < rows ? seg.labels.ptr<int>(r + 1) : nullptr;
    const float* cl = clearance.ptr<float>(r);
    for (int c = 0; c < cols; ++c) {
      const int k = l[c];
      if (k == 0) continue;
      RegionPixels& rp = px[static_cast<size_t>(k)];
      ++rp.count;
      lo[static_cast<size_t>(k)].x = std::min(lo[static_cast<size_t>(k)].x, c);
      lo[static_cast<size_t>(k)].y = std::min(lo[static_cast<size_t>(k)].y, r);
      hi[static_cast<size_t>(k)].x = std::max(hi[static_cast<size_t>(k)].x, c);
      hi[static_cast<size_t>(k)].y = std::max(hi[static_cast<size_t>(k)].y, r);
      if (cl[c] > rp.task_dt) {
        rp.task_dt = cl[c];
        rp.task_px = cv::Point(c, r);
      }
      if (c + 1 < cols && l[c + 1] != 0 && l[c + 1] != k) {
        edges.push_back({std::min(k, l[c + 1]), std::max(k, l[c + 1]), 2 * r, 2 * c + 1});
      }
      if (below && below[c] != 0 && below[c] != k) {
        edges.push_back({std::min(k, below[c]), std::max(k, below[c]), 2 * r + 1, 2 * c});
      }
    }
  }

  SketchResult result;
  result.stats.width_px = cols;
  result.stats.height_px = rows;
  graph::RegionGraph& g = result.graph;
  graph::Floor floor;
  floor.id = "f0";
  floor.name = "f0";
  floor.frame = frame;
  g.floors.push_back(floor);

  ShapeClassOptions shape;
  shape.min_corridor_elongation = options.min_corridor_elongation;
  shape.max_corridor_width_m = options.max_corridor_width_m;
  shape.min_hall_area_m2 = options.min_hall_area_m2;

  // Region index in g.regions for each label (-1 if the polygon was degenerate).
  std::vector<int> region_of(static_cast<size_t>(n) + 1, -1);
  for (int k = 1; k <= n; ++k) {
    const cv::Rect box(lo[static_cast<size_t>(k)], hi[static_cast<size_t>(k)] + cv::Point(1, 1));
    // One pixel of padding so that contours never touch the ROI edge.
    const cv::Rect padded = (box - cv::Point(1, 1) + cv::Size(2, 2)) & cv::Rect(0, 0, cols, rows);
    cv::Mat mask = seg.labels(padded) == k;
    std::vector<std::vector<cv::Point>> contours;
    std::vector<cv::Vec4i> hierarchy;
    cv::findContours(mask, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE);
    int outer = -1;
    double best = -1.0;
    for (size_t i = 0; i < contours.size(); ++i) {
      if (hierarchy[i][3] >= 0) continue;
      const double a = std::abs(cv::contourArea(contours[i])) + contours[i].size();
      if (a > best) {
        best = a;
        outer = static_cast<int>(i);
      }
    }
    if (outer < 0) continue;
    graph::Region region;
    region.polygon.outer = ContourToRing(contours[static_cast<size_t>(outer)], padded.tl(), frame,
                                         options.simplify_tolerance_m, true);
    if (region.polygon.outer.size() < 3) {
      result.warnings.push_back("a region of " + std::to_string(px[static_cast<size_t>(k)].count) +
                                " px has a degenerate outline and was left out");
      continue;
    }
    for (int h = hierarchy[static_cast<size_t>(outer)][2]; h >= 0;
         h = hierarchy[static_cast<size_t>(h)][0]) {
      const std::vector<cv::Point>& hc = contours[static_cast<size_t>(h)];
      // Holes of a few pixels (noise) are not worth a ring.
      if (std::abs(cv::contourArea(hc)) * res * res < 4.0 * res * res + 1e-12 &&
          hc.size() < 8) {
        continue;
      }
      core::Ring ring = ContourToRing(hc, padded.tl(), frame, options.simplify_tolerance_m, false);
      if (ring.size() >= 3) region.polygon.holes.push_back(std::move(ring));
    }
    const RegionPixels& rp = px[static_cast<size_t>(k)];
    region.task_point = frame.PixelToMetres(rp.task_px.x, rp.task_px.y);
    if (!core::PolygonContains(region.polygon, region.task_point)) {
      region.task_point = core::PoleOfInaccessibility(region.polygon, std::max(res, 0.05));
    }
    region.area_m2 = core::Area(region.polygon);
    region.kind = ClassifyByShape(region.polygon, shape);
    region.floor = floor.id;
    region.id = "r" + std::to_string(g.regions.size() + 1);
    region.name = region.id;
    region_of[static_cast<size_t>(k)] = static_cast<int>(g.regions.size());
    g.regions.push_back(std::move(region));
  }
  if (g.regions.empty()) {
    return BadInput("no enclosed region: every region outline is degenerate").WithFile(path);
  }

  // Portals: one per opening between two regions; openings narrower than min_door_width_m are
  // cracks in a wall (broken SLAM walls), not doors.
  std::sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j].a == edges[i].a && edges[j].b == edges[i].b) ++j;
    const int ra = region_of[static_cast<size_t>(edges[i].a)];
    const int rb = region_of[static_cast<size_t>(edges[i].b)];
    if (ra >= 0 && rb >= 0) {
      for (const std::vector<Vec2>& opening : ClusterOpenings(edges, i, j)) {
        std::vector<Vec2> along;
        along.reserve(opening.size());
        for (const Vec2& p : opening) {
          // A vertical edge (between horizontal neighbours) has a fractional column.
          const bool vertical = std::abs(p.x() - std::round(p.x())) > 0.25;
          along.push_back(vertical ? Vec2(0.0, 1.0) : Vec2(1.0, 0.0));
        }
        const auto [q0, q1] = FitOpening(opening, along);
        const double width = (q1 - q0).norm() * res;
        if (width < options.min_door_width_m) continue;
        graph::Portal portal;
        portal.a = g.regions[static_cast<size_t>(ra)].id;
        portal.b = g.regions[static_cast<size_t>(rb)].id;
        portal.kind = width <= options.max_door_width_m ? graph::PortalKind::kDoor
                                                        : graph::PortalKind::kOpening;
        portal.p0 = frame.PixelToMetres(q0.x(), q0.y());
        portal.p1 = frame.PixelToMetres(q1.x(), q1.y());
        portal.width_m = width;
        portal.floors = {floor.id};
        portal.id = "d" + std::to_string(g.portals.size() + 1);
        g.portals.push_back(std::move(portal));
      }
    }
    i = j;
  }

  if (options.export_walls) {
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(seg.walls, contours, cv::RETR_LIST, cv::CHAIN_APPROX_SIMPLE);
    const double eps_px = std::max(options.simplify_tolerance_m / res, 0.5);
    for (const auto& contour : contours) {
      std::vector<cv::Point> simple;
      cv::approxPolyDP(contour, simple, eps_px, true);
      if (simple.size() < 2) continue;
      graph::Wall wall;
      wall.floor = floor.id;
      for (const cv::Point& p : simple) wall.points.push_back(frame.PixelToMetres(p.x, p.y));
      if (simple.size() > 2) wall.points.push_back(wall.points.front());
      g.walls.push_back(std::move(wall));
    }
  }

  // Stable names, then the label image in the renamed order (regions are matched by task point,
  // which is unique per region).
  std::vector<Vec2> task_before;
  for (const graph::Region& r : g.regions) task_before.push_back(r.task_point);
  graph::AssignStableIds(g);
  std::vector<int> new_index(g.regions.size(), -1);
  for (size_t old = 0; old < task_before.size(); ++old) {
    for (size_t now = 0; now < g.regions.size(); ++now) {
      if (g.regions[now].task_point == task_before[old]) {
        new_index[old] = static_cast<int>(now);
        break;
      }
    }
    SKETCHNAV_CHECK(new_index[old] >= 0);
  }
  std::vector<uint16_t> lut(static_cast<size_t>(n) + 1, 0);
  for (int k = 1; k <= n; ++k) {
    const int ri = region_of[static_cast<size_t>(k)];
    if (ri >= 0) lut[static_cast<size_t>(k)] = static_cast<uint16_t>(new_index[static_cast<size_t>(ri)] + 1);
  }
  result.labels.width = cols;
  result.labels.height = rows;
  result.labels.pixels.resize(static_cast<size_t>(rows) * cols);
  for (int r = 0; r < rows; ++r) {
    const int* l = seg.labels.ptr<int>(r);
    uint16_t* o = result.labels.pixels.data() + static_cast<size_t>(r) * cols;
    for (int c = 0; c < cols; ++c) o[c] = lut[static_cast<size_t>(l[c])];
  }
  return result;
}

}  // namespace sketchnav::sketch
