#pragma once
/// @file
/// Strict readers for JSON objects (nlohmann) and YAML maps (yaml-cpp): every field is read with
/// its type checked, and `Finish()` rejects keys nobody asked for, naming the key's path
/// (`regions[3].polygon`), so a misspelt option is an error rather than a silently used default.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "sketchnav/core/status.hpp"

namespace sketchnav::core {

using Json = nlohmann::ordered_json;

/// Parses JSON text; errors name `source` (a file name) and the byte offset.
Result<Json> ParseJson(const std::string& text, const std::string& source);
/// Serialises with 2-space indentation and a trailing newline. Numbers are written with the
/// shortest round-trip representation (nlohmann's), so output is byte-stable.
std::string DumpJson(const Json& j);

/// Reads the fields of one JSON object. `path` is the object's location, for messages.
class JsonObject {
 public:
  /// Fails if `j` is not an object.
  static Result<JsonObject> Make(const Json& j, std::string path);

  bool Has(const std::string& key) const;
  /// A required field of any type.
  Result<const Json*> Get(const std::string& key);
  /// An optional field of any type; nullptr when absent.
  const Json* Find(const std::string& key);

  Result<double> Number(const std::string& key);  ///< Required finite number.
  Result<double> Number(const std::string& key, double fallback);
  Result<int64_t> Integer(const std::string& key);
  Result<std::string> String(const std::string& key);
  Result<std::string> String(const std::string& key, const std::string& fallback);
  Result<bool> Bool(const std::string& key, bool fallback);

  /// "path.key" (or "key" at the root).
  std::string PathOf(const std::string& key) const;
  const std::string& path() const { return path_; }
  /// Error if the object has keys that no accessor asked for.
  Status Finish() const;

 private:
  JsonObject(const Json& j, std::string path) : json_(&j), path_(std::move(path)) {}
  const Json* json_;
  std::string path_;
  std::set<std::string> used_;
};

/// Reads a JSON array of [x, y] pairs (finite numbers).
Result<std::vector<Eigen::Vector2d>> JsonPoints(const Json& j, const std::string& path);
/// Reads a JSON [x, y] pair.
Result<Eigen::Vector2d> JsonPoint(const Json& j, const std::string& path);
/// Writes [x, y].
Json PointJson(const Eigen::Vector2d& p);

/// Loads a YAML file (bounded size); errors carry the file and line.
Result<YAML::Node> LoadYamlFile(const std::string& path);

/// Reads the fields of one YAML map, like JsonObject.
class YamlMap {
 public:
  static Result<YamlMap> Make(const YAML::Node& node, std::string path);

  bool Has(const std::string& key) const;
  /// A required entry; error naming the key if absent.
  Result<YAML::Node> Get(const std::string& key);
  /// An optional entry; a null node when absent.
  YAML::Node Find(const std::string& key);

  Result<double> Number(const std::string& key);
  Result<double> Number(const std::string& key, double fallback);
  Result<std::string> String(const std::string& key);
  Result<std::string> String(const std::string& key, const std::string& fallback);
  Result<bool> Bool(const std::string& key, bool fallback);

  std::string PathOf(const std::string& key) const;
  Status Finish() const;

 private:
  YamlMap(YAML::Node node, std::string path) : node_(std::move(node)), path_(std::move(path)) {}
  YAML::Node node_;
  std::string path_;
  std::set<std::string> used_;
};

/// A YAML scalar as a finite double; `path` names it in errors.
Result<double> YamlNumber(const YAML::Node& node, const std::string& path);
/// A YAML sequence of numbers.
Result<std::vector<double>> YamlNumbers(const YAML::Node& node, const std::string& path);

}  // namespace sketchnav::core
