sketchnav_add_module(plan
  SOURCES src/astar.cpp src/guide.cpp src/minco.cpp src/velocity.cpp src/optimizer.cpp src/safety.cpp src/goal.cpp
    src/pipeline.cpp src/static_map.cpp src/multi_floor.cpp src/mission.cpp
  PUBLIC_DEPS sketchnav::core sketchnav::graph sketchnav::map
  PRIVATE_DEPS Ceres::ceres)
