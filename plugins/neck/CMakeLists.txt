# The plexus_neck plugin: the soft robotic neck of "Test bench for evaluation of a soft robotic
# link" (the soft-neck paper: a spring spine bent by three cables, an MPU-9250 on its mobile
# platform), simulated and real; README.md lists the components. Each folder builds a static
# library of its own (README.md in each) that the plugin links.

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Sources include "neck/<folder>/<file>.h" and the std helpers "std/common/<file>.h", from the
# plugins/ directory.
cmake_path(GET CMAKE_CURRENT_SOURCE_DIR PARENT_PATH PLEXUS_NECK_INCLUDE_DIR)

add_subdirectory(imu_link)
add_subdirectory(kinematics)
add_subdirectory(simulated_neck)
add_subdirectory(tilt)

plexus_add_plugin(plexus_neck
  SOURCES plugin.cpp
  LIBRARIES plexus_neck_imu_link plexus_neck_simulated_neck plexus_neck_kinematics plexus_neck_tilt
  INSTALL)
