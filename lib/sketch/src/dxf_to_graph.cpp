// DXF sketch -> RegionGraph: layer roles, wall snapping, gap closing and door chords, the planar
// arrangement (dxf_arrangement.cpp), faces -> regions, chords -> portals, texts -> names.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <tuple>
#include <unordered_map>
#include <utility>

#include "dxf_arrangement.hpp"
#include "dxf_read.hpp"
#include "repair.hpp"
#include "dxf_units.hpp"
#include "sketchnav/core/file_io.hpp"
#include "sketchnav/core/format.hpp"
#include "sketchnav/core/numeric.hpp"
#include "sketchnav/graph/naming.hpp"
#include "sketchnav/sketch/classify.hpp"
#include "sketchnav/sketch/dxf_layers.hpp"
#include "sketchnav/sketch/sketch.hpp"

namespace sketchnav::sketch {
namespace {

using core::Vec2;

core::Status FieldError(const char* field, double value, const char* rule) {
  return core::BadInput(std::string(field) + " = " + core::FormatNumber(value) + ": " + rule);
}

}  // namespace

core::Status DxfOptions::Validate() const {
  auto finite = [](double v) { return std::isfinite(v); };
  if (!(unit_scale_m >= 0.0) || !finite(unit_scale_m)) {
    return FieldError("unit_scale_m", unit_scale_m, "must be >= 0 (0 = from $INSUNITS) and finite");
  }
  const std::pair<const char*, const std::vector<std::string>*> roles[] = {
      {"wall_layers", &wall_layers},         {"door_layers", &door_layers},
      {"window_layers", &window_layers},     {"stair_layers", &stair_layers},
      {"elevator_layers", &elevator_layers}, {"text_layers", &text_layers},
      {"room_layers", &room_layers},         {"ignore_layers", &ignore_layers},
      {"door_blocks", &door_blocks}};
  for (const auto& [name, list] : roles) {
    for (size_t i = 0; i < list->size(); ++i) {
      if ((*list)[i].empty()) {
        return core::BadInput(std::string(name) + "[" + std::to_string(i) +
                              "] = \"\": must be a non-empty layer name or pattern");
      }
    }
  }
  if (wall_layers.empty()) return core::BadInput("wall_layers is empty: must list at least one pattern");
  if (!(max_wall_gap_m >= 0.0) || !finite(max_wall_gap_m)) {
    return FieldError("max_wall_gap_m", max_wall_gap_m, "must be >= 0 and finite");
  }
  if (!(snap_tolerance_m > 0.0) || !finite(snap_tolerance_m)) {
    return FieldError("snap_tolerance_m", snap_tolerance_m, "must be > 0 and finite");
  }
  if (!(min_door_width_m > 0.0) || !finite(min_door_width_m)) {
    return FieldError("min_door_width_m", min_door_width_m, "must be > 0 and finite");
  }
  if (!(max_door_width_m > min_door_width_m) || !finite(max_door_width_m)) {
    return FieldError("max_door_width_m", max_door_width_m,
                      "must be > min_door_width_m and finite");
  }
  if (!(max_wall_gap_m < min_door_width_m)) {
    return FieldError("max_wall_gap_m", max_wall_gap_m, "must be < min_door_width_m");
  }
  if (!(snap_tolerance_m < min_door_width_m)) {
    return FieldError("snap_tolerance_m", snap_tolerance_m, "must be < min_door_width_m");
  }
  if (!(max_opening_width_m >= max_door_width_m) || !finite(max_opening_width_m)) {
    return FieldError("max_opening_width_m", max_opening_width_m,
                      "must be >= max_door_width_m and finite");
  }
  if (!(max_wall_thickness_m > 0.0) || !finite(max_wall_thickness_m)) {
    return FieldError("max_wall_thickness_m", max_wall_thickness_m, "must be > 0 and finite");
  }
  if (!(min_region_area_m2 >= 0.0) || !finite(min_region_area_m2)) {
    return FieldError("min_region_area_m2", min_region_area_m2, "must be >= 0 and finite");
  }
  if (!(max_furniture_size_m >= 0.0) || !finite(max_furniture_size_m)) {
    return FieldError("max_furniture_size_m", max_furniture_size_m, "must be >= 0 and finite");
  }
  if (max_entities <= 0) {
    return core::BadInput("max_entities = " + std::to_string(max_entities) + ": must be > 0");
  }
  if (!(max_abs_coordinate > 0.0) || !finite(max_abs_coordinate)) {
    return FieldError("max_abs_coordinate", max_abs_coordinate, "must be > 0 and finite");
  }
  if (!(min_corridor_elongation > 0.0) || !finite(min_corridor_elongation)) {
    return FieldError("min_corridor_elongation", min_corridor_elongation, "must be > 0 and finite");
  }
  if (!(max_corridor_width_m > 0.0) || !finite(max_corridor_width_m)) {
    return FieldError("max_corridor_width_m", max_corridor_width_m, "must be > 0 and finite");
  }
  if (!(min_hall_area_m2 > 0.0) || !finite(min_hall_area_m2)) {
    return FieldError("min_hall_area_m2", min_hall_area_m2, "must be > 0 and finite");
  }
  return core::Status::Ok();
}

bool IsDxfPath(const std::string& path) { return core::LowerExtension(path) == "dxf"; }

namespace {

constexpr double kParallelCos = 0.9962;  // cos 5 deg
constexpr double kPerpSin = 0.1736;      // sin 10 deg

enum class Role { kNone, kWall, kDoor, kStair, kElevator, kRoom, kIgnored };

// The role of each layer by name (DxfOptions' patterns, ignore_layers first), computed once per
// layer. With `fallback_walls`, layers of no role hold walls (no layer matched wall_layers).
class LayerRoles {
 public:
  explicit LayerRoles(const DxfOptions& options) : options_(options) {}

  Role Of(const std::string& layer) const {
    auto it = cache_.find(layer);
    if (it != cache_.end()) return it->second;
    Role role = Role::kNone;
    if (LayerMatchesAny(options_.ignore_layers, layer)) {
      role = Role::kIgnored;
    } else if (LayerMatchesAny(options_.room_layers, layer)) {
      role = Role::kRoom;
    } else if (LayerMatchesAny(options_.wall_layers, layer) ||
               LayerMatchesAny(options_.window_layers, layer)) {
      role = Role::kWall;
    } else if (LayerMatchesAny(options_.door_layers, layer)) {
      role = Role::kDoor;
    } else if (LayerMatchesAny(options_.stair_layers, layer)) {
      role = Role::kStair;
    } else if (LayerMatchesAny(options_.elevator_layers, layer)) {
      role = Role::kElevator;
    }
    if (role == Role::kNone && fallback_walls_) role = Role::kWall;
    cache_.emplace(layer, role);
    return role;
  }
  void SetFallbackWalls() {
    fallback_walls_ = true;
    cache_.clear();
  }
  bool fallback_walls() const { return fallback_walls_; }

 private:
  const DxfOptions& options_;
  bool fallback_walls_ = false;
  mutable std::map<std::string, Role> cache_;
};

// A swing arc: sweep 75-105 degrees (a quarter circle about the hinge).
bool QuarterArc(const dxf::Shape& s) {
  if (!s.is_arc) return false;
  const Vec2 u = s.arc_start - s.arc_center;
  const Vec2 v = s.arc_end - s.arc_center;
  if (u.norm() <= 0.0 || v.norm() <= 0.0) return false;
  return std::fabs(u.normalized().dot(v.normalized())) <= 0.2589;  // |cos| <= cos 75 deg
}

// The role of one shape: door symbols (door blocks, door inserts, and swing arcs of door radius
// drawn on a wall layer) before the layer's role.
Role ShapeRole(const dxf::Shape& s, const LayerRoles& roles, const DxfOptions& options) {
  if (s.door_symbol) return Role::kDoor;
  const Role layer = roles.Of(s.layer);
  if (layer == Role::kIgnored) return Role::kNone;
  if (layer == Role::kWall) {
    if (QuarterArc(s)) {
      const double r = (s.arc_start - s.arc_center).norm();
      if (r >= 0.9 * options.min_door_width_m && r <= options.max_door_width_m) return Role::kDoor;
    }
    return Role::kWall;
  }
  if (s.door_insert >= 0) return Role::kDoor;
  return layer;
}

struct Seg {
  Vec2 a;
  Vec2 b;
};

double Cross(const Vec2& u, const Vec2& v) { return u.x() * v.y() - u.y() * v.x(); }

// Coordinates in metres (after the unit scale and block expansion) beyond this are refused: past
// any georeferenced drawing (UTM northings stay below 1e7 m), and where a double keeps about
// 1e-8 m of precision at most.
constexpr double kMaxAbsMetres = 1e8;

Vec2 ClosestOnSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double len2 = d.squaredNorm();
  if (len2 <= 0.0) return a;
  const double t = std::clamp((p - a).dot(d) / len2, 0.0, 1.0);
  return a + t * d;
}

// A uniform grid over segments for radius queries. Each segment is registered in the cells that
// samples along it (at half the cell size) fall in; queries look one ring of cells further.
class SegmentIndex {
 public:
  SegmentIndex(const std::vector<Seg>& segs, double cell) : segs_(segs), cell_(cell) {
    for (size_t i = 0; i < segs.size(); ++i) {
      const Vec2& a = segs[i].a;
      const Vec2& b = segs[i].b;
      const int n = 1 + static_cast<int>(std::ceil((b - a).norm() / (0.5 * cell_)));
      int64_t last = std::numeric_limits<int64_t>::min();
      for (int k = 0; k <= n; ++k) {
        const int64_t key = Key(a + (b - a) * (static_cast<double>(k) / n));
        if (key == last) continue;
        last = key;
        auto& bucket = cells_[key];
        if (bucket.empty() || bucket.back() != static_cast<int>(i)) {
          bucket.push_back(static_cast<int>(i));
        }
      }
    }
  }
  // Indices of segments that may lie within `r` of the box [lo, hi], sorted and unique.
  std::vector<int> Query(const Vec2& lo, const Vec2& hi, double r) const {
    std::vector<int> out;
    const int64_t x0 = Cell(lo.x() - r) - 1, x1 = Cell(hi.x() + r) + 1;
    const int64_t y0 = Cell(lo.y() - r) - 1, y1 = Cell(hi.y() + r) + 1;
    if ((x1 - x0 + 1) * (y1 - y0 + 1) > 4'000'000) {  // huge query: scan everything
      for (size_t i = 0; i < segs_.size(); ++i) out.push_back(static_cast<int>(i));
      return out;
    }
    for (int64_t y = y0; y <= y1; ++y) {
      for (int64_t x = x0; x <= x1; ++x) {
        auto it = cells_.find(Pack(x, y));
        if (it != cells_.end()) out.insert(out.end(), it->second.begin(), it->second.end());
      }
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }
  std::vector<int> Near(const Vec2& p, double r) const { return Query(p, p, r); }

 private:
  int64_t Cell(double v) const { return core::SaturatingFloor(v / cell_); }
  static int64_t Pack(int64_t x, int64_t y) {
    return static_cast<int64_t>((static_cast<uint64_t>(x) << 32) ^
                                (static_cast<uint64_t>(y) & 0xffffffffULL));
  }
  int64_t Key(const Vec2& p) const { return Pack(Cell(p.x()), Cell(p.y())); }

  const std::vector<Seg>& segs_;
  double cell_;
  std::unordered_map<int64_t, std::vector<int>> cells_;  // lookups only; never iterated
};

// Shortest distance between segments [a0, a1] and [b0, b1].
double SegmentDistance(const Vec2& a0, const Vec2& a1, const Vec2& b0, const Vec2& b1) {
  if (core::SegmentsIntersect(a0, a1, b0, b1)) return 0.0;
  return std::min(std::min(core::PointSegmentDistance(a0, b0, b1), core::PointSegmentDistance(a1, b0, b1)),
                  std::min(core::PointSegmentDistance(b0, a0, a1), core::PointSegmentDistance(b1, a0, a1)));
}

// A door chord or an opening chord before the arrangement. `door`: a door symbol (swing arc,
// door block, a line on a door layer) marks it; a bare gap in the wall is an opening.
struct Chord {
  Vec2 a;
  Vec2 b;
  bool door = false;
};

class Builder {
 public:
  Builder(const DxfOptions& options, const dxf::Drawing& drawing, const LayerRoles& roles)
      : options_(options), drawing_(drawing), roles_(roles) {}

