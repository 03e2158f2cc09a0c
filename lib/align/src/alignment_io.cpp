#include "sketchnav/align/alignment_io.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "sketchnav/core/file_io.hpp"
#include "sketchnav/core/format.hpp"
#include "sketchnav/graph/io.hpp"

namespace sketchnav::align {

using core::BadInput;
using core::Json;
using core::JsonObject;
using core::Result;
using core::Status;
using graph::RoundMetres;
using graph::RoundRadians;

double RoundSignificant(double v, int digits) {
  if (!std::isfinite(v) || v == 0.0) return v == 0.0 ? 0.0 : v;
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*e", digits - 1, v);
  const double r = std::strtod(buf, nullptr);
  return r == 0.0 ? 0.0 : r;
}

std::vector<std::string> ParameterNames(AlignMode mode) {
  switch (mode) {
    case AlignMode::kSe2:
      return {"x_m", "y_m", "yaw_rad"};
    case AlignMode::kSim2:
      return {"x_m", "y_m", "yaw_rad", "scale"};
    case AlignMode::kXyzYaw:
      return {"x_m", "y_m", "z_m", "yaw_rad"};
  }
  return {"x_m", "y_m", "yaw_rad"};
}

Eigen::Matrix4d PoseMatrix(double x_m, double y_m, double z_m, double yaw_rad, double scale) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  const double c = std::cos(yaw_rad);
  const double s = std::sin(yaw_rad);
  T(0, 0) = scale * c;
  T(0, 1) = -scale * s;
  T(1, 0) = scale * s;
  T(1, 1) = scale * c;
  T(0, 3) = x_m;
  T(1, 3) = y_m;
  T(2, 3) = z_m;
  return T;
}

