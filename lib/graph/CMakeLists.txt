sketchnav_add_module(graph
  SOURCES src/region_graph.cpp
  PUBLIC_DEPS sketchnav::core)
