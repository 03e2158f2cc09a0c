// Unit choice of the DXF pipeline (dxf_units.hpp).

#include "dxf_units.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sketchnav/core/format.hpp"

namespace sketchnav::sketch::dxf {
namespace {

struct Unit {
  const char* name;
  double metres;
};
constexpr Unit kUnits[] = {{"mm", 0.001}, {"cm", 0.01}, {"m", 1.0}, {"in", 0.0254}, {"ft", 0.3048}};

// Typical and plausible sizes of buildings as drawn: rooms 4-200 m^2, doors 0.6-2.5 m, buildings
// under 500 m.
constexpr double kMinExtentM = 2.0;
constexpr double kMaxExtentM = 500.0;
constexpr double kMinDoorM = 0.6;
constexpr double kMaxDoorM = 2.5;
constexpr double kTypicalDoorM = 0.9;
constexpr double kMinRoomM2 = 4.0;
constexpr double kMaxRoomM2 = 200.0;
constexpr double kTypicalRoomM2 = 20.0;

std::string UnitName(double metres) {
  for (const Unit& u : kUnits) {
    if (std::fabs(u.metres - metres) <= 1e-9 * metres) return u.name;
  }
  return core::FormatNumber(metres) + " m per unit";
}

std::string Round(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), v >= 100.0 ? "%.0f" : (v >= 10.0 ? "%.1f" : "%.2f"), v);
  return buf;
}

// "walls span W x H m, door swings D m (median of N), room outlines A m^2 (median of N)" at k.
std::string Sizes(const UnitEvidence& e, double k) {
  std::string s = "walls span " + Round(e.extent_w_m * k) + " x " + Round(e.extent_h_m * k) + " m";
  if (e.doors > 0) {
    s += ", door swings " + Round(e.door_radius_m * k) + " m (median of " +
         std::to_string(e.doors) + ")";
  }
  if (e.rooms > 0) {
    s += ", room outlines " + Round(e.room_area_m2 * k * k) + " m^2 (median of " +
         std::to_string(e.rooms) + ")";
  }
  return s;
}

bool Plausible(const UnitEvidence& e, double k) {
  const double extent = std::max(e.extent_w_m, e.extent_h_m) * k;
  if (!(extent >= kMinExtentM && extent <= kMaxExtentM)) return false;
  if (e.doors > 0 && !(e.door_radius_m * k >= kMinDoorM && e.door_radius_m * k <= kMaxDoorM)) {
    return false;
  }
  const double area = e.room_area_m2 * k * k;
  if (e.rooms > 0 && !(area >= kMinRoomM2 && area <= kMaxRoomM2)) return false;
  return true;
}

double Score(const UnitEvidence& e, double k) {
  double s = 0.0;
  if (e.doors > 0) s += std::fabs(std::log(e.door_radius_m * k / kTypicalDoorM));
  if (e.rooms > 0) s += 0.5 * std::fabs(std::log(e.room_area_m2 * k * k / kTypicalRoomM2));
  return s;
}

std::string HeaderText(int insunits, double header_scale_m) {
  if (insunits < 0) return "no $INSUNITS";
  if (header_scale_m <= 0.0) return "$INSUNITS = " + std::to_string(insunits) + " (unitless)";
  return "$INSUNITS = " + std::to_string(insunits) + " (" + UnitName(header_scale_m) + ")";
}

}  // namespace

UnitChoice ChooseUnits(const UnitEvidence& evidence, double applied_scale_m, double header_scale_m,
                       int insunits) {
  UnitChoice out;
  out.unit_scale_m = applied_scale_m;
  auto k_of = [&](double metres) { return metres / applied_scale_m; };
  if (header_scale_m > 0.0 && Plausible(evidence, k_of(header_scale_m))) {
    out.unit_scale_m = header_scale_m;
    return out;
  }
  double best = 0.0;
  double best_score = 0.0;
  if (header_scale_m <= 0.0 && Plausible(evidence, k_of(1.0))) {
    best = 1.0;
  } else {
    for (const Unit& u : kUnits) {
      if (!Plausible(evidence, k_of(u.metres))) continue;
      const double score = Score(evidence, k_of(u.metres));
      if (best == 0.0 || score < best_score) {
        best = u.metres;
        best_score = score;
      }
    }
  }
  if (best == 0.0) return out;  // nothing plausible: keep the scale, the area check warns
  out.unit_scale_m = best;
  const std::string header = HeaderText(insunits, header_scale_m);
  const std::string chosen = UnitName(best);
  if (header_scale_m > 0.0) {
    out.warning = "units: " + header + " makes " + Sizes(evidence, k_of(header_scale_m)) +
                  ": read as " + chosen + " instead (" + Sizes(evidence, k_of(best)) +
                  "); --units overrides";
  } else {
    out.warning = "units: " + header + ": read as " + chosen + " (" + Sizes(evidence, k_of(best)) +
                  "); --units overrides";
  }
  return out;
}

}  // namespace sketchnav::sketch::dxf
