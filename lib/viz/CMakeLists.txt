# Pictures: region graphs (PNG / SVG), the sketch2graph preview, the alignment overlay and the
# plan picture, drawn with OpenCV core + imgproc (private; no OpenCV type in the headers) and
# encoded through sketchnav::io.
sketchnav_add_module(viz
  SOURCES
    src/mat_image.cpp
    src/overlay.cpp
    src/plan_render.cpp
    src/render.cpp
  PUBLIC_DEPS sketchnav::graph sketchnav::sketch
  PRIVATE_DEPS sketchnav::io opencv_core opencv_imgproc)
