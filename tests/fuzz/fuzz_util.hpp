#pragma once
// Helpers of the fuzz targets (tests/fuzz/README.md). Each target is one LLVMFuzzerTestOneInput:
// built with -DSKETCHNAV_BUILD_FUZZERS=ON (Clang) it links libFuzzer; in the test build it links
// replay_main.cpp and runs over its corpus folder as a ctest test, so every input that once
// crashed stays a regression test under GCC and the sanitizers.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <utility>

#include "sketchnav/graph/io.hpp"

namespace sketchnav::fuzz {

/// The fuzz input as a string.
inline std::string Bytes(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Writes `bytes` to this process's input file named `name` (in a folder of its own under the
/// temporary directory, reused between inputs) and returns its path: for readers that take a
/// path. Aborts if the file cannot be written (a broken harness, not a finding).
inline std::string WriteInput(const std::string& bytes, const std::string& name) {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d = std::filesystem::temp_directory_path() /
                              ("sketchnav-fuzz-" + std::to_string(static_cast<long>(getpid())));
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::filesystem::path path = dir / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz harness: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path.string();
}

/// The graph at `path`, the fixed scene of a target that links sketchnav::graph (call it once,
/// into a static). Aborts if it cannot be read (a broken harness, not a finding).
inline graph::RegionGraph ReadSceneGraph(const char* path) {
  core::Result<graph::RegionGraph> r = graph::ReadGraphFile(path);
  if (!r.ok()) {
    std::fprintf(stderr, "fuzz harness: %s\n", r.status().ToString().c_str());
    std::abort();
  }
  return std::move(r).value();
}

/// A property the code under test promises: when it fails the input is a finding, reported as a
/// crash (libFuzzer saves the input).
inline void Expect(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz: property violated: %s\n", what);
    std::abort();
  }
}

/// The fuzz input read as numbers; past its end every read gives 0: for targets that build
/// structured inputs (poses, points, options) from the bytes.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
  bool done() const { return p_ == end_; }
  std::uint8_t U8() { return p_ == end_ ? 0 : *p_++; }
  // centre + span * [-1, 1), or now and then a value no sensor should send.
  double Value(double centre, double span) {
    const std::uint8_t tag = U8();
    if (tag == 255) {
      static constexpr double kSpecial[] = {std::numeric_limits<double>::quiet_NaN(),
                                            std::numeric_limits<double>::infinity(),
                                            -std::numeric_limits<double>::infinity(),
                                            1e300,
                                            -1e300,
                                            1e-300,
                                            1e9,
                                            -1e9};
      return kSpecial[U8() % 8];
    }
    const int v = static_cast<std::int16_t>(tag | (U8() << 8));
    return centre + span * v / 32768.0;
  }

 private:
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

}  // namespace sketchnav::fuzz
