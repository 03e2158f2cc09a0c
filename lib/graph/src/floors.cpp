#include "sketchnav/graph/floors.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "graph_util.hpp"
#include "sketchnav/core/json_util.hpp"
#include "sketchnav/graph/naming.hpp"

namespace sketchnav::graph {

using core::BadInput;
using core::Result;
using core::Status;
using core::YamlMap;
using internal::Num;
using internal::Pt;

namespace {

constexpr double kOnBoundaryM = 1e-9;

std::string Idx(const std::string& path, size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

Result<YAML::Node> Sequence(YamlMap& m, const std::string& key, bool required) {
  YAML::Node n = m.Find(key);
  if (!n) {
    if (required) return BadInput(m.PathOf(key) + ": missing");
    return YAML::Node(YAML::NodeType::Sequence);
  }
  if (!n.IsSequence()) return BadInput(m.PathOf(key) + ": expected a list");
  return n;
}

Result<Vec2> YamlPoint(const YAML::Node& n, const std::string& path) {
  SKETCHNAV_ASSIGN_OR_RETURN(std::vector<double> v, core::YamlNumbers(n, path));
  if (v.size() != 2) return BadInput(path + ": expected [x, y] (2 numbers), got " +
                                     std::to_string(v.size()));
  return Vec2(v[0], v[1]);
}

Result<RegionOverride> OverrideIn(const YAML::Node& n, const std::string& path) {
  SKETCHNAV_ASSIGN_OR_RETURN(YamlMap m, YamlMap::Make(n, path));
  RegionOverride o;
  SKETCHNAV_ASSIGN_OR_RETURN(YAML::Node at, m.Get("at"));
  SKETCHNAV_ASSIGN_OR_RETURN(o.at, YamlPoint(at, m.PathOf("at")));
  if (m.Has("kind")) {
    SKETCHNAV_ASSIGN_OR_RETURN(std::string kind, m.String("kind"));
    o.kind = ParseRegionKind(kind);
    if (!o.kind) {
      return BadInput(m.PathOf("kind") + ": \"" + kind +
                      "\" is not one of room, corridor, hall, stairwell, elevator, outdoor, other");
    }
  }
  if (m.Has("name")) {
    SKETCHNAV_ASSIGN_OR_RETURN(std::string name, m.String("name"));
    o.name = name;
  }
  if (!o.kind && !o.name) return BadInput(path + ": gives neither kind nor name");
  SKETCHNAV_RETURN_IF_ERROR(m.Finish());
  return o;
}

Result<FloorSpec> FloorIn(const YAML::Node& n, const std::string& path) {
  SKETCHNAV_ASSIGN_OR_RETURN(YamlMap m, YamlMap::Make(n, path));
  FloorSpec f;
  SKETCHNAV_ASSIGN_OR_RETURN(f.id, m.String("id"));
  if (f.id.empty()) return BadInput(m.PathOf("id") + ": must not be empty");
  SKETCHNAV_ASSIGN_OR_RETURN(f.name, m.String("name", f.id));
  SKETCHNAV_ASSIGN_OR_RETURN(f.plan, m.String("plan", ""));
  SKETCHNAV_ASSIGN_OR_RETURN(f.elevation_m, m.Number("elevation"));
  SKETCHNAV_ASSIGN_OR_RETURN(f.ceiling_m, m.Number("ceiling", f.ceiling_m));
  if (f.ceiling_m <= 0.0) return BadInput(m.PathOf("ceiling") + ": " + Num(f.ceiling_m) +
                                          " must be > 0");
  SKETCHNAV_ASSIGN_OR_RETURN(f.flight_height_m, m.Number("flight_height", f.flight_height_m));
  if (f.flight_height_m <= 0.0 || f.flight_height_m >= f.ceiling_m) {
    return BadInput(m.PathOf("flight_height") + ": " + Num(f.flight_height_m) +
                    " must be > 0 and < ceiling (" + Num(f.ceiling_m) + ")");
  }
  if (m.Has("offset")) {
    SKETCHNAV_ASSIGN_OR_RETURN(YAML::Node off, m.Get("offset"));
    SKETCHNAV_ASSIGN_OR_RETURN(std::vector<double> v, core::YamlNumbers(off, m.PathOf("offset")));
    if (v.size() != 3) {
      return BadInput(m.PathOf("offset") + ": expected [x_m, y_m, yaw_deg] (3 numbers), got " +
                      std::to_string(v.size()));
    }
    f.offset = {v[0], v[1], core::WrapAngle(v[2] * M_PI / 180.0)};
  }
  SKETCHNAV_ASSIGN_OR_RETURN(YAML::Node regions, Sequence(m, "regions", false));
  for (size_t i = 0; i < regions.size(); ++i) {
    SKETCHNAV_ASSIGN_OR_RETURN(RegionOverride o, OverrideIn(regions[i], Idx(m.PathOf("regions"), i)));
    f.regions.push_back(std::move(o));
  }
  SKETCHNAV_RETURN_IF_ERROR(m.Finish());
  return f;
}

Result<ConnectionEnd> EndIn(const YAML::Node& n, const std::string& path,
                            const std::set<std::string>& floor_ids) {
  SKETCHNAV_ASSIGN_OR_RETURN(YamlMap m, YamlMap::Make(n, path));
  ConnectionEnd e;
  SKETCHNAV_ASSIGN_OR_RETURN(e.floor, m.String("floor"));
  if (floor_ids.count(e.floor) == 0) {
    return BadInput(m.PathOf("floor") + ": \"" + e.floor + "\" is not a floor id of floors (" +
                    internal::JoinIds({floor_ids.begin(), floor_ids.end()}) + ")");
  }
  SKETCHNAV_ASSIGN_OR_RETURN(YAML::Node at, m.Get("at"));
  SKETCHNAV_ASSIGN_OR_RETURN(e.at, YamlPoint(at, m.PathOf("at")));
  SKETCHNAV_RETURN_IF_ERROR(m.Finish());
  return e;
}

Result<Connection> ConnectionIn(const YAML::Node& n, const std::string& path,
                                const std::set<std::string>& floor_ids) {
  SKETCHNAV_ASSIGN_OR_RETURN(YamlMap m, YamlMap::Make(n, path));
  Connection c;
  SKETCHNAV_ASSIGN_OR_RETURN(std::string kind, m.String("kind"));
  const std::optional<PortalKind> k = ParsePortalKind(kind);
  if (!k || !IsVertical(*k)) {
    return BadInput(m.PathOf("kind") + ": \"" + kind + "\" is not one of stair, elevator, shaft");
  }
  c.kind = *k;
  SKETCHNAV_ASSIGN_OR_RETURN(YAML::Node from, m.Get("from"));
  SKETCHNAV_ASSIGN_OR_RETURN(c.from, EndIn(from, m.PathOf("from"), floor_ids));
  SKETCHNAV_ASSIGN_OR_RETURN(YAML::Node to, m.Get("to"));
  SKETCHNAV_ASSIGN_OR_RETURN(c.to, EndIn(to, m.PathOf("to"), floor_ids));
  if (c.from.floor == c.to.floor) {
    return BadInput(path + ": from.floor and to.floor are both \"" + c.from.floor +
                    "\"; a vertical connection joins two floors");
  }
  SKETCHNAV_ASSIGN_OR_RETURN(c.width_m, m.Number("width", c.width_m));
  if (c.width_m <= 0.0) return BadInput(m.PathOf("width") + ": " + Num(c.width_m) +
                                        " must be > 0");
  SKETCHNAV_RETURN_IF_ERROR(m.Finish());
  return c;
}

Result<FloorsConfig> ConfigIn(const YAML::Node& root) {
  SKETCHNAV_ASSIGN_OR_RETURN(YamlMap m, YamlMap::Make(root, ""));
  FloorsConfig cfg;
  SKETCHNAV_ASSIGN_OR_RETURN(YAML::Node floors, Sequence(m, "floors", true));
  if (floors.size() == 0) return BadInput("floors: must list at least one floor");
  std::map<std::string, size_t> ids;
  for (size_t i = 0; i < floors.size(); ++i) {
    SKETCHNAV_ASSIGN_OR_RETURN(FloorSpec f, FloorIn(floors[i], Idx("floors", i)));
    if (!ids.emplace(f.id, i).second) {
      return BadInput(Idx("floors", i) + ".id: \"" + f.id + "\" is used twice (also floors[" +
                      std::to_string(ids[f.id]) + "].id)");
    }
    cfg.floors.push_back(std::move(f));
  }
  std::set<std::string> floor_ids;
  for (const auto& [id, i] : ids) floor_ids.insert(id);
  SKETCHNAV_ASSIGN_OR_RETURN(YAML::Node conns, Sequence(m, "connections", false));
  for (size_t i = 0; i < conns.size(); ++i) {
    SKETCHNAV_ASSIGN_OR_RETURN(Connection c, ConnectionIn(conns[i], Idx("connections", i), floor_ids));
    cfg.connections.push_back(std::move(c));
  }
  SKETCHNAV_RETURN_IF_ERROR(m.Finish());
  return cfg;
}

std::string Basename(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

void TransformRing(core::Ring& ring, const core::Pose2& T) {
  for (Vec2& p : ring) p = T * p;
}

// Index of the lowest region of `floor` containing `p`, or -1.
int RegionContaining(const RegionGraph& g, const std::string& floor, const Vec2& p) {
  for (size_t i = 0; i < g.regions.size(); ++i) {
    const Region& r = g.regions[i];
    if (r.floor == floor && internal::InsideOrOn(r.polygon, p, kOnBoundaryM)) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

// Vertices of each ring inside the other, and edge-edge intersection points: their bounding box
// is the bounding box of the rings' intersection (holes ignored).
core::Box2 OverlapBox(const core::Ring& a, const core::Ring& b) {
  core::Box2 box;
  for (const Vec2& p : a) {
    if (core::RingContains(b, p) || core::RingBoundaryDistance(b, p) <= kOnBoundaryM) box.Extend(p);
  }
  for (const Vec2& p : b) {
    if (core::RingContains(a, p) || core::RingBoundaryDistance(a, p) <= kOnBoundaryM) box.Extend(p);
  }
  for (size_t i = 0; i < a.size(); ++i) {
    const Vec2& a0 = a[i];
    const Vec2& a1 = a[(i + 1) % a.size()];
    for (size_t j = 0; j < b.size(); ++j) {
      const Vec2& b0 = b[j];
      const Vec2& b1 = b[(j + 1) % b.size()];
      if (!core::SegmentsCrossProperly(a0, a1, b0, b1)) continue;
      const Vec2 r = a1 - a0, s = b1 - b0;
      const double denom = r.x() * s.y() - r.y() * s.x();
      const double t = ((b0 - a0).x() * s.y() - (b0 - a0).y() * s.x()) / denom;
      box.Extend(a0 + t * r);
    }
  }
  return box;
}

std::string Where(const FloorsConfig& cfg) {
  return cfg.source.empty() ? "floors.yaml" : cfg.source;
}

}  // namespace

Result<FloorsConfig> LoadFloorsYaml(const std::string& path) {
  SKETCHNAV_ASSIGN_OR_RETURN(YAML::Node root, core::LoadYamlFile(path));
  Result<FloorsConfig> cfg = ConfigIn(root);
  if (!cfg.ok()) return cfg.status().WithFile(path);
  cfg->source = path;
  return cfg;
}

Result<RegionGraph> MergeFloors(std::vector<RegionGraph> per_floor, const FloorsConfig& config) {
  const std::string where = Where(config);
  if (per_floor.size() != config.floors.size()) {
    return BadInput(where + " lists " + std::to_string(config.floors.size()) +
                    " floor(s) but " + std::to_string(per_floor.size()) +
                    " plan(s) were given; give one floors entry per plan, in the same order");
  }
  RegionGraph merged;
  for (size_t i = 0; i < per_floor.size(); ++i) {
    RegionGraph& g = per_floor[i];
    const FloorSpec& spec = config.floors[i];
    const std::string input = "plan " + std::to_string(i + 1) +
                              (!g.floors.empty() && !g.floors[0].frame.file.empty()
                                   ? " (" + g.floors[0].frame.file + ")"
                                   : std::string());
    if (g.floors.size() != 1) {
      return BadInput(input + ": has " + std::to_string(g.floors.size()) +
                      " floors; each plan must have exactly 1");
    }
    Floor floor = g.floors[0];
    if (!spec.plan.empty() && spec.plan != Basename(floor.frame.file)) {
      return BadInput(where + ": floors[" + std::to_string(i) + "].plan = \"" + spec.plan +
                      "\" but plan " + std::to_string(i + 1) + " is \"" +
                      Basename(floor.frame.file) + "\"");
    }
    const std::string old_id = floor.id;
    const core::Pose2& T = spec.offset;
    floor.id = spec.id;
    floor.name = spec.name;
    floor.elevation_m = spec.elevation_m;
    floor.ceiling_m = spec.ceiling_m;
    floor.flight_height_m = spec.flight_height_m;
    floor.frame.origin = T * floor.frame.origin;
    merged.floors.push_back(floor);
    // Temporary ids unique across floors; AssignStableIds renames everything below.
    const std::string prefix = spec.id + "/";
    const size_t first_region = merged.regions.size();
    for (Region& r : g.regions) {
      if (r.name == r.id) r.name = prefix + r.id;
      r.id = prefix + r.id;
      r.floor = spec.id;
      TransformRing(r.polygon.outer, T);
      for (core::Ring& h : r.polygon.holes) TransformRing(h, T);
      r.task_point = T * r.task_point;
      merged.regions.push_back(std::move(r));
    }
    for (Portal& p : g.portals) {
      p.id = prefix + p.id;
      p.a = prefix + p.a;
      p.b = prefix + p.b;
      p.p0 = T * p.p0;
      p.p1 = T * p.p1;
      for (std::string& f : p.floors) {
        if (f == old_id) f = spec.id;
      }
      merged.portals.push_back(std::move(p));
    }
    for (Wall& w : g.walls) {
      w.floor = spec.id;
      for (Vec2& p : w.points) p = T * p;
      merged.walls.push_back(std::move(w));
    }
    for (size_t k = 0; k < spec.regions.size(); ++k) {
      const RegionOverride& o = spec.regions[k];
      int hit = -1;
      for (size_t r = first_region; r < merged.regions.size() && hit < 0; ++r) {
        if (internal::InsideOrOn(merged.regions[r].polygon, o.at, kOnBoundaryM)) {
          hit = static_cast<int>(r);
        }
      }
      if (hit < 0) {
        return BadInput(where + ": floors[" + std::to_string(i) + "].regions[" +
                        std::to_string(k) + "].at = " + Pt(o.at) + ": no region of floor " +
                        spec.id + " contains this point");
      }
      Region& r = merged.regions[static_cast<size_t>(hit)];
      if (o.kind) r.kind = *o.kind;
      if (o.name) r.name = *o.name;
    }
  }

  AssignStableIds(merged);

  // Vertical portals, collected as (lower region index, upper region index) -> portal.
  std::map<std::pair<int, int>, Portal> vertical;
  for (size_t k = 0; k < config.connections.size(); ++k) {
    const Connection& c = config.connections[k];
    int ends[2];
    const ConnectionEnd* e[2] = {&c.from, &c.to};
    for (int s = 0; s < 2; ++s) {
      ends[s] = RegionContaining(merged, e[s]->floor, e[s]->at);
      if (ends[s] < 0) {
        return BadInput(where + ": connections[" + std::to_string(k) + "]." +
                        (s == 0 ? "from" : "to") + ".at = " + Pt(e[s]->at) +
                        ": no region of floor " + e[s]->floor + " contains this point");
      }
    }
    Portal p;
    p.kind = c.kind;
    p.a = merged.regions[static_cast<size_t>(std::min(ends[0], ends[1]))].id;
    p.b = merged.regions[static_cast<size_t>(std::max(ends[0], ends[1]))].id;
    const Vec2 mid = 0.5 * (c.from.at + c.to.at);
    p.p0 = mid - Vec2(0.5 * c.width_m, 0.0);
    p.p1 = mid + Vec2(0.5 * c.width_m, 0.0);
    p.width_m = c.width_m;
    p.floors = {merged.regions[static_cast<size_t>(std::min(ends[0], ends[1]))].floor,
                merged.regions[static_cast<size_t>(std::max(ends[0], ends[1]))].floor};
    vertical[{std::min(ends[0], ends[1]), std::max(ends[0], ends[1])}] = p;
  }
  std::vector<size_t> order(merged.floors.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&merged](size_t x, size_t y) {
    return merged.floors[x].elevation_m < merged.floors[y].elevation_m;
  });
  for (size_t k = 0; k + 1 < order.size(); ++k) {
    const std::string& lower = merged.floors[order[k]].id;
    const std::string& upper = merged.floors[order[k + 1]].id;
    for (size_t i = 0; i < merged.regions.size(); ++i) {
      const Region& ri = merged.regions[i];
      if (ri.floor != lower) continue;
      if (ri.kind != RegionKind::kStairwell && ri.kind != RegionKind::kElevator) continue;
      for (size_t j = 0; j < merged.regions.size(); ++j) {
        const Region& rj = merged.regions[j];
        if (rj.floor != upper || rj.kind != ri.kind) continue;
        if (!core::BoundingBox(ri.polygon.outer).Intersects(core::BoundingBox(rj.polygon.outer))) {
          continue;
        }
        const core::Box2 box = OverlapBox(ri.polygon.outer, rj.polygon.outer);
        if (box.Empty()) continue;
        const Vec2 ext = box.max - box.min;
        const double narrow = std::min(ext.x(), ext.y());
        if (narrow < kMinVerticalOverlapM) continue;
        const std::pair<int, int> key{static_cast<int>(std::min(i, j)),
                                      static_cast<int>(std::max(i, j))};
        if (vertical.count(key) != 0) continue;  // an explicit connection takes precedence
        Portal p;
        p.kind = ri.kind == RegionKind::kStairwell ? PortalKind::kStair : PortalKind::kElevator;
        const Region& first = merged.regions[static_cast<size_t>(key.first)];
        const Region& second = merged.regions[static_cast<size_t>(key.second)];
        p.a = first.id;
        p.b = second.id;
        const Vec2 c = 0.5 * (box.min + box.max);
        if (ext.x() >= ext.y()) {
          p.p0 = {box.min.x(), c.y()};
          p.p1 = {box.max.x(), c.y()};
        } else {
          p.p0 = {c.x(), box.min.y()};
          p.p1 = {c.x(), box.max.y()};
        }
        p.width_m = narrow;
        p.floors = {first.floor, second.floor};
        vertical[key] = p;
      }
    }
  }
  std::vector<std::pair<std::tuple<int, int, double, double>, Portal>> sorted;
  for (auto& [key, p] : vertical) {
    const Vec2 m = p.Midpoint();
    sorted.push_back({{key.first, key.second, m.x(), m.y()}, p});
  }
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  for (size_t k = 0; k < sorted.size(); ++k) {
    Portal p = sorted[k].second;
    p.id = "s" + std::to_string(k + 1);
    merged.portals.push_back(std::move(p));
  }
  return merged;
}

}  // namespace sketchnav::graph
