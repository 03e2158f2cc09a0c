sketchnav_add_test(core_test
  SOURCES status_test.cpp geometry_test.cpp rng_test.cpp file_io_test.cpp json_util_test.cpp format_test.cpp
          large_alloc_test.cpp numeric_test.cpp
  LIBS sketchnav::core)
