// Synthetic buildings: orthogonal grid layouts, doors, windows, pillars, furniture.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "sketchnav/core/check.hpp"
#include "sketchnav/core/rng.hpp"
#include "sketchnav/sketch/synth.hpp"
#include "synth_internal.hpp"

namespace sketchnav::sketch {

using core::Ring;
using core::Vec2;
using graph::RegionKind;

namespace internal {

Vec2 Direction(const Vec2& p0, const Vec2& p1) {
  const Vec2 d = p1 - p0;
  const double n = d.norm();
  return n > 0.0 ? Vec2(d / n) : Vec2(1.0, 0.0);
}

Vec2 LeftNormal(const Vec2& p0, const Vec2& p1) {
  const Vec2 d = Direction(p0, p1);
  return {-d.y(), d.x()};
}

Vec2 SwingNormal(const SynthDoor& door) {
  const Vec2 n = LeftNormal(door.p0, door.p1);
  return door.swing_left ? n : Vec2(-n);
}
Vec2 Hinge(const SynthDoor& door) { return door.hinge_at_p1 ? door.p1 : door.p0; }
Vec2 FreeJamb(const SynthDoor& door) { return door.hinge_at_p1 ? door.p0 : door.p1; }

namespace {

double Key(double v) { return std::round(v * 1e6) / 1e6; }

bool Horizontal(const WallPiece& w) { return std::abs(w.p0.y() - w.p1.y()) < 1e-9; }

}  // namespace

std::vector<WallPiece> SubtractOpenings(const WallPiece& segment,
                                        const std::vector<WallPiece>& openings,
                                        double tolerance_m) {
  const bool horizontal = Horizontal(segment);
  const int axis = horizontal ? 0 : 1;
  const int other = 1 - axis;
  double lo = std::min(segment.p0[axis], segment.p1[axis]);
  double hi = std::max(segment.p0[axis], segment.p1[axis]);
  const double level = segment.p0[other];
  std::vector<std::pair<double, double>> cuts;
  for (const WallPiece& o : openings) {
    const bool o_horizontal = Horizontal(o);
    if (o_horizontal != horizontal) continue;
    if (std::abs(o.p0[other] - level) > tolerance_m) continue;
    const double a = std::max(lo, std::min(o.p0[axis], o.p1[axis]));
    const double b = std::min(hi, std::max(o.p0[axis], o.p1[axis]));
    if (b > a) cuts.push_back({a, b});
  }
  std::sort(cuts.begin(), cuts.end());
  std::vector<WallPiece> out;
  double cursor = lo;
  auto emit = [&](double a, double b) {
    if (b - a < 1e-6) return;
    WallPiece w;
    w.p0[axis] = a;
    w.p1[axis] = b;
    w.p0[other] = level;
    w.p1[other] = level;
    out.push_back(w);
  };
  for (const auto& [a, b] : cuts) {
    if (a > cursor) emit(cursor, a);
    cursor = std::max(cursor, b);
  }
  emit(cursor, hi);
  return out;
}

std::vector<WallPiece> CentreLineWalls(const SynthBuilding& building) {
  // Breakpoints along each axis: every ring vertex and door jamb.
  std::vector<double> xs, ys;
  for (const SynthSpace& s : building.spaces) {
    for (const Vec2& v : s.centre_ring) {
      xs.push_back(Key(v.x()));
      ys.push_back(Key(v.y()));
    }
  }
  std::vector<WallPiece> openings;
  for (const SynthDoor& d : building.doors) {
    xs.push_back(Key(d.p0.x()));
    xs.push_back(Key(d.p1.x()));
    ys.push_back(Key(d.p0.y()));
    ys.push_back(Key(d.p1.y()));
    openings.push_back({d.p0, d.p1});
  }
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  std::sort(ys.begin(), ys.end());
  ys.erase(std::unique(ys.begin(), ys.end()), ys.end());

  // Elementary pieces, canonical (p0 < p1), deduplicated through an ordered map.
  std::map<std::pair<std::pair<double, double>, std::pair<double, double>>, bool> pieces;
  auto add_edge = [&](const Vec2& a, const Vec2& b) {
    const bool horizontal = std::abs(a.y() - b.y()) < 1e-9;
    const std::vector<double>& cuts = horizontal ? xs : ys;
    const int axis = horizontal ? 0 : 1;
    const double lo = Key(std::min(a[axis], b[axis]));
    const double hi = Key(std::max(a[axis], b[axis]));
    const double level = Key(horizontal ? a.y() : a.x());
    auto it = std::lower_bound(cuts.begin(), cuts.end(), lo);
    double prev = lo;
    for (++it; it != cuts.end() && *it <= hi; ++it) {
      const double next = *it;
      if (horizontal) {
        pieces[{{prev, level}, {next, level}}] = true;
      } else {
        pieces[{{level, prev}, {level, next}}] = true;
      }
      prev = next;
    }
  };
  for (const SynthSpace& s : building.spaces) {
    const size_t n = s.centre_ring.size();
    for (size_t i = 0; i < n; ++i) add_edge(s.centre_ring[i], s.centre_ring[(i + 1) % n]);
  }
  std::vector<WallPiece> elementary;
  for (const auto& [key, unused] : pieces) {
    (void)unused;
    WallPiece w{{key.first.first, key.first.second}, {key.second.first, key.second.second}};
    const Vec2 mid = 0.5 * (w.p0 + w.p1);
    bool in_door = false;
    for (const WallPiece& o : openings) {
      if (core::PointSegmentDistance(mid, o.p0, o.p1) < 1e-6) in_door = true;
    }
    if (!in_door) elementary.push_back(w);
  }
  // Merge collinear neighbours: the map order puts horizontal pieces of one row next to each other
  // only partly, so merge per line explicitly.
  std::map<std::pair<int, double>, std::vector<std::pair<double, double>>> lines;
  for (const WallPiece& w : elementary) {
    if (Horizontal(w)) {
      lines[{0, w.p0.y()}].push_back({w.p0.x(), w.p1.x()});
    } else {
      lines[{1, w.p0.x()}].push_back({w.p0.y(), w.p1.y()});
    }
  }
  std::vector<WallPiece> merged;
  for (auto& entry : lines) {
    // Not a structured binding: C++17 lambdas cannot capture one (Clang refuses it).
    const std::pair<int, double>& line = entry.first;
    std::vector<std::pair<double, double>>& spans = entry.second;
    std::sort(spans.begin(), spans.end());
    double a = spans[0].first, b = spans[0].second;
    auto emit = [&](double lo, double hi) {
      if (line.first == 0) {
        merged.push_back({{lo, line.second}, {hi, line.second}});
      } else {
        merged.push_back({{line.second, lo}, {line.second, hi}});
      }
    };
    for (size_t i = 1; i < spans.size(); ++i) {
      if (spans[i].first <= b + 1e-9) {
        b = std::max(b, spans[i].second);
      } else {
        emit(a, b);
        a = spans[i].first;
        b = spans[i].second;
      }
    }
    emit(a, b);
  }
  return merged;
}

std::vector<WallPiece> StairTreads(const SynthSpace& space, double wall_thickness_m) {
  (void)wall_thickness_m;
  const core::Box2 box = core::BoundingBox(space.outline);
  const double inset = 0.3;
  const double w = box.max.x() - box.min.x();
  const double h = box.max.y() - box.min.y();
  std::vector<WallPiece> treads;
  // Two flights side by side along the long axis, treads across them, 0.28 m going.
  const bool along_x = w >= h;
  const double len = along_x ? w : h;
  const double across = along_x ? h : w;
  const double lo = (along_x ? box.min.x() : box.min.y()) + inset + 0.8;
  const double hi = (along_x ? box.max.x() : box.max.y()) - inset - 0.8;
  const double c0 = (along_x ? box.min.y() : box.min.x()) + inset;
  const double c1 = (along_x ? box.max.y() : box.max.x()) - inset;
  if (len < 2.5 || across < 1.5) return treads;
  const double mid = 0.5 * (c0 + c1);
  for (double s = lo; s <= hi + 1e-9; s += 0.28) {
    for (int flight = 0; flight < 2; ++flight) {
      const double a = flight == 0 ? c0 : mid + 0.05;
      const double b = flight == 0 ? mid - 0.05 : c1;
      if (along_x) {
        treads.push_back({{s, a}, {s, b}});
      } else {
        treads.push_back({{a, s}, {b, s}});
      }
    }
  }
  return treads;
}

}  // namespace internal

namespace {

using internal::WallPiece;

double RoundTo(double v, double step) { return std::round(v / step) * step; }

// Removes repeated and collinear vertices of an orthogonal ring.
Ring CleanRing(const Ring& ring) {
  Ring out;
  const size_t n = ring.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2& prev = ring[(i + n - 1) % n];
    const Vec2& cur = ring[i];
    const Vec2& next = ring[(i + 1) % n];
    const Vec2 a = cur - prev;
    const Vec2 b = next - cur;
    if (a.norm() < 1e-9) continue;
    if (std::abs(a.x() * b.y() - a.y() * b.x()) < 1e-12 && a.dot(b) > 0) continue;
    out.push_back(cur);
  }
  return out;
}

// A plan on an irregular grid: cell (i, j) spans [xs[i], xs[i+1]] x [ys[j], ys[j+1]] and belongs
// to space owner(i, j), or to none (-1).
struct GridPlan {
  std::vector<double> xs;
  std::vector<double> ys;
  std::vector<int> owner;
  int nx() const { return static_cast<int>(xs.size()) - 1; }
  int ny() const { return static_cast<int>(ys.size()) - 1; }
  int Owner(int i, int j) const {
    if (i < 0 || j < 0 || i >= nx() || j >= ny()) return -1;
    return owner[static_cast<size_t>(j) * nx() + i];
  }
};

std::vector<double> Breakpoints(std::vector<double> v) {
  for (double& x : v) x = RoundTo(x, 1e-6);
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

// The boundary ring (CCW) of the cells with `pred(owner)`; they must form one polyomino without
// holes or pinch points (checked).
template <typename Pred>
Ring CellsBoundary(const GridPlan& plan, Pred pred) {
  std::map<std::pair<std::pair<int, int>, std::pair<int, int>>, int> edges;
  auto add = [&](int x0, int y0, int x1, int y1) {
    auto rev = edges.find({{x1, y1}, {x0, y0}});
    if (rev != edges.end()) {
      edges.erase(rev);
    } else {
      edges[{{x0, y0}, {x1, y1}}] = 1;
    }
  };
  for (int j = 0; j < plan.ny(); ++j) {
    for (int i = 0; i < plan.nx(); ++i) {
      if (!pred(plan.Owner(i, j))) continue;
      add(i, j, i + 1, j);
      add(i + 1, j, i + 1, j + 1);
      add(i + 1, j + 1, i, j + 1);
      add(i, j + 1, i, j);
    }
  }
  SKETCHNAV_CHECK(!edges.empty());
  std::map<std::pair<int, int>, std::pair<int, int>> next;
  for (const auto& [e, unused] : edges) {
    (void)unused;
    SKETCHNAV_CHECK_MSG(next.count(e.first) == 0, "pinch point in a synthetic space");
    next[e.first] = e.second;
  }
  Ring ring;
  const std::pair<int, int> start = next.begin()->first;
  std::pair<int, int> cur = start;
  size_t steps = 0;
  do {
    ring.push_back(Vec2(plan.xs[cur.first], plan.ys[cur.second]));
    cur = next.at(cur);
    ++steps;
  } while (cur != start);
  SKETCHNAV_CHECK_MSG(steps == next.size(), "a synthetic space is not one simple polyomino");
  return CleanRing(ring);
}

// A wall between two owners (a < b, or b = -1 outside... stored as a = space, b = other).
struct SharedWall {
  int a = -1;
  int b = -1;
  WallPiece piece;
  double Length() const { return (piece.p1 - piece.p0).norm(); }
};

std::vector<SharedWall> SharedWalls(const GridPlan& plan) {
  std::vector<SharedWall> walls;
  auto push = [&](int a, int b, const Vec2& p0, const Vec2& p1) {
    if (a == b || (a < 0 && b < 0)) return;
    if (a < 0 || (b >= 0 && b < a)) std::swap(a, b);
    // Merge with the previous piece if contiguous and same pair.
    if (!walls.empty()) {
      SharedWall& last = walls.back();
      if (last.a == a && last.b == b && (last.piece.p1 - p0).norm() < 1e-9 &&
          internal::Direction(last.piece.p0, last.piece.p1)
                  .dot(internal::Direction(p0, p1)) > 0.999) {
        last.piece.p1 = p1;
        return;
      }
    }
    walls.push_back({a, b, {p0, p1}});
  };
  // Horizontal boundaries y = ys[j], between rows j-1 and j.
  for (int j = 0; j <= plan.ny(); ++j) {
    for (int i = 0; i < plan.nx(); ++i) {
      push(plan.Owner(i, j - 1), plan.Owner(i, j), Vec2(plan.xs[i], plan.ys[j]),
           Vec2(plan.xs[i + 1], plan.ys[j]));
    }
  }
  for (int i = 0; i <= plan.nx(); ++i) {
    for (int j = 0; j < plan.ny(); ++j) {
      push(plan.Owner(i - 1, j), plan.Owner(i, j), Vec2(plan.xs[i], plan.ys[j]),
           Vec2(plan.xs[i], plan.ys[j + 1]));
    }
  }
  return walls;
}

struct SpaceSpec {
  std::string name;
  RegionKind kind = RegionKind::kRoom;
};

SynthBuilding BuildFromGrid(const GridPlan& plan, const std::vector<SpaceSpec>& specs,
                            double wall_thickness_m, const std::string& name) {
  SynthBuilding b;
  b.name = name;
  b.wall_thickness_m = wall_thickness_m;
  b.footprint = CellsBoundary(plan, [](int o) { return o >= 0; });
  for (size_t k = 0; k < specs.size(); ++k) {
    SynthSpace s;
    s.name = specs[k].name;
    s.kind = specs[k].kind;
    const int id = static_cast<int>(k);
    s.centre_ring = CellsBoundary(plan, [id](int o) { return o == id; });
    b.spaces.push_back(std::move(s));
  }
  FinishBuilding(b);
  return b;
}

// The side of wall `w` on which space `space` lies: +1 = left of p0 -> p1, -1 = right.
int SideOf(const SynthBuilding& b, const WallPiece& w, int space) {
  const Vec2 mid = 0.5 * (w.p0 + w.p1);
  const Vec2 probe = mid + 0.05 * internal::LeftNormal(w.p0, w.p1);
  return core::RingContains(b.spaces[space].centre_ring, probe) ? 1 : -1;
}

bool TryDoorAt(SynthBuilding& b, const SharedWall& w, double s0, double width_m, bool passage,
               core::Rng& rng);

// Places a door of `width_m` on wall `w` at a random position; false if it does not fit.
bool PlaceDoor(SynthBuilding& b, const SharedWall& w, double width_m, bool passage,
               double margin_m, core::Rng& rng) {
  const double t = b.wall_thickness_m;
  const double len = w.Length();
  const double lo = 0.5 * t + margin_m;
  const double hi = len - 0.5 * t - margin_m - width_m;
  if (hi < lo) return false;
  for (int attempt = 0; attempt < 12; ++attempt) {
    const double start = RoundTo(rng.Uniform(lo, hi + 1e-9), 0.05);
    if (TryDoorAt(b, w, std::clamp(start, lo, hi), width_m, passage, rng)) return true;
  }
  return false;
}

bool TryDoorAt(SynthBuilding& b, const SharedWall& w, double s0, double width_m, bool passage,
               core::Rng& rng) {
  const Vec2 dir = internal::Direction(w.piece.p0, w.piece.p1);
  SynthDoor d;
  d.p0 = w.piece.p0 + s0 * dir;
  d.p1 = w.piece.p0 + (s0 + width_m) * dir;
  d.width_m = width_m;
  d.space_a = w.a;
  d.space_b = w.b;
  d.passage = passage;
  d.hinge_at_p1 = rng.Bernoulli(0.5);
  // Swing into a room rather than a corridor / hall / outside.
  int into = w.a;
  if (w.b >= 0 && b.spaces[w.b].kind == RegionKind::kRoom &&
      b.spaces[w.a].kind != RegionKind::kRoom) {
    into = w.b;
  }
  if (w.b < 0) into = w.a;
  d.swing_left = SideOf(b, w.piece, into) > 0;
  // Do not overlap an existing door on the same wall.
  for (const SynthDoor& other : b.doors) {
    const double dist = core::PointSegmentDistance(0.5 * (d.p0 + d.p1), other.p0, other.p1);
    if (dist < 0.5 * width_m + 0.6) return false;
  }
  b.doors.push_back(d);
  return true;
}

struct DoorRules {
  double width_min_m = 0.8;
  double width_max_m = 1.1;
  double passage_probability = 0.0;
  double passage_min_m = 1.3;
  double passage_max_m = 1.8;
  double extra_door_probability = 0.2;  // extra doors between neighbouring rooms
  double margin_m = 0.25;
};

double DoorWidth(const DoorRules& r, bool passage, core::Rng& rng) {
  return passage ? RoundTo(rng.Uniform(r.passage_min_m, r.passage_max_m), 0.05)
                 : RoundTo(rng.Uniform(r.width_min_m, r.width_max_m), 0.05);
}

bool IsOpenSpace(RegionKind k) { return k == RegionKind::kCorridor || k == RegionKind::kHall; }

// Joins every space to `root` through doors: breadth-first over shared walls, preferring walls to
// corridors and halls, then the longest. Then extra doors between neighbouring rooms.
void ConnectAll(SynthBuilding& b, const std::vector<SharedWall>& walls, int root,
                const DoorRules& rules, core::Rng& rng) {
  const int n = static_cast<int>(b.spaces.size());
  std::vector<bool> connected(n, false);
  connected[root] = true;
  // Spaces already joined to the root by doors placed before.
  bool changed = true;
  while (changed) {
    changed = false;
    for (const SynthDoor& d : b.doors) {
      if (d.space_a < 0 || d.space_b < 0) continue;
      if (connected[d.space_a] != connected[d.space_b]) {
        connected[d.space_a] = connected[d.space_b] = true;
        changed = true;
      }
    }
  }
  changed = true;
  while (changed) {
    changed = false;
    for (int s = 0; s < n; ++s) {
      if (connected[s]) continue;
      // Candidate walls from s to a connected space: to corridors and halls first, then longest.
      std::vector<std::pair<double, const SharedWall*>> candidates;
      for (const SharedWall& w : walls) {
        const int other = w.a == s ? w.b : (w.b == s ? w.a : -2);
        if (other < 0 || !connected[other]) continue;
        const double score = w.Length() + (IsOpenSpace(b.spaces[other].kind) ? 1000.0 : 0.0);
        candidates.push_back({-score, &w});
      }
      std::stable_sort(candidates.begin(), candidates.end(),
                       [](const auto& x, const auto& y) { return x.first < y.first; });
      bool placed = false;
      for (const auto& [unused, wall] : candidates) {
        (void)unused;
        const bool passage = rng.Bernoulli(rules.passage_probability);
        placed = PlaceDoor(b, *wall, DoorWidth(rules, passage, rng), passage, rules.margin_m, rng);
        if (!placed) placed = PlaceDoor(b, *wall, rules.width_min_m, false, 0.15, rng);
        if (placed) break;
      }
      if (placed) {
        connected[s] = true;
        changed = true;
      }
    }
  }
  for (const SharedWall& w : walls) {
    if (w.b < 0) continue;
    if (b.spaces[w.a].kind != RegionKind::kRoom || b.spaces[w.b].kind != RegionKind::kRoom) continue;
    bool joined = false;
    for (const SynthDoor& d : b.doors) {
      if ((d.space_a == w.a && d.space_b == w.b) || (d.space_a == w.b && d.space_b == w.a)) {
        joined = true;
      }
    }
    if (!joined && rng.Bernoulli(rules.extra_door_probability)) {
      const bool passage = rng.Bernoulli(rules.passage_probability);
      PlaceDoor(b, w, DoorWidth(rules, passage, rng), passage, rules.margin_m, rng);
    }
  }
}

void AddEntrance(SynthBuilding& b, const std::vector<SharedWall>& walls, int space,
                 const DoorRules& rules, core::Rng& rng) {
  const SharedWall* best = nullptr;
  for (const SharedWall& w : walls) {
    if (w.a == space && w.b < 0 && (best == nullptr || w.Length() > best->Length())) best = &w;
  }
  if (best == nullptr) return;
  if (!PlaceDoor(b, *best, DoorWidth(rules, false, rng), false, 0.2, rng)) {
    PlaceDoor(b, *best, rules.width_min_m, false, 0.1, rng);
  }
}

void AddWindows(SynthBuilding& b, const std::vector<SharedWall>& walls, core::Rng& rng) {
  const double t = b.wall_thickness_m;
  for (const SharedWall& w : walls) {
    if (w.b >= 0) continue;
    if (b.spaces[w.a].kind == RegionKind::kCorridor) continue;
    const double len = w.Length();
    if (len < 3.0) continue;
    const double width = RoundTo(rng.Uniform(1.0, std::min(2.0, len - 2.0)), 0.05);
    const double free = len - t - 1.0 - width;
    if (free <= 0) continue;
    const double s0 = 0.5 * t + 0.5 + RoundTo(rng.Uniform(0.0, free), 0.05);
    const Vec2 dir = internal::Direction(w.piece.p0, w.piece.p1);
    SynthWindow win{w.piece.p0 + s0 * dir, w.piece.p0 + (s0 + width) * dir};
    bool clash = false;
    for (const SynthDoor& d : b.doors) {
      const double dist = core::PointSegmentDistance(0.5 * (win.p0 + win.p1), d.p0, d.p1);
      if (dist < 0.5 * (width + d.width_m) + 0.3) clash = true;
    }
    if (!clash) b.windows.push_back(win);
  }
}

bool RectInsideRing(const Ring& ring, const Vec2& c, const Vec2& h) {
  const Vec2 corners[4] = {c + Vec2(-h.x(), -h.y()), c + Vec2(h.x(), -h.y()),
                           c + Vec2(h.x(), h.y()), c + Vec2(-h.x(), h.y())};
  for (const Vec2& p : corners) {
    if (!core::RingContains(ring, p)) return false;
  }
  for (const Vec2& v : ring) {
    if (std::abs(v.x() - c.x()) < h.x() && std::abs(v.y() - c.y()) < h.y()) return false;
  }
  return true;
}

double RectPointDistance(const Vec2& c, const Vec2& h, const Vec2& p) {
  const double dx = std::max(0.0, std::abs(p.x() - c.x()) - h.x());
  const double dy = std::max(0.0, std::abs(p.y() - c.y()) - h.y());
  return std::hypot(dx, dy);
}

bool RectsOverlap(const Vec2& c0, const Vec2& h0, const Vec2& c1, const Vec2& h1, double gap) {
  return std::abs(c0.x() - c1.x()) < h0.x() + h1.x() + gap &&
         std::abs(c0.y() - c1.y()) < h0.y() + h1.y() + gap;
}

void AddFurniture(SynthBuilding& b, double fill, core::Rng& rng) {
  for (int s = 0; s < static_cast<int>(b.spaces.size()); ++s) {
    const SynthSpace& space = b.spaces[s];
    if (space.kind != RegionKind::kRoom && space.kind != RegionKind::kHall) continue;
    const double area = std::abs(core::SignedArea(space.outline));
    const double target = fill * area;
    double covered = 0.0;
    const core::Box2 box = core::BoundingBox(space.outline);
    for (int attempt = 0; attempt < 80 && covered < target; ++attempt) {
      Vec2 h;
      const int type = static_cast<int>(rng.UniformInt(0, 2));
      if (type == 0) {
        h = Vec2(rng.Uniform(0.6, 0.8), rng.Uniform(0.3, 0.4));  // desk
      } else if (type == 1) {
        h = Vec2(rng.Uniform(0.2, 0.25), rng.Uniform(0.4, 0.6));  // cabinet
      } else {
        h = Vec2(rng.Uniform(0.5, 1.0), rng.Uniform(0.4, 0.6));  // table
      }
      if (rng.Bernoulli(0.5)) h = Vec2(h.y(), h.x());
      h = Vec2(RoundTo(h.x(), 0.05), RoundTo(h.y(), 0.05));
      Vec2 c;
      // Against a wall (0.05 m gap) or free-standing (>= 0.8 m from walls).
      const bool against = rng.Bernoulli(0.6);
      const double gap = against ? 0.05 : 0.8;
      const double x0 = box.min.x() + gap + h.x(), x1 = box.max.x() - gap - h.x();
      const double y0 = box.min.y() + gap + h.y(), y1 = box.max.y() - gap - h.y();
      if (x1 <= x0 || y1 <= y0) continue;
      c = Vec2(rng.Uniform(x0, x1), rng.Uniform(y0, y1));
      if (against) {
        switch (rng.UniformInt(0, 3)) {
          case 0: c.x() = x0; break;
          case 1: c.x() = x1; break;
          case 2: c.y() = y0; break;
          default: c.y() = y1; break;
        }
      }
      c = Vec2(RoundTo(c.x(), 0.05), RoundTo(c.y(), 0.05));
      core::Ring inner = OffsetOrthogonalRing(space.outline, -(gap - 0.01));
      if (!RectInsideRing(inner, c, h)) continue;
      if (!against && core::RingBoundaryDistance(space.outline, c) < 0.8) continue;
      bool bad = false;
      for (const SynthDoor& d : b.doors) {
        if (d.space_a != s && d.space_b != s) continue;
        if (RectPointDistance(c, h, 0.5 * (d.p0 + d.p1)) < d.width_m + 0.6) bad = true;
      }
      for (const SynthFurniture& f : b.furniture) {
        if (RectsOverlap(c, h, f.centre, f.half_extent_m, 0.6)) bad = true;
      }
      for (const SynthPillar& p : b.pillars) {
        if (RectPointDistance(c, h, p.centre) < p.half_size_m + 0.8) bad = true;
      }
      if (bad) continue;
      b.furniture.push_back({c, h, s});
      covered += 4.0 * h.x() * h.y();
    }
  }
}

// Furniture as people put it: shelves, cabinets and desks against the walls (touching them; a
// chair in front of most desks), and in larger spaces a free-standing table with chairs. The
// space in front of every door or passage of the space stays clear.
void AddWallFurniture(SynthBuilding& b, double fill, core::Rng& rng) {
  for (int s = 0; s < static_cast<int>(b.spaces.size()); ++s) {
    const SynthSpace& space = b.spaces[s];
    if (space.kind != RegionKind::kRoom && space.kind != RegionKind::kHall) continue;
    const double area = std::abs(core::SignedArea(space.outline));
    const double target = fill * area;
    double covered = 0.0;
    const core::Box2 box = core::BoundingBox(space.outline);
    const core::Ring inner = OffsetOrthogonalRing(space.outline, 0.01);
    auto fits = [&](const Vec2& c, const Vec2& h, double gap, const SynthFurniture* beside) {
      if (!RectInsideRing(inner, c, h)) return false;
      for (const SynthDoor& d : b.doors) {
        if (d.space_a != s && d.space_b != s) continue;
        if (RectPointDistance(c, h, 0.5 * (d.p0 + d.p1)) < 0.5 * d.width_m + 0.8) return false;
      }
      for (const SynthFurniture& f : b.furniture) {
        if (&f == beside) continue;
        if (RectsOverlap(c, h, f.centre, f.half_extent_m, gap)) return false;
      }
      return true;
    };
    for (int attempt = 0; attempt < 120 && covered < target; ++attempt) {
      const int type = static_cast<int>(rng.UniformInt(0, 3));
      if (type == 3) {
        // A free-standing table with a chair on each long side.
        if (std::min(box.max.x() - box.min.x(), box.max.y() - box.min.y()) < 4.5) continue;
        Vec2 h(RoundTo(rng.Uniform(0.6, 1.0), 0.05), RoundTo(rng.Uniform(0.4, 0.6), 0.05));
        if (rng.Bernoulli(0.5)) h = Vec2(h.y(), h.x());
        const double m = 1.3;
        const double x0 = box.min.x() + m + h.x(), x1 = box.max.x() - m - h.x();
        const double y0 = box.min.y() + m + h.y(), y1 = box.max.y() - m - h.y();
        if (x1 <= x0 || y1 <= y0) continue;
        const Vec2 c(RoundTo(rng.Uniform(x0, x1), 0.05), RoundTo(rng.Uniform(y0, y1), 0.05));
        if (!fits(c, h, 0.9, nullptr)) continue;
        b.furniture.push_back({c, h, s});
        covered += 4.0 * h.x() * h.y();
        const bool along_x = h.x() >= h.y();
        for (const double side : {-1.0, 1.0}) {
          const Vec2 off =
              along_x ? Vec2(0.0, side * (h.y() + 0.35)) : Vec2(side * (h.x() + 0.35), 0.0);
          b.furniture.push_back({c + off, Vec2(0.22, 0.22), s});
          covered += 4.0 * 0.22 * 0.22;
        }
        continue;
      }
      // Against a wall: depth (across the wall) and half length (along it).
      double depth = 0.0, length = 0.0;
      if (type == 0) {
        depth = rng.Uniform(0.3, 0.45);  // shelf
        length = rng.Uniform(0.8, 2.0);
      } else if (type == 1) {
        depth = rng.Uniform(0.4, 0.5);  // cabinet
        length = rng.Uniform(0.4, 0.8);
      } else {
        depth = rng.Uniform(0.6, 0.8);  // desk
        length = rng.Uniform(1.2, 1.6);
      }
      depth = RoundTo(depth, 0.05);
      length = RoundTo(length, 0.05);
      const int wall = static_cast<int>(rng.UniformInt(0, 3));  // 0 west, 1 east, 2 south, 3 north
      const bool vertical_wall = wall <= 1;
      const Vec2 h =
          vertical_wall ? Vec2(0.5 * depth, 0.5 * length) : Vec2(0.5 * length, 0.5 * depth);
      Vec2 c;
      if (vertical_wall) {
        const double y0 = box.min.y() + h.y(), y1 = box.max.y() - h.y();
        if (y1 <= y0) continue;
        c = Vec2(wall == 0 ? box.min.x() + h.x() : box.max.x() - h.x(), rng.Uniform(y0, y1));
      } else {
        const double x0 = box.min.x() + h.x(), x1 = box.max.x() - h.x();
        if (x1 <= x0) continue;
        c = Vec2(rng.Uniform(x0, x1), wall == 2 ? box.min.y() + h.y() : box.max.y() - h.y());
      }
      c = vertical_wall ? Vec2(c.x(), RoundTo(c.y(), 0.05)) : Vec2(RoundTo(c.x(), 0.05), c.y());
      if (!fits(c, h, 0.5, nullptr)) continue;
      b.furniture.push_back({c, h, s});
      covered += 4.0 * h.x() * h.y();
      if (type == 2 && rng.Bernoulli(0.8)) {
        // The desk's chair, 0.15 m in front of it.
        const Vec2 into = wall == 0   ? Vec2(1, 0)
                          : wall == 1 ? Vec2(-1, 0)
                          : wall == 2 ? Vec2(0, 1)
                                      : Vec2(0, -1);
        const double reach = (vertical_wall ? h.x() : h.y()) + 0.15 + 0.22;
        const Vec2 chair = c + reach * into;
        const Vec2 ch(0.22, 0.22);
        if (fits(chair, ch, 0.1, &b.furniture.back())) {
          b.furniture.push_back({chair, ch, s});
          covered += 4.0 * ch.x() * ch.y();
        }
      }
    }
  }
}

// Splits `length` into pieces in [lo, hi] (the last may be up to hi): a random partition.
std::vector<double> Partition(double length, double lo, double hi, core::Rng& rng) {
  std::vector<double> out;
  double rem = length;
  while (rem > hi) {
    const double w = RoundTo(rng.Uniform(lo, std::min(hi, rem - lo)), 0.05);
    out.push_back(w);
    rem -= w;
  }
  out.push_back(rem);
  return out;
}

std::vector<double> Cumulative(double start, const std::vector<double>& widths) {
  std::vector<double> c{start};
  for (double w : widths) c.push_back(c.back() + w);
  return c;
}

int IndexIn(const std::vector<double>& cuts, double v) {
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    if (v >= cuts[i] && v < cuts[i + 1]) return static_cast<int>(i);
  }
  return static_cast<int>(cuts.size()) - 2;
}

DoorRules RulesFrom(const SynthParams& p) {
  DoorRules r;
  r.width_min_m = p.door_width_min_m;
  r.width_max_m = p.door_width_max_m;
  return r;
}

double RandomThickness(const SynthParams& p, core::Rng& rng) {
  return p.wall_thickness_m > 0.0 ? p.wall_thickness_m : RoundTo(rng.Uniform(0.1, 0.3), 0.05);
}

void Finish(SynthBuilding& b, const std::vector<SharedWall>& walls, const SynthParams& p,
            core::Rng& rng) {
  AddWindows(b, walls, rng);
  FinishBuilding(b);  // label points avoid pillars
  if (p.furniture && p.wall_furniture) {
    AddWallFurniture(b, p.furniture_fill, rng);
  } else if (p.furniture) {
    AddFurniture(b, p.furniture_fill, rng);
  }
}

// Doors between every pair of neighbouring spaces (a spanning tree from space 0, plus extras),
// an entrance into space `entrance_space`, then windows and furniture. The shared ending of the
// generated layouts; the RNG draws happen in the same order as written out in each layout.
SynthBuilding ConnectAndFinish(SynthBuilding b, const GridPlan& plan, const SynthParams& p,
                               double passage_probability, double extra_door_probability,
                               int entrance_space, core::Rng& rng) {
  const std::vector<SharedWall> walls = SharedWalls(plan);
  DoorRules rules = RulesFrom(p);
  rules.passage_probability = passage_probability;
  rules.extra_door_probability = extra_door_probability;
  ConnectAll(b, walls, 0, rules, rng);
  if (p.entrance) AddEntrance(b, walls, entrance_space, rules, rng);
  Finish(b, walls, p, rng);
  return b;
}

SynthBuilding OfficeCorridor(const SynthParams& p, uint64_t seed, bool stairwell) {
  core::Rng rng(seed, 1);
  const double t = RandomThickness(p, rng);
  const double cw = RoundTo(rng.Uniform(1.8, 2.4), 0.05);
  const int wings = p.wings;
  const double x0 = wings > 1 ? cw : 0.0;
  const int n = p.rooms_per_side > 0 ? p.rooms_per_side : static_cast<int>(rng.UniformInt(3, 6));
  std::vector<double> bottom;
  for (int i = 0; i < n; ++i) bottom.push_back(RoundTo(rng.Uniform(p.room_min_m, p.room_max_m), 0.05));
  double length = 0.0;
  for (double w : bottom) length += w;

  std::vector<double> xs{0.0, x0, x0 + length};
  std::vector<double> ys{0.0};
  struct Row {
    double y0, y1;
    int kind;  // 0 rooms, 1 corridor
    std::vector<double> cuts;
    int first_space;
    int wing;
  };
  std::vector<Row> rows;
  std::vector<SpaceSpec> specs;
  int office = 1;
  double y = 0.0;
  const int spine = wings > 1 ? 0 : -1;
  if (spine >= 0) specs.push_back({"Spine", RegionKind::kCorridor});
  for (int k = 0; k < wings; ++k) {
    for (int part = 0; part < 3; ++part) {
      Row r;
      r.wing = k;
      r.kind = part == 1 ? 1 : 0;
      const double depth = part == 1 ? cw : RoundTo(rng.Uniform(4.0, 6.0), 0.05);
      r.y0 = y;
      r.y1 = y + depth;
      y = r.y1;
      r.first_space = static_cast<int>(specs.size());
      if (r.kind == 1) {
        r.cuts = {x0, x0 + length};
        specs.push_back({wings > 1 ? "Corridor " + std::to_string(k + 1) : "Corridor",
                         RegionKind::kCorridor});
      } else {
        const std::vector<double> widths =
            (part == 0 && k == 0) ? bottom : Partition(length, p.room_min_m, p.room_max_m, rng);
        r.cuts = Cumulative(x0, widths);
        for (size_t i = 0; i < widths.size(); ++i) {
          specs.push_back({"Office " + std::to_string(office++), RegionKind::kRoom});
        }
      }
      for (double c : r.cuts) xs.push_back(c);
      ys.push_back(y);
      rows.push_back(r);
    }
  }
  if (stairwell) {
    // A top-row room of wing 0 at least 3 m wide becomes the stairwell.
    const Row& top = rows[2];
    for (size_t i = 0; i + 1 < top.cuts.size(); ++i) {
      if (top.cuts[i + 1] - top.cuts[i] >= 3.0) {
        SpaceSpec& s = specs[top.first_space + i];
        s.name = "Stairs";
        s.kind = RegionKind::kStairwell;
        break;
      }
    }
  }
  GridPlan plan;
  plan.xs = Breakpoints(xs);
  plan.ys = Breakpoints(ys);
  plan.owner.assign(static_cast<size_t>(plan.nx()) * plan.ny(), -1);
  for (int j = 0; j < plan.ny(); ++j) {
    const double cy = 0.5 * (plan.ys[j] + plan.ys[j + 1]);
    const Row* row = nullptr;
    for (const Row& r : rows) {
      if (cy >= r.y0 && cy < r.y1) row = &r;
    }
    SKETCHNAV_CHECK(row != nullptr);
    for (int i = 0; i < plan.nx(); ++i) {
      const double cx = 0.5 * (plan.xs[i] + plan.xs[i + 1]);
      int o;
      if (cx < x0) {
        o = spine;
      } else {
        o = row->first_space + (row->kind == 1 ? 0 : IndexIn(row->cuts, cx));
      }
      plan.owner[static_cast<size_t>(j) * plan.nx() + i] = o;
    }
  }
  SynthBuilding b = BuildFromGrid(plan, specs, t, stairwell ? "stairwell_offices" : "office_corridor");
  const std::vector<SharedWall> walls = SharedWalls(plan);
  DoorRules rules = RulesFrom(p);
  rules.extra_door_probability = 0.25;
  // Spine first: every wing corridor gets a door to the spine.
  const int root = spine >= 0 ? spine : rows[1].first_space;
  if (spine >= 0) {
    for (const Row& r : rows) {
      if (r.kind != 1) continue;
      for (const SharedWall& w : walls) {
        if (w.a == spine && w.b == r.first_space) {
          PlaceDoor(b, w, std::min(1.2, cw - t - 0.4), false, 0.2, rng);
        }
      }
    }
  }
  ConnectAll(b, walls, root, rules, rng);
  if (p.entrance) AddEntrance(b, walls, rows[1].first_space, rules, rng);
  Finish(b, walls, p, rng);
  return b;
}

SynthBuilding OpenHall(const SynthParams& p, uint64_t seed) {
  core::Rng rng(seed, 2);
  const double t = RandomThickness(p, rng);
  const double w = RoundTo(rng.Uniform(14.0, 22.0), 0.05);
  const double h = RoundTo(rng.Uniform(9.0, 14.0), 0.05);
  const double depth = RoundTo(rng.Uniform(4.0, 5.5), 0.05);
  const std::vector<double> cuts = Cumulative(0.0, Partition(w, p.room_min_m + 0.5, p.room_max_m + 1.0, rng));
  std::vector<SpaceSpec> specs{{"Hall", RegionKind::kHall}};
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    specs.push_back({"Room " + std::to_string(i + 1), RegionKind::kRoom});
  }
  GridPlan plan;
  plan.xs = Breakpoints(cuts);
  plan.ys = Breakpoints({0.0, h, h + depth});
  plan.owner.assign(static_cast<size_t>(plan.nx()) * plan.ny(), -1);
  for (int j = 0; j < plan.ny(); ++j) {
    for (int i = 0; i < plan.nx(); ++i) {
      const double cx = 0.5 * (plan.xs[i] + plan.xs[i + 1]);
      plan.owner[static_cast<size_t>(j) * plan.nx() + i] = j == 0 ? 0 : 1 + IndexIn(cuts, cx);
    }
  }
  SynthBuilding b = BuildFromGrid(plan, specs, t, "open_hall");
  // Pillars on a grid of about 5-6 m, at least 2.5 m from the hall's walls.
  const int px = std::max(1, static_cast<int>(std::floor(w / 5.5)));
  const int py = std::max(1, static_cast<int>(std::floor(h / 5.5)));
  const double half = RoundTo(rng.Uniform(0.2, 0.3), 0.05);
  const bool round = rng.Bernoulli(0.5);
  for (int j = 1; j <= py; ++j) {
    for (int i = 1; i <= px; ++i) {
      const Vec2 c(RoundTo(w * i / (px + 1), 0.05), RoundTo(h * j / (py + 1), 0.05));
      if (c.x() < 2.5 || c.x() > w - 2.5 || c.y() < 2.5 || c.y() > h - 2.5) continue;
      b.pillars.push_back({c, half, round, 0});
    }
  }
  return ConnectAndFinish(std::move(b), plan, p, 0.3, 0.3, 0, rng);
}

