// SimulateSlamMap: a tour through a synthetic building, a 2D LiDAR along it, scans inserted at a
// drifting pose into a log-odds grid, thresholded and cropped as map_saver does.
#include "sketchnav/sketch/synth_slam.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <queue>
#include <string>
#include <utility>
#include <vector>

#include "sketchnav/core/check.hpp"
#include "sketchnav/core/format.hpp"
#include "sketchnav/core/rng.hpp"
#include "sketchnav/sim/lidar.hpp"

namespace sketchnav::sketch {
namespace {

using core::Vec2;
constexpr double kPi = 3.14159265358979323846;

bool Horizontal(const Vec2& p0, const Vec2& p1) { return std::abs(p0.y() - p1.y()) < 1e-9; }

// The opening of a door across its wall: between the jambs, the wall's thickness deep.
core::Box2 DoorBox(const SynthDoor& d, double half_depth_m) {
  core::Box2 box;
  box.Extend(d.p0);
  box.Extend(d.p1);
  const Vec2 grow = Horizontal(d.p0, d.p1) ? Vec2(0.0, half_depth_m) : Vec2(half_depth_m, 0.0);
  box.min -= grow;
  box.max += grow;
  return box;
}

bool InBox(const core::Box2& b, const Vec2& p) {
  return p.x() >= b.min.x() && p.x() <= b.max.x() && p.y() >= b.min.y() && p.y() <= b.max.y();
}

bool InPillar(const SynthPillar& p, const Vec2& q) {
  const Vec2 d = q - p.centre;
  if (p.round) return d.norm() <= p.half_size_m;
  return std::abs(d.x()) <= p.half_size_m && std::abs(d.y()) <= p.half_size_m;
}

bool InFurniture(const SynthFurniture& f, const Vec2& q, double grow_m) {
  return std::abs(q.x() - f.centre.x()) <= f.half_extent_m.x() + grow_m &&
         std::abs(q.y() - f.centre.y()) <= f.half_extent_m.y() + grow_m;
}

// ---------------------------------------------------------------------------------------------
// Path planning on the ground-truth plan: a grid of cells (y up) that are free space at least
// clearance_m from walls, pillars and furniture; 8-connected Dijkstra between waypoints.
struct PlanGrid {
  double res = 0.1;
  Vec2 origin = Vec2::Zero();  // lower-left corner of cell (0, 0)
  int nx = 0;
  int ny = 0;
  std::vector<uint8_t> ok;  // traversable and in the start's component
  std::vector<int> space;   // space index of the cell's centre, -1 elsewhere

  Vec2 Centre(int idx) const { return origin + res * Vec2(idx % nx + 0.5, idx / nx + 0.5); }
};

PlanGrid MakePlanGrid(const SynthBuilding& b, double clearance_m) {
  PlanGrid g;
  core::Box2 box = core::BoundingBox(b.footprint);
  const double pad = b.wall_thickness_m + 0.5;
  g.origin = box.min - Vec2(pad, pad);
  g.nx = static_cast<int>(std::ceil((box.max.x() - box.min.x() + 2 * pad) / g.res));
  g.ny = static_cast<int>(std::ceil((box.max.y() - box.min.y() + 2 * pad) / g.res));
  const size_t n = static_cast<size_t>(g.nx) * g.ny;
  g.space.assign(n, -1);
  cv::Mat free(g.ny, g.nx, CV_8UC1, cv::Scalar(0));
  std::vector<core::Box2> doors;
  for (const SynthDoor& d : b.doors) doors.push_back(DoorBox(d, 0.5 * b.wall_thickness_m + 0.01));
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const int idx = j * g.nx + i;
      const Vec2 c = g.Centre(idx);
      bool is_free = false;
      for (size_t s = 0; s < b.spaces.size() && !is_free; ++s) {
        if (core::RingContains(b.spaces[s].outline, c)) {
          is_free = true;
          g.space[idx] = static_cast<int>(s);
        }
      }
      for (const core::Box2& d : doors) is_free = is_free || InBox(d, c);
      for (const SynthPillar& p : b.pillars) is_free = is_free && !InPillar(p, c);
      for (const SynthFurniture& f : b.furniture) is_free = is_free && !InFurniture(f, c, 0.0);
      free.at<uint8_t>(j, i) = is_free ? 255 : 0;
    }
  }
  cv::Mat dist;
  cv::distanceTransform(free, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  g.ok.assign(n, 0);
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      // The distance is to the nearest blocked cell centre; the obstacle edge is half a cell
      // nearer.
      g.ok[static_cast<size_t>(j) * g.nx + i] =
          (dist.at<float>(j, i) - 0.5) * g.res >= clearance_m ? 1 : 0;
    }
  }
  return g;
}

