sketchnav_add_test(map_test
  SOURCES grid2d_test.cpp inflation_test.cpp plan_cost_test.cpp
  LIBS sketchnav::map)
sketchnav_add_test(map_layers_test
  SOURCES structural_layer_test.cpp dynamic_update_test.cpp
          region_state_test.cpp local_map3d_test.cpp
  LIBS sketchnav::map)
