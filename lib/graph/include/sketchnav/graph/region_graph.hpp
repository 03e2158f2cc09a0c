#pragma once
/// @file
/// The topological region graph of a building (formats/region_graph.md): floors, regions with
/// polygons, portals (doors, openings, stairs, elevators) between them, and walls.
///
/// Coordinates are metres in the graph frame (REP 103, z up). For a raster plan the frame's origin
/// is the lower-left pixel corner of the image, or the map_server YAML's origin; for a DXF it is
/// the model-space origin, converted to metres. Each floor's `frame` records its source so tools
/// can go back from metres to pixels.

#include <optional>
#include <string>
#include <vector>

#include "sketchnav/core/geometry.hpp"

namespace sketchnav::graph {

using core::Polygon;
using core::Vec2;

enum class RegionKind { kRoom, kCorridor, kHall, kStairwell, kElevator, kOutdoor, kOther };
enum class PortalKind { kDoor, kOpening, kStair, kElevator, kShaft };

/// "room", "corridor", ... (the JSON spelling).
const char* ToString(RegionKind kind);
const char* ToString(PortalKind kind);
/// Parses the JSON spelling; nullopt if unknown.
std::optional<RegionKind> ParseRegionKind(const std::string& s);
std::optional<PortalKind> ParsePortalKind(const std::string& s);
/// True for stair, elevator and shaft portals (they join two floors).
bool IsVertical(PortalKind kind);

/// Where a floor's geometry came from, so metres can be mapped back to source pixels / units.
struct SourceFrame {
  /// Source file as given on the command line, and the SHA-256 of its bytes.
  std::string file;
  std::string sha256;
  /// "raster" or "dxf".
  std::string kind = "raster";
  /// Raster: metres per pixel (> 0). DXF: 0.
  double resolution_m = 0.0;
  /// Raster: image size in pixels. DXF: 0.
  int width_px = 0;
  int height_px = 0;
  /// Position (m) and yaw (rad) of the source's origin in the graph frame: for a raster, the
  /// lower-left corner of the lower-left pixel (map_server's `origin`); for a DXF, model (0, 0).
  /// Includes the per-floor offset of floors.yaml.
  core::Pose2 origin;
  /// DXF: metres per drawing unit. Raster: 1.
  double unit_scale_m = 1.0;

  /// Raster only: the graph-frame position of pixel (col, row) centre, row 0 at the top.
  Vec2 PixelToMetres(double col, double row) const;
  /// Raster only: inverse of PixelToMetres (fractional pixel coordinates).
  Vec2 MetresToPixel(const Vec2& p) const;
};

struct Floor {
  std::string id;    ///< Stable id ("f0", "ground", ...).
  std::string name;  ///< Human name.
  double elevation_m = 0.0;       ///< Floor level above the building datum.
  double ceiling_m = 3.0;         ///< Floor-to-ceiling height (> 0).
  double flight_height_m = 1.5;   ///< Nominal flight height above this floor (0 < h < ceiling).
  SourceFrame frame;
};

struct Region {
  std::string id;    ///< Stable id: "r1", "r2", ... (top-left to bottom-right by task point).
  std::string name;  ///< What the plan says ("Lab 2.14") or the id.
  RegionKind kind = RegionKind::kRoom;
  std::string floor;  ///< Id of its floor.
  Polygon polygon;    ///< Outer ring CCW, holes CW, metres.
  Vec2 task_point = Vec2::Zero();  ///< Interior point farthest from walls.
  double area_m2 = 0.0;
};

struct Portal {
  std::string id;  ///< Stable id: "d1", "d2", ... (doors / openings), "s1", ... (vertical).
  std::string a;   ///< Region ids it joins.
  std::string b;
  PortalKind kind = PortalKind::kDoor;
  /// Horizontal portals: the segment across the opening (jamb to jamb). Vertical portals: a
  /// segment across the shared footprint.
  Vec2 p0 = Vec2::Zero();
  Vec2 p1 = Vec2::Zero();
  double width_m = 0.0;  ///< Clear width (> 0).
  /// Floors it touches: one for doors, two for stairs / elevators.
  std::vector<std::string> floors;

  Vec2 Midpoint() const { return 0.5 * (p0 + p1); }
};

/// A wall as a polyline on one floor (from the plan; informative for alignment and rendering).
struct Wall {
  std::string floor;
  std::vector<Vec2> points;
};

struct RegionGraph {
  std::vector<Floor> floors;
  std::vector<Region> regions;
  std::vector<Portal> portals;
  std::vector<Wall> walls;

  /// Lookup by id; nullptr if absent. Linear scans: graphs hold at most a few thousand items.
  const Floor* FindFloor(const std::string& id) const;
  const Region* FindRegion(const std::string& id) const;
  const Portal* FindPortal(const std::string& id) const;
  /// Index of region `id` in `regions`, or -1.
  int RegionIndex(const std::string& id) const;
};

/// `graph` scaled by `factor` about the graph origin in the horizontal plane: every polygon,
/// task point, portal end, portal width, wall point and area (by factor^2), and each floor's
/// source frame (resolution, origin translation, unit scale) so that pixels still map onto the
/// scaled geometry. Heights (elevation, ceiling, flight height) are kept: a sketch not drawn to
/// scale is wrong in plan, not in height. Used to place a sketch by a `sim2` alignment
/// (formats/alignment.md), whose T_sketch_cloud has a scale. Precondition: factor finite and
/// > 0 (checked).
RegionGraph ScaledGraph(const RegionGraph& graph, double factor);

}  // namespace sketchnav::graph