// Keeps only the cells joined to `start` (4-connected).
void KeepComponent(PlanGrid& g, int start) {
  std::vector<uint8_t> seen(g.ok.size(), 0);
  std::vector<int> stack{start};
  seen[start] = 1;
  while (!stack.empty()) {
    const int c = stack.back();
    stack.pop_back();
    const int i = c % g.nx, j = c / g.nx;
    const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (const auto& d : nb) {
      const int ii = i + d[0], jj = j + d[1];
      if (ii < 0 || jj < 0 || ii >= g.nx || jj >= g.ny) continue;
      const int n = jj * g.nx + ii;
      if (g.ok[n] && !seen[n]) {
        seen[n] = 1;
        stack.push_back(n);
      }
    }
  }
  g.ok = std::move(seen);
}

// The traversable cell nearest `p` (optionally inside space `space`), or -1.
int NearestCell(const PlanGrid& g, const Vec2& p, int space = -2) {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (int idx = 0; idx < static_cast<int>(g.ok.size()); ++idx) {
    if (!g.ok[idx] || (space >= -1 && g.space[idx] != space)) continue;
    const double d = (g.Centre(idx) - p).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = idx;
    }
  }
  return best;
}

// Shortest 8-connected path of cells from `a` to `b` (both traversable and joined).
std::vector<int> ShortestPath(const PlanGrid& g, int a, int b) {
  std::vector<double> dist(g.ok.size(), std::numeric_limits<double>::infinity());
  std::vector<int> prev(g.ok.size(), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  dist[a] = 0.0;
  open.push({0.0, a});
  while (!open.empty()) {
    const auto [d, c] = open.top();
    open.pop();
    if (d > dist[c]) continue;
    if (c == b) break;
    const int i = c % g.nx, j = c / g.nx;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        if (di == 0 && dj == 0) continue;
        const int ii = i + di, jj = j + dj;
        if (ii < 0 || jj < 0 || ii >= g.nx || jj >= g.ny) continue;
        const int n = jj * g.nx + ii;
        if (!g.ok[n]) continue;
        const double nd = d + ((di != 0 && dj != 0) ? std::sqrt(2.0) : 1.0);
        if (nd < dist[n]) {
          dist[n] = nd;
          prev[n] = c;
          open.push({nd, n});
        }
      }
    }
  }
  SKETCHNAV_CHECK(prev[b] >= 0 || a == b);
  std::vector<int> path;
  for (int c = b; c != -1; c = prev[c]) path.push_back(c);
  std::reverse(path.begin(), path.end());
  return path;
}

// The tour: depth first over the doors from the start space, each child entered (its anchor
// visited) unless it is a room left unentered at random, then seen from its doorway only.
struct Tour {
  std::vector<int> waypoints;  // cells
  std::vector<bool> entered;   // per space
};

