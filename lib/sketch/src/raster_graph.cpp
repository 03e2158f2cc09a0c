// RasterToGraph: load -> classify -> segment -> laser fans joined -> polygons, portals, task
// points, walls -> graph.

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "raster_input.hpp"
#include "raster_segment.hpp"
#include "repair.hpp"
#include "sketchnav/core/check.hpp"
#include "sketchnav/graph/naming.hpp"
#include "sketchnav/graph/validate.hpp"
#include "sketchnav/graph/walls.hpp"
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

// Makes every region's pixel set well-composed: no 2x2 block holds two pixels of one region on a
// diagonal with the other two pixels not of that region (their outlines would touch at the
// corner, and a polygon through it is not simple). A diagonal pair gets a bridging pixel from
// label 0 where one is free, else one of its pixels drops to 0. Repeats until none is left.
void MakeWellComposed(cv::Mat& labels) {
  const int rows = labels.rows;
  const int cols = labels.cols;
  // Pixels dropped to 0 are marked -1 meanwhile and never filled again, so each pixel changes at
  // most twice.
  bool changed = true;
  bool any_dropped = false;
  while (changed) {
    changed = false;
    for (int r = 0; r + 1 < rows; ++r) {
      int* up = labels.ptr<int>(r);
      int* dn = labels.ptr<int>(r + 1);
      for (int c = 0; c + 1 < cols; ++c) {
        // Diagonal (r, c)-(r+1, c+1) of one region, the other two pixels not of it; then the
        // diagonal (r, c+1)-(r+1, c).
        for (int diag = 0; diag < 2; ++diag) {
          int& a = diag == 0 ? up[c] : up[c + 1];
          int& d = diag == 0 ? dn[c + 1] : dn[c];
          int& b = diag == 0 ? up[c + 1] : up[c];
          int& e = diag == 0 ? dn[c] : dn[c + 1];
          if (a <= 0 || a != d || b == a || e == a) continue;
          if (b == 0) {
            b = a;
          } else if (e == 0) {
            e = a;
          } else {
            d = -1;
            any_dropped = true;
          }
          changed = true;
        }
      }
    }
  }
  if (any_dropped) labels.setTo(0, labels < 0);
}

// The outlines of every region of a well-composed label image (CV_32S, 0 = none) along pixel
// edges: for each label, its closed loops with the region on the left, as pixel-corner
// coordinates (corner (x, y) is the top-left corner of pixel (x, y)), one vertex per turn. Outer
// loops are counter-clockwise in the graph frame (y up), holes clockwise. O(pixels).
std::vector<std::vector<std::vector<cv::Point>>> TraceRegionLoops(const cv::Mat& labels, int n) {
  const int rows = labels.rows;
  const int cols = labels.cols;
  SKETCHNAV_CHECK(labels.isContinuous());
  const int* lab = labels.ptr<int>(0);
  // Label of pixel (x, y) (image coordinates; 0 outside the image).
  auto at = [&](int x, int y) {
    return (x < 0 || y < 0 || x >= cols || y >= rows) ? 0 : lab[static_cast<size_t>(y) * cols + x];
  };
  // Visited edges: bit d of pixel p = the edge traversed in direction d with p on its left.
  std::vector<uint8_t> visited(static_cast<size_t>(rows) * cols, 0);
  // Directions (screen coordinates, y down): 0 +x, 1 +y, 2 -x, 3 -y; the region is on the
  // screen-left of each edge, so outer loops run counter-clockwise as drawn.
  static const int kDx[4] = {1, 0, -1, 0};
  static const int kDy[4] = {0, 1, 0, -1};
  std::vector<std::vector<std::vector<cv::Point>>> loops(static_cast<size_t>(n) + 1);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const int k = at(c, r);
      if (k <= 0) continue;
      // The four edges of pixel (c, r) with the pixel on their left: bottom (+x from (c, r+1)),
      // left (+y from (c, r)), top (-x from (c+1, r)), right (-y from (c+1, r+1)).
      const int sx[4] = {c, c, c + 1, c + 1};
      const int sy[4] = {r + 1, r, r, r + 1};
      const int ox[4] = {c, c - 1, c, c + 1};  // the pixel across each edge
      const int oy[4] = {r + 1, r, r - 1, r};
      for (int d0 = 0; d0 < 4; ++d0) {
        if (visited[static_cast<size_t>(r) * cols + c] & (1u << d0)) continue;
        if (at(ox[d0], oy[d0]) == k) continue;
        std::vector<cv::Point> loop;
        int x = sx[d0];
        int y = sy[d0];
        int d = d0;
        const int x0 = x;
        const int y0 = y;
        while (true) {
          // Mark the edge (x, y) -> (x, y) + d through its left pixel.
          int px = 0;
          int py = 0;
          switch (d) {
            case 0:
              px = x;
              py = y - 1;
              break;
            case 1:
              px = x;
              py = y;
              break;
            case 2:
              px = x - 1;
              py = y;
              break;
            default:
              px = x - 1;
              py = y - 1;
              break;
          }
          visited[static_cast<size_t>(py) * cols + px] |= static_cast<uint8_t>(1u << d);
          x += kDx[d];
          y += kDy[d];
          // Next direction at vertex (x, y): pixels ahead-left and ahead-right.
          int alx = 0, aly = 0, arx = 0, ary = 0;
          switch (d) {
            case 0:
              alx = x;
              aly = y - 1;
              arx = x;
              ary = y;
              break;
            case 1:
              alx = x;
              aly = y;
              arx = x - 1;
              ary = y;
              break;
            case 2:
              alx = x - 1;
              aly = y;
              arx = x - 1;
              ary = y - 1;
              break;
            default:
              alx = x - 1;
              aly = y - 1;
              arx = x;
              ary = y - 1;
              break;
          }
          int nd = d;
          if (at(alx, aly) != k) {
            nd = (d + 3) % 4;  // turn left
          } else if (at(arx, ary) == k) {
            nd = (d + 1) % 4;  // turn right
          }
          if (nd != d) loop.emplace_back(x, y);
          d = nd;
          if (x == x0 && y == y0 && d == d0) break;
        }
        loops[static_cast<size_t>(k)].push_back(std::move(loop));
      }
    }
  }
  return loops;
}

