#include "sketchnav/graph/io.hpp"

#include <cmath>
#include <limits>

#include "sketchnav/core/file_io.hpp"

namespace sketchnav::graph {

using core::BadInput;
using core::Json;
using core::JsonObject;
using core::Result;
using core::Status;

double RoundMetres(double v) {
  const double r = std::round(v * 1e6) / 1e6;
  return r == 0.0 ? 0.0 : r;  // no "-0.0" in files
}

double RoundRadians(double v) {
  const double r = std::round(v * 1e9) / 1e9;
  return r == 0.0 ? 0.0 : r;
}

namespace {

Json PointOut(const Vec2& p) { return Json::array({RoundMetres(p.x()), RoundMetres(p.y())}); }

Json RingOut(const core::Ring& ring) {
  Json j = Json::array();
  for (const Vec2& p : ring) j.push_back(PointOut(p));
  return j;
}

Json FrameOut(const SourceFrame& f) {
  Json j = Json::object();
  j["file"] = f.file;
  j["sha256"] = f.sha256;
  j["kind"] = f.kind;
  j["resolution_m"] = RoundMetres(f.resolution_m);
  j["width_px"] = f.width_px;
  j["height_px"] = f.height_px;
  j["origin"] = Json{{"x_m", RoundMetres(f.origin.x_m)},
                     {"y_m", RoundMetres(f.origin.y_m)},
                     {"yaw_rad", RoundRadians(f.origin.yaw_rad)}};
  // A scale (m per drawing unit; 1e-3 for millimetres, 2.54e-2 for inches): keep 1e-9.
  j["unit_scale_m"] = RoundRadians(f.unit_scale_m);
  return j;
}

std::string Idx(const std::string& array, size_t i) {
  return array + "[" + std::to_string(i) + "]";
}

// Reads an array-valued required (or optional, when `optional`) field; nullptr if absent.
Result<const Json*> ArrayField(JsonObject& o, const std::string& key, bool optional) {
  const Json* j = o.Find(key);
  if (j == nullptr) {
    if (optional) return static_cast<const Json*>(nullptr);
    return BadInput(o.PathOf(key) + ": missing");
  }
  if (!j->is_array()) return BadInput(o.PathOf(key) + ": expected an array");
  return j;
}

Result<int> IntField(JsonObject& o, const std::string& key) {
  SKETCHNAV_ASSIGN_OR_RETURN(int64_t v, o.Integer(key));
  if (v < 0 || v > std::numeric_limits<int>::max()) {
    return BadInput(o.PathOf(key) + ": " + std::to_string(v) + " is out of range [0, " +
                    std::to_string(std::numeric_limits<int>::max()) + "]");
  }
  return static_cast<int>(v);
}

Result<SourceFrame> FrameIn(const Json& j, const std::string& path) {
  SKETCHNAV_ASSIGN_OR_RETURN(JsonObject o, JsonObject::Make(j, path));
  SourceFrame f;
  SKETCHNAV_ASSIGN_OR_RETURN(f.file, o.String("file"));
  SKETCHNAV_ASSIGN_OR_RETURN(f.sha256, o.String("sha256"));
  SKETCHNAV_ASSIGN_OR_RETURN(f.kind, o.String("kind"));
  if (f.kind != "raster" && f.kind != "dxf") {
    return BadInput(o.PathOf("kind") + ": \"" + f.kind + "\" is not one of raster, dxf");
  }
  SKETCHNAV_ASSIGN_OR_RETURN(f.resolution_m, o.Number("resolution_m"));
  SKETCHNAV_ASSIGN_OR_RETURN(f.width_px, IntField(o, "width_px"));
  SKETCHNAV_ASSIGN_OR_RETURN(f.height_px, IntField(o, "height_px"));
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* origin, o.Get("origin"));
  SKETCHNAV_ASSIGN_OR_RETURN(JsonObject oo, JsonObject::Make(*origin, o.PathOf("origin")));
  SKETCHNAV_ASSIGN_OR_RETURN(f.origin.x_m, oo.Number("x_m"));
  SKETCHNAV_ASSIGN_OR_RETURN(f.origin.y_m, oo.Number("y_m"));
  SKETCHNAV_ASSIGN_OR_RETURN(f.origin.yaw_rad, oo.Number("yaw_rad"));
  SKETCHNAV_RETURN_IF_ERROR(oo.Finish());
  SKETCHNAV_ASSIGN_OR_RETURN(f.unit_scale_m, o.Number("unit_scale_m"));
  SKETCHNAV_RETURN_IF_ERROR(o.Finish());
  return f;
}

Result<Floor> FloorIn(const Json& j, const std::string& path) {
  SKETCHNAV_ASSIGN_OR_RETURN(JsonObject o, JsonObject::Make(j, path));
  Floor f;
  SKETCHNAV_ASSIGN_OR_RETURN(f.id, o.String("id"));
  SKETCHNAV_ASSIGN_OR_RETURN(f.name, o.String("name", f.id));
  SKETCHNAV_ASSIGN_OR_RETURN(f.elevation_m, o.Number("elevation_m"));
  SKETCHNAV_ASSIGN_OR_RETURN(f.ceiling_m, o.Number("ceiling_m"));
  SKETCHNAV_ASSIGN_OR_RETURN(f.flight_height_m, o.Number("flight_height_m"));
  if (const Json* frame = o.Find("frame")) {
    SKETCHNAV_ASSIGN_OR_RETURN(f.frame, FrameIn(*frame, o.PathOf("frame")));
  }
  SKETCHNAV_RETURN_IF_ERROR(o.Finish());
  return f;
}

Result<Region> RegionIn(const Json& j, const std::string& path) {
  SKETCHNAV_ASSIGN_OR_RETURN(JsonObject o, JsonObject::Make(j, path));
  Region r;
  SKETCHNAV_ASSIGN_OR_RETURN(r.id, o.String("id"));
  SKETCHNAV_ASSIGN_OR_RETURN(r.name, o.String("name", r.id));
  SKETCHNAV_ASSIGN_OR_RETURN(std::string kind, o.String("kind"));
  const std::optional<RegionKind> k = ParseRegionKind(kind);
  if (!k) {
    return BadInput(o.PathOf("kind") + ": \"" + kind +
                    "\" is not one of room, corridor, hall, stairwell, elevator, outdoor, other");
  }
  r.kind = *k;
  SKETCHNAV_ASSIGN_OR_RETURN(r.floor, o.String("floor"));
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* poly, o.Get("polygon"));
  SKETCHNAV_ASSIGN_OR_RETURN(JsonObject po, JsonObject::Make(*poly, o.PathOf("polygon")));
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* outer, po.Get("outer"));
  SKETCHNAV_ASSIGN_OR_RETURN(r.polygon.outer, core::JsonPoints(*outer, po.PathOf("outer")));
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* holes, ArrayField(po, "holes", true));
  if (holes != nullptr) {
    for (size_t i = 0; i < holes->size(); ++i) {
      SKETCHNAV_ASSIGN_OR_RETURN(core::Ring h,
                                 core::JsonPoints((*holes)[i], Idx(po.PathOf("holes"), i)));
      r.polygon.holes.push_back(std::move(h));
    }
  }
  SKETCHNAV_RETURN_IF_ERROR(po.Finish());
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* tp, o.Get("task_point"));
  SKETCHNAV_ASSIGN_OR_RETURN(r.task_point, core::JsonPoint(*tp, o.PathOf("task_point")));
  if (o.Has("area_m2")) {
    SKETCHNAV_ASSIGN_OR_RETURN(r.area_m2, o.Number("area_m2"));
  } else {
    r.area_m2 = core::Area(r.polygon);
  }
  SKETCHNAV_RETURN_IF_ERROR(o.Finish());
  return r;
}