Tour PlanTour(const SynthBuilding& b, PlanGrid& g, double skip_probability, core::Rng& rng) {
  const int n = static_cast<int>(b.spaces.size());
  int start_space = 0;
  for (const SynthDoor& d : b.doors) {
    if ((d.space_a < 0) != (d.space_b < 0)) {
      start_space = std::max(d.space_a, d.space_b);
      break;
    }
  }
  Tour tour;
  tour.entered.assign(n, false);
  int start = NearestCell(g, b.spaces[start_space].label_at, start_space);
  if (start < 0) start = NearestCell(g, b.spaces[start_space].label_at);
  if (start < 0) return tour;
  KeepComponent(g, start);
  std::vector<int> anchor(n, -1);
  for (int s = 0; s < n; ++s) anchor[s] = NearestCell(g, b.spaces[s].label_at, s);
  std::vector<std::vector<int>> doors_of(n);
  for (int k = 0; k < static_cast<int>(b.doors.size()); ++k) {
    const SynthDoor& d = b.doors[k];
    if (d.space_a < 0 || d.space_b < 0) continue;
    doors_of[d.space_a].push_back(k);
    doors_of[d.space_b].push_back(k);
  }
  std::vector<bool> reached(n, false);
  std::function<void(int)> visit = [&](int s) {
    reached[s] = true;
    tour.entered[s] = true;
    for (int k : doors_of[s]) {
      const SynthDoor& d = b.doors[k];
      const int o = d.space_a == s ? d.space_b : d.space_a;
      if (reached[o]) continue;
      bool leaf = true;
      for (int k2 : doors_of[o]) {
        const int o2 = b.doors[k2].space_a == o ? b.doors[k2].space_b : b.doors[k2].space_a;
        if (o2 != s && !reached[o2]) leaf = false;
      }
      const bool skip =
          rng.Bernoulli(skip_probability) && leaf && b.spaces[o].kind == graph::RegionKind::kRoom;
      const int door_cell = NearestCell(g, 0.5 * (d.p0 + d.p1));
      if (door_cell >= 0) tour.waypoints.push_back(door_cell);
      if (skip || anchor[o] < 0) {
        if (anchor[s] >= 0) tour.waypoints.push_back(anchor[s]);
        continue;
      }
      tour.waypoints.push_back(anchor[o]);
      visit(o);
      if (door_cell >= 0) tour.waypoints.push_back(door_cell);
      if (anchor[s] >= 0) tour.waypoints.push_back(anchor[s]);
    }
  };
  tour.waypoints.push_back(start);
  visit(start_space);
  return tour;
}

// Poses every `spacing_m` along the polyline through the waypoints' shortest paths.
std::vector<Vec2> SamplePath(const PlanGrid& g, const std::vector<int>& waypoints,
                             double spacing_m) {
  std::vector<Vec2> line;
  for (size_t k = 0; k + 1 < waypoints.size(); ++k) {
    for (int c : ShortestPath(g, waypoints[k], waypoints[k + 1])) {
      const Vec2 p = g.Centre(c);
      if (line.empty() || (line.back() - p).norm() > 1e-9) line.push_back(p);
    }
  }
  if (line.empty() && !waypoints.empty()) line.push_back(g.Centre(waypoints.front()));
  std::vector<Vec2> poses;
  if (line.empty()) return poses;
  poses.push_back(line.front());
  double carry = 0.0;  // path length since the last pose
  for (size_t k = 0; k + 1 < line.size(); ++k) {
    const Vec2 a = line[k], b = line[k + 1];
    const double len = (b - a).norm();
    double s = spacing_m - carry;
    while (s <= len) {
      poses.push_back(a + (s / len) * (b - a));
      s += spacing_m;
    }
    carry = len - (s - spacing_m);
  }
  if ((poses.back() - line.back()).norm() > 1e-9) poses.push_back(line.back());
  return poses;
}

// ---------------------------------------------------------------------------------------------
// The simulated world: walls with door and window openings, furniture, walking people.

std::vector<graph::WallSegment> WallsWithOpenWindows(const SynthBuilding& b) {
  // Windows are glass: open to the laser. As openings they cut the faces and get jambs, as doors.
  SynthBuilding open = b;
  for (const SynthWindow& w : b.windows) {
    SynthDoor d;
    d.p0 = w.p0;
    d.p1 = w.p1;
    d.width_m = (w.p1 - w.p0).norm();
    open.doors.push_back(d);
  }
  return BuildingWallFaces(open);
}

