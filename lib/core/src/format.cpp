#include "sketchnav/core/format.hpp"

#include <cstdio>

namespace sketchnav::core {

std::string FormatNumber(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6g", v == 0.0 ? 0.0 : v);  // -0.0 == 0.0: prints "0"
  return buf;
}

std::string FieldMessage(std::string_view field, double value, std::string_view rule) {
  std::string message(field);
  message += " = ";
  message += FormatNumber(value);
  message += ": ";
  message += rule;
  return message;
}

std::string FormatFixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  std::string s = buf;
  if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) {
    s.erase(0, 1);  // "-0.00" -> "0.00"
  }
  return s;
}

}  // namespace sketchnav::core