SynthBuilding HallWithSideRooms(const SynthParams& p, uint64_t seed) {
  core::Rng rng(seed, 3);
  const double t = RandomThickness(p, rng);
  const double wh = RoundTo(rng.Uniform(8.0, 12.0), 0.05);
  const double h = RoundTo(rng.Uniform(12.0, 20.0), 0.05);
  const double dl = RoundTo(rng.Uniform(4.0, 5.5), 0.05);
  const double dr = RoundTo(rng.Uniform(4.0, 5.5), 0.05);
  const std::vector<double> left = Cumulative(0.0, Partition(h, p.room_min_m, p.room_max_m, rng));
  const std::vector<double> right = Cumulative(0.0, Partition(h, p.room_min_m, p.room_max_m, rng));
  std::vector<SpaceSpec> specs{{"Hall", RegionKind::kHall}};
  for (size_t i = 0; i + 1 < left.size(); ++i) {
    specs.push_back({"West " + std::to_string(i + 1), RegionKind::kRoom});
  }
  const int right_first = static_cast<int>(specs.size());
  for (size_t i = 0; i + 1 < right.size(); ++i) {
    specs.push_back({"East " + std::to_string(i + 1), RegionKind::kRoom});
  }
  std::vector<double> ys = left;
  ys.insert(ys.end(), right.begin(), right.end());
  GridPlan plan;
  plan.xs = Breakpoints({0.0, dl, dl + wh, dl + wh + dr});
  plan.ys = Breakpoints(ys);
  plan.owner.assign(static_cast<size_t>(plan.nx()) * plan.ny(), -1);
  for (int j = 0; j < plan.ny(); ++j) {
    const double cy = 0.5 * (plan.ys[j] + plan.ys[j + 1]);
    for (int i = 0; i < plan.nx(); ++i) {
      int o = 0;
      if (i == 0) o = 1 + IndexIn(left, cy);
      if (i == 2) o = right_first + IndexIn(right, cy);
      plan.owner[static_cast<size_t>(j) * plan.nx() + i] = o;
    }
  }
  SynthBuilding b = BuildFromGrid(plan, specs, t, "hall_side_rooms");
  if (wh >= 10.0) {
    const double half = 0.25;
    for (double yy = 4.0; yy <= h - 4.0 + 1e-9; yy += 5.0) {
      b.pillars.push_back({Vec2(RoundTo(dl + 0.5 * wh, 0.05), RoundTo(yy, 0.05)), half, false, 0});
    }
  }
  return ConnectAndFinish(std::move(b), plan, p, 0.35, 0.3, 0, rng);
}