  Role RoleOf(const dxf::Shape& s) const { return ShapeRole(s, roles_, options_); }

  // Wall segments of the drawing, endpoints snapped together.
  void CollectWalls() {
    for (const dxf::Shape& s : drawing_.shapes) {
      if (RoleOf(s) != Role::kWall) continue;
      const int shape = static_cast<int>(wall_shapes_.size());
      wall_shapes_.push_back(&s);
      const size_t n = s.points.size();
      if (n < 2) continue;
      const size_t edges = s.closed ? n : n - 1;
      for (size_t i = 0; i < edges; ++i) {
        raw_.push_back({s.points[i], s.points[(i + 1) % n]});
        raw_shape_.push_back(shape);
      }
    }
  }
  size_t WallSegmentCount() const { return raw_.size(); }

  // Snaps wall endpoints together, drops furniture drawn on wall layers, and indexes the rest.
  void Snap() {
    Cluster();
    DropFurniture();
    Topology();
  }

  // The warning about furniture found by shape, or "".
  const std::string& furniture_warning() const { return furniture_warning_; }

 private:
  void Cluster() {
    // Greedy clustering of endpoints in input order: a point joins the first cluster whose
    // representative lies within the snap tolerance.
    const double tol = options_.snap_tolerance_m;
    std::unordered_map<int64_t, std::vector<int>> grid;  // lookups only
    auto cell = [&](double v) { return core::SaturatingFloor(v / tol); };
    auto pack = [](int64_t x, int64_t y) {
      return static_cast<int64_t>((static_cast<uint64_t>(x) << 32) ^
                                  (static_cast<uint64_t>(y) & 0xffffffffULL));
    };
    auto cluster_of = [&](const Vec2& p) {
      const int64_t cx = cell(p.x()), cy = cell(p.y());
      int best = -1;
      for (int64_t dy = -1; dy <= 1; ++dy) {
        for (int64_t dx = -1; dx <= 1; ++dx) {
          auto it = grid.find(pack(cx + dx, cy + dy));
          if (it == grid.end()) continue;
          for (int c : it->second) {
            if ((points_[static_cast<size_t>(c)] - p).norm() <= tol && (best < 0 || c < best)) {
              best = c;
            }
          }
        }
      }
      if (best >= 0) return best;
      points_.push_back(p);
      const int id = static_cast<int>(points_.size()) - 1;
      grid[pack(cx, cy)].push_back(id);
      return id;
    };
    // A wall drawn twice (outline lines plus a hatch of the same wall solid, copies on two
    // layers) counts once: duplicates would double vertex degrees and end caps.
    std::map<std::pair<int, int>, int> seen;  // vertex pair -> segment
    end_shape_.clear();
    for (size_t i = 0; i < raw_.size(); ++i) {
      const int a = cluster_of(raw_[i].a);
      const int b = cluster_of(raw_[i].b);
      if (a == b) continue;
      const auto [it, fresh] = seen.emplace(std::minmax(a, b), static_cast<int>(ends_.size()));
      if (fresh) {
        ends_.push_back({a, b});
        end_shape_.push_back(raw_shape_[i]);
      }
    }
  }

  // Furniture drawn on a wall layer (DxfOptions::max_furniture_size_m). Small closed shapes
  // (closed polylines, circles) are judged one by one: furniture unless they touch the wall
  // structure or continue a wall face; desks, chairs and tables that touch each other stay
  // furniture. Other small connected pieces are furniture unless they continue a wall face. The
  // structure is what is left: connected pieces larger than max_size. A drawing whose walls are
  // all small closed shapes (wall pieces drawn one by one) is judged by connected pieces alone.
  void DropFurniture() {
    const double max_size = options_.max_furniture_size_m;
    if (max_size <= 0.0 || ends_.empty()) return;
    for (const auto& [a, b] : ends_) segs_.push_back({P(a), P(b)});
    Box2Extent();
    const SegmentIndex index(segs_, cell_);
    std::vector<bool> small_closed(wall_shapes_.size(), false);
    for (size_t k = 0; k < wall_shapes_.size(); ++k) {
      const dxf::Shape& sh = *wall_shapes_[k];
      if (!sh.closed || sh.points.size() < 3) continue;
      core::Box2 box;
      for (const Vec2& p : sh.points) box.Extend(p);
      small_closed[k] = std::max(box.max.x() - box.min.x(), box.max.y() - box.min.y()) <= max_size;
    }
    FurniturePieces pieces = Pieces(index, small_closed, true);
    if (!pieces.any_large) pieces = Pieces(index, small_closed, false);
    if (!pieces.any_large) {
      segs_.clear();
      return;
    }
    const size_t n = ends_.size();
    // The structure's segments in an index of their own: dense furniture would make every
    // query of the full index scan thousands of its segments.
    std::vector<Seg> structure;
    for (size_t i = 0; i < n; ++i) {
      if (!pieces.small.at(pieces.of[i])) structure.push_back(segs_[i]);
    }
    const SegmentIndex structure_index(structure, cell_);
    // Per piece: kept when it continues a wall face, or (small closed shapes) touches the
    // structure.
    std::map<int, bool> keep;  // ordered: deterministic
    for (size_t i = 0; i < n; ++i) {
      const int piece = pieces.of[i];
      if (!pieces.small.at(piece)) continue;
      bool& k = keep[piece];
      if (!k) {
        k = ContinuesWallFace(segs_[i], structure, structure_index) ||
            (pieces.closed[i] && TouchesStructure(segs_[i], structure, structure_index));
      }
    }
    std::vector<std::pair<int, int>> kept_ends;
    std::vector<int> kept_shape;
    std::vector<bool> shape_kept(wall_shapes_.size(), false);
    std::vector<bool> shape_dropped(wall_shapes_.size(), false);
    std::set<int> dropped;
    for (size_t i = 0; i < n; ++i) {
      const int piece = pieces.of[i];
      const size_t shape = static_cast<size_t>(end_shape_[i]);
      if (pieces.small.at(piece) && !keep[piece]) {
        dropped.insert(piece);
        shape_dropped[shape] = true;
        continue;
      }
      shape_kept[shape] = true;
      kept_ends.push_back(ends_[i]);
      kept_shape.push_back(end_shape_[i]);
    }
    segs_.clear();
    if (dropped.empty()) return;
    ends_ = std::move(kept_ends);
    end_shape_ = std::move(kept_shape);
    std::map<std::string, int> per_layer;
    std::vector<const dxf::Shape*> shapes;
    for (size_t k = 0; k < wall_shapes_.size(); ++k) {
      if (shape_dropped[k] && !shape_kept[k]) {
        ++per_layer[wall_shapes_[k]->layer];
      } else {
        shapes.push_back(wall_shapes_[k]);
      }
    }
    wall_shapes_ = std::move(shapes);
    std::string layers;
    for (const auto& [layer, count] : per_layer) {
      layers += (layers.empty() ? "" : ", ") + layer + ": " + std::to_string(count);
    }
    const size_t count = dropped.size();
    furniture_warning_ =
        "furniture by shape: " + std::to_string(count) +
        (count == 1 ? " free-standing piece" : " free-standing pieces") +
        " on wall layers, at most " + core::FormatNumber(max_size) +
        " m and not in line with a wall, are not walls (shapes per layer: " + layers +
        "; max_furniture_size_m)";
  }

