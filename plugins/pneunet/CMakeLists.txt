# The plexus_pneunet plugin: the PneuNet rig of "Which is the Best PID Variant for Pneumatic Soft
# Robots?" (the PneuNet study), simulated and real (README.md lists the components). Controllers
# and the tuner's search are generic and live in plugins/std.

# Sources include "pneunet/<component>/<file>.h" and the std helpers "std/common/<file>.h".
cmake_path(GET CMAKE_CURRENT_SOURCE_DIR PARENT_PATH PLEXUS_PLUGINS_INCLUDE_DIR)

add_library(plexus_pneunet_components STATIC
  actuator/actuator.cpp
  flex_calibration/flex_calibration.cpp
  rig_driver/rig_driver.cpp
  rig_driver/rig_protocol.cpp)
target_include_directories(plexus_pneunet_components PUBLIC "${PLEXUS_PLUGINS_INCLUDE_DIR}")
# libplexus after the archive on the plugin's link line: with the toolchain's --as-needed, a
# libplexus named only before it would be dropped from the plugin's needed libraries.
target_link_libraries(plexus_pneunet_components PUBLIC plexus_common_serial plexus Threads::Threads)
add_dependencies(plexus_pneunet_components plexus_msgs)
set_target_properties(plexus_pneunet_components PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden)

plexus_add_plugin(plexus_pneunet
  SOURCES plugin.cpp
  LIBRARIES plexus_pneunet_components
  INSTALL)

if(PLEXUS_BUILD_TESTS)
  plexus_component_test(plexus_pneunet_actuator_test
    SOURCES actuator/actuator_test.cpp LIBRARIES plexus_pneunet_components)
  plexus_component_test(plexus_pneunet_flex_calibration_test
    SOURCES flex_calibration/flex_calibration_test.cpp LIBRARIES plexus_pneunet_components)
  target_compile_definitions(plexus_pneunet_flex_calibration_test PRIVATE
    PNEUNET_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/flex_calibration/testdata")

  # The rig's board on a pseudo-terminal, for the driver's tests and for graph-level tests.
  add_library(plexus_pneunet_simulated_board STATIC rig_driver/simulated_board.cpp)
  target_link_libraries(plexus_pneunet_simulated_board PUBLIC plexus_pneunet_components)
  plexus_component_test(plexus_pneunet_rig_protocol_test
    SOURCES rig_driver/rig_protocol_test.cpp LIBRARIES plexus_pneunet_components)
  plexus_component_test(plexus_pneunet_rig_driver_test
    SOURCES rig_driver/rig_driver_test.cpp LIBRARIES plexus_pneunet_simulated_board
    plexus_common_serial_testing)
  # The board with pneunet/Actuator's model behind it, as a program: for graphs run without the rig.
  # It drives the Actuator through the SDK's harness (the test helpers' allocation counter comes
  # along, counting and nothing else).
  add_executable(pneunet_board_sim rig_driver/board_sim_main.cpp)
  target_link_libraries(pneunet_board_sim PRIVATE plexus_pneunet_simulated_board plexus_testing)
  set_target_properties(pneunet_board_sim PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
  plexus_component_test(plexus_pneunet_board_sim_test
    SOURCES rig_driver/board_sim_main_test.cpp "${CMAKE_SOURCE_DIR}/tests/support/process.cpp"
    LIBRARIES plexus_pneunet_components)
  target_compile_definitions(plexus_pneunet_board_sim_test PRIVATE
    PNEUNET_BOARD_SIM="$<TARGET_FILE:pneunet_board_sim>")
  add_dependencies(plexus_pneunet_board_sim_test pneunet_board_sim)
  # The Arduino sketch, built for the host against a fake Arduino API.
  plexus_component_test(plexus_pneunet_firmware_test
    SOURCES rig_driver/firmware/pneunet_rig_test.cpp
    LIBRARIES plexus_pneunet_components plexus_common_fake_arduino)
endif()
