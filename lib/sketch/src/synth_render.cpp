// Renderers of synthetic buildings: architectural drawings and SLAM occupancy maps, with labels.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "sketchnav/core/check.hpp"
#include "sketchnav/core/file_io.hpp"
#include "sketchnav/core/rng.hpp"
#include "sketchnav/io/image.hpp"
#include "sketchnav/sketch/synth.hpp"
#include "synth_internal.hpp"

namespace sketchnav::sketch {
namespace {

using core::Ring;
using core::Vec2;
using internal::WallPiece;

// World (metres, y up) <-> continuous pixel coordinates (u right, v down, pixel corners at
// integers; pixel (c, r) covers [c, c+1) x [r, r+1)).
struct Canvas {
  double res = 0.05;
  Vec2 origin = Vec2::Zero();
  int width = 0;
  int height = 0;

  Vec2 ToPixel(const Vec2& p) const {
    return {(p.x() - origin.x()) / res, height - (p.y() - origin.y()) / res};
  }
  // OpenCV drawing coordinates (integer = pixel centre), fixed point with 4 fractional bits.
  cv::Point ToCv(const Vec2& p) const {
    const Vec2 q = ToPixel(p);
    return {static_cast<int>(std::lround((q.x() - 0.5) * 16.0)),
            static_cast<int>(std::lround((q.y() - 0.5) * 16.0))};
  }
};
constexpr int kShift = 4;

Canvas MakeCanvas(const SynthBuilding& b, double res, double margin_m, int width_px,
                  int height_px) {
  SKETCHNAV_CHECK_MSG(res > 0.0, "render resolution must be > 0");
  const Ring outer = OffsetOrthogonalRing(b.footprint, 0.5 * b.wall_thickness_m);
  const core::Box2 box = core::BoundingBox(outer);
  Canvas c;
  c.res = res;
  if (width_px > 0 && height_px > 0) {
    c.width = width_px;
    c.height = height_px;
    const Vec2 centre = 0.5 * (box.min + box.max);
    c.origin = Vec2(centre.x() - 0.5 * width_px * res, centre.y() - 0.5 * height_px * res);
    SKETCHNAV_CHECK_MSG(box.max.x() - box.min.x() <= width_px * res &&
                            box.max.y() - box.min.y() <= height_px * res,
                        "building does not fit on the requested canvas");
  } else {
    c.origin = box.min - Vec2(margin_m, margin_m);
    c.width = static_cast<int>(std::ceil((box.max.x() - box.min.x() + 2 * margin_m) / res));
    c.height = static_cast<int>(std::ceil((box.max.y() - box.min.y() + 2 * margin_m) / res));
  }
  return c;
}

// Scanline fill with the pixel-centre rule (even-odd).
template <typename T>
void FillRing(cv::Mat& img, const Canvas& c, const Ring& ring, T value) {
  std::vector<Vec2> pts;
  pts.reserve(ring.size());
  double vmin = 1e300, vmax = -1e300;
  for (const Vec2& p : ring) {
    pts.push_back(c.ToPixel(p));
    vmin = std::min(vmin, pts.back().y());
    vmax = std::max(vmax, pts.back().y());
  }
  const int r0 = std::max(0, static_cast<int>(std::floor(vmin - 0.5)));
  const int r1 = std::min(img.rows - 1, static_cast<int>(std::ceil(vmax)));
  std::vector<double> xs;
  const size_t n = pts.size();
  for (int r = r0; r <= r1; ++r) {
    const double yc = r + 0.5;
    xs.clear();
    for (size_t i = 0; i < n; ++i) {
      const Vec2& a = pts[i];
      const Vec2& b = pts[(i + 1) % n];
      if ((a.y() <= yc) != (b.y() <= yc)) {
        xs.push_back(a.x() + (yc - a.y()) / (b.y() - a.y()) * (b.x() - a.x()));
      }
    }
    std::sort(xs.begin(), xs.end());
    T* row = img.ptr<T>(r);
    for (size_t k = 0; k + 1 < xs.size(); k += 2) {
      const int c0 = std::max(0, static_cast<int>(std::ceil(xs[k] - 0.5)));
      const int c1 = std::min(img.cols, static_cast<int>(std::ceil(xs[k + 1] - 0.5)));
      for (int col = c0; col < c1; ++col) row[col] = value;
    }
  }
}

Ring BoxRing(const Vec2& lo, const Vec2& hi) {
  return {lo, Vec2(hi.x(), lo.y()), hi, Vec2(lo.x(), hi.y())};
}

// The rectangle of an axis-aligned segment grown by `along` at both ends and `across` to both
// sides.
Ring SegmentBox(const Vec2& p0, const Vec2& p1, double along, double across) {
  const Vec2 lo(std::min(p0.x(), p1.x()), std::min(p0.y(), p1.y()));
  const Vec2 hi(std::max(p0.x(), p1.x()), std::max(p0.y(), p1.y()));
  const bool horizontal = std::abs(p0.y() - p1.y()) < 1e-9;
  const Vec2 grow = horizontal ? Vec2(along, across) : Vec2(across, along);
  return BoxRing(lo - grow, hi + grow);
}

template <typename T>
void FillCircle(cv::Mat& img, const Canvas& c, const Vec2& centre, double radius, T value) {
  const Vec2 q = c.ToPixel(centre);
  const double rp = radius / c.res;
  const int r0 = std::max(0, static_cast<int>(std::floor(q.y() - rp)));
  const int r1 = std::min(img.rows - 1, static_cast<int>(std::ceil(q.y() + rp)));
  const int c0 = std::max(0, static_cast<int>(std::floor(q.x() - rp)));
  const int c1 = std::min(img.cols - 1, static_cast<int>(std::ceil(q.x() + rp)));
  for (int r = r0; r <= r1; ++r) {
    for (int col = c0; col <= c1; ++col) {
      const double dx = col + 0.5 - q.x(), dy = r + 0.5 - q.y();
      if (dx * dx + dy * dy <= rp * rp) img.at<T>(r, col) = value;
    }
  }
}

template <typename T>
void FillPillar(cv::Mat& img, const Canvas& c, const SynthPillar& p, T value) {
  if (p.round) {
    FillCircle<T>(img, c, p.centre, p.half_size_m, value);
  } else {
    const Vec2 h(p.half_size_m, p.half_size_m);
    FillRing<T>(img, c, BoxRing(p.centre - h, p.centre + h), value);
  }
}

void Line(cv::Mat& img, const Canvas& c, const Vec2& a, const Vec2& b, int thickness = 1) {
  cv::line(img, c.ToCv(a), c.ToCv(b), cv::Scalar(0), thickness, cv::LINE_8, kShift);
}

void Polyline(cv::Mat& img, const Canvas& c, const std::vector<Vec2>& pts) {
  for (size_t i = 0; i + 1 < pts.size(); ++i) Line(img, c, pts[i], pts[i + 1]);
}

// The opening of a door across a wall of thickness `across_m`.
Ring DoorBox(const SynthDoor& d, double half_across_m) {
  return SegmentBox(d.p0, d.p1, 0.0, half_across_m);
}

// Thick walls: footprint grown by t/2 minus the spaces' free areas and the door openings.
cv::Mat ThickWallMask(const SynthBuilding& b, const Canvas& c) {
  cv::Mat mask(c.height, c.width, CV_8UC1, cv::Scalar(0));
  FillRing<uint8_t>(mask, c, OffsetOrthogonalRing(b.footprint, 0.5 * b.wall_thickness_m), 255);
  for (const SynthSpace& s : b.spaces) FillRing<uint8_t>(mask, c, s.outline, 0);
  for (const SynthDoor& d : b.doors) {
    FillRing<uint8_t>(mask, c, DoorBox(d, 0.5 * b.wall_thickness_m + c.res), 0);
  }
  return mask;
}

// Thin walls: a band of `px` pixels on every centre-line wall piece.
cv::Mat ThinWallMask(const SynthBuilding& b, const Canvas& c, int px) {
  cv::Mat mask(c.height, c.width, CV_8UC1, cv::Scalar(0));
  const double half = 0.5 * px * c.res;
  for (const WallPiece& w : internal::CentreLineWalls(b)) {
    FillRing<uint8_t>(mask, c, SegmentBox(w.p0, w.p1, half, half), 255);
  }
  return mask;
}

LabelImage ToLabelImage(const cv::Mat& labels) {
  LabelImage out;
  out.width = labels.cols;
  out.height = labels.rows;
  out.pixels.assign(labels.ptr<uint16_t>(0), labels.ptr<uint16_t>(0) + labels.total());
  return out;
}

GreyImage ToGreyImage(const cv::Mat& img) {
  GreyImage out;
  out.width = img.cols;
  out.height = img.rows;
  out.pixels.assign(img.ptr<uint8_t>(0), img.ptr<uint8_t>(0) + img.total());
  return out;
}

// Hershey text, `height_m` tall, centred at `at`; shrunk to fit `max_width_m`.
void Text(cv::Mat& img, const Canvas& c, const std::string& text, const Vec2& at, double height_m,
          double max_width_m, int rotate = 0) {
  int baseline = 0;
  const cv::Size unit = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, 1.0, 1, &baseline);
  double scale = (height_m / c.res) / std::max(1, unit.height);
  const double width_px = unit.width * scale;
  if (width_px * c.res > max_width_m) scale *= max_width_m / (width_px * c.res);
  if (scale * unit.height < 4.0) return;  // too small to be legible at this resolution
  const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
  cv::Mat patch(size.height + baseline + 2, size.width + 2, CV_8UC1, cv::Scalar(255));
  cv::putText(patch, text, cv::Point(1, size.height + 1), cv::FONT_HERSHEY_SIMPLEX, scale,
              cv::Scalar(0), 1, cv::LINE_8);
  if (rotate != 0) cv::rotate(patch, patch, cv::ROTATE_90_COUNTERCLOCKWISE);
  const Vec2 q = c.ToPixel(at);
  const int x0 = static_cast<int>(std::lround(q.x() - 0.5 * patch.cols));
  const int y0 = static_cast<int>(std::lround(q.y() - 0.5 * patch.rows));
  for (int r = 0; r < patch.rows; ++r) {
    for (int col = 0; col < patch.cols; ++col) {
      const int rr = y0 + r, cc = x0 + col;
      if (rr < 0 || cc < 0 || rr >= img.rows || cc >= img.cols) continue;
      img.at<uint8_t>(rr, cc) = std::min(img.at<uint8_t>(rr, cc), patch.at<uint8_t>(r, col));
    }
  }
}

std::string Metres(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f", v);
  return buf;
}

void DimensionLines(cv::Mat& img, const Canvas& c, const SynthBuilding& b) {
  const Ring outer = OffsetOrthogonalRing(b.footprint, 0.5 * b.wall_thickness_m);
  const core::Box2 box = core::BoundingBox(outer);
  const double off = 1.0, tick = 0.15;
  // Horizontal, below the building.
  const double yd = box.min.y() - off;
  Line(img, c, {box.min.x(), yd}, {box.max.x(), yd});
  for (double x : {box.min.x(), box.max.x()}) {
    Line(img, c, {x, box.min.y() - 0.2}, {x, yd - 0.2});
    Line(img, c, {x - tick, yd - tick}, {x + tick, yd + tick});
  }
  Text(img, c, Metres(box.max.x() - box.min.x()), {0.5 * (box.min.x() + box.max.x()), yd + 0.3},
       0.3, 3.0);
  // Vertical, left of the building, text rotated.
  const double xd = box.min.x() - off;
  Line(img, c, {xd, box.min.y()}, {xd, box.max.y()});
  for (double y : {box.min.y(), box.max.y()}) {
    Line(img, c, {box.min.x() - 0.2, y}, {xd - 0.2, y});
    Line(img, c, {xd - tick, y - tick}, {xd + tick, y + tick});
  }
  Text(img, c, Metres(box.max.y() - box.min.y()), {xd - 0.3, 0.5 * (box.min.y() + box.max.y())},
       0.3, 3.0, 1);
}

void DoorSymbol(cv::Mat& img, const Canvas& c, const SynthDoor& d, double face_offset_m) {
  const Vec2 n = internal::SwingNormal(d);
  const Vec2 hinge = internal::Hinge(d) + face_offset_m * n;
  const Vec2 jamb = internal::FreeJamb(d) + face_offset_m * n;
  const Vec2 leaf_end = hinge + d.width_m * n;
  Line(img, c, hinge, leaf_end);
  const Vec2 u = (jamb - hinge).normalized();
  std::vector<Vec2> arc;
  const int steps = std::max(8, static_cast<int>(d.width_m / c.res));
  for (int i = 0; i <= steps; ++i) {
    const double a = 0.5 * M_PI * i / steps;
    arc.push_back(hinge + d.width_m * (std::cos(a) * n + std::sin(a) * u));
  }
  Polyline(img, c, arc);
}

void WindowSymbol(cv::Mat& img, const Canvas& c, const SynthWindow& w, double t) {
  // Clear the wall over the window, then three glazing lines along it and the two jambs.
  const double half = 0.5 * t;
  FillRing<uint8_t>(img, c, SegmentBox(w.p0, w.p1, 0.0, half - 0.5 * c.res), 255);
  const Vec2 n = internal::LeftNormal(w.p0, w.p1);
  const double inset = half - 0.5 * c.res;
  for (double s : {-inset, 0.0, inset}) Line(img, c, w.p0 + s * n, w.p1 + s * n);
  Line(img, c, w.p0 - inset * n, w.p0 + inset * n);
  Line(img, c, w.p1 - inset * n, w.p1 + inset * n);
}

void FurnitureOutline(cv::Mat& img, const Canvas& c, const SynthFurniture& f) {
  const Vec2 h = f.half_extent_m;
  const Vec2 a = f.centre + Vec2(-h.x(), -h.y()), b = f.centre + Vec2(h.x(), -h.y());
  const Vec2 cc = f.centre + Vec2(h.x(), h.y()), d = f.centre + Vec2(-h.x(), h.y());
  Polyline(img, c, {a, b, cc, d, a});
}

}  // namespace

