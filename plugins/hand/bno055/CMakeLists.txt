# hand/bno055: the Bosch BNO055 (README.md): its register map, UART protocol and driver
# (plexus_hand_bno055), and the simulated chip behind the chip's UART (plexus_hand_bno055_sim),
# which the driver's tests and the simulated hand's hub use.

add_library(plexus_hand_bno055 STATIC bno055_registers.cpp bno055_uart.cpp bno055_driver.cpp
  bno055_uart_component.cpp)
target_include_directories(plexus_hand_bno055 PUBLIC "${PLEXUS_HAND_INCLUDE_DIR}")
# libplexus after the archive on the plugin's link line (the toolchain's --as-needed).
target_link_libraries(plexus_hand_bno055 PUBLIC plexus_common_serial plexus Threads::Threads)
add_dependencies(plexus_hand_bno055 plexus_msgs)
set_target_properties(plexus_hand_bno055 PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden)

add_library(plexus_hand_bno055_sim STATIC bno055_model.cpp bno055_uart_device.cpp)
target_link_libraries(plexus_hand_bno055_sim PUBLIC plexus_hand_bno055
  plexus_orientation_estimation)
set_target_properties(plexus_hand_bno055_sim PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden)

# hand/SimulatedBno055: the register model behind a simulated sensor, in lockstep.
add_library(plexus_hand_simulated_bno055 STATIC simulated_bno055.cpp)
target_link_libraries(plexus_hand_simulated_bno055 PUBLIC plexus_hand_bno055_sim
  plexus_orientation_components plexus)
set_target_properties(plexus_hand_simulated_bno055 PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden)

if(PLEXUS_BUILD_TESTS)
  plexus_component_test(plexus_hand_bno055_registers_test
    SOURCES bno055_registers_test.cpp LIBRARIES plexus_hand_bno055)
  plexus_component_test(plexus_hand_bno055_uart_test
    SOURCES bno055_uart_test.cpp LIBRARIES plexus_hand_bno055_sim)
  plexus_component_test(plexus_hand_bno055_model_test
    SOURCES bno055_model_test.cpp LIBRARIES plexus_hand_bno055_sim)
  plexus_component_test(plexus_hand_bno055_uart_device_test
    SOURCES bno055_uart_device_test.cpp LIBRARIES plexus_hand_bno055_sim)
  plexus_component_test(plexus_hand_bno055_driver_test
    SOURCES bno055_driver_test.cpp LIBRARIES plexus_hand_bno055_sim)
  plexus_component_test(plexus_hand_bno055_uart_component_test
    SOURCES bno055_uart_component_test.cpp LIBRARIES plexus_hand_bno055_sim)
  plexus_component_test(plexus_hand_simulated_bno055_test
    SOURCES simulated_bno055_test.cpp LIBRARIES plexus_hand_simulated_bno055)
endif()
