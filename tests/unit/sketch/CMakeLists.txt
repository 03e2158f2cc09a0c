
sketchnav_add_test(sketch_classify_test SOURCES classify_test.cpp LIBS sketchnav::sketch)
# dxf pipeline
sketchnav_add_test(sketch_dxf_test SOURCES dxf_pipeline_test.cpp dxf_read_test.cpp dxf_synth_test.cpp
  dxf_real_test.cpp repair_test.cpp LIBS sketchnav::sketch sketchnav::fixtures)
# repair_test includes the private header repair.hpp
target_include_directories(sketch_dxf_test PRIVATE ${PROJECT_SOURCE_DIR}/lib/sketch/src)
# segmentation quality on the synthetic test set (lib/fixtures), Bormann scores
sketchnav_add_test(sketch_quality_test SOURCES segmentation_quality_test.cpp
  LIBS sketchnav::sketch sketchnav::fixtures)
# raster pipeline (tests include its private headers from lib/sketch/src)
sketchnav_add_test(sketch_raster_test SOURCES raster_input_test.cpp raster_graph_test.cpp
  LIBS sketchnav::sketch sketchnav::fixtures sketchnav::io opencv_core opencv_imgproc
       opencv_imgcodecs)
target_include_directories(sketch_raster_test PRIVATE ${PROJECT_SOURCE_DIR}/lib/sketch/src)
# property test: generated and perturbed raster plans all give valid graphs
sketchnav_add_test(sketch_raster_property_test SOURCES raster_property_test.cpp
  LIBS sketchnav::fixtures)