std::vector<sim::BoxObstacle> FurnitureBoxes(const SynthBuilding& b, bool table_legs) {
  std::vector<sim::BoxObstacle> boxes;
  constexpr double kTop = 0.75, kLeg = 0.05, kInset = 0.03;
  for (const SynthFurniture& f : b.furniture) {
    const Vec2 h = f.half_extent_m;
    if (table_legs && h.x() >= 0.4 && h.y() >= 0.4) {
      for (int sx = -1; sx <= 1; sx += 2) {
        for (int sy = -1; sy <= 1; sy += 2) {
          const Vec2 c = f.centre + Vec2(sx * (h.x() - kInset - 0.5 * kLeg),
                                         sy * (h.y() - kInset - 0.5 * kLeg));
          boxes.push_back({Eigen::Vector3d(c.x() - 0.5 * kLeg, c.y() - 0.5 * kLeg, 0.0),
                           Eigen::Vector3d(c.x() + 0.5 * kLeg, c.y() + 0.5 * kLeg, kTop)});
        }
      }
    } else {
      boxes.push_back({Eigen::Vector3d(f.centre.x() - h.x(), f.centre.y() - h.y(), 0.0),
                       Eigen::Vector3d(f.centre.x() + h.x(), f.centre.y() + h.y(), kTop)});
    }
  }
  return boxes;
}

struct Person {
  int space = 0;
  Vec2 at = Vec2::Zero();
  Vec2 target = Vec2::Zero();
};

// A point of space `s` at least `margin` inside its outline and clear of pillars and furniture.
Vec2 RandomPointIn(const SynthBuilding& b, int s, double margin, core::Rng& rng) {
  const core::Ring& ring = b.spaces[s].outline;
  const core::Box2 box = core::BoundingBox(ring);
  for (int attempt = 0; attempt < 50; ++attempt) {
    const Vec2 q(rng.Uniform(box.min.x(), box.max.x()), rng.Uniform(box.min.y(), box.max.y()));
    if (!core::RingContains(ring, q) || core::RingBoundaryDistance(ring, q) < margin) continue;
    bool clear = true;
    for (const SynthFurniture& f : b.furniture) clear = clear && !InFurniture(f, q, margin);
    for (const SynthPillar& pl : b.pillars) {
      clear = clear && (q - pl.centre).norm() > pl.half_size_m * 1.5 + margin;
    }
    if (clear) return q;
  }
  return b.spaces[s].label_at;
}

std::vector<Person> PlacePeople(const SynthBuilding& b, int count, double radius, core::Rng& rng) {
  std::vector<Person> people;
  const int n = static_cast<int>(b.spaces.size());
  for (int k = 0; k < count; ++k) {
    Person p;
    p.space = static_cast<int>(rng.UniformInt(0, n - 1));
    p.at = RandomPointIn(b, p.space, radius + 0.1, rng);
    p.target = RandomPointIn(b, p.space, radius + 0.1, rng);
    people.push_back(p);
  }
  return people;
}

