# The plexus_hand plugin: the 12-DOF pneumatic hand of "Pose Estimation and Tracking Control of a
# Pneumatic Soft Robotic Hand" (the hand paper: eleven BNO055 units, a valve terminal, one MEKF per
# finger, 2-DOF tracking control per DOF), simulated and real; README.md lists the components.
# Each folder builds a static library of its own (README.md in each) that the plugin links.

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Sources include "hand/<folder>/<file>.h", from the plugins/ directory.
cmake_path(GET CMAKE_CURRENT_SOURCE_DIR PARENT_PATH PLEXUS_HAND_INCLUDE_DIR)

add_library(plexus_hand_layout INTERFACE)
target_include_directories(plexus_hand_layout INTERFACE "${PLEXUS_HAND_INCLUDE_DIR}")

if(PLEXUS_BUILD_TESTS)
  plexus_component_test(plexus_hand_layout_test
    SOURCES layout/hand_layout_test.cpp LIBRARIES plexus_hand_layout)
endif()

add_subdirectory(bno055)
add_subdirectory(sensor_hub)
add_subdirectory(simulated_hand)
add_subdirectory(joint_angles)
add_subdirectory(tracking_control)
add_subdirectory(valve_terminal)

plexus_add_plugin(plexus_hand
  SOURCES plugin.cpp
  LIBRARIES plexus_hand_bno055 plexus_hand_joint_angles plexus_hand_sensor_hub
    plexus_hand_simulated_bno055 plexus_hand_simulated_hand plexus_hand_tracking_control
    plexus_hand_valve_terminal
  INSTALL)
