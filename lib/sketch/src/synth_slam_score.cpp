// ScoreSlamMap (segmentation, IoU, coverage of the building's free space, connectivity) and the
// SLAM test set.
#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <utility>
#include <vector>

#include "sketchnav/core/check.hpp"
#include "sketchnav/sketch/synth_slam.hpp"

namespace sketchnav::sketch {
namespace {

using core::Vec2;

// The building's inside: the occupied cells closed with a disc of radius 1.5 m, holes filled.
cv::Mat BuildingInside(const SlamMap& map) {
  const GreyImage& img = map.occupancy;
  cv::Mat occ(img.height, img.width, CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < img.height; ++r) {
    for (int c = 0; c < img.width; ++c) {
      if (img.at(c, r) == 0) occ.at<uint8_t>(r, c) = 255;
    }
  }
  const int radius = static_cast<int>(std::lround(1.5 / map.resolution_m));
  // Padded so that the closing is not cut by the image border.
  cv::Mat padded;
  cv::copyMakeBorder(occ, padded, radius + 1, radius + 1, radius + 1, radius + 1,
                     cv::BORDER_CONSTANT, cv::Scalar(0));
  const cv::Mat disc =
      cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1));
  cv::Mat closed;
  cv::morphologyEx(padded, closed, cv::MORPH_CLOSE, disc, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT,
                   cv::Scalar(0));
  // Holes: what the outside (flooded from the padded corner) does not reach.
  cv::Mat outside = closed.clone();
  cv::floodFill(outside, cv::Point(0, 0), cv::Scalar(128));
  cv::Mat inside = outside != 128;
  return inside(cv::Rect(radius + 1, radius + 1, img.width, img.height)).clone();
}

double MeanIou(const LabelImage& truth, const LabelImage& predicted) {
  std::map<std::pair<int, int>, int> inter;
  std::map<int, int> truth_count, predicted_count;
  for (size_t i = 0; i < truth.pixels.size(); ++i) {
    const int t = truth.pixels[i];
    if (t == 0) continue;
    const int p = predicted.pixels[i];
    ++truth_count[t];
    if (p == 0) continue;
    ++predicted_count[p];
    ++inter[{t, p}];
  }
  std::map<int, double> best;
  for (const auto& [tp, n] : inter) {
    const double iou =
        static_cast<double>(n) / (truth_count[tp.first] + predicted_count[tp.second] - n);
    best[tp.first] = std::max(best[tp.first], iou);
  }
  if (truth_count.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& [t, n] : truth_count) {
    (void)n;
    sum += best.count(t) ? best[t] : 0.0;
  }
  return sum / static_cast<double>(truth_count.size());
}

bool Connected(const graph::RegionGraph& g) {
  if (g.regions.empty()) return false;
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < g.regions.size(); ++i) index[g.regions[i].id] = i;
  std::vector<std::vector<size_t>> adj(g.regions.size());
  for (const graph::Portal& p : g.portals) {
    const auto a = index.find(p.a), b = index.find(p.b);
    if (a == index.end() || b == index.end()) continue;
    adj[a->second].push_back(b->second);
    adj[b->second].push_back(a->second);
  }
  std::vector<bool> seen(g.regions.size(), false);
  std::vector<size_t> stack{0};
  seen[0] = true;
  size_t count = 1;
  while (!stack.empty()) {
    const size_t r = stack.back();
    stack.pop_back();
    for (size_t n : adj[r]) {
      if (!seen[n]) {
        seen[n] = true;
        ++count;
        stack.push_back(n);
      }
    }
  }
  return count == g.regions.size();
}

// Of the building's free cells (mask), those whose centre some region polygon contains.
int CoveredCells(const graph::RegionGraph& g, const cv::Mat& building_free, int* total) {
  *total = cv::countNonZero(building_free);
  if (g.floors.empty()) return 0;
  const graph::SourceFrame& frame = g.floors.front().frame;
  cv::Mat covered(building_free.size(), CV_8UC1, cv::Scalar(0));
  for (const graph::Region& region : g.regions) {
    core::Box2 px;
    for (const Vec2& p : region.polygon.outer) px.Extend(frame.MetresToPixel(p));
    const int c0 = std::max(0, static_cast<int>(std::floor(px.min.x())) - 1);
    const int c1 = std::min(building_free.cols - 1, static_cast<int>(std::ceil(px.max.x())) + 1);
    const int r0 = std::max(0, static_cast<int>(std::floor(px.min.y())) - 1);
    const int r1 = std::min(building_free.rows - 1, static_cast<int>(std::ceil(px.max.y())) + 1);
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) {
        if (!building_free.at<uint8_t>(r, c) || covered.at<uint8_t>(r, c)) continue;
        if (core::PolygonContains(region.polygon, frame.PixelToMetres(c, r))) {
          covered.at<uint8_t>(r, c) = 255;
        }
      }
    }
  }
  return cv::countNonZero(covered);
}

}  // namespace

