# hand/joint_angles: the twelve joint angles from the eleven orientations (hand/JointAngles).
add_library(plexus_hand_joint_angles_math STATIC hand_joint_angles.cpp)
target_link_libraries(plexus_hand_joint_angles_math PUBLIC
  plexus_hand_layout plexus_orientation_estimation Eigen3::Eigen)
set_target_properties(plexus_hand_joint_angles_math PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(plexus_hand_joint_angles STATIC joint_angles.cpp)
# The estimate's message conversions are the orientation plugin's (one place for them).
target_link_libraries(plexus_hand_joint_angles PUBLIC
  plexus_hand_joint_angles_math plexus_orientation_components plexus)
add_dependencies(plexus_hand_joint_angles plexus_msgs)
set_target_properties(plexus_hand_joint_angles PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden)

if(PLEXUS_BUILD_TESTS)
  # Against the simulated hand's kinematic chain.
  plexus_component_test(plexus_hand_hand_joint_angles_test SOURCES hand_joint_angles_test.cpp
    LIBRARIES plexus_hand_joint_angles_math plexus_hand_simulated_hand_model)
  plexus_component_test(plexus_hand_joint_angles_test
    SOURCES joint_angles_test.cpp LIBRARIES plexus_hand_joint_angles)
endif()