namespace {

// Rotation and scale entries are dimensionless (1e-9), the translation column is metres (1e-6).
Json MatrixOut(const Eigen::Matrix4d& T) {
  Json rows = Json::array();
  for (int r = 0; r < 4; ++r) {
    Json row = Json::array();
    for (int c = 0; c < 4; ++c) {
      row.push_back(c == 3 && r < 3 ? RoundMetres(T(r, c)) : RoundRadians(T(r, c)));
    }
    rows.push_back(row);
  }
  return rows;
}

Json EstimateOut(const AlignmentEstimate& e, AlignMode mode) {
  Json j;
  j["T_sketch_cloud"] = MatrixOut(e.T_sketch_cloud);
  Json pose;
  pose["x_m"] = RoundMetres(e.x_m);
  pose["y_m"] = RoundMetres(e.y_m);
  if (mode == AlignMode::kXyzYaw) pose["z_m"] = RoundMetres(e.z_m);
  pose["yaw_rad"] = RoundRadians(e.yaw_rad);
  // Derived from the rounded radians, so that a re-read file gives the same degrees.
  pose["yaw_deg"] = RoundMetres(RoundRadians(e.yaw_rad) * 180.0 / M_PI);
  if (mode == AlignMode::kSim2) pose["scale"] = RoundRadians(e.scale);
  j["pose"] = pose;
  j["fitness"] = RoundRadians(e.fitness);
  j["inlier_rmse_m"] = RoundMetres(e.inlier_rmse_m);
  const std::vector<std::string> names = ParameterNames(mode);
  const auto n = static_cast<Eigen::Index>(names.size());
  SKETCHNAV_CHECK(e.covariance.size() == 0 || (e.covariance.rows() == n && e.covariance.cols() == n));
  Json cov;
  cov["parameters"] = names;
  Json rows = Json::array();
  for (Eigen::Index r = 0; r < e.covariance.rows(); ++r) {
    Json row = Json::array();
    for (Eigen::Index c = 0; c < e.covariance.cols(); ++c) {
      row.push_back(RoundSignificant(e.covariance(r, c), 9));
    }
    rows.push_back(row);
  }
  cov["matrix"] = rows;
  j["covariance"] = cov;
  return j;
}

std::string Idx(const std::string& path, size_t i) { return path + "[" + std::to_string(i) + "]"; }

Result<Eigen::Matrix4d> MatrixIn(const Json& j, const std::string& path) {
  if (!j.is_array() || j.size() != 4) return BadInput(path + ": expected 4 rows of 4 numbers");
  Eigen::Matrix4d T;
  for (size_t r = 0; r < 4; ++r) {
    const Json& row = j[r];
    if (!row.is_array() || row.size() != 4) {
      return BadInput(Idx(path, r) + ": expected 4 numbers");
    }
    for (size_t c = 0; c < 4; ++c) {
      if (!row[c].is_number() || !std::isfinite(row[c].get<double>())) {
        return BadInput(Idx(Idx(path, r), c) + ": expected a finite number");
      }
      T(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = row[c].get<double>();
    }
  }
  return T;
}

Result<AlignmentEstimate> EstimateIn(const Json& j, const std::string& path, AlignMode mode) {
  SKETCHNAV_ASSIGN_OR_RETURN(JsonObject o, JsonObject::Make(j, path));
  AlignmentEstimate e;
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* m, o.Get("T_sketch_cloud"));
  SKETCHNAV_ASSIGN_OR_RETURN(e.T_sketch_cloud, MatrixIn(*m, o.PathOf("T_sketch_cloud")));
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* pj, o.Get("pose"));
  SKETCHNAV_ASSIGN_OR_RETURN(JsonObject p, JsonObject::Make(*pj, o.PathOf("pose")));
  SKETCHNAV_ASSIGN_OR_RETURN(e.x_m, p.Number("x_m"));
  SKETCHNAV_ASSIGN_OR_RETURN(e.y_m, p.Number("y_m"));
  if (mode == AlignMode::kXyzYaw) {
    SKETCHNAV_ASSIGN_OR_RETURN(e.z_m, p.Number("z_m"));
  }
  SKETCHNAV_ASSIGN_OR_RETURN(e.yaw_rad, p.Number("yaw_rad"));
  SKETCHNAV_ASSIGN_OR_RETURN(const double yaw_deg, p.Number("yaw_deg"));
  if (!(std::abs(yaw_deg - e.yaw_rad * 180.0 / M_PI) <= 1e-5)) {
    return BadInput(p.PathOf("yaw_deg") + " = " + core::FormatNumber(yaw_deg) +
                    ": disagrees with yaw_rad = " + core::FormatNumber(e.yaw_rad));
  }
  if (mode == AlignMode::kSim2) {
    SKETCHNAV_ASSIGN_OR_RETURN(e.scale, p.Number("scale"));
    if (!(e.scale > 0.0)) {
      return BadInput(p.PathOf("scale") + " = " + core::FormatNumber(e.scale) + ": must be > 0");
    }
  }
  SKETCHNAV_RETURN_IF_ERROR(p.Finish());
  const Eigen::Matrix4d expect = PoseMatrix(e.x_m, e.y_m, e.z_m, e.yaw_rad, e.scale);
  const double diff = (expect - e.T_sketch_cloud).cwiseAbs().maxCoeff();
  if (!(diff <= 1e-5)) {
    return BadInput(o.PathOf("T_sketch_cloud") + ": disagrees with " + o.PathOf("pose") +
                    " by " + core::FormatNumber(diff) + " (limit 1e-05)");
  }
  SKETCHNAV_ASSIGN_OR_RETURN(e.fitness, o.Number("fitness"));
  if (!(e.fitness >= 0.0 && e.fitness <= 1.0)) {
    return BadInput(o.PathOf("fitness") + " = " + core::FormatNumber(e.fitness) +
                    ": must be in [0, 1]");
  }
  SKETCHNAV_ASSIGN_OR_RETURN(e.inlier_rmse_m, o.Number("inlier_rmse_m"));
  if (!(e.inlier_rmse_m >= 0.0)) {
    return BadInput(o.PathOf("inlier_rmse_m") + " = " + core::FormatNumber(e.inlier_rmse_m) +
                    ": must be >= 0");
  }
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* cj, o.Get("covariance"));
  SKETCHNAV_ASSIGN_OR_RETURN(JsonObject c, JsonObject::Make(*cj, o.PathOf("covariance")));
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* names, c.Get("parameters"));
  const std::vector<std::string> expect_names = ParameterNames(mode);
  if (*names != Json(expect_names)) {
    return BadInput(c.PathOf("parameters") + " = " + names->dump() + ": must be " +
                    Json(expect_names).dump() + " for mode " + ToString(mode));
  }
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* rows, c.Get("matrix"));
  const std::string mpath = c.PathOf("matrix");
  const size_t n = expect_names.size();
  if (!rows->is_array() || (!rows->empty() && rows->size() != n)) {
    return BadInput(mpath + ": expected [] or " + std::to_string(n) + " rows of " +
                    std::to_string(n) + " numbers");
  }
  if (!rows->empty()) {
    e.covariance.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    for (size_t r = 0; r < n; ++r) {
      const Json& row = (*rows)[r];
      if (!row.is_array() || row.size() != n) {
        return BadInput(Idx(mpath, r) + ": expected " + std::to_string(n) + " numbers");
      }
      for (size_t k = 0; k < n; ++k) {
        if (!row[k].is_number() || !std::isfinite(row[k].get<double>())) {
          return BadInput(Idx(Idx(mpath, r), k) + ": expected a finite number");
        }
        e.covariance(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(k)) =
            row[k].get<double>();
      }
    }
  }
  SKETCHNAV_RETURN_IF_ERROR(c.Finish());
  SKETCHNAV_RETURN_IF_ERROR(o.Finish());
  return e;
}

