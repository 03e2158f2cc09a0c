#include "sketchnav/core/json_util.hpp"

#include <cmath>

#include "sketchnav/core/file_io.hpp"

namespace sketchnav::core {

namespace {
std::string JoinPath(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
constexpr uint64_t kMaxYamlBytes = 16ull << 20;
}  // namespace

Result<Json> ParseJson(const std::string& text, const std::string& source) {
  try {
    return Json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // parse_error for malformed text, out_of_range for a number beyond double ("1e999"): both
    // are the file's fault.
    return BadInput(std::string("not valid JSON: ") + e.what()).WithFile(source);
  }
}

std::string DumpJson(const Json& j) { return j.dump(2) + "\n"; }

Result<JsonObject> JsonObject::Make(const Json& j, std::string path) {
  if (!j.is_object()) {
    return BadInput((path.empty() ? std::string("document") : path) + ": expected an object");
  }
  return JsonObject(j, std::move(path));
}

bool JsonObject::Has(const std::string& key) const { return json_->contains(key); }

std::string JsonObject::PathOf(const std::string& key) const { return JoinPath(path_, key); }

const Json* JsonObject::Find(const std::string& key) {
  auto it = json_->find(key);
  if (it == json_->end()) return nullptr;
  used_.insert(key);
  return &*it;
}

Result<const Json*> JsonObject::Get(const std::string& key) {
  const Json* j = Find(key);
  if (j == nullptr) return BadInput(PathOf(key) + ": missing");
  return j;
}

Result<double> JsonObject::Number(const std::string& key) {
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* j, Get(key));
  if (!j->is_number()) return BadInput(PathOf(key) + ": expected a number");
  const double v = j->get<double>();
  if (!std::isfinite(v)) return BadInput(PathOf(key) + ": not a finite number");
  return v;
}

Result<double> JsonObject::Number(const std::string& key, double fallback) {
  if (!Has(key)) return fallback;
  return Number(key);
}

Result<int64_t> JsonObject::Integer(const std::string& key) {
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* j, Get(key));
  if (!j->is_number_integer()) return BadInput(PathOf(key) + ": expected an integer");
  return j->get<int64_t>();
}

Result<std::string> JsonObject::String(const std::string& key) {
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* j, Get(key));
  if (!j->is_string()) return BadInput(PathOf(key) + ": expected a string");
  return j->get<std::string>();
}

Result<std::string> JsonObject::String(const std::string& key, const std::string& fallback) {
  if (!Has(key)) return fallback;
  return String(key);
}

Result<bool> JsonObject::Bool(const std::string& key, bool fallback) {
  const Json* j = Find(key);
  if (j == nullptr) return fallback;
  if (!j->is_boolean()) return BadInput(PathOf(key) + ": expected true or false");
  return j->get<bool>();
}

Status JsonObject::Finish() const {
  for (auto it = json_->begin(); it != json_->end(); ++it) {
    if (used_.count(it.key()) == 0) return BadInput(PathOf(it.key()) + ": unknown key");
  }
  return Status::Ok();
}

Result<Eigen::Vector2d> JsonPoint(const Json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number()) {
    return BadInput(path + ": expected [x, y]");
  }
  const Eigen::Vector2d p(j[0].get<double>(), j[1].get<double>());
  if (!p.allFinite()) return BadInput(path + ": not finite");
  return p;
}

Result<std::vector<Eigen::Vector2d>> JsonPoints(const Json& j, const std::string& path) {
  if (!j.is_array()) return BadInput(path + ": expected an array of [x, y]");
  std::vector<Eigen::Vector2d> out;
  out.reserve(j.size());
  for (size_t i = 0; i < j.size(); ++i) {
    SKETCHNAV_ASSIGN_OR_RETURN(Eigen::Vector2d p, JsonPoint(j[i], path + "[" + std::to_string(i) + "]"));
    out.push_back(p);
  }
  return out;
}

Json PointJson(const Eigen::Vector2d& p) { return Json::array({p.x(), p.y()}); }

Result<YAML::Node> LoadYamlFile(const std::string& path) {
  SKETCHNAV_ASSIGN_OR_RETURN(std::string text, ReadFile(path, kMaxYamlBytes));
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return BadInput("not valid YAML: " + e.msg).WithFile(path, e.mark.line >= 0 ? e.mark.line + 1 : 0);
  }
}

Result<YamlMap> YamlMap::Make(const YAML::Node& node, std::string path) {
  if (!node.IsMap()) {
    return BadInput((path.empty() ? std::string("document") : path) + ": expected a map of keys");
  }
  return YamlMap(node, std::move(path));
}

bool YamlMap::Has(const std::string& key) const { return static_cast<bool>(node_[key]); }

std::string YamlMap::PathOf(const std::string& key) const { return JoinPath(path_, key); }

YAML::Node YamlMap::Find(const std::string& key) {
  YAML::Node n = node_[key];
  if (n) used_.insert(key);
  return n;
}

Result<YAML::Node> YamlMap::Get(const std::string& key) {
  YAML::Node n = Find(key);
  if (!n) return BadInput(PathOf(key) + ": missing");
  return n;
}

Result<double> YamlNumber(const YAML::Node& node, const std::string& path) {
  if (!node.IsScalar()) return BadInput(path + ": expected a number");
  double v = 0.0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    return BadInput(path + ": expected a number, got \"" + node.Scalar() + "\"");
  }
  if (!std::isfinite(v)) return BadInput(path + ": not a finite number");
  return v;
}

Result<std::vector<double>> YamlNumbers(const YAML::Node& node, const std::string& path) {
  if (!node.IsSequence()) return BadInput(path + ": expected a list of numbers");
  std::vector<double> out;
  for (size_t i = 0; i < node.size(); ++i) {
    SKETCHNAV_ASSIGN_OR_RETURN(double v, YamlNumber(node[i], path + "[" + std::to_string(i) + "]"));
    out.push_back(v);
  }
  return out;
}

Result<double> YamlMap::Number(const std::string& key) {
  SKETCHNAV_ASSIGN_OR_RETURN(YAML::Node n, Get(key));
  return YamlNumber(n, PathOf(key));
}

Result<double> YamlMap::Number(const std::string& key, double fallback) {
  if (!Has(key)) return fallback;
  return Number(key);
}

Result<std::string> YamlMap::String(const std::string& key) {
  SKETCHNAV_ASSIGN_OR_RETURN(YAML::Node n, Get(key));
  if (!n.IsScalar()) return BadInput(PathOf(key) + ": expected a string");
  return n.Scalar();
}

Result<std::string> YamlMap::String(const std::string& key, const std::string& fallback) {
  if (!Has(key)) return fallback;
  return String(key);
}

Result<bool> YamlMap::Bool(const std::string& key, bool fallback) {
  YAML::Node n = Find(key);
  if (!n) return fallback;
  if (!n.IsScalar()) return BadInput(PathOf(key) + ": expected true or false");
  const std::string& s = n.Scalar();
  // map_server writes `negate: 0`; accept 0/1 next to YAML's booleans.
  if (s == "true" || s == "True" || s == "yes" || s == "1") return true;
  if (s == "false" || s == "False" || s == "no" || s == "0") return false;
  return BadInput(PathOf(key) + ": expected true or false, got \"" + s + "\"");
}

Status YamlMap::Finish() const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string("?");
    if (used_.count(key) == 0) return BadInput(PathOf(key) + ": unknown key");
  }
  return Status::Ok();
}

}  // namespace sketchnav::core
