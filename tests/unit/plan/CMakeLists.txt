sketchnav_add_test(plan_test
  SOURCES astar_test.cpp guide_test.cpp minco_test.cpp velocity_test.cpp optimizer_test.cpp safety_test.cpp goal_test.cpp
    pipeline_test.cpp multi_floor_test.cpp mission_test.cpp
  LIBS sketchnav::plan)