bool IsSha256(const std::string& s) {
  if (s.size() != 64) return false;
  for (char ch : s) {
    if (!((ch >= '0' && ch <= '9') || (ch >= 'a' && ch <= 'f'))) return false;
  }
  return true;
}

Result<SourceFile> SourceIn(JsonObject& o) {
  SourceFile f;
  SKETCHNAV_ASSIGN_OR_RETURN(f.file, o.String("file"));
  SKETCHNAV_ASSIGN_OR_RETURN(f.sha256, o.String("sha256"));
  if (!IsSha256(f.sha256)) {
    return BadInput(o.PathOf("sha256") + " = \"" + f.sha256 +
                    "\": expected 64 lowercase hex digits");
  }
  return f;
}

Result<bool> RequiredBool(JsonObject& o, const std::string& key) {
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* j, o.Get(key));
  if (!j->is_boolean()) return BadInput(o.PathOf(key) + ": expected true or false");
  return j->get<bool>();
}

Result<std::size_t> Count(JsonObject& o, const std::string& key) {
  SKETCHNAV_ASSIGN_OR_RETURN(const int64_t v, o.Integer(key));
  if (v < 0) return BadInput(o.PathOf(key) + " = " + std::to_string(v) + ": must be >= 0");
  return static_cast<std::size_t>(v);
}

Result<int> SmallCount(JsonObject& o, const std::string& key) {
  SKETCHNAV_ASSIGN_OR_RETURN(const int64_t v, o.Integer(key));
  if (v < 0 || v > 1'000'000'000) {
    return BadInput(o.PathOf(key) + " = " + std::to_string(v) + ": must be in [0, 1e9]");
  }
  return static_cast<int>(v);
}