void WalkPeople(const SynthBuilding& b, double step_m, double radius, std::vector<Person>& people,
                core::Rng& rng) {
  for (Person& p : people) {
    const Vec2 d = p.target - p.at;
    if (d.norm() <= step_m) {
      p.at = p.target;
      p.target = RandomPointIn(b, p.space, radius + 0.1, rng);
    } else {
      p.at += (step_m / d.norm()) * d;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The log-odds grid (cell (i, j), y up, lower-left corner at `origin`).
struct LogOddsGrid {
  double res = 0.05;
  Vec2 origin = Vec2::Zero();
  int nx = 0;
  int ny = 0;
  std::vector<float> l;
  std::vector<int> stamp;  // last scan that updated the cell
  float hit = 0.85f, miss = -0.4f, lo = -2.0f, hi = 3.5f;

  void Update(int i, int j, float delta, int scan) {
    if (i < 0 || j < 0 || i >= nx || j >= ny) return;
    const size_t c = static_cast<size_t>(j) * nx + i;
    if (stamp[c] == scan) return;
    stamp[c] = scan;
    l[c] = std::clamp(l[c] + delta, lo, hi);
  }

  // Free updates along the ray from `a` to `b` (metres): every cell the segment crosses, the end
  // cell too when `include_end` (Amanatides & Woo 1987 traversal).
  void Ray(const Vec2& a, const Vec2& b, bool include_end, int scan) {
    const double x0 = (a.x() - origin.x()) / res, y0 = (a.y() - origin.y()) / res;
    const double x1 = (b.x() - origin.x()) / res, y1 = (b.y() - origin.y()) / res;
    int i = static_cast<int>(std::floor(x0)), j = static_cast<int>(std::floor(y0));
    const int ie = static_cast<int>(std::floor(x1)), je = static_cast<int>(std::floor(y1));
    const double dx = x1 - x0, dy = y1 - y0;
    const int si = dx > 0 ? 1 : -1, sj = dy > 0 ? 1 : -1;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    double tx = dx != 0 ? (si > 0 ? (i + 1 - x0) : (x0 - i)) / std::abs(dx) : kInf;
    double ty = dy != 0 ? (sj > 0 ? (j + 1 - y0) : (y0 - j)) / std::abs(dy) : kInf;
    const double tdx = dx != 0 ? 1.0 / std::abs(dx) : kInf;
    const double tdy = dy != 0 ? 1.0 / std::abs(dy) : kInf;
    const int steps = std::abs(ie - i) + std::abs(je - j);
    for (int k = 0; k < steps; ++k) {
      Update(i, j, miss, scan);
      if (tx < ty) {
        tx += tdx;
        i += si;
      } else {
        ty += tdy;
        j += sj;
      }
    }
    if (include_end) Update(ie, je, miss, scan);
  }

  void Hit(const Vec2& p, int scan) {
    Update(static_cast<int>(std::floor((p.x() - origin.x()) / res)),
           static_cast<int>(std::floor((p.y() - origin.y()) / res)), hit, scan);
  }
};

// One scan inserted at the estimated pose (x, y, yaw): hits first, then the free rays (a beam
// without a return is free up to the range limit).
void InsertScan(const sim::Scan& scan, int beams, double max_range_m, const Vec2& pos, double yaw,
                int scan_index, LogOddsGrid& grid) {
  std::vector<double> range(static_cast<size_t>(beams), -1.0);
  for (const Eigen::Vector3d& p : scan.points_sensor) {
    const double r = std::hypot(p.x(), p.y());
    const double az = std::atan2(p.y(), p.x());
    // Beam k of a full-circle scanner points at -pi + 2 pi k / beams (lidar.hpp).
    const long k = std::lround((az + kPi) / (2.0 * kPi) * beams) % beams;
    range[static_cast<size_t>(k)] = r;
  }
  auto end_point = [&](int k, double r) {
    const double a = -kPi + 2.0 * kPi * k / beams + yaw;
    return Vec2(pos + r * Vec2(std::cos(a), std::sin(a)));
  };
  for (int k = 0; k < beams; ++k) {
    if (range[k] >= 0.0) grid.Hit(end_point(k, range[k]), scan_index);
  }
  for (int k = 0; k < beams; ++k) {
    const bool hit = range[k] >= 0.0;
    grid.Ray(pos, end_point(k, hit ? range[k] : max_range_m), !hit, scan_index);
  }
}

// Thresholds and crops the grid into `map` (occupancy, resolution, origin).
void ExportGrid(const LogOddsGrid& g, int border_cells, SlamMap& map) {
  // map_saver: occupied when p > occupied_thresh, free when p < free_thresh (p = 1 - 1/(1+e^l)).
  const double l_occ = std::log(0.65 / 0.35), l_free = std::log(0.196 / 0.804);
  int i0 = g.nx, i1 = -1, j0 = g.ny, j1 = -1;
  std::vector<uint8_t> v(g.l.size(), 205);
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const size_t c = static_cast<size_t>(j) * g.nx + i;
      if (g.l[c] > l_occ) {
        v[c] = 0;
      } else if (g.l[c] < l_free) {
        v[c] = 254;
      } else {
        continue;
      }
      i0 = std::min(i0, i);
      i1 = std::max(i1, i);
      j0 = std::min(j0, j);
      j1 = std::max(j1, j);
    }
  }
  SKETCHNAV_CHECK(i1 >= i0 && j1 >= j0);
  i0 = std::max(0, i0 - border_cells);
  j0 = std::max(0, j0 - border_cells);
  i1 = std::min(g.nx - 1, i1 + border_cells);
  j1 = std::min(g.ny - 1, j1 + border_cells);
  map.resolution_m = g.res;
  map.origin_m = g.origin + g.res * Vec2(i0, j0);
  GreyImage& img = map.occupancy;
  img.width = i1 - i0 + 1;
  img.height = j1 - j0 + 1;
  img.pixels.resize(static_cast<size_t>(img.width) * img.height);
  for (int row = 0; row < img.height; ++row) {
    const int j = j1 - row;
    for (int col = 0; col < img.width; ++col) {
      img.pixels[static_cast<size_t>(row) * img.width + col] =
          v[static_cast<size_t>(j) * g.nx + i0 + col];
    }
  }
}

// Ground-truth labels of the known pixels, the known area per space, and the truth rooms.
void LabelMap(double min_observed_area_m2, SlamMap& map) {
  const SynthBuilding& b = map.building;
  const GreyImage& img = map.occupancy;
  const double res = map.resolution_m;
  map.labels.width = img.width;
  map.labels.height = img.height;
  map.labels.pixels.assign(img.pixels.size(), 0);
  map.observed_area_m2.assign(b.spaces.size(), 0.0);
  for (size_t s = 0; s < b.spaces.size(); ++s) {
    const core::Box2 box = core::BoundingBox(b.spaces[s].outline);
    const int c0 =
        std::max(0, static_cast<int>(std::floor((box.min.x() - map.origin_m.x()) / res)));
    const int c1 = std::min(img.width - 1,
                            static_cast<int>(std::ceil((box.max.x() - map.origin_m.x()) / res)));
    const int r0 = std::max(
        0, img.height - 1 - static_cast<int>(std::ceil((box.max.y() - map.origin_m.y()) / res)));
    const int r1 =
        std::min(img.height - 1,
                 img.height - static_cast<int>(std::floor((box.min.y() - map.origin_m.y()) / res)));
    for (int row = r0; row <= r1; ++row) {
      for (int col = c0; col <= c1; ++col) {
        const size_t idx = static_cast<size_t>(row) * img.width + col;
        if (img.pixels[idx] == 205 || map.labels.pixels[idx] != 0) continue;
        const Vec2 c = map.origin_m + res * Vec2(col + 0.5, img.height - row - 0.5);
        if (!core::RingContains(b.spaces[s].outline, c)) continue;
        bool pillar = false;
        for (const SynthPillar& p : b.pillars) pillar = pillar || InPillar(p, c);
        if (pillar) continue;
        map.labels.pixels[idx] = static_cast<uint16_t>(s + 1);
        map.observed_area_m2[s] += res * res;
      }
    }
  }
  map.is_truth_room.assign(b.spaces.size(), false);
  for (size_t s = 0; s < b.spaces.size(); ++s) {
    map.is_truth_room[s] = map.observed_area_m2[s] >= min_observed_area_m2;
  }
  for (uint16_t& l : map.labels.pixels) {
    if (l != 0 && !map.is_truth_room[l - 1]) l = 0;
  }
}

core::Status Range(const char* field, double value, double lo, double hi) {
  if (value >= lo && value <= hi) return core::Status::Ok();
  return core::BadInput(core::FieldMessage(
      std::string("SlamSimOptions.") + field, value,
      "must be in [" + core::FormatNumber(lo) + ", " + core::FormatNumber(hi) + "]"));
}

}  // namespace

