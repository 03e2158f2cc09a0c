#pragma once
/// @file
/// Several floor plans -> one building graph (`sketchnav sketch2graph a.png b.dxf --floors
/// floors.yaml`). The file format is formats/floors.md.
///
/// All points in floors.yaml (`regions[].at`, `connections[].from.at`, `.to.at`) are in the
/// building frame, i.e. in the floor's coordinates after its `offset` has been applied.

#include <optional>
#include <string>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"

namespace sketchnav::graph {

/// `floors[].regions[]`: changes the kind and / or name of the region containing `at`.
struct RegionOverride {
  Vec2 at = Vec2::Zero();              ///< A point inside the region (building frame, m).
  std::optional<RegionKind> kind;      ///< New kind, if given.
  std::optional<std::string> name;     ///< New name, if given.
};

/// One `floors[]` entry: describes the i-th input plan.
struct FloorSpec {
  std::string id;                 ///< Required, unique.
  std::string name;               ///< Defaults to id.
  std::string plan;               ///< Optional: must equal the input's file name (basename).
  double elevation_m = 0.0;       ///< Required: floor level above the building datum (m).
  double ceiling_m = 3.0;         ///< Floor-to-ceiling height (m, > 0); default 3.0.
  double flight_height_m = 1.5;   ///< Flight height above the floor (m, 0 < h < ceiling); 1.5.
  /// T_building_floor: this plan's frame in the building frame (`offset: [x_m, y_m, yaw_deg]`).
  core::Pose2 offset;
  std::vector<RegionOverride> regions;
};

/// One end of an explicit vertical connection.
struct ConnectionEnd {
  std::string floor;             ///< A floor id of `floors`.
  Vec2 at = Vec2::Zero();        ///< A point inside the region on that floor (building frame, m).
};

/// `connections[]`: an explicit vertical portal.
struct Connection {
  PortalKind kind = PortalKind::kStair;  ///< stair, elevator or shaft.
  ConnectionEnd from;
  ConnectionEnd to;
  double width_m = 1.0;  ///< Clear width (m, > 0); default 1.0.
};

struct FloorsConfig {
  std::vector<FloorSpec> floors;         ///< In the order of the input plans.
  std::vector<Connection> connections;
  /// The file it was read from ("" if built in code); MergeFloors names it in errors.
  std::string source;
};

/// Loads floors.yaml strictly: unknown keys, missing required keys, wrong types, duplicate floor
/// ids, ceiling <= 0, flight height outside (0, ceiling), unknown kinds, connections naming unknown
/// floors or joining a floor to itself, width <= 0 are errors naming the file and the key's path
/// (`floors.yaml: floors[1].ceiling: -3 must be > 0`).
core::Result<FloorsConfig> LoadFloorsYaml(const std::string& path);

/// Minimum narrower extent (m) of the overlap of two stacked stairwells (or elevators) for an
/// automatic vertical portal; smaller overlaps are drawing slivers, not shared shafts.
inline constexpr double kMinVerticalOverlapM = 0.3;

/// Merges per-floor graphs (one floor each, in the order of `config.floors`) into one graph:
/// 1. applies each floor's offset to every coordinate (regions, task points, portals, walls) and
///    composes it into `frame.origin`; sets floor id, name, elevation, ceiling and flight height;
/// 2. applies the region overrides (error if a point is in no region of its floor);
/// 3. renames regions and portals with AssignStableIds (floor by floor, in config order);
/// 4. adds vertical portals: for consecutive floors by elevation (ties: config order), every
///    stairwell-stairwell / elevator-elevator pair whose outer rings overlap with a narrower
///    extent >= kMinVerticalOverlapM gets a stair / elevator portal whose segment runs along the
///    centre line of the overlap's bounding box (parallel to its longer side) and whose width is
///    the narrower extent; plus the explicit connections (segment of length width_m through the
///    midpoint of the two `at` points, along x), which replace an automatic portal joining the
///    same two regions. Vertical portals are named s1, s2, ... ordered by (lower region index,
///    higher region index, midpoint x, midpoint y).
/// Errors: config and input counts differ (both named); an input without exactly one floor; a
/// `plan` that does not match the input's file name; an override or connection point in no region.
core::Result<RegionGraph> MergeFloors(std::vector<RegionGraph> per_floor,
                                      const FloorsConfig& config);

}  // namespace sketchnav::graph