  // Wall segments grouped into pieces: connected through shared vertices or touching (within the
  // snap tolerance); with `separate_closed`, each small closed shape is a piece of its own that
  // joins nothing.
  struct FurniturePieces {
    std::vector<int> of;        // segment -> piece id (the lowest segment index in it)
    std::map<int, bool> small;  // piece -> bounding box side <= max_furniture_size_m
    std::vector<bool> closed;   // segment belongs to a separate small closed shape
    bool any_large = false;
  };

  FurniturePieces Pieces(const SegmentIndex& index, const std::vector<bool>& small_closed,
                         bool separate_closed) const {
    const size_t n = ends_.size();
    FurniturePieces out;
    out.closed.assign(n, false);
    if (separate_closed) {
      for (size_t i = 0; i < n; ++i)
        out.closed[i] = small_closed[static_cast<size_t>(end_shape_[i])];
    }
    std::vector<int> parent(n);
    for (size_t i = 0; i < n; ++i) parent[i] = static_cast<int>(i);
    auto find = [&](int x) {
      while (parent[static_cast<size_t>(x)] != x) {
        parent[static_cast<size_t>(x)] =
            parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
        x = parent[static_cast<size_t>(x)];
      }
      return x;
    };
    auto unite = [&](int x, int y) {
      x = find(x);
      y = find(y);
      if (x != y) parent[static_cast<size_t>(std::max(x, y))] = std::min(x, y);
    };
    // Segments join when they may: two separate closed shapes' segments only within one shape.
    auto may_join = [&](size_t i, size_t j) {
      if (!out.closed[i] && !out.closed[j]) return true;
      return out.closed[i] && out.closed[j] && end_shape_[i] == end_shape_[j];
    };
    std::vector<int> first_at(points_.size(), -1);
    const double tol = options_.snap_tolerance_m;
    for (size_t i = 0; i < n; ++i) {
      for (int v : {ends_[i].first, ends_[i].second}) {
        int& f = first_at[static_cast<size_t>(v)];
        if (f < 0) {
          f = static_cast<int>(i);
        } else if (may_join(static_cast<size_t>(f), i)) {
          unite(f, static_cast<int>(i));
        }
      }
      const Seg& s = segs_[i];
      for (int j : index.Query(s.a.cwiseMin(s.b), s.a.cwiseMax(s.b), tol)) {
        if (static_cast<size_t>(j) <= i || !may_join(i, static_cast<size_t>(j))) continue;
        const Seg& t = segs_[static_cast<size_t>(j)];
        if (SegmentDistance(s.a, s.b, t.a, t.b) <= tol) unite(static_cast<int>(i), j);
      }
    }
    // Closed shapes sharing a vertex with structure got joined to another piece's vertex only
    // when may_join allowed it; pieces of separate shapes are whole shapes.
    std::map<int, core::Box2> boxes;  // ordered: deterministic
    out.of.resize(n);
    for (size_t i = 0; i < n; ++i) {
      out.of[i] = find(static_cast<int>(i));
      core::Box2& box = boxes[out.of[i]];
      box.Extend(segs_[i].a);
      box.Extend(segs_[i].b);
    }
    for (const auto& [piece, box] : boxes) {
      const bool small = std::max(box.max.x() - box.min.x(), box.max.y() - box.min.y()) <=
                         options_.max_furniture_size_m;
      out.small[piece] = small;
      out.any_large = out.any_large || !small;
    }
    return out;
  }

  // True if segment s, of length >= 5 cm, continues a face of the structure longer than
  // max_wall_thickness_m (end caps do not count): parallel (5 deg), on the same line (2 cm),
  // beyond its end (projections onto the line do not overlap) and at most max_opening_width_m
  // away (a pier between two doors, a wall stub beside a gap).
  bool ContinuesWallFace(const Seg& s, const std::vector<Seg>& structure,
                         const SegmentIndex& index) const {
    const double len = (s.b - s.a).norm();
    if (len < 0.05) return false;
    const Vec2 u = (s.b - s.a) / len;
    const double reach = options_.max_opening_width_m;
    for (int j : index.Query(s.a.cwiseMin(s.b), s.a.cwiseMax(s.b), reach)) {
      const Seg& w = structure[static_cast<size_t>(j)];
      const double wl = (w.b - w.a).norm();
      if (wl <= options_.max_wall_thickness_m) continue;  // a jamb's end cap is no face to continue
      const Vec2 v = (w.b - w.a) / wl;
      if (std::fabs(Cross(u, v)) > 0.0872) continue;  // sin 5 deg
      if (std::fabs(Cross(v, s.a - w.a)) > 0.02 || std::fabs(Cross(v, s.b - w.a)) > 0.02) continue;
      const double s0 = (s.a - w.a).dot(v);
      const double s1 = (s.b - w.a).dot(v);
      const double lo = std::min(s0, s1);
      const double hi = std::max(s0, s1);
      const double gap = std::max(lo - wl, -hi);  // > 0: disjoint, the distance between them
      if (gap >= -0.02 && gap <= reach) return true;
    }
    return false;
  }

  // True if segment s touches the structure (within the snap tolerance).
  bool TouchesStructure(const Seg& s, const std::vector<Seg>& structure,
                        const SegmentIndex& index) const {
    const double tol = options_.snap_tolerance_m;
    for (int j : index.Query(s.a.cwiseMin(s.b), s.a.cwiseMax(s.b), tol)) {
      const Seg& t = structure[static_cast<size_t>(j)];
      if (SegmentDistance(s.a, s.b, t.a, t.b) <= tol) return true;
    }
    return false;
  }

  void Topology() {
    degree_.assign(points_.size(), 0);
    for (const auto& [a, b] : ends_) {
      ++degree_[static_cast<size_t>(a)];
      ++degree_[static_cast<size_t>(b)];
    }
    incident_.assign(points_.size(), {});
    for (size_t i = 0; i < ends_.size(); ++i) {
      incident_[static_cast<size_t>(ends_[i].first)].push_back(static_cast<int>(i));
      incident_[static_cast<size_t>(ends_[i].second)].push_back(static_cast<int>(i));
    }
    segs_.clear();
    for (const auto& [a, b] : ends_) segs_.push_back({P(a), P(b)});
    splits_.assign(segs_.size(), {});
    Box2Extent();
    index_ = std::make_unique<SegmentIndex>(segs_, cell_);
  }

 public:
  // Door chords and gap closures, in this order: facing wall ends (centre-line walls), facing end
  // caps (wall solids), short gaps to any wall, door swing arcs.
  void FindGaps() {
    FacingEnds();
    FacingCaps();
    ShortGaps();
    DoorLines();
    SwingArcs();
    MarkDoorSymbols();
  }

  std::vector<dxf::ArrSegment> ArrangementInput() const {
    std::vector<dxf::ArrSegment> out;
    for (size_t i = 0; i < segs_.size(); ++i) {
      // A wall with points inserted on it (chord ends) is cut there, so the chord end is exactly
      // a vertex of the wall.
      std::vector<std::pair<double, Vec2>> cuts;
      const Vec2 d = segs_[i].b - segs_[i].a;
      for (const Vec2& p : splits_[i]) cuts.emplace_back((p - segs_[i].a).dot(d), p);
      std::sort(cuts.begin(), cuts.end(),
                [](const auto& x, const auto& y) { return x.first < y.first; });
      Vec2 prev = segs_[i].a;
      for (const auto& cut : cuts) {
        out.push_back({prev, cut.second, -1});
        prev = cut.second;
      }
      out.push_back({prev, segs_[i].b, -1});
    }
    for (const Seg& c : closures_) out.push_back({c.a, c.b, -1});
    for (size_t i = 0; i < chords_.size(); ++i) {
      out.push_back({chords_[i].a, chords_[i].b, static_cast<int>(i)});
    }
    return out;
  }

  const std::vector<Chord>& chords() const { return chords_; }
  const std::vector<Seg>& closures() const { return closures_; }
  const std::vector<const dxf::Shape*>& wall_shapes() const { return wall_shapes_; }

 private:
  Vec2 P(int i) const { return points_[static_cast<size_t>(i)]; }

  void Box2Extent() {
    core::Box2 box;
    for (const Vec2& p : points_) box.Extend(p);
    const double extent =
        box.Empty() ? 1.0 : std::max(box.max.x() - box.min.x(), box.max.y() - box.min.y());
    cell_ = std::max(0.5, extent / 2048.0);
  }

  // Ends of degree 1 that do not touch another wall.
  void FindFreeEnds() {
    for (size_t v = 0; v < points_.size(); ++v) {
      if (degree_[v] != 1) continue;
      const int own = incident_[v][0];
      bool touches = false;
      for (int s : index_->Near(points_[v], options_.snap_tolerance_m)) {
        if (s == own) continue;
        if (core::PointSegmentDistance(points_[v], segs_[static_cast<size_t>(s)].a,
                                       segs_[static_cast<size_t>(s)].b) <=
            options_.snap_tolerance_m) {
          touches = true;
          break;
        }
      }
      if (touches) continue;
      const auto& e = ends_[static_cast<size_t>(own)];
      const int other = e.first == static_cast<int>(v) ? e.second : e.first;
      free_.push_back(static_cast<int>(v));
      free_dir_.push_back((points_[v] - P(other)).normalized());
    }
    used_.assign(free_.size(), false);
  }

  // True if segment [a, b] (shrunk by 1 cm at both ends) meets no wall.
  bool Clear(const Vec2& a, const Vec2& b) const {
    const double len = (b - a).norm();
    if (len <= 0.02) return true;
    const Vec2 u = (b - a) / len;
    const Vec2 a2 = a + 0.01 * u;
    const Vec2 b2 = b - 0.01 * u;
    const Vec2 lo = a2.cwiseMin(b2);
    const Vec2 hi = a2.cwiseMax(b2);
    for (int s : index_->Query(lo, hi, 0.0)) {
      const Seg& w = segs_[static_cast<size_t>(s)];
      if (core::SegmentsIntersect(a2, b2, w.a, w.b)) return false;
    }
    for (const Seg& c : closures_) {
      if (core::SegmentsIntersect(a2, b2, c.a, c.b)) return false;
    }
    return true;
  }

