// Fuzz target: a floor plan as `sketchnav sketch2graph` reads it, picked by the first byte: a
// raster image (any format lib/io decodes; 5 cm per pixel), a DXF drawing, or a map_server YAML
// beside a fixed two-room map.pgm. A crash, a hang or an exception out of the library is a
// finding; a refusal (a Status) is not.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.hpp"
#include "sketchnav/sketch/sketch.hpp"

namespace {

// A 60 x 40 px map_server image (P5): free 254, walls 0; an outer wall and an inner wall with a
// 1 m door make two rooms.
std::string TwoRoomPgm() {
  constexpr int kW = 60;
  constexpr int kH = 40;
  std::string px(kW * kH, static_cast<char>(254));
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const bool outer = x < 2 || y < 2 || x >= kW - 2 || y >= kH - 2;
      const bool inner = (x == 30 || x == 31) && !(y >= 15 && y < 35);
      if (outer || inner) px[static_cast<std::size_t>(y * kW + x)] = 0;
    }
  }
  return "P5\n" + std::to_string(kW) + " " + std::to_string(kH) + "\n255\n" + px;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sketchnav;
  if (size == 0) return 0;
  const std::string bytes = fuzz::Bytes(data + 1, size - 1);
  if (data[0] % 3 == 2) {
    static const std::string pgm = fuzz::WriteInput(TwoRoomPgm(), "map.pgm");
    (void)pgm;
    (void)sketch::RasterToGraph(fuzz::WriteInput(bytes, "map.yaml"), sketch::RasterOptions{});
  } else if (data[0] % 3 == 0) {
    sketch::RasterOptions options;
    options.resolution_m = 0.05;
    options.max_pixels = 4'000'000;  // keeps a run's memory small; the limit is exercised
    (void)sketch::RasterToGraph(fuzz::WriteInput(bytes, "plan.img"), options);
  } else {
    (void)sketch::DxfToGraph(fuzz::WriteInput(bytes, "plan.dxf"), sketch::DxfOptions{});
  }
  return 0;
}