// A pixel-corner loop as a ring in metres (corner (x, y) is at pixel coordinates x - 1/2,
// y - 1/2).
core::Ring LoopToRing(const std::vector<cv::Point>& loop, const SourceFrame& frame) {
  core::Ring ring;
  ring.reserve(loop.size());
  for (const cv::Point& p : loop) ring.push_back(frame.PixelToMetres(p.x - 0.5, p.y - 0.5));
  return ring;
}

// True if `outer` and `holes` form a valid polygon: every ring simple, holes strictly inside the
// outer ring, no two rings touching or crossing.
bool PolygonIsValid(const core::Ring& outer, const std::vector<core::Ring>& holes) {
  if (!core::IsSimple(outer)) return false;
  std::vector<const core::Ring*> rings = {&outer};
  for (const core::Ring& h : holes) {
    if (!core::IsSimple(h) || !core::RingContains(outer, h.front())) return false;
    rings.push_back(&h);
  }
  for (size_t i = 0; i < rings.size(); ++i) {
    const core::Ring& a = *rings[i];
    const core::Box2 ba = core::BoundingBox(a);
    for (size_t j = i + 1; j < rings.size(); ++j) {
      const core::Ring& b = *rings[j];
      const core::Box2 bb = core::BoundingBox(b);
      if (bb.min.x() > ba.max.x() || bb.max.x() < ba.min.x() || bb.min.y() > ba.max.y() ||
          bb.max.y() < ba.min.y()) {
        continue;
      }
      for (size_t p = 0; p < a.size(); ++p) {
        const core::Vec2& a0 = a[p];
        const core::Vec2& a1 = a[(p + 1) % a.size()];
        for (size_t q = 0; q < b.size(); ++q) {
          if (core::SegmentsIntersect(a0, a1, b[q], b[(q + 1) % b.size()])) return false;
        }
      }
    }
  }
  return true;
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
    while (parent[static_cast<size_t>(x)] != x)
      x = parent[static_cast<size_t>(x)] =
          parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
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

// Moves an axis-parallel portal (p0, p1 in pixel-centre coordinates, col/row) across its opening
// by at most `max_shift` pixels to the pixel line where the run of pixels of regions a and b
// through the portal's middle is shortest (the door's narrowest line: its jambs), and sets the
// portal to that run. Diagonal portals and lines whose middle pixel is not in a or b are left
// alone. Ties go to the line nearest the original, then the lower index.
void SnapToNarrowest(const cv::Mat& labels, int a, int b, int max_shift, Vec2* p0, Vec2* p1) {
  const Vec2 d = *p1 - *p0;
  const double len = d.norm();
  if (len <= 0.0) return;
  const bool vertical = std::abs(d.x()) < 1e-9;
  const bool horizontal = std::abs(d.y()) < 1e-9;
  if (!vertical && !horizontal) return;
  const Vec2 mid = 0.5 * (*p0 + *p1);
  // Along: the coordinate that varies on the portal; across: the fixed one.
  const double across = vertical ? mid.x() : mid.y();
  const int along_mid = static_cast<int>(std::floor((vertical ? mid.y() : mid.x()) + 0.5));
  const int along_size = vertical ? labels.rows : labels.cols;
  const int across_size = vertical ? labels.cols : labels.rows;
  auto in_ab = [&](int line, int t) {
    const int k = vertical ? labels.at<int>(t, line) : labels.at<int>(line, t);
    return k == a || k == b;
  };
  int best_len = static_cast<int>(std::lround(len)) + 1;
  int best_line = -1, best_lo = 0, best_hi = 0;
  double best_off = 1e300;
  const int first = static_cast<int>(std::floor(across)) - max_shift;
  const int last = static_cast<int>(std::ceil(across)) + max_shift;
  for (int line = std::max(0, first); line <= std::min(across_size - 1, last); ++line) {
    if (along_mid < 0 || along_mid >= along_size || !in_ab(line, along_mid)) continue;
    int lo = along_mid;
    int hi = along_mid;
    while (lo > 0 && in_ab(line, lo - 1)) --lo;
    while (hi + 1 < along_size && in_ab(line, hi + 1)) ++hi;
    const int run = hi - lo + 1;
    const double off = std::abs(line - across);
    if (run < best_len || (run == best_len && off < best_off)) {
      best_len = run;
      best_line = line;
      best_lo = lo;
      best_hi = hi;
      best_off = off;
    }
  }
  if (best_line < 0 || best_len >= static_cast<int>(std::lround(len))) return;
  if (vertical) {
    *p0 = Vec2(best_line, best_lo - 0.5);
    *p1 = Vec2(best_line, best_hi + 0.5);
  } else {
    *p0 = Vec2(best_lo - 0.5, best_line);
    *p1 = Vec2(best_hi + 0.5, best_line);
  }
}

// True if the drawing shows a door symbol at the opening from `q0` to `q1` (pixel-centre
// coordinates, col/row): a swing arc (a quarter circle about one jamb through the other, radius
// the opening's width; or two of half the width, a double door) or a leaf (a thin straight line
// from one jamb, square to the opening, as long as the opening is wide, ending free), on either
// side. Symbols are drawn at a wall face, anywhere from the portal line to a wall thickness away
// (`wall_px`), so each hinge is tried at every offset up to it. `ink` is CV_8U 0/255 (the plan's
// occupied pixels as drawn); a sample counts as inked with ink within one pixel.
bool DoorSymbolAt(const cv::Mat& ink, const Vec2& q0, const Vec2& q1, int wall_px) {
  const Vec2 d = q1 - q0;
  const double w = d.norm();
  if (w < 4.0) return false;
  const Vec2 n(-d.y() / w, d.x() / w);
  auto inked = [&](const Vec2& p) {
    const int c = static_cast<int>(std::lround(p.x()));
    const int r = static_cast<int>(std::lround(p.y()));
    for (int dr = -1; dr <= 1; ++dr) {
      if (r + dr < 0 || r + dr >= ink.rows) continue;
      const uint8_t* row = ink.ptr<uint8_t>(r + dr);
      for (int dc = -1; dc <= 1; ++dc) {
        if (c + dc >= 0 && c + dc < ink.cols && row[c + dc]) return true;
      }
    }
    return false;
  };
  auto bare = [&](const Vec2& p) {
    const int c = static_cast<int>(std::lround(p.x()));
    const int r = static_cast<int>(std::lround(p.y()));
    return c < 0 || r < 0 || c >= ink.cols || r >= ink.rows || !ink.ptr<uint8_t>(r)[c];
  };
  // Share of the arc about `h` from h + radius * out to h + radius * along (angles 10-80 degrees:
  // the ends touch the leaf and the wall).
  const int steps = std::max(8, static_cast<int>(std::ceil(w)));
  auto arc_share = [&](const Vec2& h, const Vec2& out, const Vec2& along, double radius) {
    int hit = 0;
    for (int i = 0; i <= steps; ++i) {
      const double a = (10.0 + 70.0 * i / steps) * M_PI / 180.0;
      hit += inked(h + radius * (std::cos(a) * out + std::sin(a) * along)) ? 1 : 0;
    }
    return static_cast<double>(hit) / (steps + 1);
  };
  // A leaf: inked along h + f w out for f in [0.15, 0.95], no ink two pixels to either side over
  // its first two thirds (a thin line, not a wall), and none a fifth of a width past its end.
  auto leaf = [&](const Vec2& h, const Vec2& out, const Vec2& along) {
    int hit = 0;
    int thin = 0;
    int thin_n = 0;
    for (int i = 0; i <= steps; ++i) {
      const double f = 0.15 + 0.8 * i / steps;
      const Vec2 p = h + f * w * out;
      hit += inked(p) ? 1 : 0;
      if (f <= 0.7) {
        ++thin_n;
        thin += (bare(p + 2.5 * along) && bare(p - 2.5 * along)) ? 1 : 0;
      }
    }
    return 10 * hit >= 9 * (steps + 1) && 10 * thin >= 9 * thin_n && bare(h + 1.2 * w * out) &&
           bare(h + 1.2 * w * out + along) && bare(h + 1.2 * w * out - along);
  };
  for (int hinge = 0; hinge < 2; ++hinge) {
    const Vec2 h0 = hinge == 0 ? q0 : q1;
    const Vec2 along = hinge == 0 ? Vec2(d / w) : Vec2(-d / w);
    for (const double side : {1.0, -1.0}) {
      const Vec2 out = side * n;
      for (int off = 0; off <= wall_px + 1; ++off) {
        const Vec2 h = h0 + static_cast<double>(off) * out;
        if (arc_share(h, out, along, w) >= 0.7) return true;
        if (arc_share(h, out, along, 0.5 * w) >= 0.7 &&
            arc_share(h + w * along, out, -along, 0.5 * w) >= 0.7) {
          return true;
        }
        if (leaf(h, out, along)) return true;
      }
    }
  }
  return false;
}

// An opening between regions a and b (indices into the graph's regions), with two segments
// across it in pixel-centre coordinates (col/row): moved to its narrowest cross-section, and
// fitted to the pixel boundary between the two regions.
struct PortalCandidate {
  int a = -1;
  int b = -1;
  Vec2 snap0, snap1;
  Vec2 fit0, fit1;
};

// Where a candidate's portal goes: its segment in pixel-centre coordinates (col/row), and its
// clear width in pixels (the segment's length; the narrowest cross-section's where the segment
// had to be clipped).
struct PlacedPortal {
  Vec2 q0, q1;
  double width_px = 0.0;
};

struct PortalPlacement {
  std::vector<std::optional<PlacedPortal>> placed;  ///< One per candidate; nullopt: no portal.
  int without_portal = 0;                           ///< Candidates left without one.
  std::vector<std::string> warnings;
};

// Places each candidate portal on the shared boundary of its regions' final polygons, so the
// graph passes validation's portal rule (within `rule_tol_m`) by construction, with a margin.
// Regions whose simplified outline leaves a candidate off the boundary either way take their
// exact outline `exact[i]` first; then each candidate takes the snapped segment where it lies on
// both boundaries, else the fitted one, else the longest part of the fitted one that does (a
// diagonal opening whose staircase boundary strays from any straight line by more than the
// tolerance on a coarse grid) when it is at least half the opening, else none (an opening around
// a corner), which is reported in one warning line.
PortalPlacement PlacePortals(const SourceFrame& frame, const std::vector<PortalCandidate>& cands,
                             const std::vector<core::Polygon>& exact, double rule_tol_m,
                             graph::RegionGraph& g) {
  const double tol = 0.9 * rule_tol_m;
  auto metres = [&](const Vec2& q) { return frame.PixelToMetres(q.x(), q.y()); };
  auto polygon = [&](int r) -> const core::Polygon& {
    return g.regions[static_cast<size_t>(r)].polygon;
  };
  auto fits = [&](const PortalCandidate& c, bool snapped) {
    return SegmentOnBoundaries(metres(snapped ? c.snap0 : c.fit0),
                               metres(snapped ? c.snap1 : c.fit1), polygon(c.a), polygon(c.b), tol);
  };
  std::vector<bool> revert(g.regions.size(), false);
  for (const PortalCandidate& c : cands) {
    if (!fits(c, true) && !fits(c, false)) {
      revert[static_cast<size_t>(c.a)] = true;
      revert[static_cast<size_t>(c.b)] = true;
    }
  }
  for (size_t i = 0; i < g.regions.size(); ++i) {
    if (revert[i]) g.regions[i].polygon = exact[i];
  }
  PortalPlacement out;
  std::vector<Vec2> dropped;
  for (const PortalCandidate& c : cands) {
    const double width_px = (c.snap1 - c.snap0).norm();
    std::optional<PlacedPortal> placed;
    if (fits(c, true)) {
      placed = PlacedPortal{c.snap0, c.snap1, width_px};
    } else if (fits(c, false)) {
      placed = PlacedPortal{c.fit0, c.fit1, (c.fit1 - c.fit0).norm()};
    } else if (const auto part = LongestPartOnBoundaries(metres(c.fit0), metres(c.fit1),
                                                         polygon(c.a), polygon(c.b), tol);
               part && 2.0 * (part->second - part->first).norm() >=
                           (metres(c.fit1) - metres(c.fit0)).norm()) {
      placed = PlacedPortal{frame.MetresToPixel(part->first), frame.MetresToPixel(part->second),
                            width_px};
    } else {
      dropped.push_back(metres(0.5 * (c.fit0 + c.fit1)));
    }
    out.placed.push_back(placed);
  }
  out.without_portal = static_cast<int>(dropped.size());
  if (!dropped.empty()) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "(%.2f, %.2f)", dropped[0].x(), dropped[0].y());
    out.warnings.push_back(std::to_string(dropped.size()) +
                           (dropped.size() == 1 ? " opening" : " openings") +
                           " between regions left without a portal: no straight segment across "
                           "it follows the regions' shared boundary (first at " +
                           buf + ")");
  }
  return out;
}