SynthBuilding LShaped(const SynthParams& p, uint64_t seed) {
  core::Rng rng(seed, 4);
  const double t = RandomThickness(p, rng);
  const double d1 = RoundTo(rng.Uniform(4.0, 5.5), 0.05);
  const double cw = RoundTo(rng.Uniform(1.8, 2.4), 0.05);
  const double d2 = RoundTo(rng.Uniform(4.0, 5.5), 0.05);
  const double w = RoundTo(rng.Uniform(18.0, 24.0), 0.05);
  const double h = RoundTo(rng.Uniform(15.0, 20.0), 0.05);
  const double w2 = RoundTo(d2 + cw + rng.Uniform(7.0, 9.0), 0.05);
  const double h2 = RoundTo(d1 + cw + rng.Uniform(4.5, 6.5), 0.05);
  const double xa = RoundTo(d2 + cw + rng.Uniform(3.5, 4.5), 0.05);
  const std::vector<double> bottom = Cumulative(0.0, Partition(w, p.room_min_m, p.room_max_m, rng));
  const std::vector<double> left =
      Cumulative(d1, Partition(h - d1, p.room_min_m, p.room_max_m, rng));
  std::vector<SpaceSpec> specs{{"Corridor", RegionKind::kCorridor}};
  const int bottom_first = static_cast<int>(specs.size());
  for (size_t i = 0; i + 1 < bottom.size(); ++i) {
    specs.push_back({"Room " + std::to_string(specs.size()), RegionKind::kRoom});
  }
  const int left_first = static_cast<int>(specs.size());
  for (size_t i = 0; i + 1 < left.size(); ++i) {
    specs.push_back({"Room " + std::to_string(specs.size()), RegionKind::kRoom});
  }
  const int room_a = static_cast<int>(specs.size());
  specs.push_back({"Lab", RegionKind::kRoom});
  const int room_b = static_cast<int>(specs.size());
  specs.push_back({"Studio", RegionKind::kRoom});  // the L-shaped one
  std::vector<double> xs = bottom;
  xs.insert(xs.end(), {d2, d2 + cw, xa, w2});
  std::vector<double> ys = left;
  ys.insert(ys.end(), {0.0, d1 + cw, h2});
  GridPlan plan;
  plan.xs = Breakpoints(xs);
  plan.ys = Breakpoints(ys);
  plan.owner.assign(static_cast<size_t>(plan.nx()) * plan.ny(), -1);
  for (int j = 0; j < plan.ny(); ++j) {
    const double cy = 0.5 * (plan.ys[j] + plan.ys[j + 1]);
    for (int i = 0; i < plan.nx(); ++i) {
      const double cx = 0.5 * (plan.xs[i] + plan.xs[i + 1]);
      int o;
      if (cy < d1) {
        o = bottom_first + IndexIn(bottom, cx);
      } else if (cx < d2) {
        o = left_first + IndexIn(left, cy);
      } else if (cx < d2 + cw || cy < d1 + cw) {
        o = 0;
      } else if (cx >= w2 && cy >= h2) {
        o = -1;
      } else if (cx < xa) {
        o = room_a;
      } else {
        o = room_b;
      }
      plan.owner[static_cast<size_t>(j) * plan.nx() + i] = o;
    }
  }
  SynthBuilding b = BuildFromGrid(plan, specs, t, "l_shaped");
  return ConnectAndFinish(std::move(b), plan, p, 0.15, DoorRules{}.extra_door_probability, 0,
                          rng);
}

