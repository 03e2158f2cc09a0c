
sketchnav_add_test(graph_naming_test SOURCES naming_test.cpp LIBS sketchnav::graph)

# GraphSchemaTest.* (in io_test.cpp) writes graphs and validates them against
# formats/region_graph.schema.json with tests/tools/validate_json.py (/usr/bin/python3 + jsonschema).
sketchnav_add_test(graph_test
  SOURCES io_test.cpp validate_test.cpp query_test.cpp floors_test.cpp export_test.cpp
  LIBS sketchnav::graph)

sketchnav_add_test(graph_walls_test SOURCES walls_test.cpp LIBS sketchnav::graph)
