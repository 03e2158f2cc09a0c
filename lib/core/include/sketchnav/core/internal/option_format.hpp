#pragma once
/// @file
/// Numbers in option and input messages of lib/map and lib/plan, to 15 significant digits
/// ("0.5", "1e-06", "0.9999999"): a bound and the value that breaks it never print alike, as
/// they could with core::FormatNumber's 6 digits. Not part of the public API.

#include <iomanip>
#include <locale>
#include <sstream>
#include <string>

namespace sketchnav::core::internal {

inline std::string Num(double v) {
  std::ostringstream os;
  os.imbue(std::locale::classic());
  os << std::setprecision(15) << v;
  return os.str();
}

/// "<field> = <value>: <rule>".
inline std::string FieldMessage(const std::string& field, double value, const std::string& rule) {
  return field + " = " + Num(value) + ": " + rule;
}

}  // namespace sketchnav::core::internal
