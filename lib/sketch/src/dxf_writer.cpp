// Building -> ASCII DXF (AC1015 header, LAYER table, ENTITIES), written by hand.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sketchnav/sketch/synth.hpp"
#include "synth_internal.hpp"

namespace sketchnav::sketch {
namespace {

using core::Ring;
using core::Vec2;
using internal::WallPiece;

class DxfOut {
 public:
  explicit DxfOut(double scale) : scale_(scale) {}

  void Group(int code, const std::string& value) {
    out_ += std::to_string(code);
    out_ += '\n';
    out_ += value;
    out_ += '\n';
  }
  void Group(int code, int value) { Group(code, std::to_string(value)); }
  void Real(int code, double value) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.6f", value);
    Group(code, buf);
  }
  void Coord(int code, double value) { Real(code, value * scale_); }
  void Handle() {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%X", next_handle_++);
    Group(5, buf);
  }
  void EntityHead(const char* type, const std::string& layer, const char* subclass) {
    Group(0, type);
    Handle();
    Group(100, "AcDbEntity");
    Group(8, layer);
    Group(100, subclass);
  }

  void Line(const std::string& layer, const Vec2& a, const Vec2& b) {
    EntityHead("LINE", layer, "AcDbLine");
    Coord(10, a.x());
    Coord(20, a.y());
    Real(30, 0.0);
    Coord(11, b.x());
    Coord(21, b.y());
    Real(31, 0.0);
  }
  void Polyline(const std::string& layer, const Ring& pts, bool closed) {
    EntityHead("LWPOLYLINE", layer, "AcDbPolyline");
    Group(90, static_cast<int>(pts.size()));
    Group(70, closed ? 1 : 0);
    for (const Vec2& p : pts) {
      Coord(10, p.x());
      Coord(20, p.y());
    }
  }
  void Circle(const std::string& layer, const Vec2& c, double r) {
    EntityHead("CIRCLE", layer, "AcDbCircle");
    Coord(10, c.x());
    Coord(20, c.y());
    Real(30, 0.0);
    Coord(40, r);
  }
  void Arc(const std::string& layer, const Vec2& c, double r, double start_deg, double end_deg) {
    EntityHead("ARC", layer, "AcDbCircle");
    Coord(10, c.x());
    Coord(20, c.y());
    Real(30, 0.0);
    Coord(40, r);
    Group(100, "AcDbArc");
    Real(50, start_deg);
    Real(51, end_deg);
  }
  void Text(const std::string& layer, const Vec2& at, double height, const std::string& text) {
    EntityHead("TEXT", layer, "AcDbText");
    Coord(10, at.x());
    Coord(20, at.y());
    Real(30, 0.0);
    Coord(40, height);
    Group(1, text);
    Group(72, 1);  // centred
    Coord(11, at.x());
    Coord(21, at.y());
    Real(31, 0.0);
    Group(100, "AcDbText");
    Group(73, 2);  // middle
  }

  std::string& str() { return out_; }

 private:
  double scale_;
  std::string out_;
  int next_handle_ = 0x100;
};

double AngleDeg(const Vec2& v) {
  double a = std::atan2(v.y(), v.x()) * 180.0 / M_PI;
  if (a < 0) a += 360.0;
  return a;
}

// Emits the edges of `ring` minus `openings` (within `tolerance` of the centre line): a closed
// polyline if nothing is cut, else one LINE per remaining piece.
void RingFaces(DxfOut& dxf, const Ring& ring, const std::vector<WallPiece>& openings,
               double tolerance) {
  std::vector<WallPiece> pieces;
  bool cut = false;
  const size_t n = ring.size();
  for (size_t i = 0; i < n; ++i) {
    const WallPiece edge{ring[i], ring[(i + 1) % n]};
    std::vector<WallPiece> rest = internal::SubtractOpenings(edge, openings, tolerance);
    if (rest.size() != 1 || ((rest[0].p1 - rest[0].p0).norm() + 1e-9 <
                             (edge.p1 - edge.p0).norm())) {
      cut = true;
    }
    pieces.insert(pieces.end(), rest.begin(), rest.end());
  }
  if (!cut) {
    dxf.Polyline("A-WALL", ring, true);
    return;
  }
  for (const WallPiece& p : pieces) dxf.Line("A-WALL", p.p0, p.p1);
}

}  // namespace

