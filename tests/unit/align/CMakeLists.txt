# Alignment core: synthetic scans of tiny test graphs with known poses (align-core).
sketchnav_add_test(align_test SOURCES align_test.cpp LIBS sketchnav::align sketchnav::graph)
