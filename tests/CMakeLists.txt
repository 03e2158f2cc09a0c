# Unit tests mirror lib/; CLI tests run the real binary. Test data is found through
# SKETCHNAV_TEST_DATA_DIR / SKETCHNAV_SOURCE_DIR, never the working directory.
include(GoogleTest)

# sketchnav_add_test(<name> SOURCES ... LIBS ...): one GoogleTest executable, tests discovered.
function(sketchnav_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gmock GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    SKETCHNAV_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    SKETCHNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SKETCHNAV_BINARY="$<TARGET_FILE:sketchnav>")
  sketchnav_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(unit)
add_subdirectory(cli)
# The installed package: find_package(sketchnav) from a consumer project.
add_subdirectory(install)
# The fuzz targets, as replay tests over their corpora (tests/fuzz/README.md).
if(NOT SKETCHNAV_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
