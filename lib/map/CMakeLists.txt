sketchnav_add_module(map
  SOURCES src/grid2d.cpp src/inflation.cpp src/plan_cost.cpp
          src/structural_layer.cpp src/dynamic_update.cpp
          src/region_state.cpp src/local_map3d.cpp
  PUBLIC_DEPS sketchnav::core sketchnav::graph)
