# Image codecs, checked against OpenCV's imgcodecs (linked by this test only, never the product).
sketchnav_add_test(io_image_test SOURCES image_test.cpp
  LIBS sketchnav::io opencv_core opencv_imgproc opencv_imgcodecs)

# Cloud readers / writers. pcl_io (PCL's own PCD writer and reader, the independent cross-check)
# is linked into this test only; the library never uses it.
find_library(SKETCHNAV_PCL_IO_LIBRARY NAMES pcl_io REQUIRED)
sketchnav_add_test(io_cloud_test
  SOURCES cloud_io_test.cpp
  LIBS sketchnav::io sketchnav::core ${SKETCHNAV_PCL_IO_LIBRARY} pcl_common)
target_include_directories(io_cloud_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(io_cloud_test PRIVATE ${PCL_DEFINITIONS})
