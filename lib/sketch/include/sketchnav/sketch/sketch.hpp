#pragma once
/// @file
/// Floor plan -> RegionGraph: the entry points of `sketchnav sketch2graph`.
///
/// Raster plans (PNG, JPEG, BMP, TIFF, PGM, or a ROS map_server YAML) go through
/// `RasterToGraph`; DXF CAD sketches through `DxfToGraph`; `SketchToGraph` picks by extension.
/// All are deterministic: the same file and options give the same graph, byte for byte.
/// No OpenCV, dxflib or CGAL type appears in this header.

#include <cstdint>
#include <string>
#include <vector>

#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"

namespace sketchnav::sketch {

/// A 16-bit label image, row-major, row 0 at the top (the source image's orientation). Each pixel
/// is the 1-based index of its region in `RegionGraph::regions`, 0 where no region.
struct LabelImage {
  int width = 0;
  int height = 0;
  std::vector<uint16_t> pixels;

  uint16_t at(int col, int row) const { return pixels[static_cast<size_t>(row) * width + col]; }
};

/// Options of the raster pipeline. Defaults suit architectural plans and SLAM maps at 1-10 cm/px.
struct RasterOptions {
  /// Metres per pixel for plain images (> 0). Required unless the input is a map_server YAML,
  /// whose `resolution` is used (a value given here then overrides it). 0 = not given.
  double resolution_m = 0.0;
  /// Refuse images larger than this many pixels, before decoding (default 50 megapixels).
  int64_t max_pixels = 50'000'000;
  /// Plain images: grey level (0-255) at or above which a pixel is free (near-white).
  int free_min = 200;
  /// Plain images: grey levels in [unknown_min, unknown_max] are unknown (SLAM maps draw unknown
  /// space mid grey, typically 205). Unknown is never free. Set unknown_min > unknown_max to
  /// disable.
  int unknown_min = 180;
  int unknown_max = 230;
  /// Plain images: grey level below which a pixel is occupied (wall ink).
  int occupied_max = 100;
  /// Door / narrow-passage widths the segmentation separates rooms at, metres. Openings narrower
  /// than `min_door_width_m` are treated as wall gaps to close; wider than `max_door_width_m` are
  /// not doors (the spaces are one region unless other cues split them).
  double min_door_width_m = 0.5;
  double max_door_width_m = 2.0;
  /// Portal kinds. An opening wider than `max_door_width_m` is an `opening`. In a drawing (a
  /// plain image), a portal is a `door` when the plan shows a door symbol at it - a swing arc
  /// (a quarter circle about one jamb, radius the opening's width, or two of half the width) or a
  /// leaf (a thin line from a jamb, square to the opening, as long as it is wide) - on either side
  /// within a wall thickness of the opening; a bare gap is an `opening`. An occupancy grid (a
  /// map_server YAML) shows no door symbols: there a portal up to this wide (m, > 0; and up to
  /// `max_door_width_m`) is a `door` (most gaps between rooms are doors), a wider one an
  /// `opening`. Default 2.0 (= the default max_door_width_m: every gap that separates two regions
  /// is a door); lower it (e.g. 1.2, single doors) where wide gaps are passages, or below
  /// min_door_width_m to call every gap an opening.
  double grid_door_max_width_m = 2.0;
  /// Occupied components smaller than this (m^2) are specks or text and are dropped.
  double max_speck_area_m2 = 0.05;
  /// Free regions smaller than this (m^2) are not regions (closets below it merge or vanish).
  double min_region_area_m2 = 1.0;
  /// Douglas-Peucker tolerance for region polygons, metres.
  double simplify_tolerance_m = 0.05;
  /// Corridor: elongation (length / mean width) at least this, and mean width at most
  /// `max_corridor_width_m`. Hall: area at least `min_hall_area_m2`.
  double min_corridor_elongation = 3.0;
  double max_corridor_width_m = 3.5;
  double min_hall_area_m2 = 80.0;
  /// Two spaces joined by a passage at most `max_door_width_m` wide are separate regions when the
  /// passage's half-width is at most this share of the smaller of the two spaces' largest
  /// clearances (distance to the nearest wall): a door narrows between rooms. In (0, 1]; lower
  /// splits less (raise it for rooms barely wider than their doors). Default 0.8.
  double door_narrowing_ratio = 0.8;
  /// Gaps in walls also separate two spaces, however little the passage narrows (a door nearly
  /// as wide as its corridor, a wide opening between two rooms): where the two spaces' flood
  /// basins meet, the shortest chord across the passage is at most this wide (m, >= 0; at least
  /// `max_door_width_m` is used) and both of its ends are wall ends - the obstacle there at most
  /// `max_jamb_depth_m` thick across the chord, with free space beyond it on both sides of the
  /// wall - and the passage is half a pixel narrower than both spaces. Along a corridor, at a
  /// stub of wall or between furniture, one end is a long wall or a deep block. Openings wider
  /// than `max_door_width_m` become portals of kind `opening`. Default 3.0.
  double max_opening_width_m = 3.0;
  /// The depth of a door jamb (a wall's thickness at its end, m, >= 0) up to which a passage's
  /// end is a wall end for `max_opening_width_m`; 0 = no gaps in walls beyond the narrowing test
  /// (`door_narrowing_ratio`). Default 0.6.
  double max_jamb_depth_m = 0.6;
  /// Occupied blobs not joined to the wall network, at most this long (m, bounding box side, > 0)
  /// and not wall-like, are furniture, pillars or clutter: the segmentation ignores them and their
  /// area belongs to the room around them. Furniture against a wall (ink thicker than the walls,
  /// less the wall behind it, at most this long, touching one region) stays in the walls but its
  /// pixels take that region's label. Default 2.5.
  double max_clutter_size_m = 2.5;
  /// A free-standing blob at least this elongated (bounding-box diagonal^2 / filled area, >= 2) is
  /// a piece of wall, not clutter. Default 4.
  double min_wall_elongation = 4.0;
  /// Solid, compact clutter up to this size (m, longer side, >= 0) is a pillar: a hole in its
  /// region's polygon and label 0. 0 = no pillar holes (everything is furniture). Default 1.0.
  double max_pillar_size_m = 1.0;
  /// Drawing lines (door swings and leaves, furniture outlines, words) at most this thick (m,
  /// >= 0) are dropped when the plan's walls are thicker; windows and hatching in walls are
  /// closed first. In a drawing (plain image) a line is at least one pixel wide at any
  /// resolution, and walls need to be one pixel thicker than lines (then the long straight or
  /// orthogonal strokes a wall loses where it is a pixel thinner are kept); in an occupancy grid
  /// (map_server YAML) lines are at most floor(max_line_width_m / resolution) cells (none on
  /// coarser grids) and walls need two cells more. Free-standing drawings of thin lines only
  /// (words, furniture outlines) are dropped before wall gaps are closed. 0 = keep every line.
  /// Default 0.05.
  double max_line_width_m = 0.05;
  /// The room segmentation (clearance flooding, door detection) runs on a grid of about this
  /// resolution (m per cell, > 0): plans finer than half of it are segmented on cells of
  /// floor(segmentation_resolution_m / resolution) pixels (a cell is free when all its pixels
  /// are), and the labels are then grown back over every free pixel at full resolution. Coarser
  /// plans are segmented per pixel. Default 0.1 (doors are 0.5 m and wider).
  double segmentation_resolution_m = 0.1;
  /// Occupancy grids (map_server YAML): the building's outline is the occupied and unknown cells
  /// with their gaps up to this wide (m, >= 0) closed - windows, open doors, glass the laser saw
  /// through - and everything they enclose. Free space outside it (laser fans out of windows
  /// into the open, reaching the image border) belongs to no region, and the rooms it reached are
  /// kept. 0 = free space is outside only where it reaches the image border, which is also the
  /// rule for drawings (their outside is the paper around the building). SketchStats' coverage
  /// figures count the free space inside. Default 3.0.
  double max_facade_gap_m = 3.0;
  /// Laser fans: a group of regions that only openings narrower than `min_door_width_m` join
  /// to the rest (wedges of free space seen through a door ajar, a window or a crack), whose
  /// regions are at most this wide at their widest (m, >= 0), is merged into the region beyond
  /// its longest opening, so the fan stays with the room it opens from; one that touches no
  /// other region and is narrower than `min_door_width_m` everywhere (single rays cut off by
  /// unknown) or no larger than a square of this side (a sliver of a fan) is dropped. Wider or
  /// larger groups are rooms the map shows no way into and stay apart. 0 = keep every region as
  /// segmented. Default 2.0.
  double max_fan_width_m = 2.0;
  /// Also export the outlines of what a vehicle cannot pass (in a drawing the walls, pillars and
  /// solid furniture, not text or thin lines; in an occupancy grid every occupied cell) as graph
  /// walls: closed polylines through the centres
  /// of the boundary pixels, simplified by a quarter pixel, so within one pixel of the plan. The
  /// planning layers treat them as lethal and measure clearances against them.
  bool export_walls = true;

