# rendering (PNG / SVG / preview)
sketchnav_add_test(viz_render_test SOURCES render_test.cpp
  LIBS sketchnav::viz opencv_core opencv_imgcodecs)
# alignment overlay (points on the floor picture)
sketchnav_add_test(viz_overlay_test SOURCES overlay_test.cpp
  LIBS sketchnav::viz opencv_core opencv_imgcodecs)
