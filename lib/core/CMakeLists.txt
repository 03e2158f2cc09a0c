sketchnav_add_module(core
  SOURCES src/status.cpp src/geometry.cpp src/rng.cpp src/file_io.cpp src/json_util.cpp
          src/format.cpp src/large_alloc.cpp
  PUBLIC_DEPS Eigen3::Eigen nlohmann_json::nlohmann_json yaml-cpp)
