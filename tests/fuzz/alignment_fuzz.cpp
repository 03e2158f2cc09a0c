// Fuzz target: an alignment file (formats/alignment.md), as `sketchnav plan --align` reads it.
#include <cstddef>
#include <cstdint>

#include "fuzz_util.hpp"
#include "sketchnav/align/alignment_io.hpp"
#include "sketchnav/core/json_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sketchnav;
  core::Result<core::Json> json = core::ParseJson(fuzz::Bytes(data, size), "fuzz.align.json");
  if (!json.ok()) return 0;
  (void)align::AlignmentFromJson(*json, "fuzz.align.json");
  return 0;
}