  // A gap of `width` becomes a wall closure, a door chord or an opening chord.
  void AddGap(const Vec2& a, const Vec2& b) {
    const double width = (b - a).norm();
    if (width < options_.min_door_width_m) {
      closures_.push_back({a, b});
    } else {
      chords_.push_back({a, b, false});
    }
  }

  void FacingEnds() {
    FindFreeEnds();
    const double reach = options_.max_opening_width_m;
    std::vector<Seg> found;  // gaps between facing free ends
    std::vector<Seg> pts;
    for (int v : free_) pts.push_back({P(v), P(v)});
    SegmentIndex free_index(pts, std::max(cell_, reach));
    std::vector<int> best(free_.size(), -1);
    for (size_t i = 0; i < free_.size(); ++i) {
      double best_d = std::numeric_limits<double>::infinity();
      const Vec2 a = P(free_[i]);
      for (int j : free_index.Near(a, reach)) {
        if (static_cast<size_t>(j) == i) continue;
        const Vec2 v = P(free_[static_cast<size_t>(j)]) - a;
        const double d = v.norm();
        if (d <= 0.0 || d > reach || d >= best_d) continue;
        if (free_dir_[i].dot(v / d) < kParallelCos) continue;
        if (free_dir_[static_cast<size_t>(j)].dot(-v / d) < kParallelCos) continue;
        best_d = d;
        best[i] = j;
      }
    }
    for (size_t i = 0; i < free_.size(); ++i) {
      const int j = best[i];
      if (j < 0 || static_cast<size_t>(j) < i || best[static_cast<size_t>(j)] != static_cast<int>(i)) {
        continue;
      }
      const Vec2 a = P(free_[i]);
      const Vec2 b = P(free_[static_cast<size_t>(j)]);
      if (!Clear(a, b)) continue;
      used_[i] = used_[static_cast<size_t>(j)] = true;
      found.push_back({a, b});
    }
    // A wall drawn as two face lines, open at the jambs (no end caps), leaves the same gap on
    // both faces. Chords on both faces would leave the slot between them to neither room, and a
    // portal between the faces would lie up to half a wall thickness off both rooms' boundaries.
    // Instead the jambs are closed as wall and one chord runs along the wall's centre line, jamb
    // to jamb: each room reaches into its half of the slot, and the chord is their shared
    // boundary, for any wall up to max_wall_thickness_m.
    std::vector<int> twin(found.size(), -1);
    std::vector<std::pair<Vec2, Vec2>> twin_ends(found.size());
    for (size_t i = 0; i < found.size(); ++i) {
      const Seg& gi = found[i];
      const double wi = (gi.b - gi.a).norm();
      const Vec2 ui = (gi.b - gi.a) / wi;
      double best_off = std::numeric_limits<double>::infinity();
      for (size_t j = 0; j < found.size(); ++j) {
        if (i == j) continue;
        const Seg& gj = found[j];
        const Vec2 uj = (gj.b - gj.a).normalized();
        if (std::fabs(ui.dot(uj)) < kParallelCos) continue;
        Vec2 ja = gj.a;
        Vec2 jb = gj.b;
        if (ui.dot(uj) < 0.0) std::swap(ja, jb);
        const double off = std::fabs(Cross(ui, ja - gi.a));
        if (off < 2.0 * options_.snap_tolerance_m || off > options_.max_wall_thickness_m + 1e-9 ||
            off >= best_off) {
          continue;
        }
        // Jambs roughly across the wall: the ends shift along it by at most half the offset.
        const double shift = 0.5 * off + 0.02;
        if (std::fabs((ja - gi.a).dot(ui)) > shift || std::fabs((jb - gi.b).dot(ui)) > shift) {
          continue;
        }
        best_off = off;
        twin[i] = static_cast<int>(j);
        twin_ends[i] = {ja, jb};
      }
    }
    for (size_t i = 0; i < found.size(); ++i) {
      const int j = twin[i];
      if (j >= 0 && twin[static_cast<size_t>(j)] == static_cast<int>(i)) {
        if (static_cast<size_t>(j) < i) continue;  // done with its twin
        const Seg& gi = found[i];
        const auto [ja, jb] = twin_ends[i];
        const Vec2 ma = 0.5 * (gi.a + ja);
        const Vec2 mb = 0.5 * (gi.b + jb);
        if (Clear(gi.a, ja) && Clear(gi.b, jb) && Clear(ma, mb)) {
          // Each jamb closure in two halves that meet at the chord's end: a computed midpoint
          // is not exactly on the segment (off axis), and the exact arrangement would leave a
          // hair gap beside the chord through which the rooms merge.
          closures_.push_back({gi.a, ma});
          closures_.push_back({ma, ja});
          closures_.push_back({gi.b, mb});
          closures_.push_back({mb, jb});
          AddGap(ma, mb);
          continue;
        }
        AddGap(found[static_cast<size_t>(j)].a, found[static_cast<size_t>(j)].b);
      }
      AddGap(found[i].a, found[i].b);
    }
  }

  // Wall-solid end caps: short segments whose two neighbours run parallel, away from the gap.
  struct Cap {
    int seg;
    Vec2 mid;
    Vec2 facing;  // unit, from the wall towards the gap
    double length;
  };

  // The neighbour of vertex v other than segment `seg` that is most perpendicular to `dir`;
  // returns its unit direction away from v, or zero if none.
  Vec2 Neighbour(int v, int seg, const Vec2& dir) const {
    Vec2 best = Vec2::Zero();
    double best_c = 2.0;
    for (int s : incident_[static_cast<size_t>(v)]) {
      if (s == seg) continue;
      const auto& e = ends_[static_cast<size_t>(s)];
      const int other = e.first == v ? e.second : e.first;
      const Vec2 w = (P(other) - P(v)).normalized();
      const double c = std::fabs(w.dot(dir));
      if (c < best_c) {
        best_c = c;
        best = w;
      }
    }
    return best_c < kPerpSin ? best : Vec2::Zero();
  }

  void FacingCaps() {
    std::vector<Cap> caps;
    for (size_t i = 0; i < ends_.size(); ++i) {
      const auto [p, q] = ends_[i];
      const Vec2 d = P(q) - P(p);
      const double len = d.norm();
      if (len < 0.02 || len > options_.max_wall_thickness_m) continue;
      if (degree_[static_cast<size_t>(p)] < 2 || degree_[static_cast<size_t>(q)] < 2) continue;
      const Vec2 u = d / len;
      const Vec2 wp = Neighbour(p, static_cast<int>(i), u);
      const Vec2 wq = Neighbour(q, static_cast<int>(i), u);
      if (wp.isZero() || wq.isZero() || wp.dot(wq) < kParallelCos) continue;
      caps.push_back({static_cast<int>(i), 0.5 * (P(p) + P(q)), -(wp + wq).normalized(), len});
    }
    std::vector<int> best(caps.size(), -1);
    std::vector<Seg> mids;
    for (const Cap& c : caps) mids.push_back({c.mid, c.mid});
    const SegmentIndex cap_index(mids, std::max(cell_, options_.max_opening_width_m));
    for (size_t i = 0; i < caps.size(); ++i) {
      double best_d = std::numeric_limits<double>::infinity();
      for (int jj : cap_index.Near(caps[i].mid, options_.max_opening_width_m)) {
        const size_t j = static_cast<size_t>(jj);
        if (i == j) continue;
        const Vec2 v = caps[j].mid - caps[i].mid;
        const double d = v.norm();
        if (d <= 0.0 || d > options_.max_opening_width_m || d >= best_d) continue;
        if (caps[i].facing.dot(v / d) < kParallelCos) continue;
        if (caps[j].facing.dot(-v / d) < kParallelCos) continue;
        const double ratio = caps[i].length / caps[j].length;
        if (ratio < 0.67 || ratio > 1.5) continue;
        best_d = d;
        best[i] = static_cast<int>(j);
      }
    }
    for (size_t i = 0; i < caps.size(); ++i) {
      const int j = best[i];
      if (j < 0 || static_cast<size_t>(j) < i || best[static_cast<size_t>(j)] != static_cast<int>(i)) {
        continue;
      }
      const Cap& c1 = caps[i];
      const Cap& c2 = caps[static_cast<size_t>(j)];
      // The slot between the caps must be empty: check both faces and the centre line.
      const Seg& s1 = segs_[static_cast<size_t>(c1.seg)];
      const Seg& s2 = segs_[static_cast<size_t>(c2.seg)];
      const Vec2 n1 = (s1.b - s1.a).normalized();
      const Vec2 q_a = ClosestOnSegment(s1.a, s2.a, s2.b);
      const Vec2 q_b = ClosestOnSegment(s1.b, s2.a, s2.b);
      const Vec2 inset = 0.02 * n1;
      if (!Clear(c1.mid, c2.mid) || !Clear(s1.a + inset, q_a + inset) ||
          !Clear(s1.b - inset, q_b - inset)) {
        continue;
      }
      splits_[static_cast<size_t>(c1.seg)].push_back(c1.mid);
      splits_[static_cast<size_t>(c2.seg)].push_back(c2.mid);
      AddGap(c1.mid, c2.mid);
    }
  }

