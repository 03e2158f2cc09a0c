#pragma once
/// @file
/// Layer roles of the DXF pipeline: which CAD layers hold walls, doors, windows, stairs, elevators
/// and room-name texts. Roles are lists of glob patterns matched case-insensitively against layer
/// names (formats/layers.md describes the `--layers roles.yaml` file).

#include <string>
#include <vector>

#include "sketchnav/core/status.hpp"
#include "sketchnav/sketch/sketch.hpp"

namespace sketchnav::sketch {

/// True if `name` matches the glob `pattern`: `*` matches any run of characters (also none), `?`
/// exactly one byte, everything else itself; ASCII letters and the Latin-1 letters of UTF-8
/// (Ä/ä, É/é, ...) compare case-insensitively.
bool LayerGlobMatch(const std::string& pattern, const std::string& name);

/// True if `name` matches any of `patterns`.
bool LayerMatchesAny(const std::vector<std::string>& patterns, const std::string& name);

/// Reads a roles file (formats/layers.md) and returns `base` with the roles it lists replaced:
///
///     walls: [A-WALL, "WALL*"]
///     doors: [A-DOOR]
///     windows: [A-GLAZ*]
///     stairs: [STAIRS]
///     elevators: [LIFT*]
///     texts: [A-ANNO-RMNM]
///     rooms: [A-AREA, Raumpolygon]   # closed room outlines (DxfOptions::room_layers)
///     ignore: ["*FURN*"]             # never walls, doors, ... (DxfOptions::ignore_layers)
///     door_blocks: ["*DOOR*"]   # block names, not layers (DxfOptions::door_blocks)
///
/// Every key is optional; a key that is present replaces that role's whole list (an empty list
/// `[]` disables the role). Errors (kBadInput, naming the file and key): unreadable or invalid
/// YAML, a document that is not a map, an unknown key, a value that is not a list of non-empty
/// strings.
core::Result<DxfOptions> LoadLayerRoles(const std::string& yaml_path, DxfOptions base);

}  // namespace sketchnav::sketch