SynthBuilding NonConvex(const SynthParams& p, uint64_t seed) {
  core::Rng rng(seed, 5);
  const double t = RandomThickness(p, rng);
  std::vector<double> xs{0.0}, ys{0.0};
  for (int i = 0; i < 3; ++i) xs.push_back(xs.back() + RoundTo(rng.Uniform(4.0, 6.0), 0.05));
  for (int i = 0; i < 3; ++i) ys.push_back(ys.back() + RoundTo(rng.Uniform(4.0, 6.0), 0.05));
  // The ring of 8 cells around the centre, counter-clockwise from the lower-left corner.
  const int ring_cells[8][2] = {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}};
  const int patterns[3][3] = {{5, 3, 0}, {3, 5, 0}, {3, 3, 2}};
  const int pattern = static_cast<int>(rng.UniformInt(0, 2));
  const int start = 1 + 2 * static_cast<int>(rng.UniformInt(0, 3));  // an edge-middle cell
  GridPlan plan;
  plan.xs = xs;
  plan.ys = ys;
  plan.owner.assign(9, -1);
  plan.owner[4] = 0;
  std::vector<SpaceSpec> specs{{"Lobby", RegionKind::kRoom}};
  int k = 0;
  for (int g = 0; g < 3 && patterns[pattern][g] > 0; ++g) {
    const int id = static_cast<int>(specs.size());
    specs.push_back({"Wing " + std::string(1, static_cast<char>('A' + g)), RegionKind::kRoom});
    for (int c = 0; c < patterns[pattern][g]; ++c, ++k) {
      const int* cell = ring_cells[(start + k) % 8];
      plan.owner[static_cast<size_t>(cell[1]) * 3 + cell[0]] = id;
    }
  }
  SynthBuilding b = BuildFromGrid(plan, specs, t, "non_convex");
  for (SynthSpace& s : b.spaces) {
    if (std::abs(core::SignedArea(s.outline)) >= 80.0) s.kind = RegionKind::kHall;
  }
  return ConnectAndFinish(std::move(b), plan, p, 0.25, 0.5, 1, rng);
}

