sketchnav_add_module(graph
  SOURCES src/region_graph.cpp src/io.cpp src/validate.cpp src/query.cpp src/floors.cpp
    src/export.cpp src/graph_util.cpp src/naming.cpp src/walls.cpp
  PUBLIC_DEPS sketchnav::core)
