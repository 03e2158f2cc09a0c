// Fuzz target: the `agent:` section of a mission YAML file (formats/mission.md): every key,
// nested section and range rule of AgentOptions. The options read must validate.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.hpp"
#include "sketchnav/agent/agent.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sketchnav;
  const std::string path = fuzz::WriteInput(fuzz::Bytes(data, size), "mission.yaml");
  core::Result<agent::AgentOptions> options = agent::LoadAgentOptionsFile(path);
  if (options.ok()) fuzz::Expect(options->Validate().ok(), "options read are valid");
  return 0;
}