Result<Portal> PortalIn(const Json& j, const std::string& path) {
  SKETCHNAV_ASSIGN_OR_RETURN(JsonObject o, JsonObject::Make(j, path));
  Portal p;
  SKETCHNAV_ASSIGN_OR_RETURN(p.id, o.String("id"));
  SKETCHNAV_ASSIGN_OR_RETURN(std::string kind, o.String("kind"));
  const std::optional<PortalKind> k = ParsePortalKind(kind);
  if (!k) {
    return BadInput(o.PathOf("kind") + ": \"" + kind +
                    "\" is not one of door, opening, stair, elevator, shaft");
  }
  p.kind = *k;
  SKETCHNAV_ASSIGN_OR_RETURN(p.a, o.String("a"));
  SKETCHNAV_ASSIGN_OR_RETURN(p.b, o.String("b"));
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* p0, o.Get("p0"));
  SKETCHNAV_ASSIGN_OR_RETURN(p.p0, core::JsonPoint(*p0, o.PathOf("p0")));
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* p1, o.Get("p1"));
  SKETCHNAV_ASSIGN_OR_RETURN(p.p1, core::JsonPoint(*p1, o.PathOf("p1")));
  SKETCHNAV_ASSIGN_OR_RETURN(p.width_m, o.Number("width_m"));
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* floors, ArrayField(o, "floors", true));
  if (floors != nullptr) {
    for (size_t i = 0; i < floors->size(); ++i) {
      if (!(*floors)[i].is_string()) {
        return BadInput(Idx(o.PathOf("floors"), i) + ": expected a string");
      }
      p.floors.push_back((*floors)[i].get<std::string>());
    }
  }
  SKETCHNAV_RETURN_IF_ERROR(o.Finish());
  return p;
}

