#include "sketchnav/graph/export.hpp"

#include <sstream>

#include "graph_util.hpp"
#include "sketchnav/core/json_util.hpp"
#include "sketchnav/graph/io.hpp"

namespace sketchnav::graph {

using core::Json;

namespace {

Json PointOut(const Vec2& p) { return Json::array({RoundMetres(p.x()), RoundMetres(p.y())}); }

Json ClosedRing(const core::Ring& ring) {
  Json j = Json::array();
  for (const Vec2& p : ring) j.push_back(PointOut(p));
  if (!ring.empty()) j.push_back(PointOut(ring.front()));
  return j;
}

// A DOT double-quoted string body: escapes quotes and backslashes (but keeps "\n" line breaks
// that the caller writes on purpose, so it is applied to ids and names only).
std::string DotEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out;
}

}  // namespace

std::string GraphToGeoJson(const RegionGraph& graph) {
  Json features = Json::array();
  for (const Region& r : graph.regions) {
    Json rings = Json::array();
    rings.push_back(ClosedRing(r.polygon.outer));
    for (const core::Ring& h : r.polygon.holes) rings.push_back(ClosedRing(h));
    Json f = Json::object();
    f["type"] = "Feature";
    f["id"] = r.id;
    f["geometry"] = Json{{"type", "Polygon"}, {"coordinates", std::move(rings)}};
    f["properties"] = Json{{"id", r.id},
                           {"name", r.name},
                           {"kind", ToString(r.kind)},
                           {"floor", r.floor},
                           {"area_m2", RoundMetres(r.area_m2)}};
    features.push_back(std::move(f));
  }
  for (const Portal& p : graph.portals) {
    Json f = Json::object();
    f["type"] = "Feature";
    f["id"] = p.id;
    f["geometry"] =
        Json{{"type", "LineString"}, {"coordinates", Json::array({PointOut(p.p0), PointOut(p.p1)})}};
    f["properties"] = Json{{"id", p.id},
                           {"kind", ToString(p.kind)},
                           {"width_m", RoundMetres(p.width_m)},
                           {"a", p.a},
                           {"b", p.b}};
    features.push_back(std::move(f));
  }
  Json doc = Json::object();
  doc["type"] = "FeatureCollection";
  doc["features"] = std::move(features);
  return core::DumpJson(doc);
}

std::string GraphToDot(const RegionGraph& graph) {
  std::ostringstream out;
  out << "graph sketchnav {\n";
  out << "  graph [fontname=\"Helvetica\"];\n";
  out << "  node [shape=box, style=rounded, fontname=\"Helvetica\"];\n";
  out << "  edge [fontname=\"Helvetica\", fontsize=10];\n";
  std::vector<bool> placed(graph.regions.size(), false);
  auto node = [&out](const Region& r) {
    out << "    \"" << DotEscape(r.id) << "\" [label=\"" << DotEscape(r.id) << "\\n"
        << ToString(r.kind) << " " << internal::Fixed(r.area_m2, 1) << " m\xC2\xB2\"];\n";
  };
  for (size_t f = 0; f < graph.floors.size(); ++f) {
    const Floor& floor = graph.floors[f];
    out << "  subgraph cluster_" << f << " {\n";
    out << "    label=\"" << DotEscape(floor.name) << " (" << DotEscape(floor.id) << ")\";\n";
    for (size_t i = 0; i < graph.regions.size(); ++i) {
      if (placed[i] || graph.regions[i].floor != floor.id) continue;
      node(graph.regions[i]);
      placed[i] = true;
    }
    out << "  }\n";
  }
  // Regions whose floor is not listed (an invalid graph) still appear, outside any cluster.
  for (size_t i = 0; i < graph.regions.size(); ++i) {
    if (!placed[i]) node(graph.regions[i]);
  }
  for (const Portal& p : graph.portals) {
    out << "  \"" << DotEscape(p.a) << "\" -- \"" << DotEscape(p.b) << "\" [label=\""
        << DotEscape(p.id) << "\\n" << internal::Fixed(p.width_m, 2) << " m\"";
    if (IsVertical(p.kind)) out << ", style=dashed";
    out << "];\n";
  }
  out << "}\n";
  return out.str();
}

}  // namespace sketchnav::graph
