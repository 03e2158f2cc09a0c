#pragma once
/// @file
/// Number formatting for messages, labels and text outputs: locale-independent and deterministic.

#include <string>
#include <string_view>

namespace sketchnav::core {

/// Up to 6 significant digits, no trailing zeros ("0.8", "12.25", "-3", "1e+07"); never "-0".
std::string FormatNumber(double v);

/// "<field> = <value>: <rule>", the shape of every option and input message that names a field,
/// its value (FormatNumber) and the rule it breaks, e.g. "beta = -1: must be > 0".
std::string FieldMessage(std::string_view field, double value, std::string_view rule);

/// Exactly `decimals` decimals ("0.80"); a value that rounds to zero is never written "-0.00".
std::string FormatFixed(double v, int decimals);

}  // namespace sketchnav::core
