# Benchmark programs (Google Benchmark), built with -DSKETCHNAV_BUILD_BENCHMARKS=ON (preset
# `bench`) and run by scripts/bench.sh, which writes docs/benchmarks.md. Not run by `make test`.
# scripts/bench.sh runs sketch_bench and sketch_quality itself and every other *_bench program
# of this folder with its default arguments.

# RasterToGraph speed on 1000 x 1000 and 4000 x 4000 px plans, one core, peak memory.
add_executable(sketch_bench sketch_bench.cpp)
target_link_libraries(sketch_bench PRIVATE sketchnav::sketch sketchnav::fixtures
                                           benchmark::benchmark opencv_core)
sketchnav_set_warnings(sketch_bench)

# Room-segmentation quality table over the labelled synthetic test set.
add_executable(sketch_quality quality_table.cpp)
target_link_libraries(sketch_quality PRIVATE sketchnav::sketch sketchnav::fixtures opencv_core)
sketchnav_set_warnings(sketch_quality)

# A* planner speed (lib/plan).
if(TARGET sketchnav_plan)
  add_executable(plan_bench plan_bench.cpp)
  target_link_libraries(plan_bench PRIVATE sketchnav::plan benchmark::benchmark)
  sketchnav_set_warnings(plan_bench)
endif()

# Dynamic-layer update, distance transforms, base cost and the 3D distance field (lib/map).
if(TARGET sketchnav_map)
  add_executable(map_bench map_bench.cpp)
  target_link_libraries(map_bench PRIVATE sketchnav::map benchmark::benchmark)
  sketchnav_set_warnings(map_bench)
endif()

# Agent::Step and the replanning cycle on the six-rooms sample (lib/agent).
if(TARGET sketchnav_agent)
  add_executable(agent_bench agent_bench.cpp)
  target_link_libraries(agent_bench PRIVATE sketchnav::agent benchmark::benchmark)
  target_compile_definitions(agent_bench PRIVATE
    SKETCHNAV_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  sketchnav_set_warnings(agent_bench)
endif()

# Alignment stages (lib/align): preprocessing, model, global search, ICP, Ceres, whole Align on a
# 20k-point synthetic scan; success sweep over random unknown poses.
if(TARGET sketchnav_align)
  add_executable(align_bench align_bench.cpp)
  target_link_libraries(align_bench PRIVATE sketchnav::align sketchnav::graph benchmark::benchmark)
  # The stages one by one: the private header stages.hpp of lib/align/src.
  target_include_directories(align_bench PRIVATE ${PROJECT_SOURCE_DIR}/lib/align/src)
  sketchnav_set_warnings(align_bench)
endif()

# Alignment accuracy / speed / ambiguity table over simulated scans of the samples (issue 3).
add_executable(align_quality align_quality.cpp)
target_link_libraries(align_quality PRIVATE sketchnav::align sketchnav::sim sketchnav::sketch
                                            sketchnav::fixtures)
target_include_directories(align_quality PRIVATE ${PROJECT_SOURCE_DIR}/lib/align/src)
target_compile_definitions(align_quality PRIVATE SKETCHNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
sketchnav_set_warnings(align_quality)

# Change-detection quality table over simulated scans of changed buildings (issue 3).
add_executable(changes_quality changes_quality.cpp)
target_link_libraries(changes_quality PRIVATE sketchnav::align sketchnav::sim sketchnav::sketch)
target_compile_definitions(changes_quality PRIVATE SKETCHNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
sketchnav_set_warnings(changes_quality)

# RasterToGraph on simulated SLAM maps in three export styles: validity, recall / precision / IoU,
# coverage of the building's free space, connectivity.
add_executable(slam_quality slam_quality.cpp)
target_link_libraries(slam_quality PRIVATE sketchnav::fixtures opencv_core)
sketchnav_set_warnings(slam_quality)

# Plans on simulated SLAM maps: their reported clearances against the maps' occupied pixels.
add_executable(plan_clearance plan_clearance.cpp)
target_link_libraries(plan_clearance PRIVATE sketchnav::fixtures sketchnav::plan)
sketchnav_set_warnings(plan_clearance)

# The raster property test at scale: thousands of generated and perturbed plans through
# RasterToGraph; invalid graphs, the repair net's actions by kind, refusals, time.
add_executable(raster_property raster_property.cpp)
target_link_libraries(raster_property PRIVATE sketchnav::fixtures opencv_core)
sketchnav_set_warnings(raster_property)
