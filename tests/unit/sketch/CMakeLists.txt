
sketchnav_add_test(sketch_classify_test SOURCES classify_test.cpp LIBS sketchnav::sketch)
# synthetic plans and scoring
sketchnav_add_test(sketch_synth_test SOURCES synth_test.cpp score_test.cpp LIBS sketchnav::sketch)