SynthRender RenderArchitectural(const SynthBuilding& b, double resolution_m,
                                const ArchStyle& style) {
  const Canvas c = MakeCanvas(b, resolution_m, style.margin_m, style.canvas_width_px,
                              style.canvas_height_px);
  const double t = b.wall_thickness_m;
  cv::Mat img(c.height, c.width, CV_8UC1,
              cv::Scalar(std::clamp(style.background, 0, 255)));
  cv::Mat labels(c.height, c.width, CV_16UC1, cv::Scalar(0));
  cv::Mat mask;
  const double thin_half = 0.5 * style.thin_wall_px * c.res;
  if (style.thick_walls) {
    FillRing<uint8_t>(img, c, OffsetOrthogonalRing(b.footprint, 0.5 * t), 255);
    mask = ThickWallMask(b, c);
    for (size_t i = 0; i < b.spaces.size(); ++i) {
      FillRing<uint16_t>(labels, c, b.spaces[i].outline, static_cast<uint16_t>(i + 1));
    }
  } else {
    FillRing<uint8_t>(img, c, OffsetOrthogonalRing(b.footprint, thin_half), 255);
    mask = ThinWallMask(b, c, style.thin_wall_px);
    for (size_t i = 0; i < b.spaces.size(); ++i) {
      FillRing<uint16_t>(labels, c, b.spaces[i].centre_ring, static_cast<uint16_t>(i + 1));
    }
    labels.setTo(0, mask);
    for (const SynthDoor& d : b.doors) {
      FillRing<uint16_t>(labels, c, DoorBox(d, thin_half + c.res), 0);
    }
  }
  for (const SynthPillar& p : b.pillars) FillPillar<uint16_t>(labels, c, p, 0);

  if (style.thick_walls && style.hatched) {
    cv::Mat eroded;
    cv::erode(mask, eroded, cv::Mat::ones(5, 5, CV_8UC1), cv::Point(-1, -1), 1,
              cv::BORDER_CONSTANT, cv::Scalar(0));
    const int spacing = std::max(3, static_cast<int>(std::lround(style.hatch_spacing_m / c.res)));
    for (int r = 0; r < c.height; ++r) {
      const uint8_t* m = mask.ptr<uint8_t>(r);
      const uint8_t* e = eroded.ptr<uint8_t>(r);
      uint8_t* out = img.ptr<uint8_t>(r);
      for (int col = 0; col < c.width; ++col) {
        if (m[col] && (!e[col] || (col + r) % spacing == 0)) out[col] = 0;
      }
    }
  } else {
    img.setTo(0, mask);
  }
  if (style.windows && style.thick_walls) {
    for (const SynthWindow& w : b.windows) WindowSymbol(img, c, w, t);
  }
  for (const SynthPillar& p : b.pillars) FillPillar<uint8_t>(img, c, p, 0);
  const double face = style.thick_walls ? 0.5 * t : thin_half;
  if (style.door_arcs) {
    for (const SynthDoor& d : b.doors) {
      if (!d.passage) DoorSymbol(img, c, d, face);
    }
  }
  if (style.stair_treads) {
    for (const SynthSpace& s : b.spaces) {
      if (s.kind != graph::RegionKind::kStairwell) continue;
      for (const WallPiece& w : internal::StairTreads(s, t)) Line(img, c, w.p0, w.p1);
    }
  }
  if (style.furniture) {
    for (const SynthFurniture& f : b.furniture) {
      if (style.furniture_filled) {
        FillRing<uint8_t>(img, c, BoxRing(f.centre - f.half_extent_m, f.centre + f.half_extent_m),
                          0);
      } else {
        FurnitureOutline(img, c, f);
      }
    }
  }
  if (style.text) {
    for (const SynthSpace& s : b.spaces) {
      const core::Box2 box = core::BoundingBox(s.outline);
      Text(img, c, s.name, s.label_at, 0.4, 0.8 * (box.max.x() - box.min.x()));
    }
  }
  if (style.dimensions && style.margin_m >= 1.5 && style.canvas_width_px == 0) {
    DimensionLines(img, c, b);
  }
  SynthRender out;
  out.image = ToGreyImage(img);
  out.labels = ToLabelImage(labels);
  out.resolution_m = c.res;
  out.origin_m = c.origin;
  return out;
}

