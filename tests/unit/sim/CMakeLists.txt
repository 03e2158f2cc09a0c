sketchnav_add_test(sim_lidar_test
  SOURCES lidar_test.cpp
  LIBS sketchnav::sim)
