#pragma once
// Private to lib/sketch: reading a DXF file into flattened model-space shapes in metres.
// dxflib types stay in dxf_read.cpp.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sketchnav/core/geometry.hpp"
#include "sketchnav/core/status.hpp"

namespace sketchnav::sketch::dxf {

/// One drawing primitive after block expansion, in metres (model space times the unit scale).
struct Shape {
  std::string layer;   ///< Effective layer (layer-0 entities inside blocks take the INSERT's).
  std::string entity;  ///< DXF entity type: LINE, POLYLINE, ARC, CIRCLE, SPLINE, ELLIPSE, HATCH.
  std::vector<core::Vec2> points;  ///< Vertices; arcs and bulges flattened (chord error bound).
  bool closed = false;             ///< Closed polylines and circles: last vertex joins the first.
  /// ARC entities: centre and the two end points (after the transform, so mirroring is applied).
  bool is_arc = false;
  core::Vec2 arc_center = core::Vec2::Zero();
  core::Vec2 arc_start = core::Vec2::Zero();
  core::Vec2 arc_end = core::Vec2::Zero();
  /// Id (>= 0) of the outermost INSERT on a door layer (or of a door block) this shape comes
  /// from, or -1.
  int door_insert = -1;
  /// Layer-0 geometry of a block whose name marks it as a door (ReadOptions::is_door_block): a
  /// door symbol even when the INSERT sits on a wall layer.
  bool door_symbol = false;
};

/// A TEXT or MTEXT after block expansion, formatting codes stripped.
struct Text {
  std::string layer;
  std::string text;
  core::Vec2 position = core::Vec2::Zero();  ///< Metres.
};

struct ReadOptions {
  double unit_scale_m = 0.0;       ///< 0 = from $INSUNITS.
  int64_t max_entities = 2'000'000;
  double max_abs_coordinate = 1e7;  ///< Drawing units.
  double chord_tolerance_m = 0.01;  ///< Arc flattening.
  /// Layers whose INSERTs are door symbols.
  std::function<bool(const std::string&)> is_door_layer;
  /// Block names that are door symbols wherever they are inserted (may be empty: none).
  std::function<bool(const std::string&)> is_door_block;
  /// Shapes on layers for which this is false are counted but not kept.
  std::function<bool(const std::string&)> keep_layer;
};

struct Drawing {
  std::vector<Shape> shapes;
  std::vector<Text> texts;
  /// Every effective layer that carries at least one entity, sorted.
  std::vector<std::string> layers;
  int insunits = -1;          ///< $INSUNITS, -1 if absent.
  double unit_scale_m = 1.0;  ///< What was used.
  int64_t entities = 0;       ///< After block expansion.
  std::vector<std::string> warnings;
};

/// Checks that `bytes` look like an ASCII DXF (starts with 0 / SECTION after whitespace, text
/// only, group codes are integers, lines of at most 1023 characters, every real number in
/// ENTITIES and BLOCKS finite and within max_abs_coordinate, counts consistent). Errors carry the
/// 1-based line but no file name.
core::Status CheckDxfText(const std::string& bytes, const ReadOptions& options);

/// Checks (CheckDxfText), parses with dxflib and expands blocks. Errors name `path`.
core::Result<Drawing> ReadDxf(const std::string& path, const std::string& bytes,
                              const ReadOptions& options);

/// Metres per drawing unit of an $INSUNITS code; 0 if unknown or unitless.
double InsunitsToMetres(int code);

/// Points along a (rational) B-spline of `degree` (clamped to 1..control-1) with `knots`
/// (control + degree + 1 non-decreasing values; otherwise clamped uniform knots are used) and
/// `weights` (one per control point, > 0; otherwise all 1), from its first to its last parameter,
/// by de Boor's algorithm, refined until every chord's midpoint parameter lies within `tol` of the
/// chord (at most 1024 chords per quarter knot span). Units of the control points.
std::vector<core::Vec2> FlattenBSpline(int degree, std::vector<double> knots,
                                       const std::vector<core::Vec2>& control,
                                       std::vector<double> weights, double tol);
/// A SPLINE given by fit points only: a C1 piecewise-cubic (Hermite, chord-length parameters,
/// central-difference tangents) through the points, 8 chords per span. An approximation of the
/// CAD program's interpolating spline: it passes through every fit point.
std::vector<core::Vec2> FlattenFitPoints(const std::vector<core::Vec2>& fit);

/// MTEXT content without formatting codes: \P and \~ become spaces, {\fArial|b1;x} -> x,
/// \S1^2; -> 1/2, \\ \{ \} -> \ { }, \U+00B2 -> UTF-8; whitespace runs collapsed and trimmed.
std::string StripMText(const std::string& raw);
/// TEXT content: %%c %%d %%p -> the diameter, degree and plus-minus signs, %%u %%o dropped, %%%
/// -> %; trimmed.
std::string StripText(const std::string& raw);
/// `s` if it is valid UTF-8, else its bytes read as Latin-1 and re-encoded as UTF-8.
std::string ToUtf8(const std::string& s);

}  // namespace sketchnav::sketch::dxf