Result<AlignmentRecord> RecordIn(const Json& json) {
  SKETCHNAV_ASSIGN_OR_RETURN(JsonObject o, JsonObject::Make(json, ""));
  SKETCHNAV_ASSIGN_OR_RETURN(std::string format, o.String("format"));
  if (format != kAlignmentFormat) {
    return BadInput("format: \"" + format + "\" is not \"" + kAlignmentFormat + "\"");
  }
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* version, o.Get("version"));
  if (!version->is_number_integer() || version->get<int64_t>() != kAlignmentVersion) {
    return BadInput("version: " + version->dump() + " is not supported (this build reads " +
                    std::to_string(kAlignmentVersion) + ")");
  }
  AlignmentRecord rec;
  AlignmentResult& res = rec.result;
  {
    SKETCHNAV_ASSIGN_OR_RETURN(const Json* gj, o.Get("graph"));
    SKETCHNAV_ASSIGN_OR_RETURN(JsonObject g, JsonObject::Make(*gj, "graph"));
    SKETCHNAV_ASSIGN_OR_RETURN(rec.graph, SourceIn(g));
    SKETCHNAV_RETURN_IF_ERROR(g.Finish());
  }
  {
    SKETCHNAV_ASSIGN_OR_RETURN(const Json* cj, o.Get("cloud"));
    SKETCHNAV_ASSIGN_OR_RETURN(JsonObject c, JsonObject::Make(*cj, "cloud"));
    SKETCHNAV_ASSIGN_OR_RETURN(rec.cloud, SourceIn(c));
    SKETCHNAV_ASSIGN_OR_RETURN(res.points_input, Count(c, "points_input"));
    SKETCHNAV_ASSIGN_OR_RETURN(res.points_in_band, Count(c, "points_in_band"));
    SKETCHNAV_ASSIGN_OR_RETURN(res.points_used, Count(c, "points_used"));
    SKETCHNAV_RETURN_IF_ERROR(c.Finish());
  }
  SKETCHNAV_ASSIGN_OR_RETURN(res.floor, o.String("floor"));
  SKETCHNAV_ASSIGN_OR_RETURN(const std::string mode, o.String("mode"));
  const std::optional<AlignMode> parsed = ParseAlignMode(mode);
  if (!parsed) {
    return BadInput("mode: \"" + mode + "\" is not one of se2, sim2, xyz-yaw");
  }
  res.mode = *parsed;
  {
    SKETCHNAV_ASSIGN_OR_RETURN(const Json* oj, o.Get("options"));
    SKETCHNAV_ASSIGN_OR_RETURN(JsonObject op, JsonObject::Make(*oj, "options"));
    SKETCHNAV_ASSIGN_OR_RETURN(rec.inlier_dist_m, op.Number("inlier_dist_m"));
    SKETCHNAV_ASSIGN_OR_RETURN(rec.voxel_m, op.Number("voxel_m"));
    SKETCHNAV_ASSIGN_OR_RETURN(const Json* band, op.Get("band_half_m"));
    if (!band->is_null()) {
      SKETCHNAV_ASSIGN_OR_RETURN(rec.band_half_m, op.Number("band_half_m"));
    }
    SKETCHNAV_ASSIGN_OR_RETURN(const Json* init, op.Get("init"));
    if (!init->is_null()) {
      SKETCHNAV_ASSIGN_OR_RETURN(JsonObject io, JsonObject::Make(*init, "options.init"));
      core::Pose2 p;
      SKETCHNAV_ASSIGN_OR_RETURN(p.x_m, io.Number("x_m"));
      SKETCHNAV_ASSIGN_OR_RETURN(p.y_m, io.Number("y_m"));
      SKETCHNAV_ASSIGN_OR_RETURN(p.yaw_rad, io.Number("yaw_rad"));
      SKETCHNAV_RETURN_IF_ERROR(io.Finish());
      rec.init = p;
    }
    SKETCHNAV_RETURN_IF_ERROR(op.Finish());
  }
  {
    SKETCHNAV_ASSIGN_OR_RETURN(const Json* sj, o.Get("search"));
    SKETCHNAV_ASSIGN_OR_RETURN(JsonObject s, JsonObject::Make(*sj, "search"));
    SKETCHNAV_ASSIGN_OR_RETURN(res.global_search, RequiredBool(s, "global"));
    SKETCHNAV_ASSIGN_OR_RETURN(res.hypotheses_tried, SmallCount(s, "hypotheses_tried"));
    SKETCHNAV_ASSIGN_OR_RETURN(res.icp_iterations, SmallCount(s, "icp_iterations"));
    SKETCHNAV_ASSIGN_OR_RETURN(res.refine_iterations, SmallCount(s, "refine_iterations"));
    SKETCHNAV_RETURN_IF_ERROR(s.Finish());
  }
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* best, o.Get("best"));
  SKETCHNAV_ASSIGN_OR_RETURN(res.best, EstimateIn(*best, "best", res.mode));
  SKETCHNAV_ASSIGN_OR_RETURN(res.degenerate, RequiredBool(o, "degenerate"));
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* weak, o.Get("weak_direction"));
  if (res.degenerate) {
    if (!weak->is_array() || weak->size() != 3) {
      return BadInput("weak_direction: expected [x, y, z] when degenerate is true");
    }
    for (size_t i = 0; i < 3; ++i) {
      if (!(*weak)[i].is_number() || !std::isfinite((*weak)[i].get<double>())) {
        return BadInput(Idx("weak_direction", i) + ": expected a finite number");
      }
      res.weak_direction(static_cast<Eigen::Index>(i)) = (*weak)[i].get<double>();
    }
  } else if (!weak->is_null()) {
    return BadInput("weak_direction: must be null when degenerate is false");
  }
  SKETCHNAV_ASSIGN_OR_RETURN(res.ambiguous, RequiredBool(o, "ambiguous"));
  if (o.Has("evidence_z")) {  // optional: files written before it was recorded lack it
    SKETCHNAV_ASSIGN_OR_RETURN(const Json* z, o.Get("evidence_z"));
    if (z->is_number() && std::isfinite(z->get<double>())) {
      res.evidence_z = z->get<double>();
    } else if (!z->is_null()) {
      return BadInput("evidence_z: expected a finite number or null");
    }
  }
  if (o.Has("notes")) {  // optional: written only when Align made a choice worth a note
    SKETCHNAV_ASSIGN_OR_RETURN(const Json* notes, o.Get("notes"));
    if (!notes->is_array()) return BadInput("notes: expected an array of strings");
    for (size_t i = 0; i < notes->size(); ++i) {
      if (!(*notes)[i].is_string()) return BadInput(Idx("notes", i) + ": expected a string");
      res.notes.push_back((*notes)[i].get<std::string>());
    }
  }
  SKETCHNAV_ASSIGN_OR_RETURN(const Json* alts, o.Get("alternatives"));
  if (!alts->is_array()) return BadInput("alternatives: expected an array");
  for (size_t i = 0; i < alts->size(); ++i) {
    SKETCHNAV_ASSIGN_OR_RETURN(AlignmentEstimate e,
                               EstimateIn((*alts)[i], Idx("alternatives", i), res.mode));
    res.alternatives.push_back(std::move(e));
  }
  SKETCHNAV_RETURN_IF_ERROR(o.Finish());
  return rec;
}

}  // namespace