Result<Wall> WallIn(const Json& j, const std::string& path) {
  SKETCHNAV_ASSIGN_OR_RETURN(JsonObject o, JsonObject::Make(j, path));
  Wall w;
  SKETCHNAV_ASSIGN_OR_RETURN(w.floor, o.String("floor"));
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* pts, o.Get("points"));
  SKETCHNAV_ASSIGN_OR_RETURN(w.points, core::JsonPoints(*pts, o.PathOf("points")));
  SKETCHNAV_RETURN_IF_ERROR(o.Finish());
  return w;
}

Result<RegionGraph> GraphIn(const Json& json) {
  SKETCHNAV_ASSIGN_OR_RETURN(JsonObject o, JsonObject::Make(json, ""));
  SKETCHNAV_ASSIGN_OR_RETURN(std::string format, o.String("format"));
  if (format != kGraphFormat) {
    return BadInput("format: \"" + format + "\" is not \"" + kGraphFormat + "\"");
  }
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* version, o.Get("version"));
  if (!version->is_number_integer() || version->get<int64_t>() != kGraphVersion) {
    return BadInput("version: " + version->dump() + " is not supported (this build reads " +
                    std::to_string(kGraphVersion) + ")");
  }
  RegionGraph g;
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* floors, ArrayField(o, "floors", false));
  for (size_t i = 0; i < floors->size(); ++i) {
    SKETCHNAV_ASSIGN_OR_RETURN(Floor f, FloorIn((*floors)[i], Idx("floors", i)));
    g.floors.push_back(std::move(f));
  }
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* regions, ArrayField(o, "regions", false));
  for (size_t i = 0; i < regions->size(); ++i) {
    SKETCHNAV_ASSIGN_OR_RETURN(Region r, RegionIn((*regions)[i], Idx("regions", i)));
    g.regions.push_back(std::move(r));
  }
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* portals, ArrayField(o, "portals", false));
  for (size_t i = 0; i < portals->size(); ++i) {
    SKETCHNAV_ASSIGN_OR_RETURN(Portal p, PortalIn((*portals)[i], Idx("portals", i)));
    g.portals.push_back(std::move(p));
  }
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* walls, ArrayField(o, "walls", true));
  if (walls != nullptr) {
    for (size_t i = 0; i < walls->size(); ++i) {
      SKETCHNAV_ASSIGN_OR_RETURN(Wall w, WallIn((*walls)[i], Idx("walls", i)));
      g.walls.push_back(std::move(w));
    }
  }
  SKETCHNAV_RETURN_IF_ERROR(o.Finish());
  // Default portal floors: the floors of the regions it joins (after all regions are known).
  for (Portal& p : g.portals) {
    if (!p.floors.empty()) continue;
    const Region* a = g.FindRegion(p.a);
    const Region* b = g.FindRegion(p.b);
    if (a != nullptr) p.floors.push_back(a->floor);
    if (b != nullptr && (a == nullptr || b->floor != a->floor)) p.floors.push_back(b->floor);
  }
  return g;
}

}  // namespace