core::Status SlamSimOptions::Validate() const {
  const core::Status checks[] = {
      Range("scan_spacing_m", scan_spacing_m, 0.05, 5.0),
      Range("clearance_m", clearance_m, 0.1, 1.0),
      Range("skip_room_probability", skip_room_probability, 0.0, 1.0),
      Range("beams", beams, 36, 7200),
      Range("min_range_m", min_range_m, 0.0, 1.0),
      Range("max_range_m", max_range_m, min_range_m + 0.5, 100.0),
      Range("noise_sigma_m", noise_sigma_m, 0.0, 0.2),
      Range("outlier_fraction", outlier_fraction, 0.0, 0.2),
      Range("sensor_height_m", sensor_height_m, 0.01, 2.0),
      Range("drift_sigma_m", drift_sigma_m, 0.0, 0.5),
      Range("drift_sigma_rad", drift_sigma_rad, 0.0, 0.1),
      Range("drift_correlation_m", drift_correlation_m, 0.5, 1000.0),
      Range("people", people, 0, 100),
      Range("person_radius_m", person_radius_m, 0.1, 0.5),
      Range("person_step_m", person_step_m, 0.0, 2.0),
      added_window_spacing_m == 0.0
          ? core::Status::Ok()
          : Range("added_window_spacing_m", added_window_spacing_m, 1.5, 50.0),
      Range("added_window_width_m", added_window_width_m, 0.5, 3.0),
      Range("resolution_m", resolution_m, 0.01, 0.2),
      Range("hit_log_odds", hit_log_odds, 0.01, 10.0),
      Range("miss_log_odds", miss_log_odds, -10.0, -0.01),
      Range("clamp_min_log_odds", clamp_min_log_odds, -20.0, -0.01),
      Range("clamp_max_log_odds", clamp_max_log_odds, 0.01, 20.0),
      Range("border_cells", border_cells, 0, 1000),
      Range("min_observed_area_m2", min_observed_area_m2, 0.0, 1e6),
  };
  for (const core::Status& st : checks) {
    if (!st.ok()) return st;
  }
  return core::Status::Ok();
}

