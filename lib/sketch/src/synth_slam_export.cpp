// Exports of simulated SLAM maps in the styles users hand over, and their ground truth files.
#include <cmath>
#include <string>

#include "sketchnav/core/file_io.hpp"
#include "sketchnav/core/json_util.hpp"
#include "sketchnav/sketch/labels.hpp"
#include "sketchnav/sketch/synth_slam.hpp"

namespace sketchnav::sketch {
namespace {

using core::Json;
using core::Vec2;

double Round6(double v) { return std::round(v * 1e6) / 1e6; }

Json Point(const Vec2& p) { return Json::array({Round6(p.x()), Round6(p.y())}); }

Json Points(const core::Ring& ring) {
  Json a = Json::array();
  for (const Vec2& p : ring) a.push_back(Point(p));
  return a;
}

}  // namespace

const char* ToString(SlamExportStyle style) {
  switch (style) {
    case SlamExportStyle::kTrinary:
      return "trinary";
    case SlamExportStyle::kBlackWhite:
      return "bw";
    case SlamExportStyle::kGreyPng:
      return "grey_png";
  }
  return "?";
}

GreyImage ExportSlamImage(const SlamMap& map, SlamExportStyle style, int unknown_grey) {
  GreyImage img = map.occupancy;
  if (style == SlamExportStyle::kTrinary) return img;
  const uint8_t unknown = style == SlamExportStyle::kBlackWhite
                              ? 0
                              : static_cast<uint8_t>(std::clamp(unknown_grey, 0, 255));
  for (uint8_t& v : img.pixels) {
    v = v == 254 ? 255 : (v == 0 ? 0 : unknown);
  }
  return img;
}

core::Result<SlamMapFiles> WriteSlamMap(const SlamMap& map, SlamExportStyle style,
                                        const std::string& dir, const std::string& stem) {
  const std::string base = dir + "/" + stem;
  SlamMapFiles files;
  const GreyImage img = ExportSlamImage(map, style);
  if (style == SlamExportStyle::kGreyPng) {
    SKETCHNAV_ASSIGN_OR_RETURN(std::string png, EncodeGreyImage(img, "png"));
    SKETCHNAV_RETURN_IF_ERROR(core::WriteFileAtomic(base + ".png", png));
    files.plan_path = base + ".png";
    files.resolution_m = map.resolution_m;
  } else {
    SKETCHNAV_ASSIGN_OR_RETURN(std::string pgm, EncodeGreyImage(img, "pgm"));
    SKETCHNAV_RETURN_IF_ERROR(core::WriteFileAtomic(base + ".pgm", pgm));
    SKETCHNAV_RETURN_IF_ERROR(core::WriteFileAtomic(
        base + ".yaml", MapServerYaml(stem + ".pgm", map.resolution_m, map.origin_m)));
    files.plan_path = base + ".yaml";
  }
  SKETCHNAV_ASSIGN_OR_RETURN(std::string labels, EncodeLabelsPng(map.labels));
  files.labels_path = base + ".labels.png";
  SKETCHNAV_RETURN_IF_ERROR(core::WriteFileAtomic(files.labels_path, labels));
  files.truth_path = base + ".truth.json";
  SKETCHNAV_RETURN_IF_ERROR(core::WriteFileAtomic(files.truth_path, SlamTruthJson(map)));
  return files;
}

std::string SlamTruthJson(const SlamMap& map) {
  const SynthBuilding& b = map.building;
  Json j;
  j["format"] = "sketchnav.synth_slam_truth";
  j["version"] = 1;
  j["building"] = b.name;
  j["resolution"] = Round6(map.resolution_m);
  j["origin"] = Point(map.origin_m);
  j["width"] = map.occupancy.width;
  j["height"] = map.occupancy.height;
  int rooms = 0;
  Json spaces = Json::array();
  for (size_t s = 0; s < b.spaces.size(); ++s) {
    const bool truth = map.is_truth_room[s];
    rooms += truth ? 1 : 0;
    Json r;
    r["label"] = truth ? static_cast<int>(s + 1) : 0;
    r["name"] = b.spaces[s].name;
    r["kind"] = graph::ToString(b.spaces[s].kind);
    r["outline"] = Points(b.spaces[s].outline);
    r["area_m2"] = Round6(std::abs(core::SignedArea(b.spaces[s].outline)));
    r["observed_area_m2"] = Round6(map.observed_area_m2[s]);
    r["entered"] = static_cast<bool>(map.entered[s]);
    spaces.push_back(r);
  }
  j["room_count"] = rooms;
  j["rooms"] = spaces;
  auto label = [&](int s) { return s >= 0 && map.is_truth_room[s] ? s + 1 : 0; };
  Json doors = Json::array();
  for (const SynthDoor& d : b.doors) {
    Json o;
    o["p0"] = Point(d.p0);
    o["p1"] = Point(d.p1);
    o["width_m"] = Round6(d.width_m);
    o["a"] = label(d.space_a);
    o["b"] = label(d.space_b);
    o["outside"] = d.space_a < 0 || d.space_b < 0;
    o["passage"] = d.passage;
    doors.push_back(o);
  }
  j["doors"] = doors;
  Json windows = Json::array();
  for (const SynthWindow& w : b.windows) windows.push_back(Json::array({Point(w.p0), Point(w.p1)}));
  j["windows"] = windows;
  j["scans"] = map.path_m.size();
  j["max_drift_m"] = Round6(map.max_drift_m);
  Json path = Json::array();
  for (const Vec2& p : map.path_m) path.push_back(Point(p));
  j["path"] = path;
  return core::DumpJson(j);
}

}  // namespace sketchnav::sketch
