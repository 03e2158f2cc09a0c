#include "sketchnav/align/align.hpp"

namespace sketchnav::align {

const char* ToString(AlignMode mode) {
  switch (mode) {
    case AlignMode::kSe2:
      return "se2";
    case AlignMode::kSim2:
      return "sim2";
    case AlignMode::kXyzYaw:
      return "xyz-yaw";
  }
  return "se2";
}

std::optional<AlignMode> ParseAlignMode(const std::string& s) {
  for (AlignMode mode : {AlignMode::kSe2, AlignMode::kSim2, AlignMode::kXyzYaw}) {
    if (s == ToString(mode)) return mode;
  }
  return std::nullopt;
}

}  // namespace sketchnav::align