// An axis-aligned rectangle of a plan owned by one space.
struct OwnedRect {
  double x0, y0, x1, y1;
  int owner;
};

// The grid plan of non-overlapping owned rectangles (cells outside every rectangle: -1).
GridPlan PlanFromRects(const std::vector<OwnedRect>& rects) {
  std::vector<double> xs, ys;
  for (const OwnedRect& r : rects) {
    xs.insert(xs.end(), {r.x0, r.x1});
    ys.insert(ys.end(), {r.y0, r.y1});
  }
  GridPlan plan;
  plan.xs = Breakpoints(xs);
  plan.ys = Breakpoints(ys);
  plan.owner.assign(static_cast<size_t>(plan.nx()) * plan.ny(), -1);
  for (int j = 0; j < plan.ny(); ++j) {
    const double cy = 0.5 * (plan.ys[j] + plan.ys[j + 1]);
    for (int i = 0; i < plan.nx(); ++i) {
      const double cx = 0.5 * (plan.xs[i] + plan.xs[i + 1]);
      for (const OwnedRect& r : rects) {
        if (cx > r.x0 && cx < r.x1 && cy > r.y0 && cy < r.y1) {
          plan.owner[static_cast<size_t>(j) * plan.nx() + i] = r.owner;
          break;
        }
      }
    }
  }
  return plan;
}