// Distance between segments [a, b] and [c, d]: 0 when they cross.
double SegmentDistance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  if (core::SegmentsIntersect(a, b, c, d)) return 0.0;
  return std::min({core::PointSegmentDistance(a, c, d), core::PointSegmentDistance(b, c, d),
                   core::PointSegmentDistance(c, a, b), core::PointSegmentDistance(d, a, b)});
}

// Ids of the portals whose opening (the middle 80 % of the segment) passes within `tol` of a wall
// line: obstacles across a doorway (a chair, a door half closed, noise) that plans treat as
// obstacles.
std::vector<std::string> PortalsAcrossWalls(const graph::RegionGraph& g, double tol) {
  graph::WallSegmentIndex index;
  for (const graph::Wall& w : g.walls) {
    for (size_t i = 0; i + 1 < w.points.size(); ++i) index.Add({w.points[i], w.points[i + 1]});
  }
  std::vector<std::string> out;
  for (const graph::Portal& p : g.portals) {
    if (graph::IsVertical(p.kind)) continue;
    const Vec2 a = p.p0 + 0.1 * (p.p1 - p.p0);
    const Vec2 b = p.p0 + 0.9 * (p.p1 - p.p0);
    core::Box2 box;
    box.Extend(a);
    box.Extend(b);
    for (const int i : index.Near(box.Inflated(tol))) {
      const graph::WallSegment& s = index.segments()[static_cast<size_t>(i)];
      if (SegmentDistance(a, b, s.a, s.b) <= tol) {
        out.push_back(p.id);
        break;
      }
    }
  }
  return out;
}

