# Image codecs, checked against OpenCV's imgcodecs (linked by this test only, never the product).
sketchnav_add_test(io_image_test SOURCES image_test.cpp
  LIBS sketchnav::io opencv_core opencv_imgproc opencv_imgcodecs)
