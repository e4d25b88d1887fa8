# neck/kinematics: the spring spine's kinematics (spine_kinematics.h, on Eigen and nothing of
# Plexus) and the components neck/InverseKinematics and neck/ForwardKinematics.
add_library(plexus_neck_kinematics STATIC spine_kinematics.cpp kinematics_components.cpp)
target_include_directories(plexus_neck_kinematics PUBLIC "${PLEXUS_NECK_INCLUDE_DIR}")
# libplexus after the archive on the plugin's link line: with the toolchain's --as-needed, a
# libplexus named only before it would be dropped from the plugin's needed libraries.
target_link_libraries(plexus_neck_kinematics PUBLIC Eigen3::Eigen plexus)
add_dependencies(plexus_neck_kinematics plexus_msgs)
set_target_properties(plexus_neck_kinematics PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden)

if(PLEXUS_BUILD_TESTS)
  plexus_component_test(plexus_neck_spine_kinematics_test
    SOURCES spine_kinematics_test.cpp LIBRARIES plexus_neck_kinematics)
  plexus_component_test(plexus_neck_kinematics_components_test
    SOURCES kinematics_components_test.cpp LIBRARIES plexus_neck_kinematics)
endif()
