// Layer-role globs and the `--layers roles.yaml` reader (formats/layers.md).

#include "sketchnav/sketch/dxf_layers.hpp"

#include <cctype>
#include <utility>

#include "sketchnav/core/json_util.hpp"

namespace sketchnav::sketch {
namespace {

// Lower case of ASCII letters and of the upper-case Latin-1 letters in UTF-8 (U+00C0..U+00DE
// without U+00D7, i.e. 0xC3 0x80..0x9E -> 0xC3 0xA0..0xBE), so that "WÄNDE" matches "*wände*".
std::string Fold(const std::string& s) {
  std::string out = s;
  for (size_t i = 0; i < out.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(out[i]);
    if (c < 0x80) {
      out[i] = static_cast<char>(std::tolower(c));
    } else if (c == 0xC3 && i + 1 < out.size()) {
      const unsigned char n = static_cast<unsigned char>(out[i + 1]);
      if (n >= 0x80 && n <= 0x9E && n != 0x97) out[i + 1] = static_cast<char>(n + 0x20);
      ++i;
    }
  }
  return out;
}

// Reads one role: a YAML sequence of non-empty strings.
core::Result<std::vector<std::string>> ReadPatterns(const YAML::Node& node,
                                                    const std::string& key) {
  if (!node.IsSequence()) {
    return core::BadInput(key + ": expected a list of layer patterns, e.g. " + key +
                          ": [A-WALL, \"WALL*\"]");
  }
  std::vector<std::string> out;
  for (size_t i = 0; i < node.size(); ++i) {
    const std::string where = key + "[" + std::to_string(i) + "]";
    if (!node[i].IsScalar()) return core::BadInput(where + ": expected a layer name or pattern");
    std::string value = node[i].Scalar();
    if (value.empty()) return core::BadInput(where + ": empty layer pattern");
    out.push_back(std::move(value));
  }
  return out;
}

}  // namespace

bool LayerGlobMatch(const std::string& pattern_in, const std::string& name_in) {
  const std::string pattern = Fold(pattern_in);
  const std::string name = Fold(name_in);
  // Iterative wildcard matching with one backtrack point (the last '*'): O(|p| * |n|) worst case.
  size_t p = 0;
  size_t n = 0;
  size_t star = std::string::npos;
  size_t star_n = 0;
  while (n < name.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == name[n])) {
      ++p;
      ++n;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      star_n = n;
    } else if (star != std::string::npos) {
      p = star + 1;
      n = ++star_n;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

bool LayerMatchesAny(const std::vector<std::string>& patterns, const std::string& name) {
  for (const std::string& pattern : patterns) {
    if (LayerGlobMatch(pattern, name)) return true;
  }
  return false;
}

core::Result<DxfOptions> LoadLayerRoles(const std::string& yaml_path, DxfOptions base) {
  SKETCHNAV_ASSIGN_OR_RETURN(YAML::Node root, core::LoadYamlFile(yaml_path));
  if (root.IsNull()) return base;  // An empty file changes nothing.
  auto map = core::YamlMap::Make(root, "");
  if (!map.ok()) return map.status().WithFile(yaml_path);
  const std::pair<const char*, std::vector<std::string>*> roles[] = {
      {"walls", &base.wall_layers},         {"doors", &base.door_layers},
      {"windows", &base.window_layers},     {"stairs", &base.stair_layers},
      {"elevators", &base.elevator_layers}, {"texts", &base.text_layers},
      {"rooms", &base.room_layers},         {"ignore", &base.ignore_layers},
      {"door_blocks", &base.door_blocks}};
  for (const auto& [key, target] : roles) {
    YAML::Node node = map->Find(key);
    if (!node) continue;
    auto patterns = ReadPatterns(node, key);
    if (!patterns.ok()) return patterns.status().WithFile(yaml_path, node.Mark().line + 1);
    *target = std::move(patterns).value();
  }
  core::Status finish = map->Finish();
  if (!finish.ok()) {
    return core::BadInput(
               finish.message() +
               " (known keys: walls, doors, windows, stairs, elevators, texts, rooms, ignore, "
               "door_blocks)")
        .WithFile(yaml_path);
  }
  return base;
}

}  // namespace sketchnav::sketch
