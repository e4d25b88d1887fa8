# The plexus_neck plugin: the soft neck of "Test bench for evaluation of a soft robotic link"
# (README.md lists the components). Each folder builds a static library of its own, which the
# plugin links.

# Sources include "neck/<folder>/<file>.h", from the plugins/ directory.
cmake_path(GET CMAKE_CURRENT_SOURCE_DIR PARENT_PATH PLEXUS_NECK_PLUGIN_INCLUDE_DIR)

add_subdirectory(imu_link)

plexus_add_plugin(plexus_neck
  SOURCES plugin.cpp
  LIBRARIES plexus_neck_imu_link
  INSTALL)