  void ShortGaps() {
    const double reach = options_.max_wall_gap_m;
    if (reach <= 0.0) return;
    for (size_t i = 0; i < free_.size(); ++i) {
      if (used_[i]) continue;
      const int v = free_[i];
      const Vec2 p = P(v);
      const int own = incident_[static_cast<size_t>(v)][0];
      double best_d = std::numeric_limits<double>::infinity();
      int best_s = -1;
      Vec2 best_q = Vec2::Zero();
      for (int s : index_->Near(p, reach)) {
        if (s == own) continue;
        const Seg& w = segs_[static_cast<size_t>(s)];
        const Vec2 q = ClosestOnSegment(p, w.a, w.b);
        const double d = (q - p).norm();
        if (d < best_d) {
          best_d = d;
          best_s = s;
          best_q = q;
        }
      }
      if (best_s < 0 || best_d > reach) continue;
      const Seg& w = segs_[static_cast<size_t>(best_s)];
      // Prefer the wall's endpoint when it is the nearest point (no cut needed).
      if ((best_q - w.a).norm() > 1e-9 && (best_q - w.b).norm() > 1e-9) {
        splits_[static_cast<size_t>(best_s)].push_back(best_q);
      }
      used_[i] = true;
      closures_.push_back({p, best_q});
    }
  }

  // Snaps `p` onto the walls: to a wall vertex within `tol`, else onto the nearest wall segment
  // within `tol` (cutting it there). Returns false if no wall is that close.
  bool SnapToWall(Vec2* p, double tol) {
    double best_v = std::numeric_limits<double>::infinity();
    int vertex = -1;
    double best_s = std::numeric_limits<double>::infinity();
    int seg = -1;
    Vec2 on = Vec2::Zero();
    for (int s : index_->Near(*p, tol)) {
      const auto& e = ends_[static_cast<size_t>(s)];
      for (int v : {e.first, e.second}) {
        const double d = (P(v) - *p).norm();
        if (d < best_v || (d == best_v && v < vertex)) {
          best_v = d;
          vertex = v;
        }
      }
      const Seg& w = segs_[static_cast<size_t>(s)];
      const Vec2 q = ClosestOnSegment(*p, w.a, w.b);
      const double d = (q - *p).norm();
      if (d < best_s) {
        best_s = d;
        seg = s;
        on = q;
      }
    }
    if (vertex >= 0 && best_v <= tol && best_v <= best_s + 0.5 * tol) {
      *p = P(vertex);
      return true;
    }
    if (seg >= 0 && best_s <= tol) {
      splits_[static_cast<size_t>(seg)].push_back(on);
      *p = on;
      return true;
    }
    return false;
  }

  // Distance from p to the nearest wall segment parallel to u within `reach` (infinity if none).
  double ParallelWallDistance(const Vec2& p, const Vec2& u, double reach) const {
    double best = std::numeric_limits<double>::infinity();
    for (int s : index_->Near(p, reach)) {
      const Seg& w = segs_[static_cast<size_t>(s)];
      const double len = (w.b - w.a).norm();
      if (len <= 0.0 || std::fabs(Cross(u, (w.b - w.a) / len)) > kPerpSin) continue;
      best = std::min(best, core::PointSegmentDistance(p, w.a, w.b));
    }
    return best <= reach ? best : std::numeric_limits<double>::infinity();
  }

  double NearestWallDistance(const Vec2& p, double reach) const {
    double best = std::numeric_limits<double>::infinity();
    for (int s : index_->Near(p, reach)) {
      const Seg& w = segs_[static_cast<size_t>(s)];
      best = std::min(best, core::PointSegmentDistance(p, w.a, w.b));
    }
    return best;
  }

  bool CoveredByChord(const Vec2& a, const Vec2& b) const {
    const Vec2 mid = 0.5 * (a + b);
    const Vec2 u = (b - a).normalized();
    const double reach = 0.5 * options_.max_wall_thickness_m + 0.05;
    for (const Chord& c : chords_) {
      const Vec2 v = (c.b - c.a).normalized();
      if (std::fabs(Cross(u, v)) > kPerpSin) continue;
      if (core::PointSegmentDistance(mid, c.a, c.b) <= reach) return true;
    }
    for (const Seg& c : closures_) {
      if ((c.b - c.a).norm() < 0.1) continue;
      const Vec2 v = (c.b - c.a).normalized();
      if (std::fabs(Cross(u, v)) > kPerpSin) continue;
      if (core::PointSegmentDistance(mid, c.a, c.b) <= reach) return true;
    }
    return false;
  }

  // Door-layer lines across an opening (threshold or door-marker lines, a closed leaf): both ends
  // on walls, the middle clear of them, nothing crossed, of door width. Each becomes a door
  // chord unless a chord already spans the opening.
  void DoorLines() {
    for (const dxf::Shape& s : drawing_.shapes) {
      if (s.is_arc || s.points.size() != 2 || RoleOf(s) != Role::kDoor) continue;
      Vec2 a = s.points[0];
      Vec2 b = s.points[1];
      const double width = (b - a).norm();
      if (width < options_.min_door_width_m || width > options_.max_door_width_m) continue;
      const double tol = 0.05;
      if (NearestWallDistance(a, 2.0 * tol) > tol || NearestWallDistance(b, 2.0 * tol) > tol) {
        continue;
      }
      if (NearestWallDistance(0.5 * (a + b), 0.5 * width) < std::min(0.1, 0.25 * width)) continue;
      if (CoveredByChord(a, b) || !Clear(a, b)) continue;
      SnapToWall(&a, tol);
      SnapToWall(&b, tol);
      chords_.push_back({a, b, true});
    }
  }

  void SwingArcs() {
    struct Swing {
      Vec2 hinge;
      Vec2 tip;
      double radius;
    };
    std::vector<Swing> swings;
    for (const dxf::Shape& s : drawing_.shapes) {
      if (!s.is_arc || RoleOf(s) != Role::kDoor) continue;
      const double r = (s.arc_start - s.arc_center).norm();
      if (r < 0.9 * options_.min_door_width_m || r > options_.max_door_width_m) continue;
      const Vec2 h = s.arc_center;
      const double cos_sweep =
          (s.arc_start - h).normalized().dot((s.arc_end - h).normalized());
      if (cos_sweep > 0.94) continue;  // sweep under ~20 deg: not a door swing
      // The closed leaf runs along the wall the door sits in: that wall, parallel to the leaf,
      // ends at the hinge; and its tip touches the far jamb, while the open leaf's tip usually
      // stands in free space.
      double best_score = std::numeric_limits<double>::infinity();
      Vec2 tip = Vec2::Zero();
      for (const Vec2& e : {s.arc_start, s.arc_end}) {
        const Vec2 u = (e - h) / r;
        const double reach = std::max(0.5 * r, options_.max_wall_thickness_m);
        const double score =
            ParallelWallDistance(h, u, reach) + 0.5 * std::min(r, NearestWallDistance(e, r));
        if (score < best_score) {
          best_score = score;
          tip = e;
        }
      }
      if (!std::isfinite(best_score)) continue;
      swings.push_back({h, tip, r});
    }
    // Double doors: two leaves whose tips meet become one chord from hinge to hinge.
    std::vector<bool> merged(swings.size(), false);
    std::vector<std::pair<Vec2, Vec2>> spans;
    for (size_t i = 0; i < swings.size(); ++i) {
      if (merged[i]) continue;
      for (size_t j = i + 1; j < swings.size(); ++j) {
        if (merged[j]) continue;
        const double tol = 0.15 * std::min(swings[i].radius, swings[j].radius) + 0.02;
        if ((swings[i].tip - swings[j].tip).norm() <= tol) {
          merged[i] = merged[j] = true;
          spans.emplace_back(swings[i].hinge, swings[j].hinge);
          break;
        }
      }
      if (!merged[i]) spans.emplace_back(swings[i].hinge, swings[i].tip);
    }
    for (auto [a, b] : spans) {
      if (CoveredByChord(a, b)) continue;
      const double width = (b - a).norm();
      const double tol = std::max(0.05, 0.15 * width);
      const bool a_on = SnapToWall(&a, std::max(0.05, options_.max_wall_thickness_m * 0.5));
      const bool b_on = SnapToWall(&b, tol);
      // A chord end that found no wall is pushed 2 cm further, so it crosses a wall it nearly
      // touches rather than leaving a sliver gap (the overshoot is a dangling edge, dropped).
      const Vec2 u = (b - a).normalized();
      if (!a_on) a -= 0.02 * u;
      if (!b_on) b += 0.02 * u;
      chords_.push_back({a, b, true});
    }
  }

  // A gap chord is a door when door-layer geometry (a swing arc, a leaf, a door block) comes
  // within reach of its middle half: a leaf hinged at a jamb or an arc ending at the far jamb is
  // a quarter of the width from it, plus half a wall where the symbol sits on a wall face.
  void MarkDoorSymbols() {
    std::vector<Seg> door_segs;
    for (const dxf::Shape& s : drawing_.shapes) {
      if (RoleOf(s) != Role::kDoor || s.points.empty()) continue;
      const size_t n = s.points.size();
      if (n == 1) door_segs.push_back({s.points[0], s.points[0]});
      const size_t edges = (s.closed && n > 2) ? n : n - 1;
      for (size_t i = 0; i < edges; ++i) door_segs.push_back({s.points[i], s.points[(i + 1) % n]});
    }
    if (door_segs.empty()) return;
    const SegmentIndex index(door_segs, cell_);
    for (Chord& c : chords_) {
      if (c.door) continue;
      const double width = (c.b - c.a).norm();
      const Vec2 m0 = c.a + 0.25 * (c.b - c.a);
      const Vec2 m1 = c.a + 0.75 * (c.b - c.a);
      const double reach = std::min(0.5 * width, 0.5 * options_.max_wall_thickness_m + 0.1);
      for (int k : index.Query(m0.cwiseMin(m1), m0.cwiseMax(m1), reach)) {
        const Seg& d = door_segs[static_cast<size_t>(k)];
        if (SegmentDistance(d.a, d.b, m0, m1) <= reach) {
          c.door = true;
          break;
        }
      }
    }
  }