// One opening between two regions of a label image: its segments across, as in PortalCandidate
// (pixel-centre coordinates, col/row), and its length in pixel edges.
struct LabelOpening {
  int a = 0;  // smaller label
  int b = 0;  // larger label
  Vec2 snap0, snap1;
  Vec2 fit0, fit1;
  int edges = 0;
};

// Every opening between two regions of `labels` (CV_32S, 0 = none), by label pair and then by
// first edge: the pixel edges between 4-neighbours of two labels, grouped into openings
// (ClusterOpenings), each with the segment fitted to it (FitOpening) and that segment moved to
// the opening's narrowest cross-section within `max_snap_px` (SnapToNarrowest).
std::vector<LabelOpening> FindOpenings(const cv::Mat& labels, int max_snap_px) {
  std::vector<EdgePoint> edges;
  for (int r = 0; r < labels.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    const int* below = r + 1 < labels.rows ? labels.ptr<int>(r + 1) : nullptr;
    for (int c = 0; c < labels.cols; ++c) {
      const int k = l[c];
      if (k == 0) continue;
      if (c + 1 < labels.cols && l[c + 1] != 0 && l[c + 1] != k) {
        edges.push_back({std::min(k, l[c + 1]), std::max(k, l[c + 1]), 2 * r, 2 * c + 1});
      }
      if (below && below[c] != 0 && below[c] != k) {
        edges.push_back({std::min(k, below[c]), std::max(k, below[c]), 2 * r + 1, 2 * c});
      }
    }
  }
  std::sort(edges.begin(), edges.end());
  std::vector<LabelOpening> out;
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j].a == edges[i].a && edges[j].b == edges[i].b) ++j;
    for (const std::vector<Vec2>& opening : ClusterOpenings(edges, i, j)) {
      std::vector<Vec2> along;
      along.reserve(opening.size());
      for (const Vec2& p : opening) {
        // A vertical edge (between horizontal neighbours) has a fractional column.
        const bool vertical = std::abs(p.x() - std::round(p.x())) > 0.25;
        along.push_back(vertical ? Vec2(0.0, 1.0) : Vec2(1.0, 0.0));
      }
      LabelOpening o;
      o.a = edges[i].a;
      o.b = edges[i].b;
      o.edges = static_cast<int>(opening.size());
      std::tie(o.fit0, o.fit1) = FitOpening(opening, along);
      o.snap0 = o.fit0;
      o.snap1 = o.fit1;
      SnapToNarrowest(labels, o.a, o.b, max_snap_px, &o.snap0, &o.snap1);
      out.push_back(o);
    }
    i = j;
  }
  return out;
}

// Union-find over labels; the lowest label of a set is its root (deterministic).
struct LabelSets {
  std::vector<int> parent;

  explicit LabelSets(int n) : parent(static_cast<size_t>(n) + 1) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  int Find(int x) {
    while (parent[static_cast<size_t>(x)] != x) {
      parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
      x = parent[static_cast<size_t>(x)];
    }
    return x;
  }
  bool Unite(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a == b) return false;
    parent[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
    return true;
  }
};