void AddOuterWindows(SynthBuilding& b, double spacing_m, double width_m) {
  SKETCHNAV_CHECK(spacing_m > 0.0 && width_m > 0.0);
  const core::Ring& ring = b.footprint;
  const double end_gap = 0.5 * b.wall_thickness_m + 0.5;
  for (size_t i = 0; i < ring.size(); ++i) {
    const Vec2 a = ring[i], e = ring[(i + 1) % ring.size()];
    const double len = (e - a).norm();
    const Vec2 dir = (e - a) / len;
    const double usable = len - 2.0 * end_gap;
    const int count = static_cast<int>(std::floor(usable / spacing_m));
    if (count < 1 || usable < width_m) continue;
    // Centres spread evenly over the usable length.
    for (int k = 0; k < count; ++k) {
      const double s = end_gap + (k + 0.5) * usable / count;
      const SynthWindow w{a + (s - 0.5 * width_m) * dir, a + (s + 0.5 * width_m) * dir};
      bool clash = false;
      for (const SynthDoor& d : b.doors) {
        clash = clash || core::PointSegmentDistance(0.5 * (w.p0 + w.p1), d.p0, d.p1) <
                             0.5 * (width_m + d.width_m) + 0.3;
      }
      for (const SynthWindow& o : b.windows) {
        clash = clash || core::PointSegmentDistance(0.5 * (w.p0 + w.p1), o.p0, o.p1) <
                             0.5 * (width_m + (o.p1 - o.p0).norm()) + 0.3;
      }
      if (!clash) b.windows.push_back(w);
    }
  }
}

