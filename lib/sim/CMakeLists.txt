# The simulator: so far the simulated world and the LiDAR ray caster.
sketchnav_add_module(sim
  SOURCES src/lidar.cpp
  PUBLIC_DEPS sketchnav::core sketchnav::graph Eigen3::Eigen)