Json AlignmentToJson(const AlignmentRecord& record) {
  const AlignmentResult& res = record.result;
  Json j;
  j["format"] = kAlignmentFormat;
  j["version"] = kAlignmentVersion;
  j["graph"] = Json{{"file", record.graph.file}, {"sha256", record.graph.sha256}};
  j["cloud"] = Json{{"file", record.cloud.file},
                    {"sha256", record.cloud.sha256},
                    {"points_input", res.points_input},
                    {"points_in_band", res.points_in_band},
                    {"points_used", res.points_used}};
  j["floor"] = res.floor;
  j["mode"] = ToString(res.mode);
  Json opt;
  opt["inlier_dist_m"] = RoundMetres(record.inlier_dist_m);
  opt["voxel_m"] = RoundMetres(record.voxel_m);
  opt["band_half_m"] = record.band_half_m ? Json(RoundMetres(*record.band_half_m)) : Json();
  opt["init"] = record.init ? Json{{"x_m", RoundMetres(record.init->x_m)},
                                   {"y_m", RoundMetres(record.init->y_m)},
                                   {"yaw_rad", RoundRadians(record.init->yaw_rad)}}
                            : Json();
  j["options"] = opt;
  j["search"] = Json{{"global", res.global_search},
                     {"hypotheses_tried", res.hypotheses_tried},
                     {"icp_iterations", res.icp_iterations},
                     {"refine_iterations", res.refine_iterations}};
  j["best"] = EstimateOut(res.best, res.mode);
  j["degenerate"] = res.degenerate;
  j["weak_direction"] = res.degenerate ? Json::array({RoundRadians(res.weak_direction.x()),
                                                      RoundRadians(res.weak_direction.y()),
                                                      RoundRadians(res.weak_direction.z())})
                                       : Json();
  j["ambiguous"] = res.ambiguous;
  j["evidence_z"] = res.evidence_z ? Json(RoundMetres(*res.evidence_z)) : Json();  // to 1e-6
  Json alts = Json::array();
  for (const AlignmentEstimate& e : res.alternatives) alts.push_back(EstimateOut(e, res.mode));
  j["alternatives"] = alts;
  if (!res.notes.empty()) j["notes"] = res.notes;
  return j;
}

std::string WriteAlignmentJson(const AlignmentRecord& record) {
  return core::DumpJson(AlignmentToJson(record));
}

Result<AlignmentRecord> AlignmentFromJson(const Json& json, const std::string& source) {
  Result<AlignmentRecord> r = RecordIn(json);
  if (!r.ok() && !source.empty()) return r.status().WithFile(source);
  return r;
}

Result<AlignmentRecord> ReadAlignmentFile(const std::string& path) {
  SKETCHNAV_ASSIGN_OR_RETURN(std::string text, core::ReadFile(path, kMaxAlignmentFileBytes));
  SKETCHNAV_ASSIGN_OR_RETURN(Json j, core::ParseJson(text, path));
  return AlignmentFromJson(j, path);
}

}  // namespace sketchnav::align