  const DxfOptions& options_;
  const dxf::Drawing& drawing_;
  const LayerRoles& roles_;
  std::vector<const dxf::Shape*> wall_shapes_;
  std::vector<Seg> raw_;
  std::vector<int> raw_shape_;  // raw_[i] comes from wall_shapes_[raw_shape_[i]]
  std::vector<int> end_shape_;  // ends_[i] comes from wall_shapes_[end_shape_[i]] (the first)
  std::string furniture_warning_;
  std::vector<Vec2> points_;                 // snapped vertices
  std::vector<std::pair<int, int>> ends_;    // wall segments as vertex pairs
  std::vector<Seg> segs_;                    // same, as coordinates
  std::vector<int> degree_;
  std::vector<std::vector<int>> incident_;
  std::vector<std::vector<Vec2>> splits_;    // points to cut each wall segment at
  double cell_ = 1.0;
  std::unique_ptr<SegmentIndex> index_;
  std::vector<int> free_;
  std::vector<Vec2> free_dir_;
  std::vector<bool> used_;
  std::vector<Seg> closures_;
  std::vector<Chord> chords_;
};

// Removes repeated and collinear vertices (cross product below 1e-9 m^2).
core::Ring CleanRing(const core::Ring& ring) {
  core::Ring r = ring;
  bool changed = true;
  while (changed && r.size() > 3) {
    changed = false;
    core::Ring out;
    const size_t n = r.size();
    for (size_t i = 0; i < n; ++i) {
      const Vec2& prev = out.empty() ? r[(i + n - 1) % n] : out.back();
      const Vec2& cur = r[i];
      const Vec2& next = r[(i + 1) % n];
      if ((cur - prev).norm() < 1e-9 || std::fabs(Cross(cur - prev, next - cur)) < 1e-9) {
        if ((cur - prev).norm() < 1e-9 || (cur - prev).dot(next - cur) > 0.0) {
          changed = true;
          continue;
        }
      }
      out.push_back(cur);
    }
    if (out.size() < 3) break;
    r = std::move(out);
  }
  return r;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The areas that look like rooms: the largest faces that together cover 90 % of the enclosed
// area (wall bands and slivers drop out of the statistic, whatever the unit).
double RoomLikeMedianArea(std::vector<double> areas) {
  std::sort(areas.begin(), areas.end(), std::greater<double>());
  double total = 0.0;
  for (double a : areas) total += a;
  std::vector<double> top;
  double sum = 0.0;
  for (double a : areas) {
    if (sum >= 0.9 * total) break;
    top.push_back(a);
    sum += a;
  }
  return Median(top);
}

// Where the unit scale came from, for messages.
std::string UnitSource(const DxfOptions& options, const dxf::Drawing& drawing) {
  if (options.unit_scale_m > 0.0) return "as set by --units";
  const double header = dxf::InsunitsToMetres(drawing.insunits);
  if (drawing.unit_scale_m != (header > 0.0 ? header : 1.0)) return "chosen by the unit check";
  if (drawing.insunits < 0) return "no $INSUNITS: metres";
  if (drawing.insunits == 0) return "$INSUNITS = 0, unitless: metres";
  return "$INSUNITS = " + std::to_string(drawing.insunits);
}

// The --units value (of those the CLI knows by name) that brings `area_m2` closest to `typical_m2`
// (compared in log scale) within [lo_m2, hi_m2]; "" if none does. Sets the area it gives.
std::string SuggestUnits(double area_m2, double scale_m, double typical_m2, double lo_m2,
                         double hi_m2, double* suggested_m2) {
  struct Unit {
    const char* name;
    double metres;
  };
  constexpr Unit kUnits[] = {{"mm", 0.001}, {"cm", 0.01}, {"dm", 0.1},
                             {"m", 1.0},    {"in", 0.0254}, {"ft", 0.3048}};
  std::string best;
  double best_score = std::numeric_limits<double>::infinity();
  for (const Unit& u : kUnits) {
    if (std::fabs(u.metres - scale_m) <= 1e-12 * scale_m) continue;
    const double ratio = u.metres / scale_m;
    const double area = area_m2 * ratio * ratio;
    if (!(area >= lo_m2 && area <= hi_m2)) continue;
    const double score = std::fabs(std::log(area / typical_m2));
    if (score < best_score) {
      best_score = score;
      best = u.name;
      *suggested_m2 = area;
    }
  }
  return best;
}

// "median X m^2 at S m per drawing unit (source); --units U makes it Y m^2".
std::string UnitsAdvice(double median_m2, const DxfOptions& options, const dxf::Drawing& drawing) {
  std::string out = "median " + core::FormatNumber(median_m2) + " m^2 at " +
                    core::FormatNumber(drawing.unit_scale_m) + " m per drawing unit (" +
                    UnitSource(options, drawing) + ")";
  // Rooms: typically 25 m^2, plausible 4..2000 m^2.
  double suggested = 0.0;
  const std::string unit = SuggestUnits(median_m2, drawing.unit_scale_m, 25.0, 4.0, 2000.0,
                                        &suggested);
  if (unit.empty()) return out + "; check the drawing's units (--units)";
  return out + "; --units " + unit + " would make it " + core::FormatNumber(suggested) + " m^2";
}

// For drawings so small or so large that no face survives (walls snap together): the walls'
// extent, with the units that make it a building (typically 20 x 20 m, plausible 4 m^2..0.1 km^2).
// "" when the extent is plausible.
std::string ExtentAdvice(const core::Box2& box, const DxfOptions& options,
                         const dxf::Drawing& drawing) {
  if (box.Empty()) return "";
  const double w = box.max.x() - box.min.x();
  const double h = box.max.y() - box.min.y();
  const double area = std::max(w, 1e-300) * std::max(h, 1e-300);
  if (std::max(w, h) >= 2.0 && std::max(w, h) <= 2000.0) return "";
  std::string out = "the walls span " + core::FormatNumber(w) + " x " + core::FormatNumber(h) +
                    " m at " + core::FormatNumber(drawing.unit_scale_m) + " m per drawing unit (" +
                    UnitSource(options, drawing) + ")";
  double suggested = 0.0;
  const std::string unit =
      SuggestUnits(area, drawing.unit_scale_m, 400.0, 4.0, 1e5, &suggested);
  if (unit.empty()) return out + "; check the drawing's units (--units)";
  const double k = std::sqrt(suggested / area);
  return out + "; --units " + unit + " would make it " + core::FormatNumber(w * k) + " x " +
         core::FormatNumber(h * k) + " m";
}

std::string LayerList(const std::vector<std::string>& layers) {
  std::string out;
  const size_t shown = std::min<size_t>(layers.size(), 20);
  for (size_t i = 0; i < shown; ++i) out += (i ? ", " : "") + layers[i];
  if (layers.size() > shown) out += ", ... (" + std::to_string(layers.size() - shown) + " more)";
  return out;
}

// The first five patterns, then how many more.
std::string PatternList(const std::vector<std::string>& patterns) {
  constexpr size_t kShown = 5;
  std::string out;
  for (size_t i = 0; i < patterns.size() && i < kShown; ++i) out += (i ? ", " : "") + patterns[i];
  if (patterns.size() > kShown)
    out += ", ... (" + std::to_string(patterns.size() - kShown) + " more)";
  return out;
}

// BadInput when a point of the expanded drawing lies beyond kMaxAbsMetres: a wrong unit or a
// block scaled out of all proportion, not a building.
core::Status CheckExtentInMetres(const dxf::Drawing& drawing) {
  auto beyond = [](const Vec2& p) {
    return !(std::fabs(p.x()) <= kMaxAbsMetres && std::fabs(p.y()) <= kMaxAbsMetres);
  };
  auto refuse = [&](const Vec2& p, const std::string& what, const std::string& layer) {
    return core::BadInput(what + " on layer " + layer + " at (" + core::FormatNumber(p.x()) +
                          ", " + core::FormatNumber(p.y()) + ") m, beyond " +
                          core::FormatNumber(kMaxAbsMetres) + " m at " +
                          core::FormatNumber(drawing.unit_scale_m) +
                          " m per drawing unit: is the unit right (--units)?");
  };
  for (const dxf::Shape& shape : drawing.shapes) {
    for (const Vec2& p : shape.points) {
      if (beyond(p)) return refuse(p, "a point of a " + shape.entity, shape.layer);
    }
  }
  for (const dxf::Text& text : drawing.texts) {
    if (beyond(text.position)) return refuse(text.position, "a text", text.layer);
  }
  return core::Status::Ok();
}

// When no shape lies on a wall layer: every layer of no other role that is not ignored holds
// walls. Returns the warning saying so ("" when wall layers exist or nothing would change).
std::string UseFallbackWalls(const dxf::Drawing& drawing, const DxfOptions& options,
                             LayerRoles& roles) {
  for (const dxf::Shape& s : drawing.shapes) {
    if (ShapeRole(s, roles, options) == Role::kWall) return "";
  }
  roles.SetFallbackWalls();
  std::set<std::string> used;  // sorted: deterministic
  for (const dxf::Shape& s : drawing.shapes) {
    if (ShapeRole(s, roles, options) == Role::kWall) used.insert(s.layer);
  }
  if (used.empty()) return "";
  return "no layer matches wall_layers: walls taken from the layers of no other role: " +
         LayerList(std::vector<std::string>(used.begin(), used.end())) + " (see --layers)";
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t i = static_cast<size_t>(std::floor(q * static_cast<double>(v.size() - 1) + 0.5));
  return v[std::min(i, v.size() - 1)];
}

// The sizes the unit check (dxf_units.hpp) weighs, at the drawing's current scale.
dxf::UnitEvidence GatherUnitEvidence(const dxf::Drawing& drawing, const LayerRoles& roles) {
  std::vector<double> xs;
  std::vector<double> ys;
  std::vector<double> radii;
  std::vector<double> areas;
  for (const dxf::Shape& s : drawing.shapes) {
    const Role role = roles.Of(s.layer);
    if (role == Role::kWall && !s.door_symbol) {
      for (const Vec2& p : s.points) {
        xs.push_back(p.x());
        ys.push_back(p.y());
      }
    }
    const bool door =
        s.door_symbol || (s.door_insert >= 0 && role != Role::kWall) || role == Role::kDoor;
    if (door && QuarterArc(s)) radii.push_back((s.arc_start - s.arc_center).norm());
    if (role == Role::kRoom && s.closed && s.points.size() >= 3) {
      const double a = std::fabs(core::SignedArea(s.points));
      if (a > 0.0) areas.push_back(a);
    }
  }
  dxf::UnitEvidence e;
  e.extent_w_m = Quantile(xs, 0.99) - Quantile(xs, 0.01);
  e.extent_h_m = Quantile(ys, 0.99) - Quantile(ys, 0.01);
  e.doors = static_cast<int>(radii.size());
  e.door_radius_m = Quantile(radii, 0.5);
  e.rooms = static_cast<int>(areas.size());
  e.room_area_m2 = Quantile(areas, 0.5);
  return e;
}

// Texts that may name rooms: on text_layers, non-empty, and not on an ignored layer unless that
// layer is a text or annotation layer by name (dimension texts, furniture labels stay out).
std::vector<const dxf::Text*> NameTexts(const dxf::Drawing& drawing, const DxfOptions& options,
                                        const LayerRoles& roles) {
  static const std::vector<std::string> kTextLayers = {"*TEXT*", "*ANNO*", "*BESCHRIFT*",
                                                       "*NAME*", "*IDEN*", "*NUM*"};
  static const std::vector<std::string> kDimensionLayers = {"*DIM*", "*BEMA*", "*COTA*", "*COTE*"};
  std::vector<const dxf::Text*> out;
  for (const dxf::Text& t : drawing.texts) {
    if (t.text.empty() || !LayerMatchesAny(options.text_layers, t.layer)) continue;
    if (roles.Of(t.layer) == Role::kIgnored &&
        (!LayerMatchesAny(kTextLayers, t.layer) || LayerMatchesAny(kDimensionLayers, t.layer))) {
      continue;
    }
    out.push_back(&t);
  }
  return out;
}

// Room outlines (closed shapes on room layers, 1-5000 m^2): a region without a name of its own
// takes the texts inside the outline whose pole lies in it; a region holding the poles of
// several named outlines gets one warning line (a wall or door may be missing between them).
void NameFromRoomOutlines(const dxf::Drawing& drawing, const LayerRoles& roles,
                          const std::vector<const dxf::Text*>& texts, graph::RegionGraph& g,
                          std::vector<std::string>& warnings) {
  std::vector<int> outlines_in(g.regions.size(), 0);
  int merged = 0;
  std::string first_merged;
  for (const dxf::Shape& s : drawing.shapes) {
    if (roles.Of(s.layer) != Role::kRoom || !s.closed || s.points.size() < 3) continue;
    core::Polygon outline;
    outline.outer = s.points;
    if (core::SignedArea(outline.outer) < 0.0) {
      std::reverse(outline.outer.begin(), outline.outer.end());
    }
    const double area = core::Area(outline);
    if (area < 1.0 || area > 5000.0) continue;
    std::string name;
    for (const dxf::Text* t : texts) {
      if (core::PolygonContains(outline, t->position)) name += (name.empty() ? "" : " ") + t->text;
    }
    const Vec2 pole = core::PoleOfInaccessibility(outline, 0.05);
    for (size_t i = 0; i < g.regions.size(); ++i) {
      graph::Region& r = g.regions[i];
      if (!core::PolygonContains(r.polygon, pole)) continue;
      if (++outlines_in[i] == 2) {
        if (merged++ == 0) first_merged = r.name;
      }
      if (!name.empty() && r.name == r.id) r.name = name;
      break;
    }
  }
  if (merged > 0) {
    warnings.push_back(std::to_string(merged) + " regions hold several room outlines (first: \"" +
                       first_merged +
                       "\"): a wall or door between them may be missing in the wall layers");
  }
}

}  // namespace

core::Result<SketchResult> DxfToGraph(const std::string& path, const DxfOptions& options) {
  SKETCHNAV_RETURN_IF_ERROR(options.Validate().WithContext("DXF options"));
  SKETCHNAV_ASSIGN_OR_RETURN(const std::string bytes, core::ReadFile(path, 1ull << 30));

  dxf::ReadOptions read;
  read.unit_scale_m = options.unit_scale_m;
  read.max_entities = options.max_entities;
  read.max_abs_coordinate = options.max_abs_coordinate;
  read.is_door_layer = [&](const std::string& layer) {
    return LayerMatchesAny(options.door_layers, layer);
  };
  read.is_door_block = [&](const std::string& name) {
    return LayerMatchesAny(options.door_blocks, name);
  };
  LayerRoles roles(options);
  read.keep_layer = [&](const std::string& layer) { return roles.Of(layer) != Role::kIgnored; };
  SKETCHNAV_ASSIGN_OR_RETURN(dxf::Drawing drawing, dxf::ReadDxf(path, bytes, read));

  const std::string fallback = UseFallbackWalls(drawing, options, roles);
  std::string units_warning;
  if (options.unit_scale_m == 0.0 && options.infer_units) {
    const dxf::UnitChoice units =
        dxf::ChooseUnits(GatherUnitEvidence(drawing, roles), drawing.unit_scale_m,
                         dxf::InsunitsToMetres(drawing.insunits), drawing.insunits);
    if (units.unit_scale_m != drawing.unit_scale_m) {
      // Read again in the chosen unit, so that arcs are flattened to 1 cm in metres and the
      // result is the one --units would give, bit for bit.
      read.unit_scale_m = units.unit_scale_m;
      SKETCHNAV_ASSIGN_OR_RETURN(drawing, dxf::ReadDxf(path, bytes, read));
    }
    units_warning = units.warning;
  }
  SketchResult result;
  result.warnings = drawing.warnings;
  if (!fallback.empty()) result.warnings.push_back(fallback);
  if (!units_warning.empty()) result.warnings.push_back(units_warning);
  SKETCHNAV_RETURN_IF_ERROR(CheckExtentInMetres(drawing).WithFile(path));

  Builder builder(options, drawing, roles);
  builder.CollectWalls();
  if (builder.WallSegmentCount() == 0) {
    const std::string layers = drawing.layers.empty()
                                   ? std::string("the drawing has no entities")
                                   : "layers are " + LayerList(drawing.layers);
    std::vector<std::string> ignored;
    for (const std::string& layer : drawing.layers) {
      if (roles.Of(layer) == Role::kIgnored) ignored.push_back(layer);
    }
    const std::string never =
        ignored.empty() ? "" : "; never walls by name (ignore_layers): " + LayerList(ignored);
    return core::BadInput("no wall layer: " + layers + " (wall layer patterns: " +
                          PatternList(options.wall_layers) + never + "; see --layers)")
        .WithFile(path);
  }
  result.stats.entities = drawing.entities;
  if (drawing.entities + static_cast<int64_t>(builder.WallSegmentCount()) > options.max_entities) {
    return core::BadInput("too many entities: " + std::to_string(drawing.entities) +
                          " entities and " + std::to_string(builder.WallSegmentCount()) +
                          " wall segments, more than " + std::to_string(options.max_entities) +
                          " (max_entities)")
        .WithFile(path);
  }
  builder.Snap();
  if (!builder.furniture_warning().empty()) result.warnings.push_back(builder.furniture_warning());
  builder.FindGaps();
  const dxf::ArrangementResult arr = dxf::BuildArrangement(builder.ArrangementInput());

  // Faces -> candidate regions.
  struct Candidate {
    core::Polygon polygon;
    double area = 0.0;
    Vec2 task = Vec2::Zero();
  };
  std::vector<double> face_areas;
  std::vector<int> region_of_face(arr.faces.size(), -1);
  std::vector<Candidate> candidates;
  for (size_t f = 0; f < arr.faces.size(); ++f) {
    const dxf::ArrFace& face = arr.faces[f];
    if (face.polygon.outer.size() < 3) continue;
    Candidate c;
    c.polygon.outer = CleanRing(face.polygon.outer);
    for (const core::Ring& h : face.polygon.holes) {
      core::Ring ring = CleanRing(h);
      if (ring.size() >= 3 && std::fabs(core::SignedArea(ring)) > 1e-9) {
        c.polygon.holes.push_back(std::move(ring));
      }
    }
    c.area = core::Area(c.polygon);
    if (!(c.area > 0.0)) continue;
    face_areas.push_back(c.area);
    if (c.area < options.min_region_area_m2) continue;
    c.task = core::PoleOfInaccessibility(c.polygon, 0.05);
    const double inscribed = core::PolygonContains(c.polygon, c.task)
                                 ? core::PolygonBoundaryDistance(c.polygon, c.task)
                                 : 0.0;
    // Inside a wall solid: narrower than the thickest wall, with 5 cm for the pole's precision
    // (so a wall of exactly max_wall_thickness_m is still a wall).
    if (inscribed < 0.5 * options.max_wall_thickness_m + 0.025) continue;
    region_of_face[f] = static_cast<int>(candidates.size());
    candidates.push_back(std::move(c));
  }
  const double median_area = RoomLikeMedianArea(face_areas);
  const bool implausible = !face_areas.empty() && (median_area < 1.0 || median_area > 10000.0);
  if (candidates.empty()) {
    std::string hint;
    core::Box2 extent;
    for (const dxf::Shape* sh : builder.wall_shapes()) {
      for (const Vec2& q : sh->points) extent.Extend(q);
    }
    const std::string extent_advice =
        face_areas.empty() ? ExtentAdvice(extent, options, drawing) : std::string();
    if (!extent_advice.empty()) {
      hint = " (" + extent_advice + ")";
    } else if (implausible) {
      hint = " (enclosed faces look implausible: " + UnitsAdvice(median_area, options, drawing) +
             ")";
    }
    const double largest =
        face_areas.empty() ? 0.0 : *std::max_element(face_areas.begin(), face_areas.end());
    if (hint.empty() && !face_areas.empty() && largest < options.min_region_area_m2) {
      return core::BadInput("no enclosed region: the largest enclosed face has " +
                            core::FormatNumber(largest) + " m^2, less than min_region_area_m2 = " +
                            core::FormatNumber(options.min_region_area_m2) + " m^2")
          .WithFile(path);
    }
    return core::BadInput("no enclosed region: the walls form no closed room; are door gaps " +
                          std::string("wider than ") + core::FormatNumber(options.max_opening_width_m) +
                          " m (max_opening_width_m)?" + hint)
        .WithFile(path);
  }
  if (implausible) {
    result.warnings.push_back("room areas look implausible: " +
                              UnitsAdvice(median_area, options, drawing));
  }

  graph::RegionGraph& g = result.graph;
  graph::Floor floor;
  floor.id = "f0";
  floor.name = "f0";
  floor.frame.file = path;
  floor.frame.sha256 = core::Sha256Hex(bytes);
  floor.frame.kind = "dxf";
  floor.frame.resolution_m = 0.0;
  floor.frame.origin = core::Pose2::Identity();
  floor.frame.unit_scale_m = drawing.unit_scale_m;
  g.floors.push_back(floor);

  // Stair and elevator outlines (closed shapes on those layers).
  std::vector<core::Ring> stair_rings;
  std::vector<core::Ring> elevator_rings;
  for (const dxf::Shape& s : drawing.shapes) {
    if (s.points.size() < 3) continue;
    const bool closed = s.closed || (s.points.front() - s.points.back()).norm() < 1e-6;
    if (!closed) continue;
    const bool wallish = LayerMatchesAny(options.wall_layers, s.layer) ||
                         LayerMatchesAny(options.window_layers, s.layer);
    if (wallish) continue;
    if (LayerMatchesAny(options.stair_layers, s.layer)) stair_rings.push_back(s.points);
    else if (LayerMatchesAny(options.elevator_layers, s.layer)) elevator_rings.push_back(s.points);
  }
  auto overlaps = [](const core::Ring& ring, const Candidate& c) {
    return core::RingContains(ring, c.task) || core::PolygonContains(c.polygon, core::Centroid(ring));
  };

  const std::vector<const dxf::Text*> name_texts = NameTexts(drawing, options, roles);
  ShapeClassOptions shape;
  shape.min_corridor_elongation = options.min_corridor_elongation;
  shape.max_corridor_width_m = options.max_corridor_width_m;
  shape.min_hall_area_m2 = options.min_hall_area_m2;
  for (size_t i = 0; i < candidates.size(); ++i) {
    Candidate& c = candidates[i];
    graph::Region r;
    r.id = "tmp" + std::to_string(i + 1);
    r.floor = "f0";
    r.polygon = c.polygon;
    r.area_m2 = c.area;
    r.task_point = c.task;
    r.kind = ClassifyByShape(c.polygon, shape);
    for (const core::Ring& ring : elevator_rings) {
      if (overlaps(ring, c)) r.kind = graph::RegionKind::kElevator;
    }
    for (const core::Ring& ring : stair_rings) {
      if (overlaps(ring, c)) r.kind = graph::RegionKind::kStairwell;
    }
    // Names: the texts inside, in reading order (top to bottom, then left to right).
    std::vector<const dxf::Text*> inside;
    for (const dxf::Text* t : name_texts) {
      if (core::PolygonContains(c.polygon, t->position)) inside.push_back(t);
    }
    std::stable_sort(inside.begin(), inside.end(), [](const dxf::Text* x, const dxf::Text* y) {
      if (x->position.y() != y->position.y()) return x->position.y() > y->position.y();
      return x->position.x() < y->position.x();
    });
    for (const dxf::Text* t : inside) r.name += (r.name.empty() ? "" : " ") + t->text;
    if (r.name.empty()) r.name = r.id;
    g.regions.push_back(std::move(r));
  }

  // Portals: chord edges between two kept regions, merged per (chord, region pair).
  std::map<std::tuple<int, int, int>, std::pair<double, double>> spans;  // ordered: deterministic
  const auto& chords = builder.chords();
  std::vector<graph::Portal> joined;
  for (const dxf::ArrChordEdge& e : arr.chord_edges) {
    if (e.left < 0 || e.right < 0) continue;
    const int ra = region_of_face[static_cast<size_t>(e.left)];
    const int rb = region_of_face[static_cast<size_t>(e.right)];
    if (ra < 0 || rb < 0 || ra == rb) continue;
    const auto& chord = chords[static_cast<size_t>(e.chord)];
    const Vec2 u = (chord.b - chord.a).normalized();
    const double t0 = (e.p0 - chord.a).dot(u);
    const double t1 = (e.p1 - chord.a).dot(u);
    const auto key = std::make_tuple(e.chord, std::min(ra, rb), std::max(ra, rb));
    auto it = spans.find(key);
    if (it == spans.end()) {
      spans.emplace(key, std::make_pair(std::min(t0, t1), std::max(t0, t1)));
    } else {
      it->second.first = std::min(it->second.first, std::min(t0, t1));
      it->second.second = std::max(it->second.second, std::max(t0, t1));
    }
  }
  // A door drawn on both faces of a wall solid leaves a thin face between its two chords; the
  // regions on either side are joined across it, the portal running midway between the chords.
  {
    struct Side {
      int region;
      int chord;
      Vec2 p0;
      Vec2 p1;
    };
    std::map<int, std::vector<Side>> sides;  // dropped face -> chord edges to kept regions
    for (const dxf::ArrChordEdge& e : arr.chord_edges) {
      if (e.left < 0 || e.right < 0) continue;
      const int ra = region_of_face[static_cast<size_t>(e.left)];
      const int rb = region_of_face[static_cast<size_t>(e.right)];
      if ((ra < 0) == (rb < 0)) continue;
      const int dropped = ra < 0 ? e.left : e.right;
      sides[dropped].push_back({ra < 0 ? rb : ra, e.chord, e.p0, e.p1});
    }
    for (const auto& [face, list] : sides) {
      // Per (region, chord): the span of its edges.
      std::map<std::pair<int, int>, std::pair<Vec2, Vec2>> span_of;
      for (const Side& sd : list) {
        const auto& chord = chords[static_cast<size_t>(sd.chord)];
        const Vec2 u = (chord.b - chord.a).normalized();
        auto key = std::make_pair(sd.region, sd.chord);
        auto it = span_of.find(key);
        Vec2 lo = (sd.p0 - chord.a).dot(u) < (sd.p1 - chord.a).dot(u) ? sd.p0 : sd.p1;
        Vec2 hi = lo == sd.p0 ? sd.p1 : sd.p0;
        if (it != span_of.end()) {
          if ((it->second.first - chord.a).dot(u) < (lo - chord.a).dot(u)) lo = it->second.first;
          if ((it->second.second - chord.a).dot(u) > (hi - chord.a).dot(u)) hi = it->second.second;
        }
        span_of[key] = {lo, hi};
      }
      if (span_of.size() != 2) continue;  // only the simple case: one chord on each side
      auto first = span_of.begin();
      auto second = std::next(first);
      if (first->first.first == second->first.first) continue;
      Vec2 a0 = first->second.first, a1 = first->second.second;
      Vec2 b0 = second->second.first, b1 = second->second.second;
      if ((a1 - a0).dot(b1 - b0) < 0.0) std::swap(b0, b1);
      const int ra = first->first.first;
      const int rb = second->first.first;
      graph::Portal p;
      p.id = "tmpj" + std::to_string(face);
      p.a = g.regions[static_cast<size_t>(std::min(ra, rb))].id;
      p.b = g.regions[static_cast<size_t>(std::max(ra, rb))].id;
      p.p0 = 0.5 * (a0 + b0);
      p.p1 = 0.5 * (a1 + b1);
      p.width_m = (p.p1 - p.p0).norm();
      if (p.width_m < 0.05) continue;
      const bool door = chords[static_cast<size_t>(first->first.second)].door ||
                        chords[static_cast<size_t>(second->first.second)].door;
      p.kind = (!door || p.width_m > options.max_door_width_m) ? graph::PortalKind::kOpening
                                                               : graph::PortalKind::kDoor;
      p.floors = {"f0"};
      joined.push_back(std::move(p));
    }
  }
  for (const auto& [key, span] : spans) {
    const auto [chord_id, ra, rb] = key;
    const auto& chord = chords[static_cast<size_t>(chord_id)];
    const Vec2 u = (chord.b - chord.a).normalized();
    graph::Portal p;
    p.id = "tmpd" + std::to_string(g.portals.size() + 1);
    p.a = g.regions[static_cast<size_t>(ra)].id;
    p.b = g.regions[static_cast<size_t>(rb)].id;
    p.p0 = chord.a + span.first * u;
    p.p1 = chord.a + span.second * u;
    p.width_m = span.second - span.first;
    if (p.width_m < 0.05) continue;  // a sliver where a chord grazes a corner
    p.kind = (!chord.door || p.width_m > options.max_door_width_m) ? graph::PortalKind::kOpening
                                                                   : graph::PortalKind::kDoor;
    p.floors = {"f0"};
    g.portals.push_back(std::move(p));
  }

  for (graph::Portal& p : joined) g.portals.push_back(std::move(p));

  // Walls: the drawing's wall polylines, plus the short closures added between wall ends.
  for (const dxf::Shape* s : builder.wall_shapes()) {
    graph::Wall w;
    w.floor = "f0";
    w.points = s->points;
    if (s->closed && w.points.size() > 2) w.points.push_back(w.points.front());
    if (w.points.size() >= 2) g.walls.push_back(std::move(w));
  }
  for (const auto& c : builder.closures()) g.walls.push_back({"f0", {c.a, c.b}});

  NameFromRoomOutlines(drawing, roles, name_texts, g, result.warnings);
  const RepairReport repair = EnsureValidGraph(g, {});
  result.warnings.insert(result.warnings.end(), repair.warnings.begin(), repair.warnings.end());
  RecordRepairs(repair, &result.stats);
  graph::AssignStableIds(g);
  return result;
}

}  // namespace sketchnav::sketch
