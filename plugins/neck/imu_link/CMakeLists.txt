# neck/ImuLink: the neck's MPU-9250 on an Arduino over a serial line (README.md, PROTOCOL.md).
#   plexus_neck_imu_link: the protocol (imu_protocol) and the driver component.
#   With tests: the simulated board on a PTY (simulated_imu), the neck_imu_sim program, the unit
#   tests, and the sketch built for the host against the fake Arduino API.

add_library(plexus_neck_imu_link STATIC imu_protocol.cpp imu_link.cpp)
target_include_directories(plexus_neck_imu_link PUBLIC "${PLEXUS_NECK_INCLUDE_DIR}")
# libplexus after the archive on the plugin's link line: with the toolchain's --as-needed, a
# libplexus named only before it would be dropped from the plugin's needed libraries.
# plexus_orientation_components for its message conversion (the samples' axes).
target_link_libraries(plexus_neck_imu_link PUBLIC plexus_common_serial plexus_common_framing
  plexus_orientation_components plexus Threads::Threads)
add_dependencies(plexus_neck_imu_link plexus_msgs)
set_target_properties(plexus_neck_imu_link PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden)

if(PLEXUS_BUILD_TESTS)
  plexus_component_test(plexus_neck_imu_protocol_test
    SOURCES imu_protocol_test.cpp LIBRARIES plexus_neck_imu_link)
  # The board on a pseudo-terminal, for the driver's tests and for graphs run without the robot.
  add_library(plexus_neck_simulated_imu STATIC simulated_imu.cpp)
  target_link_libraries(plexus_neck_simulated_imu PUBLIC plexus_neck_imu_link)
  plexus_component_test(plexus_neck_imu_link_test
    SOURCES imu_link_test.cpp LIBRARIES plexus_neck_simulated_imu plexus_common_serial_testing)
  add_executable(neck_imu_sim neck_imu_sim_main.cpp)
  target_link_libraries(neck_imu_sim PRIVATE plexus_neck_simulated_imu)
  set_target_properties(neck_imu_sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
  # The sketch, built for the host against the fake Arduino API.
  plexus_component_test(plexus_neck_imu_firmware_test
    SOURCES firmware/neck_imu_test.cpp LIBRARIES plexus_neck_imu_link plexus_common_fake_arduino)
endif()