// The longest wall shared by spaces a and c, or null.
const SharedWall* LongestWall(const std::vector<SharedWall>& walls, int a, int c) {
  const SharedWall* best = nullptr;
  for (const SharedWall& w : walls) {
    if (!((w.a == a && w.b == c) || (w.a == c && w.b == a))) continue;
    if (best == nullptr || w.Length() > best->Length()) best = &w;
  }
  return best;
}

SynthBuilding OfficeFloor(const SynthParams& p, uint64_t seed) {
  core::Rng rng(seed, 7);
  const double t = RandomThickness(p, rng);
  const double cw = RoundTo(rng.Uniform(1.4, 2.5), 0.05);
  const int shape = static_cast<int>(rng.UniformInt(0, 3));  // straight, L, T, U
  const int n = p.rooms_per_side > 0 ? p.rooms_per_side : static_cast<int>(rng.UniformInt(6, 10));
  std::vector<double> bottom;
  for (int i = 0; i < n; ++i) {
    bottom.push_back(RoundTo(rng.Uniform(p.room_min_m, p.room_max_m), 0.05));
  }
  double length = 0.0;
  for (double w : bottom) length += w;
  const double db = RoundTo(rng.Uniform(3.5, 5.5), 0.05);
  const double dt = RoundTo(rng.Uniform(3.5, 5.5), 0.05);
  const double yc0 = db, yc1 = db + cw;

  std::vector<OwnedRect> rects;
  std::vector<SpaceSpec> specs{{"Corridor", RegionKind::kCorridor}};
  rects.push_back({0.0, yc0, length, yc1, 0});
  // Rooms of one row: [a, b] along the row at [c0, c1] across it, partitioned (or `widths`).
  std::vector<std::vector<int>> rows;  // the room ids of each row, in order along it
  auto add_row = [&](bool along_x, double a, double bb, double c0, double c1,
                     std::vector<double> widths) {
    if (bb - a < 1e-6) return;
    if (widths.empty()) widths = Partition(bb - a, p.room_min_m, p.room_max_m, rng);
    std::vector<int> ids;
    double s = a;
    for (const double w : widths) {
      const int id = static_cast<int>(specs.size());
      specs.push_back({"Office " + std::to_string(id), RegionKind::kRoom});
      rects.push_back(along_x ? OwnedRect{s, c0, s + w, c1, id} : OwnedRect{c0, s, c1, s + w, id});
      ids.push_back(id);
      s += w;
    }
    rows.push_back(ids);
  };
  add_row(true, 0.0, length, 0.0, yc0, bottom);
  // Vertical wings off the top of the corridor: corridor at [xv, xv + cw], rooms either side.
  std::vector<std::pair<double, double>> taken;  // x ranges of the top row the wings occupy
  std::vector<double> wing_x;
  if (shape == 1) wing_x = {length - cw};
  if (shape == 2) wing_x = {RoundTo(rng.Uniform(0.35 * length, 0.65 * length - cw), 0.05)};
  if (shape == 3) wing_x = {0.0, length - cw};
  for (const double xv : wing_x) {
    const double lv = RoundTo(rng.Uniform(10.0, 18.0), 0.05);
    double dl = RoundTo(rng.Uniform(3.5, 5.5), 0.05);
    double dr = RoundTo(rng.Uniform(3.5, 5.5), 0.05);
    // A strip of the top row too narrow for an office goes to the wing's rooms.
    if (xv - dl > 0.0 && xv - dl < p.room_min_m) dl = xv;
    if (xv + cw + dr < length && length - (xv + cw + dr) < p.room_min_m) dr = length - xv - cw;
    rects.push_back({xv, yc1, xv + cw, yc1 + lv, 0});
    add_row(false, yc1, yc1 + lv, xv - dl, xv, {});
    add_row(false, yc1, yc1 + lv, xv + cw, xv + cw + dr, {});
    taken.push_back({xv - dl, xv + cw + dr});
  }
  std::sort(taken.begin(), taken.end());
  double free_from = 0.0;
  for (const auto& [a, bb] : taken) {
    add_row(true, free_from, std::max(free_from, a), yc1, yc1 + dt, {});
    free_from = std::max(free_from, bb);
  }
  add_row(true, free_from, length, yc1, yc1 + dt, {});

  // A lab or hall: two or three neighbouring offices of the bottom row made one space.
  std::vector<int> owner_of(specs.size());
  std::iota(owner_of.begin(), owner_of.end(), 0);
  if (rng.Bernoulli(0.8) && n >= 5) {
    const int k = static_cast<int>(rng.UniformInt(2, 3));
    const int first = static_cast<int>(rng.UniformInt(0, n - k));
    const int hall = rows[0][static_cast<size_t>(first)];
    for (int i = 1; i < k; ++i) {
      owner_of[static_cast<size_t>(rows[0][static_cast<size_t>(first + i)])] = hall;
    }
    rows[0].erase(rows[0].begin() + first + 1, rows[0].begin() + first + k);
  }
  // Renumber the spaces that remain (the merged offices' rectangles go to the hall).
  std::vector<int> new_id(specs.size(), -1);
  std::vector<SpaceSpec> kept;
  for (size_t i = 0; i < specs.size(); ++i) {
    if (owner_of[i] != static_cast<int>(i)) continue;
    new_id[i] = static_cast<int>(kept.size());
    kept.push_back(specs[i]);
  }
  for (OwnedRect& r : rects) {
    r.owner = new_id[static_cast<size_t>(owner_of[static_cast<size_t>(r.owner)])];
  }
  for (auto& row : rows) {
    for (int& id : row) id = new_id[static_cast<size_t>(id)];
  }
  int office = 1;
  for (size_t i = 1; i < kept.size(); ++i) kept[i].name = "Office " + std::to_string(office++);
  const GridPlan plan = PlanFromRects(rects);
  SynthBuilding b = BuildFromGrid(plan, kept, t, "office_floor");
  for (SynthSpace& s : b.spaces) {
    if (s.kind != RegionKind::kRoom) continue;
    const double area = std::abs(core::SignedArea(s.outline));
    if (area >= 80.0) {
      s.kind = RegionKind::kHall;
      s.name = "Hall";
    } else if (area >= 25.0) {
      s.name = "Lab";
    }
  }
  const std::vector<SharedWall> walls = SharedWalls(plan);
  DoorRules rules = RulesFrom(p);
  rules.passage_min_m = 1.5;
  rules.passage_max_m = 3.0;
  rules.extra_door_probability = 0.1;
  // Suites: neighbours of a row joined by a wide opening; the inner room of half of them has no
  // door of its own. Spaces joined to a large neighbour (a lab, a hall) always are.
  std::vector<bool> no_corridor_door(b.spaces.size(), false);
  auto is_large = [&](int id) {
    return b.spaces[static_cast<size_t>(id)].name == "Lab" ||
           b.spaces[static_cast<size_t>(id)].kind == RegionKind::kHall;
  };
  for (const auto& row : rows) {
    for (size_t i = 0; i + 1 < row.size(); ++i) {
      const int a = row[i], c = row[i + 1];
      const bool large = is_large(a) || is_large(c);
      if (!large && !rng.Bernoulli(0.3)) continue;
      const SharedWall* w = LongestWall(walls, a, c);
      if (w == nullptr) continue;
      const double room = w->Length() - t - 2.0 * 0.3;
      const double width =
          std::min(RoundTo(rng.Uniform(rules.passage_min_m, rules.passage_max_m), 0.05),
                   RoundTo(room - 0.025, 0.05));
      if (width < rules.passage_min_m) continue;
      if (!PlaceDoor(b, *w, width, true, 0.3, rng)) continue;
      if (!large && rng.Bernoulli(0.5)) no_corridor_door[static_cast<size_t>(c)] = true;
    }
  }
  // A door from every other space to the corridor (doors no wider than the corridor less 0.2 m).
  for (size_t s = 1; s < b.spaces.size(); ++s) {
    if (no_corridor_door[s]) continue;
    const SharedWall* w = LongestWall(walls, 0, static_cast<int>(s));
    if (w == nullptr) continue;
    const double width = std::min(DoorWidth(rules, false, rng), RoundTo(cw - 0.2, 0.05));
    if (!PlaceDoor(b, *w, width, false, rules.margin_m, rng)) {
      PlaceDoor(b, *w, rules.width_min_m, false, 0.15, rng);
    }
  }
  ConnectAll(b, walls, 0, rules, rng);
  if (p.entrance) AddEntrance(b, walls, 0, rules, rng);
  Finish(b, walls, p, rng);
  return b;
}

