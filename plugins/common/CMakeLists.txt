# Code that more than one plugin's drivers use; no plugin of its own.
#   plexus_common_serial: serial devices (serial/: SerialPort, the baud choices, SequenceTracker,
#     LinkCounters, SerialLink, the link thread a board's driver runs, ReadingQueue,
#     PseudoTerminal, a PTY that plays a USB serial board for tests and simulators, and board_sim,
#     the flags, device link and serve loop of the simulated boards' programs).
#   plexus_common_serial_testing: the fixture of a board driver's tests on the wall clock
#     (serial/driver_test_fixture.h), for the tests only.
#   plexus_common_framing: byte-stream framing (framing/: COBS, CRC-32C, little-endian fields),
#     for every framed protocol.
#   plexus_common_net: networks (net/: UdpSocket, a non-blocking IPv4 UDP socket, and
#     ParseIpv4Endpoint), for drivers of devices on UDP and their simulators.
#   plexus_common_fake_arduino: the Arduino API on the host, for tests of the sketches
#     (arduino/fake_arduino.h).

# Sources include "common/<folder>/<file>.h".
cmake_path(GET CMAKE_CURRENT_SOURCE_DIR PARENT_PATH PLEXUS_PLUGINS_INCLUDE_DIR)

add_library(plexus_common_serial STATIC
  serial/serial_port.cpp serial/serial_link.cpp serial/pseudo_terminal.cpp serial/board_sim.cpp)
target_include_directories(plexus_common_serial PUBLIC "${PLEXUS_PLUGINS_INCLUDE_DIR}")
target_link_libraries(plexus_common_serial PUBLIC plexus Threads::Threads)
add_dependencies(plexus_common_serial plexus_msgs)
set_target_properties(plexus_common_serial PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden)

# The fixture of a board driver's tests (serial/driver_test_fixture.h), header-only.
add_library(plexus_common_serial_testing INTERFACE)
target_link_libraries(plexus_common_serial_testing INTERFACE plexus_common_serial plexus_testing)

add_library(plexus_common_framing STATIC framing/cobs.cpp framing/little_endian.cpp)
target_include_directories(plexus_common_framing PUBLIC "${PLEXUS_PLUGINS_INCLUDE_DIR}")
set_target_properties(plexus_common_framing PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden)

add_library(plexus_common_net STATIC net/udp_socket.cpp)
target_include_directories(plexus_common_net PUBLIC "${PLEXUS_PLUGINS_INCLUDE_DIR}")
target_link_libraries(plexus_common_net PUBLIC plexus)
set_target_properties(plexus_common_net PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden)

add_library(plexus_common_fake_arduino INTERFACE)
target_include_directories(plexus_common_fake_arduino INTERFACE
  "${PLEXUS_PLUGINS_INCLUDE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/arduino/include")

if(PLEXUS_BUILD_TESTS)
  plexus_component_test(plexus_common_serial_port_test
    SOURCES serial/serial_port_test.cpp LIBRARIES plexus_common_serial)
  plexus_component_test(plexus_common_pseudo_terminal_test
    SOURCES serial/pseudo_terminal_test.cpp LIBRARIES plexus_common_serial)
  plexus_component_test(plexus_common_serial_link_test
    SOURCES serial/serial_link_test.cpp LIBRARIES plexus_common_serial)
  plexus_component_test(plexus_common_reading_queue_test
    SOURCES serial/reading_queue_test.cpp LIBRARIES plexus_common_serial)
  plexus_component_test(plexus_common_sequence_tracker_test
    SOURCES serial/sequence_tracker_test.cpp LIBRARIES plexus_common_serial)
  plexus_component_test(plexus_common_board_sim_test
    SOURCES serial/board_sim_test.cpp LIBRARIES plexus_common_serial)
  plexus_component_test(plexus_common_cobs_test
    SOURCES framing/cobs_test.cpp LIBRARIES plexus_common_framing)
  plexus_component_test(plexus_common_crc32c_test
    SOURCES framing/crc32c_test.cpp LIBRARIES plexus_common_framing)
  plexus_component_test(plexus_common_little_endian_test
    SOURCES framing/little_endian_test.cpp LIBRARIES plexus_common_framing)
  plexus_component_test(plexus_common_udp_socket_test
    SOURCES net/udp_socket_test.cpp LIBRARIES plexus_common_net)
endif()
