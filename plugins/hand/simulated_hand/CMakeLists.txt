# hand/simulated_hand: hand/SimulatedHand, the twelve bellows DOF, their pressure loops, the
# kinematic chain and ideal IMUs with noise and bias.
add_library(plexus_hand_simulated_hand_model STATIC hand_model.cpp pressure_loop.cpp)
target_link_libraries(plexus_hand_simulated_hand_model PUBLIC plexus_hand_layout Eigen3::Eigen)
set_target_properties(plexus_hand_simulated_hand_model PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(PLEXUS_BUILD_TESTS)
  plexus_component_test(plexus_hand_pressure_loop_test
    SOURCES pressure_loop_test.cpp LIBRARIES plexus_hand_simulated_hand_model)
  plexus_component_test(plexus_hand_hand_model_test
    SOURCES hand_model_test.cpp LIBRARIES plexus_hand_simulated_hand_model)
endif()

add_library(plexus_hand_simulated_hand STATIC simulated_hand.cpp)
# The IMU message conversions are the orientation plugin's (one place for them).
target_link_libraries(plexus_hand_simulated_hand PUBLIC
  plexus_hand_simulated_hand_model plexus_orientation_components plexus)
add_dependencies(plexus_hand_simulated_hand plexus_msgs)
set_target_properties(plexus_hand_simulated_hand PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden)

if(PLEXUS_BUILD_TESTS)
  plexus_component_test(plexus_hand_simulated_hand_test
    SOURCES simulated_hand_test.cpp LIBRARIES plexus_hand_simulated_hand)
endif()
