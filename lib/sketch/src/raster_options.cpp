#include <cmath>
#include <sstream>
#include <string>

#include "sketchnav/sketch/sketch.hpp"

namespace sketchnav::sketch {

namespace {

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

core::Status Bad(const std::string& field, double value, const std::string& rule) {
  return core::BadInput("RasterOptions." + field + " = " + Num(value) + ": " + rule);
}

}  // namespace

core::Status RasterOptions::Validate() const {
  const struct {
    const char* name;
    double value;
  } finite[] = {{"resolution_m", resolution_m},
                {"min_door_width_m", min_door_width_m},
                {"max_door_width_m", max_door_width_m},
                {"grid_door_max_width_m", grid_door_max_width_m},
                {"max_speck_area_m2", max_speck_area_m2},
                {"min_region_area_m2", min_region_area_m2},
                {"simplify_tolerance_m", simplify_tolerance_m},
                {"min_corridor_elongation", min_corridor_elongation},
                {"max_corridor_width_m", max_corridor_width_m},
                {"min_hall_area_m2", min_hall_area_m2},
                {"door_narrowing_ratio", door_narrowing_ratio},
                {"max_opening_width_m", max_opening_width_m},
                {"max_jamb_depth_m", max_jamb_depth_m},
                {"max_clutter_size_m", max_clutter_size_m},
                {"min_wall_elongation", min_wall_elongation},
                {"max_pillar_size_m", max_pillar_size_m},
                {"max_line_width_m", max_line_width_m},
                {"segmentation_resolution_m", segmentation_resolution_m},
                {"max_facade_gap_m", max_facade_gap_m},
                {"max_fan_width_m", max_fan_width_m}};
  for (const auto& f : finite) {
    if (!std::isfinite(f.value)) return Bad(f.name, f.value, "must be a finite number");
  }
  if (resolution_m < 0.0) return Bad("resolution_m", resolution_m, "must be > 0 (0 = not given)");
  if (max_pixels <= 0) {
    return Bad("max_pixels", static_cast<double>(max_pixels), "must be > 0");
  }
  for (const auto& [name, v] : {std::pair<const char*, int>{"free_min", free_min},
                                {"unknown_min", unknown_min},
                                {"unknown_max", unknown_max},
                                {"occupied_max", occupied_max}}) {
    if (v < 0 || v > 255) return Bad(name, v, "must be a grey level in [0, 255]");
  }
  if (occupied_max > free_min) {
    return Bad("occupied_max", occupied_max,
               "must be <= free_min (" + std::to_string(free_min) + ")");
  }
  if (!(min_door_width_m > 0.0)) return Bad("min_door_width_m", min_door_width_m, "must be > 0");
  if (!(max_door_width_m > min_door_width_m)) {
    return Bad("max_door_width_m", max_door_width_m,
               "must be > min_door_width_m (" + Num(min_door_width_m) + ")");
  }
  if (!(grid_door_max_width_m > 0.0)) {
    return Bad("grid_door_max_width_m", grid_door_max_width_m, "must be > 0");
  }
  if (max_facade_gap_m < 0.0) return Bad("max_facade_gap_m", max_facade_gap_m, "must be >= 0");
  if (max_fan_width_m < 0.0) return Bad("max_fan_width_m", max_fan_width_m, "must be >= 0");
  if (max_speck_area_m2 < 0.0) return Bad("max_speck_area_m2", max_speck_area_m2, "must be >= 0");
  if (min_region_area_m2 < 0.0) {
    return Bad("min_region_area_m2", min_region_area_m2, "must be >= 0");
  }
  if (simplify_tolerance_m < 0.0) {
    return Bad("simplify_tolerance_m", simplify_tolerance_m, "must be >= 0");
  }
  if (!(min_corridor_elongation >= 1.0)) {
    return Bad("min_corridor_elongation", min_corridor_elongation, "must be >= 1");
  }
  if (!(max_corridor_width_m > 0.0)) {
    return Bad("max_corridor_width_m", max_corridor_width_m, "must be > 0");
  }
  if (!(min_hall_area_m2 > 0.0)) return Bad("min_hall_area_m2", min_hall_area_m2, "must be > 0");
  if (!(door_narrowing_ratio > 0.0 && door_narrowing_ratio <= 1.0)) {
    return Bad("door_narrowing_ratio", door_narrowing_ratio, "must be in (0, 1]");
  }
  if (max_opening_width_m < 0.0) {
    return Bad("max_opening_width_m", max_opening_width_m, "must be >= 0");
  }
  if (max_jamb_depth_m < 0.0) return Bad("max_jamb_depth_m", max_jamb_depth_m, "must be >= 0");
  if (!(max_clutter_size_m > 0.0)) {
    return Bad("max_clutter_size_m", max_clutter_size_m, "must be > 0");
  }
  if (!(min_wall_elongation >= 2.0)) {
    return Bad("min_wall_elongation", min_wall_elongation, "must be >= 2");
  }
  if (max_pillar_size_m < 0.0) return Bad("max_pillar_size_m", max_pillar_size_m, "must be >= 0");
  if (max_line_width_m < 0.0) return Bad("max_line_width_m", max_line_width_m, "must be >= 0");
  if (!(segmentation_resolution_m > 0.0)) {
    return Bad("segmentation_resolution_m", segmentation_resolution_m, "must be > 0");
  }
  return core::Status::Ok();
}

}  // namespace sketchnav::sketch
