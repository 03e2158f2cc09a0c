sketchnav_add_module(graph
  SOURCES src/region_graph.cpp src/naming.cpp
  PUBLIC_DEPS sketchnav::core)
