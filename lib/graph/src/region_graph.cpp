#include "sketchnav/graph/region_graph.hpp"

#include <cmath>
#include <vector>

#include "sketchnav/core/check.hpp"

namespace sketchnav::graph {

namespace {
struct KindName {
  RegionKind kind;
  const char* name;
};
constexpr KindName kRegionKinds[] = {
    {RegionKind::kRoom, "room"},           {RegionKind::kCorridor, "corridor"},
    {RegionKind::kHall, "hall"},           {RegionKind::kStairwell, "stairwell"},
    {RegionKind::kElevator, "elevator"},   {RegionKind::kOutdoor, "outdoor"},
    {RegionKind::kOther, "other"}};
struct PortalKindName {
  PortalKind kind;
  const char* name;
};
constexpr PortalKindName kPortalKinds[] = {{PortalKind::kDoor, "door"},
                                           {PortalKind::kOpening, "opening"},
                                           {PortalKind::kStair, "stair"},
                                           {PortalKind::kElevator, "elevator"},
                                           {PortalKind::kShaft, "shaft"}};
}  // namespace

const char* ToString(RegionKind kind) {
  for (const auto& k : kRegionKinds) {
    if (k.kind == kind) return k.name;
  }
  return "other";
}

const char* ToString(PortalKind kind) {
  for (const auto& k : kPortalKinds) {
    if (k.kind == kind) return k.name;
  }
  return "door";
}

std::optional<RegionKind> ParseRegionKind(const std::string& s) {
  for (const auto& k : kRegionKinds) {
    if (s == k.name) return k.kind;
  }
  return std::nullopt;
}

std::optional<PortalKind> ParsePortalKind(const std::string& s) {
  for (const auto& k : kPortalKinds) {
    if (s == k.name) return k.kind;
  }
  return std::nullopt;
}

bool IsVertical(PortalKind kind) {
  return kind == PortalKind::kStair || kind == PortalKind::kElevator || kind == PortalKind::kShaft;
}

Vec2 SourceFrame::PixelToMetres(double col, double row) const {
  // Pixel (col, row) centre; rows count down from the top, y counts up from the bottom edge.
  const Vec2 local((col + 0.5) * resolution_m, (height_px - row - 0.5) * resolution_m);
  return origin * local;
}

Vec2 SourceFrame::MetresToPixel(const Vec2& p) const {
  const Vec2 local = origin.Inverse() * p;
  return {local.x() / resolution_m - 0.5, height_px - local.y() / resolution_m - 0.5};
}

const Floor* RegionGraph::FindFloor(const std::string& id) const {
  for (const Floor& f : floors) {
    if (f.id == id) return &f;
  }
  return nullptr;
}

const Region* RegionGraph::FindRegion(const std::string& id) const {
  const int i = RegionIndex(id);
  return i < 0 ? nullptr : &regions[static_cast<size_t>(i)];
}

const Portal* RegionGraph::FindPortal(const std::string& id) const {
  for (const Portal& p : portals) {
    if (p.id == id) return &p;
  }
  return nullptr;
}

int RegionGraph::RegionIndex(const std::string& id) const {
  for (size_t i = 0; i < regions.size(); ++i) {
    if (regions[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

RegionGraph ScaledGraph(const RegionGraph& graph, double factor) {
  SKETCHNAV_CHECK(std::isfinite(factor) && factor > 0.0);
  RegionGraph g = graph;
  const auto scale = [factor](std::vector<Vec2>& points) {
    for (Vec2& p : points) p *= factor;
  };
  for (Floor& f : g.floors) {
    f.frame.resolution_m *= factor;
    f.frame.origin.x_m *= factor;
    f.frame.origin.y_m *= factor;
    f.frame.unit_scale_m *= factor;
  }
  for (Region& r : g.regions) {
    scale(r.polygon.outer);
    for (core::Ring& hole : r.polygon.holes) scale(hole);
    r.task_point *= factor;
    r.area_m2 *= factor * factor;
  }
  for (Portal& p : g.portals) {
    p.p0 *= factor;
    p.p1 *= factor;
    p.width_m *= factor;
  }
  for (Wall& w : g.walls) scale(w.points);
  return g;
}

}  // namespace sketchnav::graph
