sketchnav_add_module(agent
  SOURCES src/agent.cpp src/options.cpp
  PUBLIC_DEPS sketchnav::core sketchnav::graph sketchnav::map sketchnav::plan)
