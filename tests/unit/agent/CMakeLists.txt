sketchnav_add_test(agent_test
  SOURCES agent_test.cpp
  LIBS sketchnav::agent)
