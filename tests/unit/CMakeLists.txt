add_subdirectory(core)
add_subdirectory(graph)
add_subdirectory(sketch)
add_subdirectory(map)