SlamScore ScoreSlamMap(const SlamMap& map, const SketchResult& result) {
  SKETCHNAV_CHECK(result.labels.width == map.labels.width &&
                  result.labels.height == map.labels.height);
  SlamScore s;
  s.segmentation = ScoreSegmentation(map.labels, result.labels);
  s.mean_iou = MeanIou(map.labels, result.labels);
  s.regions = static_cast<int>(result.graph.regions.size());
  for (bool t : map.is_truth_room) s.truth_rooms += t ? 1 : 0;
  s.connected = Connected(result.graph);
  const cv::Mat inside = BuildingInside(map);
  cv::Mat building_free = inside.clone();
  for (int r = 0; r < inside.rows; ++r) {
    for (int c = 0; c < inside.cols; ++c) {
      if (map.occupancy.at(c, r) != 254) building_free.at<uint8_t>(r, c) = 0;
    }
  }
  int total = 0;
  const int covered = CoveredCells(result.graph, building_free, &total);
  s.building_free_cells = total;
  s.coverage = total > 0 ? static_cast<double>(covered) / total : 0.0;
  return s;
}

std::vector<SlamCase> SlamTestSet(bool small) {
  std::vector<SlamCase> set;
  auto add = [&](const std::string& name, SynthLayout layout, uint64_t seed) {
    SlamCase c;
    c.name = name;
    c.params.layout = layout;
    c.seed = seed;
    set.push_back(c);
    return &set.back();
  };
  if (small) {
    SlamCase* c = add("slam_small_offices", SynthLayout::kOfficeCorridor, 1701);
    c->params.rooms_per_side = 3;
    c->params.wall_thickness_m = 0.15;
    c->sim.max_range_m = 10.0;
    c->sim.people = 1;
    c = add("slam_small_hall_windows", SynthLayout::kOpenHall, 1702);
    c->params.furniture = true;
    c->params.wall_thickness_m = 0.2;
    c->sim.added_window_spacing_m = 4.0;
    c->sim.max_range_m = 15.0;
    return set;
  }
  SlamCase* c = add("slam_offices", SynthLayout::kOfficeCorridor, 1711);
  c->params.rooms_per_side = 5;
  // The same offices cropped to the known cells (slam_toolbox / cartographer style).
  SlamCase tight = set.front();
  tight.name = "slam_offices_tight";
  tight.sim.border_cells = 0;
  set.push_back(tight);
  c = add("slam_offices_wings", SynthLayout::kOfficeCorridor, 1712);
  c->params.wings = 2;
  c->params.rooms_per_side = 4;
  c->params.furniture = true;
  c->sim.max_range_m = 15.0;
  c->sim.people = 3;
  c = add("slam_hall_furniture", SynthLayout::kHallWithSideRooms, 1713);
  c->params.furniture = true;
  c->params.furniture_fill = 0.15;
  c->sim.people = 4;
  c = add("slam_open_hall_windows", SynthLayout::kOpenHall, 1714);
  c->params.furniture = true;
  c->sim.added_window_spacing_m = 3.5;
  c->sim.max_range_m = 25.0;
  c->sim.people = 4;
  // A glass facade (2.5 m panes every 3 m) and a map cropped to its known cells: fans wider than
  // any door reach the image border.
  c = add("slam_hall_glass_tight", SynthLayout::kOpenHall, 1716);
  c->params.furniture = true;
  c->sim.added_window_spacing_m = 3.0;
  c->sim.added_window_width_m = 2.5;
  c->sim.max_range_m = 25.0;
  c->sim.border_cells = 0;
  c = add("slam_l_shaped", SynthLayout::kLShaped, 1715);
  c->sim.max_range_m = 20.0;
  c->sim.skip_room_probability = 0.4;
  return set;
}

}  // namespace sketchnav::sketch
