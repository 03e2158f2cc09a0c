
sketchnav_add_test(graph_naming_test SOURCES naming_test.cpp LIBS sketchnav::graph)