// What JoinFans did: regions merged into a neighbour, regions dropped.
struct FanJoin {
  int merged = 0;
  int dropped = 0;
};

// Laser fans: the wedges of free space a laser sees through a gap (a door ajar, a window, a
// crack between furniture) become regions of their own that only an opening narrower than
// `min_door_width_m` joins to the rest, so no portal reaches them. Regions joined by door-wide
// openings (`openings`, of `seg.labels`) form groups; every group but the largest (by area)
// whose regions are all at most `max_fan_width_m` wide at their widest (twice the largest
// distance from a pixel to the region's edge, plus one pixel) goes with the region beyond its
// longest opening to another group: the fan stays with the room it opens from, and the graph
// stays connected. Repeated until no such group is left (each round joins every such group to
// another, so few rounds). A group left with no opening to another group that is narrower than
// `min_door_width_m` everywhere (a bundle of single rays) or no larger than a square of
// `max_fan_width_m` (a sliver of a fan), both cut off by unknown cracks, is dropped. Wider and
// larger groups without a door-wide opening are kept: rooms the map shows no way into. The labels
// are renumbered by first pixel in row-major order and `seg.region_count` updated.
// O(pixels + openings) per round.
FanJoin JoinFans(const std::vector<LabelOpening>& openings, double res, const RasterOptions& o,
                 raster::Segmentation& seg) {
  FanJoin out;
  const int n = seg.region_count;
  cv::Mat& labels = seg.labels;
  const int rows = labels.rows;
  const int cols = labels.cols;
  if (n <= 1 || o.max_fan_width_m <= 0.0) return out;
  SKETCHNAV_CHECK(labels.isContinuous());
  int* lp = labels.ptr<int>(0);
  const size_t npx = static_cast<size_t>(rows) * static_cast<size_t>(cols);
  std::vector<int64_t> area(static_cast<size_t>(n) + 1, 0);
  for (size_t i = 0; i < npx; ++i) ++area[static_cast<size_t>(lp[i])];
  std::vector<uint8_t> door(openings.size(), 0);
  for (size_t i = 0; i < openings.size(); ++i) {
    door[i] = (openings[i].snap1 - openings[i].snap0).norm() * res >= o.min_door_width_m;
  }
  // Groups of the merged regions `regions` (door-wide openings join them) and their count.
  LabelSets regions(n);
  auto groups = [&]() {
    LabelSets g = regions;
    for (size_t i = 0; i < openings.size(); ++i) {
      if (door[i]) g.Unite(openings[i].a, openings[i].b);
    }
    int count = 0;
    for (int k = 1; k <= n; ++k) count += area[static_cast<size_t>(k)] > 0 && g.Find(k) == k;
    return std::make_pair(g, count);
  };
  auto [first_groups, first_count] = groups();
  if (first_count <= 1) return out;
  // The largest group (by area; ties: the lowest label) is the building; fans join it or others.
  int main_label = 0;
  {
    std::vector<int64_t> group_area(static_cast<size_t>(n) + 1, 0);
    for (int k = 1; k <= n; ++k) {
      group_area[static_cast<size_t>(first_groups.Find(k))] += area[static_cast<size_t>(k)];
    }
    for (int k = 1; k <= n; ++k) {
      if (group_area[static_cast<size_t>(k)] > group_area[static_cast<size_t>(main_label)]) {
        main_label = k;
      }
    }
  }

  // Widest point of each region, in pixels: the clearance to the region's edge (distance to the
  // nearest pixel that is not inside the same region with all four neighbours), doubled, plus
  // the edge pixel. One distance transform over the pixels of the regions outside the largest
  // group (their bounding box).
  std::vector<double> width_px(static_cast<size_t>(n) + 1, 0.0);
  {
    const int main_group = first_groups.Find(main_label);
    std::vector<uint8_t> in_main(static_cast<size_t>(n) + 1, 1);
    for (int k = 1; k <= n; ++k) {
      in_main[static_cast<size_t>(k)] = first_groups.Find(k) == main_group ? 1 : 0;
    }
    int r0 = rows, r1 = -1, c0 = cols, c1 = -1;
    for (int r = 0; r < rows; ++r) {
      const int* l = labels.ptr<int>(r);
      for (int c = 0; c < cols; ++c) {
        if (in_main[static_cast<size_t>(l[c])]) continue;
        r0 = std::min(r0, r);
        r1 = std::max(r1, r);
        c0 = std::min(c0, c);
        c1 = std::max(c1, c);
      }
    }
    if (r1 < 0) return out;
    const cv::Rect box(c0, r0, c1 - c0 + 1, r1 - r0 + 1);
    cv::Mat inner(box.size(), CV_8U, cv::Scalar(0));
    for (int r = r0; r <= r1; ++r) {
      const int* l = labels.ptr<int>(r);
      const int* up = r > 0 ? labels.ptr<int>(r - 1) : nullptr;
      const int* down = r + 1 < rows ? labels.ptr<int>(r + 1) : nullptr;
      uint8_t* m = inner.ptr<uint8_t>(r - r0);
      for (int c = c0; c <= c1; ++c) {
        const int k = l[c];
        const bool inside = k != 0 && up && down && c > 0 && c + 1 < cols && up[c] == k &&
                            down[c] == k && l[c - 1] == k && l[c + 1] == k;
        m[c - c0] = inside ? 255 : 0;
      }
    }
    const cv::Mat dt = raster::ExactDistance(inner);
    for (int r = r0; r <= r1; ++r) {
      const int* l = labels.ptr<int>(r);
      const float* d = dt.ptr<float>(r - r0);
      for (int c = c0; c <= c1; ++c) {
        if (l[c] == 0) continue;
        double& w = width_px[static_cast<size_t>(l[c])];
        w = std::max(w, 2.0 * d[c - c0] + 1.0);
      }
    }
  }
  const double max_fan_px = o.max_fan_width_m / res;

  // Per group: a region wider than a fan, a region at least door-wide, an opening to another
  // group; its area.
  std::vector<uint8_t> wide(static_cast<size_t>(n) + 1, 0);
  std::vector<int64_t> group_px(static_cast<size_t>(n) + 1, 0);
  std::vector<uint8_t> door_wide(static_cast<size_t>(n) + 1, 0);
  std::vector<uint8_t> open(static_cast<size_t>(n) + 1, 0);
  auto describe = [&](LabelSets& g) {
    std::fill(wide.begin(), wide.end(), 0);
    std::fill(door_wide.begin(), door_wide.end(), 0);
    std::fill(group_px.begin(), group_px.end(), 0);
    std::fill(open.begin(), open.end(), 0);
    for (int k = 1; k <= n; ++k) {
      if (area[static_cast<size_t>(k)] == 0) continue;
      const size_t root = static_cast<size_t>(g.Find(k));
      wide[root] |= width_px[static_cast<size_t>(k)] > max_fan_px ? 1 : 0;
      door_wide[root] |= width_px[static_cast<size_t>(k)] * res >= o.min_door_width_m ? 1 : 0;
      group_px[root] += area[static_cast<size_t>(k)];
    }
    for (const LabelOpening& op : openings) {
      const int ga = g.Find(op.a);
      const int gb = g.Find(op.b);
      if (ga != gb) open[static_cast<size_t>(ga)] = open[static_cast<size_t>(gb)] = 1;
    }
  };

  // Rounds: every fan group joins the group beyond its longest opening.
  std::vector<int> best(static_cast<size_t>(n) + 1, -1);
  while (true) {
    auto [g, count] = groups();
    if (count <= 1) break;
    const int main_group = g.Find(main_label);
    describe(g);
    std::fill(best.begin(), best.end(), -1);
    for (size_t i = 0; i < openings.size(); ++i) {
      const int ga = g.Find(openings[i].a);
      const int gb = g.Find(openings[i].b);
      if (ga == gb) continue;
      for (const int side : {ga, gb}) {
        if (side == main_group || wide[static_cast<size_t>(side)]) continue;
        int& b = best[static_cast<size_t>(side)];
        if (b < 0 || openings[i].edges > openings[static_cast<size_t>(b)].edges) {
          b = static_cast<int>(i);
        }
      }
    }
    bool any = false;
    for (int k = 1; k <= n; ++k) {
      const int b = best[static_cast<size_t>(k)];
      if (b < 0) continue;
      if (regions.Unite(openings[static_cast<size_t>(b)].a, openings[static_cast<size_t>(b)].b)) {
        ++out.merged;
        any = true;
      }
    }
    if (!any) break;
  }

  // Fan groups with no opening to another group that are narrower than a door everywhere (single
  // rays cut off by unknown) or no larger than a square of max_fan_width_m (a sliver of a fan cut
  // off by unknown cracks) are no room: they are dropped.
  LabelSets fg = groups().first;
  const int main_group = fg.Find(main_label);
  describe(fg);
  const double max_sliver_px = max_fan_px * max_fan_px;
  std::vector<uint8_t> gone(static_cast<size_t>(n) + 1, 0);
  for (int k = 1; k <= n; ++k) {
    const size_t root = static_cast<size_t>(fg.Find(k));
    if (area[static_cast<size_t>(k)] == 0 || static_cast<int>(root) == main_group || wide[root]) {
      continue;
    }
    if (open[root] ||
        (door_wide[root] && static_cast<double>(group_px[root]) > max_sliver_px)) {
      continue;
    }
    gone[static_cast<size_t>(k)] = 1;
    ++out.dropped;
  }
  if (out.merged == 0 && out.dropped == 0) return out;
  // Renumber: merged regions take one label, dropped ones 0.
  std::vector<int> number(static_cast<size_t>(n) + 1, 0);
  int count = 0;
  for (size_t i = 0; i < npx; ++i) {
    if (lp[i] == 0) continue;
    if (gone[static_cast<size_t>(lp[i])]) {
      lp[i] = 0;
      continue;
    }
    int& id = number[static_cast<size_t>(regions.Find(lp[i]))];
    if (id == 0) id = ++count;
    lp[i] = id;
  }
  seg.region_count = count;
  return out;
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
    seg = raster::SegmentPlan(classes, raster::LeanFreePixels(in.grey, in.rule), res,
                              !in.rule.map_server, options);
  } catch (const cv::Exception& e) {
    return core::InternalError(std::string("OpenCV failed while segmenting: ") + e.what())
        .WithFile(path);
  }
  if (seg.region_count == 0) {
    return BadInput(
               "no enclosed region: all free space touches the image border or is smaller "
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

  MakeWellComposed(seg.labels);
  // Portals move at most this far (pixels) to the narrowest cross-section of their opening,
  // staying well within a wall's half thickness of the region boundaries.
  const int max_snap_px =
      std::max(1, raster::PixelCount(std::floor(0.1 / res + 1e-9), std::max(rows, cols) + 1));
  // Fans that no portal would reach join the region they open from; the openings are found
  // again on the labels that result.
  std::vector<LabelOpening> openings = FindOpenings(seg.labels, max_snap_px);
  const FanJoin fans = JoinFans(openings, res, options, seg);
  if (fans.merged > 0 || fans.dropped > 0) {
    MakeWellComposed(seg.labels);
    openings = FindOpenings(seg.labels, max_snap_px);
  }
  const int n = seg.region_count;
  // Task points: the centre of the cell farthest from any cell not wholly inside one region
  // (walls, pillars, unknown, outside, other regions), on the segmentation grid; ties go to the
  // first cell in row-major order. Regions without a whole cell fall back to the polygon's pole
  // of inaccessibility.
  const int tf =
      std::max(1, raster::PixelCount(std::floor(options.segmentation_resolution_m / res + 1e-9),
                                     std::max(rows, cols) + 1));
  const int trows = rows / tf;
  const int tcols = cols / tf;
  cv::Mat cell_label(std::max(trows, 1), std::max(tcols, 1), CV_32S, cv::Scalar(0));
  for (int tr = 0; tr < trows; ++tr) {
    int* out = cell_label.ptr<int>(tr);
    for (int tc = 0; tc < tcols; ++tc) {
      const int k = seg.labels.ptr<int>(tr * tf)[tc * tf];
      bool whole = k > 0;
      for (int dr = 0; dr < tf && whole; ++dr) {
        const int* l = seg.labels.ptr<int>(tr * tf + dr) + tc * tf;
        for (int dc = 0; dc < tf; ++dc) whole = whole && l[dc] == k;
      }
      out[tc] = whole ? k : 0;
    }
  }
  // Distance to cells of another label, not only to unlabelled cells: erode each region by one
  // cell where it meets another.
  cv::Mat inside = cell_label > 0;
  for (int tr = 0; tr < trows; ++tr) {
    const int* l = cell_label.ptr<int>(tr);
    const int* below = tr + 1 < trows ? cell_label.ptr<int>(tr + 1) : nullptr;
    uint8_t* ins = inside.ptr<uint8_t>(tr);
    uint8_t* in_below = below ? inside.ptr<uint8_t>(tr + 1) : nullptr;
    for (int tc = 0; tc < tcols; ++tc) {
      if (tc + 1 < tcols && l[tc] > 0 && l[tc + 1] > 0 && l[tc] != l[tc + 1])
        ins[tc] = ins[tc + 1] = 0;
      if (below && l[tc] > 0 && below[tc] > 0 && l[tc] != below[tc]) ins[tc] = in_below[tc] = 0;
    }
  }
  const cv::Mat clearance = raster::ExactDistance(inside);
  inside.release();
  std::vector<RegionPixels> px(static_cast<size_t>(n) + 1);
  std::vector<cv::Point> lo(static_cast<size_t>(n) + 1, cv::Point(cols, rows));
  std::vector<cv::Point> hi(static_cast<size_t>(n) + 1, cv::Point(-1, -1));
  for (int r = 0; r < rows; ++r) {
    const int* l = seg.labels.ptr<int>(r);
    for (int c = 0; c < cols; ++c) {
      const int k = l[c];
      if (k == 0) continue;
      RegionPixels& rp = px[static_cast<size_t>(k)];
      ++rp.count;
      lo[static_cast<size_t>(k)].x = std::min(lo[static_cast<size_t>(k)].x, c);
      lo[static_cast<size_t>(k)].y = std::min(lo[static_cast<size_t>(k)].y, r);
      hi[static_cast<size_t>(k)].x = std::max(hi[static_cast<size_t>(k)].x, c);
      hi[static_cast<size_t>(k)].y = std::max(hi[static_cast<size_t>(k)].y, r);
    }
  }

  for (int tr = 0; tr < trows; ++tr) {
    const int* l = cell_label.ptr<int>(tr);
    const float* cl = clearance.ptr<float>(tr);
    for (int tc = 0; tc < tcols; ++tc) {
      if (l[tc] <= 0) continue;
      RegionPixels& rp = px[static_cast<size_t>(l[tc])];
      if (cl[tc] > rp.task_dt) {
        rp.task_dt = cl[tc];
        rp.task_px = cv::Point(tc * tf + tf / 2, tr * tf + tf / 2);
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

  // Region index in g.regions for each label (-1 if the polygon was degenerate), and each
  // region's exact pixel outline (valid by construction) beside the simplified one it may carry.
  std::vector<int> region_of(static_cast<size_t>(n) + 1, -1);
  std::vector<core::Polygon> exact;
  const std::vector<std::vector<std::vector<cv::Point>>> loops = TraceRegionLoops(seg.labels, n);
  for (int k = 1; k <= n; ++k) {
    // The outer ring: the loop of largest (positive) area; holes: the clockwise loops inside it.
    std::vector<core::Ring> rings;
    int outer = -1;
    double best = 0.0;
    for (const std::vector<cv::Point>& loop : loops[static_cast<size_t>(k)]) {
      rings.push_back(LoopToRing(loop, frame));
      const double a = core::SignedArea(rings.back());
      if (a > best) {
        best = a;
        outer = static_cast<int>(rings.size()) - 1;
      }
    }
    if (outer < 0) continue;
    core::Polygon exact_polygon;
    exact_polygon.outer = std::move(rings[static_cast<size_t>(outer)]);
    for (size_t i = 0; i < rings.size(); ++i) {
      if (static_cast<int>(i) == outer || core::SignedArea(rings[i]) >= 0.0) continue;
      // Holes of a few pixels (noise) are not worth a ring.
      if (-core::SignedArea(rings[i]) < 4.0 * res * res + 1e-12) continue;
      if (!core::RingContains(exact_polygon.outer, rings[i].front())) continue;
      exact_polygon.holes.push_back(std::move(rings[i]));
    }
    graph::Region region;
    // Simplified rings when they still form a valid polygon, else the exact pixel outline.
    region.polygon = exact_polygon;
    const double tol = options.simplify_tolerance_m;
    if (tol > 0.0) {
      core::Polygon simple;
      simple.outer = core::SimplifyRing(exact_polygon.outer, tol);
      for (const core::Ring& h : exact_polygon.holes) {
        simple.holes.push_back(core::SimplifyRing(h, tol));
      }
      if (simple.outer.size() >= 3 && PolygonIsValid(simple.outer, simple.holes)) {
        region.polygon = std::move(simple);
      }
    }
    const RegionPixels& rp = px[static_cast<size_t>(k)];
    region.task_point = frame.PixelToMetres(rp.task_px.x, rp.task_px.y);
    region.floor = floor.id;
    region.id = "r" + std::to_string(g.regions.size() + 1);
    region.name = region.id;
    region_of[static_cast<size_t>(k)] = static_cast<int>(g.regions.size());
    g.regions.push_back(std::move(region));
    exact.push_back(std::move(exact_polygon));
  }
  if (g.regions.empty()) {
    return BadInput("no enclosed region: every region outline is degenerate").WithFile(path);
  }

  // Portals: one per opening between two regions; openings narrower than min_door_width_m are
  // cracks in a wall (broken SLAM walls), not doors. Each opening offers two segments: the one
  // moved to the narrowest cross-section of the opening (its jambs), and the fitted one on the
  // pixel boundary between the two regions.
  std::vector<PortalCandidate> candidates;
  for (const LabelOpening& op : openings) {
    const int ra = region_of[static_cast<size_t>(op.a)];
    const int rb = region_of[static_cast<size_t>(op.b)];
    if (ra < 0 || rb < 0) continue;
    if ((op.snap1 - op.snap0).norm() * res < options.min_door_width_m) continue;
    PortalCandidate c;
    c.a = ra;
    c.b = rb;
    c.snap0 = op.snap0;
    c.snap1 = op.snap1;
    c.fit0 = op.fit0;
    c.fit1 = op.fit1;
    candidates.push_back(c);
  }
  const PortalPlacement placement =
      PlacePortals(frame, candidates, exact, graph::ValidationOptions{}.portal_tolerance_m, g);
  cv::Mat ink;  // the occupied pixels as drawn, made when the first drawn portal needs them
  for (size_t c = 0; c < candidates.size(); ++c) {
    const PortalCandidate& cand = candidates[c];
    if (!placement.placed[c]) continue;
    const Vec2 q0 = placement.placed[c]->q0;
    const Vec2 q1 = placement.placed[c]->q1;
    const double width = placement.placed[c]->width_px * res;
    graph::Portal portal;
    portal.a = g.regions[static_cast<size_t>(cand.a)].id;
    portal.b = g.regions[static_cast<size_t>(cand.b)].id;
    // Door or opening: a drawing shows door symbols; an occupancy grid cannot (a door is
    // a gap of a door's width there).
    bool door = false;
    if (width <= options.max_door_width_m) {
      if (in.rule.map_server) {
        door = width <= options.grid_door_max_width_m;
      } else {
        if (ink.empty()) ink = classes == raster::kOccupied;
        door = DoorSymbolAt(ink, q0, q1, seg.wall_thickness_px);
      }
    }
    portal.kind = door ? graph::PortalKind::kDoor : graph::PortalKind::kOpening;
    portal.p0 = frame.PixelToMetres(q0.x(), q0.y());
    portal.p1 = frame.PixelToMetres(q1.x(), q1.y());
    portal.width_m = width;
    portal.floors = {floor.id};
    portal.id = "d" + std::to_string(g.portals.size() + 1);
    g.portals.push_back(std::move(portal));
  }
  result.warnings.insert(result.warnings.end(), placement.warnings.begin(),
                         placement.warnings.end());
  for (graph::Region& region : g.regions) {
    FinishRegionGeometry(region, std::max(res, 0.05));
    region.kind = ClassifyByShape(region.polygon, shape);
  }
  // By construction the graph is valid; what is not (a bug, or a plan no rule foresaw) is
  // repaired here rather than refused.
  const RepairReport repair = EnsureValidGraph(g, exact);
  result.warnings.insert(result.warnings.end(), repair.warnings.begin(), repair.warnings.end());
  RecordRepairs(repair, &result.stats);
  result.stats.openings_without_portal = placement.without_portal;
  if (g.regions.empty()) {
    return BadInput("no enclosed region: no region outline forms a valid polygon").WithFile(path);
  }
  for (int& ri : region_of) {
    if (ri >= 0) ri = repair.region_index[static_cast<size_t>(ri)];
  }

  if (options.export_walls) {
    std::vector<std::vector<cv::Point>> contours;
    // The outlines of everything a vehicle cannot pass, through the centres of its boundary
    // pixels (at most 0.71 px from the pixels' edges and corners) and simplified by a quarter
    // pixel: within one pixel of the plan's obstacles, which is what the planning layers and
    // clearances are measured against.
    cv::findContours(seg.obstacles, contours, cv::RETR_LIST, cv::CHAIN_APPROX_SIMPLE);
    for (const auto& contour : contours) {
      std::vector<cv::Point> simple;
      cv::approxPolyDP(contour, simple, 0.25, true);
      if (simple.empty()) continue;
      // A one-pixel obstacle (a table leg) is the zero-length segment at its centre.
      if (simple.size() == 1) simple.push_back(simple.front());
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
  if (const std::vector<std::string> blocked = PortalsAcrossWalls(g, 0.5 * res); !blocked.empty()) {
    std::string ids;
    for (size_t i = 0; i < blocked.size() && i < 8; ++i) ids += (i ? ", " : "") + blocked[i];
    if (blocked.size() > 8) ids += ", ...";
    result.warnings.push_back(std::to_string(blocked.size()) + " of " +
                              std::to_string(g.portals.size()) +
                              " portals have occupied pixels across their opening (" + ids +
                              "): plans treat them as obstacles and may not pass there");
  }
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
    if (ri >= 0)
      lut[static_cast<size_t>(k)] = static_cast<uint16_t>(new_index[static_cast<size_t>(ri)] + 1);
  }
  result.labels.width = cols;
  result.labels.height = rows;
  result.labels.pixels.resize(static_cast<size_t>(rows) * cols);
  int64_t building_free_px = 0;
  int64_t covered_free_px = 0;
  for (int r = 0; r < rows; ++r) {
    const int* l = seg.labels.ptr<int>(r);
    const uint8_t* cls = classes.ptr<uint8_t>(r);
    const uint8_t* fp = seg.footprint.ptr<uint8_t>(r);
    uint16_t* o = result.labels.pixels.data() + static_cast<size_t>(r) * cols;
    for (int c = 0; c < cols; ++c) {
      o[c] = lut[static_cast<size_t>(l[c])];
      if (cls[c] == raster::kFree && fp[c]) {
        ++building_free_px;
        covered_free_px += o[c] != 0 ? 1 : 0;
      }
    }
  }
  result.stats.building_free_m2 = static_cast<double>(building_free_px) * res * res;
  result.stats.covered_free_m2 = static_cast<double>(covered_free_px) * res * res;
  return result;
}

}  // namespace sketchnav::sketch
