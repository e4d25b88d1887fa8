# hand/SensorHub: the hand's eleven BNO055 behind a sensor hub, over a serial line or UDP
# (README.md, PROTOCOL.md).
#   plexus_hand_sensor_hub: the protocol (hub_protocol), the clock map (hub_clock), the UDP link
#     thread (udp_link) and the driver component (sensor_hub).
#   plexus_hand_simulated_hub: the simulated hub on a PTY or loopback UDP, for tests and for
#     graphs run without the hand, with its sensors resting or BNO055 register models
#     (bno055_source); hand_hub_sim is it as a program.

add_library(plexus_hand_sensor_hub STATIC hub_protocol.cpp hub_clock.cpp udp_link.cpp
  sensor_hub.cpp)
target_include_directories(plexus_hand_sensor_hub PUBLIC "${PLEXUS_HAND_INCLUDE_DIR}")
# libplexus after the archive on the plugin's link line (as plugins/neck/imu_link says).
# hand/bno055's scales (ToSi); plexus_orientation_components for its message conversion.
target_link_libraries(plexus_hand_sensor_hub PUBLIC plexus_hand_layout plexus_hand_bno055
  plexus_common_framing plexus_common_net plexus_common_serial plexus_orientation_components
  plexus Threads::Threads)
add_dependencies(plexus_hand_sensor_hub plexus_msgs)
set_target_properties(plexus_hand_sensor_hub PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden)

add_library(plexus_hand_simulated_hub STATIC simulated_hub.cpp bno055_source.cpp)
target_link_libraries(plexus_hand_simulated_hub PUBLIC plexus_hand_sensor_hub
  plexus_hand_bno055_sim)
set_target_properties(plexus_hand_simulated_hub PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_executable(hand_hub_sim hand_hub_sim_main.cpp)
target_link_libraries(hand_hub_sim PRIVATE plexus_hand_simulated_hub)
set_target_properties(hand_hub_sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

if(PLEXUS_BUILD_TESTS)
  plexus_component_test(plexus_hand_hub_protocol_test
    SOURCES hub_protocol_test.cpp LIBRARIES plexus_hand_sensor_hub)
  plexus_component_test(plexus_hand_hub_clock_test
    SOURCES hub_clock_test.cpp LIBRARIES plexus_hand_sensor_hub)
  plexus_component_test(plexus_hand_bno055_source_test
    SOURCES bno055_source_test.cpp LIBRARIES plexus_hand_simulated_hub)
  plexus_component_test(plexus_hand_sensor_hub_test
    SOURCES sensor_hub_test.cpp LIBRARIES plexus_hand_simulated_hub)
  # The sketch, built for the host against the fake Arduino API.
  plexus_component_test(plexus_hand_hub_firmware_test
    SOURCES firmware/hand_hub_test.cpp LIBRARIES plexus_hand_sensor_hub plexus_common_fake_arduino)
endif()
