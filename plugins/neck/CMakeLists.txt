# The plexus_neck plugin: the soft neck of "Test bench for evaluation of a soft robotic link" (a
# spring spine bent by three cables, an MPU-9250 on its mobile platform), simulated and real.
# Each folder is a static library of its own (README.md in each), which the plugin links.

# Sources include "neck/<folder>/<file>.h", from the plugins/ directory.
cmake_path(GET CMAKE_CURRENT_SOURCE_DIR PARENT_PATH PLEXUS_NECK_INCLUDE_DIR)

add_subdirectory(tilt)

plexus_add_plugin(plexus_neck
  SOURCES plugin.cpp
  LIBRARIES plexus_neck_tilt
  INSTALL)
