#pragma once
/// @file
/// Synthetic floor plans with ground truth: a building description in metres, a seeded generator
/// of varied buildings, renderers to architectural drawings and SLAM occupancy maps (each with its
/// ground-truth label image), and a building -> DXF writer. Used by the segmentation quality tests,
/// the benchmarks and `sketchnav samples`.
///
/// Frames: building coordinates are metres, x right, y up. A rendering covers the building's
/// bounding box plus a margin; `SynthRender::origin_m` is the graph-frame position of the
/// lower-left corner of the lower-left pixel (map_server's `origin`), so pixel (col, row), row 0 at
/// the top, has its centre at (origin.x + (col + 0.5) res, origin.y + (height - row - 0.5) res).
///
/// Everything here is deterministic: the same building, options and seed give the same bytes.
/// No OpenCV type appears in this header.

#include <cstdint>
#include <string>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"
#include "sketchnav/graph/walls.hpp"
#include "sketchnav/sketch/sketch.hpp"

namespace sketchnav::sketch {

/// An 8-bit grey image, row-major, row 0 at the top.
struct GreyImage {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> pixels;

  uint8_t at(int col, int row) const { return pixels[static_cast<size_t>(row) * width + col]; }
};

/// One space of a building: room, corridor, hall or stairwell.
struct SynthSpace {
  std::string name;  ///< Text drawn at `label_at` ("Office 3", "Corridor", ...).
  graph::RegionKind kind = graph::RegionKind::kRoom;
  /// The wall centre-line ring (CCW, orthogonal edges, metres). The centre rings of a building
  /// tile its footprint without overlap.
  core::Ring centre_ring;
  /// The free-space ring: `centre_ring` moved inward by half the wall thickness (CCW, metres).
  core::Ring outline;
  /// Where the name is written (the outline's pole of inaccessibility), metres.
  core::Vec2 label_at = core::Vec2::Zero();
};

/// A door or a passage: an opening in the wall between two spaces, or to the outside.
struct SynthDoor {
  /// Jamb to jamb on the wall centre line (metres); |p1 - p0| = width_m.
  core::Vec2 p0 = core::Vec2::Zero();
  core::Vec2 p1 = core::Vec2::Zero();
  double width_m = 0.0;
  /// Indices into `SynthBuilding::spaces`; -1 = outside.
  int space_a = -1;
  int space_b = -1;
  /// True: a passage (wide opening, no leaf, no arc). False: a door with a leaf and swing arc.
  bool passage = false;
  /// The leaf hinges at p1 (else at p0).
  bool hinge_at_p1 = false;
  /// The leaf swings to the left of the direction p0 -> p1 (else to the right).
  bool swing_left = true;
};

/// A window in an outer wall, on the wall centre line (metres).
struct SynthWindow {
  core::Vec2 p0 = core::Vec2::Zero();
  core::Vec2 p1 = core::Vec2::Zero();
};

/// A structural pillar (drawn solid; a hole in its space, label 0 in the ground truth).
struct SynthPillar {
  core::Vec2 centre = core::Vec2::Zero();
  double half_size_m = 0.2;  ///< Half side of a square pillar, or radius of a round one.
  bool round = false;
  int space = -1;  ///< The space it stands in.
};

/// A piece of furniture: an axis-aligned rectangle inside a space (clutter, part of the room in
/// the ground truth, as in Bormann et al. 2016 where the ground truth ignores furniture).
struct SynthFurniture {
  core::Vec2 centre = core::Vec2::Zero();
  core::Vec2 half_extent_m = core::Vec2(0.4, 0.4);
  int space = -1;
};

/// A whole floor of a building in metres.
struct SynthBuilding {
  std::string name;
  double wall_thickness_m = 0.15;
  /// Outer wall centre line (CCW, orthogonal): the union of the spaces' centre rings.
  core::Ring footprint;
  std::vector<SynthSpace> spaces;
  std::vector<SynthDoor> doors;
  std::vector<SynthWindow> windows;
  std::vector<SynthPillar> pillars;
  std::vector<SynthFurniture> furniture;
};

/// Layout families of `GenerateBuilding`.
enum class SynthLayout {
  kOfficeCorridor,     ///< Offices on both sides of a straight corridor.
  kOpenHall,           ///< A large hall with a grid of pillars and a few rooms along one side.
  kLShaped,            ///< L-shaped footprint: an L corridor, L-shaped and rectangular rooms.
  kHallWithSideRooms,  ///< A hall with rooms on two sides, some joined by passages.
  kStairwellOffices,   ///< Offices along a corridor plus a stairwell (two-floor ready).
  kNonConvex,          ///< U- and L-shaped rooms around a small core.
  /// An office floor as real buildings have them: a corridor network (straight, L, T or U,
  /// 1.4-2.5 m wide, one space) lined on both sides with small offices behind doors, suites of
  /// rooms joined by wide openings, a hall or lab joined to its neighbours by wide openings.
  kOfficeFloor,
};

/// "office_corridor", "open_hall", ... (the names used by tests and benchmarks).
const char* ToString(SynthLayout layout);

/// Parameters of `GenerateBuilding`.
struct SynthParams {
  SynthLayout layout = SynthLayout::kOfficeCorridor;
  /// Wall thickness, metres, in [0.05, 0.5]; 0 = drawn at random from [0.1, 0.3].
  double wall_thickness_m = 0.0;
  /// Door clear widths are drawn from [min, max] metres (0.6 <= min <= max <= 1.8).
  double door_width_min_m = 0.8;
  double door_width_max_m = 1.1;
  /// Add furniture (desks, cabinets, tables) to rooms and halls.
  bool furniture = false;
  /// Share of a space's free area that furniture covers, in [0, 0.3].
  double furniture_fill = 0.08;
  /// Furniture stands against the walls, touching them (shelves, desks with a chair, cabinets),
  /// besides free-standing tables; false: everything keeps 5 cm or more from the walls.
  bool wall_furniture = false;
  /// Scale of the building: room widths are drawn from [room_min_m, room_max_m].
  double room_min_m = 3.0;
  double room_max_m = 6.0;
  /// kOfficeCorridor / kStairwellOffices: parallel corridor wings joined by a spine corridor
  /// (1..50), and rooms per side of each wing (0 = drawn at random from 3..6; at most 200).
  int wings = 1;
  int rooms_per_side = 0;
  /// A door from the main corridor / hall to the outside.
  bool entrance = true;

