add_subdirectory(graph)
add_subdirectory(reflect)
add_subdirectory(runtime)
add_subdirectory(testing)
add_subdirectory(monitor)

# core/src/text_file.cpp: reading users' text files with a size limit.
plexus_test(text_file_test SOURCES text_file_test.cpp LIBRARIES plexus)

# core/src/component_instance.cpp: the boundary around every call into a component.
plexus_test(component_instance_test SOURCES component_instance_test.cpp LIBRARIES plexus)
