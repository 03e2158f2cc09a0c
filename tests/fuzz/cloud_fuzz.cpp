// Fuzz target: a point cloud file (PCD ascii / binary / binary_compressed, PLY, xyz text), as
// `sketchnav align` reads it. The first byte picks the extension, which decides how a file that
// is neither PCD nor PLY by content is read. A cloud read holds only finite points.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.hpp"
#include "sketchnav/io/cloud.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sketchnav;
  if (size == 0) return 0;
  static const char* const kNames[4] = {"fuzz.pcd", "fuzz.ply", "fuzz.xyz", "fuzz.csv"};
  io::CloudReadOptions options;
  options.max_points = 1'000'000;  // keeps a run's memory small; the limit itself is exercised
  core::Result<io::LoadedCloud> cloud =
      io::ParseCloud(fuzz::Bytes(data + 1, size - 1), kNames[data[0] % 4], options);
  if (!cloud.ok()) return 0;
  for (const Eigen::Vector3d& p : cloud->cloud.points) {
    fuzz::Expect(p.allFinite(), "a cloud read holds finite points only");
  }
  fuzz::Expect(cloud->cloud.points.size() <= options.max_points, "at most max_points are read");
  return 0;
}