// Fixed buildings: hand-placed doors on the grid's shared walls.
void DoorOn(SynthBuilding& b, const std::vector<SharedWall>& walls, int a, int c, double at_m,
            double width_m, bool passage, bool hinge_at_p1 = false) {
  for (const SharedWall& w : walls) {
    if (!((w.a == a && w.b == c) || (w.a == c && w.b == a))) continue;
    const Vec2 dir = internal::Direction(w.piece.p0, w.piece.p1);
    // at_m: the door centre's distance from the wall's start.
    SynthDoor d;
    d.p0 = w.piece.p0 + (at_m - 0.5 * width_m) * dir;
    d.p1 = w.piece.p0 + (at_m + 0.5 * width_m) * dir;
    d.width_m = width_m;
    d.space_a = w.a;
    d.space_b = w.b;
    d.passage = passage;
    d.hinge_at_p1 = hinge_at_p1;
    d.swing_left = SideOf(b, w.piece, w.b >= 0 ? std::max(w.a, w.b) : w.a) > 0;
    b.doors.push_back(d);
    return;
  }
  SKETCHNAV_CHECK_MSG(false, "no shared wall for a fixed door");
}

}  // namespace

const char* ToString(SynthLayout layout) {
  switch (layout) {
    case SynthLayout::kOfficeCorridor: return "office_corridor";
    case SynthLayout::kOpenHall: return "open_hall";
    case SynthLayout::kLShaped: return "l_shaped";
    case SynthLayout::kHallWithSideRooms: return "hall_side_rooms";
    case SynthLayout::kStairwellOffices: return "stairwell_offices";
    case SynthLayout::kNonConvex: return "non_convex";
    case SynthLayout::kOfficeFloor: return "office_floor";
  }
  return "?";
}

core::Status SynthParams::Validate() const {
  auto bad = [](const std::string& field, double value, const std::string& rule) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%g", value);
    return core::BadInput("SynthParams." + field + " = " + buf + ": " + rule);
  };
  if (!(wall_thickness_m == 0.0 || (wall_thickness_m >= 0.05 && wall_thickness_m <= 0.5))) {
    return bad("wall_thickness_m", wall_thickness_m, "must be 0 (random) or in [0.05, 0.5]");
  }
  if (!(door_width_min_m >= 0.6 && door_width_min_m <= door_width_max_m)) {
    return bad("door_width_min_m", door_width_min_m, "must be in [0.6, door_width_max_m]");
  }
  if (!(door_width_max_m <= 1.8)) {
    return bad("door_width_max_m", door_width_max_m, "must be at most 1.8");
  }
  if (!(furniture_fill >= 0.0 && furniture_fill <= 0.3)) {
    return bad("furniture_fill", furniture_fill, "must be in [0, 0.3]");
  }
  if (!(room_min_m >= 2.5 && room_min_m <= room_max_m)) {
    return bad("room_min_m", room_min_m, "must be in [2.5, room_max_m]");
  }
  if (!(room_max_m <= 20.0)) return bad("room_max_m", room_max_m, "must be at most 20");
  if (wings < 1 || wings > 50) return bad("wings", wings, "must be in [1, 50]");
  if (rooms_per_side < 0 || rooms_per_side > 200) {
    return bad("rooms_per_side", rooms_per_side, "must be in [0, 200]");
  }
  return core::Status::Ok();
}

core::Ring OffsetOrthogonalRing(const core::Ring& ring_in, double distance_m) {
  const Ring ring = CleanRing(ring_in);
  const size_t n = ring.size();
  SKETCHNAV_CHECK(n >= 3);
  // Edge i runs ring[i] -> ring[i+1]; its outward normal (CCW ring) is the right normal.
  std::vector<Vec2> normals(n);
  for (size_t i = 0; i < n; ++i) normals[i] = -internal::LeftNormal(ring[i], ring[(i + 1) % n]);
  Ring out(n);
  for (size_t i = 0; i < n; ++i) {
    const size_t prev = (i + n - 1) % n;
    const Vec2 a = ring[prev] + distance_m * normals[prev];
    const Vec2 da = ring[i] - ring[prev];
    const Vec2 b = ring[i] + distance_m * normals[i];
    const Vec2 db = ring[(i + 1) % n] - ring[i];
    const double den = da.x() * db.y() - da.y() * db.x();
    if (std::abs(den) < 1e-12) {
      out[i] = b;
      continue;
    }
    const Vec2 ab = b - a;
    const double s = (ab.x() * db.y() - ab.y() * db.x()) / den;
    out[i] = a + s * da;
  }
  return out;
}

void FinishBuilding(SynthBuilding& building) {
  for (SynthSpace& s : building.spaces) {
    s.centre_ring = CleanRing(s.centre_ring);
    if (core::SignedArea(s.centre_ring) < 0) std::reverse(s.centre_ring.begin(), s.centre_ring.end());
    s.outline = OffsetOrthogonalRing(s.centre_ring, -0.5 * building.wall_thickness_m);
  }
  for (size_t i = 0; i < building.spaces.size(); ++i) {
    SynthSpace& s = building.spaces[i];
    core::Polygon poly;
    poly.outer = s.outline;
    // Pillars are holes (squares, clockwise), so names are not written over them.
    for (const SynthPillar& p : building.pillars) {
      if (p.space != static_cast<int>(i)) continue;
      const double h = p.half_size_m + 0.3;
      poly.holes.push_back({p.centre + Vec2(-h, -h), p.centre + Vec2(-h, h), p.centre + Vec2(h, h),
                            p.centre + Vec2(h, -h)});
    }
    s.label_at = core::PoleOfInaccessibility(poly, 0.1);
  }
}

SynthBuilding GenerateBuilding(const SynthParams& params, uint64_t seed) {
  SKETCHNAV_CHECK_MSG(params.Validate().ok(), "GenerateBuilding: invalid SynthParams");
  switch (params.layout) {
    case SynthLayout::kOfficeCorridor: return OfficeCorridor(params, seed, false);
    case SynthLayout::kStairwellOffices: return OfficeCorridor(params, seed, true);
    case SynthLayout::kOpenHall: return OpenHall(params, seed);
    case SynthLayout::kHallWithSideRooms: return HallWithSideRooms(params, seed);
    case SynthLayout::kLShaped: return LShaped(params, seed);
    case SynthLayout::kNonConvex: return NonConvex(params, seed);
    case SynthLayout::kOfficeFloor: return OfficeFloor(params, seed);
  }
  SKETCHNAV_CHECK_MSG(false, "unknown SynthLayout");
  return {};
}

