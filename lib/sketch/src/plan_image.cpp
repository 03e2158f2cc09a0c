#include "sketchnav/sketch/plan_image.hpp"

#include <cstring>

#include "raster_input.hpp"

namespace sketchnav::sketch {

core::Result<io::Image> LoadPlanGrey(const std::string& path, const RasterOptions& options) {
  SKETCHNAV_ASSIGN_OR_RETURN(const raster::RasterInput in, raster::LoadRasterInput(path, options));
  io::Image image;
  image.width = in.grey.cols;
  image.height = in.grey.rows;
  image.channels = 1;
  image.bit_depth = 8;
  image.samples8.resize(static_cast<size_t>(image.width) * image.height);
  for (int r = 0; r < in.grey.rows; ++r) {
    std::memcpy(image.samples8.data() + static_cast<size_t>(r) * image.width,
                in.grey.ptr<uint8_t>(r), static_cast<size_t>(image.width));
  }
  return image;
}

}  // namespace sketchnav::sketch
