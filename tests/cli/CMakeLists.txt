# End-to-end tests of the sketchnav binary (SKETCHNAV_BINARY).
sketchnav_add_test(cli_sketch2graph_test
  SOURCES sketch2graph_bad_input_test.cpp sketch2graph_test.cpp samples_test.cpp
  LIBS sketchnav::graph)
add_dependencies(cli_sketch2graph_test sketchnav)
# sketchnav align / align locate (issue 3).
sketchnav_add_test(cli_align_test SOURCES align_test.cpp LIBS sketchnav::align sketchnav::graph)
add_dependencies(cli_align_test sketchnav)
# sketchnav plan (issue 4).
sketchnav_add_test(cli_plan_test SOURCES plan_test.cpp plan_clearance_test.cpp LIBS sketchnav::core)
add_dependencies(cli_plan_test sketchnav)
