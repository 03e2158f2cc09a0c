# Alignment core: synthetic scans of tiny test graphs with known poses (align-core).
sketchnav_add_test(align_test SOURCES align_test.cpp LIBS sketchnav::align sketchnav::graph)

# Alignment files, localisation and changes. AlignmentSchemaTest validates the written files
# against formats/*.schema.json with tests/tools/validate_json.py (/usr/bin/python3 + jsonschema).
sketchnav_add_test(align_outputs_test
  SOURCES alignment_io_test.cpp locate_test.cpp changes_test.cpp
  LIBS sketchnav::align sketchnav::graph)
