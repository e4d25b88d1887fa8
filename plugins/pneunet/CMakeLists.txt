# The plexus_pneunet plugin: the PneuNet rig of "Which is the Best PID Variant for Pneumatic Soft
# Robots?" (../shared seed 003), simulated and real (README.md lists the components). Controllers
# and the tuner's search are generic and live in plugins/std.

# Sources include "pneunet/<component>/<file>.h" and the std helpers "std/common/<file>.h".
cmake_path(GET CMAKE_CURRENT_SOURCE_DIR PARENT_PATH PLEXUS_PLUGINS_INCLUDE_DIR)

add_library(plexus_pneunet_components STATIC
  actuator/actuator.cpp
  flex_calibration/flex_calibration.cpp)
target_include_directories(plexus_pneunet_components PUBLIC
  "${PLEXUS_PLUGINS_INCLUDE_DIR}"
  "$<TARGET_PROPERTY:plexus,INTERFACE_INCLUDE_DIRECTORIES>")
target_link_libraries(plexus_pneunet_components PUBLIC fastcdr)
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
endif()
