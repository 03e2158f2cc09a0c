// sketchnav graph info|validate|route: look into a region graph file.
// Flags -> options -> validate -> library call -> print -> exit code.
#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include "commands.hpp"
#include "sketchnav/graph/io.hpp"
#include "sketchnav/graph/query.hpp"
#include "sketchnav/graph/validate.hpp"

namespace sketchnav::tools {
namespace {

constexpr graph::RegionKind kRegionKinds[] = {
    graph::RegionKind::kRoom,     graph::RegionKind::kCorridor, graph::RegionKind::kHall,
    graph::RegionKind::kStairwell, graph::RegionKind::kElevator, graph::RegionKind::kOutdoor,
    graph::RegionKind::kOther};
constexpr graph::PortalKind kPortalKinds[] = {graph::PortalKind::kDoor, graph::PortalKind::kOpening,
                                              graph::PortalKind::kStair,
                                              graph::PortalKind::kElevator,
                                              graph::PortalKind::kShaft};

std::string Plural(size_t n, const std::string& word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

// "4 room, 1 corridor" in the kinds' declaration order; "" if none.
template <typename Kind, size_t N, typename Items>
std::string ByKind(const Kind (&kinds)[N], const Items& items) {
  std::string out;
  for (Kind k : kinds) {
    size_t n = 0;
    for (const auto& item : items) n += item.kind == k ? 1 : 0;
    if (n > 0) out += (out.empty() ? "" : ", ") + std::to_string(n) + " " + graph::ToString(k);
  }
  return out;
}

std::string RegionLabel(const graph::RegionGraph& g, const std::string& id) {
  const graph::Region* r = g.FindRegion(id);
  if (r == nullptr) return id;
  std::string s = id + " " + graph::ToString(r->kind);
  if (!r->name.empty() && r->name != r->id) s += " \"" + r->name + "\"";
  if (g.floors.size() > 1) s += " (floor " + r->floor + ")";
  return s;
}

core::Status Info(const std::string& path) {
  SKETCHNAV_ASSIGN_OR_RETURN(const graph::RegionGraph g, graph::ReadGraphFile(path));
  std::printf("%s: %s, %s, %s\n", path.c_str(), Plural(g.floors.size(), "floor").c_str(),
              Plural(g.regions.size(), "region").c_str(),
              Plural(g.portals.size(), "portal").c_str());
  for (const graph::Floor& f : g.floors) {
    size_t n = 0;
    double area = 0.0;
    for (const graph::Region& r : g.regions) {
      if (r.floor != f.id) continue;
      ++n;
      area += r.area_m2;
    }
    std::printf("floor %s \"%s\": elevation %.2f m, ceiling %.2f m, flight height %.2f m, %s, "
                "%.1f m^2\n",
                f.id.c_str(), f.name.c_str(), f.elevation_m, f.ceiling_m, f.flight_height_m,
                Plural(n, "region").c_str(), area);
  }
  const std::string regions = ByKind(kRegionKinds, g.regions);
  const std::string portals = ByKind(kPortalKinds, g.portals);
  std::printf("regions: %zu%s\n", g.regions.size(),
              regions.empty() ? "" : (" (" + regions + ")").c_str());
  std::printf("portals: %zu%s\n", g.portals.size(),
              portals.empty() ? "" : (" (" + portals + ")").c_str());
  if (const graph::Portal* narrowest = graph::NarrowestDoor(g)) {
    std::printf("narrowest door: %s (%s-%s) %.2f m\n", narrowest->id.c_str(),
                narrowest->a.c_str(), narrowest->b.c_str(), narrowest->width_m);
  } else {
    std::printf("narrowest door: none\n");
  }
  double total = 0.0;
  for (const graph::Region& r : g.regions) total += r.area_m2;
  std::printf("total area: %.1f m^2\n", total);
  return core::Status::Ok();
}

core::Status Validate(const std::string& path, const graph::ValidationOptions& options) {
  const core::Status opt = options.Validate();
  if (!opt.ok()) {
    const bool overlap = opt.message().rfind("overlap", 0) == 0;
    return core::UsageError(std::string(overlap ? "--overlap-tol" : "--portal-tol") + ": " +
                            opt.message());
  }
  SKETCHNAV_ASSIGN_OR_RETURN(const graph::RegionGraph g, graph::ReadGraphFile(path));
  const graph::ValidationReport report = graph::ValidateGraph(g, options);
  for (const std::string& e : report.errors) std::printf("error: %s\n", e.c_str());
  for (const std::string& w : report.warnings) std::printf("warning: %s\n", w.c_str());
  if (!report.ok()) {
    std::printf("%s: invalid: %s, %s\n", path.c_str(), Plural(report.errors.size(), "error").c_str(),
                Plural(report.warnings.size(), "warning").c_str());
    return core::BadInput(report.errors.front()).WithFile(path);
  }
  std::printf("%s: valid (%s, %s; %s)\n", path.c_str(), Plural(g.regions.size(), "region").c_str(),
              Plural(g.portals.size(), "portal").c_str(),
              Plural(report.warnings.size(), "warning").c_str());
  return core::Status::Ok();
}

core::Status Route(const std::string& path, const std::string& from, const std::string& to) {
  SKETCHNAV_ASSIGN_OR_RETURN(const graph::RegionGraph g, graph::ReadGraphFile(path));
  const graph::RouteResult route = graph::ShortestRoute(g, from, to);
  if (!route.found) {
    // An id that is not in the graph is bad input; a route that does not exist is infeasible.
    const bool known = g.FindRegion(from) != nullptr && g.FindRegion(to) != nullptr;
    return known ? core::Infeasible(route.message).WithFile(path)
                 : core::BadInput(route.message).WithFile(path);
  }
  for (size_t i = 0; i < route.regions.size(); ++i) {
    std::printf("%s\n", RegionLabel(g, route.regions[i]).c_str());
    if (i < route.portals.size()) {
      const graph::Portal* p = g.FindPortal(route.portals[i]);
      std::printf("  via %s (%s, %.2f m)\n", route.portals[i].c_str(),
                  p == nullptr ? "?" : graph::ToString(p->kind), p == nullptr ? 0.0 : p->width_m);
    }
  }
  std::printf("length: %.2f m (%s, %s)\n", route.length_m,
              Plural(route.regions.size(), "region").c_str(),
              Plural(route.portals.size(), "portal").c_str());
  return core::Status::Ok();
}

struct GraphArgs {
  std::string path;
  std::string from;
  std::string to;
  graph::ValidationOptions validation;
};

}  // namespace

void RegisterGraph(CLI::App& app, Outcome& outcome) {
  auto args = std::make_shared<GraphArgs>();
  CLI::App* cmd = app.add_subcommand(
      "graph", "Inspect a region graph (.graph.json): summary, validation, shortest route.");
  cmd->require_subcommand(1);

  CLI::App* info = cmd->add_subcommand(
      "info", "Floors, regions and portals by kind, the narrowest door and the total area.");
  info->add_option("graph", args->path, "Region graph file (.graph.json)")->required();
  info->callback([args, &outcome]() { outcome.status = Info(args->path); });

  CLI::App* validate = cmd->add_subcommand(
      "validate",
      "Check every rule of formats/region_graph.md; prints errors and warnings. Exit 3 if any "
      "rule is violated (the first error is the message), 0 otherwise.");
  validate->add_option("graph", args->path, "Region graph file (.graph.json)")->required();
  validate->add_option("--overlap-tol", args->validation.overlap_tolerance_m,
                       "Largest overlap allowed between regions of one floor, metres (> 0; "
                       "default 0.10)");
  validate->add_option("--portal-tol", args->validation.portal_tolerance_m,
                       "Largest distance of a door segment from both regions' boundaries, metres "
                       "(> 0; default 0.15)");
  validate->callback([args, &outcome]() { outcome.status = Validate(args->path, args->validation); });

  CLI::App* route = cmd->add_subcommand(
      "route",
      "Shortest region route (Dijkstra over portals, task point -> portal midpoint -> task point; "
      "vertical portals add the elevation difference). Exit 4 if TO is unreachable from FROM.");
  route->add_option("graph", args->path, "Region graph file (.graph.json)")->required();
  route->add_option("from", args->from, "Start region id (e.g. r1)")->required();
  route->add_option("to", args->to, "Goal region id (e.g. r4)")->required();
  route->callback([args, &outcome]() { outcome.status = Route(args->path, args->from, args->to); });
}

}  // namespace sketchnav::tools