  /// Error naming the field, value and rule, or ok.
  core::Status Validate() const;
};

/// Options of the DXF pipeline (`DxfToGraph`). Lengths are metres in the graph frame (after the
/// unit conversion), areas m^2. Defaults suit architectural plans of buildings.
struct DxfOptions {
  /// Metres per drawing unit (>= 0); 0 = take it from the header's `$INSUNITS` (1 in, 2 ft, 4 mm,
  /// 5 cm, 6 m, ...) and check it (see `infer_units`). Set it when the header is wrong.
  double unit_scale_m = 0.0;
  /// With unit_scale_m = 0: when `$INSUNITS` is absent or 0 (unitless), or gives a building no
  /// one builds, the unit among mm, cm, m, in and ft that makes the drawing plausible is used
  /// (walls spanning 2-500 m, door swings 0.6-2.5 m, room outlines 4-200 m^2 in the median;
  /// unitless drawings prefer metres, others their header's unit, when plausible), with one
  /// warning naming the unit and why; the file is then read in that unit, as with unit_scale_m.
  /// Nothing plausible: the header's unit (the area check warns). false = the header's unit,
  /// metres if none.
  bool infer_units = true;
  /// Layer roles: glob patterns (case-insensitive for ASCII and Latin-1 letters, `*` and `?`)
  /// per role. A layer matching no pattern is ignored, unless no layer matches `wall_layers`: then
  /// every layer that has no other role and is not in `ignore_layers` holds walls (with a
  /// warning). Defaults cover common English, German and French CAD names. Entities on layer "0"
  /// inside a block take the layer of the INSERT that places them (the DXF rule), so door blocks
  /// drawn on layer 0 and inserted on A-DOOR are doors. Window layers close their openings like
  /// walls.
  std::vector<std::string> wall_layers = {
      "A-WALL*", "WALL*", "*WALLS*", "MAUER*", "0-WALL*", "*WAND*", "*WÄNDE*", "*WAENDE*",
      "MUR",     "MURS",  "MUR-*",   "MURS-*", "*-MURS*", "*MURO*", "*PARED*", "*CLOISON*"};
  std::vector<std::string> door_layers = {"A-DOOR*", "*DOOR*",  "*TÜR*",
                                          "*TUER*",  "*PORTE*", "*PUERTA*"};
  std::vector<std::string> window_layers = {"A-GLAZ*",   "WINDOW*",   "*WINDOWS*", "*FENSTER*",
                                            "*FENETRE*", "*FENÊTRE*", "*VENTANA*"};
  std::vector<std::string> stair_layers = {"STAIR*", "A-FLOR-STRS*", "*STAIRS*", "*TREPPE*",
                                           "*ESCALIER*"};
  std::vector<std::string> elevator_layers = {"ELEV*", "A-FLOR-EVTR*", "*LIFT*", "*AUFZUG*",
                                              "*ASCENSEUR*"};
  std::vector<std::string> text_layers = {"*"};  ///< TEXT/MTEXT on these layers name rooms.
  /// Room-boundary layers: closed polylines on them outline rooms (usage or area plans). The
  /// texts inside such an outline name the region that holds it; the outlines also serve the
  /// unit check (`infer_units`). They are never walls.
  std::vector<std::string> room_layers = {"*ROOM*",    "*RAUM*",   "*RÄUME*",  "*RAEUME*",
                                          "*SPACE*",   "A-AREA*",  "AREA*",    "*OFFICE*",
                                          "*MEETING*", "*LOCAUX*", "*ZIMMER*", "*NUTZUNG*"};
  /// Layers that are never walls, doors, windows, stairs or elevators, whatever the patterns
  /// above say (checked first): furniture, chairs, sanitary fixtures, equipment, dimensions,
  /// hatching, text, grids and axes, in English, German and French CAD usage. Texts on them name
  /// rooms only when the layer is also a text or annotation layer by name (*TEXT*, *ANNO*,
  /// *BESCHRIFT*, *NAME*, *IDEN*, *NUM*) and no dimension layer (*DIM*, *BEMA*, *COTA*, *COTE*).
  /// `[]` turns the exclusion off.
  std::vector<std::string> ignore_layers = {
      "*FURN*",    "*MÖBEL*",  "*MOEBEL*",    "*MOBIL*",     "*EINRICHT*", "*INVENTAR*", "*CHAIR*",
      "*STUHL*",   "*STÜHLE*", "*STUEHLE*",   "*SEAT*",      "*DESK*",     "*TABLE*",    "*TISCH*",
      "*SCHRANK*", "*EQUIP*",  "*SANIT*",     "*PLUMB*",     "*WC*",       "*TOILET*",   "*FIXT*",
      "*DIM*",     "*BEMA*",   "*COTA*",      "*COTE*",      "*HATCH*",    "*SCHRAFF*",  "*HACHUR*",
      "*PATT*",    "*TEXT*",   "*ANNO*",      "*BESCHRIFT*", "*GRID*",     "*ACHS*",     "*AXIS*",
      "*AXES*",    "*PATH*",   "*DEFPOINTS*", "*TITLE*",     "*OBJECT*",   "*OBJEKT*"};
  /// Block names (glob patterns, case-insensitive) that are door symbols wherever they are
  /// inserted: their layer-0 geometry is a door symbol even when the INSERT sits on a wall layer
  /// (a door block placed on A-WALL would otherwise draw its swing arc as a wall). Geometry on
  /// named layers inside keeps its layer's role. Empty: doors only by layer.
  std::vector<std::string> door_blocks = {"*DOOR*", "TUER*", "TUR*", "PORTE*"};
  /// Wall endpoints closer than this (m, > 0, < max_wall_gap_m) are merged, so walls that nearly
  /// touch meet. Default 0.01.
  double snap_tolerance_m = 0.01;
  /// A free wall end this close (m, >= 0) to another wall is joined to it, and facing collinear
  /// wall ends closer than `min_door_width_m` are closed as wall (too narrow for a door).
  /// Default 0.05.
  double max_wall_gap_m = 0.05;
  /// Door widths recognised (m, 0 < min < max): gaps between facing collinear wall ends (or wall
  /// solid end caps) of these widths become door chords, door swing arcs of these radii become
  /// doors. A portal is of kind "door" when a door symbol marks its gap (a swing arc, a door
  /// block, or any geometry on a door layer within a quarter width plus half a wall of the gap's
  /// middle); a bare gap, or a portal wider than `max_door_width_m`, is of kind "opening".
  double min_door_width_m = 0.5;
  double max_door_width_m = 2.5;
  /// Gaps between facing collinear wall ends wider than max_door_width_m and up to this (m, >=
  /// max_door_width_m) are closed by an "opening" chord (a passage between two spaces). Set it
  /// equal to max_door_width_m to leave wide gaps open (the spaces then merge). Default 4.0.
  double max_opening_width_m = 4.0;
  /// Walls drawn as closed outlines or as two face lines are at most this thick (m, > 0): faces
  /// narrower than this plus 5 cm (largest inscribed circle) lie inside a wall and are not
  /// regions; end caps up to this long are door jambs; the same gap in both face lines of a wall
  /// up to this thick is closed at its jambs and gets one portal along the wall's centre line, on
  /// the shared boundary of the two rooms. Default 0.6 (tested at 0.2, 0.4 and 0.6); raise it for
  /// thicker exterior walls, at the cost of dropping spaces narrower than it.
  double max_wall_thickness_m = 0.6;
  /// Faces smaller than this (m^2, >= 0) are not regions (wall solids, shafts).
  double min_region_area_m2 = 1.0;
  /// Furniture drawn on a wall layer: a connected piece of wall-layer geometry that touches no
  /// larger piece, is at most this long (m, bounding-box side, >= 0) and has no edge in line
  /// with a wall face within max_opening_width_m (a pier between two doors has) is dropped
  /// (desks, machines, pillars: their area belongs to the room around them). 0 = keep all.
  /// Default 2.5.
  double max_furniture_size_m = 2.5;
  /// Refuse drawings with more entities than this (> 0; after block expansion, each flattened arc
  /// counted once and each wall segment once more).
  int64_t max_entities = 2'000'000;
  /// Refuse coordinates (and radii, scale factors) whose magnitude exceeds this, in drawing units
  /// (> 0). Default 1e7.
  double max_abs_coordinate = 1e7;
  /// Same classification thresholds as RasterOptions.
  double min_corridor_elongation = 3.0;
  double max_corridor_width_m = 3.5;
  double min_hall_area_m2 = 80.0;

