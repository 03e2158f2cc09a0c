#pragma once
// Private helper: numbers in option messages, shortest round-trip-ish form ("0.5", "1e-06").

#include <iomanip>
#include <sstream>
#include <string>

namespace sketchnav::plan::internal {

inline std::string Num(double v) {
  std::ostringstream os;
  os << std::setprecision(15) << v;
  return os.str();
}

/// "<field> = <value>: <rule>".
inline std::string FieldMessage(const std::string& field, double value, const std::string& rule) {
  return field + " = " + Num(value) + ": " + rule;
}

}  // namespace sketchnav::plan::internal
