# Fuzz targets (tests/fuzz/README.md). With SKETCHNAV_BUILD_FUZZERS=ON (Clang, preset `fuzz`):
# libFuzzer executables <name>_fuzz. In the test build: <name>_replay, which ctest runs over
# corpus/<name>/ (seeds and every input that once found a bug) as test fuzz_replay.<name>.

# sketchnav_add_fuzz_target(<name> LIBS ... [DEFINES ...]): <name>_fuzz.cpp defines
# LLVMFuzzerTestOneInput.
function(sketchnav_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBS;DEFINES" ${ARGN})
  if(SKETCHNAV_BUILD_FUZZERS)
    set(exe ${name}_fuzz)
    add_executable(${exe} ${name}_fuzz.cpp)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    set(exe ${name}_replay)
    add_executable(${exe} ${name}_fuzz.cpp replay_main.cpp)
    add_test(NAME fuzz_replay.${name}
             COMMAND ${exe} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  endif()
  target_link_libraries(${exe} PRIVATE ${ARG_LIBS})
  target_compile_definitions(${exe} PRIVATE ${ARG_DEFINES})
  sketchnav_set_warnings(${exe})
endfunction()

sketchnav_add_fuzz_target(graph LIBS sketchnav::graph sketchnav::plan)
sketchnav_add_fuzz_target(obstacles LIBS sketchnav::graph sketchnav::plan)
sketchnav_add_fuzz_target(mission LIBS sketchnav::agent)
sketchnav_add_fuzz_target(agent LIBS sketchnav::agent sketchnav::graph
  DEFINES SKETCHNAV_FUZZ_AGENT_GRAPH="${PROJECT_SOURCE_DIR}/tests/data/agent/six-rooms.graph.json")
sketchnav_add_fuzz_target(config_yaml LIBS sketchnav::graph sketchnav::sketch)
sketchnav_add_fuzz_target(alignment LIBS sketchnav::align)
sketchnav_add_fuzz_target(align LIBS sketchnav::align sketchnav::graph sketchnav::sim
  DEFINES SKETCHNAV_FUZZ_ALIGN_GRAPH="${PROJECT_SOURCE_DIR}/tests/data/agent/six-rooms.graph.json")
sketchnav_add_fuzz_target(cloud LIBS sketchnav::io sketchnav::graph)
sketchnav_add_fuzz_target(sketch LIBS sketchnav::sketch)
sketchnav_add_fuzz_target(image LIBS sketchnav::io sketchnav::graph)
