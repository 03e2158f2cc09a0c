# OpenCV core + imgproc (raster plans), dxflib + CGAL (CAD plans) stay private to this module;
# image files are read and written through sketchnav::io.
sketchnav_add_module(sketch
  SOURCES
    # shared by both pipelines
    src/classify.cpp
    src/labels.cpp
    src/repair.cpp
    # raster pipeline
    src/plan_image.cpp
    src/raster_graph.cpp
    src/raster_input.cpp
    src/raster_options.cpp
    src/raster_segment.cpp
    # dxf pipeline
    src/dxf_arrangement.cpp
    src/dxf_layers.cpp
    src/dxf_read.cpp
    src/dxf_to_graph.cpp
    src/dxf_units.cpp
  PUBLIC_DEPS sketchnav::graph sketchnav::io
  PRIVATE_DEPS opencv_core opencv_imgproc sketchnav_dxflib CGAL::CGAL)
# dxf pipeline: CGAL's arrangement DCEL downcasts its own base classes, which UBSan's vptr check
# reports as a false positive.
if(SKETCHNAV_SANITIZE)
  set_source_files_properties(src/dxf_arrangement.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()