  /// Error naming the field, value and rule, or ok.
  core::Status Validate() const;
};

/// Counters of one conversion (the library keeps no clock: tools time the call).
struct SketchStats {
  int width_px = 0;  ///< Raster input size.
  int height_px = 0;
  int64_t entities = 0;  ///< DXF entities read (after block expansion).
  /// Raster inputs: the free space inside the building's footprint (RasterOptions::
  /// max_facade_gap_m), m^2, and how much of it lies in some region (pixel-exact: the label
  /// image). Laser fans into the open and space outside the building are not counted; unknown
  /// space is not free.
  double building_free_m2 = 0.0;
  double covered_free_m2 = 0.0;
  /// What the converter repaired so that the graph validates (each kind is also one warning):
  /// regions kept at pixel accuracy (raster) or split where they touched themselves (DXF),
  /// regions dropped, portals clipped to or dropped off their regions' shared boundary, and
  /// (raster) openings between regions that no straight portal crosses. All 0 on a plan the
  /// pipelines handle by construction.
  int repaired_regions = 0;
  int dropped_regions = 0;
  int clipped_portals = 0;
  int dropped_portals = 0;
  int openings_without_portal = 0;
};

/// The result of converting one floor plan.
struct SketchResult {
  /// One floor (id "f0" unless set by the caller), its regions and portals.
  graph::RegionGraph graph;
  /// Raster inputs only: the label image, same size as the input image.
  LabelImage labels;
  /// Things the user should know but that did not stop the conversion (implausible areas, ...).
  std::vector<std::string> warnings;
  SketchStats stats;
};

/// Converts a raster plan (image or map_server YAML). Errors: unreadable / not an image /
/// truncated / empty / too large (checked before decoding) / no resolution / all one colour /
/// no enclosed region.
core::Result<SketchResult> RasterToGraph(const std::string& path, const RasterOptions& options);

/// Converts an ASCII DXF sketch (read with dxflib, after our own structural check) into one floor
/// "f0" (frame kind "dxf", unit_scale_m as used). Model space only; INSERTs are expanded (nested,
/// scaled, rotated, mirrored, MINSERT arrays); arcs and bulges are flattened with chord error
/// <= 1 cm. The unit is `unit_scale_m`, else `$INSUNITS` checked against the drawing's sizes
/// (DxfOptions::infer_units). Wall-layer geometry (centre lines or closed wall outlines; not
/// ignored layers, not furniture by shape, not door swings) plus door chords (facing wall ends or
/// end caps of door width, door swing arcs, door blocks, door-marker lines) form a planar
/// arrangement (CGAL, exact); its bounded faces that are large enough and not inside a wall are
/// the regions (outer ring CCW, holes CW, metres); a chord between two regions is a portal (door
/// when a door symbol marks it, else opening; opening too when wider than max_door_width_m).
/// TEXT/MTEXT inside a region (or inside the room outline whose centre lies in it), joined in
/// reading order, name it; closed stair / elevator outlines set the kind, else ClassifyByShape.
/// The graph then passes graph::ValidateGraph: what fails is repaired (self-touching polygons
/// split, holes not inside dropped, portals clipped to the shared boundary) or dropped, with a
/// warning. Ids by graph::AssignStableIds. Warnings (one line per kind, with a count): the unit
/// chosen and why, walls taken from layers of no role, furniture by shape, repairs, implausible
/// room areas for the unit, regions holding several room outlines, undefined blocks.
/// Errors (kBadInput, naming the file and where known the line): unreadable file, not DXF (binary
/// data, other file types, no leading 0 / SECTION, non-integer group codes, over-long lines),
/// non-numeric / non-finite / huge coordinates (naming entity and layer), inconsistent vertex
/// counts, recursive blocks, too many entities, no wall layer (listing the layers), no enclosed
/// region. Deterministic.
core::Result<SketchResult> DxfToGraph(const std::string& path, const DxfOptions& options);

/// True if `path`'s extension is .dxf (case-insensitive).
bool IsDxfPath(const std::string& path);

}  // namespace sketchnav::sketch