SynthRender RenderSlamMap(const SynthBuilding& b, double resolution_m, uint64_t seed,
                          const SlamStyle& style) {
  const Canvas c = MakeCanvas(b, resolution_m, style.margin_m, 0, 0);
  const double t = b.wall_thickness_m;
  core::Rng rng(seed, 100);
  constexpr uint8_t kFree = 254, kOccupied = 0, kUnknown = 205;

  cv::Mat labels(c.height, c.width, CV_16UC1, cv::Scalar(0));
  cv::Mat free(c.height, c.width, CV_8UC1, cv::Scalar(0));
  for (size_t i = 0; i < b.spaces.size(); ++i) {
    FillRing<uint16_t>(labels, c, b.spaces[i].outline, static_cast<uint16_t>(i + 1));
    FillRing<uint8_t>(free, c, b.spaces[i].outline, 255);
  }
  for (const SynthDoor& d : b.doors) FillRing<uint8_t>(free, c, DoorBox(d, 0.5 * t + c.res), 255);
  for (const SynthPillar& p : b.pillars) {
    FillPillar<uint16_t>(labels, c, p, 0);
    FillPillar<uint8_t>(free, c, p, 0);
  }
  cv::Mat img(c.height, c.width, CV_8UC1, cv::Scalar(kUnknown));
  img.setTo(kFree, free);
  // Occupied band: what a scanner sees of walls and pillars.
  cv::Mat grown;
  cv::dilate(free, grown, cv::Mat::ones(3, 3, CV_8UC1), cv::Point(-1, -1),
             std::max(1, style.wall_px));
  cv::Mat band = grown & ~free;
  img.setTo(kOccupied, band);

  // Faces: the edges of every free outline, without door openings.
  std::vector<WallPiece> openings;
  for (const SynthDoor& d : b.doors) openings.push_back({d.p0, d.p1});
  struct Face {
    WallPiece piece;
    Vec2 inward;  // towards the room
  };
  std::vector<Face> faces;
  for (const SynthSpace& s : b.spaces) {
    const size_t n = s.outline.size();
    for (size_t i = 0; i < n; ++i) {
      const WallPiece edge{s.outline[i], s.outline[(i + 1) % n]};
      const Vec2 inward = internal::LeftNormal(edge.p0, edge.p1);
      for (const WallPiece& piece : internal::SubtractOpenings(edge, openings, 0.5 * t + 1e-6)) {
        faces.push_back({piece, inward});
      }
    }
  }
  // Misregistered faces: the band moves 1-2 px into the room.
  for (const Face& f : faces) {
    if (!rng.Bernoulli(style.misaligned_faces)) continue;
    const double k = static_cast<double>(rng.UniformInt(1, 2)) * c.res;
    const Vec2 mid_shift = 0.5 * k * f.inward;
    FillRing<uint8_t>(img, c,
                      SegmentBox(f.piece.p0 + mid_shift, f.piece.p1 + mid_shift, -2.0 * c.res,
                                 0.5 * k),
                      kOccupied);
  }
  // Broken walls: short gaps (0.1-0.25 m) through the band.
  for (const Face& f : faces) {
    const double len = (f.piece.p1 - f.piece.p0).norm();
    const int gaps = static_cast<int>(std::floor(len * style.gaps_per_m + rng.Uniform()));
    const Vec2 dir = internal::Direction(f.piece.p0, f.piece.p1);
    for (int g = 0; g < gaps; ++g) {
      const double gap = rng.Uniform(0.1, 0.25);
      if (len < gap + 0.8) continue;
      const double s = rng.Uniform(0.4, len - 0.4 - gap);
      const double depth = (style.wall_px + 1) * c.res;
      const Vec2 a = f.piece.p0 + s * dir - 0.5 * depth * f.inward;
      const Vec2 bb = f.piece.p0 + (s + gap) * dir - 0.5 * depth * f.inward;
      FillRing<uint8_t>(img, c, SegmentBox(a, bb, 0.0, 0.5 * depth), kFree);
    }
  }
  if (style.furniture) {
    for (const SynthFurniture& f : b.furniture) {
      const Vec2 j0(rng.Uniform(-1.0, 1.0) * c.res, rng.Uniform(-1.0, 1.0) * c.res);
      const Vec2 j1(rng.Uniform(-1.0, 1.0) * c.res, rng.Uniform(-1.0, 1.0) * c.res);
      FillRing<uint8_t>(img, c,
                        BoxRing(f.centre - f.half_extent_m + j0, f.centre + f.half_extent_m + j1),
                        kOccupied);
    }
  }
  // Unexplored pockets: unknown rectangles in room corners (not in the ground truth).
  std::vector<int> rooms;
  for (size_t i = 0; i < b.spaces.size(); ++i) {
    if (b.spaces[i].kind == graph::RegionKind::kRoom) rooms.push_back(static_cast<int>(i));
  }
  for (int k = 0; k < style.unexplored_pockets && !rooms.empty(); ++k) {
    const int room = rooms[static_cast<size_t>(rng.UniformInt(0, static_cast<int64_t>(rooms.size()) - 1))];
    const core::Box2 box = core::BoundingBox(b.spaces[room].outline);
    const double w = rng.Uniform(0.6, 1.2), h = rng.Uniform(0.6, 1.2);
    const int corner = static_cast<int>(rng.UniformInt(0, 3));
    const double x0 = (corner & 1) ? box.max.x() - w : box.min.x();
    const double y0 = (corner & 2) ? box.max.y() - h : box.min.y();
    cv::Mat pocket(c.height, c.width, CV_8UC1, cv::Scalar(0));
    FillRing<uint8_t>(pocket, c, BoxRing({x0, y0}, {x0 + w, y0 + h}), 255);
    for (int r = 0; r < c.height; ++r) {
      const uint8_t* pm = pocket.ptr<uint8_t>(r);
      uint16_t* lab = labels.ptr<uint16_t>(r);
      uint8_t* out = img.ptr<uint8_t>(r);
      for (int col = 0; col < c.width; ++col) {
        if (pm[col] && lab[col] == room + 1) {
          lab[col] = 0;
          out[col] = kUnknown;
        }
      }
    }
  }
  // Speckle: single occupied pixels in free space, single free pixels in nearby unknown space.
  const int64_t total = static_cast<int64_t>(c.width) * c.height;
  const int64_t speckles = static_cast<int64_t>(style.speckle * static_cast<double>(cv::countNonZero(free)));
  for (int64_t k = 0; k < speckles; ++k) {
    const int64_t idx = rng.UniformInt(0, total - 1);
    uint8_t& px = img.data[idx];
    if (px == kFree) px = kOccupied;
  }
  cv::Mat near;
  cv::dilate(free, near, cv::Mat::ones(3, 3, CV_8UC1), cv::Point(-1, -1), style.wall_px + 3);
  for (int64_t k = 0; k < speckles; ++k) {
    const int64_t idx = rng.UniformInt(0, total - 1);
    if (img.data[idx] == kUnknown && near.data[idx]) img.data[idx] = kFree;
  }
  SynthRender out;
  out.image = ToGreyImage(img);
  out.labels = ToLabelImage(labels);
  out.resolution_m = c.res;
  out.origin_m = c.origin;
  return out;
}

