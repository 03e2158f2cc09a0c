
sketchnav_add_test(sketch_classify_test SOURCES classify_test.cpp LIBS sketchnav::sketch)
# dxf pipeline
sketchnav_add_test(sketch_dxf_test SOURCES dxf_pipeline_test.cpp dxf_read_test.cpp dxf_synth_test.cpp
  LIBS sketchnav::sketch)
# rendering (PNG / SVG / preview)
sketchnav_add_test(sketch_render_test SOURCES render_test.cpp
  LIBS sketchnav::sketch opencv_core opencv_imgcodecs)
# synthetic plans and scoring
sketchnav_add_test(sketch_synth_test SOURCES synth_test.cpp score_test.cpp LIBS sketchnav::sketch)
