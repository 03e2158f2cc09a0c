# Alignment core: synthetic scans of tiny test graphs with known poses (align-core).
sketchnav_add_test(align_test SOURCES align_test.cpp LIBS sketchnav::align sketchnav::graph)
# align_test and align_refine_test include the private header stages.hpp from lib/align/src.
target_include_directories(align_test PRIVATE ${PROJECT_SOURCE_DIR}/lib/align/src)

# Alignment files, localisation and changes. AlignmentSchemaTest validates the written files
# against formats/*.schema.json with tests/tools/validate_json.py (/usr/bin/python3 + jsonschema).
sketchnav_add_test(align_outputs_test
  SOURCES alignment_io_test.cpp locate_test.cpp changes_test.cpp
  LIBS sketchnav::align sketchnav::graph)

# Per-hypothesis refinement: Ceres residuals (Jacobian vs finite differences), se2 / sim2 /
# xyz-yaw known answers, ICP's field-backed nearest-point search (alignspd).
sketchnav_add_test(align_refine_test SOURCES refine_test.cpp LIBS sketchnav::align sketchnav::graph)
target_include_directories(align_refine_test PRIVATE ${PROJECT_SOURCE_DIR}/lib/align/src)

# A 250 m x 200 m synthetic office floor aligned from no guess with default options (issue 17).
sketchnav_add_test(align_large_floor_test
  SOURCES large_floor_test.cpp
  LIBS sketchnav::align sketchnav::graph sketchnav::sim sketchnav::fixtures)
