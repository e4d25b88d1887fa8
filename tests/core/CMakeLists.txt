add_subdirectory(graph)
add_subdirectory(reflect)
add_subdirectory(runtime)
add_subdirectory(testing)
