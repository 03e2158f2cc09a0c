add_executable(sketchnav
  main.cpp
  cmd_sketch2graph.cpp
  cmd_samples.cpp
  cmd_graph.cpp
  cmd_render.cpp
  cmd_align.cpp
  cmd_plan.cpp)
target_link_libraries(sketchnav PRIVATE sketchnav::sketch sketchnav::viz sketchnav::graph
                                        CLI11::CLI11)
target_link_libraries(sketchnav PRIVATE sketchnav::plan)
target_link_libraries(sketchnav PRIVATE sketchnav::align sketchnav::sim)
# `sketchnav samples` only: the synthetic building generator.
target_link_libraries(sketchnav PRIVATE sketchnav::fixtures)
# Cloud files (align, samples).
target_link_libraries(sketchnav PRIVATE sketchnav::io)
target_compile_definitions(sketchnav PRIVATE SKETCHNAV_VERSION="${PROJECT_VERSION}")
sketchnav_set_warnings(sketchnav)
sketchnav_set_lean_linking(sketchnav)
