cmake_minimum_required(VERSION 3.22)
# C is enabled only because PCL's VTK config needs MPI::MPI_C (see docs/architecture.md).
project(sketchnav VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# No GNU extensions: keeps floating point contraction off, which determinism relies on.
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# ccache, when installed, makes rebuilds on the same machine (CI after a session) much faster.
# CCACHE_BASEDIR makes its keys relative to the source tree, so another checkout of the same
# commit (a CI clone, a worktree) hits the same cache entries.
find_program(SKETCHNAV_CCACHE ccache)
if(SKETCHNAV_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR}
                                  ${SKETCHNAV_CCACHE})
endif()

option(SKETCHNAV_WERROR "Treat compiler warnings as errors" OFF)
option(SKETCHNAV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SKETCHNAV_BUILD_TESTS "Build the unit and CLI tests" ON)
option(SKETCHNAV_BUILD_BENCHMARKS "Build the benchmark programs" OFF)
option(SKETCHNAV_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (Clang)" OFF)
if(SKETCHNAV_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SKETCHNAV_BUILD_FUZZERS needs Clang (libFuzzer): use the preset `fuzz`")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(CompilerOptions)
include(dependencies)

add_subdirectory(lib/core)
add_subdirectory(lib/graph)
add_subdirectory(lib/io)
add_subdirectory(lib/align)
add_subdirectory(lib/sim)
add_subdirectory(lib/map)
add_subdirectory(lib/plan)
add_subdirectory(lib/agent)
add_subdirectory(lib/sketch)
add_subdirectory(lib/viz)
add_subdirectory(lib/fixtures)
add_subdirectory(tools/sketchnav)

if(SKETCHNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SKETCHNAV_BUILD_BENCHMARKS)
  add_subdirectory(tests/bench)
endif()
if(SKETCHNAV_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

install(TARGETS sketchnav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
include(cmake/install.cmake)