core::Result<SlamMap> SimulateSlamMap(const SynthBuilding& building, const SlamSimOptions& o,
                                      uint64_t seed) {
  SKETCHNAV_RETURN_IF_ERROR(o.Validate());
  SlamMap map;
  map.building = building;
  SynthBuilding& b = map.building;
  if (o.added_window_spacing_m > 0.0) {
    AddOuterWindows(b, o.added_window_spacing_m, o.added_window_width_m);
  }
  // Independent streams: the tour, the people, the drift and the LiDAR's noise.
  core::Rng tour_rng(seed, 1), people_rng(seed, 2), drift_rng(seed, 3);

  PlanGrid plan = MakePlanGrid(b, o.clearance_m);
  const Tour tour = PlanTour(b, plan, o.skip_room_probability, tour_rng);
  if (tour.waypoints.empty()) {
    return core::BadInput("SimulateSlamMap: building \"" + b.name + "\": no free space " +
                          core::FormatNumber(o.clearance_m) + " m from walls to start a path in");
  }
  map.entered = tour.entered;
  map.path_m = SamplePath(plan, tour.waypoints, o.scan_spacing_m);

  sim::World world;
  world.walls = WallsWithOpenWindows(b);
  world.boxes = FurnitureBoxes(b, o.table_legs);
  sim::LidarOptions lidar;
  lidar.beams = o.beams;
  lidar.min_range_m = o.min_range_m;
  lidar.max_range_m = o.max_range_m;
  lidar.noise_sigma_m = o.noise_sigma_m;
  lidar.outlier_fraction = o.outlier_fraction;
  lidar.seed = core::Rng(seed, 4).NextU64();
  std::vector<Person> people = PlacePeople(b, o.people, o.person_radius_m, people_rng);

  LogOddsGrid grid;
  grid.res = o.resolution_m;
  grid.hit = static_cast<float>(o.hit_log_odds);
  grid.miss = static_cast<float>(o.miss_log_odds);
  grid.lo = static_cast<float>(o.clamp_min_log_odds);
  grid.hi = static_cast<float>(o.clamp_max_log_odds);
  const core::Box2 box = core::BoundingBox(b.footprint);
  const double pad = o.max_range_m + 1.0;
  grid.origin = Vec2(std::floor((box.min.x() - pad) / grid.res) * grid.res,
                     std::floor((box.min.y() - pad) / grid.res) * grid.res);
  grid.nx = static_cast<int>(std::ceil((box.max.x() + pad - grid.origin.x()) / grid.res));
  grid.ny = static_cast<int>(std::ceil((box.max.y() + pad - grid.origin.y()) / grid.res));
  grid.l.assign(static_cast<size_t>(grid.nx) * grid.ny, 0.0f);
  grid.stamp.assign(grid.l.size(), -1);

  // Ornstein-Uhlenbeck drift per scan: d' = rho d + sqrt(1 - rho^2) sigma N(0, 1), rho from the
  // path step over the correlation length, so its spread stays sigma whatever the path length.
  const double rho = std::exp(-o.scan_spacing_m / o.drift_correlation_m);
  const double kick = std::sqrt(1.0 - rho * rho);
  Vec2 drift = Vec2::Zero();
  double drift_yaw = 0.0;
  double yaw = 0.0;
  for (size_t k = 0; k < map.path_m.size(); ++k) {
    const Vec2 pos = map.path_m[k];
    if (k + 1 < map.path_m.size()) {
      const Vec2 d = map.path_m[k + 1] - pos;
      if (d.norm() > 1e-9) yaw = std::atan2(d.y(), d.x());
    }
    if (k > 0) {
      drift = rho * drift +
              kick * o.drift_sigma_m * Vec2(drift_rng.Normal(0.0, 1.0), drift_rng.Normal(0.0, 1.0));
      drift_yaw = rho * drift_yaw + kick * o.drift_sigma_rad * drift_rng.Normal(0.0, 1.0);
      WalkPeople(b, o.person_step_m, o.person_radius_m, people, people_rng);
    }
    map.max_drift_m = std::max(map.max_drift_m, drift.norm());
    world.cylinders.clear();
    for (const Person& p : people) world.cylinders.push_back({p.at, o.person_radius_m, 0.0, 1.7});
    SKETCHNAV_ASSIGN_OR_RETURN(sim::Lidar sensor, sim::Lidar::Create(world, lidar));
    core::Pose3 T_world_sensor;
    T_world_sensor.translation_m = Eigen::Vector3d(pos.x(), pos.y(), o.sensor_height_m);
    T_world_sensor.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    const sim::Scan scan = sensor.Cast(T_world_sensor, k);
    InsertScan(scan, o.beams, o.max_range_m, pos + drift, yaw + drift_yaw, static_cast<int>(k),
               grid);
  }
  ExportGrid(grid, o.border_cells, map);
  LabelMap(o.min_observed_area_m2, map);
  return map;
}

}  // namespace sketchnav::sketch
