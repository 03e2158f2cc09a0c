#include "sketchnav/align/locate.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "sketchnav/core/file_io.hpp"
#include "sketchnav/core/format.hpp"
#include "sketchnav/graph/io.hpp"
#include "sketchnav/graph/query.hpp"

namespace sketchnav::align {

using core::BadInput;
using core::Json;
using core::Result;
using core::Status;

namespace {

std::string Trim(const std::string& s) {
  size_t a = 0;
  size_t b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return s.substr(a, b - a);
}

std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    out.push_back(Trim(line.substr(start, comma == std::string::npos ? std::string::npos
                                                                      : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

// Strict: the whole field is one finite number.
bool ParseNumber(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(*v);
}

std::string Fixed(double v, int decimals) { return core::FormatFixed(v, decimals); }

}  // namespace

Result<std::vector<PoseSample>> ParsePosesCsv(const std::string& text, const std::string& source) {
  static const char* const kNames[] = {"t", "x", "y", "z", "yaw"};
  std::vector<PoseSample> poses;
  bool first_content = true;
  int line_no = 0;
  size_t start = 0;
  while (start < text.size()) {
    size_t nl = text.find('\n', start);
    if (nl == std::string::npos) nl = text.size();
    const std::string line = Trim(text.substr(start, nl - start));
    start = nl + 1;
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> fields = SplitCommas(line);
    double probe = 0.0;
    if (first_content && !ParseNumber(fields[0], &probe)) {
      first_content = false;  // a header line
      continue;
    }
    first_content = false;
    if (fields.size() != 5) {
      return Status(BadInput(std::to_string(fields.size()) +
                             " fields; expected 5 (t, x, y, z, yaw)"))
          .WithFile(source, line_no);
    }
    double v[5];
    for (int k = 0; k < 5; ++k) {
      if (!ParseNumber(fields[k], &v[k])) {
        return BadInput(std::string(kNames[k]) + " = \"" + fields[k] +
                        "\": not a finite number")
            .WithFile(source, line_no);
      }
    }
    if (!poses.empty() && v[0] < poses.back().t_s) {
      return BadInput("t = " + core::FormatNumber(v[0]) + " is before the previous t = " +
                      core::FormatNumber(poses.back().t_s) + " (line " +
                      std::to_string(poses.back().line) + "); t must not decrease")
          .WithFile(source, line_no);
    }
    PoseSample p;
    p.t_s = v[0];
    p.position_m = Eigen::Vector3d(v[1], v[2], v[3]);
    p.yaw_rad = v[4];
    p.line = line_no;
    poses.push_back(p);
  }
  if (poses.empty()) return BadInput("no poses (expected lines of t, x, y, z, yaw)").WithFile(source);
  return poses;
}

Result<std::vector<PoseSample>> ReadPosesCsv(const std::string& path) {
  SKETCHNAV_ASSIGN_OR_RETURN(std::string text, core::ReadFile(path, kMaxPosesFileBytes));
  return ParsePosesCsv(text, path);
}

Status LocateOptions::Validate() const {
  if (!(hysteresis_m >= 0.0 && hysteresis_m <= 10.0)) {
    return core::UsageError("hysteresis_m = " + core::FormatNumber(hysteresis_m) +
                            ": must be in [0, 10]");
  }
  if (!(floor_margin_m >= 0.0 && floor_margin_m <= 100.0)) {
    return core::UsageError("floor_margin_m = " + core::FormatNumber(floor_margin_m) +
                            ": must be in [0, 100]");
  }
  return Status::Ok();
}

Timeline Locate(const graph::RegionGraph& graph, const Eigen::Matrix4d& T_sketch_cloud,
                const std::vector<PoseSample>& poses, const LocateOptions& options) {
  SKETCHNAV_CHECK(options.Validate().ok());
  const graph::GraphIndex index(graph);
  const double yaw_offset = std::atan2(T_sketch_cloud(1, 0), T_sketch_cloud(0, 0));
  Timeline out;
  const graph::Region* state = nullptr;
  auto add_event = [&out](double t, bool enter, const graph::Region& r) {
    out.events.push_back(RegionEvent{t, enter, r.floor, r.id});
  };
  for (size_t i = 0; i < poses.size(); ++i) {
    const PoseSample& s = poses[i];
    const Eigen::Vector4d q = T_sketch_cloud * s.position_m.homogeneous();
    TimelineEntry e;
    e.t_s = s.t_s;
    e.xy_m = q.head<2>();
    e.z_m = q.z();
    e.yaw_rad = core::WrapAngle(s.yaw_rad + yaw_offset);
    // The highest floor whose [elevation - margin, elevation + ceiling + margin] holds z.
    const graph::Floor* floor = nullptr;
    for (const graph::Floor& f : graph.floors) {
      if (e.z_m < f.elevation_m - options.floor_margin_m ||
          e.z_m > f.elevation_m + f.ceiling_m + options.floor_margin_m) {
        continue;
      }
      if (floor == nullptr || f.elevation_m > floor->elevation_m) floor = &f;
    }
    const graph::Region* at = floor == nullptr ? nullptr : index.RegionAt(e.xy_m, floor->id);
    if (floor != nullptr) e.floor = floor->id;
    if (at != nullptr) e.at = at->id;

    const graph::Region* next = state;
    if (i == 0) {
      next = at;
    } else if (at != nullptr && at != state) {
      if (core::PolygonBoundaryDistance(at->polygon, e.xy_m) >= options.hysteresis_m) next = at;
    } else if (at == nullptr && state != nullptr) {
      const bool same_floor = floor != nullptr && floor->id == state->floor;
      if (!same_floor ||
          core::PolygonBoundaryDistance(state->polygon, e.xy_m) >= options.hysteresis_m) {
        next = nullptr;
      }
    }
    if (next != state) {
      if (state != nullptr) add_event(e.t_s, false, *state);
      if (next != nullptr) add_event(e.t_s, true, *next);
      state = next;
    }
    if (state != nullptr) e.region = state->id;
    out.entries.push_back(std::move(e));
  }
  for (size_t i = 0; i < out.entries.size(); ++i) {
    const TimelineEntry& e = out.entries[i];
    if (e.region.empty()) continue;
    RegionDwell* d = nullptr;
    for (RegionDwell& k : out.dwell) {
      if (k.region == e.region) d = &k;
    }
    if (d == nullptr) {
      const graph::Region* r = graph.FindRegion(e.region);
      out.dwell.push_back(RegionDwell{e.region, r == nullptr ? "" : r->floor, 0.0, 0});
      d = &out.dwell.back();
    }
    if (i + 1 < out.entries.size()) d->duration_s += out.entries[i + 1].t_s - e.t_s;
  }
  for (const RegionEvent& ev : out.events) {
    if (!ev.enter) continue;
    for (RegionDwell& k : out.dwell) {
      if (k.region == ev.region) ++k.visits;
    }
  }
  return out;
}

std::string TimelineCsv(const Timeline& timeline) {
  std::string s = "t_s,x_m,y_m,z_m,yaw_rad,floor,region,at\n";
  for (const TimelineEntry& e : timeline.entries) {
    s += Fixed(e.t_s, 6) + "," + Fixed(e.xy_m.x(), 6) + "," + Fixed(e.xy_m.y(), 6) + "," +
         Fixed(e.z_m, 6) + "," + Fixed(e.yaw_rad, 9) + "," + e.floor + "," + e.region + "," +
         e.at + "\n";
  }
  return s;
}

namespace {

Json IdOrNull(const std::string& id) { return id.empty() ? Json() : Json(id); }

Json SourceJson(const SourceFile& f) { return Json{{"file", f.file}, {"sha256", f.sha256}}; }

double RoundSeconds(double t) {
  const double r = std::round(t * 1e6) / 1e6;
  return r == 0.0 ? 0.0 : r;
}

}  // namespace

Json TimelineToJson(const Timeline& timeline, const SourceFile& graph_file,
                    const SourceFile& alignment, const SourceFile& poses,
                    const LocateOptions& options) {
  Json j;
  j["format"] = "sketchnav.timeline";
  j["version"] = 1;
  j["graph"] = SourceJson(graph_file);
  j["alignment"] = SourceJson(alignment);
  j["poses"] = SourceJson(poses);
  j["options"] = Json{{"hysteresis_m", graph::RoundMetres(options.hysteresis_m)},
                      {"floor_margin_m", graph::RoundMetres(options.floor_margin_m)}};
  Json entries = Json::array();
  for (const TimelineEntry& e : timeline.entries) {
    entries.push_back(Json{{"t_s", RoundSeconds(e.t_s)},
                           {"x_m", graph::RoundMetres(e.xy_m.x())},
                           {"y_m", graph::RoundMetres(e.xy_m.y())},
                           {"z_m", graph::RoundMetres(e.z_m)},
                           {"yaw_rad", graph::RoundRadians(e.yaw_rad)},
                           {"floor", IdOrNull(e.floor)},
                           {"region", IdOrNull(e.region)},
                           {"at", IdOrNull(e.at)}});
  }
  j["entries"] = entries;
  Json events = Json::array();
  for (const RegionEvent& ev : timeline.events) {
    events.push_back(Json{{"t_s", RoundSeconds(ev.t_s)},
                          {"event", ev.enter ? "enter" : "leave"},
                          {"floor", ev.floor},
                          {"region", ev.region}});
  }
  j["events"] = events;
  Json dwell = Json::array();
  for (const RegionDwell& d : timeline.dwell) {
    dwell.push_back(Json{{"region", d.region},
                         {"floor", d.floor},
                         {"duration_s", RoundSeconds(d.duration_s)},
                         {"visits", d.visits}});
  }
  j["dwell"] = dwell;
  return j;
}

}  // namespace sketchnav::align
