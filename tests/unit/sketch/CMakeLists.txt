
sketchnav_add_test(sketch_classify_test SOURCES classify_test.cpp LIBS sketchnav::sketch)
