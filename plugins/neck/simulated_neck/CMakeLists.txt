# neck/simulated_neck: neck/SimulatedNeck, the bending spine with its payload and the tip IMU.
add_library(plexus_neck_simulated_neck STATIC simulated_neck.cpp)
# The IMU message conversions are the orientation plugin's (one place for them).
target_link_libraries(plexus_neck_simulated_neck PUBLIC
  plexus_neck_kinematics plexus_orientation_components plexus)
add_dependencies(plexus_neck_simulated_neck plexus_msgs)
set_target_properties(plexus_neck_simulated_neck PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden)

if(PLEXUS_BUILD_TESTS)
  plexus_component_test(plexus_neck_simulated_neck_test
    SOURCES simulated_neck_test.cpp LIBRARIES plexus_neck_simulated_neck)
endif()