  /// Error naming the field, value and rule, or ok.
  core::Status Validate() const;
};

/// A seeded building of the given layout family. Same params and seed -> same building.
/// Precondition: `params.Validate().ok()` (checked).
SynthBuilding GenerateBuilding(const SynthParams& params, uint64_t seed);

/// Moves an orthogonal CCW ring's edges outward by `distance_m` (< 0: inward) and intersects
/// consecutive edges. Used for wall faces; exposed for tests.
core::Ring OffsetOrthogonalRing(const core::Ring& ring, double distance_m);

/// Recomputes every space's `outline` and `label_at` from its centre ring and the wall thickness.
/// Call after editing centre rings or the thickness by hand.
void FinishBuilding(SynthBuilding& building);

/// The wall faces of a building as a range sensor sees them (the simulated world of a sample
/// scan): the outer face of the footprint, every space's free-space outline, both minus the door
/// and passage openings (windows stay: glass is drawn as wall), the jambs closing the wall at each
/// opening, and the sides of every pillar (round ones as 16-gons). Metres, building frame; the
/// order is deterministic (footprint, spaces, jambs, pillars).
std::vector<graph::WallSegment> BuildingWallFaces(const SynthBuilding& building);

/// Fixed buildings used by the samples.
/// `six-rooms`: six regions whose stable names (reading order by task point) are r1..r6, joined
/// by doors and passages (docs/method.md's comparative environment).
SynthBuilding SixRoomsBuilding();
/// `narrow-room`: open r1, room r2 with a 0.8 m entrance and a 1.2 m exit, open r3.
SynthBuilding NarrowRoomBuilding();
/// `two-floors`: floor `index` (0 ground, 1 first) of a two-floor building; both floors have the
/// same footprint and a stairwell at the same place.
SynthBuilding TwoFloorsBuilding(int index);

/// Drawing options of `RenderArchitectural`.
struct ArchStyle {
  /// Thick walls (filled or hatched solids between wall faces); false: one thin line per wall on
  /// the centre line, `thin_wall_px` wide.
  bool thick_walls = true;
  int thin_wall_px = 2;
  /// Thick walls drawn as outlines with diagonal hatching instead of solid black.
  bool hatched = false;
  /// Hatch line spacing, metres.
  double hatch_spacing_m = 0.12;
  bool door_arcs = true;         ///< Door leaves and swing arcs (thin lines).
  bool text = true;              ///< Room names at their label points (cv::putText).
  bool dimensions = true;        ///< Dimension lines outside the footprint.
  bool windows = true;           ///< Windows in outer walls (three thin lines across the wall).
  bool furniture = true;         ///< Furniture outlines (1 px rectangles), if the building has any.
  /// Furniture drawn as filled solids (the obstacles of a black-and-white building map) instead
  /// of outlines.
  bool furniture_filled = false;
  bool stair_treads = true;      ///< Tread lines in stairwells.
  /// Grey level outside the building (255 = white paper; e.g. 235 for a tinted background).
  int background = 255;
  /// Margin around the footprint, metres (room for dimension lines).
  double margin_m = 2.0;
  /// Canvas size in pixels; 0 = footprint plus margin. When set, the building is centred on a
  /// canvas of exactly this size (it must fit, checked).
  int canvas_width_px = 0;
  int canvas_height_px = 0;
};

/// Options of `RenderSlamMap`.
struct SlamStyle {
  /// Width of the occupied band along each wall face, pixels.
  int wall_px = 2;
  /// Probability per metre of wall face of a gap (each 0.1-0.25 m long, free pixels through).
  double gaps_per_m = 0.08;
  /// Share of free pixels turned occupied (speckle) and of near-wall unknown pixels turned free.
  double speckle = 0.002;
  /// Share of wall faces drawn 1-2 px off (misregistered scans, no rotation).
  double misaligned_faces = 0.15;
  /// Number of unexplored pockets (unknown rectangles in room corners; ground truth 0 there).
  int unexplored_pockets = 2;
  /// Furniture drawn as occupied blobs.
  bool furniture = true;
  double margin_m = 1.0;
};

/// A rendered plan with its ground truth.
struct SynthRender {
  /// The drawing: architectural grey plan, or occupancy (free 254, occupied 0, unknown 205).
  GreyImage image;
  /// Ground truth: 1-based index into `SynthBuilding::spaces` for every pixel whose centre is in a
  /// space's free area; 0 for walls, outside, pillars, door openings (the pixels between the two
  /// jambs, across the wall: labelled 0 so scores ignore them), and unexplored pockets.
  /// Pixels under furniture keep their room's label.
  LabelImage labels;
  double resolution_m = 0.05;
  /// Graph-frame position of the lower-left corner of the lower-left pixel, metres.
  core::Vec2 origin_m = core::Vec2::Zero();
};

/// Renders an architectural drawing at `resolution_m` metres per pixel (> 0, checked).
SynthRender RenderArchitectural(const SynthBuilding& building, double resolution_m,
                                const ArchStyle& style = {});

/// Renders a map_server-style occupancy image (free 254, occupied 0, unknown 205) with noise,
/// broken walls, unknown outside, unexplored pockets and furniture blobs. `seed` drives the noise.
SynthRender RenderSlamMap(const SynthBuilding& building, double resolution_m, uint64_t seed,
                          const SlamStyle& style = {});

/// One map of the labelled test set.
struct SynthCase {
  std::string name;  ///< "arch_office_1", "slam_hall_clutter", ...
  SynthParams params;
  uint64_t seed = 0;
  bool slam = false;  ///< SLAM occupancy map (else architectural drawing).
  ArchStyle arch;
  SlamStyle slam_style;
  double resolution_m = 0.05;
  /// True if the map has furniture clutter (quality target 0.90 instead of 0.95).
  bool clutter = false;
};

/// The labelled quality test set: at least 12 varied maps (offices along corridors, open halls,
/// L-shaped and non-convex rooms, pillars, stairwells, both drawing kinds, with and without
/// furniture clutter). Fixed seeds: the same list every time.
std::vector<SynthCase> QualityTestSet();

/// The labelled office-floor set: clean black-and-white maps (solid walls, doors as gaps, no
/// symbols or text, like the building maps of Bormann et al. 2016) of `kOfficeFloor` buildings -
/// long corridors lined with small offices whose doors are nearly as wide as the corridor,
/// suites and halls joined by 1.5-3 m openings, corridor junctions - at 2-10 cm/px, unfurnished
/// and furnished (filled blobs against the walls, chairs, tables; the ground truth keeps the
/// furniture's pixels in their room), plus two of them as SLAM maps. Fixed seeds.
std::vector<SynthCase> OfficeFloorTestSet();

/// A generated case: the building and its rendering.
struct SynthCaseOutput {
  SynthBuilding building;
  SynthRender render;
};
SynthCaseOutput RenderCase(const SynthCase& test_case);

/// Writes a case's plan into the existing folder `dir`: an architectural drawing as
/// `<name>.png` (a plain image: pass `resolution_m` to RasterToGraph), a SLAM map as `<name>.pgm`
/// + `<name>.yaml` (map_server). Returns the path to give RasterToGraph (the PNG or the YAML).
core::Result<std::string> WriteCasePlan(const SynthCase& test_case, const SynthRender& render,
                                        const std::string& dir);

/// Encodes an image as PNG ("png") or binary PGM ("pgm"). Errors: unknown format, encoder failure.
core::Result<std::string> EncodeGreyImage(const GreyImage& image, const std::string& format);
/// (Label images: `EncodeLabelsPng` in labels.hpp.)

/// A ROS map_server YAML for `image_file` (as written in the YAML), with `negate: 0`,
/// `occupied_thresh: 0.65`, `free_thresh: 0.196`.
std::string MapServerYaml(const std::string& image_file, double resolution_m,
                          const core::Vec2& origin_m);

/// Options of `WriteBuildingDxf`.
struct DxfWriteOptions {
  /// Walls as centre lines (one LINE per wall piece) instead of closed wall outlines (faces and
  /// jamb lines).
  bool centre_lines = false;
  /// Drawing unit: true = millimetres ($INSUNITS 4), false = metres ($INSUNITS 6).
  bool millimetres = false;
  /// Room names as TEXT on A-ANNO at each space's label point.
  bool text = true;
};

/// The building as an ASCII DXF (AC1015 header, LAYER table, ENTITIES only): walls on A-WALL
/// (LWPOLYLINE / LINE; pillars as closed LWPOLYLINEs), door leaves (LINE) and swing arcs (ARC) on
/// A-DOOR, windows on A-GLAZ, stair treads and the stairwell outline on A-FLOR-STRS, furniture on
/// A-FURN, names on A-ANNO. Door openings are gaps in the walls. Deterministic.
std::string WriteBuildingDxf(const SynthBuilding& building, const DxfWriteOptions& options = {});

}  // namespace sketchnav::sketch
