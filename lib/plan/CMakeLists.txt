sketchnav_add_module(plan
  SOURCES src/astar.cpp src/guide.cpp src/minco.cpp src/velocity.cpp src/optimizer.cpp src/safety.cpp src/goal.cpp
    src/pipeline.cpp
  PUBLIC_DEPS sketchnav::core sketchnav::map
  PRIVATE_DEPS Ceres::ceres)
