#pragma once
/// @file
/// Reading and writing region graphs as JSON (`formats/region_graph.md`,
/// `formats/region_graph.schema.json`): `"format": "sketchnav.region_graph"`, `"version": 1`.
///
/// Reading is strict: every object's keys are checked and an unknown key is an error naming its
/// path (`regions[2].polygon.outr: unknown key`). Reading checks structure and types only; the
/// geometric and topological rules are `ValidateGraph`'s (validate.hpp).
///
/// Writing is deterministic: the same graph gives the same bytes. Lengths and coordinates are
/// rounded to 1e-6 m (areas to 1e-6 m^2) and angles to 1e-9 rad before writing, so files stay
/// readable and write -> read -> write reproduces the bytes exactly.

#include <cstdint>
#include <string>

#include "sketchnav/core/json_util.hpp"
#include "sketchnav/core/status.hpp"
#include "sketchnav/graph/region_graph.hpp"

namespace sketchnav::graph {

/// The `"format"` value of a region graph file.
inline constexpr const char* kGraphFormat = "sketchnav.region_graph";
/// The only `"version"` this code reads and writes.
inline constexpr int kGraphVersion = 1;
/// ReadGraphFile refuses files larger than this (bytes).
inline constexpr uint64_t kMaxGraphFileBytes = 256ull << 20;

/// The JSON document of `graph` (rounded as described in the file comment). Deterministic.
core::Json GraphToJson(const RegionGraph& graph);

/// Parses a graph document. `source` (a file name, or "" ) is attached to errors as their file.
/// Errors: not an object, wrong `format` or `version`, missing or mistyped fields, unknown keys,
/// unknown kind strings, non-finite numbers; each names the JSON path of the offending item.
/// Optional fields and their defaults: floors[].name (= id), floors[].frame (an empty raster
/// frame), regions[].name (= id), regions[].polygon.holes ([]), regions[].area_m2 (the polygon's
/// area), portals[].floors (the floors of its regions), walls ([]).
core::Result<RegionGraph> GraphFromJson(const core::Json& json, const std::string& source);

/// Reads and parses a graph file (at most kMaxGraphFileBytes). Errors name the file.
core::Result<RegionGraph> ReadGraphFile(const std::string& path);

/// The file text of `graph`: GraphToJson dumped with 2-space indentation and a final newline.
std::string WriteGraphJson(const RegionGraph& graph);

/// Rounds a length (m) or area (m^2) to 1e-6, and -0 to 0: the precision graph files keep.
double RoundMetres(double v);
/// Rounds an angle (rad) to 1e-9.
double RoundRadians(double v);

}  // namespace sketchnav::graph