SynthBuilding SixRoomsBuilding() {
  // Two rows of three rooms (6-7 m x 5 m each); equal row heights put the task points of a row
  // at the same y, so reading order gives r1 r2 r3 (top, left to right), r4 r5 r6 (bottom).
  GridPlan plan;
  plan.xs = {0.0, 6.0, 13.0, 19.0};
  plan.ys = {0.0, 5.0, 10.0};
  // owner: bottom row = r4 r5 r6 (spaces 3, 4, 5), top row = r1 r2 r3 (0, 1, 2).
  plan.owner = {3, 4, 5, 0, 1, 2};
  std::vector<SpaceSpec> specs;
  for (int i = 1; i <= 6; ++i) specs.push_back({"r" + std::to_string(i), RegionKind::kRoom});
  SynthBuilding b = BuildFromGrid(plan, specs, 0.2, "six-rooms");
  const std::vector<SharedWall> walls = SharedWalls(plan);
  DoorOn(b, walls, 0, 3, 3.0, 0.9, false);   // r1 - r4 door (vertical neighbours)
  DoorOn(b, walls, 1, 4, 2.5, 1.0, false);   // r2 - r5 door
  DoorOn(b, walls, 2, 5, 3.5, 0.9, false);   // r3 - r6 door
  DoorOn(b, walls, 0, 1, 2.5, 1.6, true);    // r1 - r2 passage
  DoorOn(b, walls, 1, 2, 2.5, 1.0, false);   // r2 - r3 door
  DoorOn(b, walls, 3, 4, 2.5, 1.6, true);    // r4 - r5 passage
  core::Rng rng(6, 6);
  AddWindows(b, walls, rng);
  return b;
}

SynthBuilding NarrowRoomBuilding() {
  // r1 (open, 8 x 8 m) | r2 (5 x 8 m room) | r3 (open, 8 x 8 m); all rows at the same height so
  // the task points read left to right.
  GridPlan plan;
  plan.xs = {0.0, 8.0, 13.0, 21.0};
  plan.ys = {0.0, 8.0};
  plan.owner = {0, 1, 2};
  SynthBuilding b = BuildFromGrid(
      plan, {{"r1", RegionKind::kHall}, {"r2", RegionKind::kRoom}, {"r3", RegionKind::kHall}},
      0.2, "narrow-room");
  const std::vector<SharedWall> walls = SharedWalls(plan);
  DoorOn(b, walls, 0, 1, 2.0, 0.8, false);  // entrance 0.8 m
  DoorOn(b, walls, 1, 2, 6.0, 1.2, false);  // exit 1.2 m
  core::Rng rng(7, 7);
  AddWindows(b, walls, rng);
  return b;
}

SynthBuilding TwoFloorsBuilding(int index) {
  SKETCHNAV_CHECK(index == 0 || index == 1);
  // 20 x 12 m: a corridor y in [5, 7], rooms below and above, the stairwell at x in [0, 4] top.
  GridPlan plan;
  std::vector<SpaceSpec> specs{{"Corridor", RegionKind::kCorridor},
                               {"Stairs", RegionKind::kStairwell}};
  if (index == 0) {
    plan.xs = {0.0, 4.0, 8.0, 10.0, 14.0, 15.0, 20.0};
    plan.ys = {0.0, 5.0, 7.0, 12.0};
    // bottom row: Lobby (0-8), Office A (8-14), Office B (14-20); top: stairs (0-4),
    // Office C (4-10), Office D (10-15), Office E (15-20).
    specs.push_back({"Lobby", RegionKind::kRoom});     // 2
    specs.push_back({"Office A", RegionKind::kRoom});  // 3
    specs.push_back({"Office B", RegionKind::kRoom});  // 4
    specs.push_back({"Office C", RegionKind::kRoom});  // 5
    specs.push_back({"Office D", RegionKind::kRoom});  // 6
    specs.push_back({"Office E", RegionKind::kRoom});  // 7
    plan.owner = {2, 2, 3, 3, 4, 4,  //
                  0, 0, 0, 0, 0, 0,  //
                  1, 5, 5, 6, 6, 7};
  } else {
    plan.xs = {0.0, 4.0, 8.0, 10.0, 14.0, 15.0, 20.0};
    plan.ys = {0.0, 5.0, 7.0, 12.0};
    specs.push_back({"Lab 1", RegionKind::kRoom});      // 2
    specs.push_back({"Lab 2", RegionKind::kRoom});      // 3
    specs.push_back({"Meeting", RegionKind::kRoom});    // 4
    specs.push_back({"Library", RegionKind::kRoom});    // 5
    plan.owner = {2, 2, 2, 3, 3, 3,  //
                  0, 0, 0, 0, 0, 0,  //
                  1, 4, 4, 5, 5, 5};
  }
  SynthBuilding b = BuildFromGrid(plan, specs, 0.2, index == 0 ? "two-floors-ground" : "two-floors-first");
  const std::vector<SharedWall> walls = SharedWalls(plan);
  DoorRules rules;
  rules.extra_door_probability = 0.0;
  core::Rng rng(8, 8 + static_cast<uint64_t>(index));
  DoorOn(b, walls, 0, 1, 2.0, 1.0, false);  // corridor - stairwell
  ConnectAll(b, walls, 0, rules, rng);
  if (index == 0) AddEntrance(b, walls, 0, rules, rng);
  AddWindows(b, walls, rng);
  return b;
}

std::vector<SynthCase> QualityTestSet() {
  std::vector<SynthCase> set;
  auto add = [&](const std::string& name, SynthLayout layout, uint64_t seed, bool slam,
                 bool clutter) {
    SynthCase c;
    c.name = name;
    c.params.layout = layout;
    c.params.furniture = clutter;
    c.seed = seed;
    c.slam = slam;
    c.clutter = clutter;
    if (slam) {
      c.slam_style.furniture = clutter;
      c.slam_style.unexplored_pockets = clutter ? 2 : 0;
    } else {
      c.arch.furniture = clutter;
    }
    set.push_back(c);
    return &set.back();
  };
  add("arch_offices", SynthLayout::kOfficeCorridor, 101, false, false);
  add("arch_offices_thin", SynthLayout::kOfficeCorridor, 102, false, false)->arch.thick_walls = false;
  add("arch_hall_pillars", SynthLayout::kOpenHall, 103, false, false);
  add("arch_l_shaped_hatched", SynthLayout::kLShaped, 104, false, false)->arch.hatched = true;
  add("arch_non_convex", SynthLayout::kNonConvex, 105, false, false);
  add("arch_side_rooms_grey", SynthLayout::kHallWithSideRooms, 106, false, false)->arch.background = 235;
  add("arch_stairwell", SynthLayout::kStairwellOffices, 107, false, false);
  add("arch_offices_furnished", SynthLayout::kOfficeCorridor, 108, false, true);
  add("slam_offices", SynthLayout::kOfficeCorridor, 201, true, false);
  add("slam_hall_pillars", SynthLayout::kOpenHall, 202, true, false);
  add("slam_l_shaped", SynthLayout::kLShaped, 203, true, false);
  add("slam_non_convex_clutter", SynthLayout::kNonConvex, 204, true, true);
  add("slam_offices_clutter", SynthLayout::kOfficeCorridor, 205, true, true);
  add("slam_side_rooms_clutter", SynthLayout::kHallWithSideRooms, 206, true, true);
  return set;
}

std::vector<SynthCase> OfficeFloorTestSet() {
  std::vector<SynthCase> set;
  auto add = [&](const std::string& name, uint64_t seed, double resolution_m, bool furnished,
                 bool slam) {
    SynthCase c;
    c.name = name;
    c.params.layout = SynthLayout::kOfficeFloor;
    c.params.door_width_min_m = 0.8;
    c.params.door_width_max_m = 1.2;
    c.params.room_min_m = 2.5;
    c.params.room_max_m = 4.0;
    c.params.furniture = furnished;
    c.params.wall_furniture = true;
    c.params.furniture_fill = 0.15;
    c.seed = seed;
    c.slam = slam;
    c.clutter = furnished;
    c.resolution_m = resolution_m;
    c.arch.door_arcs = false;
    c.arch.text = false;
    c.arch.dimensions = false;
    c.arch.windows = false;
    c.arch.stair_treads = false;
    c.arch.furniture = furnished;
    c.arch.furniture_filled = true;
    c.arch.margin_m = 1.0;
    c.slam_style.furniture = furnished;
    c.slam_style.unexplored_pockets = 0;
    set.push_back(c);
    return &set.back();
  };
  add("floor_a", 301, 0.05, false, false);
  add("floor_b", 302, 0.05, false, false);
  add("floor_c", 303, 0.05, false, false);
  add("floor_d_2cm", 304, 0.02, false, false);
  add("floor_e_3cm", 305, 0.03, false, false);
  add("floor_f_8cm", 306, 0.08, false, false);
  add("floor_g_10cm", 307, 0.10, false, false);
  add("floor_h_thin", 308, 0.05, false, false)->params.wall_thickness_m = 0.1;
  add("furnished_a", 311, 0.05, true, false);
  add("furnished_b", 312, 0.05, true, false);
  add("furnished_c", 313, 0.05, true, false);
  add("furnished_d_3cm", 314, 0.03, true, false);
  add("furnished_e_8cm", 315, 0.08, true, false);
  add("furnished_f_10cm", 316, 0.10, true, false);
  add("slam_floor", 321, 0.05, false, true);
  add("slam_furnished", 322, 0.05, true, true);
  return set;
}

SynthCaseOutput RenderCase(const SynthCase& test_case) {
  SynthCaseOutput out;
  out.building = GenerateBuilding(test_case.params, test_case.seed);
  out.render = test_case.slam ? RenderSlamMap(out.building, test_case.resolution_m,
                                              test_case.seed, test_case.slam_style)
                              : RenderArchitectural(out.building, test_case.resolution_m,
                                                    test_case.arch);
  return out;
}

}  // namespace sketchnav::sketch
