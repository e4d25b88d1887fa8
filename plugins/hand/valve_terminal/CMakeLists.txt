# hand/ValveTerminal: the hand's valve terminal over UDP (README.md, PROTOCOL.md).
#   plexus_hand_valve_terminal: the protocol, the host session, the pressure sensor, the terminal
#     model (on the simulated hand's pressure loop) and the component (on common/net's UDP
#     socket).
#   plexus_hand_simulated_valve_terminal: the terminal model on a UDP socket, and hand_valve_sim.

add_library(plexus_hand_valve_terminal STATIC
  valve_protocol.cpp host_session.cpp pressure_sensor.cpp terminal_model.cpp valve_terminal.cpp)
target_include_directories(plexus_hand_valve_terminal PUBLIC "${PLEXUS_HAND_INCLUDE_DIR}")
target_link_libraries(plexus_hand_valve_terminal PUBLIC plexus_hand_layout
                      plexus_hand_simulated_hand_model plexus_common_serial plexus_common_net
                      plexus_common_framing
                      plexus Threads::Threads)
add_dependencies(plexus_hand_valve_terminal plexus_msgs)
set_target_properties(plexus_hand_valve_terminal PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden)

add_library(plexus_hand_simulated_valve_terminal STATIC simulated_valve_terminal.cpp)
target_link_libraries(plexus_hand_simulated_valve_terminal PUBLIC plexus_hand_valve_terminal)
add_executable(hand_valve_sim hand_valve_sim_main.cpp)
target_link_libraries(hand_valve_sim PRIVATE plexus_hand_simulated_valve_terminal)
set_target_properties(hand_valve_sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")

if(PLEXUS_BUILD_TESTS)
  plexus_component_test(plexus_hand_valve_protocol_test
    SOURCES valve_protocol_test.cpp LIBRARIES plexus_hand_valve_terminal)
  plexus_component_test(plexus_hand_pressure_sensor_test
    SOURCES pressure_sensor_test.cpp LIBRARIES plexus_hand_valve_terminal)
  plexus_component_test(plexus_hand_terminal_model_test
    SOURCES terminal_model_test.cpp LIBRARIES plexus_hand_valve_terminal)
  plexus_component_test(plexus_hand_host_session_test
    SOURCES host_session_test.cpp LIBRARIES plexus_hand_valve_terminal)
  plexus_component_test(plexus_hand_valve_terminal_test
    SOURCES valve_terminal_test.cpp LIBRARIES plexus_hand_simulated_valve_terminal)
endif()