Json GraphToJson(const RegionGraph& graph) {
  Json j = Json::object();
  j["format"] = kGraphFormat;
  j["version"] = kGraphVersion;
  Json floors = Json::array();
  for (const Floor& f : graph.floors) {
    Json jf = Json::object();
    jf["id"] = f.id;
    jf["name"] = f.name;
    jf["elevation_m"] = RoundMetres(f.elevation_m);
    jf["ceiling_m"] = RoundMetres(f.ceiling_m);
    jf["flight_height_m"] = RoundMetres(f.flight_height_m);
    jf["frame"] = FrameOut(f.frame);
    floors.push_back(std::move(jf));
  }
  j["floors"] = std::move(floors);
  Json regions = Json::array();
  for (const Region& r : graph.regions) {
    Json jr = Json::object();
    jr["id"] = r.id;
    jr["name"] = r.name;
    jr["kind"] = ToString(r.kind);
    jr["floor"] = r.floor;
    Json holes = Json::array();
    for (const core::Ring& h : r.polygon.holes) holes.push_back(RingOut(h));
    jr["polygon"] = Json{{"outer", RingOut(r.polygon.outer)}, {"holes", std::move(holes)}};
    jr["task_point"] = PointOut(r.task_point);
    jr["area_m2"] = RoundMetres(r.area_m2);
    regions.push_back(std::move(jr));
  }
  j["regions"] = std::move(regions);
  Json portals = Json::array();
  for (const Portal& p : graph.portals) {
    Json jp = Json::object();
    jp["id"] = p.id;
    jp["kind"] = ToString(p.kind);
    jp["a"] = p.a;
    jp["b"] = p.b;
    jp["p0"] = PointOut(p.p0);
    jp["p1"] = PointOut(p.p1);
    jp["width_m"] = RoundMetres(p.width_m);
    jp["floors"] = p.floors;
    portals.push_back(std::move(jp));
  }
  j["portals"] = std::move(portals);
  Json walls = Json::array();
  for (const Wall& w : graph.walls) {
    walls.push_back(Json{{"floor", w.floor}, {"points", RingOut(w.points)}});
  }
  j["walls"] = std::move(walls);
  return j;
}

Result<RegionGraph> GraphFromJson(const Json& json, const std::string& source) {
  Result<RegionGraph> g = GraphIn(json);
  if (!g.ok() && !source.empty()) return g.status().WithFile(source);
  return g;
}

Result<RegionGraph> ReadGraphFile(const std::string& path) {
  SKETCHNAV_ASSIGN_OR_RETURN(std::string text, core::ReadFile(path, kMaxGraphFileBytes));
  SKETCHNAV_ASSIGN_OR_RETURN(Json j, core::ParseJson(text, path));
  return GraphFromJson(j, path);
}

std::string WriteGraphJson(const RegionGraph& graph) { return core::DumpJson(GraphToJson(graph)); }

}  // namespace sketchnav::graph