core::Result<std::string> EncodeGreyImage(const GreyImage& image, const std::string& format) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<size_t>(image.width) * image.height) {
    return core::BadInput("EncodeGreyImage: image is empty or its size does not match its pixels");
  }
  io::Image grey;
  grey.width = image.width;
  grey.height = image.height;
  grey.channels = 1;
  grey.bit_depth = 8;
  grey.samples8 = image.pixels;
  // The committed samples are these bytes: PNG at the smallest setting, binary PGM.
  if (format == "png") return io::EncodePng(grey, io::PngEffort::kSmallest);
  if (format == "pgm") return io::EncodePgm(grey);
  return core::BadInput("EncodeGreyImage: format = \"" + format + "\": must be png or pgm");
}

std::string MapServerYaml(const std::string& image_file, double resolution_m,
                          const Vec2& origin_m) {
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "image: %s\nresolution: %.6g\norigin: [%.6g, %.6g, 0.0]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
                image_file.c_str(), resolution_m, origin_m.x(), origin_m.y());
  return buf;
}

core::Result<std::string> WriteCasePlan(const SynthCase& test_case, const SynthRender& render,
                                        const std::string& dir) {
  const std::string stem = dir + "/" + test_case.name;
  if (!test_case.slam) {
    SKETCHNAV_ASSIGN_OR_RETURN(std::string png, EncodeGreyImage(render.image, "png"));
    SKETCHNAV_RETURN_IF_ERROR(core::WriteFileAtomic(stem + ".png", png));
    return stem + ".png";
  }
  SKETCHNAV_ASSIGN_OR_RETURN(std::string pgm, EncodeGreyImage(render.image, "pgm"));
  SKETCHNAV_RETURN_IF_ERROR(core::WriteFileAtomic(stem + ".pgm", pgm));
  SKETCHNAV_RETURN_IF_ERROR(core::WriteFileAtomic(
      stem + ".yaml", MapServerYaml(test_case.name + ".pgm", render.resolution_m, render.origin_m)));
  return stem + ".yaml";
}

}  // namespace sketchnav::sketch
