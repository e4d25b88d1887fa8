add_subdirectory(can)
add_subdirectory(canopen)
add_subdirectory(graph)
add_subdirectory(launch)
add_subdirectory(reflect)
add_subdirectory(runtime)
add_subdirectory(testing)
add_subdirectory(monitor)
add_subdirectory(util)

# core/src/component_instance.cpp: the boundary around every call into a component.
plexus_test(component_instance_test SOURCES component_instance_test.cpp
  LIBRARIES plexus_base_internal)
