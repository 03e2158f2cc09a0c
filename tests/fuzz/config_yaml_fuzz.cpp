// Fuzz target: the two small YAML inputs of `sketchnav sketch2graph`, floors.yaml
// (formats/floors.md) and the DXF layers.yaml (DxfOptions roles), chosen by the first byte so
// that one corpus serves both. Every outcome is a Status, never a crash or a hang.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.hpp"
#include "sketchnav/graph/floors.hpp"
#include "sketchnav/sketch/dxf_layers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sketchnav;
  if (size == 0) return 0;
  const std::string text = fuzz::Bytes(data + 1, size - 1);
  if (data[0] % 2 == 0) {
    (void)graph::LoadFloorsYaml(fuzz::WriteInput(text, "floors.yaml"));
  } else {
    (void)sketch::LoadLayerRoles(fuzz::WriteInput(text, "layers.yaml"), sketch::DxfOptions{});
  }
  return 0;
}
