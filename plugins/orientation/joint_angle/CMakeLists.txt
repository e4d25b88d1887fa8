# The decomposition is the estimation library's (Eigen only, for tools too); the component is the
# plugin's.
target_sources(plexus_orientation_estimation PRIVATE swing_twist.cpp euler_zyx.cpp)
target_sources(plexus_orientation_components PRIVATE joint_angle.cpp)
if(PLEXUS_BUILD_TESTS)
  plexus_orientation_test(plexus_orientation_swing_twist_test SOURCES swing_twist_test.cpp)
  plexus_orientation_test(plexus_orientation_euler_zyx_test SOURCES euler_zyx_test.cpp)
  plexus_orientation_component_test(plexus_orientation_joint_angle_test
    SOURCES joint_angle_test.cpp)
endif()