std::string WriteBuildingDxf(const SynthBuilding& b, const DxfWriteOptions& options) {
  DxfOut dxf(options.millimetres ? 1000.0 : 1.0);
  const double t = b.wall_thickness_m;
  dxf.Group(999, "sketchnav synthetic building: " + b.name);
  dxf.Group(0, "SECTION");
  dxf.Group(2, "HEADER");
  dxf.Group(9, "$ACADVER");
  dxf.Group(1, "AC1015");
  dxf.Group(9, "$INSUNITS");
  dxf.Group(70, options.millimetres ? 4 : 6);
  dxf.Group(0, "ENDSEC");

  const char* layers[] = {"0", "A-WALL", "A-DOOR", "A-GLAZ", "A-FLOR-STRS", "A-FURN", "A-ANNO"};
  const int colours[] = {7, 7, 3, 4, 6, 8, 2};
  dxf.Group(0, "SECTION");
  dxf.Group(2, "TABLES");
  dxf.Group(0, "TABLE");
  dxf.Group(2, "LAYER");
  dxf.Handle();
  dxf.Group(100, "AcDbSymbolTable");
  dxf.Group(70, static_cast<int>(sizeof(layers) / sizeof(layers[0])));
  for (size_t i = 0; i < sizeof(layers) / sizeof(layers[0]); ++i) {
    dxf.Group(0, "LAYER");
    dxf.Handle();
    dxf.Group(100, "AcDbSymbolTableRecord");
    dxf.Group(100, "AcDbLayerTableRecord");
    dxf.Group(2, layers[i]);
    dxf.Group(70, 0);
    dxf.Group(62, colours[i]);
    dxf.Group(6, "CONTINUOUS");
  }
  dxf.Group(0, "ENDTAB");
  dxf.Group(0, "ENDSEC");

  dxf.Group(0, "SECTION");
  dxf.Group(2, "ENTITIES");
  std::vector<WallPiece> doors, windows_and_doors;
  for (const SynthDoor& d : b.doors) doors.push_back({d.p0, d.p1});
  windows_and_doors = doors;
  for (const SynthWindow& w : b.windows) windows_and_doors.push_back({w.p0, w.p1});

  if (options.centre_lines) {
    for (const WallPiece& w : internal::CentreLineWalls(b)) dxf.Line("A-WALL", w.p0, w.p1);
    for (const SynthWindow& w : b.windows) {
      const Vec2 n = internal::LeftNormal(w.p0, w.p1);
      dxf.Line("A-GLAZ", w.p0 + 0.25 * t * n, w.p1 + 0.25 * t * n);
      dxf.Line("A-GLAZ", w.p0 - 0.25 * t * n, w.p1 - 0.25 * t * n);
    }
  } else {
    const double tol = 0.5 * t + 1e-6;
    RingFaces(dxf, OffsetOrthogonalRing(b.footprint, 0.5 * t), windows_and_doors, tol);
    for (const SynthSpace& s : b.spaces) RingFaces(dxf, s.outline, windows_and_doors, tol);
    // Jambs close the wall solids at every opening.
    for (const WallPiece& o : windows_and_doors) {
      const Vec2 n = internal::LeftNormal(o.p0, o.p1);
      dxf.Line("A-WALL", o.p0 - 0.5 * t * n, o.p0 + 0.5 * t * n);
      dxf.Line("A-WALL", o.p1 - 0.5 * t * n, o.p1 + 0.5 * t * n);
    }
    for (const SynthWindow& w : b.windows) {
      const Vec2 n = internal::LeftNormal(w.p0, w.p1);
      for (double s : {-0.5 * t, 0.0, 0.5 * t}) dxf.Line("A-GLAZ", w.p0 + s * n, w.p1 + s * n);
    }
  }
  for (const SynthPillar& p : b.pillars) {
    if (p.round) {
      dxf.Circle("A-WALL", p.centre, p.half_size_m);
    } else {
      const double h = p.half_size_m;
      dxf.Polyline("A-WALL",
                   {p.centre + Vec2(-h, -h), p.centre + Vec2(h, -h), p.centre + Vec2(h, h),
                    p.centre + Vec2(-h, h)},
                   true);
    }
  }
  const double face = options.centre_lines ? 0.0 : 0.5 * t;
  for (const SynthDoor& d : b.doors) {
    if (d.passage) continue;
    const Vec2 n = internal::SwingNormal(d);
    const Vec2 hinge = internal::Hinge(d) + face * n;
    const Vec2 jamb = internal::FreeJamb(d) + face * n;
    const Vec2 u = (jamb - hinge).normalized();
    dxf.Line("A-DOOR", hinge, hinge + d.width_m * n);
    const bool ccw = n.x() * u.y() - n.y() * u.x() > 0;
    dxf.Arc("A-DOOR", hinge, d.width_m, ccw ? AngleDeg(n) : AngleDeg(u),
            ccw ? AngleDeg(u) : AngleDeg(n));
  }
  for (const SynthSpace& s : b.spaces) {
    if (s.kind != graph::RegionKind::kStairwell) continue;
    dxf.Polyline("A-FLOR-STRS", s.outline, true);
    for (const WallPiece& w : internal::StairTreads(s, t)) dxf.Line("A-FLOR-STRS", w.p0, w.p1);
  }
  for (const SynthFurniture& f : b.furniture) {
    const Vec2 h = f.half_extent_m;
    dxf.Polyline("A-FURN",
                 {f.centre + Vec2(-h.x(), -h.y()), f.centre + Vec2(h.x(), -h.y()),
                  f.centre + Vec2(h.x(), h.y()), f.centre + Vec2(-h.x(), h.y())},
                 true);
  }
  if (options.text) {
    for (const SynthSpace& s : b.spaces) dxf.Text("A-ANNO", s.label_at, 0.3, s.name);
  }
  dxf.Group(0, "ENDSEC");
  dxf.Group(0, "EOF");
  return std::move(dxf.str());
}

}  // namespace sketchnav::sketch
